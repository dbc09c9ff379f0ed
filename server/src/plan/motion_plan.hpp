#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "tauex/core/cancel.hpp"
#include "tauex/core/params.hpp"
#include "tauex/core/types.hpp"
#include "tauex/geometry/scene.hpp"
#include "tauex/robot/robot_model.hpp"

namespace tauex::server {

/// One motion-planning query, as `tauex plan` and `POST /api/v1/plans` ask it.
struct MotionPlanQuery {
  std::shared_ptr<const robot::RobotModel> robot;
  std::shared_ptr<const geometry::Scene> scene;  ///< checked against `robot` (io::Catalog)
  std::string planner = "rrt_star";              ///< rrt, rrt_star, prm
  std::string cost = "ista";                     ///< ed, ista
  ParamSet params;            ///< the planner's parameters (planning::plannerParamSpecs), checked
  std::optional<VecX> start;  ///< [rad], size dof(); drawn from the seed when absent
  std::optional<VecX> goal;   ///< [rad], size dof(); drawn from the seed when absent
  std::uint64_t seed = 1;
  double speed = 0.8;  ///< average joint speed [rad/s] of the executed motion
};

/// A query with the given planner and cost, the planner's parameters at their defaults.
/// \throws tauex::Error (unknown_algorithm) for an unknown planner.
MotionPlanQuery makeMotionPlanQuery(std::shared_ptr<const robot::RobotModel> robot,
                                    std::shared_ptr<const geometry::Scene> scene,
                                    const std::string& planner, const std::string& cost);

/// Plans the query's motion, scores the path with ISTA and ED, and executes it in simulation
/// (Simbody, cost::executePath) at `speed` for its true energy. Without a start or goal, a
/// valid one is drawn from Rng(seed).split(1); the planner draws from Rng(seed).
/// \return {found, status, planner, cost, robot, scene, seed, start, goal, iterations,
///         planning_time_s, tree_size, speed, path, ista, ed, energy, and with a path
///         planner_cost, admissible, duration_s}; the keys of `tauex plan --json`. Costs are
///         null without a path; ista [N²·m²·s], ed [rad], energy [N²·m²·s], times [s].
/// \throws tauex::Error (invalid_scenario) for a start or goal out of limits or in collision,
///         or when no valid configuration can be drawn.
nlohmann::json planMotion(const MotionPlanQuery& query, const CancelToken* cancel = nullptr);

}  // namespace tauex::server
