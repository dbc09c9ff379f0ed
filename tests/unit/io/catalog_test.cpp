#include "tauex/io/catalog.hpp"

#include <gtest/gtest.h>

#include "tauex/geometry/volume.hpp"
#include "testing/matchers.hpp"

namespace tauex::io {
namespace {

TEST(CatalogTest, LoadsTheBuiltInRobotAndScenes) {
  const Catalog c = Catalog::load(testing::scenesDir());
  EXPECT_EQ(c.robot("arm6")->dof(), 6);
  for (const char* id : {"four_spheres", "E1", "E2", "E3"}) {
    const auto& e = c.scene(id);
    EXPECT_TRUE(e.builtin);
    EXPECT_EQ(e.scene->robot, "arm6");
    EXPECT_EQ(e.scene->start.size(), 6U) << id;
    EXPECT_GT(e.scene->safe_region.radius, 0) << id;
    EXPECT_FALSE(e.scene->obstacles.empty()) << id;
  }
}

TEST(CatalogTest, UnknownIdsListTheKnownOnes) {
  const Catalog c = Catalog::load(testing::scenesDir());
  TAUEX_EXPECT_ERROR(c.robot("arm7"), ErrorCode::kUnknownRobot, "robot");
  try {
    c.scene("E4");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kUnknownScene);
    EXPECT_NE(std::string(e.what()).find("E1"), std::string::npos);
  }
}

TEST(CatalogTest, FreeVolumesAreOrderedAsTheDissertationDescribes) {
  // E2 (cluttered) has the largest free volume, E3 (confined) the smallest.
  const Catalog c = Catalog::load(testing::scenesDir());
  const double e1 = geometry::sceneVolumes(*c.scene("E1").scene).free;
  const double e2 = geometry::sceneVolumes(*c.scene("E2").scene).free;
  const double e3 = geometry::sceneVolumes(*c.scene("E3").scene).free;
  EXPECT_GT(e2, e1);
  EXPECT_GT(e1, e3);
}

TEST(CatalogTest, SceneStartOutsideLimitsIsRejected) {
  Catalog c = Catalog::load(testing::scenesDir());
  geometry::Scene s = *c.scene("E1").scene;
  s.id = "E1_bad";
  s.start[3] = 5.0;
  TAUEX_EXPECT_ERROR(c.addScene(s), ErrorCode::kInvalidScene, "start[3]");
  EXPECT_FALSE(c.hasScene("E1_bad"));
}

}  // namespace
}  // namespace tauex::io
