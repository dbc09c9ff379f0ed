#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "tauex/exploration/baselines.hpp"
#include "tauex/session/run_session.hpp"

namespace tauex::exploration {

/// Shared pieces of the baselines.
namespace baseline {

/// Indices of `score` from the largest score to the smallest, ties in index order.
std::vector<std::size_t> byDecreasing(const std::vector<double>& score);

/// A valid path from `from` to exactly `to` in the checker's map: the straight segment when it is
/// valid, else an RRT (ED, step "step", at most "plan_iterations" samples) into the goal ball,
/// closed with a straight segment to `to`. Empty if neither works (or on cancellation).
std::vector<VecX> connect(session::RunSession& s,
                          const std::shared_ptr<const session::MapValidityChecker>& checker,
                          const VecX& from, const VecX& to);

/// Up to n configurations drawn uniformly in the joint limits that are valid for `checker`,
/// from at most attempts draws of the session's RNG.
std::vector<VecX> sampleValid(session::RunSession& s, const session::MapValidityChecker& checker,
                              std::size_t n, std::size_t attempts);

/// The configurations from the root to node i of a tree given by each node's parent (−1 at the
/// root).
std::vector<VecX> pathTo(const std::vector<VecX>& q, const std::vector<int>& parent, int i);

/// Whether every segment of `path` is a valid motion for `checker`.
bool pathValid(const session::MapValidityChecker& checker, const std::vector<VecX>& path);

/// Executes `path` (RunSession::execute, its joint-space length as the predicted cost) with
/// vertices less than 1 mrad apart merged; returns the run's end (RunSession::finish) when the
/// execution stopped it, or std::nullopt when the path was executed to its end.
std::optional<Finished> move(session::RunSession& s, const std::vector<VecX>& path,
                             double predicted_gain, double utility, int tree_size);

}  // namespace baseline

}  // namespace tauex::exploration
