#include "tauex/geometry/volume.hpp"

#include <gtest/gtest.h>

#include "tauex/io/scene_io.hpp"
#include "testing/matchers.hpp"

namespace tauex::geometry {
namespace {

Scene emptyScene() {
  Scene s;
  s.id = "t";
  s.workspace = {Vec3(-1, -1, -1), Vec3(1, 1, 1)};
  return s;
}

TEST(VolumeTest, PrimitivesMatchClosedForms) {
  struct Case {
    Obstacle o;
    double volume;
  };
  Obstacle sphere;
  sphere.type = ShapeType::kSphere;
  sphere.radius = 0.4;
  Obstacle box;
  box.type = ShapeType::kBox;
  box.size = Vec3(0.5, 0.3, 0.8);
  box.X_WO = poseFromXyzRpy(Vec3(0.1, 0.2, 0), Vec3(0.3, 0.5, 0.7));
  Obstacle cyl;
  cyl.type = ShapeType::kCylinder;
  cyl.radius = 0.2;
  cyl.length = 0.9;
  Obstacle cap;
  cap.type = ShapeType::kCapsule;
  cap.radius = 0.15;
  cap.length = 0.6;
  cap.X_WO = poseFromXyzRpy(Vec3::Zero(), Vec3(1.0, 0, 0));
  const std::vector<Case> cases = {
      {sphere, 4.0 / 3.0 * M_PI * 0.064},
      {box, 0.5 * 0.3 * 0.8},
      {cyl, M_PI * 0.04 * 0.9},
      {cap, M_PI * 0.0225 * 0.6 + 4.0 / 3.0 * M_PI * 0.003375},
  };
  for (const auto& c : cases) {
    Scene s = emptyScene();
    s.obstacles = {c.o};
    const SceneVolumes v = sceneVolumes(s, 0.01);
    EXPECT_NEAR(v.occupied, c.volume, 0.03 * c.volume) << shapeTypeName(c.o.type);
    EXPECT_NEAR(v.free + v.occupied, v.workspace, 1e-9);
  }
}

TEST(VolumeTest, ClosedMeshVolumeAgreesWithGridAndCgal) {
  const Scene s = io::sceneFromJson(nlohmann::json::parse(R"({
        "id": "m", "workspace": {"min": [-1, -1, -1], "max": [1, 1, 1]}, "start": [],
        "obstacles": [{"type": "mesh", "file": "meshes/boulder.off"}]})"),
                                    testing::scenesDir());
  ASSERT_EQ(s.obstacles.size(), 1U);
  const double cgal = s.obstacles[0].mesh_volume;
  EXPECT_GT(cgal, 0.03);
  const SceneVolumes v = sceneVolumes(s, 0.01);
  EXPECT_NEAR(v.occupied, cgal, 0.03 * cgal);
}

TEST(VolumeTest, OverlapsAreCountedOnce) {
  Scene s = emptyScene();
  Obstacle a;
  a.type = ShapeType::kSphere;
  a.radius = 0.3;
  s.obstacles = {a, a};
  const double one = 4.0 / 3.0 * M_PI * 0.027;
  EXPECT_NEAR(sceneVolumes(s, 0.01).occupied, one, 0.03 * one);
}

}  // namespace
}  // namespace tauex::geometry
