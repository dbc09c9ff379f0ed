#include "tauex/robot/kinematics.hpp"

namespace tauex::robot {

void linkPoses(const RobotModel& model, const VecX& q, std::vector<Pose>& X_BL) {
  model.checkSize(q);
  const auto& joints = model.joints();
  X_BL.resize(joints.size());
  for (std::size_t j = 0; j < joints.size(); ++j) {
    const Joint& jt = joints[j];
    const RobotModel::LinkPlacement& place = model.placement(static_cast<int>(j));
    // The link frame in its parent's, X_PL = X_PJ · R(axis, q_j), as Eigen's Transform::rotate
    // and product compute it (the same operations on the same operands; I · R is R, the
    // identity's zeros aside).
    Mat3 R_PL;
    if (place.constant) {
      R_PL = place.X_PL.linear();
    } else {
      const Mat3 turn = Eigen::AngleAxisd(q[model.planningIndex(static_cast<int>(j))], jt.axis)
                            .toRotationMatrix();
      R_PL = place.turns_only ? turn : Mat3(jt.X_PJ.linear() * turn);
    }
    const Vec3 p_PL = place.constant ? place.X_PL.translation() : jt.X_PJ.translation();
    Pose& X = X_BL[j];
    if (jt.parent < 0) {
      X.linear() = R_PL;
      X.translation() = p_PL;
    } else {
      const Pose& P = X_BL[static_cast<std::size_t>(jt.parent)];
      X.linear() = P.linear() * R_PL;
      X.translation() = P.linear() * p_PL + P.translation();
    }
    X.makeAffine();
  }
}

std::vector<Pose> linkPoses(const RobotModel& model, const VecX& q) {
  std::vector<Pose> X_BL;
  linkPoses(model, q, X_BL);
  return X_BL;
}

Pose framePose(const std::vector<Pose>& X_BL, const LinkFrame& frame) {
  return X_BL[static_cast<std::size_t>(frame.joint)] * frame.X_LF;
}

Pose sensorPose(const RobotModel& model, const VecX& q) {
  return framePose(linkPoses(model, q), model.sensor().mount);
}

Pose toolPose(const RobotModel& model, const VecX& q) {
  return framePose(linkPoses(model, q), model.tool());
}

}  // namespace tauex::robot
