#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "tauex/core/types.hpp"
#include "tauex/map/dense_grid.hpp"
#include "tauex/robot/robot_model.hpp"

namespace tauex::session {
class MapValidityChecker;
}  // namespace tauex::session

namespace tauex::exploration {

/// Binary entropy H(p) = −p·log₂p − (1 − p)·log₂(1 − p) [bit]; 0 at p ≤ 0 and p ≥ 1.
double binaryEntropy(double p);

/// Expected reduction [bit] of one configuration's entropy when a scan observes `seen` of the
/// `unknown` map cells its body occupies, each unknown cell occupied independently with
/// probability `occupancy_prior` (the discrete form of Yu & Gupta's Poisson obstacle model):
/// with a = (1 − p₀)^seen and b = (1 − p₀)^(unknown − seen), P(free) = a·b before the scan; the
/// scan finds the seen cells all free with probability a (then P(free) = b) and otherwise
/// blocks the configuration (entropy 0), so ER = H(a·b) − a·H(b) ≥ 0 (H is concave, H(0) = 0).
/// \throws tauex::Error (invalid_argument) for seen > unknown or a prior outside (0, 1).
double configurationEntropyReduction(int unknown, int seen, double occupancy_prior);

/// Wang & Gupta's (2007) configuration-space entropy over a fixed set of sampled
/// configurations, after Yu & Gupta (2004): each sample q_k is free or blocked; in a map whose
/// unknown cells are each occupied with probability p₀, P(q_k free) = 0 if its body (the
/// robot's capsules at q_k) meets an obstacle cell, leaves the grid or collides with itself,
/// else (1 − p₀)^u_k with u_k the unknown cells the body meets (closed cell boxes, as
/// session::MapValidityChecker). The C-space entropy is Σ_k H(P(q_k free)) [bit]; the expected
/// entropy reduction of a scan that observes a set of cells is Σ_k
/// configurationEntropyReduction(u_k, s_k, p₀), s_k the observed cells among q_k's unknown ones.
/// The cells each sample's body meets are found once (the grid's geometry never changes); update()
/// reads the cell states. An obstacle cell is an occupied cell that the planner's checker also
/// blocks: the occupied cells the robot's own body covers where it stands
/// (session::MapValidityChecker's self-filtering) are free for every sample, as for the planner;
/// otherwise the cells the base link covers in every configuration would block every sample once
/// seen occupied. Not thread-safe to update; const queries are thread-safe between updates.
class CSpaceEntropy {
 public:
  /// \param X_WB robot base pose in W
  /// \param grid the map's grid (its geometry and, for the first update(), its states)
  /// \param samples configurations [rad], each of size model->dof()
  /// \param occupancy_prior p₀ in (0, 1)
  /// \throws tauex::Error (invalid_argument) for a null model, a sample of the wrong size or
  ///         a prior outside (0, 1).
  CSpaceEntropy(std::shared_ptr<const robot::RobotModel> model, const Pose& X_WB,
                const map::DenseGrid& grid, std::vector<VecX> samples, double occupancy_prior);

  /// Reads the states of the sample's cells from `grid` (the same geometry as at construction).
  /// With `checker` (made on the same grid), an occupied cell it does not block is free.
  void update(const map::DenseGrid& grid, const session::MapValidityChecker* checker = nullptr);

  /// Number of samples.
  std::size_t size() const { return samples_.size(); }
  const VecX& sample(std::size_t k) const { return samples_[k]; }
  /// Linear grid indices of the cells sample k's body meets, ascending (empty if its body
  /// leaves the grid or collides with itself: it is always blocked).
  const std::vector<int>& bodyCells(std::size_t k) const { return cells_[k]; }
  /// Unknown cells of sample k's body at the last update (−1: blocked).
  int unknownCells(std::size_t k) const { return unknown_[k]; }
  /// P(q_k free) at the last update.
  double freeProbability(std::size_t k) const;
  /// Σ_k H(P(q_k free)) [bit] at the last update.
  double entropy() const;
  /// Expected entropy reduction [bit] of a scan that observes the cells `observed` (linear
  /// indices, each once).
  double expectedReduction(const std::vector<int>& observed) const;

 private:
  std::vector<VecX> samples_;
  double prior_;
  std::vector<std::vector<int>> cells_;
  std::vector<char> always_blocked_;
  std::vector<int> unknown_;
  /// For each grid cell, the samples of uncertain entropy whose body meets it while unknown.
  std::vector<std::vector<std::int32_t>> watchers_;
};

}  // namespace tauex::exploration
