#include "tauex/trajectory/cubic_spline.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "testing/matchers.hpp"

namespace tauex::trajectory {
namespace {

std::vector<VecX> samplePath() {
  std::vector<VecX> path(4, VecX(2));
  path[0] << 0.0, 0.0;
  path[1] << 0.6, 0.8;   // length 1
  path[2] << 0.6, 0.8;   // repeated vertex
  path[3] << 0.6, -1.2;  // length 2
  return path;
}

TEST(CubicSplineTest, InterpolatesWithZeroEndVelocity) {
  const auto path = samplePath();
  const auto s = CubicSplineTrajectory::withAverageSpeed(path, 0.5);
  EXPECT_DOUBLE_EQ(s.length(), 3.0);
  EXPECT_DOUBLE_EQ(s.duration(), 6.0);
  ASSERT_EQ(s.vertexTimes().size(), 4u);
  EXPECT_DOUBLE_EQ(s.vertexTimes()[1], 2.0);
  EXPECT_DOUBLE_EQ(s.vertexTimes()[2], 2.0);
  EXPECT_DOUBLE_EQ(s.vertexTimes()[3], 6.0);
  for (std::size_t k = 0; k < path.size(); ++k) {
    EXPECT_TRUE(testing::matricesNear(s.position(s.vertexTimes()[k]), path[k], 1e-14));
  }
  VecX q, qd, qdd;
  s.evaluate(0.0, q, qd, qdd);
  EXPECT_TRUE(testing::matricesNear(qd, VecX::Zero(2), 1e-14));
  s.evaluate(6.0, q, qd, qdd);
  EXPECT_TRUE(testing::matricesNear(qd, VecX::Zero(2), 1e-14));
}

TEST(CubicSplineTest, VelocityAndAccelerationAreContinuousAtKnots) {
  const auto s = CubicSplineTrajectory::withDuration(samplePath(), 3.0);
  const double tk = s.vertexTimes()[1];
  const double h = 1e-9;
  VecX q1, qd1, qdd1, q2, qd2, qdd2;
  s.evaluate(tk - h, q1, qd1, qdd1);
  s.evaluate(tk + h, q2, qd2, qdd2);
  EXPECT_TRUE(testing::matricesNear(qd1, qd2, 1e-7));
  EXPECT_TRUE(testing::matricesNear(qdd1, qdd2, 1e-6));
  // Derivatives match finite differences inside a segment.
  VecX q, qd, qdd, qp, qdp, qddp, qm, qdm, qddm;
  const double t = 2.1, d = 1e-6;
  s.evaluate(t, q, qd, qdd);
  s.evaluate(t + d, qp, qdp, qddp);
  s.evaluate(t - d, qm, qdm, qddm);
  EXPECT_TRUE(testing::matricesNear(qd, (qp - qm) / (2 * d), 1e-7));
  EXPECT_TRUE(testing::matricesNear(qdd, (qdp - qdm) / (2 * d), 1e-6));
}

TEST(CubicSplineTest, TwoPointSplineIsTheCubicRestToRest) {
  std::vector<VecX> path = {VecX::Zero(1), VecX::Ones(1)};
  const auto s = CubicSplineTrajectory::withDuration(path, 2.0);
  // Clamped cubic between two points: q(t) = 3(t/T)² − 2(t/T)³.
  for (double t : {0.3, 1.0, 1.7}) {
    const double u = t / 2.0;
    EXPECT_NEAR(s.position(t)[0], 3 * u * u - 2 * u * u * u, 1e-14);
  }
}

TEST(CubicSplineTest, TwiceTheDurationHalvesTheSpeedAndAZeroLengthPathHolds) {
  const auto s = CubicSplineTrajectory::withDuration(samplePath(), 3.0);
  const auto slow = CubicSplineTrajectory::withDuration(samplePath(), 6.0);
  EXPECT_DOUBLE_EQ(slow.duration(), 6.0);
  VecX q, qd, qdd, qs, qds, qdds;
  s.evaluate(1.1, q, qd, qdd);
  slow.evaluate(2.2, qs, qds, qdds);
  EXPECT_TRUE(testing::matricesNear(qs, q, 1e-13));
  EXPECT_TRUE(testing::matricesNear(qds, qd / 2.0, 1e-13));
  EXPECT_TRUE(testing::matricesNear(qdds, qdd / 4.0, 1e-13));

  const std::vector<VecX> still = {VecX::Constant(2, 0.3), VecX::Constant(2, 0.3)};
  const auto hold = CubicSplineTrajectory::withDuration(still, 1.5);
  EXPECT_DOUBLE_EQ(hold.duration(), 1.5);
  hold.evaluate(0.7, q, qd, qdd);
  EXPECT_TRUE(testing::matricesNear(q, still[0], 0.0));
  EXPECT_TRUE(testing::matricesNear(qd, VecX::Zero(2), 0.0));
}

TEST(CubicSplineTest, BadInputIsRejected) {
  TAUEX_EXPECT_ERROR(CubicSplineTrajectory::withAverageSpeed({}, 1.0), ErrorCode::kInvalidPath,
                     "path");
  TAUEX_EXPECT_ERROR(CubicSplineTrajectory::withAverageSpeed(samplePath(), 0.0),
                     ErrorCode::kInvalidArgument, "speed");
  TAUEX_EXPECT_ERROR(CubicSplineTrajectory::withAverageSpeed(samplePath(), -1.0),
                     ErrorCode::kInvalidArgument, "speed");
  TAUEX_EXPECT_ERROR(CubicSplineTrajectory::withDuration(samplePath(), 0.0),
                     ErrorCode::kInvalidArgument, "duration");
  auto path = samplePath();
  path[2] = VecX::Zero(3);
  TAUEX_EXPECT_ERROR(CubicSplineTrajectory::withDuration(path, 1.0), ErrorCode::kInvalidPath,
                     "path[2]");
  path = samplePath();
  path[1][0] = std::nan("");
  TAUEX_EXPECT_ERROR(CubicSplineTrajectory::withDuration(path, 1.0), ErrorCode::kInvalidPath,
                     "path[1]");
}

}  // namespace
}  // namespace tauex::trajectory
