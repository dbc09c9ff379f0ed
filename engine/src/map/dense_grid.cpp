#include "tauex/map/dense_grid.hpp"

#include <algorithm>
#include <cassert>

namespace tauex::map {

DenseGrid::DenseGrid(const std::array<std::uint16_t, 3>& key_min, const std::array<int, 3>& size,
                     double resolution, const Vec3& box_min, const Vec3& box_max)
    : key_min_(key_min), size_(size), resolution_(resolution) {
  assert(size[0] > 0 && size[1] > 0 && size[2] > 0 && resolution > 0);
  // OctoMap: key k covers [(k − 2^15)·res, (k − 2^15 + 1)·res).
  for (int a = 0; a < 3; ++a) {
    origin_[a] = (static_cast<double>(key_min[static_cast<std::size_t>(a)]) - 32768.0) * resolution;
    auto& clip = clip_[static_cast<std::size_t>(a)];
    clip.resize(static_cast<std::size_t>(size[static_cast<std::size_t>(a)]));
    for (int i = 0; i < size[static_cast<std::size_t>(a)]; ++i) {
      const double lo = std::max(origin_[a] + i * resolution, box_min[a]);
      const double hi = std::min(origin_[a] + (i + 1) * resolution, box_max[a]);
      clip[static_cast<std::size_t>(i)] = std::max(0.0, hi - lo);
    }
  }
  state_.assign(static_cast<std::size_t>(size[0]) * static_cast<std::size_t>(size[1]) *
                    static_cast<std::size_t>(size[2]),
                static_cast<std::uint8_t>(VoxelState::kUnknown));
  volume_ = {(box_max - box_min).prod(), 0.0, 0.0};
}

bool DenseGrid::cellOf(const Vec3& p_W, CellIndex& cell) const {
  const Vec3 r = (p_W - origin_) / resolution_;
  cell = {static_cast<int>(std::floor(r.x())), static_cast<int>(std::floor(r.y())),
          static_cast<int>(std::floor(r.z()))};
  return contains(cell.x, cell.y, cell.z);
}

std::array<std::uint16_t, 3> DenseGrid::key(const CellIndex& c) const {
  return {static_cast<std::uint16_t>(key_min_[0] + c.x),
          static_cast<std::uint16_t>(key_min_[1] + c.y),
          static_cast<std::uint16_t>(key_min_[2] + c.z)};
}

bool DenseGrid::cellOfKey(const std::uint16_t key[3], CellIndex& cell) const {
  cell = {static_cast<int>(key[0]) - key_min_[0], static_cast<int>(key[1]) - key_min_[1],
          static_cast<int>(key[2]) - key_min_[2]};
  return contains(cell.x, cell.y, cell.z);
}

VoxelState DenseGrid::stateAt(const Vec3& p_W) const {
  CellIndex c;
  return cellOf(p_W, c) ? state(c.x, c.y, c.z) : VoxelState::kUnknown;
}

void DenseGrid::set(int linear, VoxelState state) {
  auto& s = state_[static_cast<std::size_t>(linear)];
  if (s == static_cast<std::uint8_t>(state)) return;
  const double v = cellVolume(linear);
  volume_[s] -= v;
  volume_[static_cast<std::size_t>(state)] += v;
  s = static_cast<std::uint8_t>(state);
}

}  // namespace tauex::map
