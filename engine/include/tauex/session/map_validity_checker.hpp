#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "tauex/map/dense_grid.hpp"
#include "tauex/planning/validity_checker.hpp"
#include "tauex/robot/collision_geometry.hpp"
#include "tauex/robot/robot_model.hpp"

namespace tauex::session {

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
///
/// Self-filtering (the planning root is always valid): a checker made for the robot standing at
/// a configuration q_body takes every *occupied* cell that meets the robot's capsules at q_body
/// as free. The robot's body is there, so no obstacle is: such a cell straddles the body's
/// surface and an obstacle's (a cell first seen free, crossed by the arm, then hit by a ray on
/// the obstacle's side of it), an artefact of the map's resolution — as a depth pipeline filters
/// the robot out of its clouds, the map's view of the robot's own volume is not taken as an
/// obstacle. Every configuration (q_body and every motion leaving it) is then checked against
/// this filtered snapshot; the map itself is not changed. Unknown cells and space outside the
/// grid are never filtered: a robot that stands in unknown space (outside the safe region at
/// the start) has no valid start.
class MapValidityChecker : public planning::ValidityChecker {
 public:
  /// \param X_WB robot base pose in W
  /// \throws tauex::Error (invalid_argument) if model is null.
  MapValidityChecker(std::shared_ptr<const robot::RobotModel> model, const Pose& X_WB,
                     const map::DenseGrid& grid);

  /// The checker for the robot standing at q_body [rad]: the occupied cells that meet its
  /// capsules at q_body are free (self-filtering, see the class).
  /// \throws tauex::Error (invalid_argument) if model is null or q_body.size() != dof().
  MapValidityChecker(std::shared_ptr<const robot::RobotModel> model, const Pose& X_WB,
                     const map::DenseGrid& grid, const VecX& q_body);

  /// Number of occupied cells taken as free by self-filtering (0 without q_body).
  int selfFilteredCells() const { return self_filtered_; }

  /// Whether q [rad] is within limits and free of self-collision and of blocked cells.
  /// \throws tauex::Error (invalid_argument) if q.size() != dof().
  bool isValid(const VecX& q) const override;

  /// Whether every state of the motion a→b that ValidityChecker::isMotionValid checks (at most
  /// resolution() apart, ends included) is valid: the same answer, always. With motion
  /// certificates on (the default) it proves runs of states free at once before checking them
  /// one by one: every point of a link's capsule moves, between the state at the middle of a run
  /// and any state of the run, by at most Σ_k |Δq_k|·R_k over the joints k above the link (R_k:
  /// a configuration-independent bound on its distance from joint k's axis, from the chain's
  /// link lengths); so if the middle state's capsules inflated by that (plus 1 µm for rounding)
  /// meet no blocked cell, and no two capsules come closer than their radii plus their relative
  /// motion (through the joints above one link and not the other), no state of the run
  /// collides. The limits hold for every state iff for both ends (each joint is monotone along
  /// the states). After the far end, the motion is cut into runs that inflate capsules by about
  /// 3.5 cm; a run that cannot be proved is halved around its middle state, which is checked
  /// exactly, and runs of two states or fewer are checked state by state.
  /// \throws tauex::Error (invalid_argument) if a.size() or b.size() != dof().
  bool isMotionValid(const VecX& a, const VecX& b) const override;

  /// Motion certificates on (default) or off (every state checked one by one, as the base
  /// class does); the answers are the same either way.
  void setMotionCertificates(bool on) { certify_ = on; }
  bool motionCertificates() const { return certify_; }

  /// Whether two capsules of different, non-ignored links overlap; with `travel`, whether they
  /// can meet when each joint j travels at most (*travel)[j] [rad] (the motion certificates).
  bool inSelfCollision(const std::vector<robot::WorldCapsule>& capsules,
                       const std::vector<double>* travel = nullptr) const;
  /// Whether the capsule (W) meets a blocked cell or leaves the grid.
  bool capsuleBlocked(const robot::WorldCapsule& capsule) const;

  /// Whether cell (x, y, z) of the snapshot blocks (outside the grid: yes).
  bool blocked(int x, int y, int z) const;

 private:
  /// Both public constructors: self-filtered at *q_body unless it is null.
  MapValidityChecker(std::shared_ptr<const robot::RobotModel> model, const Pose& X_WB,
                     const map::DenseGrid& grid, const VecX* q_body);
  /// Unblocks the occupied cells of `grid` that meet the robot's capsules at q_body.
  void selfFilter(const map::DenseGrid& grid, const VecX& q_body);
  /// Whether capsules (of one configuration) meet no blocked cell and no other capsule: the
  /// collision part of isValid.
  bool collisionFree(const std::vector<robot::WorldCapsule>& capsules) const;
  /// Whether the capsules inflated by inflate[i] [m] (capsule i) are all inside the grid and
  /// meet no blocked cell, and whether no two capsules can meet when each joint j travels at
  /// most travel[j] [rad].
  bool inflatedFree(const std::vector<robot::WorldCapsule>& capsules,
                    const std::vector<double>& inflate, const std::vector<double>& travel) const;
  /// Lever arms of each capsule (worldCapsules order) about each joint: reach_[c * n + j].
  void buildReach();
  /// Builds the summed-volume table of blocked_.
  void buildPrefix();
  /// Index range [i0, i1] of the cells of the grid that the box [lo, hi] meets (clamped).
  void cellRange(const Vec3& lo, const Vec3& hi, std::array<int, 3>& i0,
                 std::array<int, 3>& i1) const;
  /// Number of blocked cells in the index box [lo, hi] (inclusive, inside the grid).
  int blockedCount(const std::array<int, 3>& lo, const std::array<int, 3>& hi) const;

  std::shared_ptr<const robot::RobotModel> model_;
  Pose X_WB_;
  Vec3 origin_;
  double resolution_;
  std::array<int, 3> size_;
  std::vector<std::uint8_t> blocked_;
  std::vector<std::int32_t> prefix_;  ///< summed-volume table, (nx+1)(ny+1)(nz+1)
  int self_filtered_ = 0;
  bool certify_ = true;
  std::vector<double> reach_;           ///< capsules × joints, [m] (0: the joint does not move it)
  std::vector<std::uint8_t> ancestor_;  ///< joints × joints: 1 iff k is j or above it
  int num_capsules_ = 0;
};

}  // namespace tauex::session
