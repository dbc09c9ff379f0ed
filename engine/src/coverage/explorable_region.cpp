#include "tauex/coverage/explorable_region.hpp"

#include <atomic>
#include <cstdint>

#include "tauex/core/error.hpp"
#include "tauex/core/parallel.hpp"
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
  while (valid < samples && r.draws < max_draws) {
    const VecX q = rng.uniform(lower, upper);
    ++r.draws;
    if (!checker.isValid(q)) continue;
    r.samples.push_back(q);
    ++valid;
  }

  const std::vector<ElementId> free = freeCells(goal, scene);
  r.free_cells = free.size();
  // Samples mark what they see in one shared table; the union does not depend on the order.
  std::vector<std::atomic<std::uint8_t>> seen(goal.size());
  parallelFor(
      r.samples.size(), threads,
      [&](std::size_t i) {
        for (ElementId id : f.covered(r.samples[i])) seen[id].store(1, std::memory_order_relaxed);
      },
      8);
  for (ElementId id : free) {
    if (seen[id].load(std::memory_order_relaxed) != 0) r.cells.push_back(id);
  }
  return r;
}

}  // namespace tauex::coverage
