#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tauex/core/cancel.hpp"
#include "tauex/core/random.hpp"
#include "tauex/core/types.hpp"
#include "tauex/cost/cost.hpp"
#include "tauex/coverage/goal_region.hpp"
#include "tauex/coverage/tsp.hpp"
#include "tauex/planning/validity_checker.hpp"

namespace tauex::coverage {

/// Settings of Algorithms 1 and 2.
struct CoverageSettings {
  long long K = 300;             ///< RRT samples (iterations) grown from q_init
  long long K_prime = 200;       ///< RRT* samples grown from each q_i ∈ A (Algorithm 4)
  double step = 0.5;             ///< extension step of both trees [rad]
  double goal_radius = 0.2;      ///< an RRT* node this close to q_j [rad] may join q_j
  double rewire_factor = 1.1;    ///< RRT* γ = rewire_factor·γ*
  double coverage_target = 1.0;  ///< required fraction of the coverable goal cells, (0, 1]
  /// When true, coverage_target is a fraction of the coverable cells the RRT's nodes cover
  /// (what K samples can see), so a run never fails for lack of samples (COV); when false, of
  /// all coverable cells.
  bool target_of_tree = false;
};

/// The outcome of a coverage run.
struct CoverageResult {
  bool success = false;                ///< the required fraction of the coverable cells is covered
  std::string message;                 ///< on failure, what stayed uncovered
  std::vector<VecX> path;              ///< q_init … [rad]; empty on failure
  std::size_t tree_size = 0;           ///< RRT nodes (q_init included)
  std::size_t set_size = 0;            ///< |A|: configurations visited for coverage (q_init too)
  std::vector<int> chosen_nodes;       ///< RRT node indices of A in visiting order (0 = q_init)
  std::size_t goal_cells = 0;          ///< |W_goal| in cells
  std::size_t coverable_cells = 0;     ///< goal cells outside every obstacle
  std::size_t covered_cells = 0;       ///< goal cells covered by the path's configurations in A
  std::size_t tree_covered_cells = 0;  ///< goal cells covered by the whole tree
  double covered_fraction = 0;         ///< covered_cells / goal_cells
  double covered_fraction_coverable = 0;  ///< covered_cells / coverable_cells
  double path_cost = 0;                   ///< the path under the run's cost c (ĉ₀ + Σ c(e))
  /// Algorithm 2: how the tour was found (unset for Algorithm 1, which tours nothing)
  std::optional<TspMethod> tsp_method;
  double tsp_cost = 0;             ///< Algorithm 2: tour cost over the weights w_ij
  std::size_t fallback_paths = 0;  ///< Algorithm 2: tour legs γ_ij taken from the RRT, not RRT*
  /// Algorithm 2: ordered pairs (q_i, q_j) of A, i ≠ j, whose RRT* from q_i reached no node
  /// within goal_radius of q_j with a valid motion to it, so γ_ij is the RRT path (of the
  /// |A|(|A| − 1) pairs; all of them on the tour or not).
  std::size_t rrt_star_failures = 0;
  double time_s = 0;  ///< wall-clock time of the run [s]
};

/// One coverage problem in a known scene.
struct CoverageProblem {
  std::shared_ptr<const planning::ValidityChecker> checker;  ///< ground-truth validity
  std::shared_ptr<const cost::EdgeCost> cost;                ///< c of Algorithm 4 (ed, ista)
  std::shared_ptr<const CoverageFunction> coverage;          ///< F(q)
  std::shared_ptr<const GoalRegion> goal;
  std::vector<ElementId> coverable;  ///< coverable goal cells (GoalRegion::coverableCells)
  VecX lower, upper;                 ///< sampling box (joint limits) [rad]
  VecX q_init;                       ///< start [rad]
};

/// Algorithm 1 (cover_rrt): grows an RRT of K samples from q_init (cost c on its edges); if the
/// union of F over its nodes covers coverage_target of the coverable cells, returns the preorder
/// traversal of the tree walking each edge down and back up (continuous; the final climb after
/// the last new node is dropped), else fails naming the uncovered cells.
/// \throws tauex::Error (invalid_argument) for missing parts or wrong sizes,
///         (invalid_parameter) for settings out of range.
CoverageResult coverRrt(const CoverageProblem& problem, const CoverageSettings& settings, Rng& rng,
                        const CancelToken* cancel = nullptr);

/// Algorithm 2 (cover_optimal): the same RRT (same rng draws as coverRrt), greedy set cover
/// (Algorithm 3) from {q_init} over its nodes (stopped once coverage_target is met), then
/// Algorithm 4: from each q_i ∈ A an RRT* of K_prime samples with cost c; γ_ij ends at q_j
/// through the cheapest RRT* node within goal_radius of q_j with a valid motion to it. When
/// there is none, or the RRT path between the two nodes (up to their common ancestor and down)
/// is cheaper, that path is used. For a symmetric c, w_ij = w_ji = the cheaper direction. The
/// open TSP from q_init over A (solveTsp: exact up to 12 nodes, else Christofides for a symmetric
/// c, the asymmetric heuristic otherwise) orders the γ's, which are joined into one path.
CoverageResult coverOptimal(const CoverageProblem& problem, const CoverageSettings& settings,
                            Rng& rng, const CancelToken* cancel = nullptr);

}  // namespace tauex::coverage
