#pragma once

#include <array>
#include <string>
#include <vector>

#include "tauex/core/types.hpp"

namespace tauex::geometry {

/// An axis-aligned box [min, max] in the world frame W [m].
struct Aabb {
  Vec3 min = Vec3::Zero();
  Vec3 max = Vec3::Zero();
  double volume() const { return (max - min).prod(); }
  bool contains(const Vec3& p) const {
    return (p.array() >= min.array()).all() && (p.array() <= max.array()).all();
  }
};

/// A triangle mesh in its own frame [m]; triangles index into `vertices`.
struct TriangleMesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<int, 3>> triangles;
};

/// The kind of an obstacle.
enum class ShapeType { kBox, kSphere, kCylinder, kCapsule, kMesh };

/// Stable name of a shape type: "box", "sphere", "cylinder", "capsule", "mesh".
const char* shapeTypeName(ShapeType type);

/// One static obstacle, posed in W. Boxes are centred at their frame origin with full extents
/// `size`; cylinders and capsules are centred with their axis along the frame's z and a
/// `length` between the end centres; meshes are given in their frame.
struct Obstacle {
  std::string name;
  ShapeType type = ShapeType::kBox;
  Pose X_WO = Pose::Identity();
  Vec3 size = Vec3::Zero();  ///< box: full extents [m]
  double radius = 0.0;       ///< sphere, cylinder, capsule [m]
  double length = 0.0;       ///< cylinder height, capsule segment length [m]
  std::string mesh_file;     ///< mesh: the file it came from (relative to the scene)
  TriangleMesh mesh;         ///< mesh: triangles in the obstacle frame
  double mesh_volume = 0.0;  ///< mesh: enclosed volume [m³]
  double mesh_scale = 1.0;   ///< mesh: the factor the file's coordinates were scaled by

  /// Whether the world point p_W lies inside the solid (closed meshes only for kMesh; see
  /// geometry/volume.hpp for meshes).
  bool containsPrimitive(const Vec3& p_W) const;
  /// World-frame bounding box of the obstacle.
  Aabb bounds() const;
};

/// The region assumed free at the start of an exploration: a ball in W.
struct SafeRegion {
  Vec3 center = Vec3::Zero();  ///< [m], world frame
  double radius = 0.0;         ///< [m]
};

/// A static world for one robot: the workspace box, the obstacles, where the robot stands and
/// how it starts. Immutable once loaded; share it read-only.
struct Scene {
  std::string id;
  std::string name;
  std::string description;
  std::string robot = "arm6";    ///< id of the robot the scene is made for
  Aabb workspace;                ///< the box that is mapped/explored, world frame
  Pose X_WB = Pose::Identity();  ///< robot base pose in W
  std::vector<double> start;     ///< start configuration [rad] (planning joints)
  SafeRegion safe_region;
  std::vector<Obstacle> obstacles;
  /// Default coverage goal region (a box in W); empty (zero volume) when not declared.
  Aabb coverage_goal;

  /// The start configuration, or `home` when the scene declares none.
  VecX startOr(const VecX& home) const;
};

}  // namespace tauex::geometry
