#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "tauex/map/dense_grid.hpp"

namespace tauex::sensor {

/// A coarse view of a dense grid's unknown cells, for cheap upper bounds of the predicted gain
/// (GainPredictor::upperBound): blocks of block × block × block cells over the same box,
/// starting at the grid's origin, each flagged when it holds an unknown cell. Built in one pass;
/// immutable and thread-safe.
class UnknownBlocks {
 public:
  /// \param block cells per block edge (≥ 1)
  /// \throws tauex::Error (invalid_argument) if block < 1.
  explicit UnknownBlocks(const map::DenseGrid& grid, int block = 4);

  /// Corner of block (0, 0, 0) in W [m] (the grid's origin).
  const Vec3& origin() const { return origin_; }
  /// Block edge [m].
  double resolution() const { return resolution_; }
  /// Blocks per axis (the grid's cells per axis divided by `block`, rounded up).
  const std::array<int, 3>& size() const { return size_; }
  /// Whether block `linear` (x + size[0]·(y + size[1]·z)) holds an unknown cell.
  bool unknown(int linear) const { return (contents(linear) & kHoldsUnknown) != 0; }
  /// What block `linear` holds, of all its cells inside the grid: a bitwise or of
  /// kHoldsUnknown, kHoldsOccupied and kHoldsFree (0 for a block beyond the grid).
  std::uint8_t contents(int linear) const { return contents_[static_cast<std::size_t>(linear)]; }
  static constexpr std::uint8_t kHoldsUnknown = 1, kHoldsOccupied = 2, kHoldsFree = 4;
  /// Whether the grid holds no unknown cell.
  bool empty() const { return count_ == 0; }
  /// Whether the bound applies to a sensor at o_W [m, W]: o_W lies inside the grid (the cell
  /// holding it computed as DenseGrid::traverse does).
  bool reachable(const Vec3& o_W) const;

 private:
  Vec3 origin_ = Vec3::Zero();
  double cell_ = 0.0;
  double resolution_ = 0.0;
  std::array<int, 3> cells_{};
  std::array<int, 3> size_{};
  std::vector<std::uint8_t> contents_;
  long count_ = 0;
};

}  // namespace tauex::sensor
