#include "tauex/cost/ista.hpp"

#include <cassert>
#include <cmath>
#include <utility>

#include "tauex/core/error.hpp"
#include "tauex/trajectory/quintic.hpp"

namespace tauex::cost {

IstaCost::IstaCost(std::shared_ptr<const robot::RobotModel> model, IstaOptions options)
    : model_(std::move(model)), rnea_(*model_), options_(options) {
  TAUEX_CHECK(options_.samples >= 2, ErrorCode::kInvalidParameter, "m",
              "ISTA needs at least 2 samples");
  TAUEX_CHECK(std::isfinite(options_.dt) && options_.dt > 0.0, ErrorCode::kInvalidParameter, "dt",
              "the ISTA time step must be positive [s]");
  TAUEX_CHECK(std::isfinite(options_.epsilon) && options_.epsilon >= 0.0,
              ErrorCode::kInvalidParameter, "epsilon", "must be ≥ 0");
}

double IstaCost::edgeCost(const VecX& from, const VecX& to) const {
  const int n = rnea_.dof();
  assert(from.size() == n && to.size() == n);
  const double dt = options_.dt;
  const double tf = (options_.samples - 1) * dt;
  robot::JointVec delta = to - from;
  robot::JointVec q(n), qd(n), qdd(n), tau(n);
  double cost = 0.0;
  for (int i = 0; i + 1 < options_.samples; ++i) {
    const trajectory::QuinticBlend b = trajectory::quinticBlend(i * dt / tf);
    q = from + b.p * delta;
    qd = (b.dp / tf) * delta;
    qdd = (b.ddp / (tf * tf)) * delta;
    rnea_.inverseDynamics(q, qd, qdd, tau);
    cost += tau.squaredNorm() * dt;
  }
  return cost;
}

}  // namespace tauex::cost
