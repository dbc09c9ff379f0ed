#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace tauex {

/// Fixed-size and dynamic Eigen aliases used across the engine. All quantities are SI.
using Vec3 = Eigen::Vector3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat3 = Eigen::Matrix3d;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using VecX = Eigen::VectorXd;
using MatX = Eigen::MatrixXd;
using Quat = Eigen::Quaterniond;

/// A rigid transform. Named by Drake's monogram convention: `X_AB` is the pose of frame B in
/// frame A, so `p_A = X_AB * p_B`.
using Pose = Eigen::Isometry3d;

/// Rotation from roll-pitch-yaw angles [rad], applied as R = Rz(yaw) * Ry(pitch) * Rx(roll)
/// (the URDF convention).
Mat3 rotationFromRpy(const Vec3& rpy);

/// Pose from a translation [m] and roll-pitch-yaw angles [rad].
Pose poseFromXyzRpy(const Vec3& xyz, const Vec3& rpy);

/// Roll-pitch-yaw angles [rad] of a rotation matrix (inverse of rotationFromRpy away from
/// pitch = ±π/2).
Vec3 rpyFromRotation(const Mat3& r);

}  // namespace tauex
