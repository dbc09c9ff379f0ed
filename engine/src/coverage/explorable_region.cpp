#include "tauex/coverage/explorable_region.hpp"

#include <algorithm>
#include <thread>

#include "tauex/core/error.hpp"
#include "tauex/geometry/volume.hpp"

namespace tauex::coverage {

std::vector<ElementId> freeCells(const GoalRegion& goal, const geometry::Scene& scene) {
  const geometry::SolidQuery solids(scene);
  std::vector<ElementId> ids;
  for (ElementId id = 0; id < goal.size(); ++id) {
    if (!solids.occupied(goal.cellCenter(id))) ids.push_back(id);
  }
  return ids;
}

ExplorableRegion explorableRegion(const GoalRegion& goal, const geometry::Scene& scene,
                                  const CoverageFunction& f,
                                  const planning::ValidityChecker& checker, const VecX& lower,
                                  const VecX& upper, const VecX& q_init, long long samples,
                                  Rng& rng, int threads) {
  TAUEX_CHECK(samples >= 0, ErrorCode::kInvalidParameter, "explorable_samples", "must be >= 0");
  TAUEX_CHECK(lower.size() == upper.size() && q_init.size() == lower.size(),
              ErrorCode::kInvalidArgument, "q_init", "limits and q_init differ in size");
  ExplorableRegion r;
  if (checker.isValid(q_init)) r.samples.push_back(q_init);
  const long long max_draws = 100 * samples;
  long long valid = 0;
  VecX q(lower.size());
  while (valid < samples && r.draws < max_draws) {
    for (Eigen::Index j = 0; j < q.size(); ++j) q[j] = rng.uniform(lower[j], upper[j]);
    ++r.draws;
    if (!checker.isValid(q)) continue;
    r.samples.push_back(q);
    ++valid;
  }

  const std::vector<ElementId> free = freeCells(goal, scene);
  r.free_cells = free.size();
  // Each thread marks what its samples see; the union does not depend on the split.
  const int n_threads = std::clamp(threads, 1, std::max(1, static_cast<int>(r.samples.size() / 8)));
  std::vector<std::vector<char>> seen(static_cast<std::size_t>(n_threads),
                                      std::vector<char>(goal.size(), 0));
  auto work = [&](int k) {
    std::vector<char>& mine = seen[static_cast<std::size_t>(k)];
    for (std::size_t i = static_cast<std::size_t>(k); i < r.samples.size();
         i += static_cast<std::size_t>(n_threads)) {
      for (ElementId id : f.covered(r.samples[i])) mine[id] = 1;
    }
  };
  if (n_threads == 1) {
    work(0);
  } else {
    std::vector<std::thread> pool;
    for (int k = 0; k < n_threads; ++k) pool.emplace_back(work, k);
    for (auto& t : pool) t.join();
  }
  for (ElementId id : free) {
    for (const auto& s : seen) {
      if (s[id]) {
        r.cells.push_back(id);
        break;
      }
    }
  }
  return r;
}

}  // namespace tauex::coverage
