#include "tauex/geometry/tessellate.hpp"

#include <cmath>

#include "tauex/core/error.hpp"

namespace tauex::geometry {
namespace {

int addVertex(TriangleMesh& m, const Vec3& v) {
  m.vertices.push_back(v);
  return static_cast<int>(m.vertices.size()) - 1;
}

void addBox(TriangleMesh& m, const Vec3& half) {
  const int base = static_cast<int>(m.vertices.size());
  for (int c = 0; c < 8; ++c) {
    addVertex(m, Vec3((c & 1) ? half.x() : -half.x(), (c & 2) ? half.y() : -half.y(),
                      (c & 4) ? half.z() : -half.z()));
  }
  // Faces as quads of corner bits, counter-clockwise from outside.
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.triangles.push_back({base + q[0], base + q[1], base + q[2]});
    m.triangles.push_back({base + q[0], base + q[2], base + q[3]});
  }
}

/// A surface of revolution about z from a profile of (radius, z) points listed from the bottom
/// pole/cap to the top; the first and last points must have radius 0 (the poles or cap centres).
void addRevolution(TriangleMesh& m, const std::vector<std::pair<double, double>>& profile,
                   int segments) {
  const int base = static_cast<int>(m.vertices.size());
  const int rings = static_cast<int>(profile.size()) - 2;
  const int bottom = addVertex(m, Vec3(0, 0, profile.front().second));
  for (int r = 0; r < rings; ++r) {
    const auto [rad, z] = profile[static_cast<std::size_t>(r + 1)];
    for (int s = 0; s < segments; ++s) {
      const double a = 2.0 * M_PI * s / segments;
      addVertex(m, Vec3(rad * std::cos(a), rad * std::sin(a), z));
    }
  }
  const int top = addVertex(m, Vec3(0, 0, profile.back().second));
  auto ring = [&](int r, int s) {
    return base + 1 + r * segments + (s % segments);
  };
  for (int s = 0; s < segments; ++s) {
    m.triangles.push_back({bottom, ring(0, s + 1), ring(0, s)});
    m.triangles.push_back({top, ring(rings - 1, s), ring(rings - 1, s + 1)});
    for (int r = 0; r + 1 < rings; ++r) {
      m.triangles.push_back({ring(r, s), ring(r, s + 1), ring(r + 1, s + 1)});
      m.triangles.push_back({ring(r, s), ring(r + 1, s + 1), ring(r + 1, s)});
    }
  }
}

/// Profile of a hemisphere-capped cylinder (a sphere when half_length = 0).
std::vector<std::pair<double, double>> capsuleProfile(double radius, double half_length,
                                                      int segments) {
  const int steps = std::max(2, segments / 4);  // latitude steps per hemisphere
  std::vector<std::pair<double, double>> p;
  for (int i = 0; i <= steps; ++i) {
    const double a = -M_PI / 2 + (M_PI / 2) * i / steps;
    p.emplace_back(radius * std::cos(a), -half_length + radius * std::sin(a));
  }
  const int first_top = half_length > 0 ? 0 : 1;  // a sphere shares its equator ring
  for (int i = first_top; i <= steps; ++i) {
    const double a = (M_PI / 2) * i / steps;
    p.emplace_back(radius * std::cos(a), half_length + radius * std::sin(a));
  }
  p.front().first = 0.0;
  p.back().first = 0.0;
  return p;
}

}  // namespace

TriangleMesh tessellate(const Obstacle& obstacle, int segments) {
  TAUEX_CHECK(segments >= 3, ErrorCode::kInvalidArgument, "segments",
              "at least 3 segments are needed, got " + std::to_string(segments));
  TriangleMesh m;
  switch (obstacle.type) {
    case ShapeType::kBox: addBox(m, 0.5 * obstacle.size); break;
    case ShapeType::kSphere:
      addRevolution(m, capsuleProfile(obstacle.radius, 0.0, segments), segments);
      break;
    case ShapeType::kCapsule:
      addRevolution(m, capsuleProfile(obstacle.radius, 0.5 * obstacle.length, segments), segments);
      break;
    case ShapeType::kCylinder: {
      const double h = 0.5 * obstacle.length;
      addRevolution(m, {{0, -h}, {obstacle.radius, -h}, {obstacle.radius, h}, {0, h}}, segments);
      break;
    }
    case ShapeType::kMesh: m = obstacle.mesh; break;
  }
  for (Vec3& v : m.vertices) v = obstacle.X_WO * v;
  return m;
}

TriangleMesh tessellateScene(const Scene& scene, int segments) {
  TriangleMesh all;
  for (const Obstacle& o : scene.obstacles) {
    const TriangleMesh m = tessellate(o, segments);
    const int base = static_cast<int>(all.vertices.size());
    all.vertices.insert(all.vertices.end(), m.vertices.begin(), m.vertices.end());
    for (const auto& t : m.triangles)
      all.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  }
  return all;
}

}  // namespace tauex::geometry
