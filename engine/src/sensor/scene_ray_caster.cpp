#include "tauex/sensor/scene_ray_caster.hpp"

#include <cmath>
#include <iterator>
#include <limits>
#include <vector>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include "tauex/geometry/tessellate.hpp"

namespace tauex::sensor {
namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using Triangle = Kernel::Triangle_3;
using Point = Kernel::Point_3;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, std::vector<Triangle>::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

constexpr double kInf = std::numeric_limits<double>::infinity();

Point toPoint(const Vec3& v) {
  return Point(v.x(), v.y(), v.z());
}

Vec3 toVec(const Point& p) {
  return Vec3(p.x(), p.y(), p.z());
}

/// Distance along the unit ray to the triangle (Möller–Trumbore), +inf if it misses; a ray in
/// the triangle's plane counts as missing it (its edges are shared with neighbours).
double rayTriangleDistance(const Vec3& o, const Vec3& u, const Triangle& tri) {
  const Vec3 a = toVec(tri.vertex(0));
  const Vec3 e1 = toVec(tri.vertex(1)) - a;
  const Vec3 e2 = toVec(tri.vertex(2)) - a;
  const Vec3 p = u.cross(e2);
  const double det = e1.dot(p);
  if (std::abs(det) < 1e-14) return kInf;
  const Vec3 s = o - a;
  const double bu = s.dot(p) / det;
  if (bu < -1e-12 || bu > 1 + 1e-12) return kInf;
  const Vec3 q = s.cross(e1);
  const double bv = u.dot(q) / det;
  if (bv < -1e-12 || bu + bv > 1 + 1e-12) return kInf;
  const double t = e2.dot(q) / det;
  return t >= 0 ? t : kInf;
}

}  // namespace

struct SceneRayCaster::Impl {
  std::vector<Triangle> triangles;
  Tree tree;

  explicit Impl(const geometry::TriangleMesh& mesh) {
    triangles.reserve(mesh.triangles.size());
    for (const auto& t : mesh.triangles) {
      const Triangle tri(toPoint(mesh.vertices[static_cast<std::size_t>(t[0])]),
                         toPoint(mesh.vertices[static_cast<std::size_t>(t[1])]),
                         toPoint(mesh.vertices[static_cast<std::size_t>(t[2])]));
      if (!tri.is_degenerate()) triangles.push_back(tri);
    }
    tree.insert(triangles.begin(), triangles.end());
    tree.build();
  }
};

SceneRayCaster::SceneRayCaster(const geometry::Scene& scene, int segments)
    : impl_(std::make_unique<Impl>(geometry::tessellateScene(scene, segments))) {}

SceneRayCaster::~SceneRayCaster() = default;

double SceneRayCaster::castRay(const Vec3& origin, const Vec3& direction,
                               double max_distance) const {
  if (impl_->triangles.empty()) return kInf;
  const Kernel::Ray_3 ray(toPoint(origin),
                          Kernel::Vector_3(direction.x(), direction.y(), direction.z()));
  // All crossed triangles (ids only), nearest by Möller–Trumbore: first_intersection's
  // variant result trips g++ 12's -Wmaybe-uninitialized inside Boost.
  thread_local std::vector<std::vector<Triangle>::const_iterator> crossed;
  crossed.clear();
  impl_->tree.all_intersected_primitives(ray, std::back_inserter(crossed));
  double t = kInf;
  for (const auto& it : crossed) t = std::min(t, rayTriangleDistance(origin, direction, *it));
  return t <= max_distance ? t : kInf;
}

}  // namespace tauex::sensor
