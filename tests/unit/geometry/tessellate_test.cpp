#include "tauex/geometry/tessellate.hpp"

#include <map>
#include <utility>

#include <gtest/gtest.h>

#include "tauex/io/catalog.hpp"
#include "testing/matchers.hpp"

namespace tauex::geometry {
namespace {

/// Every directed edge appears exactly once and its reverse exactly once: closed, consistently
/// oriented.
bool closedAndOriented(const TriangleMesh& m) {
  std::map<std::pair<int, int>, int> edges;
  for (const auto& t : m.triangles) {
    for (int i = 0; i < 3; ++i) ++edges[{t[static_cast<std::size_t>(i)], t[(i + 1) % 3]}];
  }
  for (const auto& [e, n] : edges) {
    if (n != 1) return false;
    const auto rev = edges.find({e.second, e.first});
    if (rev == edges.end() || rev->second != 1) return false;
  }
  return true;
}

/// Signed volume enclosed by a closed, outward-facing triangle mesh [m³] (divergence theorem).
double enclosedVolume(const TriangleMesh& mesh) {
  double six_v = 0.0;
  for (const auto& t : mesh.triangles) {
    const Vec3& a = mesh.vertices[static_cast<std::size_t>(t[0])];
    const Vec3& b = mesh.vertices[static_cast<std::size_t>(t[1])];
    const Vec3& c = mesh.vertices[static_cast<std::size_t>(t[2])];
    six_v += a.dot(b.cross(c));
  }
  return six_v / 6.0;
}

Obstacle shape(ShapeType type) {
  Obstacle o;
  o.type = type;
  o.size = Vec3(0.4, 0.3, 0.2);
  o.radius = 0.25;
  o.length = 0.5;
  o.X_WO = poseFromXyzRpy(Vec3(0.3, -0.2, 1.1), Vec3(0.4, -0.7, 1.3));
  return o;
}

TEST(TessellateTest, BoxIsExactClosedAndOutwardFacing) {
  const Obstacle box = shape(ShapeType::kBox);
  const TriangleMesh m = tessellate(box);
  EXPECT_EQ(m.triangles.size(), 12u);
  EXPECT_TRUE(closedAndOriented(m));
  EXPECT_NEAR(enclosedVolume(m), 0.4 * 0.3 * 0.2, 1e-12);
  for (const Vec3& v : m.vertices) {
    const Vec3 p = box.X_WO.inverse() * v;
    EXPECT_TRUE(((p.cwiseAbs() - 0.5 * box.size).cwiseAbs().array() < 1e-12).all());
  }
}

TEST(TessellateTest, RoundShapesAreInscribedAndConvergeToTheirVolume) {
  const double r = 0.25, l = 0.5;
  const std::vector<std::pair<ShapeType, double>> cases = {
      {ShapeType::kSphere, 4.0 / 3.0 * M_PI * r * r * r},
      {ShapeType::kCylinder, M_PI * r * r * l},
      {ShapeType::kCapsule, M_PI * r * r * l + 4.0 / 3.0 * M_PI * r * r * r}};
  for (const auto& [type, exact] : cases) {
    SCOPED_TRACE(shapeTypeName(type));
    const Obstacle o = shape(type);
    double previous_error = INFINITY;
    for (const int segments : {8, 16, 32, 64}) {
      const TriangleMesh m = tessellate(o, segments);
      EXPECT_TRUE(closedAndOriented(m));
      const double v = enclosedVolume(m);
      EXPECT_LT(v, exact);  // inscribed
      EXPECT_LT(exact - v, previous_error);
      previous_error = exact - v;
      // Every vertex lies on the true surface: inside or on it, and on the boundary.
      Obstacle grown = o;
      grown.radius += 1e-9;
      grown.length += 2e-9;
      for (const Vec3& vtx : m.vertices) EXPECT_TRUE(grown.containsPrimitive(vtx));
    }
    EXPECT_LT(previous_error / exact, 0.01);
  }
}

TEST(TessellateTest, MeshesAreMovedToTheWorld) {
  Obstacle o;
  o.type = ShapeType::kMesh;
  o.mesh.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  o.mesh.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  o.X_WO = poseFromXyzRpy(Vec3(1, 2, 3), Vec3(0.1, 0.2, 0.3));
  const TriangleMesh m = tessellate(o);
  ASSERT_EQ(m.vertices.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_TRUE(testing::matricesNear(m.vertices[i], o.X_WO * o.mesh.vertices[i], 1e-12));
  }
  EXPECT_NEAR(enclosedVolume(m), 1.0 / 6.0, 1e-12);
}

TEST(TessellateTest, SceneHoldsEveryObstacle) {
  const io::Catalog catalog = io::Catalog::load(testing::scenesDir());
  const Scene& scene = *catalog.scene("E1").scene;
  std::size_t triangles = 0;
  for (const Obstacle& o : scene.obstacles) triangles += tessellate(o, 16).triangles.size();
  const TriangleMesh all = tessellateScene(scene, 16);
  EXPECT_EQ(all.triangles.size(), triangles);
  EXPECT_TRUE(closedAndOriented(all));
  for (const auto& t : all.triangles) {
    for (const int i : t) EXPECT_LT(static_cast<std::size_t>(i), all.vertices.size());
  }
}

TEST(TessellateTest, RejectsTooFewSegments) {
  TAUEX_EXPECT_ERROR(tessellate(shape(ShapeType::kSphere), 2), ErrorCode::kInvalidArgument,
                     "segments");
}

}  // namespace
}  // namespace tauex::geometry
