#include "exploration/execution.hpp"

#include <algorithm>
#include <numeric>

#include "tauex/cost/factory.hpp"
#include "tauex/planning/rrt.hpp"

namespace tauex::exploration {

namespace baseline {

std::vector<std::size_t> byDecreasing(const std::vector<double>& score) {
  std::vector<std::size_t> order(score.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return score[a] > score[b];
  });
  return order;
}

std::vector<VecX> connect(session::RunSession& s,
                          const std::shared_ptr<const session::MapValidityChecker>& checker,
                          const VecX& from, const VecX& to) {
  if (checker->isMotionValid(from, to)) return {from, to};
  planning::PlannerSettings settings;
  settings.step = s.p().getDouble("step");
  settings.iterations = s.p().getInt("plan_iterations");
  const auto& model = s.robot();
  auto planner = planning::makePlanner("rrt", checker, cost::makeCost("ed", s.setup().robot),
                                       model.lowerLimits(), model.upperLimits(), settings);
  const planning::PlanResult r = planner->solve(from, to, s.rng(), s.cancel());
  if (!r.found()) return {};
  std::vector<VecX> path = r.path;
  if ((path.back() - to).norm() > 1e-12) {
    if (!checker->isMotionValid(path.back(), to)) return {};
    path.push_back(to);
  }
  return path;
}

std::vector<VecX> sampleValid(session::RunSession& s, const session::MapValidityChecker& checker,
                              std::size_t n, std::size_t attempts) {
  std::vector<VecX> out;
  for (std::size_t a = 0; a < attempts && out.size() < n; ++a) {
    VecX x = s.rng().uniform(s.robot().lowerLimits(), s.robot().upperLimits());
    if (checker.isValid(x)) out.push_back(std::move(x));
  }
  return out;
}

std::vector<VecX> pathTo(const std::vector<VecX>& q, const std::vector<int>& parent, int i) {
  std::vector<VecX> path;
  for (int k = i; k >= 0; k = parent[static_cast<std::size_t>(k)]) {
    path.push_back(q[static_cast<std::size_t>(k)]);
  }
  std::reverse(path.begin(), path.end());
  return path;
}

bool pathValid(const session::MapValidityChecker& checker, const std::vector<VecX>& path) {
  for (std::size_t k = 1; k < path.size(); ++k) {
    if (!checker.isMotionValid(path[k - 1], path[k])) return false;
  }
  return true;
}

std::optional<Finished> move(session::RunSession& s, const std::vector<VecX>& path,
                             double predicted_gain, double utility, int tree_size) {
  // Vertices less than 1 mrad apart make the cubic-spline reference accelerate without bound
  // (its timing follows the chord lengths): merge them.
  std::vector<VecX> merged = {path.front()};
  for (std::size_t i = 1; i < path.size(); ++i) {
    const bool last = i + 1 == path.size();
    if ((path[i] - merged.back()).norm() > 1e-3) {
      merged.push_back(path[i]);
    } else if (last && merged.size() > 1) {
      merged.back() = path[i];
    }
  }
  if (merged.size() == 1) merged.push_back(path.back());
  PlanChosen plan;
  plan.path = std::move(merged);
  plan.predicted_gain = predicted_gain;
  plan.predicted_cost = cost::pathCost(cost::EuclideanCost(), path);
  plan.utility = utility;
  plan.tree_size = tree_size;
  if (const std::optional<StopReason> stop = s.execute(std::move(plan))) return s.finish(*stop);
  return std::nullopt;
}

}  // namespace baseline

}  // namespace tauex::exploration
