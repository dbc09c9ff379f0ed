#include "tauex/sensor/gain_predictor.hpp"

#include <algorithm>
#include <memory>
#include <thread>

#include <gtest/gtest.h>

#include "tauex/geometry/volume.hpp"
#include "tauex/io/catalog.hpp"
#include "tauex/map/occupancy_map.hpp"
#include "tauex/robot/kinematics.hpp"
#include "tauex/sensor/range_sensor.hpp"
#include "testing/matchers.hpp"

namespace tauex::sensor {
namespace {

class GainPredictorTest : public ::testing::Test {
 protected:
  io::Catalog catalog_ = io::Catalog::load(testing::scenesDir());
  std::shared_ptr<const robot::RobotModel> model_ = catalog_.robot("arm6");

  /// A 4 m cube all unknown, 0.04 m cells.
  static map::MapConfig bigUnknown() {
    map::MapConfig c;
    c.workspace_min = Vec3(-2, -2, -2);
    c.workspace_max = Vec3(2, 2, 2);
    return c;
  }
  /// The sensor at p looking along +x (image x = −y, image y = −z).
  static Pose lookingAlongX(const Vec3& p) {
    Mat3 r;
    r.col(0) = -Vec3::UnitY();
    r.col(1) = -Vec3::UnitZ();
    r.col(2) = Vec3::UnitX();
    Pose X = Pose::Identity();
    X.linear() = r;
    X.translation() = p;
    return X;
  }
};

TEST(StridedGainOptions, EveryStrideThRayAtLeastOneEachWay) {
  robot::SensorSpec spec;
  spec.rows = 48;
  spec.cols = 64;
  const GainOptions three = stridedGainOptions(spec, kDefaultGainStride);
  EXPECT_EQ(three.pattern_rows, 16);
  EXPECT_EQ(three.pattern_cols, 21);  // 64 / 3, rounded down
  const GainOptions one = stridedGainOptions(spec, 1);
  EXPECT_EQ(one.pattern_rows, 48);
  EXPECT_EQ(one.pattern_cols, 64);
  const GainOptions coarse = stridedGainOptions(spec, 50);
  EXPECT_EQ(coarse.pattern_rows, 1);
  EXPECT_EQ(coarse.pattern_cols, 1);
  TAUEX_EXPECT_ERROR(stridedGainOptions(spec, 0), ErrorCode::kInvalidArgument, "gain_stride");
}

TEST_F(GainPredictorTest, UnobstructedUnknownViewIsTheFrustumVolume) {
  const map::OccupancyMap m(bigUnknown());
  const double frustum = frustumVolume(model_->sensor(), 0, 1.5);
  for (const int n : {8, 16, 50}) {
    const GainPredictor p(model_, Pose::Identity(), {n, n});
    EXPECT_NEAR(p.patternBound(), frustum, 1e-9 * frustum);
    EXPECT_NEAR(p.predict(m.grid(), lookingAlongX(Vec3(-0.3, 0.01, 0.02)), {}), frustum,
                1e-9 * frustum);
  }
}

TEST_F(GainPredictorTest, KnownFreeSpaceCountsNothingAndOccupiedCellsHide) {
  map::MapConfig c = bigUnknown();
  c.safe_center = Vec3(0, 0, 0);
  c.safe_radius = 0.5;
  map::OccupancyMap m(c);
  const GainPredictor p(model_, Pose::Identity());
  const Pose X_WS = lookingAlongX(Vec3(0.0, 0.0, 0.0));
  // The free ball hides nothing but counts nothing. Reference: the continuous integral over
  // 200 × 200 sectors of the depths between the ball's surface and max range (the ball's
  // cells stair-step its surface by up to a cell).
  const RayPattern fine = rayPattern(model_->sensor(), 200, 200);
  auto beyondBall = [&](double far) {
    double v = 0;
    for (const Vec3& d : fine.directions) {
      v += fine.pixel_area * (std::pow(far, 3) - std::pow(0.5 / d.norm(), 3)) / 3;
    }
    return v;
  };
  EXPECT_NEAR(p.predict(m.grid(), X_WS, {}), beyondBall(1.5), 0.02 * beyondBall(1.5));
  // A wall of occupied cells filling x in [0.8, 0.84): only the frustum up to it is visible.
  std::vector<VoxelChange> wall;
  const map::DenseGrid& g = m.grid();
  for (int z = 0; z < g.size(2); ++z) {
    for (int y = 0; y < g.size(1); ++y) {
      const auto k = g.key({70, y, z});  // x index 70: [0.8, 0.84)
      VoxelChange ch;
      ch.key[0] = k[0];
      ch.key[1] = k[1];
      ch.key[2] = k[2];
      ch.state = VoxelState::kOccupied;
      wall.push_back(ch);
    }
  }
  m.applyChanges(wall);
  const double visible = beyondBall(0.8);
  EXPECT_NEAR(p.predict(m.grid(), X_WS, {}), visible, 0.05 * visible);
}

TEST_F(GainPredictorTest, OwnLinksHideTheirShadow) {
  const map::OccupancyMap m(bigUnknown());
  const GainPredictor p(model_, Pose::Identity(), {50, 50});
  const Pose X_WS = lookingAlongX(Vec3::Zero());
  // A ball of radius 0.1 m on the axis at 0.4 m: its shadow is a cone of half-angle
  // asin(0.25) from the ball to max range.
  robot::WorldCapsule ball{0, Vec3(0.4, 0, 0), Vec3(0.4, 0, 0), 0.1};
  // A capsule containing the sensor origin (its own housing) hides nothing.
  robot::WorldCapsule housing{1, Vec3(-0.1, 0, 0), Vec3(0.01, 0, 0), 0.05};
  const double open = p.predict(m.grid(), X_WS, {housing});
  EXPECT_NEAR(open, frustumVolume(model_->sensor(), 0, 1.5), 1e-9);
  const double hidden = open - p.predict(m.grid(), X_WS, {ball, housing});
  const double half_angle = std::asin(0.25);
  const double solid = 2 * M_PI * (1 - std::cos(half_angle));
  const double d0 = 0.4 * std::cos(half_angle);  // tangent points' depth, roughly
  const double shadow = solid / 3 * (std::pow(1.5, 3) - std::pow(d0, 3));
  EXPECT_NEAR(hidden, shadow, 0.1 * shadow);
}

TEST_F(GainPredictorTest, PredictionMatchesTheGainObtainedLoosely) {
  const geometry::Scene& scene = *catalog_.scene("E1").scene;
  const auto caster = std::make_shared<SceneRayCaster>(scene);
  const RangeSensor sensor(model_, caster, scene.X_WB);
  const GainPredictor predictor(model_, scene.X_WB);
  const geometry::SolidQuery solid(scene);
  map::OccupancyMap m(mapConfigFor(scene));
  Rng rng(21);
  double predicted = 0, obtained = 0;
  int views = 0;
  while (views < 12) {
    VecX q(model_->dof());
    for (int j = 0; j < model_->dof(); ++j) {
      q[j] = rng.uniform(model_->lowerLimits()[j], model_->upperLimits()[j]);
    }
    // Views from out in the open: the sensor outside every obstacle, every ray a reading.
    if (solid.occupied(sensor.sensorPose(q).translation())) continue;
    const map::Scan scan = sensor.scan(q);
    if (std::count(scan.outcomes.begin(), scan.outcomes.end(), map::RayOutcome::kNoReturn) > 0) {
      continue;
    }
    const double v = predictor.predict(m.grid(), q);
    const double before = m.volumes().explored;
    m.integrateScan(scan);
    const double got = m.volumes().explored - before;
    predicted += v;
    obtained += got;
    ++views;
    // Each view gains at most the prediction plus the whole-cell rounding of the frustum's
    // boundary; it may gain far less, where an obstacle still unknown hides the view (unknown
    // space does not block the prediction).
    EXPECT_LT(got, 1.6 * v + 0.02) << views;
  }
  RecordProperty("predicted_m3", std::to_string(predicted));
  RecordProperty("obtained_m3", std::to_string(obtained));
  EXPECT_NEAR(obtained / predicted, 1.0, 0.3);
}

TEST_F(GainPredictorTest, ConcurrentPredictionsAgree) {
  const geometry::Scene& scene = *catalog_.scene("E1").scene;
  const GainPredictor predictor(model_, scene.X_WB);
  const map::OccupancyMap m(mapConfigFor(scene));
  std::vector<VecX> qs;
  Rng rng(5);
  for (int i = 0; i < 50; ++i) {
    VecX q(model_->dof());
    for (int j = 0; j < model_->dof(); ++j) {
      q[j] = rng.uniform(model_->lowerLimits()[j], model_->upperLimits()[j]);
    }
    qs.push_back(q);
  }
  std::vector<double> a(qs.size()), b(qs.size());
  auto run = [&](std::vector<double>& out) {
    for (std::size_t i = 0; i < qs.size(); ++i) out[i] = predictor.predict(m.grid(), qs[i]);
  };
  std::thread t1(run, std::ref(a));
  std::thread t2(run, std::ref(b));
  t1.join();
  t2.join();
  EXPECT_EQ(a, b);
  TAUEX_EXPECT_ERROR(predictor.predict(m.grid(), VecX::Zero(2)), ErrorCode::kInvalidArgument, "");
}

}  // namespace
}  // namespace tauex::sensor
