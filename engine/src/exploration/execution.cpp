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

std::shared_ptr<const cost::EdgeCost> edCost(const session::RunSession& s) {
  return cost::makeCost("ed", s.setup().robot, ParamSet(cost::costParams("ed")));
}

std::vector<VecX> connect(session::RunSession& s,
                          const std::shared_ptr<const session::MapValidityChecker>& checker,
                          const VecX& from, const VecX& to) {
  if (checker->isMotionValid(from, to)) return {from, to};
  planning::PlannerSettings settings;
  settings.step = s.p().getDouble("step");
  settings.iterations = s.p().getInt("plan_iterations");
  const auto& model = s.robot();
  auto planner = planning::makePlanner("rrt", checker, edCost(s), model.lowerLimits(),
                                       model.upperLimits(), settings);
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
  const VecX& lo = s.robot().lowerLimits();
  const VecX& hi = s.robot().upperLimits();
  std::vector<VecX> out;
  VecX x(lo.size());
  for (std::size_t a = 0; a < attempts && out.size() < n; ++a) {
    for (Eigen::Index j = 0; j < x.size(); ++j) x[j] = s.rng().uniform(lo[j], hi[j]);
    if (checker.isValid(x)) out.push_back(x);
  }
  return out;
}

double pathLength(const std::vector<VecX>& path) {
  double len = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) len += (path[i] - path[i - 1]).norm();
  return len;
}

std::optional<StopReason> move(session::RunSession& s, const std::vector<VecX>& path,
                               double predicted_gain, double predicted_cost, double utility,
                               int tree_size) {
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
  plan.predicted_cost = predicted_cost;
  plan.utility = utility;
  plan.tree_size = tree_size;
  return s.execute(std::move(plan));
}

}  // namespace baseline

}  // namespace tauex::exploration
