#include "tauex/session/map_validity_checker.hpp"

#include <memory>

#include <gtest/gtest.h>

#include "tauex/core/random.hpp"
#include "tauex/io/catalog.hpp"
#include "tauex/map/occupancy_map.hpp"
#include "tauex/sensor/range_sensor.hpp"
#include "testing/matchers.hpp"

namespace tauex::session {
namespace {

/// Reference distance: golden-section search of the convex function t ↦ |p(t) − box|².
double referenceSegmentBox(const Vec3& p0, const Vec3& p1, const Vec3& lo, const Vec3& hi) {
  auto f = [&](double t) {
    const Vec3 p = p0 + t * (p1 - p0);
    return (p - p.cwiseMax(lo).cwiseMin(hi)).squaredNorm();
  };
  double a = 0, b = 1;
  const double g = (std::sqrt(5.0) - 1) / 2;
  for (int i = 0; i < 200; ++i) {
    const double c = b - g * (b - a), d = a + g * (b - a);
    if (f(c) < f(d)) {
      b = d;
    } else {
      a = c;
    }
  }
  return std::min({f(0.5 * (a + b)), f(0), f(1)});
}

VecX randomQ(const robot::RobotModel& model, Rng& rng) {
  VecX q(model.dof());
  for (int j = 0; j < model.dof(); ++j) {
    q[j] = rng.uniform(model.lowerLimits()[j], model.upperLimits()[j]);
  }
  return q;
}

class MapValidityCheckerTest : public ::testing::Test {
 protected:
  io::Catalog catalog_ = io::Catalog::load(testing::scenesDir());
  std::shared_ptr<const robot::RobotModel> model_ = catalog_.robot("arm6");
  const geometry::Scene& scene_ = *catalog_.scene("E1").scene;
};

TEST(SegmentBoxDistanceTest, MatchesAConvexSearch) {
  Rng rng(1);
  for (int i = 0; i < 2000; ++i) {
    const Vec3 lo(rng.uniform(-1, 0), rng.uniform(-1, 0), rng.uniform(-1, 0));
    const Vec3 hi = lo + Vec3(rng.uniform(0.01, 1), rng.uniform(0.01, 1), rng.uniform(0.01, 1));
    const Vec3 p0(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-2, 2));
    Vec3 p1(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-2, 2));
    if (i % 7 == 0) p1 = p0 + Vec3(0, 0, rng.uniform(-1, 1));  // axis-parallel
    if (i % 11 == 0) p1 = p0;                                  // a point
    EXPECT_NEAR(segmentBoxDistanceSquared(p0, p1, lo, hi), referenceSegmentBox(p0, p1, lo, hi),
                1e-10)
        << i;
  }
  EXPECT_EQ(
      segmentBoxDistanceSquared(Vec3(-1, 0.5, 0.5), Vec3(2, 0.5, 0.5), Vec3::Zero(), Vec3::Ones()),
      0.0);
}

TEST_F(MapValidityCheckerTest, UnknownSpaceBlocks) {
  map::MapConfig c = sensor::mapConfigFor(scene_);
  c.safe_radius = 0;
  const map::OccupancyMap unknown(c);
  const MapValidityChecker checker(model_, scene_.X_WB, unknown.grid());
  Rng rng(2);
  for (int i = 0; i < 50; ++i) EXPECT_FALSE(checker.isValid(randomQ(*model_, rng)));
  EXPECT_FALSE(checker.isValid(model_->home()));
}

TEST_F(MapValidityCheckerTest, ConfigurationsInsideTheSafeRegionAreValid) {
  map::MapConfig c = sensor::mapConfigFor(scene_);
  c.safe_radius = 0.75;  // reaches past the hand
  const map::OccupancyMap m(c);
  const MapValidityChecker checker(model_, scene_.X_WB, m.grid());
  EXPECT_TRUE(checker.isValid(model_->home()));
  // Limits and self-collision still apply.
  VecX q = model_->home();
  q[0] = model_->upperLimits()[0] + 0.1;
  EXPECT_FALSE(checker.isValid(q));
  TAUEX_EXPECT_ERROR(checker.isValid(VecX::Zero(3)), ErrorCode::kInvalidArgument, "q");
}

TEST_F(MapValidityCheckerTest, SelfCollisionIsDetected) {
  const map::OccupancyMap m(sensor::mapConfigFor(scene_));
  const MapValidityChecker checker(model_, scene_.X_WB, m.grid());
  std::vector<robot::WorldCapsule> caps = {{2, Vec3(0, 0, 0), Vec3(0, 0, -0.3), 0.05},
                                           {5, Vec3(0.08, 0, -0.1), Vec3(0.2, 0, -0.1), 0.04}};
  EXPECT_TRUE(checker.inSelfCollision(caps));
  caps[1].p0.x() = 0.095;
  EXPECT_FALSE(checker.inSelfCollision(caps));
  caps[1].joint = 3;  // upper arm and forearm are parent and child: ignored
  caps[1].p0.x() = 0.0;
  EXPECT_FALSE(checker.inSelfCollision(caps));
}

TEST_F(MapValidityCheckerTest, AgreesWithABruteForceCapsuleCellTest) {
  // A partly explored E1 map at 0.06 m (to keep the brute force small).
  map::MapConfig c = sensor::mapConfigFor(scene_, 0.06);
  c.safe_radius = 0.6;
  map::OccupancyMap m(c);
  const auto caster = std::make_shared<sensor::SceneRayCaster>(scene_);
  const sensor::RangeSensor sensor(model_, caster, scene_.X_WB);
  Rng rng(3);
  for (int i = 0; i < 6; ++i) m.integrateScan(sensor.scan(randomQ(*model_, rng)));
  const map::DenseGrid& g = m.grid();
  const MapValidityChecker checker(model_, scene_.X_WB, g);
  const Vec3 grid_hi = g.extent();
  int blocked_caps = 0, free_caps = 0;
  std::vector<robot::WorldCapsule> caps;
  for (int trial = 0; trial < 150; ++trial) {
    // Random configurations, and ones near home to reach the free region often.
    VecX q = randomQ(*model_, rng);
    if (trial % 2 == 0) {
      q = (model_->home() + 0.3 * (q - model_->home())).eval();
    }
    robot::worldCapsules(*model_, scene_.X_WB, q, caps);
    bool any_blocked = false;
    for (const auto& cap : caps) {
      bool reference = (cap.p0.cwiseMin(cap.p1).array() - cap.radius < g.origin().array()).any() ||
                       (cap.p0.cwiseMax(cap.p1).array() + cap.radius > grid_hi.array()).any();
      double closest = INFINITY;
      for (int i = 0; i < g.numCells() && !reference; ++i) {
        if (g.state(i) == VoxelState::kFree) continue;
        const Vec3 center = g.cellCenter(g.unravel(i));
        // Cells whose centre is farther than r + half a diagonal cannot meet the capsule.
        if (robot::pointSegmentDistanceSquared(center, cap.p0, cap.p1) >
            std::pow(cap.radius + 0.06, 2)) {
          continue;
        }
        const Vec3 lo = center - Vec3::Constant(0.03);
        const double d2 = referenceSegmentBox(cap.p0, cap.p1, lo, lo + Vec3::Constant(0.06));
        closest = std::min(closest, std::sqrt(d2));
        if (d2 <= cap.radius * cap.radius) reference = true;
      }
      if (!reference && closest - cap.radius < 1e-9) continue;  // on the boundary: either
      EXPECT_EQ(checker.capsuleBlocked(cap), reference) << trial;
      (reference ? blocked_caps : free_caps) += 1;
      any_blocked |= reference;
    }
    const bool expected = model_->withinLimits(q) && !any_blocked && !checker.inSelfCollision(caps);
    EXPECT_EQ(checker.isValid(q), expected) << trial;
  }
  EXPECT_GT(blocked_caps, 20);
  EXPECT_GT(free_caps, 20);
}

TEST_F(MapValidityCheckerTest, CertifiedMotionsAreTheStateByStateAnswers) {
  // Partly explored E1 maps (4 cm cells), motions of every length up to 1.5 rad from valid
  // configurations near home and anywhere: motion certificates give the state-by-state answer.
  map::MapConfig c = sensor::mapConfigFor(scene_, 0.04);
  map::OccupancyMap m(c);
  const auto caster = std::make_shared<sensor::SceneRayCaster>(scene_);
  const sensor::RangeSensor sensor(model_, caster, scene_.X_WB);
  Rng rng(5);
  int valid = 0, invalid = 0;
  for (int scans = 0; scans < 3; ++scans) {
    for (int i = 0; i < 4; ++i) m.integrateScan(sensor.scan(randomQ(*model_, rng)));
    MapValidityChecker checker(model_, scene_.X_WB, m.grid(), model_->home());
    EXPECT_TRUE(checker.motionCertificates());
    for (int trial = 0; trial < 400; ++trial) {
      VecX a = model_->home() + 0.4 * (randomQ(*model_, rng) - model_->home());
      if (trial % 3 == 0) a = model_->home();
      const VecX dir = randomQ(*model_, rng) - a;
      const double len = rng.uniform(0.0, 1.5);
      const VecX b = dir.norm() > 0 ? VecX(a + dir * (len / dir.norm())) : a;
      checker.setMotionCertificates(false);
      const bool reference = checker.isMotionValid(a, b);
      checker.setMotionCertificates(true);
      ASSERT_EQ(checker.isMotionValid(a, b), reference) << scans << " " << trial;
      ASSERT_EQ(checker.isMotionValid(b, a), checker.planning::ValidityChecker::isMotionValid(b, a))
          << scans << " " << trial;
      (reference ? valid : invalid) += 1;
    }
  }
  EXPECT_GT(valid, 100);
  EXPECT_GT(invalid, 100);
}

// A hit in a cell that the arm's capsules meet where it stands (the straddling cell of a
// surface the arm is close to) and another hit away from the arm.
struct StraddledMap {
  map::OccupancyMap map;
  Vec3 under_arm, away;
};

StraddledMap straddledMap(const robot::RobotModel& model, const geometry::Scene& scene,
                          double safe_radius) {
  map::MapConfig c = sensor::mapConfigFor(scene);
  c.safe_radius = safe_radius;
  StraddledMap out{map::OccupancyMap(c), Vec3::Zero(), Vec3::Zero()};
  std::vector<robot::WorldCapsule> caps;
  robot::worldCapsules(model, scene.X_WB, model.home(), caps);
  // A point on the surface of the last capsule (the hand): inside a cell the capsule meets.
  const robot::WorldCapsule& hand = caps.back();
  out.under_arm = 0.5 * (hand.p0 + hand.p1) + Vec3(0, 0, hand.radius * 0.99);
  map::Scan scan;
  scan.origin = out.under_arm + Vec3(0, 0, 0.3);
  out.away = scan.origin + Vec3(0.25, 0, 0);
  for (const auto& cap : caps) {  // a cell away from every capsule
    EXPECT_GT(std::sqrt(robot::pointSegmentDistanceSquared(out.away, cap.p0, cap.p1)),
              cap.radius + 0.1);
  }
  scan.endpoints = {out.under_arm, out.away};
  scan.outcomes = {map::RayOutcome::kHit, map::RayOutcome::kHit};
  // The safe region's cells start clamped free: a few hits turn them occupied.
  for (int i = 0; i < 5; ++i) out.map.integrateScan(scan);
  return out;
}

TEST_F(MapValidityCheckerTest, SelfFilteringFreesTheOccupiedCellsUnderTheArm) {
  const StraddledMap m = straddledMap(*model_, scene_, 0.75);
  const map::DenseGrid& g = m.map.grid();
  map::CellIndex under{}, far{};
  ASSERT_TRUE(g.cellOf(m.under_arm, under));
  ASSERT_TRUE(g.cellOf(m.away, far));
  ASSERT_EQ(g.state(under.x, under.y, under.z), VoxelState::kOccupied);
  ASSERT_EQ(g.state(far.x, far.y, far.z), VoxelState::kOccupied);
  // Without self-filtering the arm stands in an obstacle: no root to plan from.
  const MapValidityChecker plain(model_, scene_.X_WB, g);
  EXPECT_FALSE(plain.isValid(model_->home()));
  EXPECT_EQ(plain.selfFilteredCells(), 0);
  // Filtered at home: the cell under the arm is free, home is a valid root.
  const MapValidityChecker filtered(model_, scene_.X_WB, g, model_->home());
  EXPECT_TRUE(filtered.isValid(model_->home()));
  EXPECT_GE(filtered.selfFilteredCells(), 1);
  EXPECT_FALSE(filtered.blocked(under.x, under.y, under.z));
  // The occupied cell away from the arm still blocks.
  EXPECT_TRUE(filtered.blocked(far.x, far.y, far.z));
  EXPECT_TRUE(filtered.capsuleBlocked({0, m.away, m.away, 0.01}));
  TAUEX_EXPECT_ERROR(MapValidityChecker(model_, scene_.X_WB, g, VecX::Zero(2)),
                     ErrorCode::kInvalidArgument, "q_body");
}

TEST_F(MapValidityCheckerTest, SelfFilteringKeepsUnknownSpaceBlocked) {
  // No safe region: the arm at home stands in unknown space, which is never filtered.
  const StraddledMap m = straddledMap(*model_, scene_, 0.0);
  const MapValidityChecker filtered(model_, scene_.X_WB, m.map.grid(), model_->home());
  EXPECT_FALSE(filtered.isValid(model_->home()));
}

TEST_F(MapValidityCheckerTest, EveryScenesStartIsValidInItsInitialMap) {
  for (const auto& entry : catalog_.scenes()) {
    const geometry::Scene& s = *entry.scene;
    SCOPED_TRACE(s.id);
    const map::OccupancyMap m(sensor::mapConfigFor(s));
    const MapValidityChecker checker(catalog_.robot(s.robot), s.X_WB, m.grid());
    EXPECT_TRUE(checker.isValid(
        Eigen::Map<const VecX>(s.start.data(), static_cast<Eigen::Index>(s.start.size()))));
  }
}

}  // namespace
}  // namespace tauex::session
