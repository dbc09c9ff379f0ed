#include "tauex/geometry/volume.hpp"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>

namespace tauex::geometry {
namespace {
using Kernel = CGAL::Simple_cartesian<double>;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
using Primitive = CGAL::AABB_face_graph_triangle_primitive<Mesh>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;
using Inside = CGAL::Side_of_triangle_mesh<Mesh, Kernel>;

struct MeshSolid {
  Pose X_OW;
  Aabb bounds;
  std::unique_ptr<Mesh> mesh;
  std::unique_ptr<Inside> inside;
};
}  // namespace

struct SolidQuery::Impl {
  std::vector<Obstacle> primitives;
  std::vector<Aabb> primitive_bounds;
  std::vector<MeshSolid> meshes;
};

SolidQuery::SolidQuery(const Scene& scene) : impl_(std::make_unique<Impl>()) {
  for (const auto& o : scene.obstacles) {
    if (o.type != ShapeType::kMesh) {
      impl_->primitives.push_back(o);
      impl_->primitive_bounds.push_back(o.bounds());
      continue;
    }
    MeshSolid s;
    s.X_OW = o.X_WO.inverse();
    s.bounds = o.bounds();
    s.mesh = std::make_unique<Mesh>();
    std::vector<Mesh::Vertex_index> vs;
    for (const auto& v : o.mesh.vertices)
      vs.push_back(s.mesh->add_vertex(Point(v.x(), v.y(), v.z())));
    for (const auto& t : o.mesh.triangles) {
      s.mesh->add_face(vs[static_cast<std::size_t>(t[0])], vs[static_cast<std::size_t>(t[1])],
                       vs[static_cast<std::size_t>(t[2])]);
    }
    s.inside = std::make_unique<Inside>(*s.mesh);
    impl_->meshes.push_back(std::move(s));
  }
}

SolidQuery::~SolidQuery() = default;

bool SolidQuery::occupied(const Vec3& p_W) const {
  for (std::size_t i = 0; i < impl_->primitives.size(); ++i) {
    if (impl_->primitive_bounds[i].contains(p_W) && impl_->primitives[i].containsPrimitive(p_W)) {
      return true;
    }
  }
  for (const auto& m : impl_->meshes) {
    if (!m.bounds.contains(p_W)) continue;
    const Vec3 p = m.X_OW * p_W;
    if ((*m.inside)(Point(p.x(), p.y(), p.z())) != CGAL::ON_UNBOUNDED_SIDE) return true;
  }
  return false;
}

SceneVolumes sceneVolumes(const Scene& scene, double resolution) {
  SolidQuery solid(scene);
  SceneVolumes v;
  v.resolution = resolution;
  v.workspace = scene.workspace.volume();
  const Vec3 extent = scene.workspace.max - scene.workspace.min;
  const Eigen::Vector3i n = (extent / resolution).array().ceil().cast<int>();
  const Vec3 cell = extent.cwiseQuotient(n.cast<double>());
  long long inside = 0;
  for (int i = 0; i < n.x(); ++i) {
    for (int j = 0; j < n.y(); ++j) {
      for (int k = 0; k < n.z(); ++k) {
        const Vec3 c = scene.workspace.min + cell.cwiseProduct(Vec3(i + 0.5, j + 0.5, k + 0.5));
        inside += solid.occupied(c) ? 1 : 0;
      }
    }
  }
  v.occupied = static_cast<double>(inside) * cell.prod();
  v.free = v.workspace - v.occupied;
  return v;
}

}  // namespace tauex::geometry
