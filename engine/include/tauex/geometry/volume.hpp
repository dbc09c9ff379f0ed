#pragma once

#include <memory>

#include "tauex/geometry/scene.hpp"

namespace tauex::geometry {

/// Point-membership queries against all obstacles of a scene: primitives in closed form, closed
/// meshes through a CGAL AABB tree. Build once per scene; const queries are thread-safe.
class SolidQuery {
 public:
  explicit SolidQuery(const Scene& scene);
  ~SolidQuery();
  SolidQuery(const SolidQuery&) = delete;
  SolidQuery& operator=(const SolidQuery&) = delete;

  /// Whether the world point p_W [m] lies inside (or on) any obstacle.
  bool occupied(const Vec3& p_W) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Volumes of a scene's workspace [m³], estimated on a grid of cell centres at `resolution`
/// [m] (the map resolution by default): the workspace box, the part of it inside obstacles, and
/// the rest (free).
struct SceneVolumes {
  double workspace = 0.0;
  double occupied = 0.0;
  double free = 0.0;
  double resolution = 0.0;
};

/// Grid estimate of the free and occupied volume of the workspace.
SceneVolumes sceneVolumes(const Scene& scene, double resolution = 0.04);

}  // namespace tauex::geometry
