#include "tauex/trajectory/cubic_spline.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "tauex/core/error.hpp"

namespace tauex::trajectory {

CubicSplineTrajectory CubicSplineTrajectory::withDuration(const std::vector<VecX>& path,
                                                          double duration) {
  TAUEX_CHECK(std::isfinite(duration) && duration > 0.0, ErrorCode::kInvalidArgument, "duration",
              "must be a positive number of seconds");
  return build(path, duration, false, 0.0);
}

CubicSplineTrajectory CubicSplineTrajectory::withAverageSpeed(const std::vector<VecX>& path,
                                                              double speed) {
  TAUEX_CHECK(std::isfinite(speed) && speed > 0.0, ErrorCode::kInvalidArgument, "speed",
              "the average joint speed must be positive [rad/s]");
  return build(path, 0.0, true, speed);
}

CubicSplineTrajectory CubicSplineTrajectory::build(const std::vector<VecX>& path, double duration,
                                                   bool from_speed, double speed) {
  TAUEX_CHECK(!path.empty(), ErrorCode::kInvalidPath, "path", "the path is empty");
  const Eigen::Index n = path.front().size();
  TAUEX_CHECK(n > 0, ErrorCode::kInvalidPath, "path[0]", "a configuration has no joints");
  for (std::size_t k = 0; k < path.size(); ++k) {
    const std::string where = "path[" + std::to_string(k) + "]";
    TAUEX_CHECK(
        path[k].size() == n, ErrorCode::kInvalidPath, where,
        "expected " + std::to_string(n) + " joint values, got " + std::to_string(path[k].size()));
    TAUEX_CHECK(path[k].allFinite(), ErrorCode::kInvalidPath, where, "not finite");
  }
  CubicSplineTrajectory s;
  std::vector<double> arc(path.size(), 0.0);
  for (std::size_t k = 1; k < path.size(); ++k) {
    arc[k] = arc[k - 1] + (path[k] - path[k - 1]).norm();
  }
  s.length_ = arc.back();
  const double total = from_speed ? s.length_ / speed : duration;
  // Distinct consecutive points become knots; a repeated point shares its predecessor's knot.
  std::vector<std::size_t> knots;
  s.vertex_times_.resize(path.size());
  for (std::size_t k = 0; k < path.size(); ++k) {
    const double t = s.length_ > 0.0 ? total * arc[k] / s.length_ : 0.0;
    s.vertex_times_[k] = t;
    if (knots.empty() || t > s.times_.back()) {
      knots.push_back(k);
      s.times_.push_back(t);
    }
  }
  if (s.length_ > 0.0) s.times_.back() = total;
  s.points_.resize(static_cast<Eigen::Index>(knots.size()), n);
  for (std::size_t i = 0; i < knots.size(); ++i) {
    s.points_.row(static_cast<Eigen::Index>(i)) = path[knots[i]].transpose();
  }
  s.hold_duration_ = s.length_ > 0.0 ? 0.0 : total;
  s.solveSecondDerivatives();
  return s;
}

void CubicSplineTrajectory::solveSecondDerivatives() {
  const Eigen::Index m = points_.rows();
  second_ = MatX::Zero(m, points_.cols());
  if (m < 2) return;
  // Tridiagonal system for the knot second derivatives with zero end slopes (Thomas algorithm).
  std::vector<double> lower(static_cast<std::size_t>(m)), diag(static_cast<std::size_t>(m)),
      upper(static_cast<std::size_t>(m));
  MatX rhs = MatX::Zero(m, points_.cols());
  auto h = [this](Eigen::Index i) {
    return times_[static_cast<std::size_t>(i + 1)] - times_[static_cast<std::size_t>(i)];
  };
  for (Eigen::Index i = 0; i < m; ++i) {
    const auto u = static_cast<std::size_t>(i);
    const double h_prev = i > 0 ? h(i - 1) : 0.0;
    const double h_next = i < m - 1 ? h(i) : 0.0;
    lower[u] = h_prev;
    upper[u] = h_next;
    diag[u] = 2.0 * (h_prev + h_next);
    const auto slope_next = i < m - 1 ? MatX((points_.row(i + 1) - points_.row(i)) / h_next)
                                      : MatX::Zero(1, points_.cols());
    const auto slope_prev = i > 0 ? MatX((points_.row(i) - points_.row(i - 1)) / h_prev)
                                  : MatX::Zero(1, points_.cols());
    rhs.row(i) = 6.0 * (slope_next - slope_prev);
  }
  for (Eigen::Index i = 1; i < m; ++i) {
    const auto u = static_cast<std::size_t>(i);
    const double w = lower[u] / diag[u - 1];
    diag[u] -= w * upper[u - 1];
    rhs.row(i) -= w * rhs.row(i - 1);
  }
  second_.row(m - 1) = rhs.row(m - 1) / diag[static_cast<std::size_t>(m - 1)];
  for (Eigen::Index i = m - 2; i >= 0; --i) {
    const auto u = static_cast<std::size_t>(i);
    second_.row(i) = (rhs.row(i) - upper[u] * second_.row(i + 1)) / diag[u];
  }
}

void CubicSplineTrajectory::evaluate(double t, VecX& q, VecX& qd, VecX& qdd) const {
  const Eigen::Index m = points_.rows();
  if (m < 2) {
    q = points_.row(0).transpose();
    qd = VecX::Zero(points_.cols());
    qdd = VecX::Zero(points_.cols());
    return;
  }
  t = std::clamp(t, 0.0, times_.back());
  const auto it = std::upper_bound(times_.begin(), times_.end(), t);
  const Eigen::Index i = std::clamp<Eigen::Index>(it - times_.begin() - 1, 0, m - 2);
  const double t0 = times_[static_cast<std::size_t>(i)];
  const double h = times_[static_cast<std::size_t>(i + 1)] - t0;
  const double b = (t - t0) / h;
  const double a = 1.0 - b;
  const auto y0 = points_.row(i).transpose();
  const auto y1 = points_.row(i + 1).transpose();
  const auto m0 = second_.row(i).transpose();
  const auto m1 = second_.row(i + 1).transpose();
  q = a * y0 + b * y1 + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * (h * h / 6.0);
  qd = (y1 - y0) / h - ((3.0 * a * a - 1.0) * h / 6.0) * m0 + ((3.0 * b * b - 1.0) * h / 6.0) * m1;
  qdd = a * m0 + b * m1;
}

VecX CubicSplineTrajectory::position(double t) const {
  VecX q, qd, qdd;
  evaluate(t, q, qd, qdd);
  return q;
}

}  // namespace tauex::trajectory
