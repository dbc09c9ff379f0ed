#include "tauex/sensor/range_sensor.hpp"

#include <memory>
#include <utility>

#include <gtest/gtest.h>

#include "tauex/io/robot_io.hpp"
#include "tauex/robot/kinematics.hpp"
#include "testing/matchers.hpp"

namespace tauex::sensor {
namespace {

class RangeSensorTest : public ::testing::Test {
 protected:
  std::shared_ptr<const robot::RobotModel> model_ = std::make_shared<robot::RobotModel>(
      io::loadRobot(testing::scenesDir() + "/robots/arm6.json"));
  Pose X_WB_ = Pose(Eigen::Translation3d(0, 0, 1.2));

  geometry::Scene emptyScene() const {
    geometry::Scene s;
    s.id = "test";
    s.workspace = {Vec3(-1.2, -1.2, 0), Vec3(1.2, 1.2, 2.4)};
    s.X_WB = X_WB_;
    return s;
  }

  /// A box facing the sensor at q, its front face `depth` [m] ahead, `half` [m] half-wide.
  geometry::Obstacle boxInFront(const VecX& q, double depth, double half) const {
    const Pose X_WS = X_WB_ * robot::sensorPose(*model_, q);
    geometry::Obstacle o;
    o.type = geometry::ShapeType::kBox;
    o.size = Vec3(2 * half, 2 * half, 0.1);
    o.X_WO = X_WS * Pose(Eigen::Translation3d(0, 0, depth + 0.05));
    return o;
  }

  /// The sensor without noise and with 1 cm of depth noise, both facing a box `half` [m]
  /// half-wide 0.6 m ahead of the home configuration.
  std::pair<RangeSensor, RangeSensor> exactAndNoisy(double half) const {
    robot::RobotDescription d = model_->data();
    d.sensor.noise_stddev = 0.01;
    geometry::Scene scene = emptyScene();
    scene.obstacles.push_back(boxInFront(model_->home(), 0.6, half));
    const auto caster = std::make_shared<SceneRayCaster>(scene);
    return {RangeSensor(model_, caster, X_WB_),
            RangeSensor(std::make_shared<robot::RobotModel>(d), caster, X_WB_)};
  }
};

TEST_F(RangeSensorTest, EmptyWorldReadsMaxRangeEverywhere) {
  const RangeSensor sensor(model_, std::make_shared<SceneRayCaster>(emptyScene()), X_WB_);
  const map::Scan scan = sensor.scan(model_->home());
  ASSERT_EQ(scan.endpoints.size(), 2500u);
  const Pose X_SW = sensor.sensorPose(model_->home()).inverse();
  std::vector<robot::WorldCapsule> fingers, caps;
  robot::worldCapsules(*model_, X_WB_, model_->home(), caps);
  for (const auto& c : caps) {
    if (model_->joints()[static_cast<std::size_t>(c.joint)].fixed) fingers.push_back(c);
  }
  int max_range = 0, occluded = 0;
  for (std::size_t i = 0; i < scan.endpoints.size(); ++i) {
    if (scan.outcomes[i] == map::RayOutcome::kSelfOccluded) {
      // Only the gripper's fingers, just in front of the lens, are in view at home.
      ++occluded;
      double surface = INFINITY;
      for (const auto& c : fingers) {
        surface = std::min(
            surface,
            std::abs(std::sqrt(robot::pointSegmentDistanceSquared(scan.endpoints[i], c.p0, c.p1)) -
                     c.radius));
      }
      EXPECT_LT(surface, 1e-6);
      EXPECT_LT((X_SW * scan.endpoints[i]).z(), 0.05);
      continue;
    }
    ASSERT_EQ(scan.outcomes[i], map::RayOutcome::kMaxRange);
    ++max_range;
    EXPECT_NEAR((X_SW * scan.endpoints[i]).z(), 1.5, 1e-9);
  }
  EXPECT_EQ(max_range + occluded, 2500);
  EXPECT_GT(max_range, 1500);
  RecordProperty("finger_occluded_rays", occluded);
  EXPECT_TRUE(
      testing::matricesNear(scan.origin, sensor.sensorPose(model_->home()).translation(), 0));
}

TEST_F(RangeSensorTest, ABoxInFrontIsMarkedOnItsFaceFreeBeforeAndUnknownBehind) {
  const VecX q = model_->home();
  const double depth = 0.75, half = 0.25;
  geometry::Scene scene = emptyScene();
  scene.obstacles.push_back(boxInFront(q, depth, half));
  const RangeSensor sensor(model_, std::make_shared<SceneRayCaster>(scene), X_WB_);
  const map::Scan scan = sensor.scan(q);
  const Pose X_SW = sensor.sensorPose(q).inverse();
  int hits = 0;
  for (std::size_t i = 0; i < scan.endpoints.size(); ++i) {
    if (scan.outcomes[i] != map::RayOutcome::kHit) continue;
    ++hits;
    const Vec3 p = X_SW * scan.endpoints[i];
    EXPECT_NEAR(p.z(), depth, 1e-9);
    EXPECT_LE(p.head<2>().cwiseAbs().maxCoeff(), half + 1e-9);
  }
  EXPECT_GT(hits, 1000);

  map::MapConfig config = mapConfigFor(scene);
  config.safe_radius = 0;
  map::OccupancyMap m(config);
  m.integrateScan(scan);
  const map::DenseGrid& g = m.grid();
  const double diag = std::sqrt(3.0) * g.resolution();
  int occupied = 0, free_before = 0;
  for (int i = 0; i < g.numCells(); ++i) {
    const Vec3 c = X_SW * g.cellCenter(g.unravel(i));
    const VoxelState s = g.state(i);
    if (s == VoxelState::kOccupied) {
      ++occupied;
      EXPECT_NEAR(c.z(), depth, diag);  // on the face
      EXPECT_LE(c.head<2>().cwiseAbs().maxCoeff(), half + diag);
    }
    // Behind the face, inside its shadow: unknown.
    const bool in_shadow =
        c.z() > depth + diag && c.head<2>().cwiseAbs().maxCoeff() < (half - diag) * c.z() / depth;
    if (in_shadow) {
      EXPECT_EQ(s, VoxelState::kUnknown);
    }
  }
  // Before the face, along every ray that hit it: free.
  for (std::size_t i = 0; i < scan.endpoints.size(); ++i) {
    if (scan.outcomes[i] != map::RayOutcome::kHit) continue;
    for (const double f : {0.2, 0.5, 0.8}) {
      const Vec3 p = scan.origin + f * (scan.endpoints[i] - scan.origin);
      if ((X_SW * p).z() > depth - diag) continue;
      EXPECT_EQ(m.stateAt(p), VoxelState::kFree);
      ++free_before;
    }
  }
  // The face seen: (0.5 m)² of it, one to two cells thick.
  EXPECT_GT(occupied * std::pow(g.resolution(), 2), 0.8 * 0.25);
  EXPECT_GT(free_before, 100);
}

TEST_F(RangeSensorTest, OwnLinksHideWhatTheyCover) {
  // A configuration looking back along the arm: search a seeded sweep for one where a link
  // covers part of the view. arm6's sensor looks out past its fingertips, so the test mounts it
  // inside the hand, behind the fingers, where the robot's own links do get in the way.
  robot::RobotDescription d = model_->data();
  d.sensor.mount.X_LF = poseFromXyzRpy(Vec3(0, 0, -0.09), Vec3(M_PI, 0, 0));
  const auto model = std::make_shared<const robot::RobotModel>(d);
  geometry::Scene scene = emptyScene();
  geometry::Obstacle wall;
  wall.type = geometry::ShapeType::kBox;
  wall.size = Vec3(2.4, 2.4, 0.05);
  wall.X_WO.translation() = Vec3(0, 0, 0.1);
  scene.obstacles = {wall};
  for (int side = 0; side < 4; ++side) {
    geometry::Obstacle w = wall;
    w.X_WO = Pose(Eigen::AngleAxisd(M_PI / 2, side < 2 ? Vec3::UnitX() : Vec3::UnitY()));
    w.X_WO.translation() = Vec3(side == 2   ? 1.1
                                : side == 3 ? -1.1
                                            : 0,
                                side == 0   ? 1.1
                                : side == 1 ? -1.1
                                            : 0,
                                1.2);
    scene.obstacles.push_back(w);
  }
  const auto caster = std::make_shared<SceneRayCaster>(scene);
  const RangeSensor sensor(model, caster, X_WB_);
  Rng rng(9);
  int found = 0;
  for (int trial = 0; trial < 400 && found < 3; ++trial) {
    VecX q(model->dof());
    for (int j = 0; j < model->dof(); ++j) {
      q[j] = rng.uniform(model->lowerLimits()[j], model->upperLimits()[j]);
    }
    const map::Scan scan = sensor.scan(q);
    std::vector<robot::WorldCapsule> caps;
    robot::worldCapsules(*model, X_WB_, q, caps);
    int occluded = 0;
    for (std::size_t i = 0; i < scan.endpoints.size(); ++i) {
      if (scan.outcomes[i] != map::RayOutcome::kSelfOccluded) continue;
      ++occluded;
      const Vec3& p = scan.endpoints[i];
      // On a capsule surface, and nearer than the world behind it.
      double surface = INFINITY;
      for (const auto& c : caps) {
        surface = std::min(
            surface,
            std::abs(std::sqrt(robot::pointSegmentDistanceSquared(p, c.p0, c.p1)) - c.radius));
      }
      EXPECT_LT(surface, 1e-6);
      const Vec3 u = (p - scan.origin).normalized();
      EXPECT_GT(caster->castRay(scan.origin, u, 10), (p - scan.origin).norm());
    }
    if (occluded < 50) continue;
    ++found;
    // The map learns nothing behind the link: the wall cells those rays would have hit stay
    // unknown (but for the shadow's rim, which neighbouring rays see).
    map::MapConfig config = mapConfigFor(scene);
    config.safe_radius = 0;
    map::OccupancyMap m(config);
    m.integrateScan(scan);
    int unknown_behind = 0, total = 0;
    for (std::size_t i = 0; i < scan.endpoints.size(); ++i) {
      if (scan.outcomes[i] != map::RayOutcome::kSelfOccluded) continue;
      const Vec3 u = (scan.endpoints[i] - scan.origin).normalized();
      const double wall_t = caster->castRay(scan.origin, u, 10);
      if (!std::isfinite(wall_t)) continue;
      ++total;
      unknown_behind += m.stateAt(scan.origin + (wall_t + 0.01) * u) == VoxelState::kUnknown;
    }
    EXPECT_GT(unknown_behind, 0.7 * total);
  }
  EXPECT_EQ(found, 3);
}

TEST_F(RangeSensorTest, NoiseIsSeededAndOffByDefault) {
  const auto [exact, noisy] = exactAndNoisy(0.5);
  Rng a(1), b(1);
  const map::Scan s0 = exact.scan(model_->home(), &a);
  const map::Scan s1 = noisy.scan(model_->home(), &a);
  const map::Scan s2 = noisy.scan(model_->home(), &b);
  const map::Scan s3 = noisy.scan(model_->home());
  double sum2 = 0;
  int n = 0;
  const Pose X_SW = exact.sensorPose(model_->home()).inverse();
  for (std::size_t i = 0; i < s0.endpoints.size(); ++i) {
    EXPECT_TRUE(s1.endpoints[i] == s2.endpoints[i]);  // same seed, same scan
    EXPECT_TRUE(s3.endpoints[i] == s0.endpoints[i]);  // no generator, no noise
    if (s0.outcomes[i] != map::RayOutcome::kHit) continue;
    const double e = (X_SW * s1.endpoints[i]).z() - (X_SW * s0.endpoints[i]).z();
    sum2 += e * e;
    ++n;
  }
  ASSERT_GT(n, 1000);
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.01, 0.001);
}

// Without noise the rays may be read on several threads: the same scan, ray for ray; a noisy
// scan draws its noise in ray order on any thread count.
TEST_F(RangeSensorTest, ScansOnTwoThreadsAreTheSame) {
  const auto [exact, noisy] = exactAndNoisy(0.3);
  VecX q = model_->home();
  q[0] += 0.3;  // part of the box, part free space
  for (const RangeSensor* sensor : {&exact, &noisy}) {
    Rng a(3), b(3);
    const map::Scan one = sensor->scan(q, &a, 1);
    const map::Scan two = sensor->scan(q, &b, 2);
    ASSERT_EQ(one.endpoints.size(), two.endpoints.size());
    for (std::size_t i = 0; i < one.endpoints.size(); ++i) {
      EXPECT_TRUE(one.endpoints[i] == two.endpoints[i]) << i;
      EXPECT_EQ(one.outcomes[i], two.outcomes[i]) << i;
    }
  }
}

}  // namespace
}  // namespace tauex::sensor
