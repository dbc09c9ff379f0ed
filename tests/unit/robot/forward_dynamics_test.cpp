#include "tauex/robot/forward_dynamics.hpp"

#include <gtest/gtest.h>

#include "tauex/core/random.hpp"
#include "tauex/io/robot_io.hpp"
#include "tauex/robot/simbody_model.hpp"
#include "testing/matchers.hpp"

namespace tauex::robot {
namespace {

VecX randomIn(Rng& rng, const VecX& lo, const VecX& hi) {
  VecX q(lo.size());
  for (Eigen::Index i = 0; i < lo.size(); ++i) q[i] = rng.uniform(lo[i], hi[i]);
  return q;
}

class ForwardDynamicsTest : public ::testing::TestWithParam<std::string> {
 protected:
  RobotModel model_ = io::loadRobot(GetParam());
};

TEST_P(ForwardDynamicsTest, CompositeRigidBodyMassMatrixEqualsRneaColumns) {
  const Rnea rnea(model_);
  Rng rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    const VecX q = randomIn(rng, model_.lowerLimits(), model_.upperLimits());
    JointMat m;
    rnea.massMatrix(q, m);
    const MatX reference = rnea.massMatrix(q);
    ASSERT_TRUE(testing::matricesNear(MatX(m), reference, 1e-12 * std::max(1.0, reference.norm())))
        << "trial " << trial;
  }
}

// The forward dynamics' shared evaluation is the two separate ones, bit for bit.
TEST_P(ForwardDynamicsTest, MassMatrixAndBiasAtOnceAreTheSeparateOnes) {
  const Rnea rnea(model_);
  Rng rng(9);
  const VecX vmax = VecX::Constant(model_.dof(), 3.0);
  for (int trial = 0; trial < 200; ++trial) {
    const VecX q = randomIn(rng, model_.lowerLimits(), model_.upperLimits());
    const VecX qd = randomIn(rng, -vmax, vmax);
    JointMat m, m_once;
    JointVec bias, bias_once;
    rnea.massMatrix(q, m);
    rnea.biasTorques(q, qd, bias);
    rnea.massMatrixAndBias(q, qd, m_once, bias_once);
    ASSERT_EQ(m_once, m) << "trial " << trial;
    ASSERT_EQ(bias_once, bias) << "trial " << trial;
  }
}

TEST_P(ForwardDynamicsTest, AccelerationsEqualSimbody) {
  SimbodyModel sim(model_);
  const ForwardDynamics fd(model_);
  Rng rng(11);
  const int n = model_.dof();
  const VecX vmax = VecX::Constant(n, 3.0), tmax = VecX::Constant(n, 30.0);
  for (int trial = 0; trial < 300; ++trial) {
    const VecX q = randomIn(rng, model_.lowerLimits(), model_.upperLimits());
    const VecX qd = randomIn(rng, -vmax, vmax);
    const VecX tau = randomIn(rng, -tmax, tmax);
    JointVec qdd;
    fd.accelerations(q, qd, tau, qdd);
    const VecX reference = sim.forwardDynamics(q, qd, tau);
    ASSERT_TRUE(testing::matricesNear(VecX(qdd), reference, 1e-9 * std::max(1.0, reference.norm())))
        << "trial " << trial;
    // Forward then inverse dynamics gives the torque back.
    ASSERT_TRUE(testing::matricesNear(fd.rnea().inverseDynamics(q, qd, VecX(qdd)), tau,
                                      1e-9 * std::max(1.0, tau.norm())));
  }
}

TEST_P(ForwardDynamicsTest, RungeKuttaConvergesAtFourthOrder) {
  // Free swing under a constant torque for 0.2 s: halving the step divides the error (against a
  // fine-step solution) by about 2⁴.
  const ForwardDynamics fd(model_);
  const int n = model_.dof();
  const VecX tau = VecX::Constant(n, 0.5);
  auto endState = [&](int steps) {
    JointVec q = model_.home(), qd = JointVec::Zero(n);
    fd.integrate(q, qd, tau, 0.2, steps);
    return VecX(q);
  };
  const VecX fine = endState(1024);
  const double e1 = (endState(16) - fine).norm(), e2 = (endState(32) - fine).norm();
  ASSERT_GT(e1, 0.0);
  EXPECT_GT(e1 / e2, 10.0);
  EXPECT_LT(e1 / e2, 22.0);
}

INSTANTIATE_TEST_SUITE_P(
    Robots, ForwardDynamicsTest,
    ::testing::Values(testing::scenesDir() + "/robots/arm6.json",
                      std::string(TAUEX_SOURCE_DIR) + "/api/examples/valid/robot_pendulum.json",
                      std::string(TAUEX_SOURCE_DIR) + "/api/examples/valid/robot_planar2.json"));

}  // namespace
}  // namespace tauex::robot
