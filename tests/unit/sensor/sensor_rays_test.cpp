#include "tauex/sensor/sensor_rays.hpp"

#include <gtest/gtest.h>

#include "tauex/core/random.hpp"
#include "tauex/robot/collision_geometry.hpp"
#include "testing/matchers.hpp"

namespace tauex::sensor {
namespace {

TEST(SensorRaysTest, PatternSectorsPartitionTheFrustum) {
  robot::SensorSpec spec;
  spec.fov_horizontal = 0.8;
  spec.fov_vertical = 0.6;
  const RayPattern p = rayPattern(spec, 5, 7);
  ASSERT_EQ(p.directions.size(), 35u);
  EXPECT_NEAR(p.pixel_area * 35, 4 * std::tan(0.4) * std::tan(0.3), 1e-12);
  // Corner rays sit half a pixel inside the field of view; all have z = 1.
  EXPECT_NEAR(p.directions.front().x(), -std::tan(0.4) * (1 - 1.0 / 7), 1e-12);
  EXPECT_NEAR(p.directions.back().y(), std::tan(0.3) * (1 - 1.0 / 5), 1e-12);
  for (const Vec3& d : p.directions) EXPECT_EQ(d.z(), 1.0);
  EXPECT_NEAR(frustumVolume(spec, 0, 1.5), p.pixel_area * 35 * 1.5 * 1.5 * 1.5 / 3, 1e-12);
  TAUEX_EXPECT_ERROR(rayPattern(spec, 0, 4), ErrorCode::kInvalidParameter, "pattern_rows");
}

TEST(SensorRaysTest, CapsuleEntryMatchesClosedFormsAndMarching) {
  // Head-on through a sphere cap and perpendicular to the body.
  EXPECT_NEAR(rayCapsuleEntry(Vec3(-2, 0, 0), Vec3(1, 0, 0), Vec3(0, 0, 0), Vec3(1, 0, 0), 0.5),
              1.5, 1e-12);
  EXPECT_NEAR(rayCapsuleEntry(Vec3(0.5, -3, 0), Vec3(0, 2, 0), Vec3(0, 0, 0), Vec3(1, 0, 0), 0.5),
              1.25, 1e-12);
  EXPECT_TRUE(std::isinf(
      rayCapsuleEntry(Vec3(0.5, -3, 0), Vec3(0, -1, 0), Vec3(0, 0, 0), Vec3(1, 0, 0), 0.5)));
  // Random rays against a fine march along the ray.
  Rng rng(2);
  for (int i = 0; i < 300; ++i) {
    const Vec3 p0(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    const Vec3 p1 = p0 + Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    const double r = rng.uniform(0.05, 0.5);
    const Vec3 o(rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-3, 3));
    if (robot::pointSegmentDistanceSquared(o, p0, p1) <= r * r) continue;
    const Vec3 d = (0.5 * (p0 + p1) - o + Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), 0)) *
                   rng.uniform(0.5, 2.0);
    const double t = rayCapsuleEntry(o, d, p0, p1, r);
    double marched = INFINITY;
    const double step = 1e-4 / d.norm();
    for (double s = 0; s < 10.0 / d.norm(); s += step) {
      if (robot::pointSegmentDistanceSquared(o + s * d, p0, p1) <= r * r) {
        marched = s;
        break;
      }
    }
    if (std::isinf(marched)) {
      EXPECT_TRUE(std::isinf(t) || t * d.norm() > 10.0) << i;
    } else {
      EXPECT_NEAR(t, marched, 2 * step) << i;
    }
  }
}

}  // namespace
}  // namespace tauex::sensor
