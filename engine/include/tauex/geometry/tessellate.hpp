#pragma once

#include "tauex/geometry/scene.hpp"

namespace tauex::geometry {

/// Triangles of one obstacle's surface in the world frame W [m], outward-facing
/// (counter-clockwise seen from outside), closed. Boxes and meshes are exact; spheres,
/// cylinders and capsules are inscribed polyhedra with `segments` (≥ 3) vertices around each
/// circle (the polyhedron lies inside the true surface, at most r·(1 − cos(π/segments)) from it).
/// \throws tauex::Error (invalid_argument) if segments < 3.
TriangleMesh tessellate(const Obstacle& obstacle, int segments = 32);

/// All obstacles of a scene tessellated into one world-frame mesh (see tessellate()).
TriangleMesh tessellateScene(const Scene& scene, int segments = 32);

}  // namespace tauex::geometry
