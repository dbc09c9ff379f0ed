#include "tauex/sensor/scene_ray_caster.hpp"

#include <thread>

#include <gtest/gtest.h>

#include "tauex/core/random.hpp"

namespace tauex::sensor {
namespace {

geometry::Scene sceneWith(const std::vector<geometry::Obstacle>& obstacles) {
  geometry::Scene s;
  s.workspace = {Vec3(-2, -2, -2), Vec3(2, 2, 2)};
  s.obstacles = obstacles;
  return s;
}

geometry::Obstacle box(const Vec3& center, const Vec3& size) {
  geometry::Obstacle o;
  o.type = geometry::ShapeType::kBox;
  o.size = size;
  o.X_WO.translation() = center;
  return o;
}

TEST(SceneRayCasterTest, HitsTheNearestFace) {
  const SceneRayCaster caster(
      sceneWith({box(Vec3(1, 0, 0), Vec3(0.2, 1, 1)), box(Vec3(2, 0, 0), Vec3(0.2, 1, 1))}));
  EXPECT_NEAR(caster.castRay(Vec3::Zero(), Vec3::UnitX(), 5), 0.9, 1e-12);
  EXPECT_TRUE(std::isinf(caster.castRay(Vec3::Zero(), -Vec3::UnitX(), 5)));
  EXPECT_TRUE(std::isinf(caster.castRay(Vec3::Zero(), Vec3::UnitX(), 0.8)));
  const Vec3 u = Vec3(1, 0.3, 0.2).normalized();
  EXPECT_NEAR(caster.castRay(Vec3::Zero(), u, 5), 0.9 / u.x(), 1e-12);
}

TEST(SceneRayCasterTest, SphereDistancesWithinTessellationError) {
  geometry::Obstacle sphere;
  sphere.type = geometry::ShapeType::kSphere;
  sphere.radius = 0.5;
  sphere.X_WO.translation() = Vec3(0.2, -0.1, 0.3);
  const SceneRayCaster caster(sceneWith({sphere}), 64);
  Rng rng(4);
  for (int i = 0; i < 200; ++i) {
    const Vec3 o =
        Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)).normalized() * 1.8;
    const Vec3 target = sphere.X_WO.translation() +
                        0.2 * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    const Vec3 u = (target - o).normalized();
    // Exact ray-sphere entry.
    const Vec3 oc = o - sphere.X_WO.translation();
    const double b = u.dot(oc);
    const double h = b * b - (oc.squaredNorm() - 0.25);
    ASSERT_GT(h, 0);
    const double exact = -b - std::sqrt(h);
    const double t = caster.castRay(o, u, 5);
    EXPECT_GE(t, exact - 1e-9);
    EXPECT_LE(t, exact + 0.005) << i;  // inscribed facets lie < 1 mm inside, incidence < 45°
  }
}

TEST(SceneRayCasterTest, ConcurrentQueriesAgree) {
  const SceneRayCaster caster(sceneWith({box(Vec3(0, 0, 1), Vec3(3, 3, 0.1))}));
  std::vector<double> a(2000), b(2000);
  auto run = [&](std::vector<double>& out) {
    for (std::size_t i = 0; i < out.size(); ++i) {
      const double x = -0.5 + 1e-3 * static_cast<double>(i) / 2;
      out[i] = caster.castRay(Vec3(x, 0, 0), Vec3(0.1, 0.2, 1).normalized(), 3);
    }
  };
  std::thread t1(run, std::ref(a));
  std::thread t2(run, std::ref(b));
  t1.join();
  t2.join();
  EXPECT_EQ(a, b);
  EXPECT_NEAR(a[0], 0.95 * Vec3(0.1, 0.2, 1).norm(), 1e-9);
}

}  // namespace
}  // namespace tauex::sensor
