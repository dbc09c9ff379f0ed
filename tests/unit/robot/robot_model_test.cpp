#include "tauex/robot/robot_model.hpp"

#include <gtest/gtest.h>

#include "tauex/io/robot_io.hpp"
#include "testing/matchers.hpp"

namespace tauex::robot {
namespace {

RobotModel arm6() {
  return io::loadRobot(testing::scenesDir() + "/robots/arm6.json");
}

TEST(RobotModelTest, Arm6HasSixPlanningJointsAndAFixedGripper) {
  const RobotModel m = arm6();
  EXPECT_EQ(m.numJoints(), 8);
  EXPECT_EQ(m.dof(), 6);
  EXPECT_EQ(m.planningIndex(6), -1);
  EXPECT_EQ(m.planningIndex(7), -1);
  EXPECT_EQ(m.planningJoint(5), 5);
  EXPECT_TRUE(m.withinLimits(m.home()));
  double mass = 0;
  for (const auto& j : m.joints()) mass += j.inertia.mass;
  // Upper arm 2.0, forearm 1.5, hand with sensor 0.6, plus light shoulder/wrist yokes.
  EXPECT_NEAR(mass, 4.6, 0.01);
}

TEST(RobotModelTest, SelfCollisionIgnoresParentChild) {
  const RobotModel m = arm6();
  EXPECT_TRUE(m.selfCollisionIgnored(2, 3));   // upper arm – forearm
  EXPECT_FALSE(m.selfCollisionIgnored(2, 5));  // upper arm – hand
}

TEST(RobotModelTest, CheckConfigurationNamesTheJoint) {
  const RobotModel m = arm6();
  VecX q = m.home();
  q[3] = 10.0;
  TAUEX_EXPECT_ERROR(m.checkConfiguration(q, "start"), ErrorCode::kInvalidArgument, "start[3]");
  TAUEX_EXPECT_ERROR(m.checkConfiguration(VecX::Zero(5), "goal"), ErrorCode::kInvalidArgument,
                     "goal");
  q[3] = NAN;
  TAUEX_EXPECT_ERROR(m.checkConfiguration(q, "start"), ErrorCode::kInvalidArgument, "start[3]");
}

TEST(RobotModelTest, RejectsNonPhysicalInertia) {
  RobotDescription d = arm6().data();
  d.joints[2].inertia.inertia_com = Vec3(1.0, 0.1, 0.1).asDiagonal();
  TAUEX_EXPECT_ERROR(RobotModel{d}, ErrorCode::kInvalidRobot, "joints[2].link.inertia");
  d = arm6().data();
  d.joints[2].inertia.inertia_com(0, 0) = -1;
  TAUEX_EXPECT_ERROR(RobotModel{d}, ErrorCode::kInvalidRobot, "joints[2].link.inertia");
}

TEST(RobotModelTest, RejectsInvertedLimitsAndBadHome) {
  RobotDescription d = arm6().data();
  std::swap(d.joints[1].position_min, d.joints[1].position_max);
  TAUEX_EXPECT_ERROR(RobotModel{d}, ErrorCode::kInvalidRobot, "joints[1].limits.position");
  d = arm6().data();
  d.home.pop_back();
  TAUEX_EXPECT_ERROR(RobotModel{d}, ErrorCode::kInvalidRobot, "home");
}

}  // namespace
}  // namespace tauex::robot
