#include "tauex/coverage/tsp.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <numeric>

#include <gtest/gtest.h>

#include "tauex/core/random.hpp"
#include "tauex/coverage/tour_improvement.hpp"
#include "testing/matchers.hpp"

namespace tauex::coverage {
namespace {

// Euclidean distances between n random points in [0, 1]^dim: symmetric and metric.
MatX metricInstance(Rng& rng, std::size_t n, int dim) {
  MatX points(static_cast<Eigen::Index>(n), dim);
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    for (int d = 0; d < dim; ++d) points(i, d) = rng.uniform01();
  }
  MatX w = MatX::Zero(points.rows(), points.rows());
  for (Eigen::Index i = 0; i < w.rows(); ++i) {
    for (Eigen::Index j = 0; j < w.cols(); ++j) w(i, j) = (points.row(i) - points.row(j)).norm();
  }
  return w;
}

// Independent uniform entries in [0, 1): asymmetric, not metric.
MatX uniformAsymmetricInstance(Rng& rng, std::size_t n) {
  MatX w = MatX::Zero(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  for (Eigen::Index i = 0; i < w.rows(); ++i) {
    for (Eigen::Index j = 0; j < w.cols(); ++j) w(i, j) = i == j ? 0.0 : rng.uniform01();
  }
  return w;
}

// Shaped like ISTA: a joint-space distance plus a holding charge that depends on where the
// edge starts and ends, so w_ij − w_ji = h_i − h_j (gravity load) as in ISTA.
MatX gravityLikeInstance(Rng& rng, std::size_t n) {
  MatX w = metricInstance(rng, n, 6);
  VecX h(static_cast<Eigen::Index>(n));
  for (Eigen::Index i = 0; i < h.size(); ++i) h[i] = rng.uniform(0.0, 1.0);
  for (Eigen::Index i = 0; i < w.rows(); ++i) {
    for (Eigen::Index j = 0; j < w.cols(); ++j) {
      if (i != j) w(i, j) += 0.2 + 0.6 * h[i] + 0.2 * h[j];
    }
  }
  return w;
}

// Cheapest tour by enumerating every order of the nodes 1 … n−1.
double bruteForceOptimum(const MatX& w, TourKind kind) {
  const auto n = static_cast<std::size_t>(w.rows());
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  double best = std::numeric_limits<double>::infinity();
  do {
    best = std::min(best, tourCost(w, order, kind));
  } while (std::next_permutation(order.begin() + 1, order.end()));
  return best;
}

bool isTourFromZero(const std::vector<std::size_t>& order, std::size_t n) {
  if (order.size() != n || order.empty() || order[0] != 0) return false;
  std::vector<std::size_t> sorted(order);
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 0; i < n; ++i) {
    if (sorted[i] != i) return false;
  }
  return true;
}

TEST(ValidateCostMatrix, RejectsBadMatricesNamingTheEntry) {
  TAUEX_EXPECT_ERROR(validateCostMatrix(MatX::Zero(3, 4)), ErrorCode::kInvalidArgument, "w");
  TAUEX_EXPECT_ERROR(validateCostMatrix(MatX(0, 0)), ErrorCode::kInvalidArgument, "w");
  MatX w = MatX::Ones(3, 3);
  w(1, 2) = std::numeric_limits<double>::quiet_NaN();
  TAUEX_EXPECT_ERROR(validateCostMatrix(w), ErrorCode::kInvalidArgument, "w[1][2]");
  w(1, 2) = std::numeric_limits<double>::infinity();
  TAUEX_EXPECT_ERROR(solveTsp(w), ErrorCode::kInvalidArgument, "w[1][2]");
  w(1, 2) = -0.5;
  TAUEX_EXPECT_ERROR(heldKarpTour(w, TourKind::kOpen), ErrorCode::kInvalidArgument, "w[1][2]");
  TAUEX_EXPECT_ERROR(asymmetricTour(w, TourKind::kOpen), ErrorCode::kInvalidArgument, "w[1][2]");
  try {
    validateCostMatrix(MatX::Zero(2, 5));
    ADD_FAILURE() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("square, got 2x5"), std::string::npos) << e.what();
  }
  // The diagonal is never read.
  w = MatX::Ones(3, 3);
  w(0, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NO_THROW(validateCostMatrix(w));
}

TEST(TourCost, SumsTheArcsAndChecksThePermutation) {
  MatX w(3, 3);
  w << 0, 1, 2,  //
      4, 0, 8,   //
      16, 32, 0;
  EXPECT_DOUBLE_EQ(tourCost(w, {0, 1, 2}, TourKind::kOpen), 1 + 8);
  EXPECT_DOUBLE_EQ(tourCost(w, {0, 1, 2}, TourKind::kClosed), 1 + 8 + 16);
  EXPECT_DOUBLE_EQ(tourCost(w, {0, 2, 1}, TourKind::kClosed), 2 + 32 + 4);
  TAUEX_EXPECT_ERROR(tourCost(w, {0, 1}, TourKind::kOpen), ErrorCode::kInvalidArgument, "order");
  TAUEX_EXPECT_ERROR(tourCost(w, {1, 0, 2}, TourKind::kOpen), ErrorCode::kInvalidArgument,
                     "order[0]");
  TAUEX_EXPECT_ERROR(tourCost(w, {0, 2, 2}, TourKind::kOpen), ErrorCode::kInvalidArgument,
                     "order[2]");
  TAUEX_EXPECT_ERROR(tourCost(w, {0, 1, 3}, TourKind::kOpen), ErrorCode::kInvalidArgument,
                     "order[2]");
}

TEST(IsSymmetric, UsesARelativeTolerance) {
  Rng rng(3);
  MatX w = metricInstance(rng, 6, 2);
  EXPECT_TRUE(isSymmetric(w));
  w(1, 4) *= 1.0 + 1e-12;
  EXPECT_TRUE(isSymmetric(w));
  w(1, 4) += 1e-3;
  EXPECT_FALSE(isSymmetric(w));
  EXPECT_TRUE(isSymmetric(w, 1e-2));
  EXPECT_FALSE(isSymmetric(MatX::Zero(2, 3)));
}

TEST(HeldKarp, EqualsBruteForceEnumeration) {
  Rng rng(11);
  for (std::size_t n = 1; n <= 8; ++n) {
    for (int instance = 0; instance < 20; ++instance) {
      const MatX w =
          instance % 2 == 0 ? uniformAsymmetricInstance(rng, n) : metricInstance(rng, n, 3);
      for (const TourKind kind : {TourKind::kOpen, TourKind::kClosed}) {
        const Tour tour = heldKarpTour(w, kind);
        ASSERT_TRUE(isTourFromZero(tour.order, n));
        EXPECT_TRUE(tour.optimal);
        EXPECT_NEAR(tour.cost, bruteForceOptimum(w, kind), 1e-12) << "n = " << n;
        EXPECT_NEAR(tour.cost, tourCost(w, tour.order, kind), 1e-12);
      }
    }
  }
}

TEST(HeldKarp, OpenPathEqualsClosedTourWithFreeReturn) {
  Rng rng(12);
  for (int instance = 0; instance < 30; ++instance) {
    const MatX w = uniformAsymmetricInstance(rng, 4 + rng.below(10));
    MatX free_return = w;
    free_return.col(0).setZero();
    const double open = heldKarpTour(w, TourKind::kOpen).cost;
    EXPECT_NEAR(open, heldKarpTour(free_return, TourKind::kClosed).cost, 1e-12);
    EXPECT_LE(open, heldKarpTour(w, TourKind::kClosed).cost + 1e-12);
  }
}

TEST(HeldKarp, RejectsTooManyNodes) {
  const MatX w = MatX::Ones(kHeldKarpMaxNodes + 1, kHeldKarpMaxNodes + 1);
  TAUEX_EXPECT_ERROR(heldKarpTour(w, TourKind::kOpen), ErrorCode::kInvalidArgument, "w");
  TspOptions options;
  options.method = TspMethod::kHeldKarp;
  TAUEX_EXPECT_ERROR(solveTsp(w, options), ErrorCode::kInvalidParameter, "method");
  options = {};
  options.exact_max_nodes = kHeldKarpMaxNodes + 1;
  TAUEX_EXPECT_ERROR(solveTsp(w, options), ErrorCode::kInvalidParameter, "exact_max_nodes");
}

TEST(HeldKarp, SixteenNodesStillSolve) {
  Rng rng(13);
  const MatX w = uniformAsymmetricInstance(rng, kHeldKarpMaxNodes);
  const Tour tour = heldKarpTour(w, TourKind::kClosed);
  EXPECT_TRUE(isTourFromZero(tour.order, kHeldKarpMaxNodes));
  EXPECT_LE(tour.cost, asymmetricTour(w, TourKind::kClosed).cost + 1e-12);
}

TEST(Christofides, WithinThreeHalvesOfTheOptimumOnMetricInstances) {
  Rng rng(21);
  double sum_ratio = 0.0;
  double worst_ratio = 1.0;
  double sum_open = 0.0;
  double worst_open = 1.0;
  double sum_construction = 0.0;
  double worst_construction = 1.0;
  constexpr int kInstances = 200;
  for (int instance = 0; instance < kInstances; ++instance) {
    const std::size_t n = 4 + rng.below(9);
    const MatX w = metricInstance(rng, n, instance % 2 == 0 ? 2 : 6);
    const Tour closed = christofidesTour(w, TourKind::kClosed);
    ASSERT_TRUE(isTourFromZero(closed.order, n));
    EXPECT_EQ(closed.method, TspMethod::kChristofides);
    EXPECT_FALSE(closed.optimal);
    EXPECT_NEAR(closed.cost, tourCost(w, closed.order, TourKind::kClosed), 1e-12);
    const double optimum = heldKarpTour(w, TourKind::kClosed).cost;
    // The bound holds for LEMON's tour already; 2-opt and Or-opt only lower it.
    EXPECT_LE(closed.construction_cost, 1.5 * optimum + 1e-12) << instance;
    EXPECT_LE(closed.cost, closed.construction_cost + 1e-12);
    EXPECT_GE(closed.cost, optimum - 1e-12);
    sum_construction += closed.construction_cost / optimum;
    worst_construction = std::max(worst_construction, closed.construction_cost / optimum);
    sum_ratio += closed.cost / optimum;
    worst_ratio = std::max(worst_ratio, closed.cost / optimum);

    const Tour open = christofidesTour(w, TourKind::kOpen);
    ASSERT_TRUE(isTourFromZero(open.order, n));
    EXPECT_LE(open.cost, open.construction_cost + 1e-12);
    const double open_optimum = heldKarpTour(w, TourKind::kOpen).cost;
    EXPECT_GE(open.cost, open_optimum - 1e-12);
    sum_open += open.cost / open_optimum;
    worst_open = std::max(worst_open, open.cost / open_optimum);
  }
  std::cout << "christofides alone, closed: mean ratio " << sum_construction / kInstances
            << ", worst " << worst_construction << "\n";
  std::cout << "christofides + 2-opt, closed: mean ratio " << sum_ratio / kInstances << ", worst "
            << worst_ratio << "; open: mean " << sum_open / kInstances << ", worst " << worst_open
            << "\n";
  EXPECT_LE(worst_ratio, 1.5);
  EXPECT_LE(sum_open / kInstances, 1.1);
}

TEST(Christofides, RejectsAsymmetricCosts) {
  Rng rng(22);
  const MatX w = uniformAsymmetricInstance(rng, 6);
  TAUEX_EXPECT_ERROR(christofidesTour(w, TourKind::kClosed), ErrorCode::kInvalidArgument, "w");
  TspOptions options;
  options.method = TspMethod::kChristofides;
  TAUEX_EXPECT_ERROR(solveTsp(w, options), ErrorCode::kInvalidParameter, "method");
}

TEST(AsymmetricTour, NeverWorseThanItsConstructionAndCloseToTheOptimum) {
  Rng rng(31);
  for (const bool gravity_like : {false, true}) {
    for (const TourKind kind : {TourKind::kClosed, TourKind::kOpen}) {
      double sum_ratio = 0.0;
      double worst_ratio = 1.0;
      int optimal = 0;
      constexpr int kInstances = 200;
      for (int instance = 0; instance < kInstances; ++instance) {
        const std::size_t n = 5 + rng.below(8);
        const MatX w =
            gravity_like ? gravityLikeInstance(rng, n) : uniformAsymmetricInstance(rng, n);
        const Tour tour = asymmetricTour(w, kind);
        ASSERT_TRUE(isTourFromZero(tour.order, n));
        EXPECT_EQ(tour.method, TspMethod::kAsymmetric);
        EXPECT_NEAR(tour.cost, tourCost(w, tour.order, kind), 1e-12);
        EXPECT_LE(tour.cost, tour.construction_cost + 1e-12);
        // The construction is at least as good as the plain nearest neighbour from node 0.
        EXPECT_LE(tour.construction_cost, tourCost(w, nearestNeighbourTour(w, 0), kind) + 1e-12);
        const double optimum = heldKarpTour(w, kind).cost;
        ASSERT_GE(tour.cost, optimum - 1e-12);
        const double ratio = tour.cost / optimum;
        sum_ratio += ratio;
        worst_ratio = std::max(worst_ratio, ratio);
        optimal += ratio < 1.0 + 1e-9 ? 1 : 0;
      }
      std::cout << "asymmetric heuristic, " << (gravity_like ? "gravity-like" : "uniform")
                << (kind == TourKind::kOpen ? " open" : " closed") << ": mean ratio "
                << sum_ratio / kInstances << ", worst " << worst_ratio << ", optimal " << optimal
                << "/" << kInstances << "\n";
      // Measured: mean ≤ 1.006, worst ≤ 1.34 (uniform closed); the bounds leave room.
      EXPECT_LE(sum_ratio / kInstances, 1.1);
      EXPECT_LE(worst_ratio, 1.5);
    }
  }
}

TEST(AsymmetricTour, OpenPathEqualsClosedTourWithFreeReturn) {
  Rng rng(32);
  for (int instance = 0; instance < 30; ++instance) {
    const MatX w = uniformAsymmetricInstance(rng, 20 + rng.below(20));
    MatX free_return = w;
    free_return.col(0).setZero();
    const Tour open = asymmetricTour(w, TourKind::kOpen);
    EXPECT_NEAR(open.cost, tourCost(free_return, open.order, TourKind::kClosed), 1e-12);
  }
}

TEST(SolveTsp, ChoosesTheMethodBySizeAndSymmetry) {
  Rng rng(41);
  EXPECT_EQ(solveTsp(metricInstance(rng, 12, 6)).method, TspMethod::kHeldKarp);
  EXPECT_EQ(solveTsp(uniformAsymmetricInstance(rng, 12)).method, TspMethod::kHeldKarp);
  EXPECT_EQ(solveTsp(metricInstance(rng, 13, 6)).method, TspMethod::kChristofides);
  EXPECT_EQ(solveTsp(uniformAsymmetricInstance(rng, 13)).method, TspMethod::kAsymmetric);
  TspOptions options;
  options.exact_max_nodes = 4;
  EXPECT_EQ(solveTsp(gravityLikeInstance(rng, 8), options).method, TspMethod::kAsymmetric);
  options.method = TspMethod::kAsymmetric;
  EXPECT_EQ(solveTsp(metricInstance(rng, 3, 2), options).method, TspMethod::kAsymmetric);
  EXPECT_STREQ(tspMethodName(TspMethod::kHeldKarp), "held_karp");
}

TEST(SolveTsp, SymmetryToleranceReachesChristofides) {
  Rng rng(42);
  MatX w = metricInstance(rng, 14, 6);
  w(3, 5) *= 1.0 + 1e-6;
  TspOptions options;
  EXPECT_EQ(solveTsp(w, options).method, TspMethod::kAsymmetric);
  options.symmetry_tolerance = 1e-4;
  const Tour tour = solveTsp(w, options);
  EXPECT_EQ(tour.method, TspMethod::kChristofides);
  EXPECT_NEAR(tour.cost, tourCost(w, tour.order, TourKind::kOpen), 1e-12);
  options.method = TspMethod::kChristofides;
  EXPECT_NO_THROW(solveTsp(w, options));
  options.symmetry_tolerance = -1.0;
  TAUEX_EXPECT_ERROR(solveTsp(w, options), ErrorCode::kInvalidParameter, "symmetry_tolerance");
  options.symmetry_tolerance = std::numeric_limits<double>::quiet_NaN();
  TAUEX_EXPECT_ERROR(solveTsp(w, options), ErrorCode::kInvalidParameter, "symmetry_tolerance");
}

TEST(SolveTsp, TinyInstancesWithEveryMethod) {
  for (const TspMethod method :
       {TspMethod::kHeldKarp, TspMethod::kChristofides, TspMethod::kAsymmetric, TspMethod::kAuto}) {
    TspOptions options;
    options.method = method;
    for (const TourKind kind : {TourKind::kOpen, TourKind::kClosed}) {
      options.kind = kind;
      const Tour one = solveTsp(MatX::Zero(1, 1), options);
      EXPECT_EQ(one.order, (std::vector<std::size_t>{0}));
      EXPECT_EQ(one.cost, 0.0);
      MatX w(2, 2);
      w << 0, 3, 3, 0;
      const Tour two = solveTsp(w, options);
      EXPECT_EQ(two.order, (std::vector<std::size_t>{0, 1}));
      EXPECT_DOUBLE_EQ(two.cost, kind == TourKind::kOpen ? 3.0 : 6.0);
    }
  }
}

TEST(SolveTsp, LargeInstancesGiveValidDeterministicTours) {
  Rng rng(51);
  for (const std::size_t n : {50u, 120u}) {
    const MatX sym = metricInstance(rng, n, 6);
    const MatX asym = gravityLikeInstance(rng, n);
    for (const MatX* w : {&sym, &asym}) {
      const Tour a = solveTsp(*w);
      const Tour b = solveTsp(*w);
      ASSERT_TRUE(isTourFromZero(a.order, n));
      EXPECT_EQ(a.order, b.order);
      EXPECT_LE(a.cost, a.construction_cost + 1e-12);
      EXPECT_LE(a.cost, tourCost(*w, nearestNeighbourTour(*w, 0), TourKind::kOpen) + 1e-12);
    }
  }
}

}  // namespace
}  // namespace tauex::coverage
