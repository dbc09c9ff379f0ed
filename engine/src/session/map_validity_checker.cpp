#include "tauex/session/map_validity_checker.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "tauex/core/error.hpp"

namespace tauex::session {
double segmentBoxDistanceSquared(const Vec3& p0, const Vec3& p1, const Vec3& box_min,
                                 const Vec3& box_max) {
  const Vec3 d = p1 - p0;
  double breaks[8];
  int n = 0;
  breaks[n++] = 0.0;
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0.0) continue;
    for (const double b : {box_min[a], box_max[a]}) {
      const double t = (b - p0[a]) / d[a];
      if (t > 0.0 && t < 1.0) breaks[n++] = t;
    }
  }
  breaks[n++] = 1.0;
  for (int i = 1; i < n; ++i) {  // insertion sort of at most 8 values
    for (int j = i; j > 0 && breaks[j - 1] > breaks[j]; --j) std::swap(breaks[j - 1], breaks[j]);
  }
  double best = INFINITY;
  for (int i = 0; i + 1 < n; ++i) {
    const double lo = breaks[i], hi = breaks[i + 1];
    const double mid = 0.5 * (lo + hi);
    // On this piece each axis is below, inside or above the slab; sum (p_a(t) − bound_a)².
    double qa = 0.0, qb = 0.0, qc = 0.0;
    for (int a = 0; a < 3; ++a) {
      const double x = p0[a] + mid * d[a];
      double bound;
      if (x < box_min[a]) {
        bound = box_min[a];
      } else if (x > box_max[a]) {
        bound = box_max[a];
      } else {
        continue;
      }
      const double e = p0[a] - bound;
      qa += d[a] * d[a];
      qb += 2.0 * d[a] * e;
      qc += e * e;
    }
    double t = lo;
    if (qa > 0) t = std::clamp(-qb / (2.0 * qa), lo, hi);
    best = std::min(best, std::max(0.0, (qa * t + qb) * t + qc));
  }
  return best;
}

MapValidityChecker::MapValidityChecker(std::shared_ptr<const robot::RobotModel> model,
                                       const Pose& X_WB, const map::DenseGrid& grid)
    : MapValidityChecker(std::move(model), X_WB, grid, nullptr) {}

MapValidityChecker::MapValidityChecker(std::shared_ptr<const robot::RobotModel> model,
                                       const Pose& X_WB, const map::DenseGrid& grid,
                                       const VecX& q_body)
    : MapValidityChecker(std::move(model), X_WB, grid, &q_body) {}

MapValidityChecker::MapValidityChecker(std::shared_ptr<const robot::RobotModel> model,
                                       const Pose& X_WB, const map::DenseGrid& grid,
                                       const VecX* q_body)
    : model_(std::move(model)),
      X_WB_(X_WB),
      origin_(grid.origin()),
      resolution_(grid.resolution()),
      size_{grid.size(0), grid.size(1), grid.size(2)} {
  TAUEX_CHECK(model_ != nullptr, ErrorCode::kInvalidArgument, "model", "is null");
  if (q_body != nullptr) model_->checkSize(*q_body, "q_body");
  blocked_.resize(static_cast<std::size_t>(grid.numCells()));
  for (int i = 0; i < grid.numCells(); ++i) {
    blocked_[static_cast<std::size_t>(i)] = grid.state(i) != VoxelState::kFree ? 1 : 0;
  }
  if (q_body != nullptr) selfFilter(grid, *q_body);
  buildPrefix();
  buildReach();
}

namespace {

// Extra inflation of motion certificates for rounding (forward kinematics, distances) [m]: far
// above it, far below a cell.
constexpr double kMargin = 1e-6;

// Runs of states proved at once inflate capsules by about this much [m] (a few centimetres:
// longer runs seldom prove free where the tree grows, next to unknown space).
constexpr double kRunInflation = 0.035;

// A linear map that preserves lengths (to 1e-9): a rotation, possibly improper.
bool isometric(const Mat3& R) {
  return (R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff() <= 1e-9;
}

}  // namespace

void MapValidityChecker::buildReach() {
  const auto& joints = model_->joints();
  const std::size_t nj = joints.size();
  // The certificate's bound needs rigid motions: unit axes, rigid joint frames and base pose.
  bool rigid = isometric(X_WB_.linear());
  for (const auto& jt : joints) {
    rigid = rigid && std::abs(jt.axis.norm() - 1.0) <= 1e-9 && isometric(jt.X_PJ.linear());
  }
  ancestor_.assign(nj * nj, 0);
  for (std::size_t j = 0; j < nj; ++j) {
    for (int k = static_cast<int>(j); k >= 0; k = joints[static_cast<std::size_t>(k)].parent) {
      ancestor_[j * nj + static_cast<std::size_t>(k)] = 1;
    }
  }
  num_capsules_ = 0;
  for (const auto& jt : joints) num_capsules_ += static_cast<int>(jt.collision.size());
  reach_.assign(static_cast<std::size_t>(num_capsules_) * nj, 0.0);
  if (!rigid) {
    num_capsules_ = -1;  // no certificates: every state is checked
    return;
  }
  std::size_t c = 0;
  for (std::size_t j = 0; j < nj; ++j) {
    for (const robot::Capsule& cap : joints[j].collision) {
      // Distance bound from joint k's origin (on its axis) to any point of the capsule's axis
      // segment: the segment's farthest end from link j's origin, then the joint offsets up the
      // chain (each constant: the rotation of a joint does not change its child's offset).
      double len = std::max(cap.p0.norm(), cap.p1.norm());
      for (int k = static_cast<int>(j); k >= 0; k = joints[static_cast<std::size_t>(k)].parent) {
        reach_[c * nj + static_cast<std::size_t>(k)] = len;
        len += joints[static_cast<std::size_t>(k)].X_PJ.translation().norm();
      }
      ++c;
    }
  }
}

void MapValidityChecker::selfFilter(const map::DenseGrid& grid, const VecX& q_body) {
  std::vector<robot::WorldCapsule> capsules;
  robot::worldCapsules(*model_, X_WB_, q_body, capsules);
  for (const auto& c : capsules) {
    const Vec3 lo = c.p0.cwiseMin(c.p1) - Vec3::Constant(c.radius);
    const Vec3 hi = c.p0.cwiseMax(c.p1) + Vec3::Constant(c.radius);
    std::array<int, 3> i0{}, i1{};
    cellRange(lo, hi, i0, i1);
    const double r2 = c.radius * c.radius;
    for (int z = i0[2]; z <= i1[2]; ++z) {
      for (int y = i0[1]; y <= i1[1]; ++y) {
        for (int x = i0[0]; x <= i1[0]; ++x) {
          const int i = x + size_[0] * (y + size_[1] * z);
          auto& b = blocked_[static_cast<std::size_t>(i)];
          if (b == 0 || grid.state(i) != VoxelState::kOccupied) continue;
          // The test of capsuleBlocked: the cell's centre within the radius, or its box.
          const Vec3 cmin = origin_ + resolution_ * Vec3(x, y, z);
          const Vec3 center = cmin + Vec3::Constant(0.5 * resolution_);
          if (robot::pointSegmentDistanceSquared(center, c.p0, c.p1) <= r2 ||
              segmentBoxDistanceSquared(c.p0, c.p1, cmin, cmin + Vec3::Constant(resolution_)) <=
                  r2) {
            b = 0;
            ++self_filtered_;
          }
        }
      }
    }
  }
}

void MapValidityChecker::buildPrefix() {
  const int px = size_[0] + 1, py = size_[1] + 1, pz = size_[2] + 1;
  prefix_.assign(
      static_cast<std::size_t>(px) * static_cast<std::size_t>(py) * static_cast<std::size_t>(pz),
      0);
  auto P = [&](int x, int y, int z) -> std::int32_t& {
    return prefix_[static_cast<std::size_t>(x + px * (y + py * z))];
  };
  for (int z = 1; z < pz; ++z) {
    for (int y = 1; y < py; ++y) {
      for (int x = 1; x < px; ++x) {
        const int b =
            blocked_[static_cast<std::size_t>((x - 1) + size_[0] * ((y - 1) + size_[1] * (z - 1)))];
        P(x, y, z) = b + P(x - 1, y, z) + P(x, y - 1, z) + P(x, y, z - 1) - P(x - 1, y - 1, z) -
                     P(x - 1, y, z - 1) - P(x, y - 1, z - 1) + P(x - 1, y - 1, z - 1);
      }
    }
  }
}

void MapValidityChecker::cellRange(const Vec3& lo, const Vec3& hi, std::array<int, 3>& i0,
                                   std::array<int, 3>& i1) const {
  for (int a = 0; a < 3; ++a) {
    const auto s = static_cast<std::size_t>(a);
    i0[s] = std::max(0, static_cast<int>(std::floor((lo[a] - origin_[a]) / resolution_)));
    i1[s] =
        std::min(size_[s] - 1, static_cast<int>(std::floor((hi[a] - origin_[a]) / resolution_)));
  }
}

bool MapValidityChecker::blocked(int x, int y, int z) const {
  if (x < 0 || y < 0 || z < 0 || x >= size_[0] || y >= size_[1] || z >= size_[2]) return true;
  return blocked_[static_cast<std::size_t>(x + size_[0] * (y + size_[1] * z))] != 0;
}

int MapValidityChecker::blockedCount(const std::array<int, 3>& lo,
                                     const std::array<int, 3>& hi) const {
  const int px = size_[0] + 1, py = size_[1] + 1;
  auto P = [&](int x, int y, int z) {
    return prefix_[static_cast<std::size_t>(x + px * (y + py * z))];
  };
  const int x0 = lo[0], y0 = lo[1], z0 = lo[2];
  const int x1 = hi[0] + 1, y1 = hi[1] + 1, z1 = hi[2] + 1;
  return P(x1, y1, z1) - P(x0, y1, z1) - P(x1, y0, z1) - P(x1, y1, z0) + P(x0, y0, z1) +
         P(x0, y1, z0) + P(x1, y0, z0) - P(x0, y0, z0);
}

bool MapValidityChecker::capsuleBlocked(const robot::WorldCapsule& c) const {
  const double r = c.radius;
  const Vec3 lo = c.p0.cwiseMin(c.p1) - Vec3::Constant(r);
  const Vec3 hi = c.p0.cwiseMax(c.p1) + Vec3::Constant(r);
  const Vec3 grid_hi = origin_ + resolution_ * Vec3(size_[0], size_[1], size_[2]);
  // The capsule stays inside the grid box iff its bounding box does (the box is axis-aligned).
  if ((lo.array() < origin_.array()).any() || (hi.array() > grid_hi.array()).any()) return true;
  std::array<int, 3> i0{}, i1{};
  cellRange(lo, hi, i0, i1);
  if (blockedCount(i0, i1) == 0) return false;
  const double half_diag = 0.5 * std::sqrt(3.0) * resolution_;
  const double r2 = r * r;
  for (int z = i0[2]; z <= i1[2]; ++z) {
    for (int y = i0[1]; y <= i1[1]; ++y) {
      for (int x = i0[0]; x <= i1[0]; ++x) {
        if (!blocked_[static_cast<std::size_t>(x + size_[0] * (y + size_[1] * z))]) continue;
        const Vec3 cmin = origin_ + resolution_ * Vec3(x, y, z);
        const Vec3 center = cmin + Vec3::Constant(0.5 * resolution_);
        const double dc = std::sqrt(robot::pointSegmentDistanceSquared(center, c.p0, c.p1));
        if (dc > r + half_diag) continue;
        if (dc <= r) return true;
        if (segmentBoxDistanceSquared(c.p0, c.p1, cmin, cmin + Vec3::Constant(resolution_)) <= r2) {
          return true;
        }
      }
    }
  }
  return false;
}

bool MapValidityChecker::inSelfCollision(const std::vector<robot::WorldCapsule>& caps,
                                         const std::vector<double>* travel) const {
  const std::size_t nj = model_->joints().size();
  for (std::size_t i = 0; i < caps.size(); ++i) {
    for (std::size_t j = i + 1; j < caps.size(); ++j) {
      if (model_->selfCollisionIgnored(caps[i].joint, caps[j].joint)) continue;
      double rr = caps[i].radius + caps[j].radius;
      if (travel != nullptr) {
        // Two links move relative to each other only through the joints that are ancestors of
        // one of them and not of the other (the common ancestors move both rigidly).
        const auto li = static_cast<std::size_t>(caps[i].joint);
        const auto lj = static_cast<std::size_t>(caps[j].joint);
        double rel = 2.0 * kMargin;
        for (std::size_t k = 0; k < nj; ++k) {
          if (ancestor_[li * nj + k] != ancestor_[lj * nj + k]) {
            rel += (*travel)[k] * (reach_[i * nj + k] + reach_[j * nj + k]);
          }
        }
        rr += rel;
      }
      if (robot::segmentSegmentDistanceSquared(caps[i].p0, caps[i].p1, caps[j].p0, caps[j].p1) <
          rr * rr) {
        return true;
      }
    }
  }
  return false;
}

bool MapValidityChecker::collisionFree(const std::vector<robot::WorldCapsule>& capsules) const {
  for (const auto& c : capsules) {
    if (capsuleBlocked(c)) return false;
  }
  return !inSelfCollision(capsules);
}

bool MapValidityChecker::isValid(const VecX& q) const {
  model_->checkSize(q);
  if (!model_->withinLimits(q)) return false;
  thread_local std::vector<robot::WorldCapsule> capsules;
  robot::worldCapsules(*model_, X_WB_, q, capsules);
  return collisionFree(capsules);
}

bool MapValidityChecker::inflatedFree(const std::vector<robot::WorldCapsule>& caps,
                                      const std::vector<double>& inflate,
                                      const std::vector<double>& travel) const {
  for (std::size_t i = 0; i < caps.size(); ++i) {
    robot::WorldCapsule c = caps[i];
    c.radius += inflate[i];
    if (capsuleBlocked(c)) return false;
  }
  return !inSelfCollision(caps, &travel);
}

bool MapValidityChecker::isMotionValid(const VecX& a, const VecX& b) const {
  if (!certify_ || num_capsules_ < 0) return planning::ValidityChecker::isMotionValid(a, b);
  model_->checkSize(a);
  model_->checkSize(b);
  // The states of ValidityChecker::isMotionValid, computed the same way (the same roundings).
  const double d = (b - a).norm();
  const int n = std::max(1, static_cast<int>(std::ceil(d / resolution())));
  // State i into `q`, evaluated in place (no allocation per state).
  const auto state = [&](int i, VecX& q) {
    q = a + (b - a) * (static_cast<double>(i) / n);
  };
  // Each joint's value is monotone in the state index (every rounding step is), so all states
  // are within the limits (and finite) iff both ends are.
  thread_local VecX q_m, q_lo, q_hi;
  thread_local std::vector<robot::WorldCapsule> caps;
  thread_local std::vector<double> inflate, travel;
  thread_local std::vector<std::pair<int, int>> runs;
  state(0, q_lo);
  state(n, q_hi);
  if (!model_->withinLimits(q_hi) || !model_->withinLimits(q_lo)) return false;
  robot::worldCapsules(*model_, X_WB_, q_hi, caps);
  if (!collisionFree(caps)) return false;  // the far end first, as the base class
  const auto& joints = model_->joints();
  const std::size_t nj = joints.size();
  constexpr int kShortRun = 2;  // runs of fewer states are checked state by state
  // Runs as long as inflate their capsules by about kRunInflation: longer ones rarely prove.
  double per_state = 0.0;  // largest capsule inflation per state of the motion [m]
  for (std::size_t c = 0; c < static_cast<std::size_t>(num_capsules_); ++c) {
    double sum = 0.0;
    for (std::size_t j = 0; j < nj; ++j) {
      const int k = model_->planningIndex(static_cast<int>(j));
      if (k >= 0) sum += reach_[c * nj + j] * std::abs(b[k] - a[k]);
    }
    per_state = std::max(per_state, sum / n);
  }
  const int half =
      per_state > 0.0 ? static_cast<int>(std::min<double>(n, kRunInflation / per_state)) : n;
  const int run = 2 * half + 1;
  runs.clear();  // [0, n − 1] in runs of `run` states, the first on top
  for (int lo = ((n - 1) / run) * run; lo >= 0; lo -= run) {
    runs.emplace_back(lo, std::min(n - 1, lo + run - 1));
  }
  while (!runs.empty()) {
    const auto [lo, hi] = runs.back();
    runs.pop_back();
    if (hi < lo) continue;
    const int m = lo + (hi - lo) / 2;
    state(m, q_m);
    robot::worldCapsules(*model_, X_WB_, q_m, caps);
    if (hi - lo + 1 > kShortRun && static_cast<int>(caps.size()) == num_capsules_) {
      state(lo, q_lo);
      state(hi, q_hi);
      travel.assign(nj, 0.0);
      for (std::size_t j = 0; j < nj; ++j) {
        const int k = model_->planningIndex(static_cast<int>(j));
        if (k < 0) continue;  // held fixed
        travel[j] = std::max(std::abs(q_lo[k] - q_m[k]), std::abs(q_hi[k] - q_m[k])) * (1.0 + 1e-9);
      }
      inflate.assign(caps.size(), kMargin);
      for (std::size_t c = 0; c < caps.size(); ++c) {
        for (std::size_t j = 0; j < nj; ++j) inflate[c] += reach_[c * nj + j] * travel[j];
      }
      if (inflatedFree(caps, inflate, travel)) continue;  // every state of [lo, hi] is free
    }
    if (!collisionFree(caps)) return false;
    runs.emplace_back(m + 1, hi);
    runs.emplace_back(lo, m - 1);
  }
  return true;
}

}  // namespace tauex::session
