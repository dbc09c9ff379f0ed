#pragma once

#include <cstddef>
#include <memory>

#include "tauex/geometry/scene.hpp"

namespace tauex::sensor {

/// Ground-truth ray casting against a static world: the scene's obstacles tessellated into
/// triangles (geometry::tessellateScene) in a CGAL AABB tree, built once at construction.
/// Const queries are thread-safe.
class SceneRayCaster {
 public:
  /// \param segments circle subdivision of the tessellated spheres, cylinders and capsules
  explicit SceneRayCaster(const geometry::Scene& scene, int segments = 32);
  ~SceneRayCaster();
  SceneRayCaster(const SceneRayCaster&) = delete;
  SceneRayCaster& operator=(const SceneRayCaster&) = delete;

  /// Distance [m] from `origin` (W) along the unit `direction` to the first triangle, or
  /// +infinity if none lies within max_distance [m].
  double castRay(const Vec3& origin, const Vec3& direction, double max_distance) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tauex::sensor
