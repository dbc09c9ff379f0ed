#include "tauex/robot/collision_geometry.hpp"

#include <algorithm>

#include "tauex/robot/kinematics.hpp"

namespace tauex::robot {

void worldCapsules(const RobotModel& model, const Pose& X_WB, const VecX& q,
                   std::vector<WorldCapsule>& out) {
  thread_local std::vector<Pose> X_BL;
  linkPoses(model, q, X_BL);
  worldCapsules(model, X_WB, X_BL, out);
}

void worldCapsules(const RobotModel& model, const Pose& X_WB, const std::vector<Pose>& X_BL,
                   std::vector<WorldCapsule>& out) {
  out.clear();
  for (int j = 0; j < model.numJoints(); ++j) {
    const auto& capsules = model.joints()[static_cast<std::size_t>(j)].collision;
    if (capsules.empty()) continue;
    const Pose X_WL = X_WB * X_BL[static_cast<std::size_t>(j)];
    for (const Capsule& c : capsules) {
      out.push_back({j, X_WL * c.p0, X_WL * c.p1, c.radius});
    }
  }
}

double pointSegmentDistanceSquared(const Vec3& x, const Vec3& p0, const Vec3& p1) {
  const Vec3 d = p1 - p0;
  const double len2 = d.squaredNorm();
  const double t = len2 > 0 ? std::clamp((x - p0).dot(d) / len2, 0.0, 1.0) : 0.0;
  return (p0 + t * d - x).squaredNorm();
}

double segmentSegmentDistanceSquared(const Vec3& p0, const Vec3& p1, const Vec3& q0,
                                     const Vec3& q1) {
  // Ericson, Real-Time Collision Detection, 5.1.9.
  const Vec3 d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  constexpr double kEps = 1e-18;
  double s = 0, t = 0;
  if (a <= kEps && e <= kEps) return r.squaredNorm();
  if (a <= kEps) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= kEps) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > kEps ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return (p0 + s * d1 - (q0 + t * d2)).squaredNorm();
}

}  // namespace tauex::robot
