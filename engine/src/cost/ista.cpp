#include "tauex/cost/ista.hpp"

#include <cassert>
#include <cmath>
#include <utility>

#include "tauex/core/error.hpp"

namespace tauex::cost {

IstaCost::IstaCost(std::shared_ptr<const robot::RobotModel> model, IstaOptions options)
    : model_(std::move(model)), rnea_(*model_), options_(options) {
  TAUEX_CHECK(options_.samples >= 2, ErrorCode::kInvalidParameter, "m",
              "ISTA needs at least 2 samples");
  TAUEX_CHECK(std::isfinite(options_.dt) && options_.dt > 0.0, ErrorCode::kInvalidParameter, "dt",
              "the ISTA time step must be positive [s]");
  TAUEX_CHECK(std::isfinite(options_.epsilon) && options_.epsilon >= 0.0,
              ErrorCode::kInvalidParameter, "epsilon", "must be ≥ 0");
  const double tf = (options_.samples - 1) * options_.dt;
  for (int i = 0; i + 1 < options_.samples; ++i) {
    const trajectory::QuinticBlend b = trajectory::quinticBlend(i * options_.dt / tf);
    blends_.push_back({b.p, b.dp / tf, b.ddp / (tf * tf)});
  }
}

double IstaCost::sampleSum(const VecX& from, const VecX& to, int first, double initial) const {
  const int n = rnea_.dof();
  assert(from.size() == n && to.size() == n);
  const double dt = options_.dt;
  const robot::JointVec delta = to - from;
  robot::JointVec q(n), qd(n), qdd(n), tau(n);
  double cost = initial;
  for (std::size_t i = static_cast<std::size_t>(first); i < blends_.size(); ++i) {
    const trajectory::QuinticBlend& b = blends_[i];
    q = from + b.p * delta;
    qd = b.dp * delta;
    qdd = b.ddp * delta;
    rnea_.inverseDynamics(q, qd, qdd, tau);
    cost += tau.squaredNorm() * dt;
  }
  return cost;
}

double IstaCost::staticEdgeCost(const VecX& from, const VecX& to) const {
  const int n = rnea_.dof();
  assert(from.size() == n && to.size() == n);
  const robot::JointVec delta = to - from;
  const robot::JointVec zero = robot::JointVec::Zero(n);
  robot::JointVec q(n), tau(n);
  double cost = 0.0;
  for (const trajectory::QuinticBlend& b : blends_) {
    q = from + b.p * delta;
    rnea_.inverseDynamics(q, zero, zero, tau);
    cost += tau.squaredNorm() * options_.dt;
  }
  return cost;
}

double IstaCost::edgeCost(const VecX& from, const VecX& to) const {
  return sampleSum(from, to, 0, 0.0);
}

double IstaCost::endpointTerm(const VecX& q) const {
  assert(q.size() == rnea_.dof());
  const int n = rnea_.dof();
  const robot::JointVec zero = robot::JointVec::Zero(n);
  robot::JointVec tau(n);
  rnea_.inverseDynamics(q, zero, zero, tau);
  return tau.squaredNorm() * options_.dt;
}

double IstaCost::edgeCostFromTerm(const VecX& from, double from_term, const VecX& to) const {
  return sampleSum(from, to, 1, from_term);
}

}  // namespace tauex::cost
