#include "tauex/robot/kinematics.hpp"

#include <gtest/gtest.h>

#include "tauex/core/random.hpp"
#include "tauex/io/robot_io.hpp"
#include "tauex/robot/collision_geometry.hpp"
#include "testing/matchers.hpp"

namespace tauex::robot {
namespace {

class KinematicsTest : public ::testing::Test {
 protected:
  RobotModel model_ = io::loadRobot(testing::scenesDir() + "/robots/arm6.json");

  VecX randomConfiguration(Rng& rng) const {
    VecX q(model_.dof());
    for (int i = 0; i < model_.dof(); ++i) {
      q[i] = rng.uniform(model_.lowerLimits()[i], model_.upperLimits()[i]);
    }
    return q;
  }
};

TEST_F(KinematicsTest, ZeroConfigurationHangsStraightDown) {
  const VecX q = VecX::Zero(6);
  const Pose X_BT = toolPose(model_, q);
  // Upper arm 0.30 + forearm 0.28 + hand 0.12 below the shoulder.
  EXPECT_TRUE(testing::matricesNear(X_BT.translation(), Vec3(0, 0, -0.70), 1e-12));
  // The sensor looks along the arm, down.
  const Pose X_BS = sensorPose(model_, q);
  EXPECT_TRUE(testing::matricesNear(X_BS.linear() * Vec3::UnitZ(), Vec3(0, 0, -1), 1e-12));
}

TEST_F(KinematicsTest, ElbowFlexionMovesHandForward) {
  VecX q = VecX::Zero(6);
  q[3] = M_PI / 2;  // forearm horizontal
  const Pose X_BT = toolPose(model_, q);
  EXPECT_TRUE(testing::matricesNear(X_BT.translation(), Vec3(0.40, 0, -0.30), 1e-12));
}

TEST_F(KinematicsTest, LinkDistancesAreRigid) {
  Rng rng(1);
  for (int k = 0; k < 200; ++k) {
    const auto X = linkPoses(model_, randomConfiguration(rng));
    EXPECT_NEAR((X[3].translation() - X[2].translation()).norm(), 0.30, 1e-12);
    EXPECT_NEAR((X[4].translation() - X[3].translation()).norm(), 0.28, 1e-12);
    EXPECT_NEAR(X[5].linear().determinant(), 1.0, 1e-12);
  }
}

TEST(KinematicsChainTest, LinkPosesAreEachJointsTransformChainedBitwise) {
  // The chain X_BL[j] = X_BL[parent] · X_PJ · R(axis, q_j), written with Eigen's Transform
  // operations: the robots with joint frames that only translate (arm6) and that also rotate
  // (the URDF-imported UR5e and Panda).
  for (const std::string robot : {"arm6", "ur5e", "panda"}) {
    SCOPED_TRACE(robot);
    const RobotModel model = io::loadRobot(testing::scenesDir() + "/robots/" + robot + ".json");
    Rng rng(3);
    std::vector<Pose> X_BL;
    for (int k = 0; k < 200; ++k) {
      VecX q(model.dof());
      for (int i = 0; i < model.dof(); ++i) {
        q[i] = rng.uniform(model.lowerLimits()[i], model.upperLimits()[i]);
      }
      if (k == 0) q.setZero();
      linkPoses(model, q, X_BL);
      std::vector<Pose> chain(model.joints().size());
      for (std::size_t j = 0; j < chain.size(); ++j) {
        const Joint& jt = model.joints()[j];
        const int i = model.planningIndex(static_cast<int>(j));
        Pose X_PL = jt.X_PJ;
        X_PL.rotate(Eigen::AngleAxisd(i >= 0 ? q[i] : jt.fixed_position, jt.axis));
        chain[j] = jt.parent < 0 ? X_PL : chain[static_cast<std::size_t>(jt.parent)] * X_PL;
        ASSERT_TRUE(X_BL[j].matrix() == chain[j].matrix()) << "link " << j << ", sample " << k;
      }
      // The capsules in W: each link's pose in W applied to its capsule's ends.
      const Pose X_WB =
          Eigen::Translation3d(0.1, -0.2, 0.3) * Eigen::AngleAxisd(0.4, Vec3::UnitZ());
      std::vector<WorldCapsule> capsules;
      worldCapsules(model, X_WB, q, capsules);
      std::size_t c = 0;
      for (std::size_t j = 0; j < chain.size(); ++j) {
        const Pose X_WL = X_WB * chain[j];
        for (const Capsule& cap : model.joints()[j].collision) {
          ASSERT_LT(c, capsules.size());
          EXPECT_EQ(capsules[c].joint, static_cast<int>(j));
          ASSERT_TRUE(capsules[c].p0 == X_WL * cap.p0 && capsules[c].p1 == X_WL * cap.p1)
              << "capsule " << c << ", sample " << k;
          ++c;
        }
      }
      EXPECT_EQ(c, capsules.size());
    }
  }
}

}  // namespace
}  // namespace tauex::robot
