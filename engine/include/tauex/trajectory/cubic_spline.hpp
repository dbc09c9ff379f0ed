#pragma once

#include <vector>

#include "tauex/core/types.hpp"

namespace tauex::trajectory {

/// The timing law through a whole path (dissertation sec. 2.4): a clamped cubic spline in each
/// joint through the path points, with zero velocity at both ends and continuous velocity and
/// acceleration. Knot times are proportional to the joint-space length of each segment, so the
/// average joint speed is the same on every segment; consecutive equal points share a knot
/// time. A path of zero length stays at its point for the whole duration.
class CubicSplineTrajectory {
 public:
  /// Spline through `path` lasting `duration` [s].
  /// \param path at least one configuration, all of the same size, finite [rad].
  /// \throws tauex::Error (invalid_path) for an empty path, mixed sizes or non-finite entries;
  ///         (invalid_argument) for duration ≤ 0 or non-finite.
  static CubicSplineTrajectory withDuration(const std::vector<VecX>& path, double duration);

  /// Spline through `path` whose duration is T = length / speed, length the joint-space length
  /// of the path [rad] and speed the wanted average joint speed [rad/s] (> 0). A path of zero
  /// length gets duration 0.
  /// \throws tauex::Error as withDuration, and (invalid_argument) for speed ≤ 0.
  static CubicSplineTrajectory withAverageSpeed(const std::vector<VecX>& path, double speed);

  /// Total time T [s].
  double duration() const { return times_.size() > 1 ? times_.back() : hold_duration_; }
  /// Joint-space length Σ |q_{k+1} − q_k| of the path [rad].
  double length() const { return length_; }
  /// Time [s] at which the reference reaches each input path vertex (size = path size).
  const std::vector<double>& vertexTimes() const { return vertex_times_; }

  /// Position [rad], velocity [rad/s] and acceleration [rad/s²] at time t [s], t clamped to
  /// [0, duration()]; outputs are resized.
  void evaluate(double t, VecX& q, VecX& qd, VecX& qdd) const;
  VecX position(double t) const;

 private:
  CubicSplineTrajectory() = default;
  static CubicSplineTrajectory build(const std::vector<VecX>& path, double duration,
                                     bool from_speed, double speed);
  void solveSecondDerivatives();

  std::vector<double> times_;  // knot times of the distinct points [s]
  MatX points_;                // knots × dof, distinct consecutive points [rad]
  MatX second_;                // knots × dof, second derivatives at the knots [rad/s²]
  std::vector<double> vertex_times_;
  double length_ = 0.0;
  double hold_duration_ = 0.0;  // duration of a single-knot (zero-length) trajectory
};

}  // namespace tauex::trajectory
