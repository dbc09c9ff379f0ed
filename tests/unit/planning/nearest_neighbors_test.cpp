#include "tauex/planning/nearest_neighbors.hpp"

#include <algorithm>
#include <limits>

#include <gtest/gtest.h>

#include "tauex/core/random.hpp"
#include "testing/matchers.hpp"

namespace tauex::planning {
namespace {

VecX randomPoint(Rng& rng, int d) {
  VecX p(d);
  for (int i = 0; i < d; ++i) p[i] = rng.uniform(-3, 3);
  return p;
}

TEST(NearestNeighborsTest, AgreesWithLinearScanWhileGrowing) {
  Rng rng(1);
  NearestNeighbors nn(6);
  std::vector<VecX> points;
  std::vector<std::pair<std::size_t, double>> out;
  for (int n = 0; n < 700; ++n) {
    points.push_back(randomPoint(rng, 6));
    EXPECT_EQ(nn.add(points.back()), static_cast<std::size_t>(n));
    if (n % 7 != 0) continue;
    const VecX q = randomPoint(rng, 6);
    std::vector<std::pair<double, std::size_t>> brute;
    for (std::size_t i = 0; i < points.size(); ++i) brute.emplace_back((points[i] - q).norm(), i);
    std::sort(brute.begin(), brute.end());
    EXPECT_EQ(nn.nearest(q), brute[0].second);

    nn.nearestK(q, 5, out);
    ASSERT_EQ(out.size(), std::min<std::size_t>(5, points.size()));
    for (std::size_t k = 0; k < out.size(); ++k) {
      EXPECT_EQ(out[k].first, brute[k].second);
      EXPECT_NEAR(out[k].second, brute[k].first, 1e-12);
    }

    const double r = 2.5;
    nn.withinRadius(q, r, out);
    std::size_t expected = 0;
    while (expected < brute.size() && brute[expected].first < r) ++expected;
    ASSERT_EQ(out.size(), expected);
    for (std::size_t k = 0; k < out.size(); ++k) EXPECT_EQ(out[k].first, brute[k].second);

    // The squared distances the searches compare are squaredDistance's, bit for bit.
    const std::vector<std::pair<std::size_t, double>> sorted = out;
    nn.withinRadiusSquared(q, r, out);
    ASSERT_EQ(out.size(), sorted.size());
    for (const auto& [i, d2] : out) EXPECT_EQ(d2, nn.squaredDistance(q, i));
    NearestNeighbors::sortByDistance(out);
    EXPECT_EQ(out, sorted);
    double d2_first = 0.0, d2_second = 0.0;
    EXPECT_EQ(nn.nearestTwo(q, d2_first, d2_second), brute[0].second);
    EXPECT_EQ(d2_first, nn.squaredDistance(q, brute[0].second));
    if (points.size() > 1) {
      EXPECT_EQ(d2_second, nn.squaredDistance(q, brute[1].second));
    } else {
      EXPECT_EQ(d2_second, std::numeric_limits<double>::infinity());
    }
  }
  EXPECT_EQ(nn.size(), points.size());
  EXPECT_TRUE(testing::matricesNear(VecX(nn.point(123)), points[123], 0.0));
}

TEST(NearestNeighborsTest, ClearEmpties) {
  NearestNeighbors nn(2);
  nn.add(VecX::Zero(2));
  nn.clear();
  EXPECT_EQ(nn.size(), 0u);
  std::vector<std::pair<std::size_t, double>> out;
  nn.withinRadius(VecX::Zero(2), 1.0, out);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(nn.add(VecX::Ones(2)), 0u);
  EXPECT_EQ(nn.nearest(VecX::Zero(2)), 0u);
}

TEST(NearestNeighborsTest, BadInputIsAnError) {
  TAUEX_EXPECT_ERROR(NearestNeighbors(0), ErrorCode::kInvalidArgument, "dimension");
  NearestNeighbors nn(3);
  TAUEX_EXPECT_ERROR(nn.add(VecX::Zero(2)), ErrorCode::kInvalidArgument, "point");
}

}  // namespace
}  // namespace tauex::planning
