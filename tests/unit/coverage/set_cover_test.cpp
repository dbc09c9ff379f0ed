#include "tauex/coverage/set_cover.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>

#include <gtest/gtest.h>

#include "tauex/core/random.hpp"
#include "testing/matchers.hpp"

namespace tauex::coverage {
namespace {

using Sets = std::vector<std::vector<ElementId>>;

// The textbook greedy: every round, recount every candidate's gain; ties to the lowest index.
std::vector<std::size_t> naiveGreedy(std::size_t universe_size, const Sets& candidates,
                                     const std::vector<ElementId>& initial) {
  std::vector<char> covered(universe_size, 0);
  for (const ElementId e : initial) covered[e] = 1;
  std::vector<std::size_t> chosen;
  while (true) {
    std::size_t best = candidates.size();
    std::size_t best_gain = 0;
    for (std::size_t k = 0; k < candidates.size(); ++k) {
      std::vector<char> seen(universe_size, 0);
      std::size_t gain = 0;
      for (const ElementId e : candidates[k]) {
        if (!covered[e] && !seen[e]) ++gain;
        seen[e] = 1;
      }
      if (gain > best_gain) {
        best_gain = gain;
        best = k;
      }
    }
    if (best_gain == 0) return chosen;
    for (const ElementId e : candidates[best]) covered[e] = 1;
    chosen.push_back(best);
  }
}

// Smallest number of candidates that, with `initial`, cover every coverable element.
std::size_t bruteForceOptimum(std::size_t universe_size, const Sets& candidates,
                              const std::vector<ElementId>& initial) {
  std::vector<char> target(universe_size, 0);
  for (const auto& set : candidates) {
    for (const ElementId e : set) target[e] = 1;
  }
  for (const ElementId e : initial) target[e] = 0;
  std::size_t best = candidates.size();
  for (std::size_t mask = 0; mask < (std::size_t{1} << candidates.size()); ++mask) {
    const auto size = static_cast<std::size_t>(__builtin_popcountll(mask));
    if (size >= best) continue;
    std::vector<char> covered(universe_size, 0);
    for (std::size_t k = 0; k < candidates.size(); ++k) {
      if (mask & (std::size_t{1} << k)) {
        for (const ElementId e : candidates[k]) covered[e] = 1;
      }
    }
    bool ok = true;
    for (std::size_t e = 0; e < universe_size && ok; ++e) ok = !target[e] || covered[e];
    if (ok) best = size;
  }
  return best;
}

Sets randomSets(Rng& rng, std::size_t universe_size, std::size_t count, std::size_t max_size) {
  Sets sets(count);
  for (auto& set : sets) {
    const std::size_t size = 1 + rng.below(max_size);
    for (std::size_t i = 0; i < size; ++i) {
      set.push_back(static_cast<ElementId>(rng.below(universe_size)));
    }
  }
  return sets;
}

TEST(GreedySetCover, DisjointSetsAreChosenLargestFirstAndCoverEverything) {
  const Sets candidates = {{0, 1, 2}, {3, 4}, {5, 6, 7, 8, 9}, {1, 2}, {6}};
  const SetCoverResult result = greedySetCover(10, candidates);
  EXPECT_EQ(result.chosen, (std::vector<std::size_t>{2, 0, 1}));
  EXPECT_EQ(result.gains, (std::vector<std::size_t>{5, 3, 2}));
  EXPECT_EQ(result.covered_count, 10u);
  EXPECT_TRUE(result.complete());
  EXPECT_EQ(result.chosen.size(), bruteForceOptimum(10, candidates, {}));
}

TEST(GreedySetCover, InitialElementsCountAsCovered) {
  // Without the initial set, {0..5} would go first; with {0..4} covered it adds only 1.
  const Sets candidates = {{0, 1, 2, 3, 4, 5}, {6, 7}};
  const SetCoverResult result = greedySetCover(8, candidates, {0, 1, 2, 3, 4});
  EXPECT_EQ(result.chosen, (std::vector<std::size_t>{1, 0}));
  EXPECT_EQ(result.gains, (std::vector<std::size_t>{2, 1}));
  EXPECT_EQ(result.covered_count, 8u);
}

TEST(GreedySetCover, InitialSetCoveringEverythingChoosesNothing) {
  const SetCoverResult result = greedySetCover(3, {{0, 1}, {2}}, {0, 1, 2});
  EXPECT_TRUE(result.chosen.empty());
  EXPECT_EQ(result.covered_count, 3u);
  EXPECT_TRUE(result.complete());
}

TEST(GreedySetCover, TiesGoToTheLowestIndex) {
  const Sets candidates = {{4, 5}, {0, 1}, {2, 3}, {0, 1}};
  const SetCoverResult result = greedySetCover(6, candidates);
  EXPECT_EQ(result.chosen, (std::vector<std::size_t>{0, 1, 2}));
}

TEST(GreedySetCover, ReportsElementsNothingCovers) {
  const SetCoverResult result = greedySetCover(7, {{0, 1}, {1, 2}}, {5});
  EXPECT_FALSE(result.complete());
  EXPECT_EQ(result.uncoverable, (std::vector<ElementId>{3, 4, 6}));
  EXPECT_EQ(result.covered_count, 4u);
}

TEST(GreedySetCover, DuplicateElementsCountOnce) {
  // {0,0,0,1} has two distinct elements, fewer than {2,3,4}.
  const SetCoverResult result = greedySetCover(5, {{0, 0, 0, 1}, {2, 3, 4}});
  EXPECT_EQ(result.chosen, (std::vector<std::size_t>{1, 0}));
  EXPECT_EQ(result.gains, (std::vector<std::size_t>{3, 2}));
}

TEST(GreedySetCover, EmptyUniverseAndNoCandidates) {
  EXPECT_TRUE(greedySetCover(0, {}).chosen.empty());
  const SetCoverResult result = greedySetCover(2, {});
  EXPECT_EQ(result.uncoverable, (std::vector<ElementId>{0, 1}));
}

TEST(GreedySetCover, ElementOutsideTheUniverseIsAnError) {
  TAUEX_EXPECT_ERROR(greedySetCover(4, {{0, 1}, {2, 3, 4}}), ErrorCode::kInvalidArgument,
                     "candidates[1][2]");
  TAUEX_EXPECT_ERROR(greedySetCover(4, {{0}}, {9}), ErrorCode::kInvalidArgument, "initial[0]");
}

TEST(GreedySetCover, LazyEvaluationChoosesExactlyWhatNaiveGreedyChooses) {
  Rng rng(42);
  for (int instance = 0; instance < 300; ++instance) {
    const std::size_t universe = 20 + rng.below(200);
    const Sets candidates = randomSets(rng, universe, 5 + rng.below(80), 1 + rng.below(40));
    std::vector<ElementId> initial;
    for (std::size_t i = 0; i < rng.below(10); ++i) {
      initial.push_back(static_cast<ElementId>(rng.below(universe)));
    }
    const SetCoverResult result = greedySetCover(universe, candidates, initial);
    ASSERT_EQ(result.chosen, naiveGreedy(universe, candidates, initial)) << instance;
    EXPECT_TRUE(std::is_sorted(result.gains.rbegin(), result.gains.rend()));
    std::vector<char> covered(universe, 0);
    for (const ElementId e : initial) covered[e] = 1;
    for (const std::size_t k : result.chosen) {
      for (const ElementId e : candidates[k]) covered[e] = 1;
    }
    const auto count = static_cast<std::size_t>(std::count(covered.begin(), covered.end(), 1));
    EXPECT_EQ(result.covered_count, count);
    EXPECT_EQ(result.covered_count + result.uncoverable.size(), universe);
  }
}

TEST(GreedySetCover, LazyEvaluationCountsFarFewerGainsThanNaiveGreedy) {
  Rng rng(9);
  const std::size_t universe = 5000;
  const std::size_t count = 2000;
  const Sets candidates = randomSets(rng, universe, count, 60);
  const SetCoverResult result = greedySetCover(universe, candidates);
  ASSERT_EQ(result.chosen, naiveGreedy(universe, candidates, {}));
  const std::size_t naive = count * (result.chosen.size() + 1);
  std::cout << "lazy greedy: " << result.chosen.size() << " picks, " << result.gain_evaluations
            << " gain evaluations (naive: " << naive << ")\n";
  EXPECT_GE(result.gain_evaluations, count + result.chosen.size());
  EXPECT_LT(result.gain_evaluations * 10, naive);
}

TEST(GreedySetCover, WithinTheHarmonicBoundOfTheBruteForceOptimum) {
  Rng rng(7);
  int equal = 0;
  double worst_ratio = 1.0;
  constexpr int kInstances = 300;
  for (int instance = 0; instance < kInstances; ++instance) {
    const std::size_t universe = 8 + rng.below(12);
    const Sets candidates = randomSets(rng, universe, 4 + rng.below(9), 2 + rng.below(6));
    const std::vector<ElementId> initial = {static_cast<ElementId>(rng.below(universe))};
    const SetCoverResult result = greedySetCover(universe, candidates, initial);
    const std::size_t optimum = bruteForceOptimum(universe, candidates, initial);
    std::size_t largest = 1;
    for (const auto& set : candidates) largest = std::max(largest, set.size());
    double harmonic = 0.0;
    for (std::size_t d = 1; d <= largest; ++d) harmonic += 1.0 / static_cast<double>(d);
    ASSERT_GE(result.chosen.size(), optimum);
    EXPECT_LE(static_cast<double>(result.chosen.size()),
              harmonic * static_cast<double>(optimum) + 1e-12)
        << instance;
    EXPECT_LE(harmonic, std::log(static_cast<double>(largest)) + 1.0);
    equal += result.chosen.size() == optimum ? 1 : 0;
    if (optimum > 0) {
      worst_ratio = std::max(
          worst_ratio, static_cast<double>(result.chosen.size()) / static_cast<double>(optimum));
    }
  }
  std::cout << "greedy set cover: optimal on " << equal << "/" << kInstances
            << " instances, worst |greedy|/|optimum| = " << worst_ratio << "\n";
  EXPECT_GT(equal, kInstances / 2);
}

}  // namespace
}  // namespace tauex::coverage
