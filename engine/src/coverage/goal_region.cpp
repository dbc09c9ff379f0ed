#include "tauex/coverage/goal_region.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>

#include "tauex/core/error.hpp"
#include "tauex/robot/kinematics.hpp"

namespace tauex::coverage {

GoalRegion::GoalRegion(const geometry::Aabb& box, double resolution)
    : box_(box), resolution_(resolution) {
  TAUEX_CHECK((box.max.array() > box.min.array()).all(), ErrorCode::kInvalidParameter,
              "coverage_goal", "must be a non-empty box (max > min on every axis)");
  TAUEX_CHECK(resolution > 0 && std::isfinite(resolution), ErrorCode::kInvalidParameter,
              "resolution", "must be > 0");
  double total = 1;
  for (int a = 0; a < 3; ++a) {
    const double n = std::ceil((box.max[a] - box.min[a]) / resolution - 1e-9);
    n_[static_cast<std::size_t>(a)] = static_cast<int>(std::max(1.0, std::min(n, 1e8)));
    total *= n_[static_cast<std::size_t>(a)];
  }
  TAUEX_CHECK(total <= double(1 << 24), ErrorCode::kInvalidParameter, "resolution",
              "gives more than 2^24 goal cells");
}

Vec3 GoalRegion::cellCenter(ElementId id) const {
  const int x = static_cast<int>(id % static_cast<ElementId>(n_[0]));
  const int y = static_cast<int>((id / static_cast<ElementId>(n_[0])) % n_[1]);
  const int z = static_cast<int>(id / static_cast<ElementId>(n_[0] * n_[1]));
  return box_.min + resolution_ * Vec3(x + 0.5, y + 0.5, z + 0.5);
}

bool GoalRegion::cellOf(const Vec3& p_W, ElementId& id) const {
  int c[3];
  for (int a = 0; a < 3; ++a) {
    const double f = std::floor((p_W[a] - box_.min[a]) / resolution_);
    if (!(f >= 0) || f >= n_[static_cast<std::size_t>(a)]) return false;
    c[a] = static_cast<int>(f);
  }
  id = static_cast<ElementId>(c[0] + n_[0] * (c[1] + n_[1] * c[2]));
  return true;
}

void GoalRegion::segmentCells(const Vec3& a, const Vec3& b, std::vector<ElementId>& out) const {
  // Clip a→b to the cell box first (slab test), then sample.
  const Vec3 hi = box_.min + resolution_ * Vec3(n_[0], n_[1], n_[2]);
  const Vec3 d = b - a;
  double t0 = 0, t1 = 1;
  for (int k = 0; k < 3; ++k) {
    if (d[k] == 0) {
      if (a[k] < box_.min[k] || a[k] >= hi[k]) return;
      continue;
    }
    double ta = (box_.min[k] - a[k]) / d[k];
    double tb = (hi[k] - a[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  if (t0 > t1) return;
  const double len = d.norm() * (t1 - t0);
  const int n = std::max(1, static_cast<int>(std::ceil(len / (0.25 * resolution_))));
  ElementId id = 0;
  for (int i = 0; i <= n; ++i) {
    const double t = t0 + (t1 - t0) * i / n;
    if (cellOf(a + t * d, id)) out.push_back(id);
  }
}

std::vector<ElementId> GoalRegion::coverableCells(const geometry::Scene& scene) const {
  std::vector<ElementId> ids;
  for (ElementId id = 0; id < size(); ++id) {
    const Vec3 p = cellCenter(id);
    const auto inside = [&p](const geometry::Obstacle& o) {
      return o.type != geometry::ShapeType::kMesh && o.containsPrimitive(p);
    };
    if (std::none_of(scene.obstacles.begin(), scene.obstacles.end(), inside)) ids.push_back(id);
  }
  return ids;
}

namespace {
std::atomic<bool> g_marked_cells{true};
}  // namespace

SensorCoverage::SensorCoverage(std::shared_ptr<const sensor::RangeSensor> sensor,
                               std::shared_ptr<const GoalRegion> goal)
    : sensor_(std::move(sensor)), goal_(std::move(goal)) {
  TAUEX_CHECK(sensor_ != nullptr, ErrorCode::kInvalidArgument, "sensor", "is null");
  TAUEX_CHECK(goal_ != nullptr, ErrorCode::kInvalidArgument, "goal", "is null");
}

void SensorCoverage::setMarkedCells(bool on) {
  g_marked_cells.store(on);
}

std::vector<ElementId> SensorCoverage::covered(const VecX& q) const {
  const map::Scan scan = sensor_->scan(q);
  const bool marked = g_marked_cells.load(std::memory_order_relaxed);
  // Marks of this thread's last call (a cell is seen iff mark[id] == stamp).
  thread_local std::vector<std::uint16_t> mark;
  thread_local std::uint16_t stamp = 0;
  thread_local std::vector<ElementId> samples;
  if (marked) {
    if (mark.size() < goal_->size()) mark.resize(goal_->size(), 0);
    if (++stamp == 0) {  // wrapped: forget every mark
      std::fill(mark.begin(), mark.end(), 0);
      stamp = 1;
    }
  }
  std::vector<ElementId> out;
  std::vector<ElementId>& put = marked ? samples : out;
  put.clear();
  for (std::size_t i = 0; i < scan.endpoints.size(); ++i) {
    const map::RayOutcome o = scan.outcomes[i];
    if (o == map::RayOutcome::kNoReturn) continue;
    const Vec3& e = scan.endpoints[i];
    const Vec3 d = e - scan.origin;
    const double len = d.norm();
    if (len <= 0) continue;
    // Up to just before the end point; the end cell only for a hit.
    const double back = std::min(len, 0.25 * goal_->resolution());
    goal_->segmentCells(scan.origin, e - d * (back / len), put);
    if (o == map::RayOutcome::kHit) {
      ElementId id = 0;
      if (goal_->cellOf(e, id)) put.push_back(id);
    }
    if (marked) {
      for (const ElementId id : samples) {
        if (mark[id] != stamp) {
          mark[id] = stamp;
          out.push_back(id);
        }
      }
      samples.clear();
    }
  }
  std::sort(out.begin(), out.end());
  if (!marked) out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

ToolCoverage::ToolCoverage(std::shared_ptr<const robot::RobotModel> model, const Pose& X_WB,
                           std::shared_ptr<const GoalRegion> goal, double radius)
    : model_(std::move(model)), X_WB_(X_WB), goal_(std::move(goal)), radius_(radius) {
  TAUEX_CHECK(model_ != nullptr, ErrorCode::kInvalidArgument, "model", "is null");
  TAUEX_CHECK(goal_ != nullptr, ErrorCode::kInvalidArgument, "goal", "is null");
  TAUEX_CHECK(radius > 0 && std::isfinite(radius), ErrorCode::kInvalidParameter, "tool_radius",
              "must be > 0");
}

std::vector<ElementId> ToolCoverage::covered(const VecX& q) const {
  const Vec3 p = (X_WB_ * robot::toolPose(*model_, q)).translation();
  std::vector<ElementId> out;
  const double r = goal_->resolution();
  int lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    lo[a] = std::max(0, static_cast<int>(std::floor((p[a] - radius_ - goal_->box().min[a]) / r)));
    hi[a] = std::min(goal_->cells(a) - 1,
                     static_cast<int>(std::floor((p[a] + radius_ - goal_->box().min[a]) / r)));
  }
  for (int z = lo[2]; z <= hi[2]; ++z) {
    for (int y = lo[1]; y <= hi[1]; ++y) {
      for (int x = lo[0]; x <= hi[0]; ++x) {
        const auto id = static_cast<ElementId>(x + goal_->cells(0) * (y + goal_->cells(1) * z));
        if ((goal_->cellCenter(id) - p).norm() <= radius_) out.push_back(id);
      }
    }
  }
  return out;  // generated in ascending id order
}

}  // namespace tauex::coverage
