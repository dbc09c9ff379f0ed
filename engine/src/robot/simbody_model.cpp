#include "tauex/robot/simbody_model.hpp"

#include <cassert>
#include <string>

namespace tauex::robot {
namespace {

constexpr double kGravity = 9.81;

SimTK::Vec3 toSimTK(const Vec3& v) {
  return SimTK::Vec3(v.x(), v.y(), v.z());
}

SimTK::Mat33 toSimTK(const Mat3& r) {
  SimTK::Mat33 m;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) m(i, j) = r(i, j);
  }
  return m;
}

SimTK::Transform toSimTK(const Pose& X) {
  return SimTK::Transform(SimTK::Rotation(toSimTK(Mat3(X.linear())), true),
                          toSimTK(Vec3(X.translation())));
}

SimTK::Body::Rigid rigidBody(const LinkInertia& in) {
  const SimTK::Vec3 com = toSimTK(in.com);
  const SimTK::Inertia about_origin =
      SimTK::Inertia(toSimTK(in.inertia_com)).shiftFromMassCenter(-com, in.mass);
  return SimTK::Body::Rigid(SimTK::MassProperties(in.mass, com, about_origin));
}

}  // namespace

SimbodyModel::SimbodyModel(const RobotModel& model)
    : matter_(system_), forces_(system_), gravity_(forces_, matter_, -SimTK::ZAxis, kGravity) {
  const auto& joints = model.joints();
  std::vector<SimTK::MobilizedBody> bodies;
  bodies.reserve(joints.size());
  pins_.reserve(static_cast<std::size_t>(model.dof()));
  for (std::size_t j = 0; j < joints.size(); ++j) {
    const Joint& jt = joints[j];
    SimTK::MobilizedBody& parent =
        jt.parent < 0 ? matter_.updGround() : bodies[static_cast<std::size_t>(jt.parent)];
    const SimTK::Body::Rigid body = rigidBody(jt.inertia);
    if (jt.fixed) {
      Pose X_PL = jt.X_PJ;
      X_PL.rotate(Eigen::AngleAxisd(jt.fixed_position, jt.axis));
      bodies.push_back(SimTK::MobilizedBody::Weld(parent, toSimTK(X_PL), body, SimTK::Transform()));
    } else {
      // The Pin turns about the common z of F (on the parent) and M (on the child); R_a maps z
      // to the joint axis, so X_PL = X_PJ · R_a · Rz(q) · R_aᵀ = X_PJ · Rot(axis, q).
      const SimTK::Rotation R_a(SimTK::UnitVec3(toSimTK(jt.axis)), SimTK::ZAxis);
      const SimTK::Transform X_PF = toSimTK(jt.X_PJ) * SimTK::Transform(R_a);
      SimTK::MobilizedBody::Pin pin(parent, X_PF, body, SimTK::Transform(R_a));
      bodies.push_back(pin);
      pins_.push_back(pin);
    }
  }
  realizeTopology();
  for (int k = 0; k < dof(); ++k) {
    assert(pins_[static_cast<std::size_t>(k)].getFirstQIndex(state_) == SimTK::QIndex(k));
  }
}

void SimbodyModel::realizeTopology() {
  state_ = system_.realizeTopology();
  system_.realizeModel(state_);
  const int n = dof();
  scratch_udot_.resize(n);
  scratch_tau_.resize(n);
}

void SimbodyModel::checkSize(const VecX& v, const char* name) const {
  TAUEX_CHECK(v.size() == dof(), ErrorCode::kInvalidArgument, name,
              "expected " + std::to_string(dof()) + " values, got " + std::to_string(v.size()));
}

void SimbodyModel::setState(SimTK::State& s, const VecX& q, const VecX& qd) const {
  checkSize(q, "q");
  checkSize(qd, "qd");
  SimTK::Vector& sq = s.updQ();
  SimTK::Vector& su = s.updU();
  for (int k = 0; k < dof(); ++k) {
    sq[k] = q[k];
    su[k] = qd[k];
  }
}

void SimbodyModel::getState(const SimTK::State& s, VecX& q, VecX& qd) const {
  q.resize(dof());
  qd.resize(dof());
  for (int k = 0; k < dof(); ++k) {
    q[k] = s.getQ()[k];
    qd[k] = s.getU()[k];
  }
}

VecX SimbodyModel::inverseDynamics(const VecX& q, const VecX& qd, const VecX& qdd) {
  checkSize(qdd, "qdd");
  setState(state_, q, qd);
  system_.realize(state_, SimTK::Stage::Velocity);
  for (int k = 0; k < dof(); ++k) scratch_udot_[k] = qdd[k];
  const SimTK::Vector_<SimTK::SpatialVec>& f_gravity = gravity_.getBodyForces(state_);
  matter_.calcResidualForceIgnoringConstraints(state_, SimTK::Vector(), f_gravity, scratch_udot_,
                                               scratch_tau_);
  VecX tau(dof());
  for (int k = 0; k < dof(); ++k) tau[k] = scratch_tau_[k];
  return tau;
}

VecX SimbodyModel::gravity(const VecX& q) {
  const VecX zero = VecX::Zero(dof());
  return inverseDynamics(q, zero, zero);
}

MatX SimbodyModel::massMatrix(const VecX& q) {
  setState(state_, q, VecX::Zero(dof()));
  system_.realize(state_, SimTK::Stage::Position);
  SimTK::Matrix m;
  matter_.calcM(state_, m);
  MatX out(dof(), dof());
  for (int i = 0; i < dof(); ++i) {
    for (int j = 0; j < dof(); ++j) out(i, j) = m(i, j);
  }
  return out;
}

double SimbodyModel::kineticEnergy(const VecX& q, const VecX& qd) {
  setState(state_, q, qd);
  system_.realize(state_, SimTK::Stage::Velocity);
  return matter_.calcKineticEnergy(state_);
}

double SimbodyModel::potentialEnergy(const VecX& q) {
  setState(state_, q, VecX::Zero(dof()));
  system_.realize(state_, SimTK::Stage::Position);
  // Σ m g z_com over the moving and welded bodies (ground excluded).
  double energy = 0.0;
  for (SimTK::MobodIndex i(1); i < matter_.getNumBodies(); ++i) {
    const SimTK::MobilizedBody& b = matter_.getMobilizedBody(i);
    energy += b.getBodyMass(state_) * kGravity * b.findMassCenterLocationInGround(state_)[2];
  }
  return energy;
}

VecX SimbodyModel::forwardDynamics(const VecX& q, const VecX& qd, const VecX& tau) {
  checkSize(tau, "tau");
  const VecX bias = inverseDynamics(q, qd, VecX::Zero(dof()));
  for (int k = 0; k < dof(); ++k) scratch_tau_[k] = tau[k] - bias[k];
  matter_.multiplyByMInv(state_, scratch_tau_, scratch_udot_);
  VecX qdd(dof());
  for (int k = 0; k < dof(); ++k) qdd[k] = scratch_udot_[k];
  return qdd;
}

}  // namespace tauex::robot
