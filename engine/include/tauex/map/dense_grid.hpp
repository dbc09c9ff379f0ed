#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "tauex/core/events.hpp"
#include "tauex/core/types.hpp"

namespace tauex::map {

/// Integer coordinates of a grid cell.
struct CellIndex {
  int x = 0;
  int y = 0;
  int z = 0;
};

/// Amanatides–Woo traversal of up to N rays o + t·d[k] (k < count ≤ N) at once, t in [0, t1],
/// through the box grid of size[0] × size[1] × size[2] cells of edge `resolution` [m] with its
/// corner at `origin` (W), their steps interleaved so that the processor overlaps them: calls
/// f(k, linear, t_in, t_out) for every cell of ray k crossed, in order along each ray (linear =
/// x + size[0]·(y + size[1]·z)), with the part [t_in, t_out] of the ray inside it, until f
/// returns false for that ray, it leaves the grid or reaches t1. Per ray the same cells and
/// depths as DenseGrid::traverse on a grid of that box; coarser grids over the box use it too.
template <int N, typename F>
void traverseGridRays(const Vec3& origin, double resolution, const std::array<int, 3>& size,
                      const Vec3& o, const Vec3* d, int count, double t1, F&& f);

/// A dense mirror of the map over the workspace box: one state byte per finest octree cell,
/// for O(1) read-only queries (state lookup, DDA ray marching, the blocked view used for
/// collision). Cell (x, y, z) is the octree cell with key key_min + (x, y, z); it spans
/// origin() + resolution·[x, x+1] × [y, y+1] × [z, z+1] in the world frame W [m]. Cells at the
/// border may reach beyond the workspace box; their volume counts only the part inside it.
/// OccupancyMap owns and updates it; everyone else reads it (const methods are thread-safe as
/// long as nobody writes).
class DenseGrid {
 public:
  DenseGrid() = default;
  /// \param key_min octree key of cell (0, 0, 0)
  /// \param size number of cells per axis (each > 0)
  /// \param resolution cell edge [m]
  /// \param box_min, box_max the workspace box in W [m] the volumes are clipped to
  DenseGrid(const std::array<std::uint16_t, 3>& key_min, const std::array<int, 3>& size,
            double resolution, const Vec3& box_min, const Vec3& box_max);

  int size(int axis) const { return size_[static_cast<std::size_t>(axis)]; }
  int numCells() const { return static_cast<int>(state_.size()); }
  double resolution() const { return resolution_; }
  /// Corner of cell (0, 0, 0) in W [m].
  const Vec3& origin() const { return origin_; }
  /// Far corner of the last cell in W [m].
  Vec3 extent() const { return origin_ + resolution_ * Vec3(size_[0], size_[1], size_[2]); }

  bool contains(int x, int y, int z) const {
    return x >= 0 && y >= 0 && z >= 0 && x < size_[0] && y < size_[1] && z < size_[2];
  }
  int linear(int x, int y, int z) const { return x + size_[0] * (y + size_[1] * z); }
  CellIndex unravel(int linear) const {
    return {linear % size_[0], (linear / size_[0]) % size_[1], linear / (size_[0] * size_[1])};
  }
  /// The cell containing p_W, or false if p_W lies outside the grid.
  bool cellOf(const Vec3& p_W, CellIndex& cell) const;
  Vec3 cellCenter(const CellIndex& c) const {
    return origin_ + resolution_ * Vec3(c.x + 0.5, c.y + 0.5, c.z + 0.5);
  }
  /// Octree key of a cell.
  std::array<std::uint16_t, 3> key(const CellIndex& c) const;
  /// The cell of an octree key, or false if the key lies outside the grid.
  bool cellOfKey(const std::uint16_t key[3], CellIndex& cell) const;

  VoxelState state(int linear) const {
    return static_cast<VoxelState>(state_[static_cast<std::size_t>(linear)]);
  }
  VoxelState state(int x, int y, int z) const { return state(linear(x, y, z)); }
  /// State at a world point; points outside the grid are unknown.
  VoxelState stateAt(const Vec3& p_W) const;
  /// The collision view: unknown or occupied cells block, and so does everything outside.
  bool blocked(int x, int y, int z) const {
    return !contains(x, y, z) || state(x, y, z) != VoxelState::kFree;
  }
  /// Volume of the cell inside the workspace box [m³].
  double cellVolume(int linear) const {
    const CellIndex c = unravel(linear);
    return clip_[0][static_cast<std::size_t>(c.x)] * clip_[1][static_cast<std::size_t>(c.y)] *
           clip_[2][static_cast<std::size_t>(c.z)];
  }
  /// Volume of all cells in `state` [m³] (kept up to date by set()).
  double volume(VoxelState state) const { return volume_[static_cast<std::size_t>(state)]; }

  /// Sets a cell's state and keeps the volumes up to date. For the map that owns the grid.
  void set(int linear, VoxelState state);

  /// Amanatides–Woo traversal of the ray p(t) = o + t·d for t in [t0, t1] (d need not be unit;
  /// t is in d's units). Calls f(linear, t_in, t_out) for every grid cell the ray crosses, in
  /// order, with the part [t_in, t_out] of the ray inside it, until f returns false or the ray
  /// leaves the grid or reaches t1. Returns false iff f stopped it.
  template <typename F>
  bool traverse(const Vec3& o, const Vec3& d, double t0, double t1, F&& f) const;

 private:
  std::array<std::uint16_t, 3> key_min_{};
  std::array<int, 3> size_{};
  double resolution_ = 0.0;
  Vec3 origin_ = Vec3::Zero();
  std::array<std::vector<double>, 3> clip_;  ///< per-axis cell extents inside the box [m]
  std::vector<std::uint8_t> state_;
  std::array<double, 3> volume_{};
};

namespace detail {

/// One ray's Amanatides–Woo march (DenseGrid::traverse): the current cell and the depths at which
/// the ray leaves it along each axis.
struct GridMarch {
  int li = 0;                 ///< linear index of the current cell
  int stride[3] = {0, 0, 0};  ///< change of li per step along each axis
  int left[3] = {0, 0, 0};    ///< steps along each axis before the ray leaves the grid
  double t_next[3] = {0, 0, 0};
  double t_delta[3] = {0, 0, 0};
  double t_in = 0.0, t1 = 0.0;  ///< entry depth into the current cell; end of the ray

  /// Clips [t0, t1] to the grid box and enters the first cell; false if nothing is left.
  bool start(const Vec3& origin, double resolution, const std::array<int, 3>& size, const Vec3& o,
             const Vec3& d, double t0, double t_end) {
    const Vec3 hi = origin + resolution * Vec3(size[0], size[1], size[2]);
    for (int a = 0; a < 3; ++a) {
      if (d[a] == 0.0) {
        if (o[a] < origin[a] || o[a] >= hi[a]) return false;
        continue;
      }
      double ta = (origin[a] - o[a]) / d[a];
      double tb = (hi[a] - o[a]) / d[a];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t_end = std::min(t_end, tb);
    }
    if (!(t0 < t_end)) return false;
    const Vec3 p = o + t0 * d;
    int c[3];
    for (int a = 0; a < 3; ++a) {
      const int n = size[static_cast<std::size_t>(a)];
      c[a] = static_cast<int>(std::floor((p[a] - origin[a]) / resolution));
      c[a] = std::min(std::max(c[a], 0), n - 1);
      const int unit = a == 0 ? 1 : a == 1 ? size[0] : size[0] * size[1];
      if (d[a] > 0) {
        stride[a] = unit;
        left[a] = n - 1 - c[a];
        t_next[a] = (origin[a] + (c[a] + 1) * resolution - o[a]) / d[a];
        t_delta[a] = resolution / d[a];
      } else if (d[a] < 0) {
        stride[a] = -unit;
        left[a] = c[a];
        t_next[a] = (origin[a] + c[a] * resolution - o[a]) / d[a];
        t_delta[a] = -resolution / d[a];
      } else {  // never stepped: its t_next stays infinite
        t_next[a] = std::numeric_limits<double>::infinity();
        t_delta[a] = t_next[a];
      }
    }
    li = c[0] + size[0] * (c[1] + size[1] * c[2]);
    t_in = t0;
    t1 = t_end;
    return true;
  }
  /// The axis along which the ray leaves the current cell (ties to the higher axis).
  int axis() const {
    const int a = t_next[0] < t_next[1] ? 0 : 1;
    return t_next[a] < t_next[2] ? a : 2;
  }
  /// The depth at which the ray leaves the current cell along `axis`.
  double tOut(int a) const { return std::min(t_next[a], t1); }
  /// Moves into the next cell along `axis`; false if the ray ends or leaves the grid instead.
  bool advance(int a, double t_out) {
    if (t_out >= t1 || left[a]-- == 0) return false;
    li += stride[a];
    t_in = t_out;
    t_next[a] += t_delta[a];
    return true;
  }
};

}  // namespace detail

template <typename F>
bool DenseGrid::traverse(const Vec3& o, const Vec3& d, double t0, double t1, F&& f) const {
  detail::GridMarch m;
  if (!m.start(origin_, resolution_, size_, o, d, t0, t1)) return true;
  while (true) {
    const int a = m.axis();
    const double t_out = m.tOut(a);
    if (!f(m.li, m.t_in, t_out)) return false;
    if (!m.advance(a, t_out)) return true;
  }
}

template <int N, typename F>
void traverseGridRays(const Vec3& origin, double resolution, const std::array<int, 3>& size,
                      const Vec3& o, const Vec3* d, int count, double t1, F&& f) {
  detail::GridMarch m[N];
  bool alive[N];
  int live = 0;
  for (int k = 0; k < N; ++k) {
    alive[k] = k < count && m[k].start(origin, resolution, size, o, d[k], 0.0, t1);
    live += alive[k] ? 1 : 0;
  }
  while (live > 0) {
    for (int k = 0; k < N; ++k) {
      if (!alive[k]) continue;
      const int a = m[k].axis();
      const double t_out = m[k].tOut(a);
      if (!f(k, m[k].li, m[k].t_in, t_out) || !m[k].advance(a, t_out)) {
        alive[k] = false;
        --live;
      }
    }
  }
}

}  // namespace tauex::map
