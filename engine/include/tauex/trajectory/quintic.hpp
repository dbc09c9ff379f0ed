#pragma once

#include "tauex/core/types.hpp"

namespace tauex::trajectory {

/// The rest-to-rest quintic blend p(s) = 10s³ − 15s⁴ + 6s⁵ on s ∈ [0, 1] and its first two
/// derivatives with respect to s: p(0) = 0, p(1) = 1, p'(0) = p'(1) = p''(0) = p''(1) = 0.
struct QuinticBlend {
  double p;    ///< p(s)
  double dp;   ///< dp/ds
  double ddp;  ///< d²p/ds²
};

/// The blend at s (clamped to [0, 1]).
inline QuinticBlend quinticBlend(double s) {
  if (s <= 0.0) return {0.0, 0.0, 0.0};
  if (s >= 1.0) return {1.0, 0.0, 0.0};
  const double s2 = s * s;
  const double s3 = s2 * s;
  return {s3 * (10.0 + s * (-15.0 + 6.0 * s)), 30.0 * s2 * (1.0 - s) * (1.0 - s),
          60.0 * s * (1.0 + s * (-3.0 + 2.0 * s))};
}

/// The quintic point-to-point trajectory Π of the dissertation's eqs. 3.11–3.16: Π(0) = q0,
/// Π(t_f) = q1, zero velocity and zero acceleration at both ends, along the straight
/// joint-space segment.
class QuinticTrajectory {
 public:
  /// \param q0, q1 start and end configuration, same size [rad].
  /// \param duration t_f [s], > 0.
  /// \throws tauex::Error (invalid_argument) for different sizes, non-finite entries or
  ///         duration ≤ 0.
  QuinticTrajectory(VecX q0, VecX q1, double duration);

  double duration() const { return tf_; }

  /// Position [rad], velocity [rad/s] and acceleration [rad/s²] at time t [s] (clamped to
  /// [0, duration()]); outputs are resized.
  void evaluate(double t, VecX& q, VecX& qd, VecX& qdd) const;

 private:
  VecX q0_, q1_;
  double tf_;
};

}  // namespace tauex::trajectory
