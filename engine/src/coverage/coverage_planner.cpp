#include "tauex/coverage/coverage_planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <sstream>
#include <utility>

#include "tauex/core/error.hpp"
#include "tauex/cost/factory.hpp"
#include "tauex/planning/rrt.hpp"

namespace tauex::coverage {
namespace {

double nowS() {
  using Clock = std::chrono::steady_clock;
  return std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
}

void checkProblem(const CoverageProblem& p, const CoverageSettings& s) {
  TAUEX_CHECK(p.checker != nullptr, ErrorCode::kInvalidArgument, "checker", "is null");
  TAUEX_CHECK(p.cost != nullptr, ErrorCode::kInvalidArgument, "cost", "is null");
  TAUEX_CHECK(p.coverage != nullptr, ErrorCode::kInvalidArgument, "coverage", "is null");
  TAUEX_CHECK(p.goal != nullptr, ErrorCode::kInvalidArgument, "goal", "is null");
  TAUEX_CHECK(p.q_init.size() == p.lower.size(), ErrorCode::kInvalidArgument, "q_init",
              "has the wrong size");
  TAUEX_CHECK(s.K >= 1, ErrorCode::kInvalidParameter, "K", "must be >= 1");
  TAUEX_CHECK(s.K_prime >= 1, ErrorCode::kInvalidParameter, "K_prime", "must be >= 1");
  TAUEX_CHECK(s.step > 0, ErrorCode::kInvalidParameter, "step", "must be > 0");
  TAUEX_CHECK(s.goal_radius >= 0, ErrorCode::kInvalidParameter, "goal_radius", "must be >= 0");
  TAUEX_CHECK(s.coverage_target > 0 && s.coverage_target <= 1, ErrorCode::kInvalidParameter,
              "coverage_target", "must be in (0, 1]");
}

// The RRT of Algorithms 1 and 2 and F of its nodes (restricted to the coverable cells).
struct CoveredTree {
  planning::SearchTree tree;
  std::vector<std::vector<ElementId>> f;  // per node
  std::vector<ElementId> tree_union;
  bool ok = false;  // false: the CoverageResult's message says why
};

// Grows the tree and covers with it, started at t0 [s]; when that fails (ct.ok false), r says
// why and how long it took.
CoveredTree growAndCover(const CoverageProblem& p, const CoverageSettings& s, Rng& rng,
                         const CancelToken* cancel, double t0, CoverageResult& r) {
  checkProblem(p, s);
  CoveredTree ct;
  const auto fail = [&](std::string message) {
    r.message = std::move(message);
    r.time_s = nowS() - t0;
    return std::move(ct);
  };
  planning::PlannerSettings ps;
  ps.step = s.step;
  ps.iterations = s.K;
  planning::Rrt rrt(p.checker, p.cost, p.lower, p.upper, ps);
  const planning::GrowStatus st = rrt.grow(p.q_init, rng, cancel);
  r.goal_cells = p.goal->size();
  r.coverable_cells = p.coverable.size();
  if (st == planning::GrowStatus::kInvalidRoot) return fail("q_init is not valid in the scene");
  if (st == planning::GrowStatus::kCanceled) return fail("canceled");
  ct.tree = rrt.tree();
  r.tree_size = ct.tree.size();
  std::vector<char> coverable(p.goal->size(), 0);
  for (ElementId id : p.coverable) coverable[id] = 1;
  std::vector<char> seen(p.goal->size(), 0);
  ct.f.resize(ct.tree.size());
  for (std::size_t i = 0; i < ct.tree.size(); ++i) {
    for (ElementId id : p.coverage->covered(ct.tree.node(static_cast<int>(i)).q)) {
      if (!coverable[id]) continue;
      ct.f[i].push_back(id);
      if (!seen[id]) {
        seen[id] = 1;
        ct.tree_union.push_back(id);
      }
    }
  }
  std::sort(ct.tree_union.begin(), ct.tree_union.end());
  r.tree_covered_cells = ct.tree_union.size();
  if (p.coverable.empty()) {
    return fail("no coverable goal cell: all " + std::to_string(r.goal_cells) +
                " cells lie inside obstacles");
  }
  const double frac = static_cast<double>(ct.tree_union.size()) / p.coverable.size();
  if (!s.target_of_tree && frac + 1e-12 < s.coverage_target) {
    std::ostringstream m;
    m << p.coverable.size() - ct.tree_union.size() << " of " << p.coverable.size()
      << " coverable goal cells stayed uncovered by the " << ct.tree.size()
      << "-node tree (covered fraction " << frac << " < coverage_target " << s.coverage_target
      << ")";
    return fail(m.str());
  }
  ct.ok = true;
  return ct;
}

void fillFractions(CoverageResult& r) {
  r.covered_fraction =
      r.goal_cells ? static_cast<double>(r.covered_cells) / static_cast<double>(r.goal_cells) : 0;
  r.covered_fraction_coverable = r.coverable_cells ? static_cast<double>(r.covered_cells) /
                                                         static_cast<double>(r.coverable_cells)
                                                   : 0;
}

double edgeSum(const cost::EdgeCost& c, const std::vector<VecX>& path) {
  double sum = 0;
  for (std::size_t k = 1; k < path.size(); ++k) sum += c.edgeCost(path[k - 1], path[k]);
  return sum;
}

// The RRT path from node a up to the common ancestor and down to node b.
std::vector<VecX> treePath(const planning::SearchTree& t, int a, int b) {
  const std::vector<int> pa = t.nodePathTo(a);
  const std::vector<int> pb = t.nodePathTo(b);
  std::size_t l = 0;
  while (l < pa.size() && l < pb.size() && pa[l] == pb[l]) ++l;
  std::vector<VecX> path;
  for (std::size_t k = pa.size(); k-- > l - 1;) path.push_back(t.node(pa[k]).q);
  for (std::size_t k = l; k < pb.size(); ++k) path.push_back(t.node(pb[k]).q);
  return path;
}

}  // namespace

CoverageResult coverRrt(const CoverageProblem& p, const CoverageSettings& s, Rng& rng,
                        const CancelToken* cancel) {
  const double t0 = nowS();
  CoverageResult r;
  CoveredTree ct = growAndCover(p, s, rng, cancel, t0, r);
  if (!ct.ok) return r;
  // Preorder traversal, each edge walked down and back up (explicit stack: trees are deep).
  std::vector<int> walk;
  std::size_t last_new = 0;
  std::vector<std::pair<int, std::size_t>> stack = {{0, 0}};
  walk.push_back(0);
  while (!stack.empty()) {
    auto& [node, next] = stack.back();
    const auto& children = ct.tree.node(node).children;
    if (next < children.size()) {
      const int c = children[next++];
      walk.push_back(c);
      last_new = walk.size() - 1;
      stack.push_back({c, 0});
    } else {
      stack.pop_back();
      if (!stack.empty()) walk.push_back(stack.back().first);
    }
  }
  walk.resize(last_new + 1);
  for (int n : walk) r.path.push_back(ct.tree.node(n).q);
  r.set_size = ct.tree.size();
  r.chosen_nodes.resize(ct.tree.size());
  std::iota(r.chosen_nodes.begin(), r.chosen_nodes.end(), 0);
  r.covered_cells = ct.tree_union.size();
  fillFractions(r);
  r.path_cost = cost::pathCost(*p.cost, r.path);
  r.success = true;
  r.time_s = nowS() - t0;
  return r;
}

CoverageResult coverOptimal(const CoverageProblem& p, const CoverageSettings& s, Rng& rng,
                            const CancelToken* cancel) {
  const double t0 = nowS();
  CoverageResult r;
  CoveredTree ct = growAndCover(p, s, rng, cancel, t0, r);
  if (!ct.ok) return r;
  // Algorithm 3: greedy set cover from A = {q_init} over the other tree nodes.
  std::vector<std::vector<ElementId>> candidates(ct.f.begin() + 1, ct.f.end());
  const SetCoverResult cover = greedySetCover(p.goal->size(), candidates, ct.f[0]);
  std::vector<char> seen(p.goal->size(), 0);
  std::size_t covered = 0;
  for (ElementId id : ct.f[0]) covered += seen[id] ? 0 : (seen[id] = 1);
  const std::size_t of = s.target_of_tree ? ct.tree_union.size() : p.coverable.size();
  const auto need =
      static_cast<std::size_t>(std::ceil(s.coverage_target * static_cast<double>(of) - 1e-9));
  std::vector<int> a = {0};
  for (std::size_t k = 0; k < cover.chosen.size() && covered < need; ++k) {
    a.push_back(static_cast<int>(cover.chosen[k]) + 1);
    covered += cover.gains[k];
  }
  r.covered_cells = covered;
  fillFractions(r);
  r.set_size = a.size();

  // Algorithm 4: γ_ij and w_ij from an RRT* rooted at each q_i.
  const std::size_t n = a.size();
  MatX w = MatX::Zero(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  std::vector<std::vector<std::vector<VecX>>> gamma(n, std::vector<std::vector<VecX>>(n));
  std::vector<std::vector<char>> from_rrt(n, std::vector<char>(n, 0));
  planning::PlannerSettings ps;
  ps.step = s.step;
  ps.iterations = s.K_prime;
  ps.rewire_factor = s.rewire_factor;
  for (std::size_t i = 0; i < n && n > 1; ++i) {
    const VecX& qi = ct.tree.node(a[i]).q;
    planning::RrtStar star(p.checker, p.cost, p.lower, p.upper, ps);
    const planning::GrowStatus st = star.grow(qi, rng, cancel);
    if (st == planning::GrowStatus::kCanceled) {
      r.message = "canceled";
      r.time_s = nowS() - t0;
      return r;
    }
    const planning::SearchTree& t = star.tree();
    const double root_cost = t.node(0).cost;
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      const VecX& qj = ct.tree.node(a[j]).q;
      // Candidates within goal_radius of q_j, cheapest first; motions checked lazily.
      std::vector<std::pair<double, int>> cand;
      for (std::size_t k = 0; k < t.size(); ++k) {
        const VecX& q = t.node(static_cast<int>(k)).q;
        const double d = (q - qj).norm();
        if (d > s.goal_radius) continue;
        const double extra = d > 0 ? p.cost->edgeCost(q, qj) : 0.0;
        cand.push_back({t.node(static_cast<int>(k)).cost - root_cost + extra, static_cast<int>(k)});
      }
      std::sort(cand.begin(), cand.end());
      std::vector<VecX> best;
      double best_cost = std::numeric_limits<double>::infinity();
      for (const auto& [c, k] : cand) {
        const VecX& q = t.node(k).q;
        if ((q - qj).norm() > 0 && !p.checker->isMotionValid(q, qj)) continue;
        best = t.pathTo(k);
        if ((q - qj).norm() > 0) best.push_back(qj);
        best_cost = c;
        break;
      }
      if (best.empty()) ++r.rrt_star_failures;
      std::vector<VecX> fallback = treePath(ct.tree, a[i], a[j]);
      const double fallback_cost = edgeSum(*p.cost, fallback);
      if (fallback_cost < best_cost) {
        best = std::move(fallback);
        best_cost = fallback_cost;
        from_rrt[i][j] = 1;
      }
      gamma[i][j] = std::move(best);
      w(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = best_cost;
    }
  }
  // A symmetric cost: both directions take the cheaper of the two paths, reversed for one.
  const auto mirror = [&](std::size_t from, std::size_t to) {
    gamma[to][from].assign(gamma[from][to].rbegin(), gamma[from][to].rend());
    w(static_cast<Eigen::Index>(to), static_cast<Eigen::Index>(from)) =
        w(static_cast<Eigen::Index>(from), static_cast<Eigen::Index>(to));
    from_rrt[to][from] = from_rrt[from][to];
  };
  for (std::size_t i = 0; i < n && p.cost->symmetric(); ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const bool forward = w(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) <=
                           w(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(i));
      mirror(forward ? i : j, forward ? j : i);
    }
  }
  TspOptions opt;
  opt.kind = TourKind::kOpen;
  const Tour tour = solveTsp(w, opt);
  r.tsp_method = tour.method;
  r.tsp_cost = tour.cost;
  r.path.push_back(p.q_init);
  for (std::size_t k = 0; k < tour.order.size(); ++k) {
    r.chosen_nodes.push_back(a[tour.order[k]]);
    if (k == 0) continue;
    const std::size_t i = tour.order[k - 1], j = tour.order[k];
    r.fallback_paths += from_rrt[i][j];
    const auto& g = gamma[i][j];
    r.path.insert(r.path.end(), g.begin() + 1, g.end());
  }
  r.path_cost = cost::pathCost(*p.cost, r.path);
  r.success = true;
  r.time_s = nowS() - t0;
  return r;
}

}  // namespace tauex::coverage
