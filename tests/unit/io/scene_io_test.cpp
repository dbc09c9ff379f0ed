#include "tauex/io/scene_io.hpp"

#include <gtest/gtest.h>

#include "tauex/io/json_reader.hpp"
#include "testing/matchers.hpp"

namespace tauex::io {
namespace {

using nlohmann::json;

const std::string kExamples = std::string(TAUEX_SOURCE_DIR) + "/api/examples/valid";

// The writer used to drop a mesh's "scale": api/examples/valid/scene_mesh.json (the tetrahedron
// of meshes/tetra.off at scale 0.5) was written without it and read back twice as large.
TEST(SceneIoTest, AScaledMeshKeepsItsScale) {
  const geometry::Scene scene = loadScene(kExamples + "/scene_mesh.json");
  ASSERT_EQ(scene.obstacles.size(), 1U);
  const geometry::Obstacle& mesh = scene.obstacles[0];
  EXPECT_EQ(mesh.mesh_scale, 0.5);
  // The unit corner tetrahedron has volume 1/6; scaled by 0.5, 1/48.
  EXPECT_NEAR(mesh.mesh_volume, 1.0 / 48.0, 1e-15);

  const json written = sceneToJson(scene, false);
  EXPECT_EQ(written["obstacles"][0]["scale"], 0.5);
  const geometry::Scene again = sceneFromJson(written, kExamples);
  const geometry::Obstacle& mesh_again = again.obstacles[0];
  EXPECT_EQ(mesh_again.mesh_scale, 0.5);
  EXPECT_EQ(mesh_again.mesh_volume, mesh.mesh_volume);
  ASSERT_EQ(mesh_again.mesh.vertices.size(), mesh.mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.mesh.vertices.size(); ++i) {
    EXPECT_EQ(mesh_again.mesh.vertices[i], mesh.mesh.vertices[i]) << i;
  }
  EXPECT_EQ(sceneToJson(again, false), written);
}

TEST(SceneIoTest, AnUnscaledMeshIsWrittenWithoutAScale) {
  json j = readJsonFile(kExamples + "/scene_mesh.json");
  j["obstacles"][0].erase("scale");
  const json written = sceneToJson(sceneFromJson(j, kExamples), false);
  EXPECT_FALSE(written["obstacles"][0].contains("scale"));
  EXPECT_NEAR(sceneFromJson(written, kExamples).obstacles[0].mesh_volume, 1.0 / 6.0, 1e-15);
}

// A scene read on its own (not through the catalog, which fills one in) has no safe region;
// the writer wrote one of radius 0, which the reader rejects.
TEST(SceneIoTest, ASceneWithoutASafeRegionReadsBack) {
  json j = readJsonFile(testing::scenesDir() + "/E1.json");
  j.erase("safe_region");
  const json written = sceneToJson(sceneFromJson(j, testing::scenesDir()), false);
  EXPECT_FALSE(written.contains("safe_region"));
  EXPECT_EQ(sceneFromJson(written, testing::scenesDir()).safe_region.radius, 0.0);
}

TEST(SceneIoTest, MeshDataInTheResponseHasTheScaleApplied) {
  const json written = sceneToJson(loadScene(kExamples + "/scene_mesh.json"), true);
  const json& vertices = written["obstacles"][0]["mesh"]["vertices"];
  ASSERT_EQ(vertices.size(), 4U);
  EXPECT_EQ(vertices[1], json({0.5, 0.0, 0.0}));
}

}  // namespace
}  // namespace tauex::io
