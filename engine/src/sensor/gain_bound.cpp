#include "tauex/sensor/gain_bound.hpp"

#include <cmath>

#include "tauex/core/error.hpp"

namespace tauex::sensor {

UnknownBlocks::UnknownBlocks(const map::DenseGrid& grid, int block)
    : origin_(grid.origin()),
      cell_(grid.resolution()),
      resolution_(grid.resolution() * block),
      cells_{grid.size(0), grid.size(1), grid.size(2)} {
  TAUEX_CHECK(block >= 1, ErrorCode::kInvalidArgument, "block", "must be at least 1 cell");
  for (int a = 0; a < 3; ++a) {
    const auto s = static_cast<std::size_t>(a);
    size_[s] = (cells_[s] + block - 1) / block;
  }
  contents_.assign(static_cast<std::size_t>(size_[0]) * static_cast<std::size_t>(size_[1]) *
                       static_cast<std::size_t>(size_[2]),
                   0);
  for (int z = 0; z < cells_[2]; ++z) {
    for (int y = 0; y < cells_[1]; ++y) {
      const int row = grid.linear(0, y, z);
      const int brow = size_[0] * (y / block + size_[1] * (z / block));
      for (int x = 0; x < cells_[0]; ++x) {
        const VoxelState s = grid.state(row + x);
        contents_[static_cast<std::size_t>(brow + x / block)] |=
            s == VoxelState::kUnknown    ? kHoldsUnknown
            : s == VoxelState::kOccupied ? kHoldsOccupied
                                         : kHoldsFree;
        count_ += s == VoxelState::kUnknown ? 1 : 0;
      }
    }
  }
}

bool UnknownBlocks::reachable(const Vec3& o_W) const {
  for (int a = 0; a < 3; ++a) {
    const double hi = origin_[a] + cell_ * cells_[static_cast<std::size_t>(a)];
    if (!(o_W[a] >= origin_[a] && o_W[a] < hi)) return false;
  }
  return true;
}

}  // namespace tauex::sensor
