#include "tauex/planning/scene_validity_checker.hpp"

#include <algorithm>
#include <cmath>

namespace tauex::planning {

SceneValidityChecker::SceneValidityChecker(std::shared_ptr<const robot::RobotModel> model,
                                           std::shared_ptr<const geometry::Scene> scene)
    : collision_(std::move(model), std::move(scene)) {}

bool SceneValidityChecker::isValid(const VecX& q) const {
  checks_.fetch_add(1, std::memory_order_relaxed);
  return collision_.model().withinLimits(q) && !collision_.inCollision(q);
}

bool SceneValidityChecker::isMotionValid(const VecX& a, const VecX& b) const {
  const double d = (b - a).norm();
  const int n = std::max(1, static_cast<int>(std::ceil(d / resolution())));
  if (!isValid(b)) return false;
  // Interior states i = 1 … n−1 in bisection order (midpoint first), then the start.
  struct Range {
    int lo, hi;
  };
  thread_local std::vector<Range> queue;
  queue.clear();
  if (n > 1) queue.push_back({1, n - 1});
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const Range r = queue[head];
    const int mid = (r.lo + r.hi) / 2;
    if (!isValid(a + (b - a) * (static_cast<double>(mid) / n))) return false;
    if (r.lo <= mid - 1) queue.push_back({r.lo, mid - 1});
    if (mid + 1 <= r.hi) queue.push_back({mid + 1, r.hi});
  }
  return isValid(a);
}

}  // namespace tauex::planning
