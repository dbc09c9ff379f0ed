#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "tauex/map/dense_grid.hpp"
#include "tauex/planning/validity_checker.hpp"
#include "tauex/robot/collision_geometry.hpp"
#include "tauex/robot/robot_model.hpp"

namespace tauex::exploration {

/// Exact squared distance [m²] between the segment p0–p1 and the axis-aligned box
/// [box_min, box_max] (0 if they meet): the squared distance along the segment is a piecewise
/// quadratic between the parameters where the segment crosses the box's slab planes, minimised
/// in closed form on each piece.
double segmentBoxDistanceSquared(const Vec3& p0, const Vec3& p1, const Vec3& box_min,
                                 const Vec3& box_max);

/// Validity of arm configurations in an exploration map, where unknown space blocks: joint
/// limits, self-collision (capsule pairs not ignored by the model, closed-form segment
/// distances) and the robot's capsules against the blocked cells (unknown or occupied, and all
/// space outside the grid) of a snapshot of the map's dense grid. A capsule collides iff it
/// meets a blocked cell's box (closed, distance ≤ radius) — an exact test: a summed-volume
/// table of blocked cells answers "nothing blocked near this capsule" with 8 lookups, and only
/// capsules with blocked cells in their bounding box test those cells one by one.
/// The snapshot is taken at construction, so later map updates need a new checker. Immutable
/// and thread-safe.
class MapValidityChecker : public planning::ValidityChecker {
 public:
  /// \param X_WB robot base pose in W
  /// \throws tauex::Error (invalid_argument) if model is null.
  MapValidityChecker(std::shared_ptr<const robot::RobotModel> model, const Pose& X_WB,
                     const map::DenseGrid& grid);

  /// Whether q [rad] is within limits and free of self-collision and of blocked cells.
  /// \throws tauex::Error (invalid_argument) if q.size() != dof().
  bool isValid(const VecX& q) const override;

  /// Whether two capsules of different, non-ignored links overlap.
  bool inSelfCollision(const std::vector<robot::WorldCapsule>& capsules) const;
  /// Whether the capsule (W) meets a blocked cell or leaves the grid.
  bool capsuleBlocked(const robot::WorldCapsule& capsule) const;

  /// Whether cell (x, y, z) of the snapshot blocks (outside the grid: yes).
  bool blocked(int x, int y, int z) const;

 private:
  /// Number of blocked cells in the index box [lo, hi] (inclusive, inside the grid).
  int blockedCount(const std::array<int, 3>& lo, const std::array<int, 3>& hi) const;

  std::shared_ptr<const robot::RobotModel> model_;
  Pose X_WB_;
  Vec3 origin_;
  double resolution_;
  std::array<int, 3> size_;
  std::vector<std::uint8_t> blocked_;
  std::vector<std::int32_t> prefix_;  ///< summed-volume table, (nx+1)(ny+1)(nz+1)
};

}  // namespace tauex::exploration
