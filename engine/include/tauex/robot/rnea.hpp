#pragma once

#include <array>

#include "tauex/core/types.hpp"
#include "tauex/robot/robot_model.hpp"

namespace tauex::robot {

/// Largest number of planning joints the fast kernel handles (its storage is on the stack).
inline constexpr int kRneaMaxDof = 16;

/// A joint-space vector with at most kRneaMaxDof entries that never allocates.
using JointVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kRneaMaxDof, 1>;
/// A joint-space matrix with at most kRneaMaxDof rows and columns that never allocates.
using JointMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kRneaMaxDof, kRneaMaxDof>;

/// Fast recursive Newton–Euler inverse dynamics of a RobotModel, for the planners' inner loop.
///
/// Built once from the model: fixed (gripper) joints are welded, their links' mass merged into
/// the nearest moving ancestor link, so every vector has model.dof() entries in planning order.
/// Gravity is 9.81 m/s² along −z of the robot base frame B. Immutable after construction; all
/// methods are const, allocate nothing on the heap (except those returning MatX/VecX) and are
/// thread-safe. Held equal to the Simbody model (SimbodyModel) by a unit test.
class Rnea {
 public:
  /// \throws tauex::Error (invalid_robot) if the model has more than kRneaMaxDof planning joints.
  explicit Rnea(const RobotModel& model);

  int dof() const { return n_; }

  /// Inverse dynamics τ = M(q)q̈ + C(q,q̇)q̇ + g(q).
  /// \param q, qd, qdd size dof(): [rad], [rad/s], [rad/s²].
  /// \param tau output, size dof() [N·m] (resized).
  /// Sizes are asserted, not checked: callers validate at their entry points.
  void inverseDynamics(const Eigen::Ref<const VecX>& q, const Eigen::Ref<const VecX>& qd,
                       const Eigen::Ref<const VecX>& qdd, JointVec& tau) const;

  /// Same, as a VecX.
  VecX inverseDynamics(const VecX& q, const VecX& qd, const VecX& qdd) const;

  /// Gravity torques g(q) [N·m], size dof().
  VecX gravity(const VecX& q) const;

  /// Joint-space mass matrix M(q) [kg·m²], dof() × dof(), column j = ID(q, 0, e_j) without
  /// gravity.
  MatX massMatrix(const VecX& q) const;

  /// The same M(q) [kg·m²] by the composite-rigid-body algorithm (one pass over the bodies in
  /// the base frame, O(n·depth)), without heap allocation.
  /// \param q size dof() [rad]; \param m output, dof() × dof() (resized).
  void massMatrix(const Eigen::Ref<const VecX>& q, JointMat& m) const;

  /// Bias torques C(q,q̇)q̇ + g(q) [N·m] without heap allocation (inverse dynamics at q̈ = 0).
  void biasTorques(const Eigen::Ref<const VecX>& q, const Eigen::Ref<const VecX>& qd,
                   JointVec& tau) const;

  /// massMatrix(q, m) and biasTorques(q, qd, tau) at once, each joint's rotation computed once
  /// for both (the same values, bit for bit): what forward dynamics needs per evaluation.
  void massMatrixAndBias(const Eigen::Ref<const VecX>& q, const Eigen::Ref<const VecX>& qd,
                         JointMat& m, JointVec& tau) const;

  /// Each body's rotation in its parent body frame at q [rad] (size dof()), for the overloads
  /// below: computed once, they give the same values, bit for bit, as the calls that take q
  /// (also on another Rnea of the same model).
  using Rotations = std::array<Mat3, kRneaMaxDof>;
  void linkRotations(const Eigen::Ref<const VecX>& q, Rotations& R) const {
    linkRotations(q.data(), R);
  }
  /// inverseDynamics at the q of `R`.
  void inverseDynamics(const Rotations& R, const Eigen::Ref<const VecX>& qd,
                       const Eigen::Ref<const VecX>& qdd, JointVec& tau) const;
  /// massMatrixAndBias at the q of `R`.
  void massMatrixAndBias(const Rotations& R, const Eigen::Ref<const VecX>& qd, JointMat& m,
                         JointVec& tau) const;
  /// Kinetic energy ½ q̇ᵀ M(q) q̇ [J].
  double kineticEnergy(const VecX& q, const VecX& qd) const;

  /// Gravitational potential energy Σ m_i g z_i [J], zero when every centre of mass is at z = 0
  /// of the base frame.
  double potentialEnergy(const VecX& q) const;

 private:
  struct Body {
    int parent = -1;          // planning index of the parent body, -1 = base
    Mat3 R_PJ;                // joint frame orientation in the parent body frame
    bool turns_only = false;  // R_PJ is the identity
    Vec3 p_PJ;                // joint frame origin in the parent body frame [m]
    Vec3 axis;                // unit axis in the joint (= link) frame
    double mass = 0.0;        // [kg], welded links merged
    Vec3 com = Vec3::Zero();  // [m], link frame
    Mat3 inertia_com;         // [kg·m²] about com, link axes
  };

  /// Each body's orientation in its parent body frame at q: R_PJ · R(axis, q_i).
  void linkRotations(const double* q, Rotations& R) const;
  /// Inverse dynamics with the bodies' rotations R (linkRotations).
  void rnea(const Rotations& R, const double* qd, const double* qdd, double gravity,
            double* tau) const;
  void rnea(const double* q, const double* qd, const double* qdd, double gravity,
            double* tau) const;
  /// M(q) with the bodies' rotations R (linkRotations).
  void massMatrix(const Rotations& R, JointMat& m) const;

  int n_ = 0;
  std::array<Body, kRneaMaxDof> bodies_;
};

}  // namespace tauex::robot
