#include "tauex/planning/rrt.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "tauex/core/error.hpp"

namespace tauex::planning {

// ---- TreePlanner ------------------------------------------------------------------------------

void TreePlanner::resetTree(const VecX& root) {
  tree_.reset(root, cost_->initialCost());
  if (!nn_ || nn_->dimension() != dimension()) {
    nn_ = std::make_unique<NearestNeighbors>(dimension());
  } else {
    nn_->clear();
  }
  nn_->add(root);
  goal_nodes_.clear();
  terms_.clear();
  if (track_terms_) terms_.push_back(cost_->endpointTerm(root));
}

int TreePlanner::addNode(const VecX& q, int parent, double edge_cost) {
  const int i = tree_.add(q, parent, edge_cost);
  const std::size_t k = nn_->add(q);
  assert(k == static_cast<std::size_t>(i));
  (void)k;
  if (track_terms_) terms_.push_back(cost_->endpointTerm(q));
  return i;
}

int TreePlanner::bestGoalNode() const {
  int best = -1;
  for (int g : goal_nodes_) {
    if (best < 0 || tree_.node(g).cost < tree_.node(best).cost) best = g;
  }
  return best;
}

GrowStatus TreePlanner::grow(const VecX& root, Rng& rng, const CancelToken* cancel) {
  TAUEX_CHECK(root.size() == dimension(), ErrorCode::kInvalidArgument, "root",
              "expected " + std::to_string(dimension()) + " joint values");
  markStart();
  resetTree(root);
  if (!checker_->isValid(root)) return GrowStatus::kInvalidRoot;
  long long it = 0;
  for (; !shouldStop(it, cancel); ++it) {
    extend(sampleUniform(rng));
    reportProgress(it + 1, std::numeric_limits<double>::infinity());
  }
  return cancel != nullptr && cancel->canceled() && it < settings_.iterations
             ? GrowStatus::kCanceled
             : GrowStatus::kGrown;
}

void TreePlanner::doSolve(const VecX& start, const VecX& goal, Rng& rng, const CancelToken* cancel,
                          PlanResult& result) {
  resetTree(start);
  const double r_goal = settings_.goal_radius;
  if ((start - goal).norm() <= r_goal) goal_nodes_.push_back(0);
  long long it = 0;
  double best = goal_nodes_.empty() ? std::numeric_limits<double>::infinity() : tree_.node(0).cost;
  while (!(best < std::numeric_limits<double>::infinity() && stopsAtFirstSolution()) &&
         !shouldStop(it, cancel)) {
    const bool toward_goal = rng.uniform01() < settings_.goal_bias;
    const int n = extend(toward_goal ? goal : sampleUniform(rng));
    ++it;
    if (n >= 0 && (tree_.node(n).q - goal).norm() <= r_goal) goal_nodes_.push_back(n);
    const int g = bestGoalNode();
    if (g >= 0) best = tree_.node(g).cost;
    reportProgress(it, best);
  }
  result.iterations = it;
  result.tree_size = tree_.size();
  const int g = bestGoalNode();
  if (g >= 0) {
    result.status = PlanStatus::kSolved;
    result.path = tree_.pathTo(g);
    result.cost = tree_.node(g).cost;
  } else {
    result.status =
        cancel != nullptr && cancel->canceled() ? PlanStatus::kCanceled : PlanStatus::kNoPath;
  }
}

// ---- RRT --------------------------------------------------------------------------------------

int Rrt::extend(const VecX& sample) {
  const int near = static_cast<int>(nn_->nearest(sample));
  const VecX& q_near = tree_.node(near).q;
  VecX q_new = steer(q_near, sample);
  if ((q_new - q_near).squaredNorm() < 1e-24) return -1;
  if (!checker_->isMotionValid(q_near, q_new)) return -1;
  const double c = cost_->edgeCost(q_near, q_new);
  return addNode(q_new, near, c);
}

// ---- RRT* -------------------------------------------------------------------------------------

namespace {

// Volume of the unit ball in d dimensions, ζ_d = π^(d/2) / Γ(d/2 + 1).
double unitBallVolume(int d) {
  return std::pow(M_PI, d / 2.0) / std::tgamma(d / 2.0 + 1.0);
}

}  // namespace

RrtStar::RrtStar(std::shared_ptr<const ValidityChecker> checker,
                 std::shared_ptr<const cost::EdgeCost> cost, VecX lower, VecX upper,
                 PlannerSettings settings)
    : TreePlanner(std::move(checker), std::move(cost), std::move(lower), std::move(upper),
                  settings) {
  const double d = dimension();
  const double measure = (upper_ - lower_).prod();
  gamma_ = settings_.rewire_factor *
           std::pow(2.0 * (1.0 + 1.0 / d) * (measure / unitBallVolume(dimension())), 1.0 / d);
  track_terms_ = cost_->hasEndpointTerm() && !cost_->symmetric();
}

double RrtStar::neighborhoodRadius(std::size_t n) const {
  const double card = static_cast<double>(n);
  if (card <= 1.0) return settings_.step;
  return std::min(settings_.step, gamma_ * std::pow(std::log(card) / card, 1.0 / dimension()));
}

int RrtStar::extend(const VecX& sample) {
  const int near = static_cast<int>(nn_->nearest(sample));
  const VecX q_new = steer(tree_.node(near).q, sample);
  if ((q_new - tree_.node(near).q).squaredNorm() < 1e-24) return -1;
  if (!checker_->isMotionValid(tree_.node(near).q, q_new)) return -1;

  // Parent choice: least cost(nbr) + c(nbr → new) over neighbours with a valid motion (ties:
  // lower node index). The nearest node is always a candidate and its motion is known valid.
  // Candidates are costed in the order of their lower bounds cost(nbr) + h(nbr) ≤ total, and
  // only while a bound does not exceed the best total not known to be invalid; motions are
  // checked lazily, best total first.
  nn_->withinRadius(q_new, neighborhoodRadius(tree_.size() + 1), nbrs_);
  candidates_.clear();
  bool near_seen = false;
  const auto add_candidate = [&](int i, int valid) {
    const double bound = tree_.node(i).cost + nodeTerm(i);
    candidates_.push_back({i, 0.0, 0.0, valid, bound, false});
  };
  for (const auto& [idx, dist] : nbrs_) {
    const int i = static_cast<int>(idx);
    const bool is_near = i == near;
    near_seen = near_seen || is_near;
    add_candidate(i, is_near ? 1 : -1);
  }
  if (!near_seen) add_candidate(near, 1);
  const auto cost_candidate = [&](Candidate& cand) {
    const TreeNode& t = tree_.node(cand.node);
    cand.edge_cost = track_terms_ ? cost_->edgeCostFromTerm(t.q, nodeTerm(cand.node), q_new)
                                  : cost_->edgeCost(t.q, q_new);
    cand.total = t.cost + cand.edge_cost;
    cand.costed = true;
  };
  order_.resize(candidates_.size());
  for (std::size_t i = 0; i < order_.size(); ++i) order_[i] = i;
  std::sort(order_.begin(), order_.end(), [&](std::size_t a, std::size_t b) {
    return candidates_[a].bound < candidates_[b].bound ||
           (candidates_[a].bound == candidates_[b].bound &&
            candidates_[a].node < candidates_[b].node);
  });
  std::size_t next = 0;  // candidates order_[0, next) are costed
  const Candidate* parent = nullptr;
  while (parent == nullptr) {
    Candidate* best = nullptr;
    for (std::size_t k = 0; k < next; ++k) {
      Candidate& cand = candidates_[order_[k]];
      if (cand.valid == 0) continue;
      if (best == nullptr || cand.total < best->total ||
          (cand.total == best->total && cand.node < best->node)) {
        best = &cand;
      }
    }
    if (next < order_.size() &&
        (best == nullptr || candidates_[order_[next]].bound <= best->total)) {
      cost_candidate(candidates_[order_[next++]]);
      continue;
    }
    assert(best != nullptr);  // the nearest node is valid
    // Every candidate not yet costed has total ≥ bound > best->total.
    if (best->valid < 0) {
      best->valid = checker_->isMotionValid(tree_.node(best->node).q, q_new) ? 1 : 0;
    }
    if (best->valid == 1) parent = best;
  }
  const int parent_node = parent->node;
  const int n = addNode(q_new, parent_node, parent->edge_cost);

  // Rewiring: a neighbour moves under the new node if cost(new) + c(new → nbr) is lower.
  const bool symmetric = cost_->symmetric();
  const bool has_term = cost_->hasEndpointTerm();
  const double cost_new = tree_.node(n).cost;
  const double term_new = nodeTerm(n);
  for (Candidate& cand : candidates_) {
    if (cand.node == parent_node) continue;
    const TreeNode& nbr = tree_.node(cand.node);
    // c(new → nbr) ≥ h(new) ≥ 0, so a neighbour no dearer than cost(new) + h(new) cannot
    // improve through the new node: skip the (possibly expensive) cost evaluation.
    if (cost_new + term_new >= nbr.cost) continue;
    double c = 0.0;
    if (cand.costed && symmetric) {
      c = cand.edge_cost;
    } else if (cand.costed && has_term) {
      c = cand.edge_cost + term_new - nodeTerm(cand.node);
    } else if (track_terms_) {
      c = cost_->edgeCostFromTerm(q_new, term_new, nbr.q);
    } else {
      c = cost_->edgeCost(q_new, nbr.q);
    }
    const double through_new = cost_new + c;
    if (!(through_new < nbr.cost - 1e-12 * std::max(1.0, std::abs(nbr.cost)))) continue;
    if (cand.valid < 0) cand.valid = checker_->isMotionValid(q_new, nbr.q) ? 1 : 0;
    if (cand.valid != 1) continue;
    // The tree stores the edge cost as evaluated directly (not the rounding of the identity),
    // so cumulative costs equal the path cost recomputed edge by edge.
    if (cand.costed && !symmetric && has_term) {
      c = track_terms_ ? cost_->edgeCostFromTerm(q_new, term_new, nbr.q)
                       : cost_->edgeCost(q_new, nbr.q);
    }
    tree_.reparent(cand.node, n, c);
  }
  return n;
}

}  // namespace tauex::planning
