#pragma once

#include <limits>
#include <memory>
#include <vector>

#include "tauex/map/dense_grid.hpp"
#include "tauex/robot/collision_geometry.hpp"
#include "tauex/robot/robot_model.hpp"
#include "tauex/sensor/gain_bound.hpp"
#include "tauex/sensor/sensor_rays.hpp"

namespace tauex::sensor {

/// Parameters of gain prediction.
struct GainOptions {
  int pattern_rows = 16;  ///< rays of the prediction pattern over the field of view, vertically
  int pattern_cols = 16;  ///< and horizontally (the sensor's own grid is rows × cols)
};

/// The `gain_stride` of a run that does not declare one: every third ray.
constexpr int kDefaultGainStride = 3;

/// The prediction pattern that casts every stride-th ray of the sensor's rows × cols image in
/// each direction (at least one each way): what a run's `gain_stride` means.
/// \throws tauex::Error (invalid_argument) if stride < 1.
GainOptions stridedGainOptions(const robot::SensorSpec& sensor, int stride);

/// Predicted gain v_k of a configuration (the dissertation's Fig. 5.1, region IV): the unknown
/// volume [m³] in the sensor's field of view (depths 0 to max_range) that is hidden neither by
/// the robot's own links nor by known occupied cells.
///
/// The frustum is split into pattern_rows × pattern_cols pyramidal sectors (RayPattern); each
/// sector's visible unknown volume is measured along its central ray by DDA over the map's dense
/// grid: the ray stops at the first occupied cell, at a robot capsule, at max range or where it
/// leaves the grid, and every unknown cell it crosses between depths z_in and z_out adds
/// pixel_area·(z_out³ − z_in³)/3, the sector's volume over that depth interval. So every point
/// of the field of view is counted once however the rays cross the cells, and an unobstructed
/// view of unknown space yields the frustum volume. Unknown cells do not block the prediction
/// (they may be free; treating them as blocking would make every view behind the first unknown
/// layer worthless). Immutable; predict() is thread-safe while the grid is not written.
class GainPredictor {
 public:
  /// \param X_WB robot base pose in W
  /// \throws tauex::Error (invalid_argument) if model is null, (invalid_parameter) for a bad
  ///         pattern size.
  GainPredictor(std::shared_ptr<const robot::RobotModel> model, const Pose& X_WB,
                const GainOptions& options = {});

  /// v_k [m³] at planning configuration q [rad].
  /// \throws tauex::Error (invalid_argument) if q has the wrong size.
  double predict(const map::DenseGrid& grid, const VecX& q) const;

  /// v_k [m³] for a sensor pose X_WS and the robot's capsules in W at that configuration.
  double predict(const map::DenseGrid& grid, const Pose& X_WS,
                 const std::vector<robot::WorldCapsule>& capsules) const;

  /// An upper bound of predict(grid, X_WS, capsules) for any capsules, from `blocks` built on
  /// the same grid [m³]: the same rays marched to max range through the blocks, every flagged
  /// block adding its depth interval, nothing stopping a ray. Every unknown cell a predicted ray
  /// counts lies in a flagged block, over a depth interval inside the block's, so the bound holds
  /// (up to rounding, well below 1e-9 relative). For a sensor the blocks do not reach
  /// (UnknownBlocks::reachable) it is patternBound(). About `block` times fewer steps per ray
  /// than predict().
  /// \param enough stop marching once the bound reaches this [m³] and return the partial sum
  ///        (≥ enough), or (setFastBoundMarch) once the partial sum plus max_range³ for every
  ///        ray left stays below it and return that (< enough): the caller only needs to know on
  ///        which side of `enough` the bound falls.
  double upperBound(const UnknownBlocks& blocks, const Pose& X_WS,
                    double enough = std::numeric_limits<double>::infinity()) const;

  /// A tighter upper bound of predict(grid, X_WS, capsules) for any capsules, from `blocks` built
  /// on `grid`: the same rays marched to max range, each stopped at the first occupied cell it
  /// passes through by more than kThroughOccupied (predict's rays, which stop at the first
  /// occupied cell they touch, pass through that one too), every unknown cell before it adding
  /// its depth interval. Blocks that hold only free cells are crossed, and blocks that hold only
  /// unknown cells counted, a block at a time; the cells of the others are marched one by one.
  /// So it is predict() without the robot's own links, up to rounding (well below 1e-9
  /// relative), and costs less than predict() wherever known free space or unexplored space
  /// spans whole blocks. Occupied cells that a ray only grazes (corners and edges, where the two
  /// marches may round differently) do not stop it, so the bound holds however they round.
  /// \param enough as for upperBound()
  double occlusionBound(const map::DenseGrid& grid, const UnknownBlocks& blocks, const Pose& X_WS,
                        double enough = std::numeric_limits<double>::infinity()) const;
  /// Whether upperBound() and occlusionBound() march fast (default) — 8 rays at once
  /// (map::traverseGridRays), and stopping against `enough` once the rays left cannot reach it
  /// — or one ray after the other to the end, process-wide. Every bound falls on the same side
  /// of `enough` either way.
  static void setFastBoundMarch(bool on);
  /// The depth a ray must travel inside an occupied cell for occlusionBound() to stop it [m].
  static constexpr double kThroughOccupied = 1e-9;
  /// The largest value predict() can return, every ray crossing unknown space up to max range:
  /// rays · pixel_area · max_range³ / 3 [m³] (the frustum volume).
  double patternBound() const;

  const RayPattern& pattern() const { return pattern_; }
  const GainOptions& options() const { return options_; }

 private:
  std::shared_ptr<const robot::RobotModel> model_;
  Pose X_WB_;
  GainOptions options_;
  RayPattern pattern_;
};

}  // namespace tauex::sensor
