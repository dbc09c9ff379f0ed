#include "tauex/coverage/tour_improvement.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <gtest/gtest.h>

#include "tauex/core/random.hpp"

namespace tauex::coverage {
namespace {

MatX planarInstance(Rng& rng, std::size_t n) {
  MatX p(static_cast<Eigen::Index>(n), 2);
  for (Eigen::Index i = 0; i < p.rows(); ++i) p.row(i) << rng.uniform01(), rng.uniform01();
  MatX w(p.rows(), p.rows());
  for (Eigen::Index i = 0; i < w.rows(); ++i) {
    for (Eigen::Index j = 0; j < w.cols(); ++j) w(i, j) = (p.row(i) - p.row(j)).norm();
  }
  return w;
}

MatX asymmetricInstance(Rng& rng, std::size_t n) {
  MatX w(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  for (Eigen::Index i = 0; i < w.rows(); ++i) {
    for (Eigen::Index j = 0; j < w.cols(); ++j) w(i, j) = i == j ? 0.0 : rng.uniform01();
  }
  return w;
}

std::vector<std::size_t> shuffledTour(Rng& rng, std::size_t n) {
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  for (std::size_t i = n - 1; i > 1; --i) std::swap(order[i], order[1 + rng.below(i)]);
  return order;
}

// The cheapest tour one move away, found by building every neighbour explicitly.
using Neighbourhood = std::vector<std::vector<std::size_t>> (*)(const std::vector<std::size_t>&);

std::vector<std::vector<std::size_t>> reversals(const std::vector<std::size_t>& order) {
  std::vector<std::vector<std::size_t>> result;
  for (std::size_t i = 1; i < order.size(); ++i) {
    for (std::size_t j = i + 1; j < order.size(); ++j) {
      auto next = order;
      std::reverse(next.begin() + static_cast<std::ptrdiff_t>(i),
                   next.begin() + static_cast<std::ptrdiff_t>(j + 1));
      result.push_back(next);
    }
  }
  return result;
}

std::vector<std::vector<std::size_t>> segmentSwaps(const std::vector<std::size_t>& order,
                                                   std::size_t max_short) {
  std::vector<std::vector<std::size_t>> result;
  const std::size_t n = order.size();
  for (std::size_t i = 1; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      for (std::size_t k = j + 1; k <= n; ++k) {
        if (std::min(j - i, k - j) > max_short) continue;
        auto next = order;
        std::rotate(next.begin() + static_cast<std::ptrdiff_t>(i),
                    next.begin() + static_cast<std::ptrdiff_t>(j),
                    next.begin() + static_cast<std::ptrdiff_t>(k));
        result.push_back(next);
      }
    }
  }
  return result;
}

std::vector<std::vector<std::size_t>> orOptMoves(const std::vector<std::size_t>& order) {
  return segmentSwaps(order, 3);
}
std::vector<std::vector<std::size_t>> orThreeOptMoves(const std::vector<std::size_t>& order) {
  return segmentSwaps(order, order.size());
}

double bestNeighbour(const MatX& w, const std::vector<std::size_t>& order, TourKind kind,
                     Neighbourhood neighbourhood) {
  double best = tourCost(w, order, kind);
  for (const auto& next : neighbourhood(order)) best = std::min(best, tourCost(w, next, kind));
  return best;
}

TEST(NearestNeighbourTour, FollowsPointsOnALine) {
  // Points at x = 0, 1, 3, 6, 10: from x = 3 the nearest is 1, then 0, then 6, then 10.
  const std::vector<double> x = {0, 1, 3, 6, 10};
  MatX w(5, 5);
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 5; ++j) w(i, j) = std::abs(x[i] - x[j]);
  }
  EXPECT_EQ(nearestNeighbourTour(w, 0), (std::vector<std::size_t>{0, 1, 2, 3, 4}));
  // 2 → 1 → 0 → 3 → 4, rotated to start at 0.
  EXPECT_EQ(nearestNeighbourTour(w, 2), (std::vector<std::size_t>{0, 3, 4, 2, 1}));
}

TEST(ImproveTwoOpt, UncrossesASquare) {
  // Unit square corners 0 (0,0), 1 (1,0), 2 (1,1), 3 (0,1); 0 2 1 3 crosses itself.
  MatX w(4, 4);
  const double d = std::sqrt(2.0);
  w << 0, 1, d, 1,  //
      1, 0, 1, d,   //
      d, 1, 0, 1,   //
      1, d, 1, 0;
  std::vector<std::size_t> order = {0, 2, 1, 3};
  EXPECT_EQ(improveTwoOpt(w, order, TourKind::kClosed), 1u);
  EXPECT_DOUBLE_EQ(tourCost(w, order, TourKind::kClosed), 4.0);
}

TEST(ImproveTwoOpt, ReachesALocalOptimumAndNeverIncreasesTheCost) {
  Rng rng(5);
  for (int instance = 0; instance < 60; ++instance) {
    const std::size_t n = 3 + rng.below(12);
    const MatX w = planarInstance(rng, n);
    for (const TourKind kind : {TourKind::kOpen, TourKind::kClosed}) {
      std::vector<std::size_t> order = shuffledTour(rng, n);
      const double before = tourCost(w, order, kind);
      const std::size_t moves = improveTwoOpt(w, order, kind);
      const double after = tourCost(w, order, kind);
      EXPECT_EQ(order[0], 0u);
      EXPECT_LE(after, before + 1e-12);
      if (moves == 0) {
        EXPECT_DOUBLE_EQ(after, before);
      }
      EXPECT_GE(bestNeighbour(w, order, kind, reversals), after - 1e-9) << instance;
    }
  }
}

TEST(ImproveOrOpt, ReachesALocalOptimumAndNeverIncreasesTheCost) {
  Rng rng(6);
  for (int instance = 0; instance < 60; ++instance) {
    const std::size_t n = 3 + rng.below(12);
    const MatX w = asymmetricInstance(rng, n);
    for (const TourKind kind : {TourKind::kOpen, TourKind::kClosed}) {
      std::vector<std::size_t> order = shuffledTour(rng, n);
      const double before = tourCost(w, order, kind);
      improveOrOpt(w, order, kind);
      const double after = tourCost(w, order, kind);
      EXPECT_EQ(order[0], 0u);
      EXPECT_LE(after, before + 1e-12);
      EXPECT_GE(bestNeighbour(w, order, kind, orOptMoves), after - 1e-9) << instance;
    }
  }
}

TEST(ImproveOrThreeOpt, ReachesALocalOptimumAndNeverIncreasesTheCost) {
  Rng rng(7);
  for (int instance = 0; instance < 60; ++instance) {
    const std::size_t n = 3 + rng.below(12);
    const MatX w = asymmetricInstance(rng, n);
    for (const TourKind kind : {TourKind::kOpen, TourKind::kClosed}) {
      std::vector<std::size_t> order = shuffledTour(rng, n);
      const double before = tourCost(w, order, kind);
      improveOrThreeOpt(w, order, kind);
      const double after = tourCost(w, order, kind);
      EXPECT_EQ(order[0], 0u);
      EXPECT_LE(after, before + 1e-12);
      EXPECT_GE(bestNeighbour(w, order, kind, orThreeOptMoves), after - 1e-9) << instance;
    }
  }
}

TEST(ImproveOrOpt, MovesANodeToTheEndOfAnOpenPath) {
  // Going 0 → 2 → 1 is cheap except 0 → 1 first; the best open path visits 1 last.
  MatX w(3, 3);
  w << 0, 5, 1,  //
      1, 0, 5,   //
      5, 1, 0;
  std::vector<std::size_t> order = {0, 1, 2};
  EXPECT_EQ(improveOrOpt(w, order, TourKind::kOpen), 1u);
  EXPECT_EQ(order, (std::vector<std::size_t>{0, 2, 1}));
}

TEST(PatchedAssignmentTour, FindsAHiddenDirectedCycle) {
  // Arcs along a hidden cycle cost 1, all others 10: the minimum assignment is that cycle.
  Rng rng(8);
  for (const std::size_t n : {3u, 7u, 25u}) {
    const std::vector<std::size_t> hidden = shuffledTour(rng, n);
    MatX w = MatX::Constant(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n), 10.0);
    for (std::size_t i = 0; i < n; ++i) {
      w(static_cast<Eigen::Index>(hidden[i]), static_cast<Eigen::Index>(hidden[(i + 1) % n])) = 1.0;
    }
    const auto closed = patchedAssignmentTour(w, TourKind::kClosed);
    EXPECT_EQ(closed, hidden);
    EXPECT_DOUBLE_EQ(tourCost(w, closed, TourKind::kClosed), static_cast<double>(n));
    EXPECT_EQ(patchedAssignmentTour(w, TourKind::kOpen), hidden);
  }
}

TEST(PatchedAssignmentTour, GivesValidToursOfEverySize) {
  Rng rng(9);
  for (std::size_t n = 1; n <= 40; ++n) {
    const MatX w = asymmetricInstance(rng, n);
    for (const TourKind kind : {TourKind::kOpen, TourKind::kClosed}) {
      auto order = patchedAssignmentTour(w, kind);
      ASSERT_EQ(order.size(), n);
      EXPECT_EQ(order[0], 0u);
      std::sort(order.begin(), order.end());
      for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(order[i], i);
    }
  }
}

}  // namespace
}  // namespace tauex::coverage
