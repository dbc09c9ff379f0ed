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
  flagBlocks(grid, block);
}

UnknownBlocks::UnknownBlocks(const map::DenseGrid& grid, int block, const Vec3& seed_W)
    : origin_(grid.origin()),
      cell_(grid.resolution()),
      resolution_(grid.resolution() * block),
      cells_{grid.size(0), grid.size(1), grid.size(2)},
      seeded_(true) {
  TAUEX_CHECK(block >= 1, ErrorCode::kInvalidArgument, "block", "must be at least 1 cell");
  // Flood fill of the face-connected cells that are not occupied, from the seed's cell.
  component_.assign(static_cast<std::size_t>(grid.numCells()), 0);
  const int seed = cellOf(seed_W);
  if (seed >= 0 && grid.state(seed) != VoxelState::kOccupied) {
    std::vector<int> stack = {seed};
    component_[static_cast<std::size_t>(seed)] = 1;
    const int nx = cells_[0], ny = cells_[1], nz = cells_[2];
    while (!stack.empty()) {
      const int li = stack.back();
      stack.pop_back();
      const int x = li % nx, y = (li / nx) % ny, z = li / (nx * ny);
      const auto visit = [&](bool inside, int n) {
        if (!inside) return;
        auto& c = component_[static_cast<std::size_t>(n)];
        if (c != 0 || grid.state(n) == VoxelState::kOccupied) return;
        c = 1;
        stack.push_back(n);
      };
      visit(x > 0, li - 1);
      visit(x + 1 < nx, li + 1);
      visit(y > 0, li - nx);
      visit(y + 1 < ny, li + nx);
      visit(z > 0, li - nx * ny);
      visit(z + 1 < nz, li + nx * ny);
    }
  }
  flagBlocks(grid, block);
}

void UnknownBlocks::flagBlocks(const map::DenseGrid& grid, int block) {
  for (int a = 0; a < 3; ++a) {
    const auto s = static_cast<std::size_t>(a);
    size_[s] = (cells_[s] + block - 1) / block;
  }
  unknown_.assign(static_cast<std::size_t>(size_[0]) * static_cast<std::size_t>(size_[1]) *
                      static_cast<std::size_t>(size_[2]),
                  0);
  contents_.assign(unknown_.size(), 0);
  for (int z = 0; z < cells_[2]; ++z) {
    for (int y = 0; y < cells_[1]; ++y) {
      const int row = grid.linear(0, y, z);
      const int brow = size_[0] * (y / block + size_[1] * (z / block));
      for (int x = 0; x < cells_[0]; ++x) {
        const int li = row + x;
        const auto b = static_cast<std::size_t>(brow + x / block);
        const VoxelState s = grid.state(li);
        contents_[b] |= s == VoxelState::kUnknown    ? kHoldsUnknown
                        : s == VoxelState::kOccupied ? kHoldsOccupied
                                                     : kHoldsFree;
        if (s != VoxelState::kUnknown) continue;
        if (seeded_ && component_[static_cast<std::size_t>(li)] == 0) continue;
        unknown_[b] = 1;
        ++count_;
      }
    }
  }
}

int UnknownBlocks::cellOf(const Vec3& p_W) const {
  int c[3];
  for (int a = 0; a < 3; ++a) {
    const double hi = origin_[a] + cell_ * cells_[static_cast<std::size_t>(a)];
    if (!(p_W[a] >= origin_[a] && p_W[a] < hi)) return -1;
    c[a] = static_cast<int>(std::floor((p_W[a] - origin_[a]) / cell_));
    c[a] = std::min(std::max(c[a], 0), cells_[static_cast<std::size_t>(a)] - 1);
  }
  return c[0] + cells_[0] * (c[1] + cells_[1] * c[2]);
}

bool UnknownBlocks::reachable(const Vec3& o_W) const {
  const int li = cellOf(o_W);
  if (li < 0) return false;
  return !seeded_ || component_[static_cast<std::size_t>(li)] != 0;
}

}  // namespace tauex::sensor
