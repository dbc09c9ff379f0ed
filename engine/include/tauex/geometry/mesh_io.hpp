#pragma once

#include <string>

#include "tauex/geometry/scene.hpp"

namespace tauex::geometry {

/// Properties of a loaded mesh that validation needs.
struct MeshInfo {
  bool closed = false;  ///< every edge has two incident triangles
  double volume = 0.0;  ///< enclosed volume [m³] (meaningful only when closed)
};

/// Reads an OBJ, OFF or STL triangle mesh with CGAL, scaled by `scale`.
/// \throws tauex::Error (invalid_scene) at `where` if the file is missing, unreadable, empty,
///         or not made of triangles.
TriangleMesh readTriangleMesh(const std::string& path, double scale, const std::string& where,
                              MeshInfo* info = nullptr);

}  // namespace tauex::geometry
