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
    // No velocity-product torque on one joint: C q̇ = ID(q, q̇, 0) − g(q) = 0.
    EXPECT_NEAR(rnea.inverseDynamics(qv, vec({3.0}), vec({0.0}))[0] - rnea.gravity(qv)[0], 0.0,
                1e-12);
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
    EXPECT_TRUE(testing::matricesNear(
        VecX(rnea.inverseDynamics(q, qd, VecX::Zero(2)) - rnea.gravity(q)), cqd, 1e-12));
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

// UR5e gravity torques by hand from UR's published parameters. Joints 2–4 (and 6 when joint 5 is
// at 0) turn about the same horizontal axis, −y of the base at q₁ = 0, so with q₅ = 0 the arm is
// a planar chain in the vertical plane through the shoulder: a torque is g·Σ m·(horizontal
// lever), and joint 5's is g·sin φ₄·Σ m·(offset along that axis). Rotations about the chain's
// axis by φ: (x, z) ↦ (x cos φ − z sin φ, x sin φ + z cos φ). Positions relative to the shoulder
// (0, 0, d₁); the base yaw q₁ changes nothing.
VecX ur5eGravityByHand(const VecX& q) {
  const double d5 = 0.0997, d6 = 0.0996, a2 = -0.425, a3 = -0.3922;
  const double m2 = 8.058, m3 = 2.846, m4 = 1.37, m5 = 1.3, m6 = 0.365, mc = 0.072;
  using P = Eigen::Vector2d;  // (x, z)
  auto rot = [](double phi, const P& v) {
    return P(v.x() * std::cos(phi) - v.y() * std::sin(phi),
             v.x() * std::sin(phi) + v.y() * std::cos(phi));
  };
  const double phi2 = q[1], phi3 = q[1] + q[2], phi4 = q[1] + q[2] + q[3], phi6 = phi4 + q[5];
  const P elbow = rot(phi2, P(a2, 0));
  const P wrist = elbow + rot(phi3, P(a3, 0));
  const P c2 = rot(phi2, P(a2 + 0.2125, 0));           // com [0.2125, 0, 0.11336] in F2
  const P c3 = elbow + rot(phi3, P(a3 + 0.15, 0));     // com [0.15, 0, 0.0265] in F3
  const P c4 = wrist + rot(phi4, P(0, -0.01634));      // com [0, -0.0018, 0.01634] in F4
  const P f5 = wrist + rot(phi4, P(0, -d5));           // F5 = F6 origin in the plane
  const P c5 = wrist + rot(phi4, P(0, -d5 + 0.0018));  // com [0, 0.0018, 0.01634] in F5
  const P c6 = f5;                                     // com [0, 0, -0.001159] in F6: on the axis
  const P cc = f5 + rot(phi6, P(0, 0.065));            // camera 0.065 along y6
  const double g = 9.81;
  VecX tau = VecX::Zero(6);
  tau[1] = g * (m2 * c2.x() + m3 * c3.x() + m4 * c4.x() + m5 * c5.x() + m6 * c6.x() + mc * cc.x());
  tau[2] = g * (m3 * (c3.x() - elbow.x()) + m4 * (c4.x() - elbow.x()) + m5 * (c5.x() - elbow.x()) +
                m6 * (c6.x() - elbow.x()) + mc * (cc.x() - elbow.x()));
  tau[3] = g * (m4 * (c4.x() - wrist.x()) + m5 * (c5.x() - wrist.x()) + m6 * (c6.x() - wrist.x()) +
                mc * (cc.x() - wrist.x()));
  // Offsets along −y₀ from F4's origin (d₄ out of the plane): link 5's com 0.01634 along z5,
  // link 6's 0.001159 back along z6, the camera 0.0125 along z6.
  tau[4] = g * std::sin(phi4) * (m5 * -0.01634 + m6 * (-d6 + 0.001159) + mc * (-d6 - 0.0125));
  tau[5] = g * mc * (cc.x() - f5.x());
  return tau;
}

TEST(RneaUr5eTest, GravityTorquesMatchAHandComputationAtTwoPoses) {
  const RobotModel model = io::loadRobot(testing::scenesDir() + "/robots/ur5e.json");
  const Rnea rnea(model);
  // UR's zero pose (upper arm and forearm horizontal along −x) and a general pose of the
  // shoulder, elbow, first and last wrist joints with the base turned.
  const VecX zero = VecX::Zero(6);
  const VecX general = vec({0.7, -1.2, 0.9, -1.1, 0.0, 0.5});
  for (const VecX& q : {zero, general}) {
    const VecX tau = rnea.gravity(q);
    EXPECT_TRUE(testing::matricesNear(tau, ur5eGravityByHand(q), 1e-9)) << q.transpose();
  }
  // At zero the shoulder holds the whole arm: about 60 N·m, well inside its 150 N·m.
  EXPECT_NEAR(rnea.gravity(zero)[1], ur5eGravityByHand(zero)[1], 1e-9);
  EXPECT_GT(std::abs(rnea.gravity(zero)[1]), 55.0);
}

}  // namespace
}  // namespace tauex::robot
