#pragma once

#include <Simbody.h>

// Debian's Simbody 3.7 is built without NDEBUG, and SimTK::CacheEntryInfo changes layout with
// it: code compiled with NDEBUG against that library corrupts Simbody's state (seen as a crash
// in realizeTopology). Compile every file that includes Simbody without NDEBUG.
#ifdef NDEBUG
#error "compile files that include Simbody headers with -UNDEBUG (see engine/CMakeLists.txt)"
#endif

#include <vector>

#include "tauex/core/types.hpp"
#include "tauex/robot/robot_model.hpp"

namespace tauex::robot {

/// The Simbody multibody system of a RobotModel: the dynamics model and simulator of record.
///
/// One `MobilizedBody::Pin` per planning joint (the joint axis mapped to the Pin's z by the
/// frame rotations), `MobilizedBody::Weld` for fixed joints, `Body::Rigid` with the link's mass
/// properties shifted to the body origin, and `Force::Gravity` of 9.81 m/s² along −z of the base
/// frame B (= Simbody's ground). Simbody's generalized coordinates are the planning
/// coordinates in order. Owns mutable Simbody state: one instance per thread.
class SimbodyModel {
 public:
  explicit SimbodyModel(const RobotModel& model);
  SimbodyModel(const SimbodyModel&) = delete;
  SimbodyModel& operator=(const SimbodyModel&) = delete;

  int dof() const { return static_cast<int>(pins_.size()); }

  SimTK::MultibodySystem& system() { return system_; }
  SimTK::SimbodyMatterSubsystem& matter() { return matter_; }
  SimTK::GeneralForceSubsystem& forces() { return forces_; }
  /// The Pin mobilizer of planning coordinate k.
  const SimTK::MobilizedBody& pin(int k) const { return pins_[static_cast<std::size_t>(k)]; }

  /// Realizes the topology again after elements (forces, event handlers) were added to
  /// system(), and resets state() to the new default state.
  void realizeTopology();
  /// The working state used by the methods below.
  SimTK::State& state() { return state_; }

  /// Writes q [rad] and q̇ [rad/s] (size dof()) into a state of this system.
  void setState(SimTK::State& s, const VecX& q, const VecX& qd) const;
  /// Reads q [rad] and q̇ [rad/s] from a state of this system.
  void getState(const SimTK::State& s, VecX& q, VecX& qd) const;

  /// Inverse dynamics τ = M q̈ + C q̇ + g [N·m] by calcResidualForceIgnoringConstraints with
  /// gravity as applied body forces. Sizes dof(); units rad, rad/s, rad/s².
  /// \throws tauex::Error (invalid_argument) for wrong sizes.
  VecX inverseDynamics(const VecX& q, const VecX& qd, const VecX& qdd);
  /// g(q) [N·m].
  VecX gravity(const VecX& q);
  /// M(q) [kg·m²] by calcM.
  MatX massMatrix(const VecX& q);
  /// ½ q̇ᵀ M q̇ [J] by calcKineticEnergy.
  double kineticEnergy(const VecX& q, const VecX& qd);
  /// Gravitational potential energy [J], same zero as Rnea::potentialEnergy.
  double potentialEnergy(const VecX& q);
  /// Forward dynamics q̈ = M⁻¹(τ − C q̇ − g) [rad/s²] for joint torques τ [N·m].
  VecX forwardDynamics(const VecX& q, const VecX& qd, const VecX& tau);

 private:
  void checkSize(const VecX& v, const char* name) const;

  SimTK::MultibodySystem system_;
  SimTK::SimbodyMatterSubsystem matter_;
  SimTK::GeneralForceSubsystem forces_;
  SimTK::Force::Gravity gravity_;
  std::vector<SimTK::MobilizedBody> pins_;
  SimTK::State state_;
  SimTK::Vector scratch_udot_, scratch_tau_;
};

}  // namespace tauex::robot
