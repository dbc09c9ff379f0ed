#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tauex/cost/cost.hpp"
#include "tauex/exploration/algorithms.hpp"
#include "tauex/exploration/baselines.hpp"
#include "tauex/exploration/run_session.hpp"

namespace tauex::exploration {

/// Shared pieces of the baselines.
namespace baseline {

/// One iteration of a baseline from `q0`, the planning root (valid for `checker`, the map's
/// checker at the start of the iteration): std::nullopt to go on with the next iteration, or
/// the Finished event of s.finish(...) to end the run.
using Iteration = std::function<std::optional<Finished>(
    const std::shared_ptr<const MapValidityChecker>& checker, const VecX& q0)>;

/// The loop every baseline runs: the first sensing where the robot stands, then iterations
/// s.step = 1 .. "max_iterations", each after a cancellation check ("canceled") and from the
/// planning root (none: kNoValidStart in the first iteration, kFailed later); when they are
/// used up, kMaxIterations. Returns the Finished event (also emitted).
Finished runIterations(RunSession& s, const Iteration& iteration);

/// Indices of `score` from the largest score to the smallest, ties in index order.
std::vector<std::size_t> byDecreasing(const std::vector<double>& score);

/// Joint-space Euclidean distance (ED) cost.
std::shared_ptr<const cost::EdgeCost> edCost(const RunSession& s);

/// A valid path from `from` to exactly `to` in the checker's map: the straight segment when it is
/// valid, else an RRT (ED, step "step", at most "plan_iterations" samples) into the goal ball,
/// closed with a straight segment to `to`. Empty if neither works (or on cancellation).
std::vector<VecX> connect(RunSession& s, const std::shared_ptr<const MapValidityChecker>& checker,
                          const VecX& from, const VecX& to);

/// Up to n configurations drawn uniformly in the joint limits that are valid for `checker`,
/// from at most attempts draws of the session's RNG.
std::vector<VecX> sampleValid(RunSession& s, const MapValidityChecker& checker, std::size_t n,
                              std::size_t attempts);

/// The configuration the next plan starts from, for `checker` (RunSession::checker: the map
/// self-filtered at q, so an occupied cell straddling the arm's surface does not block it): q
/// when it is valid; else (the controller's tracking error left the arm touching a blocked cell
/// or a hair past a joint limit its path touched) the end of the last planned path when it is
/// valid and within 0.05 rad of q — executions start from their path's first vertex, so the
/// error does not accumulate; else q projected onto the joint limits when that is valid. False
/// when none is valid. Algorithm 5 and the baselines start every iteration from it.
bool planningRoot(const RunSession& s, const MapValidityChecker& checker, VecX& root);

/// Joint-space length of a path [rad].
double pathLength(const std::vector<VecX>& path);

/// Emits PlanChosen for `path`, executes and senses it, records its end as `target`; returns
/// the stop reason, or std::nullopt when the path was executed to its end.
std::optional<StopReason> move(RunSession& s, const std::vector<VecX>& path, double predicted_gain,
                               double predicted_cost, double utility, int tree_size);

}  // namespace baseline

}  // namespace tauex::exploration
