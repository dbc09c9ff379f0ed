#include "tauex/geometry/mesh_io.hpp"

#include <filesystem>

#include <CGAL/Polygon_mesh_processing/IO/polygon_mesh_io.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>

#include "tauex/core/error.hpp"

namespace tauex::geometry {
namespace {
using Kernel = CGAL::Simple_cartesian<double>;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
namespace pmp = CGAL::Polygon_mesh_processing;
}  // namespace

TriangleMesh readTriangleMesh(const std::string& path, double scale, const std::string& where,
                              MeshInfo* info) {
  const auto kBad = ErrorCode::kInvalidScene;
  TAUEX_CHECK(std::filesystem::is_regular_file(path), kBad, where,
              "mesh file '" + path + "' does not exist");
  Mesh mesh;
  const bool ok = pmp::IO::read_polygon_mesh(path, mesh, CGAL::parameters::verbose(false));
  TAUEX_CHECK(ok && !mesh.is_empty(), kBad, where,
              "mesh file '" + path + "' could not be read as OBJ, OFF or STL");
  TAUEX_CHECK(CGAL::is_triangle_mesh(mesh), kBad, where,
              "mesh file '" + path + "' is not a triangle mesh");

  TriangleMesh out;
  std::vector<int> index(mesh.number_of_vertices() + mesh.number_of_removed_vertices(), -1);
  for (auto v : mesh.vertices()) {
    const auto& p = mesh.point(v);
    index[v.idx()] = static_cast<int>(out.vertices.size());
    out.vertices.emplace_back(scale * p.x(), scale * p.y(), scale * p.z());
  }
  for (auto f : mesh.faces()) {
    std::array<int, 3> tri{};
    int k = 0;
    for (auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) tri[k++] = index[v.idx()];
    out.triangles.push_back(tri);
  }
  if (info != nullptr) {
    info->closed = CGAL::is_closed(mesh);
    info->volume = 0.0;
    if (info->closed) {
      if (!pmp::is_outward_oriented(mesh)) pmp::reverse_face_orientations(mesh);
      info->volume = pmp::volume(mesh) * scale * scale * scale;
    }
  }
  return out;
}

}  // namespace tauex::geometry
