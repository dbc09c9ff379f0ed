#pragma once

#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "tauex/planning/nearest_neighbors.hpp"
#include "tauex/planning/planner.hpp"
#include "tauex/planning/search_tree.hpp"

namespace tauex::planning {

/// How a goal-less growth (TreePlanner::grow) ended.
enum class GrowStatus {
  kGrown,        ///< all iterations ran (or the time limit was reached)
  kInvalidRoot,  ///< the root configuration is not valid
  kCanceled,     ///< the cancel token was set
};

/// A planner that grows a tree from the start: the shared loop of RRT and RRT* (sample with goal
/// bias, nearest node, steer by the fixed step, check the motion, extend). After solve or grow
/// the whole tree stays readable: nodes, parents, cumulative costs, paths to any node — the
/// exploration algorithm grows τ-RRT* without a goal and scores every node.
class TreePlanner : public Planner {
 public:
  using Planner::Planner;

  /// Grows the tree from `root` for settings().iterations iterations without a goal (uniform
  /// samples only), replacing any previous tree.
  /// \throws tauex::Error (invalid_argument) if root has the wrong size.
  GrowStatus grow(const VecX& root, Rng& rng, const CancelToken* cancel = nullptr);

  const SearchTree& tree() const { return tree_; }
  /// The goal node of least cumulative cost, or -1.
  int bestGoalNode() const;

  /// Threads grow() may use (≤ 0: every core; default 1). With more than one, grow() draws the
  /// next kLookahead samples at once (the samples do not depend on the tree) and computes, in
  /// parallel (parallelFor, lookAhead), what extending toward each would compute in the tree as
  /// it stands: its first motion, and for RRT* the endpoint term h(q_new) and the edge costs
  /// and motion checks of the parent choice and the rewiring. Each extension then runs serially, in
  /// order, and uses those results if its nearest node is still the same (they depend only on the
  /// nodes' positions), else computes them itself. So the tree, and the random numbers drawn, never
  /// depend on the thread count (unless a cancel or a time limit stops the growth inside a batch:
  /// the batch's samples were drawn).
  void setThreads(int threads);
  static constexpr std::size_t kLookahead = 32;
  /// Whether grow() on several threads looks ahead (default) or extends one sample at a time,
  /// process-wide: the tree is the same either way.
  static void setLookAhead(bool on);
  /// Whether a looked-ahead extension finds its nearest node unchanged by measuring the nodes
  /// added since (default), when that node was the only one at its distance, rather than by a
  /// new search, process-wide: the tree is the same either way.
  static void setRecheckNewNodesOnly(bool on);

 protected:
  void doSolve(const VecX& start, const VecX& goal, Rng& rng, const CancelToken* cancel,
               PlanResult& result) override;

  /// What an extension computed about one tree node: c(node → new), c(new → node) and whether
  /// the two motions are valid (-1: not checked).
  struct Known {
    int node = -1;
    bool in_costed = false, out_costed = false;
    double in_cost = 0.0, out_cost = 0.0;
    int in_valid = -1, out_valid = -1;
  };
  using Memo = std::vector<Known>;
  /// The first motion of an extension toward a sample: from the nearest node `near` to
  /// q_new = steer(q_near, sample), `valid` if q_new differs from q_near and the motion is valid;
  /// `memo`: what a look-ahead computed for the rest of the extension; a look-ahead also keeps
  /// the tree's size then, the squared distances [rad²] of the sample's two nearest nodes and,
  /// for RRT*, q_new's neighbours within `radius` [rad] (index, squared distance [rad²]) and
  /// h(q_new) when terms are tracked (`term`, else NaN).
  struct FirstMotion {
    int near = -1;
    VecX q_new;
    bool valid = false;
    Memo memo;
    std::size_t tree_size = 0;
    double d2_near = 0.0, d2_second = 0.0;
    double radius = 0.0;
    std::vector<std::pair<std::size_t, double>> nbrs;
    double term = std::numeric_limits<double>::quiet_NaN();
  };
  /// The first motion toward `sample` in the current tree, into `m` (its memo and neighbours
  /// emptied, their storage kept); thread-safe while the tree does not change. `ahead`: for a
  /// look-ahead (also finds the second nearest node).
  void firstMotion(const VecX& sample, FirstMotion& m, bool ahead = false) const;
  /// Computes ahead, in the current tree, what extending toward `sample` would compute (at least
  /// its first motion), without changing anything (thread-safe while the tree does not change).
  virtual void lookAhead(const VecX& sample, FirstMotion& m) const;
  /// `ahead` if it was looked ahead for `sample` from the node that is still its nearest (so
  /// what it holds is what extending would compute now), else null.
  FirstMotion* stillValid(const VecX& sample, FirstMotion* ahead) const;

  /// Extends the tree toward `sample` and returns the new node, or -1 if none was added. With
  /// `ahead` (lookAhead of the same sample in an earlier tree) whose nearest node is still the
  /// nearest, what it computed is used instead of computing it again; the result is the same.
  virtual int extend(const VecX& sample, FirstMotion* ahead) = 0;
  /// Whether the search stops at the first path.
  virtual bool stopsAtFirstSolution() const = 0;

  void resetTree(const VecX& root);
  /// Adds a node to the tree and the nearest-neighbour index; `term`: h(q) if the caller has
  /// it (NaN: computed here when terms are tracked).
  int addNode(const VecX& q, int parent, double edge_cost,
              double term = std::numeric_limits<double>::quiet_NaN());

  /// h(q) of the cost (EdgeCost::endpointTerm) for node i, if terms are tracked, else 0.
  double nodeTerm(int i) const {
    return terms_.empty() ? 0.0 : terms_[static_cast<std::size_t>(i)];
  }

  SearchTree tree_;
  std::unique_ptr<NearestNeighbors> nn_;
  std::vector<int> goal_nodes_;
  /// Set by planners that use the cost's endpoint term: then resetTree/addNode cache h per node.
  bool track_terms_ = false;

 private:
  std::vector<double> terms_;
  int threads_ = 1;
  std::vector<VecX> samples_;
  std::vector<FirstMotion> ahead_;
};

/// RRT (LaValle): each new node joins the nearest tree node; stops at the first path.
class Rrt final : public TreePlanner {
 public:
  using TreePlanner::TreePlanner;
  std::string name() const override { return "rrt"; }

 protected:
  int extend(const VecX& sample, FirstMotion* ahead) override;
  bool stopsAtFirstSolution() const override { return true; }
};

/// RRT* (Karaman & Frazzoli 2011) with the r-disc neighbourhood
/// r(n) = min(step, γ·(ln n / n)^(1/d)), γ = rewire_factor·(2(1 + 1/d)·μ(X)/ζ_d)^(1/d) (the
/// bound OMPL 1.5.2 uses). The parent of a new node minimises cost(nbr) + c(nbr→new) over
/// collision-free neighbours (costs sorted first, motions checked lazily in that order); a
/// neighbour is rewired through the new node when cost(new) + c(new→nbr) is lower — the two
/// directions differ for asymmetric costs such as ISTA — and the change of cost is carried to all
/// its descendants. Edge costs must be non-negative (ED, ISTA and the true energy are). Exact
/// shortcuts that leave the result unchanged (up to rounding): with a cost that has an endpoint
/// term h (EdgeCost::hasEndpointTerm: ED, ISTA), h is cached per node, c(nbr→new) is costed
/// only for neighbours whose lower bound cost(nbr) + h(nbr) does not exceed the best valid
/// candidate so far, rewiring skips neighbours with cost(nbr) ≤ cost(new) + h(new), and
/// c(new→nbr) = c(nbr→new) + h(new) − h(nbr) without a second evaluation. With ISTA this is
/// τ-RRT*, with ED d-RRT*.
class RrtStar final : public TreePlanner {
 public:
  RrtStar(std::shared_ptr<const ValidityChecker> checker,
          std::shared_ptr<const cost::EdgeCost> cost, VecX lower, VecX upper,
          PlannerSettings settings);
  std::string name() const override { return "rrt_star"; }

  /// γ of the r-disc radius [rad].
  double gamma() const { return gamma_; }
  /// Neighbourhood radius [rad] when the tree has n nodes.
  double neighborhoodRadius(std::size_t n) const;

 protected:
  int extend(const VecX& sample, FirstMotion* ahead) override;
  void lookAhead(const VecX& sample, FirstMotion& m) const override;
  bool stopsAtFirstSolution() const override { return settings_.stop_at_first; }

 private:
  /// The parent choice and rewiring of a new node at m.q_new (m valid), every edge cost and
  /// motion check through `memo`; `apply`: add the node and rewire (returns the node), else
  /// only compute (returns -1).
  int connect(const FirstMotion& m, Memo& memo, bool apply);
  /// The nodes within the neighbourhood radius of m.q_new in the tree as it is (as
  /// NearestNeighbors::withinRadius gives them): from what m looked ahead, when it can tell.
  void neighbours(const FirstMotion& m, std::vector<std::pair<std::size_t, double>>& out) const;
  static Known& known(Memo& memo, int node);
  double inCost(Memo& memo, int i, const VecX& q_new) const;
  double outCost(Memo& memo, int i, const VecX& q_new, double term_new) const;
  /// Whether the motion node i → new (toward_new) or new → node i is valid, through memo.
  int motionValid(Memo& memo, int i, const VecX& q_new, bool toward_new) const;

  double gamma_;
  FirstMotion own_;  // an extension's own first motion and memo, when none was looked ahead
  struct Candidate {
    int node;
    double edge_cost;  // c(nbr → new)
    double total;      // cost(nbr) + c(nbr → new)
    int valid;         // -1 unknown, 0 invalid, 1 valid motion
    double bound;      // lower bound of total: cost(nbr) + h(nbr)
    bool costed;       // whether edge_cost and total are computed
  };
};

}  // namespace tauex::planning
