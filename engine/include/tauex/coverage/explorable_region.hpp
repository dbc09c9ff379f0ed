#pragma once

#include <vector>

#include "tauex/core/random.hpp"
#include "tauex/core/types.hpp"
#include "tauex/coverage/goal_region.hpp"
#include "tauex/geometry/scene.hpp"
#include "tauex/planning/validity_checker.hpp"

namespace tauex::coverage {

/// Configurations sampled for the explorable region unless a run asks for another number.
constexpr long long kDefaultExplorableSamples = 1000;

/// The explorable region: what the sensor can see from somewhere, as goal cells.
struct ExplorableRegion {
  std::vector<ElementId> cells;  ///< the explorable goal cells, ascending
  std::vector<VecX> samples;     ///< the valid configurations whose views were united [rad]
  long long draws = 0;           ///< configurations drawn (valid or not), q_init excluded
  std::size_t free_cells = 0;    ///< goal cells whose centre lies outside every obstacle
};

/// Goal cells whose centre lies outside every obstacle of `scene` (primitives and closed
/// meshes, geometry::SolidQuery), ascending.
std::vector<ElementId> freeCells(const GoalRegion& goal, const geometry::Scene& scene);

/// "Everything the sensor can see from somewhere", discretised as the cells of `goal` (use the
/// workspace box at the map resolution): the free cells (freeCells) that F covers at some valid
/// configuration. Estimated by sampling: q_init (when `checker` accepts it), then configurations
/// drawn uniformly in [lower, upper] from `rng` until `samples` of them are valid or
/// 100·samples have been drawn, and the union of F over the valid ones, restricted to the free
/// cells. This is a sampled under-approximation of the true region: every returned cell is seen
/// from a returned sample, but cells seen only from configurations that were not drawn are
/// missing. The draws of a call with fewer samples are a prefix of those of a call with more
/// (same seed), so more samples give a superset. F is evaluated on `threads` threads (≥ 1); the
/// result does not depend on it.
/// \throws tauex::Error (invalid_parameter) "explorable_samples" when samples < 0,
///         (invalid_argument) for limits or q_init of different sizes.
ExplorableRegion explorableRegion(const GoalRegion& goal, const geometry::Scene& scene,
                                  const CoverageFunction& f,
                                  const planning::ValidityChecker& checker, const VecX& lower,
                                  const VecX& upper, const VecX& q_init, long long samples,
                                  Rng& rng, int threads = 1);

}  // namespace tauex::coverage
