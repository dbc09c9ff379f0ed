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
#include "tauex/planning/planner.hpp"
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

/// A planned motion: the planner's result, the ends it planned between, and, with a path, its
/// scores and the true energy of its simulated execution.
struct MotionPlan {
  planning::PlanResult result;
  VecX start, goal;  ///< [rad], as given or drawn
  /// With a path (result.found()): ISTA [N²·m²·s] and ED [rad] of the path, and its execution at
  /// the query's speed: true energy [N²·m²·s], admissibility, duration [s].
  struct Scores {
    double ista = 0, ed = 0, energy = 0, duration_s = 0;
    bool admissible = true;
  };
  std::optional<Scores> scores;
};

/// Plans the query's motion, scores the path with ISTA and ED, and executes it in simulation
/// (Simbody, cost::executePath) at `speed` for its true energy. Without a start or goal, a
/// valid one is drawn from Rng(seed).split(1); the planner draws from Rng(seed).
/// \throws tauex::Error (invalid_scenario) for a start or goal out of limits or in collision,
///         or when no valid configuration can be drawn.
MotionPlan planMotion(const MotionPlanQuery& query, const CancelToken* cancel = nullptr);

/// The plan as `POST /api/v1/plans` and `tauex plan --json` answer: {found, status, planner,
/// cost, robot, scene, seed, start, goal, iterations, planning_time_s, tree_size, speed, path,
/// ista, ed, energy, and with a path planner_cost, admissible, duration_s}. Costs are null
/// without a path; ista [N²·m²·s], ed [rad], energy [N²·m²·s], times [s].
nlohmann::json motionPlanJson(const MotionPlanQuery& query, const MotionPlan& plan);

}  // namespace tauex::server
