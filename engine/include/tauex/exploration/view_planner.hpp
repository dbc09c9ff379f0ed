#pragma once

#include <memory>
#include <string>
#include <vector>

#include "tauex/core/cancel.hpp"
#include "tauex/core/params.hpp"
#include "tauex/core/random.hpp"
#include "tauex/cost/cost.hpp"
#include "tauex/map/dense_grid.hpp"
#include "tauex/planning/planner.hpp"
#include "tauex/planning/search_tree.hpp"
#include "tauex/robot/robot_model.hpp"
#include "tauex/sensor/gain_predictor.hpp"
#include "tauex/session/map_validity_checker.hpp"

namespace tauex::exploration {

/// Wall-clock split of one ViewPlanner::choose call [s] (for benchmarks; no result depends on
/// it).
struct ViewTimings {
  double checker_s =
      0.0;  ///< snapshot of the map for collision checking (session::MapValidityChecker)
  double tree_s = 0.0;     ///< growing the K-sample tree in the map's free space
  double gain_s = 0.0;     ///< predicted gain of every tree node
  double utility_s = 0.0;  ///< utilities of every node, the best node and its path
  /// Process CPU time (std::clock: every thread of the process, so meaningful only when nothing
  /// else runs in it) of the tree growth and of the gain prediction [s].
  double tree_cpu_s = 0.0;
  double gain_cpu_s = 0.0;
  double total() const { return checker_s + tree_s + gain_s + utility_s; }
};

/// How a choice ended.
enum class ViewStatus {
  kChosen,          ///< a node with utility > 0 was found
  kNotInformative,  ///< no node's predicted gain exceeds min_gain
  kInvalidStart,    ///< the current configuration collides with the map (unknown blocks)
  kCanceled,        ///< the cancel token was set while the tree grew
};

/// The outcome of one iteration's choice (lines 3–9 of Algorithm 5).
struct ViewChoice {
  ViewStatus status = ViewStatus::kNotInformative;
  int best = -1;              ///< chosen tree node (-1 unless kChosen)
  std::vector<VecX> path;     ///< root (the current configuration) … best node [rad]
  double predicted_gain = 0;  ///< v of the best node [m³]
  double predicted_cost = 0;  ///< c = ε + cost of the tree path to it (ISTA or ED)
  double utility = 0;         ///< U = v^α·c^(α−1), or v for exp_tau_rrt_star_v
  int tree_size = 0;          ///< nodes in the tree, root included
  /// Nodes whose coarse gain bound was marched (pruned search) and nodes whose gain was
  /// predicted by ray casting (every node but the root without pruning).
  int gains_bounded = 0;
  int gains_predicted = 0;
  ViewTimings timings;
};

/// One iteration's choice of Algorithm 5 and its variants (Table 5.1), shared by Explorer and
/// the benchmarks: snapshot the map's dense grid into a session::MapValidityChecker (unknown
/// blocks; self-filtered at the current configuration, so that an occupied cell straddling the
/// arm's surface does not invalidate the root), grow the variant's tree (RRT* or RRT, ISTA or ED
/// cost, params K, step, rewire_factor) from the current configuration, predict the gain v of
/// every node on `threads` threads and pick the node of largest utility U = v^α·c^(α−1) with c = ε
/// + cost of its tree path (v alone for exp_tau_rrt_star_v) among the nodes with v > min_gain; ties
/// go to the lower node index. Every node's gain depends only on the node and the grid, so the
/// choice does not depend on the thread count. With the parameter prune_gain (default on) the
/// search is pruned exactly: nodes are visited in decreasing order of the utility that the largest
/// possible gain (GainPredictor::patternBound) would give them, in fixed batches; a node is ray
/// cast only if neither that bound, nor its coarse bound (GainPredictor::upperBound over
/// UnknownBlocks), nor its occlusion-aware bound (GainPredictor::occlusionBound) makes it lose to
/// the best utility found so far, and the search stops at the first
/// batch that the first bound rules out. The pruned nodes cannot be the maximum (nor tie with it),
/// so the chosen node, its path, gain, cost and utility are those of the full search. Immutable;
/// choose() may run concurrently on different grids and Rngs.
class ViewPlanner {
 public:
  /// \param X_WB robot base pose in W
  /// \param algorithm one of exp_tau_rrt_star, exp_tau_rrt, exp_d_rrt_star, exp_tau_rrt_star_v
  /// \param params the algorithm's parameters (its declaration's defaults filled in)
  /// \param threads threads that predict gains (0: all cores; tauex::parallelFor)
  /// \throws tauex::Error (unknown_algorithm) for another algorithm, (invalid_argument) if
  ///         robot is null, (invalid_parameter) for parameters out of range.
  ViewPlanner(std::shared_ptr<const robot::RobotModel> robot, const Pose& X_WB,
              const std::string& algorithm, const ParamSet& params, int threads = 0);

  /// Grows the tree from q [rad] in the free space of `grid`, scores every node, returns the
  /// best. Draws every sample from `rng`. `checker`, if given, must be a checker of `grid`
  /// (e.g. self-filtered where the robot stands); otherwise one self-filtered at q is made.
  ViewChoice choose(const map::DenseGrid& grid, const VecX& q, Rng& rng,
                    const CancelToken* cancel = nullptr,
                    std::shared_ptr<const session::MapValidityChecker> checker = nullptr) const;

  /// Predicted gain [m³] of every node of `tree` on `grid` (index i: node i).
  std::vector<double> predictGains(const map::DenseGrid& grid,
                                   const planning::SearchTree& tree) const;

  /// Whether choose() prunes the gain search (parameter prune_gain).
  bool prunes() const { return prune_; }
  /// Whether the pruned search also rules nodes out by GainPredictor::occlusionBound before ray
  /// casting them (default on; exact either way, so no result depends on it).
  void setOcclusionBound(bool on) { occlusion_bound_ = on; }
  bool occlusionBound() const { return occlusion_bound_; }
  /// Whether the pruned search, with the occlusion-aware bound on, stops trying the coarse
  /// bound first once it rules out fewer than half the nodes it is tried on (default on),
  /// process-wide. Exact either way: only the time of the search depends on it.
  static void setAdaptiveBoundOrder(bool on);

  const sensor::GainPredictor& predictor() const { return predictor_; }
  const std::shared_ptr<const cost::EdgeCost>& edgeCost() const { return edge_cost_; }
  /// Threads predictGains uses (≥ 1).
  int threads() const { return threads_; }

 private:
  /// Nodes per chunk of the parallel gain prediction; nodes in the first batch of the pruned
  /// search (each later batch twice the size, up to the largest); cells per block edge of its
  /// coarse bound; once the coarse bound goes second, the nodes it still goes first on (one in
  /// kCoarseProbe).
  static constexpr std::size_t kGainGrain = 8;
  static constexpr std::size_t kFirstBatch = 8;
  static constexpr std::size_t kMaxBatch = 64;
  static constexpr int kBoundBlock = 4;
  static constexpr std::size_t kCoarseProbe = 4;

  /// U = v^α·c^(α−1), or v alone.
  double utilityOf(double v, double c) const;
  /// The chosen node (-1: none informative); fills `gains` (0 where not predicted) and the
  /// counters of `out`.
  int bestNode(const map::DenseGrid& grid, const planning::SearchTree& tree,
               std::vector<double>& gains, ViewChoice& out) const;

  std::shared_ptr<const robot::RobotModel> robot_;
  Pose X_WB_;
  std::string planner_;  ///< "rrt_star" or "rrt"
  bool utility_;         ///< U = v^α c^(α−1), else v alone
  double alpha_, epsilon_, min_gain_;
  bool prune_;
  bool occlusion_bound_ = true;
  planning::PlannerSettings settings_;
  sensor::GainPredictor predictor_;
  std::shared_ptr<const cost::EdgeCost> edge_cost_;
  int threads_;
};

}  // namespace tauex::exploration
