#include "tauex/core/types.hpp"

#include <cmath>

namespace tauex {

Mat3 rotationFromRpy(const Vec3& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Vec3::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Vec3::UnitX()))
      .toRotationMatrix();
}

Pose poseFromXyzRpy(const Vec3& xyz, const Vec3& rpy) {
  Pose x = Pose::Identity();
  x.linear() = rotationFromRpy(rpy);
  x.translation() = xyz;
  return x;
}

Vec3 rpyFromRotation(const Mat3& r) {
  const double pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  const double roll = std::atan2(r(2, 1), r(2, 2));
  const double yaw = std::atan2(r(1, 0), r(0, 0));
  return {roll, pitch, yaw};
}

}  // namespace tauex
