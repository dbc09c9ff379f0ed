#pragma once

#include <memory>

#include "tauex/core/cancel.hpp"
#include "tauex/core/events.hpp"
#include "tauex/core/run_request.hpp"
#include "tauex/coverage/coverage_planner.hpp"
#include "tauex/geometry/scene.hpp"
#include "tauex/robot/robot_model.hpp"

namespace tauex::coverage {

/// What a coverage run (kind "coverage") measured.
struct CoverageRunSummary {
  CoverageResult result;      ///< the planned coverage (path empty on failure)
  double ed_length = 0;       ///< Σ |Δq| of the path [rad]
  double ista_cost = 0;       ///< ISTA of the path (default ISTA parameters)
  double energy = 0;          ///< true energy of its simulated execution [N²·m²·s]
  double duration_s = 0;      ///< simulated execution time [s]
  bool admissible = true;     ///< no torque limit exceeded during the execution
  double goal_volume = 0;     ///< goal cells × resolution³ [m³]
  double covered_volume = 0;  ///< covered cells × resolution³ [m³]
  double wall_time_s = 0;     ///< planning and execution [s]
  Finished finished;          ///< the Finished event the run emitted
};

/// Runs "cover_rrt" or "cover_optimal" on the scene's coverage_goal from scene.start with the
/// request's parameters and seed, executes the path with cost::executePath at `speed`, and
/// emits to `sink` in the explorer's order: PlanChosen (step 1, the whole path; predicted_gain
/// = covered goal volume [m³], predicted_cost = path cost under c, tree_size = RRT nodes), then
/// for every path vertex at which coverage grows RobotMoved (≈50 joint samples per simulated
/// second), EnergySpent and ScanApplied, and Finished ("completed", or "failed" with the
/// uncovered cells named). In a coverage run ScanApplied.volumes describe the goal region:
/// explored = free = covered goal volume, unknown = goal volume not yet covered, occupied = 0;
/// changes is empty; obtained_gain = volume newly covered there.
/// \throws tauex::Error (invalid_scenario) "scene.coverage_goal" when the scene declares none,
///         (unknown_algorithm) for another algorithm name.
CoverageRunSummary runCoverage(std::shared_ptr<const robot::RobotModel> robot,
                               std::shared_ptr<const geometry::Scene> scene,
                               const RunRequest& request, EventSink& sink,
                               const CancelToken* cancel = nullptr);

}  // namespace tauex::coverage
