#pragma once

#include <Eigen/Cholesky>

#include "tauex/core/types.hpp"
#include "tauex/robot/rnea.hpp"
#include "tauex/robot/robot_model.hpp"

namespace tauex::robot {

/// The engine's own forward dynamics of a RobotModel, from the same merged-body model as Rnea:
/// q̈ = M(q)⁻¹ (τ − C(q,q̇)q̇ − g(q)), with M by the composite-rigid-body algorithm, the bias by
/// RNEA at q̈ = 0 and a Cholesky solve. Integrates the arm under a constant (zero-order-hold)
/// torque with classical fourth-order Runge–Kutta at a fixed step. Generic in the number of
/// joints (up to kRneaMaxDof). Immutable, thread-safe, allocates nothing per call. A unit test
/// holds it to the Simbody plant.
class ForwardDynamics {
 public:
  /// \throws tauex::Error (invalid_robot) if the model has more than kRneaMaxDof planning joints.
  explicit ForwardDynamics(const RobotModel& model);

  int dof() const { return rnea_.dof(); }
  const Rnea& rnea() const { return rnea_; }

  /// q̈ [rad/s²] for q [rad], q̇ [rad/s] and joint torques τ [N·m] (all size dof()). `R_q`:
  /// the link rotations at q (Rnea::linkRotations) if the caller has them, else null.
  void accelerations(const Eigen::Ref<const VecX>& q, const Eigen::Ref<const VecX>& qd,
                     const Eigen::Ref<const VecX>& tau, JointVec& qdd,
                     const Rnea::Rotations* R_q = nullptr) const;

  /// Advances q [rad] and q̇ [rad/s] by `duration` [s] under the constant torque τ [N·m] in
  /// `steps` equal Runge–Kutta 4 steps (≥ 1); `R_q` as for accelerations.
  void integrate(JointVec& q, JointVec& qd, const Eigen::Ref<const VecX>& tau, double duration,
                 int steps = 1, const Rnea::Rotations* R_q = nullptr) const;

 private:
  Rnea rnea_;
};

}  // namespace tauex::robot
