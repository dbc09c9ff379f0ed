#include "tauex/sensor/gain_bound.hpp"

#include <cmath>
#include <memory>
#include <utility>

#include <gtest/gtest.h>

#include "tauex/io/catalog.hpp"
#include "tauex/map/occupancy_map.hpp"
#include "tauex/robot/arm_pose.hpp"
#include "tauex/sensor/gain_predictor.hpp"
#include "tauex/sensor/range_sensor.hpp"
#include "testing/matchers.hpp"

namespace tauex::sensor {
namespace {

class GainBoundTest : public ::testing::Test {
 protected:
  io::Catalog catalog_ = io::Catalog::load(testing::scenesDir());
  std::shared_ptr<const robot::RobotModel> model_ = catalog_.robot("arm6");

  VecX randomQ(Rng& rng) const {
    VecX q(model_->dof());
    for (int j = 0; j < model_->dof(); ++j) {
      q[j] = rng.uniform(model_->lowerLimits()[j], model_->upperLimits()[j]);
    }
    return q;
  }
};

TEST_F(GainBoundTest, BlocksFlagExactlyTheBlocksWithUnknownCellsAndWhatTheyHold) {
  const geometry::Scene& scene = *catalog_.scene("E1").scene;
  map::OccupancyMap m(mapConfigFor(scene));
  const RangeSensor sensor(model_, std::make_shared<SceneRayCaster>(scene), scene.X_WB);
  m.integrateScan(sensor.scan(model_->home()));
  const map::DenseGrid& g = m.grid();
  for (const int block : {1, 3, 4}) {
    const UnknownBlocks blocks(g, block);
    EXPECT_FALSE(blocks.empty());
    EXPECT_DOUBLE_EQ(blocks.resolution(), block * g.resolution());
    for (int a = 0; a < 3; ++a) {
      EXPECT_EQ(blocks.size()[static_cast<std::size_t>(a)], (g.size(a) + block - 1) / block);
    }
    std::vector<int> expected(
        static_cast<std::size_t>(blocks.size()[0] * blocks.size()[1] * blocks.size()[2]), 0);
    std::vector<int> contents(expected.size(), 0);
    for (int i = 0; i < g.numCells(); ++i) {
      const map::CellIndex c = g.unravel(i);
      const auto b = static_cast<std::size_t>(
          c.x / block + blocks.size()[0] * (c.y / block + blocks.size()[1] * (c.z / block)));
      const VoxelState s = g.state(i);
      contents[b] |= s == VoxelState::kUnknown    ? UnknownBlocks::kHoldsUnknown
                     : s == VoxelState::kOccupied ? UnknownBlocks::kHoldsOccupied
                                                  : UnknownBlocks::kHoldsFree;
      if (s == VoxelState::kUnknown) expected[b] = 1;
    }
    for (std::size_t b = 0; b < expected.size(); ++b) {
      ASSERT_EQ(blocks.unknown(static_cast<int>(b)), expected[b] != 0) << "block " << b;
      ASSERT_EQ(blocks.contents(static_cast<int>(b)), contents[b]) << "block " << b;
    }
  }
  TAUEX_EXPECT_ERROR(UnknownBlocks(g, 0), ErrorCode::kInvalidArgument, "block");
}

TEST_F(GainBoundTest, UpperBoundHoldsOnMapsOfARun) {
  // Maps after 0, 1, 4 and 10 scans of E1, random configurations: the bounds are never below
  // the prediction, the coarse one never above the pattern bound, and equal to it in an
  // all-unknown map.
  const geometry::Scene& scene = *catalog_.scene("E1").scene;
  const RangeSensor sensor(model_, std::make_shared<SceneRayCaster>(scene), scene.X_WB);
  const GainPredictor predictor(model_, scene.X_WB);
  map::OccupancyMap m(mapConfigFor(scene));
  Rng rng(3);
  int scans = 0, tighter = 0, as_bare = 0, trials = 0;
  for (const int target : {0, 1, 4, 10}) {
    while (scans < target) {
      m.integrateScan(sensor.scan(randomQ(rng)));
      ++scans;
    }
    for (const int block : {1, 4}) {
      const UnknownBlocks blocks(m.grid(), block);
      for (int trial = 0; trial < 150; ++trial) {
        robot::ArmPose pose;
        robot::poseArm(*model_, scene.X_WB, randomQ(rng), pose);
        const double v = predictor.predict(m.grid(), pose.X_WS, pose.capsules);
        const double bound = predictor.upperBound(blocks, pose.X_WS);
        ASSERT_GE(bound * (1 + 1e-12) + 1e-15, v) << scans << " scans, block " << block;
        ASSERT_LE(bound, predictor.patternBound() * (1 + 1e-12));
        if (bound < 0.9 * predictor.patternBound()) ++tighter;
        // The occlusion-aware bound: never below the prediction; without the robot's links it
        // is the prediction up to rounding, unless a ray only grazes an occupied cell.
        const double occluded = predictor.occlusionBound(m.grid(), blocks, pose.X_WS);
        ASSERT_GE(occluded * (1 + 1e-12) + 1e-15, v) << scans << " scans, block " << block;
        const double bare = predictor.predict(m.grid(), pose.X_WS, {});
        ASSERT_GE(occluded * (1 + 1e-12) + 1e-15, bare);
        if (std::abs(occluded - bare) <= 1e-9 * predictor.patternBound()) ++as_bare;
        // Stopped early against a threshold, a bound falls on the same side of it as the whole
        // bound: at or above it when the whole bound reaches it, else at or above the whole bound.
        for (const double f : {0.05, 0.5, 0.95}) {
          const double enough = f * predictor.patternBound();
          for (const auto& [partial, whole] :
               {std::pair{predictor.upperBound(blocks, pose.X_WS, enough), bound},
                std::pair{predictor.occlusionBound(m.grid(), blocks, pose.X_WS, enough),
                          occluded}}) {
            if (whole >= enough) {
              EXPECT_GE(partial, enough);
            } else {
              EXPECT_LT(partial, enough);
              EXPECT_GE(partial * (1 + 1e-12) + 1e-15, whole);
            }
          }
        }
        // Marched one ray at a time: the same bounds up to the order of the sums.
        GainPredictor::setFastBoundMarch(false);
        EXPECT_NEAR(predictor.upperBound(blocks, pose.X_WS), bound, 1e-12 * bound + 1e-15);
        EXPECT_NEAR(predictor.occlusionBound(m.grid(), blocks, pose.X_WS), occluded,
                    1e-12 * occluded + 1e-15);
        GainPredictor::setFastBoundMarch(true);
        ++trials;
      }
    }
  }
  EXPECT_GT(tighter, 100);  // the bound is informative once the map has content
  EXPECT_GT(as_bare, trials * 9 / 10);
  const double frustum = frustumVolume(model_->sensor(), 0.0, model_->sensor().max_range);
  EXPECT_NEAR(predictor.patternBound(), frustum, 1e-9 * frustum);
}

}  // namespace
}  // namespace tauex::sensor
