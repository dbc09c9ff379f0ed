#include "tauex/map/dense_grid.hpp"

#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "tauex/core/random.hpp"

namespace tauex::map {
namespace {

DenseGrid grid() {
  // 20 × 15 × 10 cells of 0.1 m from (-1, -0.5, 0); the box cuts the last x cells in half.
  return DenseGrid({32758, 32763, 32768}, {20, 15, 10}, 0.1, Vec3(-1, -0.5, 0),
                   Vec3(0.95, 1.0, 1.0));
}

TEST(DenseGridTest, GeometryFollowsOctomapKeys) {
  const DenseGrid g = grid();
  EXPECT_TRUE(g.origin().isApprox(Vec3(-1.0, -0.5, 0.0)));
  CellIndex c;
  ASSERT_TRUE(g.cellOf(Vec3(-0.95, -0.45, 0.05), c));
  EXPECT_EQ(c.x, 0);
  EXPECT_EQ(c.z, 0);
  EXPECT_FALSE(g.cellOf(Vec3(1.01, 0, 0.5), c));
  const auto k = g.key({3, 4, 5});
  EXPECT_EQ(k[0], 32761);
  CellIndex back;
  const std::uint16_t key[3] = {k[0], k[1], k[2]};
  ASSERT_TRUE(g.cellOfKey(key, back));
  EXPECT_EQ(back.y, 4);
  EXPECT_EQ(g.unravel(g.linear(7, 8, 9)).y, 8);
  // Clipped border cells: volumes add up to the box.
  double total = 0;
  for (int i = 0; i < g.numCells(); ++i) total += g.cellVolume(i);
  EXPECT_NEAR(total, 1.95 * 1.5 * 1.0, 1e-12);
  EXPECT_NEAR(g.volume(VoxelState::kUnknown), total, 1e-12);
  EXPECT_TRUE(g.blocked(-1, 0, 0));
  EXPECT_TRUE(g.blocked(0, 0, 0));  // unknown blocks
}

TEST(DenseGridTest, SetKeepsVolumes) {
  DenseGrid g = grid();
  g.set(g.linear(19, 0, 0), VoxelState::kFree);
  g.set(g.linear(1, 0, 0), VoxelState::kOccupied);
  g.set(g.linear(1, 0, 0), VoxelState::kOccupied);
  EXPECT_NEAR(g.volume(VoxelState::kFree), 0.05 * 0.1 * 0.1, 1e-15);
  EXPECT_NEAR(g.volume(VoxelState::kOccupied), 0.001, 1e-15);
  EXPECT_NEAR(g.volume(VoxelState::kUnknown) + g.volume(VoxelState::kFree) +
                  g.volume(VoxelState::kOccupied),
              1.95 * 1.5, 1e-12);
  EXPECT_FALSE(g.blocked(19, 0, 0));
}

TEST(DenseGridTest, TraversalVisitsTheCellsAlongTheRayInOrder) {
  const DenseGrid g = grid();
  Rng rng(7);
  for (int trial = 0; trial < 500; ++trial) {
    const Vec3 o(rng.uniform(-1.5, 1.5), rng.uniform(-1, 1.5), rng.uniform(-0.5, 1.5));
    const Vec3 d(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    const double t1 = rng.uniform(0.1, 3.0);
    double covered = 0;
    double last_out = -1;
    CellIndex prev{-5, -5, -5};
    g.traverse(o, d, 0.0, t1, [&](int li, double t_in, double t_out) {
      EXPECT_LE(t_in, t_out + 1e-12);
      if (last_out >= 0) {
        EXPECT_NEAR(t_in, last_out, 1e-9);
      }
      last_out = t_out;
      covered += t_out - t_in;
      const CellIndex c = g.unravel(li);
      // The midpoint of the interval lies in the cell (up to rounding on the faces).
      const Vec3 lo = g.cellCenter(c) - Vec3::Constant(0.05 + 1e-9);
      const Vec3 mid = o + 0.5 * (t_in + t_out) * d;
      EXPECT_TRUE((mid.array() >= lo.array()).all() &&
                  (mid.array() <= (lo + Vec3::Constant(0.1 + 2e-9)).array()).all());
      if (prev.x > -5) {
        EXPECT_EQ(std::abs(c.x - prev.x) + std::abs(c.y - prev.y) + std::abs(c.z - prev.z), 1);
      }
      prev = c;
      return true;
    });
    // The covered length equals the part of [0, t1] inside the grid box (slab clipping).
    double a = 0, b = t1;
    const Vec3 hi = g.extent();
    for (int k = 0; k < 3; ++k) {
      double ta = (g.origin()[k] - o[k]) / d[k], tb = (hi[k] - o[k]) / d[k];
      if (ta > tb) std::swap(ta, tb);
      a = std::max(a, ta);
      b = std::min(b, tb);
    }
    EXPECT_NEAR(covered, std::max(0.0, b - a), 1e-9);
  }
}

TEST(DenseGridTest, InterleavedRaysVisitEachRaysCellsAsOneRayAtATime) {
  // Up to 8 rays at once: per ray the same cells and the same depths, to the last bit, as
  // DenseGrid::traverse, also when some rays are stopped early and others miss the grid.
  const DenseGrid g = grid();
  const std::array<int, 3> size = {g.size(0), g.size(1), g.size(2)};
  using Visit = std::tuple<int, double, double>;
  Rng rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    const Vec3 o(rng.uniform(-1.5, 1.5), rng.uniform(-1, 1.5), rng.uniform(-0.5, 1.5));
    const int count = 1 + trial % 8;
    const double t1 = rng.uniform(0.1, 3.0);
    Vec3 d[8];
    std::vector<Visit> one[8], many[8];
    std::size_t stop_after[8];
    for (int k = 0; k < count; ++k) {
      d[k] = Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
      if (k == 3) d[k][1] = 0.0;  // parallel to a face
      stop_after[k] = k % 3 == 0 ? 4 : 1000;
      g.traverse(o, d[k], 0.0, t1, [&](int li, double a, double b) {
        one[k].emplace_back(li, a, b);
        return one[k].size() < stop_after[k];
      });
    }
    traverseGridRays<8>(g.origin(), g.resolution(), size, o, d, count, t1,
                        [&](int k, int li, double a, double b) {
                          EXPECT_LT(k, count);
                          many[k].emplace_back(li, a, b);
                          return many[k].size() < stop_after[k];
                        });
    for (int k = 0; k < count; ++k) EXPECT_EQ(many[k], one[k]) << "trial " << trial << " ray " << k;
  }
}

TEST(DenseGridTest, TraversalStopsWhenAsked) {
  const DenseGrid g = grid();
  int visited = 0;
  const bool completed =
      g.traverse(Vec3(-0.95, 0.05, 0.05), Vec3(1, 0, 0), 0.0, 10.0, [&](int, double, double) {
        return ++visited < 3;
      });
  EXPECT_FALSE(completed);
  EXPECT_EQ(visited, 3);
}

}  // namespace
}  // namespace tauex::map
