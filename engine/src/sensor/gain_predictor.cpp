#include "tauex/sensor/gain_predictor.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <string>

#include "tauex/core/error.hpp"
#include "tauex/robot/arm_pose.hpp"
#include "tauex/sensor/range_sensor.hpp"

namespace tauex::sensor {

GainPredictor::GainPredictor(std::shared_ptr<const robot::RobotModel> model, const Pose& X_WB,
                             const GainOptions& options)
    : model_(std::move(model)), X_WB_(X_WB), options_(options) {
  TAUEX_CHECK(model_ != nullptr, ErrorCode::kInvalidArgument, "model", "is null");
  pattern_ = rayPattern(model_->sensor(), options_.pattern_rows, options_.pattern_cols);
}

double GainPredictor::patternBound() const {
  const double r = model_->sensor().max_range;
  return static_cast<double>(pattern_.directions.size()) * pattern_.pixel_area * r * r * r / 3.0;
}

GainOptions stridedGainOptions(const robot::SensorSpec& sensor, int stride) {
  TAUEX_CHECK(stride >= 1, ErrorCode::kInvalidArgument, "gain_stride",
              "must be at least 1, got " + std::to_string(stride));
  GainOptions o;
  o.pattern_rows = std::max(1, sensor.rows / stride);
  o.pattern_cols = std::max(1, sensor.cols / stride);
  return o;
}

namespace {

double cubeDiff(double z_in, double z_out) {
  return z_out * z_out * z_out - z_in * z_in * z_in;
}

// GainPredictor::setFastBoundMarch.
std::atomic<bool> g_fast_march{true};

// Marches `directions` (sensor frame) from the sensor at X_WS to `max_range` through `blocks`,
// 8 rays at a time (map::traverseGridRays; fast march) or one by one, calling f(d, linear, z_in,
// z_out) for each block of a ray of direction d (W), which adds to `sum` and returns false to stop
// that ray. Stops before the next rays once sum ≥ enough_sum, or (fast march) once sum plus the
// most the remaining rays can add (max_range³ each) stays below a finite enough_sum, which it then
// adds to sum: either way sum is a bound on the same side of enough_sum as the whole march.
template <typename F>
void marchBlocks(const std::vector<Vec3>& directions, const UnknownBlocks& blocks, const Pose& X_WS,
                 double max_range, double& sum, double enough_sum, F&& f) {
  constexpr int kLanes = 8;
  const bool fast = g_fast_march.load(std::memory_order_relaxed);
  const int lanes = fast ? kLanes : 1;
  const std::size_t rays = directions.size();
  const double ray_max = max_range * max_range * max_range * (1.0 + 1e-12);
  const bool can_lose = fast && std::isfinite(enough_sum);
  Vec3 d[kLanes];
  for (std::size_t r = 0; r < rays && sum < enough_sum; r += static_cast<std::size_t>(lanes)) {
    const double rest = static_cast<double>(rays - r) * ray_max;
    if (can_lose && sum + rest < enough_sum) {
      sum += rest;
      return;
    }
    const int count = static_cast<int>(std::min<std::size_t>(lanes, rays - r));
    for (int k = 0; k < count; ++k) d[k] = X_WS.linear() * directions[r + k];
    const auto visit = [&](int k, int li, double z_in, double z_out) {
      return f(d[k], li, z_in, z_out);
    };
    const Vec3& o = X_WS.translation();
    if (fast) {
      map::traverseGridRays<kLanes>(blocks.origin(), blocks.resolution(), blocks.size(), o, d,
                                    count, max_range, visit);
    } else {
      map::traverseGridRays<1>(blocks.origin(), blocks.resolution(), blocks.size(), o, d, count,
                               max_range, visit);
    }
  }
}

}  // namespace

void GainPredictor::setFastBoundMarch(bool on) {
  g_fast_march.store(on);
}

double GainPredictor::upperBound(const UnknownBlocks& blocks, const Pose& X_WS,
                                 double enough) const {
  if (!blocks.reachable(X_WS.translation())) return patternBound();
  if (blocks.empty()) return 0.0;
  const double scale = pattern_.pixel_area / 3.0;
  double sum = 0.0;
  marchBlocks(pattern_.directions, blocks, X_WS, model_->sensor().max_range, sum, enough / scale,
              [&](const Vec3&, int li, double z_in, double z_out) {
                if (blocks.unknown(li)) sum += cubeDiff(z_in, z_out);
                return true;
              });
  return scale * sum;
}

double GainPredictor::occlusionBound(const map::DenseGrid& grid, const UnknownBlocks& blocks,
                                     const Pose& X_WS, double enough) const {
  const Vec3 o = X_WS.translation();
  const double scale = pattern_.pixel_area / 3.0;
  double sum = 0.0;
  marchBlocks(pattern_.directions, blocks, X_WS, model_->sensor().max_range, sum, enough / scale,
              [&](const Vec3& d, int bi, double b_in, double b_out) {
                const std::uint8_t c = blocks.contents(bi);
                if ((c & (UnknownBlocks::kHoldsUnknown | UnknownBlocks::kHoldsOccupied)) == 0) {
                  return true;
                }
                if (c == UnknownBlocks::kHoldsUnknown) {
                  sum += cubeDiff(b_in, b_out);
                  return true;
                }
                return grid.traverse(o, d, b_in, b_out, [&](int li, double z_in, double z_out) {
                  const VoxelState s = grid.state(li);
                  if (s == VoxelState::kOccupied) return z_out - z_in <= kThroughOccupied;
                  if (s == VoxelState::kUnknown) sum += cubeDiff(z_in, z_out);
                  return true;
                });
              });
  return scale * sum;
}

double GainPredictor::predict(const map::DenseGrid& grid, const VecX& q) const {
  model_->checkSize(q);
  thread_local robot::ArmPose pose;
  robot::poseArm(*model_, X_WB_, q, pose);
  return predict(grid, pose.X_WS, pose.capsules);
}

double GainPredictor::predict(const map::DenseGrid& grid, const Pose& X_WS,
                              const std::vector<robot::WorldCapsule>& capsules) const {
  const Vec3 o = X_WS.translation();
  const double max_range = model_->sensor().max_range;
  // Capsules that can hide something: not containing the origin, not wholly behind the sensor.
  thread_local std::vector<robot::WorldCapsule> occluders;
  occludingCapsules(capsules, o, occluders);
  const Vec3 forward = X_WS.linear().col(2);
  std::size_t n = 0;
  for (const auto& c : occluders) {
    if (forward.dot(c.p0 - o) > -c.radius || forward.dot(c.p1 - o) > -c.radius) {
      occluders[n++] = c;
    }
  }
  occluders.resize(n);

  double sum = 0.0;  // Σ (z_out³ − z_in³) over visible unknown cells
  for (const Vec3& dir_S : pattern_.directions) {
    const Vec3 d = X_WS.linear() * dir_S;
    double z_end = max_range;
    for (const auto& c : occluders) {
      z_end = std::min(z_end, rayCapsuleEntry(o, d, c.p0, c.p1, c.radius));
    }
    grid.traverse(o, d, 0.0, z_end, [&](int li, double z_in, double z_out) {
      const VoxelState s = grid.state(li);
      if (s == VoxelState::kOccupied) return false;
      if (s == VoxelState::kUnknown) sum += cubeDiff(z_in, z_out);
      return true;
    });
  }
  return pattern_.pixel_area * sum / 3.0;
}

}  // namespace tauex::sensor
