#include "tauex/robot/rnea.hpp"

#include <cassert>
#include <string>
#include <vector>

namespace tauex::robot {
namespace {

constexpr double kGravity = 9.81;

// Inertia of a mass m at offset c (about the origin): m (|c|² I − c cᵀ).
Mat3 pointInertia(double m, const Vec3& c) {
  return m * (c.squaredNorm() * Mat3::Identity() - c * c.transpose());
}

}  // namespace

Rnea::Rnea(const RobotModel& model) : n_(model.dof()) {
  TAUEX_CHECK(n_ <= kRneaMaxDof, ErrorCode::kInvalidRobot, "joints",
              "the fast dynamics kernel handles at most " + std::to_string(kRneaMaxDof) +
                  " planning joints, the robot has " + std::to_string(n_));
  const auto& joints = model.joints();
  std::vector<int> body_of(joints.size(), -1);
  std::vector<Pose> X_body_link(joints.size(), Pose::Identity());
  // Inertia accumulated about each body origin, in body axes: mass, first moment, second moment.
  std::vector<double> mass(static_cast<std::size_t>(n_), 0.0);
  std::vector<Vec3> moment(static_cast<std::size_t>(n_), Vec3::Zero());
  std::vector<Mat3> inertia_o(static_cast<std::size_t>(n_), Mat3::Zero());

  for (std::size_t j = 0; j < joints.size(); ++j) {
    const Joint& jt = joints[j];
    const int parent_body = jt.parent < 0 ? -1 : body_of[static_cast<std::size_t>(jt.parent)];
    const Pose X_parent =
        jt.parent < 0 ? Pose::Identity() : X_body_link[static_cast<std::size_t>(jt.parent)];
    const Pose X_PJ = X_parent * jt.X_PJ;  // joint frame in the parent body frame
    const int k = model.planningIndex(static_cast<int>(j));
    if (k >= 0) {
      Body& b = bodies_[static_cast<std::size_t>(k)];
      b.parent = parent_body;
      b.R_PJ = X_PJ.linear();
      b.turns_only = b.R_PJ == Mat3::Identity();
      b.p_PJ = X_PJ.translation();
      b.axis = jt.axis.normalized();
      body_of[j] = k;
      X_body_link[j] = Pose::Identity();
    } else {
      body_of[j] = parent_body;
      Pose X = X_PJ;
      X.rotate(Eigen::AngleAxisd(jt.fixed_position, jt.axis));
      X_body_link[j] = X;
    }
    const int body = body_of[j];
    if (body < 0) continue;  // welded to the base: never moves
    const auto bi = static_cast<std::size_t>(body);
    const Mat3 R = X_body_link[j].linear();
    const Vec3 c = X_body_link[j] * jt.inertia.com;
    const double m = jt.inertia.mass;
    mass[bi] += m;
    moment[bi] += m * c;
    inertia_o[bi] += R * jt.inertia.inertia_com * R.transpose() + pointInertia(m, c);
  }
  for (int k = 0; k < n_; ++k) {
    const auto bi = static_cast<std::size_t>(k);
    Body& b = bodies_[bi];
    b.mass = mass[bi];
    b.com = b.mass > 0.0 ? Vec3(moment[bi] / b.mass) : Vec3::Zero();
    b.inertia_com = inertia_o[bi] - pointInertia(b.mass, b.com);
  }
}

void Rnea::linkRotations(const double* q, Rotations& R) const {
  for (int i = 0; i < n_; ++i) {
    const Body& b = bodies_[static_cast<std::size_t>(i)];
    const Mat3 turn = Eigen::AngleAxisd(q[i], b.axis).toRotationMatrix();
    R[static_cast<std::size_t>(i)] = b.turns_only ? turn : Mat3(b.R_PJ * turn);
  }
}

void Rnea::rnea(const double* q, const double* qd, const double* qdd, double gravity,
                double* tau) const {
  Rotations R;
  linkRotations(q, R);
  rnea(R, qd, qdd, gravity, tau);
}

void Rnea::rnea(const Rotations& R, const double* qd, const double* qdd, double gravity,
                double* tau) const {
  // Per body, in its own link frame (R: link axes in the parent body frame): angular velocity
  // and acceleration, linear acceleration of the origin, force and moment exerted by the parent.
  std::array<Vec3, kRneaMaxDof> w, dw, dv, f, n;
  const Vec3 dv_base(0.0, 0.0, gravity);  // base accelerating up = gravity pulling down
  for (int i = 0; i < n_; ++i) {
    const Body& b = bodies_[static_cast<std::size_t>(i)];
    const auto u = static_cast<std::size_t>(i);
    const Mat3 E = R[u].transpose();
    Vec3 w_p = Vec3::Zero(), dw_p = Vec3::Zero(), dv_p = dv_base;
    if (b.parent >= 0) {
      const auto p = static_cast<std::size_t>(b.parent);
      w_p = w[p];
      dw_p = dw[p];
      dv_p = dv[p];
    }
    const Vec3 w_in = E * w_p;
    w[u] = w_in + b.axis * qd[i];
    dw[u] = E * dw_p + b.axis * qdd[i] + w_in.cross(b.axis * qd[i]);
    dv[u] = E * (dv_p + dw_p.cross(b.p_PJ) + w_p.cross(w_p.cross(b.p_PJ)));
    const Vec3 a_com = dv[u] + dw[u].cross(b.com) + w[u].cross(w[u].cross(b.com));
    f[u] = b.mass * a_com;
    n[u] = b.inertia_com * dw[u] + w[u].cross(b.inertia_com * w[u]) + b.com.cross(f[u]);
  }
  for (int i = n_ - 1; i >= 0; --i) {
    const Body& b = bodies_[static_cast<std::size_t>(i)];
    const auto u = static_cast<std::size_t>(i);
    tau[i] = b.axis.dot(n[u]);
    if (b.parent >= 0) {
      const auto p = static_cast<std::size_t>(b.parent);
      const Vec3 f_p = R[u] * f[u];
      f[p] += f_p;
      n[p] += R[u] * n[u] + b.p_PJ.cross(f_p);
    }
  }
}

void Rnea::inverseDynamics(const Eigen::Ref<const VecX>& q, const Eigen::Ref<const VecX>& qd,
                           const Eigen::Ref<const VecX>& qdd, JointVec& tau) const {
  assert(q.size() == n_ && qd.size() == n_ && qdd.size() == n_);
  tau.resize(n_);
  rnea(q.data(), qd.data(), qdd.data(), kGravity, tau.data());
}

void Rnea::inverseDynamics(const Rotations& R, const Eigen::Ref<const VecX>& qd,
                           const Eigen::Ref<const VecX>& qdd, JointVec& tau) const {
  assert(qd.size() == n_ && qdd.size() == n_);
  tau.resize(n_);
  rnea(R, qd.data(), qdd.data(), kGravity, tau.data());
}

VecX Rnea::inverseDynamics(const VecX& q, const VecX& qd, const VecX& qdd) const {
  assert(q.size() == n_ && qd.size() == n_ && qdd.size() == n_);
  VecX tau(n_);
  rnea(q.data(), qd.data(), qdd.data(), kGravity, tau.data());
  return tau;
}

VecX Rnea::gravity(const VecX& q) const {
  const VecX zero = VecX::Zero(n_);
  return inverseDynamics(q, zero, zero);
}

MatX Rnea::massMatrix(const VecX& q) const {
  MatX m(n_, n_);
  const VecX zero = VecX::Zero(n_);
  VecX e = VecX::Zero(n_);
  VecX col(n_);
  for (int j = 0; j < n_; ++j) {
    e[j] = 1.0;
    rnea(q.data(), zero.data(), e.data(), 0.0, col.data());
    m.col(j) = col;
    e[j] = 0.0;
  }
  return m;
}

void Rnea::biasTorques(const Eigen::Ref<const VecX>& q, const Eigen::Ref<const VecX>& qd,
                       JointVec& tau) const {
  assert(q.size() == n_ && qd.size() == n_);
  std::array<double, kRneaMaxDof> zero{};
  tau.resize(n_);
  rnea(q.data(), qd.data(), zero.data(), kGravity, tau.data());
}

void Rnea::massMatrixAndBias(const Eigen::Ref<const VecX>& q, const Eigen::Ref<const VecX>& qd,
                             JointMat& m, JointVec& tau) const {
  assert(q.size() == n_ && qd.size() == n_);
  Rotations R;
  linkRotations(q.data(), R);
  massMatrixAndBias(R, qd, m, tau);
}

void Rnea::massMatrixAndBias(const Rotations& R, const Eigen::Ref<const VecX>& qd, JointMat& m,
                             JointVec& tau) const {
  assert(qd.size() == n_);
  massMatrix(R, m);
  std::array<double, kRneaMaxDof> zero{};
  tau.resize(n_);
  rnea(R, qd.data(), zero.data(), kGravity, tau.data());
}

void Rnea::massMatrix(const Eigen::Ref<const VecX>& q, JointMat& m) const {
  assert(q.size() == n_);
  Rotations R;
  linkRotations(q.data(), R);
  massMatrix(R, m);
}

void Rnea::massMatrix(const Rotations& R_PL, JointMat& m) const {
  // Every quantity in the base frame B, about its origin. Per body: orientation, joint origin,
  // joint axis; the composite body (the body and its descendants): mass, first moment m·c and
  // rotational inertia about the origin. Parents come before their children.
  std::array<Mat3, kRneaMaxDof> R;
  std::array<Vec3, kRneaMaxDof> p, z, h;
  std::array<Mat3, kRneaMaxDof> J;
  std::array<double, kRneaMaxDof> mass;
  for (int i = 0; i < n_; ++i) {
    const Body& b = bodies_[static_cast<std::size_t>(i)];
    const auto u = static_cast<std::size_t>(i);
    if (b.parent >= 0) {
      const auto a = static_cast<std::size_t>(b.parent);
      R[u] = R[a] * R_PL[u];
      p[u] = p[a] + R[a] * b.p_PJ;
    } else {
      R[u] = R_PL[u];
      p[u] = b.p_PJ;
    }
    z[u] = R[u] * b.axis;
    const Vec3 c = p[u] + R[u] * b.com;
    mass[u] = b.mass;
    h[u] = b.mass * c;
    J[u] = R[u] * b.inertia_com * R[u].transpose() + pointInertia(b.mass, c);
  }
  for (int i = n_ - 1; i >= 0; --i) {
    const int parent = bodies_[static_cast<std::size_t>(i)].parent;
    if (parent < 0) continue;
    const auto u = static_cast<std::size_t>(i), a = static_cast<std::size_t>(parent);
    mass[a] += mass[u];
    h[a] += h[u];
    J[a] += J[u];
  }
  m.setZero(n_, n_);
  for (int i = 0; i < n_; ++i) {
    const auto u = static_cast<std::size_t>(i);
    // Momentum of composite body i moving with joint i at unit rate: angular velocity z, velocity
    // of the base origin v = p × z.
    const Vec3 v = p[u].cross(z[u]);
    const Vec3 f = mass[u] * v + z[u].cross(h[u]);
    const Vec3 n_o = J[u] * z[u] + h[u].cross(v);
    for (int j = i; j >= 0; j = bodies_[static_cast<std::size_t>(j)].parent) {
      const auto w = static_cast<std::size_t>(j);
      const double mij = z[w].dot(n_o) + p[w].cross(z[w]).dot(f);
      m(i, j) = mij;
      m(j, i) = mij;
    }
  }
}

double Rnea::kineticEnergy(const VecX& q, const VecX& qd) const {
  return 0.5 * qd.dot(massMatrix(q) * qd);
}

double Rnea::potentialEnergy(const VecX& q) const {
  std::array<Pose, kRneaMaxDof> X_BL;
  double energy = 0.0;
  for (int i = 0; i < n_; ++i) {
    const Body& b = bodies_[static_cast<std::size_t>(i)];
    Pose X_PL = Pose::Identity();
    X_PL.linear() = b.R_PJ * Eigen::AngleAxisd(q[i], b.axis).toRotationMatrix();
    X_PL.translation() = b.p_PJ;
    X_BL[static_cast<std::size_t>(i)] =
        b.parent < 0 ? X_PL : X_BL[static_cast<std::size_t>(b.parent)] * X_PL;
    energy += b.mass * kGravity * (X_BL[static_cast<std::size_t>(i)] * b.com).z();
  }
  return energy;
}

}  // namespace tauex::robot
