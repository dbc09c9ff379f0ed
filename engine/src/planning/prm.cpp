#include "tauex/planning/prm.hpp"

#include <limits>
#include <queue>

#include "tauex/planning/nearest_neighbors.hpp"

namespace tauex::planning {

namespace {

// Union–find over milestones, to know when start and goal are connected.
class Components {
 public:
  int add() {
    parent_.push_back(static_cast<int>(parent_.size()));
    return parent_.back();
  }
  int find(int i) {
    while (parent_[static_cast<std::size_t>(i)] != i) {
      auto& p = parent_[static_cast<std::size_t>(i)];
      p = parent_[static_cast<std::size_t>(p)];
      i = p;
    }
    return i;
  }
  void unite(int a, int b) { parent_[static_cast<std::size_t>(find(a))] = find(b); }

 private:
  std::vector<int> parent_;
};

}  // namespace

void Prm::doSolve(const VecX& start, const VecX& goal, Rng& rng, const CancelToken* cancel,
                  PlanResult& result) {
  milestones_.clear();
  out_.clear();
  NearestNeighbors nn(dimension());
  Components components;
  std::vector<std::pair<std::size_t, double>> nbrs;
  const double r_goal = settings_.goal_radius;
  std::vector<int> goal_nodes;

  const auto addMilestone = [&](const VecX& q) {
    nn.nearestK(q, static_cast<std::size_t>(settings_.neighbors), nbrs);
    const int i = static_cast<int>(milestones_.size());
    milestones_.push_back(q);
    out_.emplace_back();
    components.add();
    nn.add(q);
    if ((q - goal).norm() <= r_goal) goal_nodes.push_back(i);
    for (const auto& [idx, dist] : nbrs) {
      const int j = static_cast<int>(idx);
      const VecX& qj = milestones_[idx];
      if (!checker_->isMotionValid(qj, q)) continue;
      out_[idx].push_back({i, cost_->edgeCost(qj, q)});
      out_[static_cast<std::size_t>(i)].push_back({j, cost_->edgeCost(q, qj)});
      components.unite(i, j);
    }
  };
  const auto connected = [&] {
    for (int g : goal_nodes) {
      if (components.find(g) == components.find(0)) return true;
    }
    return false;
  };

  addMilestone(start);
  addMilestone(goal);
  long long it = 0;
  while (!shouldStop(it, cancel) && !(settings_.stop_at_first && connected())) {
    const VecX q = sampleUniform(rng);
    ++it;
    if (checker_->isValid(q)) addMilestone(q);
    reportProgress(it, std::numeric_limits<double>::infinity());
  }
  result.iterations = it;
  result.tree_size = milestones_.size();

  // Dijkstra over the directed roadmap from the start.
  const std::size_t n = milestones_.size();
  std::vector<double> dist(n, std::numeric_limits<double>::infinity());
  std::vector<int> prev(n, -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  dist[0] = cost_->initialCost();
  open.push({dist[0], 0});
  while (!open.empty()) {
    const auto [d, u] = open.top();
    open.pop();
    if (d > dist[static_cast<std::size_t>(u)]) continue;
    for (const Edge& e : out_[static_cast<std::size_t>(u)]) {
      const double nd = d + e.cost;
      if (nd < dist[static_cast<std::size_t>(e.to)]) {
        dist[static_cast<std::size_t>(e.to)] = nd;
        prev[static_cast<std::size_t>(e.to)] = u;
        open.push({nd, e.to});
      }
    }
  }
  int best = -1;
  for (int g : goal_nodes) {
    if (dist[static_cast<std::size_t>(g)] < std::numeric_limits<double>::infinity() &&
        (best < 0 || dist[static_cast<std::size_t>(g)] < dist[static_cast<std::size_t>(best)])) {
      best = g;
    }
  }
  if (best < 0) {
    result.status =
        cancel != nullptr && cancel->canceled() ? PlanStatus::kCanceled : PlanStatus::kNoPath;
    return;
  }
  result.status = PlanStatus::kSolved;
  result.cost = dist[static_cast<std::size_t>(best)];
  for (int v = best; v >= 0; v = prev[static_cast<std::size_t>(v)]) {
    result.path.insert(result.path.begin(), milestones_[static_cast<std::size_t>(v)]);
  }
  reportProgress(it, result.cost);
}

}  // namespace tauex::planning
