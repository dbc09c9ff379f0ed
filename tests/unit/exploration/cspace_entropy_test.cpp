#include "tauex/exploration/cspace_entropy.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>

#include <gtest/gtest.h>

#include "tauex/io/catalog.hpp"
#include "tauex/robot/collision_geometry.hpp"
#include "tauex/session/map_validity_checker.hpp"
#include "testing/exploration_fixtures.hpp"
#include "testing/matchers.hpp"

namespace tauex::exploration {
namespace {

// H(p) by hand for the values the tests use.
double h(double p) {
  return -(p * std::log2(p) + (1 - p) * std::log2(1 - p));
}

TEST(BinaryEntropy, KnownValues) {
  EXPECT_DOUBLE_EQ(binaryEntropy(0.5), 1.0);
  EXPECT_DOUBLE_EQ(binaryEntropy(0.0), 0.0);
  EXPECT_DOUBLE_EQ(binaryEntropy(1.0), 0.0);
  // H(1/8) = 3/8 + 7/8·log2(8/7).
  EXPECT_NEAR(binaryEntropy(0.125), 0.375 + 0.875 * std::log2(8.0 / 7.0), 1e-15);
  EXPECT_DOUBLE_EQ(binaryEntropy(0.25), binaryEntropy(0.75));
}

TEST(ConfigurationEntropyReduction, ByHand) {
  // One unknown cell, seen: P(free) goes from 1/2 to certainty, a whole bit.
  EXPECT_DOUBLE_EQ(configurationEntropyReduction(1, 1, 0.5), 1.0);
  // Nothing seen, nothing learnt.
  EXPECT_DOUBLE_EQ(configurationEntropyReduction(3, 0, 0.5), 0.0);
  // Two unknown cells, one seen: H(1/4) − 1/2·H(1/2).
  EXPECT_NEAR(configurationEntropyReduction(2, 1, 0.5), h(0.25) - 0.5, 1e-15);
  // Three unknown, two seen: a = 1/4, b = 1/2: H(1/8) − 1/4.
  EXPECT_NEAR(configurationEntropyReduction(3, 2, 0.5), h(0.125) - 0.25, 1e-15);
  // Another prior: p0 = 0.1, u = 4, s = 4: everything becomes known, ER = H(0.9^4).
  EXPECT_NEAR(configurationEntropyReduction(4, 4, 0.1), h(std::pow(0.9, 4)), 1e-14);
  // Never negative, never more than the entropy before.
  for (int u = 1; u <= 30; ++u) {
    for (int s = 0; s <= u; ++s) {
      const double er = configurationEntropyReduction(u, s, 0.2);
      EXPECT_GE(er, 0.0);
      EXPECT_LE(er, h(std::pow(0.8, u)) + 1e-15);
    }
  }
  TAUEX_EXPECT_ERROR(configurationEntropyReduction(2, 3, 0.5), ErrorCode::kInvalidArgument, "seen");
  TAUEX_EXPECT_ERROR(configurationEntropyReduction(2, 1, 1.0), ErrorCode::kInvalidArgument,
                     "occupancy_prior");
}

class CSpaceEntropyTest : public ::testing::Test {
 protected:
  io::Catalog catalog_ = io::Catalog::load(testing::scenesDir());
  std::shared_ptr<const robot::RobotModel> robot_ = catalog_.robot("arm6");
  Pose X_WB_ = Pose::Identity();
  // A 2.4 m cube at 0.04 m around the shoulder, every cell free.
  map::DenseGrid grid_;

  void SetUp() override {
    X_WB_.translation() = Vec3(0, 0, 1.2);
    const auto k = static_cast<std::uint16_t>(32768 - 30);
    grid_ = map::DenseGrid({k, k, 32768}, {60, 60, 60}, 0.04, Vec3(-1.2, -1.2, 0.0),
                           Vec3(1.2, 1.2, 2.4));
    for (int i = 0; i < grid_.numCells(); ++i) grid_.set(i, VoxelState::kFree);
  }

  // The arm hanging down, and reaching forward.
  std::vector<VecX> samples() const {
    VecX down = VecX::Zero(robot_->dof());
    VecX forward = down;
    forward[1] = 1.5;
    forward[3] = 0.3;
    return {down, forward};
  }
};

TEST_F(CSpaceEntropyTest, BodyCellsAreTheCellsTheCapsulesMeet) {
  const CSpaceEntropy e(robot_, X_WB_, grid_, samples(), 0.5);
  ASSERT_EQ(e.size(), 2u);
  std::vector<robot::WorldCapsule> caps;
  robot::worldCapsules(*robot_, X_WB_, e.sample(0), caps);
  const std::vector<int>& cells = e.bodyCells(0);
  ASSERT_FALSE(cells.empty());
  EXPECT_TRUE(std::is_sorted(cells.begin(), cells.end()));
  auto meets = [&](int linear) {
    const map::CellIndex c = grid_.unravel(linear);
    const Vec3 lo = grid_.origin() + grid_.resolution() * Vec3(c.x, c.y, c.z);
    const Vec3 hi = lo + Vec3::Constant(grid_.resolution());
    for (const auto& cap : caps) {
      if (session::segmentBoxDistanceSquared(cap.p0, cap.p1, lo, hi) <= cap.radius * cap.radius) {
        return true;
      }
    }
    return false;
  };
  int met = 0;
  for (int i = 0; i < grid_.numCells(); ++i) {
    const bool listed = std::binary_search(cells.begin(), cells.end(), i);
    EXPECT_EQ(listed, meets(i)) << "cell " << i;
    met += listed ? 1 : 0;
  }
  EXPECT_EQ(static_cast<std::size_t>(met), cells.size());

  // The same rule as the map's validity checker: one of those cells unknown blocks q.
  map::DenseGrid g = grid_;
  EXPECT_TRUE(session::MapValidityChecker(robot_, X_WB_, g).isValid(e.sample(0)));
  g.set(cells[cells.size() / 2], VoxelState::kUnknown);
  EXPECT_FALSE(session::MapValidityChecker(robot_, X_WB_, g).isValid(e.sample(0)));
}

TEST_F(CSpaceEntropyTest, EntropyAndExpectedReductionOfASmallCaseByHand) {
  CSpaceEntropy e(robot_, X_WB_, grid_, samples(), 0.5);
  // Every cell known free: both configurations are certainly free, no entropy at all.
  EXPECT_EQ(e.unknownCells(0), 0);
  EXPECT_DOUBLE_EQ(e.freeProbability(0), 1.0);
  EXPECT_DOUBLE_EQ(e.entropy(), 0.0);

  // Three cells of the hanging arm only (the hand) unknown; one cell of the reaching arm only
  // occupied.
  const std::vector<int>& down = e.bodyCells(0);
  const std::vector<int>& fwd = e.bodyCells(1);
  std::vector<int> only_down, only_fwd;
  std::set_difference(down.begin(), down.end(), fwd.begin(), fwd.end(),
                      std::back_inserter(only_down));
  std::set_difference(fwd.begin(), fwd.end(), down.begin(), down.end(),
                      std::back_inserter(only_fwd));
  ASSERT_GE(only_down.size(), 3u);
  ASSERT_GE(only_fwd.size(), 1u);
  map::DenseGrid g = grid_;
  const std::vector<int> unknown = {only_down[0], only_down[1], only_down.back()};
  for (const int c : unknown) g.set(c, VoxelState::kUnknown);
  g.set(only_fwd.back(), VoxelState::kOccupied);
  e.update(g);

  EXPECT_EQ(e.unknownCells(0), 3);
  EXPECT_DOUBLE_EQ(e.freeProbability(0), 0.125);
  EXPECT_EQ(e.unknownCells(1), -1);  // meets an occupied cell: blocked for sure
  EXPECT_DOUBLE_EQ(e.freeProbability(1), 0.0);
  EXPECT_NEAR(e.entropy(), h(0.125), 1e-15);

  // A scan that observes two of the three unknown cells (and cells nobody cares about):
  // a = 1/4, b = 1/2, ER = H(1/8) − 1/4·H(1/2).
  const std::vector<int> observed = {unknown[2], only_fwd.back(), unknown[0], 0};
  EXPECT_NEAR(e.expectedReduction(observed), h(0.125) - 0.25, 1e-15);
  // All three: the whole entropy.
  EXPECT_NEAR(e.expectedReduction(unknown), h(0.125), 1e-15);
  EXPECT_DOUBLE_EQ(e.expectedReduction({}), 0.0);

  // Another prior changes the figures as the formula says: p0 = 0.2.
  CSpaceEntropy e2(robot_, X_WB_, g, samples(), 0.2);
  EXPECT_NEAR(e2.entropy(), h(std::pow(0.8, 3)), 1e-15);
  EXPECT_NEAR(e2.expectedReduction({unknown[1]}), h(std::pow(0.8, 3)) - 0.8 * h(std::pow(0.8, 2)),
              1e-15);
}

TEST_F(CSpaceEntropyTest, CellsTheBodyCoversWhereItStandsAreNoObstacle) {
  CSpaceEntropy h(robot_, X_WB_, grid_, samples(), 0.5);
  // A cell that every configuration's body meets (the base link's), seen occupied: the map's
  // view of the robot itself.
  std::vector<int> common;
  std::set_intersection(h.bodyCells(0).begin(), h.bodyCells(0).end(), h.bodyCells(1).begin(),
                        h.bodyCells(1).end(), std::back_inserter(common));
  ASSERT_FALSE(common.empty());
  grid_.set(common.front(), VoxelState::kOccupied);
  // One unknown cell that only the forward arm's body meets.
  const auto forward_only = std::find_if(h.bodyCells(1).begin(), h.bodyCells(1).end(), [&](int c) {
    return !std::binary_search(h.bodyCells(0).begin(), h.bodyCells(0).end(), c);
  });
  ASSERT_NE(forward_only, h.bodyCells(1).end());
  grid_.set(*forward_only, VoxelState::kUnknown);

  // Without the planner's view, the robot's own cell blocks every sample.
  h.update(grid_);
  EXPECT_EQ(h.unknownCells(0), -1);
  EXPECT_EQ(h.unknownCells(1), -1);
  EXPECT_EQ(h.entropy(), 0.0);
  // With the checker of the robot standing hanging down, that cell is free, as for the planner.
  const session::MapValidityChecker standing(robot_, X_WB_, grid_, samples()[0]);
  ASSERT_GT(standing.selfFilteredCells(), 0);
  h.update(grid_, &standing);
  EXPECT_EQ(h.unknownCells(0), 0);
  EXPECT_EQ(h.unknownCells(1), 1);
  EXPECT_DOUBLE_EQ(h.entropy(), 1.0);  // the forward arm free with probability 1/2
  EXPECT_DOUBLE_EQ(h.expectedReduction({*forward_only}), 1.0);
  // A checker without self-filtering blocks it again.
  const session::MapValidityChecker plain(robot_, X_WB_, grid_);
  h.update(grid_, &plain);
  EXPECT_EQ(h.unknownCells(0), -1);
  EXPECT_EQ(h.entropy(), 0.0);
}

TEST_F(CSpaceEntropyTest, ConfigurationsLeavingTheGridAreBlocked) {
  // A grid of 0.4 m around the shoulder: the hanging arm (0.7 m long) leaves it.
  const auto k = static_cast<std::uint16_t>(32768 - 5);
  map::DenseGrid small({k, k, static_cast<std::uint16_t>(32768 + 25)}, {10, 10, 10}, 0.04,
                       Vec3(-0.2, -0.2, 1.0), Vec3(0.2, 0.2, 1.4));
  const CSpaceEntropy outside(robot_, X_WB_, small, samples(), 0.5);
  EXPECT_TRUE(outside.bodyCells(0).empty());
  EXPECT_EQ(outside.unknownCells(0), -1);
  EXPECT_DOUBLE_EQ(outside.entropy(), 0.0);
  TAUEX_EXPECT_ERROR(CSpaceEntropy(robot_, X_WB_, grid_, {VecX::Zero(2)}, 0.5),
                     ErrorCode::kInvalidArgument, "samples");
  TAUEX_EXPECT_ERROR(CSpaceEntropy(robot_, X_WB_, grid_, samples(), 0.0),
                     ErrorCode::kInvalidArgument, "occupancy_prior");
}

}  // namespace
}  // namespace tauex::exploration
