#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace tauex::coverage {

/// One element of the universe to cover, e.g. the dense index of a goal-region cell.
using ElementId = std::uint32_t;

/// What greedy set cover chose.
struct SetCoverResult {
  /// Indices into `candidates`, in the order they were added (the first one covers most).
  std::vector<std::size_t> chosen;
  /// `gains[k]`: elements newly covered by `chosen[k]` when it was added (non-increasing).
  std::vector<std::size_t> gains;
  /// Distinct elements of the universe covered by the initial set and the chosen candidates.
  std::size_t covered_count = 0;
  /// Elements that neither the initial set nor any candidate covers, ascending.
  std::vector<ElementId> uncoverable;
  /// How many times a candidate's gain was counted (K for the initial queue plus the lazy
  /// re-evaluations); the naive greedy would count K per pick.
  std::size_t gain_evaluations = 0;

  /// Whether every element of the universe is covered.
  bool complete() const { return uncoverable.empty(); }
};

/// Greedy set cover (Algorithm 3 of the dissertation, ch. 4). The universe is the elements
/// 0 … `universe_size` − 1. The elements of `initial` (what q_init covers: A = {q_init}) count
/// as covered from the start; then the candidate covering the most still-uncovered elements is
/// added, repeatedly, until no candidate covers anything new. Ties go to the lowest candidate
/// index, so the result is deterministic. Candidates that would add nothing are never chosen;
/// duplicate elements inside one candidate count once.
///
/// Lazy evaluation: candidates wait in a max-priority queue keyed by their last computed gain.
/// Gains only shrink as coverage grows, so a stale key is an upper bound: only the top is
/// re-evaluated, and it is taken when its fresh gain still beats every other key. The result
/// equals the naive greedy's (full re-evaluation each round). Cost: O(S log K) for the initial
/// queue and, per re-evaluation, O(|F|); in the worst case O(K·S) like the naive version, in
/// practice a few re-evaluations per pick (S = total size of all candidates, K = their count).
/// The greedy cover has at most H(d) ≤ ln d + 1 times the optimum number of sets, d being the
/// largest candidate size.
///
/// \param universe_size number of elements; 0 is allowed (nothing to cover).
/// \param candidates the sets F(q_1) … F(q_K), each a list of element ids < universe_size.
/// \param initial elements already covered (F(q_init)), ids < universe_size.
/// \throws tauex::Error (invalid_argument) naming `candidates[k][i]` or `initial[i]` when an
///         element id is outside the universe.
SetCoverResult greedySetCover(std::size_t universe_size,
                              const std::vector<std::vector<ElementId>>& candidates,
                              const std::vector<ElementId>& initial = {});

}  // namespace tauex::coverage
