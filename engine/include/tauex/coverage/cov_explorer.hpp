#pragma once

#include "tauex/core/cancel.hpp"
#include "tauex/core/events.hpp"
#include "tauex/coverage/coverage_planner.hpp"
#include "tauex/map/occupancy_map.hpp"
#include "tauex/session/run_session.hpp"

namespace tauex::coverage {

/// COV, the exploration baseline of chapter 5 that knows the scene: from scene.start,
/// Algorithm 2 (coverOptimal) with validity checked against the true scene covers the
/// explorable region (the workspace cells at the map resolution that the sensor sees from some
/// of explorable_samples sampled valid configurations, explorableRegion): coverage_target of
/// the explorable cells its K-node RRT sees (CoverageSettings::target_of_tree), so a tree that
/// sees less than the samples does not fail the run; then
/// the whole path is executed with the simulated computed-torque controller (true energy
/// ∫τᵀτ dt) and sensed into the octree the way Algorithm 5 does: at the start, at every path
/// vertex after the first, every sense_step of travel, and where a budget stops the motion.
/// With whole_path (the default, as in the dissertation) the energy and time budgets do not
/// stop the path: it runs to its end, and a study reads the volume at each budget off the
/// trace. Finished::metrics carries cover_size (|A|, the configurations of the cover, q_init
/// included), pairs (|A|(|A| − 1) ordered pairs), rrt_star_failures (pairs whose RRT* γ_ij
/// failed, so the RRT tree path stands in: CoverageResult::rrt_star_failures), fallback_legs
/// (legs of the executed tour that are tree paths, failed or cheaper) and tree_size (RRT
/// nodes), once Algorithm 2 has run (also when the run stops mid-path).
/// Events, in order: ScanApplied (step 0, the start), PlanChosen (step 1, the whole path;
/// predicted_gain = covered explorable volume [m³], predicted_cost = path cost under c,
/// utility 0, tree_size = RRT nodes), then per sensing RobotMoved, EnergySpent, ScanApplied
/// (step 1), and one Finished: "completed" when the path has been executed to its end,
/// "energy_budget" / "time_budget" mid-path, "canceled", "failed" when Algorithm 2 finds no
/// cover (message: what stayed uncovered; nothing is executed). One run per instance; not
/// thread-safe.
class CovExplorer final : public session::ExplorationRun {
 public:
  /// \throws tauex::Error (invalid_scenario) for another kind or a robot/scene mismatch,
  ///         (invalid_parameter) for bad values.
  explicit CovExplorer(session::RunSetup setup);

  Finished run(EventSink& sink, const CancelToken* cancel = nullptr) override;
  const map::OccupancyMap& map() const override { return s_.map(); }
  /// Algorithm 2's result (after run; empty before).
  const CoverageResult& coverage() const { return result_; }

 private:
  session::RunSession s_;
  CoverageResult result_;
};

}  // namespace tauex::coverage
