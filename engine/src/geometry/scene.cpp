#include "tauex/geometry/scene.hpp"

#include <algorithm>
#include <cmath>

namespace tauex::geometry {

const char* shapeTypeName(ShapeType type) {
  switch (type) {
    case ShapeType::kBox: return "box";
    case ShapeType::kSphere: return "sphere";
    case ShapeType::kCylinder: return "cylinder";
    case ShapeType::kCapsule: return "capsule";
    case ShapeType::kMesh: return "mesh";
  }
  return "unknown";
}

bool Obstacle::containsPrimitive(const Vec3& p_W) const {
  const Vec3 p = X_WO.inverse() * p_W;
  switch (type) {
    case ShapeType::kBox: return (p.cwiseAbs().array() <= 0.5 * size.array()).all();
    case ShapeType::kSphere: return p.squaredNorm() <= radius * radius;
    case ShapeType::kCylinder:
      return std::abs(p.z()) <= 0.5 * length && p.head<2>().squaredNorm() <= radius * radius;
    case ShapeType::kCapsule: {
      const double z = std::clamp(p.z(), -0.5 * length, 0.5 * length);
      return (p - Vec3(0, 0, z)).squaredNorm() <= radius * radius;
    }
    case ShapeType::kMesh: return false;
  }
  return false;
}

Aabb Obstacle::bounds() const {
  // Bounding box in the obstacle frame, then its eight corners moved to W.
  Vec3 lo = Vec3::Zero();
  Vec3 hi = Vec3::Zero();
  switch (type) {
    case ShapeType::kBox: hi = 0.5 * size; break;
    case ShapeType::kSphere: hi = Vec3::Constant(radius); break;
    case ShapeType::kCylinder: hi = Vec3(radius, radius, 0.5 * length); break;
    case ShapeType::kCapsule: hi = Vec3(radius, radius, 0.5 * length + radius); break;
    case ShapeType::kMesh: {
      lo = Vec3::Constant(INFINITY);
      hi = Vec3::Constant(-INFINITY);
      for (const auto& v : mesh.vertices) {
        lo = lo.cwiseMin(v);
        hi = hi.cwiseMax(v);
      }
      break;
    }
  }
  if (type != ShapeType::kMesh) lo = -hi;
  Aabb box{Vec3::Constant(INFINITY), Vec3::Constant(-INFINITY)};
  for (int c = 0; c < 8; ++c) {
    const Vec3 corner((c & 1) ? hi.x() : lo.x(), (c & 2) ? hi.y() : lo.y(),
                      (c & 4) ? hi.z() : lo.z());
    const Vec3 w = X_WO * corner;
    box.min = box.min.cwiseMin(w);
    box.max = box.max.cwiseMax(w);
  }
  return box;
}

VecX Scene::startOr(const VecX& home) const {
  if (start.empty()) return home;
  return Eigen::Map<const VecX>(start.data(), static_cast<Eigen::Index>(start.size()));
}

}  // namespace tauex::geometry
