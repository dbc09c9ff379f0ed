#include "tauex/trajectory/quintic.hpp"

#include <gtest/gtest.h>

#include "testing/matchers.hpp"

namespace tauex::trajectory {
namespace {

TEST(QuinticTest, BlendMeetsBoundaryConditions) {
  const QuinticBlend a = quinticBlend(0.0), b = quinticBlend(1.0), h = quinticBlend(0.5);
  EXPECT_EQ(a.p, 0.0);
  EXPECT_EQ(a.dp, 0.0);
  EXPECT_EQ(a.ddp, 0.0);
  EXPECT_EQ(b.p, 1.0);
  EXPECT_EQ(b.dp, 0.0);
  EXPECT_EQ(b.ddp, 0.0);
  EXPECT_NEAR(h.p, 0.5, 1e-15);
  EXPECT_NEAR(h.dp, 1.875, 1e-15);
  EXPECT_NEAR(h.ddp, 0.0, 1e-14);
  // Interior formulas are continuous with the clamped ends.
  EXPECT_NEAR(quinticBlend(1e-9).dp, 0.0, 1e-15);
  EXPECT_NEAR(quinticBlend(1.0 - 1e-9).ddp, 0.0, 1e-6);
}

TEST(QuinticTest, DerivativesMatchFiniteDifferences) {
  VecX q0(3), q1(3);
  q0 << 0.1, -0.4, 1.0;
  q1 << 1.2, 0.3, -0.5;
  const QuinticTrajectory traj(q0, q1, 0.4);
  VecX q, qd, qdd;
  traj.evaluate(0.0, q, qd, qdd);
  EXPECT_TRUE(testing::matricesNear(q, q0, 0.0));
  EXPECT_TRUE(testing::matricesNear(qd, VecX::Zero(3), 0.0));
  EXPECT_TRUE(testing::matricesNear(qdd, VecX::Zero(3), 0.0));
  traj.evaluate(0.4, q, qd, qdd);
  EXPECT_TRUE(testing::matricesNear(q, q1, 1e-15));
  EXPECT_TRUE(testing::matricesNear(qd, VecX::Zero(3), 0.0));
  EXPECT_TRUE(testing::matricesNear(qdd, VecX::Zero(3), 0.0));
  const double h = 1e-6;
  for (double t : {0.05, 0.13, 0.2, 0.37}) {
    traj.evaluate(t, q, qd, qdd);
    VecX qp, qdp, qddp, qm, qdm, qddm;
    traj.evaluate(t + h, qp, qdp, qddp);
    traj.evaluate(t - h, qm, qdm, qddm);
    EXPECT_TRUE(testing::matricesNear(qd, (qp - qm) / (2 * h), 1e-7));
    EXPECT_TRUE(testing::matricesNear(qdd, (qdp - qdm) / (2 * h), 1e-6));
  }
}

TEST(QuinticTest, TwiceTheDurationHalvesTheSpeed) {
  const VecX q0 = VecX::Zero(2), q1 = VecX::Ones(2);
  const QuinticTrajectory fast(q0, q1, 0.5);
  const QuinticTrajectory slow(q0, q1, 1.0);
  EXPECT_DOUBLE_EQ(slow.duration(), 1.0);
  VecX q, qd, qdd, qs, qds, qdds;
  fast.evaluate(0.2, q, qd, qdd);
  slow.evaluate(0.4, qs, qds, qdds);
  EXPECT_TRUE(testing::matricesNear(qs, q, 1e-15));
  EXPECT_TRUE(testing::matricesNear(qds, qd / 2.0, 1e-14));
  EXPECT_TRUE(testing::matricesNear(qdds, qdd / 4.0, 1e-13));
}

TEST(QuinticTest, BadInputIsRejected) {
  TAUEX_EXPECT_ERROR(QuinticTrajectory(VecX::Zero(2), VecX::Zero(3), 1.0),
                     ErrorCode::kInvalidArgument, "q1");
  TAUEX_EXPECT_ERROR(QuinticTrajectory(VecX::Zero(2), VecX::Zero(2), 0.0),
                     ErrorCode::kInvalidArgument, "duration");
  VecX bad = VecX::Zero(2);
  bad[1] = std::nan("");
  TAUEX_EXPECT_ERROR(QuinticTrajectory(bad, VecX::Zero(2), 1.0), ErrorCode::kInvalidArgument, "q0");
}

}  // namespace
}  // namespace tauex::trajectory
