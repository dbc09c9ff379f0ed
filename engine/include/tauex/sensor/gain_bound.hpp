#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "tauex/map/dense_grid.hpp"

namespace tauex::sensor {

/// A coarse view of a dense grid's unknown cells, for cheap upper bounds of the predicted gain
/// (GainPredictor::upperBound): blocks of block × block × block cells over the same box,
/// starting at the grid's origin, each flagged when it holds an unknown cell that a prediction
/// can count.
///
/// A predicted ray marches from the cell holding the sensor through face-adjacent cells and
/// stops at the first occupied one, so it only counts unknown cells joined to the sensor's cell
/// by a face-connected chain of cells that are not occupied. Given a seed point (the sensor at
/// the current configuration), only the unknown cells of the seed cell's component count —
/// never the inside of obstacles or pockets sealed by occupied cells — and the bound applies to
/// sensors in that component (reachable()); without a seed every unknown cell counts and every
/// sensor inside the grid is reachable. Built in one pass (plus one flood fill with a seed);
/// immutable and thread-safe.
class UnknownBlocks {
 public:
  /// \param block cells per block edge (≥ 1)
  /// \throws tauex::Error (invalid_argument) if block < 1.
  explicit UnknownBlocks(const map::DenseGrid& grid, int block = 4);

  /// Same, counting only the component of the cell holding seed_W [m, W] (if seed_W lies
  /// outside the grid or in an occupied cell, nothing is reachable).
  UnknownBlocks(const map::DenseGrid& grid, int block, const Vec3& seed_W);

  /// Corner of block (0, 0, 0) in W [m] (the grid's origin).
  const Vec3& origin() const { return origin_; }
  /// Block edge [m].
  double resolution() const { return resolution_; }
  /// Blocks per axis (the grid's cells per axis divided by `block`, rounded up).
  const std::array<int, 3>& size() const { return size_; }
  /// Whether block `linear` (x + size[0]·(y + size[1]·z)) holds a counted unknown cell.
  bool unknown(int linear) const { return unknown_[static_cast<std::size_t>(linear)] != 0; }
  /// What block `linear` holds, of all its cells inside the grid (seed or not): a bitwise or of
  /// kHoldsUnknown, kHoldsOccupied and kHoldsFree (0 for a block beyond the grid).
  std::uint8_t contents(int linear) const { return contents_[static_cast<std::size_t>(linear)]; }
  static constexpr std::uint8_t kHoldsUnknown = 1, kHoldsOccupied = 2, kHoldsFree = 4;
  /// Whether no unknown cell counts.
  bool empty() const { return count_ == 0; }
  /// Whether the bound applies to a sensor at o_W [m, W]: o_W lies inside the grid, in the seed's
  /// component when there is a seed.
  bool reachable(const Vec3& o_W) const;

 private:
  void flagBlocks(const map::DenseGrid& grid, int block);
  /// The cell holding p_W, computed as DenseGrid::traverse does, or -1 outside the grid.
  int cellOf(const Vec3& p_W) const;

  Vec3 origin_ = Vec3::Zero();
  double cell_ = 0.0;
  double resolution_ = 0.0;
  std::array<int, 3> cells_{};
  std::array<int, 3> size_{};
  std::vector<std::uint8_t> unknown_;
  std::vector<std::uint8_t> contents_;
  std::vector<std::uint8_t> component_;  ///< per cell, 1 in the seed's component (seeded only)
  bool seeded_ = false;
  long count_ = 0;
};

}  // namespace tauex::sensor
