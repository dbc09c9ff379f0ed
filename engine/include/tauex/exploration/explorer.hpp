#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "tauex/core/cancel.hpp"
#include "tauex/core/events.hpp"
#include "tauex/core/run_request.hpp"
#include "tauex/geometry/scene.hpp"
#include "tauex/map/occupancy_map.hpp"
#include "tauex/robot/robot_model.hpp"

namespace tauex::exploration {

/// What an exploration run needs: the robot, the ground-truth scene the simulated sensor sees
/// (the planner never does), and the request (algorithm, parameters, budget, seed).
struct ExplorationSetup {
  std::shared_ptr<const robot::RobotModel> robot;
  std::shared_ptr<const geometry::Scene> scene;
  RunRequest request;
  /// Threads that score tree nodes (0: all cores). The result does not depend on it.
  int threads = 0;
  /// Motion checks prove runs of states free at once (MapValidityChecker::isMotionValid);
  /// off: every state checked one by one. The result does not depend on it.
  bool motion_certificates = true;
};

/// Algorithm 5 (EXP-τ-RRT*) and its variants (Table 5.1): from the current configuration grow
/// a tree of K samples in the map's free space (unknown blocks), score every node by the
/// utility U = v^α·c^(α−1) of its predicted gain v and path cost c = ε + cost of the tree path
/// (or by v alone for exp_tau_rrt_star_v), execute the best path in simulation with the
/// computed-torque controller (true energy accumulates from the simulated torques), sense at
/// every path vertex and at the end, and repeat until no node is informative or a budget is
/// reached. Emits ScanApplied, PlanChosen, RobotMoved, EnergySpent and one Finished event, in
/// that order within each iteration. One run per instance; not thread-safe.
class Explorer {
 public:
  /// \throws tauex::Error (invalid_scenario / unknown_algorithm / invalid_parameter) for a
  ///         request that does not fit (wrong kind, robot/scene mismatch).
  explicit Explorer(ExplorationSetup setup);
  ~Explorer();
  Explorer(const Explorer&) = delete;
  Explorer& operator=(const Explorer&) = delete;

  /// Runs to the end, sending every event to `sink`; returns the Finished event (also sent).
  Finished run(EventSink& sink, const CancelToken* cancel = nullptr);

  /// The map as the robot built it (after run: the final map).
  const map::OccupancyMap& map() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tauex::exploration
