#include "tauex/robot/forward_dynamics.hpp"

#include <cassert>

namespace tauex::robot {

ForwardDynamics::ForwardDynamics(const RobotModel& model) : rnea_(model) {}

void ForwardDynamics::accelerations(const Eigen::Ref<const VecX>& q,
                                    const Eigen::Ref<const VecX>& qd,
                                    const Eigen::Ref<const VecX>& tau, JointVec& qdd,
                                    const Rnea::Rotations* R_q) const {
  assert(q.size() == dof() && qd.size() == dof() && tau.size() == dof());
  JointMat m;
  JointVec bias;
  if (R_q != nullptr) {
    rnea_.massMatrixAndBias(*R_q, qd, m, bias);
  } else {
    rnea_.massMatrixAndBias(q, qd, m, bias);
  }
  const Eigen::LLT<JointMat> llt(m);
  qdd = llt.solve(tau - bias);
}

void ForwardDynamics::integrate(JointVec& q, JointVec& qd, const Eigen::Ref<const VecX>& tau,
                                double duration, int steps, const Rnea::Rotations* R_q) const {
  assert(steps >= 1);
  const double h = duration / steps;
  JointVec a1, a2, a3, a4, q_mid, qd_mid;
  for (int s = 0; s < steps; ++s) {
    // Classical RK4 on x = (q, q̇), ẋ = (q̇, q̈(q, q̇, τ)).
    accelerations(q, qd, tau, a1, s == 0 ? R_q : nullptr);
    const JointVec v1 = qd;
    q_mid = q + 0.5 * h * v1;
    qd_mid = qd + 0.5 * h * a1;
    const JointVec v2 = qd_mid;
    accelerations(q_mid, qd_mid, tau, a2);
    q_mid = q + 0.5 * h * v2;
    qd_mid = qd + 0.5 * h * a2;
    const JointVec v3 = qd_mid;
    accelerations(q_mid, qd_mid, tau, a3);
    q_mid = q + h * v3;
    qd_mid = qd + h * a3;
    const JointVec v4 = qd_mid;
    accelerations(q_mid, qd_mid, tau, a4);
    q += (h / 6.0) * (v1 + 2.0 * v2 + 2.0 * v3 + v4);
    qd += (h / 6.0) * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
  }
}

}  // namespace tauex::robot
