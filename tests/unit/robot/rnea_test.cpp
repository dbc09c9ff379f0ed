#include "tauex/robot/rnea.hpp"

#include <cmath>

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include "tauex/core/random.hpp"
#include "tauex/io/robot_io.hpp"
#include "testing/matchers.hpp"

namespace tauex::robot {
namespace {

constexpr double kG = 9.81;

std::string examplesDir() {
  return std::string(TAUEX_SOURCE_DIR) + "/api/examples/valid";
}

VecX randomIn(Rng& rng, const VecX& lo, const VecX& hi) {
  VecX q(lo.size());
  for (Eigen::Index i = 0; i < lo.size(); ++i) q[i] = rng.uniform(lo[i], hi[i]);
  return q;
}

VecX vec(std::initializer_list<double> v) {
  VecX x(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double d : v) x[i++] = d;
  return x;
}

TEST(RneaTest, PendulumMatchesClosedForm) {
  const RobotModel model = io::loadRobot(examplesDir() + "/robot_pendulum.json");
  const Rnea rnea(model);
  ASSERT_EQ(rnea.dof(), 1);
  // Bob of 1 kg at 0.5 m with I_yy = 1e-4 about its centre: M = m l² + I, g = m g l sin q.
  const double ml2 = 0.25 + 1e-4;
  for (double q : {-2.0, -0.3, 0.0, 0.7, 1.9}) {
    const VecX qv = vec({q});
    EXPECT_NEAR(rnea.massMatrix(qv)(0, 0), ml2, 1e-12);
    EXPECT_NEAR(rnea.gravity(qv)[0], 0.5 * kG * std::sin(q), 1e-12);
    EXPECT_NEAR(rnea.coriolis(qv, vec({3.0}))[0], 0.0, 1e-12);
    // A known torque: τ = M q̈ + m g l sin q.
    EXPECT_NEAR(rnea.inverseDynamics(qv, vec({1.5}), vec({-2.0}))[0],
                ml2 * -2.0 + 0.5 * kG * std::sin(q), 1e-12);
    EXPECT_NEAR(rnea.potentialEnergy(qv), -0.5 * kG * std::cos(q), 1e-12);
    EXPECT_NEAR(rnea.kineticEnergy(qv, vec({2.0})), 0.5 * ml2 * 4.0, 1e-12);
  }
}

TEST(RneaTest, PlanarTwoLinkMatchesTextbook) {
  const RobotModel model = io::loadRobot(examplesDir() + "/robot_planar2.json");
  const Rnea rnea(model);
  const double m1 = 2.0, m2 = 1.0, l1 = 1.0, c1 = 0.5, c2 = 0.4;
  const double i1 = 2.0 / 12.0, i2 = 1.0 * 0.8 * 0.8 / 12.0;
  Rng rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    const VecX q = randomIn(rng, vec({-3, -3}), vec({3, 3}));
    const VecX qd = randomIn(rng, vec({-4, -4}), vec({4, 4}));
    const VecX qdd = randomIn(rng, vec({-9, -9}), vec({9, 9}));
    const double cq2 = std::cos(q[1]), sq2 = std::sin(q[1]);
    MatX m(2, 2);
    m(0, 0) = i1 + i2 + m1 * c1 * c1 + m2 * (l1 * l1 + c2 * c2 + 2 * l1 * c2 * cq2);
    m(0, 1) = m(1, 0) = i2 + m2 * (c2 * c2 + l1 * c2 * cq2);
    m(1, 1) = i2 + m2 * c2 * c2;
    const double h = -m2 * l1 * c2 * sq2;
    const VecX cqd = vec({h * (2 * qd[0] * qd[1] + qd[1] * qd[1]), -h * qd[0] * qd[0]});
    const VecX g =
        vec({(m1 * c1 + m2 * l1) * kG * std::sin(q[0]) + m2 * c2 * kG * std::sin(q[0] + q[1]),
             m2 * c2 * kG * std::sin(q[0] + q[1])});
    EXPECT_TRUE(testing::matricesNear(rnea.massMatrix(q), m, 1e-12));
    EXPECT_TRUE(testing::matricesNear(rnea.coriolis(q, qd), cqd, 1e-12));
    EXPECT_TRUE(testing::matricesNear(rnea.gravity(q), g, 1e-12));
    EXPECT_TRUE(testing::matricesNear(rnea.inverseDynamics(q, qd, qdd), m * qdd + cqd + g, 1e-11));
  }
}

class RneaArm6Test : public ::testing::Test {
 protected:
  RobotModel model_ = io::loadRobot(testing::scenesDir() + "/robots/arm6.json");
  Rnea rnea_{model_};
};

TEST_F(RneaArm6Test, GravityIsTheGradientOfPotentialEnergy) {
  Rng rng(11);
  for (int trial = 0; trial < 100; ++trial) {
    const VecX q = randomIn(rng, model_.lowerLimits(), model_.upperLimits());
    VecX grad(6);
    const double h = 1e-6;
    for (int i = 0; i < 6; ++i) {
      VecX a = q, b = q;
      a[i] += h;
      b[i] -= h;
      grad[i] = (rnea_.potentialEnergy(a) - rnea_.potentialEnergy(b)) / (2 * h);
    }
    EXPECT_TRUE(testing::matricesNear(rnea_.gravity(q), grad, 1e-7));
  }
}

TEST_F(RneaArm6Test, MassMatrixIsSymmetricPositiveDefinite) {
  Rng rng(12);
  for (int trial = 0; trial < 100; ++trial) {
    const VecX q = randomIn(rng, model_.lowerLimits(), model_.upperLimits());
    const MatX m = rnea_.massMatrix(q);
    EXPECT_TRUE(testing::matricesNear(m, m.transpose(), 1e-14));
    EXPECT_EQ(Eigen::LLT<MatX>(m).info(), Eigen::Success);
  }
}

TEST_F(RneaArm6Test, PowerBalanceHoldsAlongMotion) {
  // d/dt (T + V) = q̇ᵀτ: checked by central differences along a smooth motion.
  const VecX q0 = model_.home();
  const VecX a = vec({0.3, -0.2, 0.4, -0.5, 0.6, -0.3});
  auto state = [&](double t, VecX& q, VecX& qd, VecX& qdd) {
    q = q0 + a * std::sin(t);
    qd = a * std::cos(t);
    qdd = -a * std::sin(t);
  };
  for (double t : {0.1, 0.5, 1.3}) {
    VecX q, qd, qdd;
    const double h = 1e-5;
    state(t + h, q, qd, qdd);
    const double e_plus = rnea_.kineticEnergy(q, qd) + rnea_.potentialEnergy(q);
    state(t - h, q, qd, qdd);
    const double e_minus = rnea_.kineticEnergy(q, qd) + rnea_.potentialEnergy(q);
    state(t, q, qd, qdd);
    const double power = qd.dot(rnea_.inverseDynamics(q, qd, qdd));
    EXPECT_NEAR((e_plus - e_minus) / (2 * h), power, 1e-6);
  }
}

TEST_F(RneaArm6Test, NoAllocationPathAgreesWithVecXPath) {
  Rng rng(13);
  const VecX q = randomIn(rng, model_.lowerLimits(), model_.upperLimits());
  const VecX qd = VecX::Constant(6, 0.7), qdd = VecX::Constant(6, -1.1);
  JointVec tau;
  rnea_.inverseDynamics(q, qd, qdd, tau);
  EXPECT_TRUE(testing::matricesNear(VecX(tau), rnea_.inverseDynamics(q, qd, qdd), 0.0));
}

}  // namespace
}  // namespace tauex::robot
