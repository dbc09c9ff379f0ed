#pragma once

#include <memory>
#include <vector>

#include "tauex/core/types.hpp"
#include "tauex/coverage/set_cover.hpp"
#include "tauex/geometry/scene.hpp"
#include "tauex/robot/robot_model.hpp"
#include "tauex/sensor/range_sensor.hpp"

namespace tauex::coverage {

/// The goal region W_goal of a coverage run: an axis-aligned box in W split into cubic cells of
/// edge `resolution` [m] from its min corner (ceil(extent / resolution) cells per axis; the last
/// cell of an axis may reach beyond the box). Cell (x, y, z) has the element id
/// x + nx·(y + ny·z), the ids set cover and F(q) use. Immutable.
class GoalRegion {
 public:
  /// \throws tauex::Error (invalid_parameter) "coverage_goal" for an empty or inverted box,
  ///         "resolution" for a resolution ≤ 0 or a box of more than 2^24 cells.
  GoalRegion(const geometry::Aabb& box, double resolution);

  const geometry::Aabb& box() const { return box_; }
  double resolution() const { return resolution_; }
  /// Number of cells.
  std::size_t size() const { return static_cast<std::size_t>(n_[0]) * n_[1] * n_[2]; }
  int cells(int axis) const { return n_[static_cast<std::size_t>(axis)]; }
  /// Centre of cell `id` in W [m].
  Vec3 cellCenter(ElementId id) const;
  /// The id of the cell containing p_W, or false when p_W lies outside the cells.
  bool cellOf(const Vec3& p_W, ElementId& id) const;
  /// Appends to `out` the ids of the cells the segment a→b (W, [m]) passes through, sampled at
  /// a quarter of the resolution (both ends included); duplicates are possible.
  void segmentCells(const Vec3& a, const Vec3& b, std::vector<ElementId>& out) const;
  /// Cells that can be covered at all: those whose centre lies outside every primitive obstacle
  /// of `scene` (mesh obstacles are not tested: their cells count as coverable), ascending.
  std::vector<ElementId> coverableCells(const geometry::Scene& scene) const;

 private:
  geometry::Aabb box_;
  double resolution_;
  std::array<int, 3> n_{};
};

/// F(q): the goal cells a configuration covers.
class CoverageFunction {
 public:
  virtual ~CoverageFunction() = default;
  /// Ids of the goal cells covered at planning configuration q [rad], ascending and distinct.
  virtual std::vector<ElementId> covered(const VecX& q) const = 0;
};

/// F(q) = what the wrist range sensor sees in the known scene: one RangeSensor scan at q (the
/// full ray pattern, SceneRayCaster + self-occlusion). A goal cell is covered when a ray passes
/// through it before its end (hit, max range or own link), or when it contains the end point of
/// a hit (the observed surface). Rays with no usable reading cover nothing. Thread-safe.
class SensorCoverage final : public CoverageFunction {
 public:
  SensorCoverage(std::shared_ptr<const sensor::RangeSensor> sensor,
                 std::shared_ptr<const GoalRegion> goal);
  std::vector<ElementId> covered(const VecX& q) const override;

  /// How covered() makes its cells distinct, for every SensorCoverage of the process: marking
  /// each cell the first time a ray sample falls in it, then sorting the distinct cells (on, the
  /// default), or sorting every sample and dropping repeats (off). The same cells either way.
  static void setMarkedCells(bool on);

 private:
  std::shared_ptr<const sensor::RangeSensor> sensor_;
  std::shared_ptr<const GoalRegion> goal_;
};

/// F(q) = the tool footprint: the goal cells whose centre lies within `radius` [m] of the tool
/// frame origin X_WB·toolPose(q). Thread-safe.
class ToolCoverage final : public CoverageFunction {
 public:
  /// \throws tauex::Error (invalid_parameter) "tool_radius" when radius ≤ 0.
  ToolCoverage(std::shared_ptr<const robot::RobotModel> model, const Pose& X_WB,
               std::shared_ptr<const GoalRegion> goal, double radius);
  std::vector<ElementId> covered(const VecX& q) const override;

 private:
  std::shared_ptr<const robot::RobotModel> model_;
  Pose X_WB_;
  std::shared_ptr<const GoalRegion> goal_;
  double radius_;
};

}  // namespace tauex::coverage
