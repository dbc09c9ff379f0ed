#pragma once

#include <vector>

#include "tauex/robot/robot_model.hpp"

namespace tauex::robot {

/// Poses of every link frame in the robot base frame B, X_BL[j] for joint j, at planning
/// configuration q (size model.dof(), [rad]).
/// \throws tauex::Error (invalid_argument) if q has the wrong size.
std::vector<Pose> linkPoses(const RobotModel& model, const VecX& q);

/// Same, writing into `X_BL` (resized to numJoints()); no allocation once sized.
void linkPoses(const RobotModel& model, const VecX& q, std::vector<Pose>& X_BL);

/// Pose of a link-attached frame in B given the link poses from linkPoses().
Pose framePose(const std::vector<Pose>& X_BL, const LinkFrame& frame);

/// Pose of the sensor frame S in the base frame, X_BS(q).
Pose sensorPose(const RobotModel& model, const VecX& q);

/// Pose of the tool frame T in the base frame, X_BT(q).
Pose toolPose(const RobotModel& model, const VecX& q);

}  // namespace tauex::robot
