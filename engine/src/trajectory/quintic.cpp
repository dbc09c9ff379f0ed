#include "tauex/trajectory/quintic.hpp"

#include <cmath>
#include <utility>

#include "tauex/core/error.hpp"

namespace tauex::trajectory {

QuinticTrajectory::QuinticTrajectory(VecX q0, VecX q1, double duration)
    : q0_(std::move(q0)), q1_(std::move(q1)), tf_(duration) {
  TAUEX_CHECK(q0_.size() == q1_.size(), ErrorCode::kInvalidArgument, "q1",
              "start and end have different sizes (" + std::to_string(q0_.size()) + " vs " +
                  std::to_string(q1_.size()) + ")");
  TAUEX_CHECK(q0_.allFinite(), ErrorCode::kInvalidArgument, "q0", "not finite");
  TAUEX_CHECK(q1_.allFinite(), ErrorCode::kInvalidArgument, "q1", "not finite");
  TAUEX_CHECK(std::isfinite(tf_) && tf_ > 0.0, ErrorCode::kInvalidArgument, "duration",
              "must be a positive number of seconds");
}

void QuinticTrajectory::evaluate(double t, VecX& q, VecX& qd, VecX& qdd) const {
  const QuinticBlend b = quinticBlend(t / tf_);
  const VecX delta = q1_ - q0_;
  q = q0_ + b.p * delta;
  qd = (b.dp / tf_) * delta;
  qdd = (b.ddp / (tf_ * tf_)) * delta;
}

}  // namespace tauex::trajectory
