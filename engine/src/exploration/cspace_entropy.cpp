#include "tauex/exploration/cspace_entropy.hpp"

#include <algorithm>
#include <cmath>

#include "tauex/core/error.hpp"
#include "tauex/robot/collision_geometry.hpp"
#include "tauex/session/map_validity_checker.hpp"

namespace tauex::exploration {
namespace {

void checkPrior(double p) {
  TAUEX_CHECK(p > 0.0 && p < 1.0, ErrorCode::kInvalidArgument, "occupancy_prior",
              "must be in (0, 1)");
}

// Cells (closed boxes) of the grid that the capsule meets, appended to `out`; false if the
// capsule leaves the grid box (session::MapValidityChecker's rule: then it is blocked).
bool capsuleCells(const map::DenseGrid& grid, const robot::WorldCapsule& c, std::vector<int>& out) {
  const double res = grid.resolution();
  const Vec3 lo = c.p0.cwiseMin(c.p1) - Vec3::Constant(c.radius);
  const Vec3 hi = c.p0.cwiseMax(c.p1) + Vec3::Constant(c.radius);
  if ((lo.array() < grid.origin().array()).any() || (hi.array() > grid.extent().array()).any()) {
    return false;
  }
  int i0[3], i1[3];
  for (int a = 0; a < 3; ++a) {
    i0[a] = std::max(0, static_cast<int>(std::floor((lo[a] - grid.origin()[a]) / res)));
    i1[a] =
        std::min(grid.size(a) - 1, static_cast<int>(std::floor((hi[a] - grid.origin()[a]) / res)));
  }
  const double r2 = c.radius * c.radius;
  for (int z = i0[2]; z <= i1[2]; ++z) {
    for (int y = i0[1]; y <= i1[1]; ++y) {
      for (int x = i0[0]; x <= i1[0]; ++x) {
        const Vec3 cmin = grid.origin() + res * Vec3(x, y, z);
        if (session::segmentBoxDistanceSquared(c.p0, c.p1, cmin, cmin + Vec3::Constant(res)) <=
            r2) {
          out.push_back(grid.linear(x, y, z));
        }
      }
    }
  }
  return true;
}

}  // namespace

double binaryEntropy(double p) {
  if (p <= 0.0 || p >= 1.0) return 0.0;
  return -(p * std::log2(p) + (1.0 - p) * std::log2(1.0 - p));
}

double configurationEntropyReduction(int unknown, int seen, double occupancy_prior) {
  checkPrior(occupancy_prior);
  TAUEX_CHECK(seen >= 0 && seen <= unknown, ErrorCode::kInvalidArgument, "seen",
              "must be in [0, unknown]");
  const double log_free = std::log1p(-occupancy_prior);
  const double a = std::exp(log_free * seen), b = std::exp(log_free * (unknown - seen));
  return std::max(0.0, binaryEntropy(a * b) - a * binaryEntropy(b));
}

CSpaceEntropy::CSpaceEntropy(std::shared_ptr<const robot::RobotModel> model, const Pose& X_WB,
                             const map::DenseGrid& grid, std::vector<VecX> samples,
                             double occupancy_prior)
    : samples_(std::move(samples)), prior_(occupancy_prior) {
  TAUEX_CHECK(model != nullptr, ErrorCode::kInvalidArgument, "model", "is null");
  checkPrior(occupancy_prior);
  const session::MapValidityChecker self(model, X_WB,
                                         grid);  // only its self-collision test is used
  cells_.resize(samples_.size());
  always_blocked_.assign(samples_.size(), 0);
  std::vector<robot::WorldCapsule> capsules;
  for (std::size_t k = 0; k < samples_.size(); ++k) {
    TAUEX_CHECK(samples_[k].size() == model->dof(), ErrorCode::kInvalidArgument, "samples",
                "sample " + std::to_string(k) + " has the wrong size");
    robot::worldCapsules(*model, X_WB, samples_[k], capsules);
    bool inside = !self.inSelfCollision(capsules);
    std::vector<int>& cells = cells_[k];
    for (const auto& c : capsules) inside = inside && capsuleCells(grid, c, cells);
    if (!inside) {
      always_blocked_[k] = 1;
      cells.clear();
      continue;
    }
    std::sort(cells.begin(), cells.end());
    cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
  }
  update(grid);
}

void CSpaceEntropy::update(const map::DenseGrid& grid, const session::MapValidityChecker* checker) {
  unknown_.assign(samples_.size(), -1);
  watchers_.assign(static_cast<std::size_t>(grid.numCells()), {});
  const auto obstacle = [&](int c) {
    if (grid.state(c) != VoxelState::kOccupied) return false;
    if (checker == nullptr) return true;
    const map::CellIndex i = grid.unravel(c);
    return checker->blocked(i.x, i.y, i.z);
  };
  for (std::size_t k = 0; k < samples_.size(); ++k) {
    if (always_blocked_[k]) continue;
    int unknown = 0;
    bool occupied = false;
    for (const int c : cells_[k]) {
      occupied = occupied || obstacle(c);
      unknown += grid.state(c) == VoxelState::kUnknown ? 1 : 0;
    }
    if (occupied) continue;
    unknown_[k] = unknown;
    if (unknown == 0) continue;  // known free: nothing left to learn
    for (const int c : cells_[k]) {
      if (grid.state(c) == VoxelState::kUnknown) {
        watchers_[static_cast<std::size_t>(c)].push_back(static_cast<std::int32_t>(k));
      }
    }
  }
}

double CSpaceEntropy::freeProbability(std::size_t k) const {
  if (unknown_[k] < 0) return 0.0;
  return std::exp(std::log1p(-prior_) * unknown_[k]);
}

double CSpaceEntropy::entropy() const {
  double h = 0.0;
  for (std::size_t k = 0; k < samples_.size(); ++k) h += binaryEntropy(freeProbability(k));
  return h;
}

double CSpaceEntropy::expectedReduction(const std::vector<int>& observed) const {
  thread_local std::vector<int> seen;
  thread_local std::vector<std::int32_t> touched;
  seen.assign(samples_.size(), 0);
  touched.clear();
  for (const int c : observed) {
    if (c < 0 || static_cast<std::size_t>(c) >= watchers_.size()) continue;
    for (const std::int32_t k : watchers_[static_cast<std::size_t>(c)]) {
      if (seen[static_cast<std::size_t>(k)]++ == 0) touched.push_back(k);
    }
  }
  // Samples in index order, so that the sum is the same however the cells were listed.
  std::sort(touched.begin(), touched.end());
  double er = 0.0;
  for (const std::int32_t k : touched) {
    const auto kk = static_cast<std::size_t>(k);
    er += configurationEntropyReduction(unknown_[kk], seen[kk], prior_);
  }
  return er;
}

}  // namespace tauex::exploration
