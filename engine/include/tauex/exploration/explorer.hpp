#pragma once

#include <memory>

#include "tauex/session/run_session.hpp"

namespace tauex::exploration {

struct ExplorationAlgorithm;
class ViewPlanner;

/// Algorithm 5 (EXP-τ-RRT*) and its variants (Table 5.1): from the current configuration grow
/// a tree of K samples in the map's free space (unknown blocks), score every node by the
/// utility U = v^α·c^(α−1) of its predicted gain v and path cost c = ε + cost of the tree path
/// (or by v alone for exp_tau_rrt_star_v), execute the best path in simulation with the
/// computed-torque controller (true energy accumulates from the simulated torques), sense at
/// every path vertex and at the end, and repeat until no node is informative or a budget is
/// reached. Emits ScanApplied, PlanChosen, RobotMoved, EnergySpent and one Finished event, in
/// that order within each iteration. The baselines (explorationAlgorithm(name).baseline) run
/// through it too. One run per instance; not thread-safe.
class Explorer final : public session::ExplorationRun {
 public:
  /// \throws tauex::Error (invalid_scenario / unknown_algorithm / invalid_parameter) for a
  ///         request that does not fit (wrong kind, robot/scene mismatch).
  explicit Explorer(session::RunSetup setup);
  ~Explorer() override;

  Finished run(EventSink& sink, const CancelToken* cancel = nullptr) override;
  const map::OccupancyMap& map() const override { return s_.map(); }

 private:
  session::RunSession s_;
  const ExplorationAlgorithm& algorithm_;  ///< how the requested algorithm runs
  /// Algorithm 5's choice of each iteration (null for the baselines, which plan on their own).
  std::unique_ptr<const ViewPlanner> planner_;
};

}  // namespace tauex::exploration
