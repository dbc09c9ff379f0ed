#include "tauex/planning/rrt.hpp"

#include <algorithm>
#include <atomic>
#include <cassert>
#include <cmath>

#include "tauex/core/error.hpp"
#include "tauex/core/parallel.hpp"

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

int TreePlanner::addNode(const VecX& q, int parent, double edge_cost, double term) {
  const int i = tree_.add(q, parent, edge_cost);
  const std::size_t k = nn_->add(q);
  assert(k == static_cast<std::size_t>(i));
  (void)k;
  if (track_terms_) terms_.push_back(std::isnan(term) ? cost_->endpointTerm(q) : term);
  return i;
}

int TreePlanner::bestGoalNode() const {
  int best = -1;
  for (int g : goal_nodes_) {
    if (best < 0 || tree_.node(g).cost < tree_.node(best).cost) best = g;
  }
  return best;
}

namespace {

// TreePlanner::setLookAhead, TreePlanner::setRecheckNewNodesOnly.
std::atomic<bool> g_look_ahead{true};
std::atomic<bool> g_new_nodes_only{true};

}  // namespace

void TreePlanner::setThreads(int threads) {
  threads_ = resolveThreads(threads);
}

void TreePlanner::setLookAhead(bool on) {
  g_look_ahead.store(on);
}

void TreePlanner::setRecheckNewNodesOnly(bool on) {
  g_new_nodes_only.store(on);
}

void TreePlanner::firstMotion(const VecX& sample, FirstMotion& m, bool ahead) const {
  m.memo.clear();
  m.nbrs.clear();
  m.radius = 0.0;
  m.term = std::numeric_limits<double>::quiet_NaN();
  m.tree_size = nn_->size();
  m.near = static_cast<int>(ahead ? nn_->nearestTwo(sample, m.d2_near, m.d2_second)
                                  : nn_->nearest(sample));
  const VecX& q_near = tree_.node(m.near).q;
  m.q_new = steer(q_near, sample);
  m.valid = (m.q_new - q_near).squaredNorm() >= 1e-24 && checker_->isMotionValid(q_near, m.q_new);
}

void TreePlanner::lookAhead(const VecX& sample, FirstMotion& m) const {
  firstMotion(sample, m, true);
}

TreePlanner::FirstMotion* TreePlanner::stillValid(const VecX& sample, FirstMotion* ahead) const {
  if (ahead == nullptr) return nullptr;
  // Only the nodes added since can be nearer: if the nearest node was the only one at its
  // distance and none of them is as near, it still is the nearest (no tie to break).
  bool recheck =
      !g_new_nodes_only.load(std::memory_order_relaxed) || !(ahead->d2_near < ahead->d2_second);
  for (std::size_t i = ahead->tree_size; i < nn_->size() && !recheck; ++i) {
    recheck = nn_->squaredDistance(sample, i) <= ahead->d2_near;
  }
  if (!recheck || static_cast<int>(nn_->nearest(sample)) == ahead->near) return ahead;
  return nullptr;
}

GrowStatus TreePlanner::grow(const VecX& root, Rng& rng, const CancelToken* cancel) {
  TAUEX_CHECK(root.size() == dimension(), ErrorCode::kInvalidArgument, "root",
              "expected " + std::to_string(dimension()) + " joint values");
  markStart();
  resetTree(root);
  if (!checker_->isValid(root)) return GrowStatus::kInvalidRoot;
  long long it = 0;
  while (!shouldStop(it, cancel)) {
    if (threads_ <= 1 || !g_look_ahead.load(std::memory_order_relaxed)) {
      extend(sampleUniform(rng), nullptr);
      reportProgress(++it, std::numeric_limits<double>::infinity());
      continue;
    }
    const auto count = static_cast<std::size_t>(
        std::min<long long>(static_cast<long long>(kLookahead), settings_.iterations - it));
    samples_.resize(count);
    for (VecX& s : samples_) s = sampleUniform(rng);
    ahead_.resize(count);
    parallelFor(count, threads_, [&](std::size_t j) {
      lookAhead(samples_[j], ahead_[j]);
    });
    for (std::size_t j = 0; j < count && (j == 0 || !shouldStop(it, cancel)); ++j) {
      extend(samples_[j], &ahead_[j]);
      reportProgress(++it, std::numeric_limits<double>::infinity());
    }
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
    const int n = extend(toward_goal ? goal : sampleUniform(rng), nullptr);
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

int Rrt::extend(const VecX& sample, FirstMotion* ahead) {
  FirstMotion own;
  const FirstMotion* known = stillValid(sample, ahead);
  if (known == nullptr) {
    firstMotion(sample, own);
    known = &own;
  }
  const FirstMotion& m = *known;
  if (!m.valid) return -1;
  const double c = cost_->edgeCost(tree_.node(m.near).q, m.q_new);
  return addNode(m.q_new, m.near, c);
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

RrtStar::Known& RrtStar::known(Memo& memo, int node) {
  for (Known& k : memo) {
    if (k.node == node) return k;
  }
  memo.push_back(Known{node});
  return memo.back();
}

double RrtStar::inCost(Memo& memo, int i, const VecX& q_new) const {
  Known& k = known(memo, i);
  if (!k.in_costed) {
    const VecX& q = tree_.node(i).q;
    k.in_cost =
        track_terms_ ? cost_->edgeCostFromTerm(q, nodeTerm(i), q_new) : cost_->edgeCost(q, q_new);
    k.in_costed = true;
  }
  return k.in_cost;
}

double RrtStar::outCost(Memo& memo, int i, const VecX& q_new, double term_new) const {
  Known& k = known(memo, i);
  if (!k.out_costed) {
    const VecX& q = tree_.node(i).q;
    k.out_cost =
        track_terms_ ? cost_->edgeCostFromTerm(q_new, term_new, q) : cost_->edgeCost(q_new, q);
    k.out_costed = true;
  }
  return k.out_cost;
}

int RrtStar::motionValid(Memo& memo, int i, const VecX& q_new, bool toward_new) const {
  Known& k = known(memo, i);
  int& v = toward_new ? k.in_valid : k.out_valid;
  if (v < 0) {
    const VecX& q = tree_.node(i).q;
    v = (toward_new ? checker_->isMotionValid(q, q_new) : checker_->isMotionValid(q_new, q)) ? 1
                                                                                             : 0;
  }
  return v;
}

void RrtStar::lookAhead(const VecX& sample, FirstMotion& m) const {
  firstMotion(sample, m, true);
  if (!m.valid) return;
  m.radius = neighborhoodRadius(tree_.size() + 1);
  nn_->withinRadiusSquared(m.q_new, m.radius, m.nbrs);
  if (track_terms_) m.term = cost_->endpointTerm(m.q_new);
  // Without `apply`, connect reads the tree and fills m.memo only.
  const_cast<RrtStar*>(this)->connect(m, m.memo, false);
}

void RrtStar::neighbours(const FirstMotion& m,
                         std::vector<std::pair<std::size_t, double>>& out) const {
  const double r = neighborhoodRadius(tree_.size() + 1);
  if (!(m.radius > 0.0 && r <= m.radius && g_new_nodes_only.load(std::memory_order_relaxed))) {
    nn_->withinRadius(m.q_new, r, out);
    return;
  }
  // Looked ahead within a radius at least as large: those still within r, and the nodes added
  // since that are.
  out.clear();
  const double r2 = r * r;
  for (const auto& e : m.nbrs) {
    if (e.second < r2) out.push_back(e);
  }
  for (std::size_t i = m.tree_size; i < nn_->size(); ++i) {
    const double d2 = nn_->squaredDistance(m.q_new, i);
    if (d2 < r2) out.emplace_back(i, d2);
  }
  NearestNeighbors::sortByDistance(out);
}

int RrtStar::extend(const VecX& sample, FirstMotion* ahead) {
  if (FirstMotion* m = stillValid(sample, ahead)) return m->valid ? connect(*m, m->memo, true) : -1;
  firstMotion(sample, own_);
  return own_.valid ? connect(own_, own_.memo, true) : -1;
}

int RrtStar::connect(const FirstMotion& m, Memo& memo, bool apply) {
  const int near = m.near;
  const VecX& q_new = m.q_new;
  thread_local std::vector<std::pair<std::size_t, double>> nbrs;
  thread_local std::vector<Candidate> candidates;
  thread_local std::vector<std::size_t> order;

  // Parent choice: least cost(nbr) + c(nbr → new) over neighbours with a valid motion (ties:
  // lower node index). The nearest node is always a candidate and its motion is known valid.
  // Candidates are costed in the order of their lower bounds cost(nbr) + h(nbr) ≤ total, and
  // only while a bound does not exceed the best total not known to be invalid; motions are
  // checked lazily, best total first.
  neighbours(m, nbrs);
  candidates.clear();
  bool near_seen = false;
  const auto add_candidate = [&](int i, int valid) {
    const double bound = tree_.node(i).cost + nodeTerm(i);
    candidates.push_back({i, 0.0, 0.0, valid, bound, false});
  };
  for (const auto& [idx, dist] : nbrs) {
    const int i = static_cast<int>(idx);
    const bool is_near = i == near;
    near_seen = near_seen || is_near;
    add_candidate(i, is_near ? 1 : -1);
  }
  if (!near_seen) add_candidate(near, 1);
  const auto cost_candidate = [&](Candidate& cand) {
    cand.edge_cost = inCost(memo, cand.node, q_new);
    cand.total = tree_.node(cand.node).cost + cand.edge_cost;
    cand.costed = true;
  };
  order.resize(candidates.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return candidates[a].bound < candidates[b].bound ||
           (candidates[a].bound == candidates[b].bound && candidates[a].node < candidates[b].node);
  });
  std::size_t next = 0;  // candidates order[0, next) are costed
  const Candidate* parent = nullptr;
  while (parent == nullptr) {
    Candidate* best = nullptr;
    for (std::size_t k = 0; k < next; ++k) {
      Candidate& cand = candidates[order[k]];
      if (cand.valid == 0) continue;
      if (best == nullptr || cand.total < best->total ||
          (cand.total == best->total && cand.node < best->node)) {
        best = &cand;
      }
    }
    if (next < order.size() && (best == nullptr || candidates[order[next]].bound <= best->total)) {
      cost_candidate(candidates[order[next++]]);
      continue;
    }
    assert(best != nullptr);  // the nearest node is valid
    // Every candidate not yet costed has total ≥ bound > best->total.
    if (best->valid < 0) best->valid = motionValid(memo, best->node, q_new, true);
    if (best->valid == 1) parent = best;
  }
  const int parent_node = parent->node;
  // Looking ahead, the new node is not added: its cost and term are what adding it would give.
  const double cost_new = tree_.node(parent_node).cost + parent->edge_cost;
  const double term_new = !track_terms_        ? 0.0
                          : std::isnan(m.term) ? cost_->endpointTerm(q_new)
                                               : m.term;
  const int n = apply ? addNode(q_new, parent_node, parent->edge_cost, term_new) : -1;

  // Rewiring: a neighbour moves under the new node if cost(new) + c(new → nbr) is lower.
  const bool symmetric = cost_->symmetric();
  const bool has_term = cost_->hasEndpointTerm();
  for (Candidate& cand : candidates) {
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
    } else {
      c = outCost(memo, cand.node, q_new, term_new);
    }
    const double through_new = cost_new + c;
    if (!(through_new < nbr.cost - 1e-12 * std::max(1.0, std::abs(nbr.cost)))) continue;
    if (cand.valid < 0) cand.valid = motionValid(memo, cand.node, q_new, false);
    if (cand.valid != 1) continue;
    // The tree stores the edge cost as evaluated directly (not the rounding of the identity),
    // so cumulative costs equal the path cost recomputed edge by edge.
    if (cand.costed && !symmetric && has_term) c = outCost(memo, cand.node, q_new, term_new);
    if (apply) tree_.reparent(cand.node, n, c);
  }
  return n;
}

}  // namespace tauex::planning
