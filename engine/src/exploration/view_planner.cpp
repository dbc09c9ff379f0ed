#include "tauex/exploration/view_planner.hpp"

#include <algorithm>
#include <atomic>
#include <cassert>
#include <chrono>
#include <cmath>
#include <ctime>
#include <thread>

#include "tauex/core/error.hpp"
#include "tauex/cost/factory.hpp"
#include "tauex/exploration/map_validity_checker.hpp"
#include "tauex/planning/rrt.hpp"
#include "tauex/robot/collision_geometry.hpp"
#include "tauex/robot/kinematics.hpp"

namespace tauex::exploration {
namespace {

// Which of Table 5.1's components a variant keeps.
struct Variant {
  std::string planner;  // "rrt_star" or "rrt"
  std::string cost;     // "ista" or "ed"
  bool utility;         // U = v^α c^(α−1), else v alone
};

Variant variantOf(const std::string& algorithm) {
  if (algorithm == "exp_tau_rrt_star") return {"rrt_star", "ista", true};
  if (algorithm == "exp_tau_rrt") return {"rrt", "ista", true};
  if (algorithm == "exp_d_rrt_star") return {"rrt_star", "ed", true};
  if (algorithm == "exp_tau_rrt_star_v") return {"rrt_star", "ista", false};
  throw Error(ErrorCode::kUnknownAlgorithm, "algorithm",
              "'" + algorithm + "' is not a variant of Algorithm 5");
}

sensor::GainOptions gainOptions(const robot::RobotModel& robot, const ParamSet& params) {
  const auto& spec = robot.sensor();
  const int stride = static_cast<int>(params.getInt("gain_stride"));
  sensor::GainOptions o;
  o.pattern_rows = std::max(1, spec.rows / stride);
  o.pattern_cols = std::max(1, spec.cols / stride);
  return o;
}

std::shared_ptr<const cost::EdgeCost> makeEdgeCost(
    const std::shared_ptr<const robot::RobotModel>& robot, const std::string& name,
    const ParamSet& params) {
  ParamSet cp(cost::costParams(name));
  for (const auto& spec : cp.specs()) {
    if (spec.name != "epsilon" && params.has(spec.name)) {
      cp.setNumber(spec.name, params.getDouble(spec.name));
    }
  }
  return cost::makeCost(name, robot, cp);
}

const robot::RobotModel& checked(const std::shared_ptr<const robot::RobotModel>& robot) {
  TAUEX_CHECK(robot != nullptr, ErrorCode::kInvalidArgument, "robot", "is null");
  return *robot;
}

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double cpuSecondsSince(std::clock_t c0) {
  return static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
}

}  // namespace

ViewPlanner::ViewPlanner(std::shared_ptr<const robot::RobotModel> robot, const Pose& X_WB,
                         const std::string& algorithm, const ParamSet& params, int threads)
    : robot_(std::move(robot)),
      X_WB_(X_WB),
      predictor_(robot_, X_WB, gainOptions(checked(robot_), params)) {
  const Variant v = variantOf(algorithm);
  planner_ = v.planner;
  utility_ = v.utility;
  alpha_ = utility_ ? params.getDouble("alpha") : 1.0;
  epsilon_ = params.getDouble("epsilon");
  min_gain_ = params.getDouble("min_gain");
  settings_.step = params.getDouble("step");
  settings_.iterations = params.getInt("K");
  settings_.rewire_factor = params.getDouble("rewire_factor");
  edge_cost_ = makeEdgeCost(robot_, v.cost, params);
  threads_ = threads > 0 ? threads : static_cast<int>(std::thread::hardware_concurrency());
  threads_ = std::clamp(threads_, 1, 64);
}

std::vector<double> ViewPlanner::predictGains(const map::DenseGrid& grid,
                                              const planning::SearchTree& tree) const {
  const std::size_t n = tree.size();
  std::vector<double> gains(n, 0.0);
  // Blocks of nodes handed out in turn; which thread scores a node changes nothing, since its
  // gain depends only on the node and the grid.
  constexpr std::size_t kBlock = 32;
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    std::vector<robot::WorldCapsule> capsules;
    for (std::size_t b = next.fetch_add(kBlock); b < n; b = next.fetch_add(kBlock)) {
      for (std::size_t i = b; i < std::min(n, b + kBlock); ++i) {
        const VecX& qi = tree.node(static_cast<int>(i)).q;
        robot::worldCapsules(*robot_, X_WB_, qi, capsules);
        gains[i] = predictor_.predict(grid, X_WB_ * robot::sensorPose(*robot_, qi), capsules);
      }
    }
  };
  const std::size_t threads =
      std::min(static_cast<std::size_t>(threads_), (n + kBlock - 1) / kBlock);
  if (threads <= 1) {
    work();
    return gains;
  }
  std::vector<std::thread> pool;
  for (std::size_t k = 1; k < threads; ++k) pool.emplace_back(work);
  work();
  for (auto& th : pool) th.join();
  return gains;
}

ViewChoice ViewPlanner::choose(const map::DenseGrid& grid, const VecX& q, Rng& rng,
                               const CancelToken* cancel) const {
  using Clock = std::chrono::steady_clock;
  ViewChoice out;
  auto t0 = Clock::now();
  auto checker = std::make_shared<MapValidityChecker>(robot_, X_WB_, grid);
  const bool start_valid = checker->isValid(q);
  out.timings.checker_s = secondsSince(t0);
  if (!start_valid) {
    out.status = ViewStatus::kInvalidStart;
    return out;
  }

  t0 = Clock::now();
  std::clock_t c0 = std::clock();
  auto planner = planning::makePlanner(planner_, checker, edge_cost_, robot_->lowerLimits(),
                                       robot_->upperLimits(), settings_);
  auto* tree_planner = dynamic_cast<planning::TreePlanner*>(planner.get());
  assert(tree_planner != nullptr);  // rrt and rrt_star grow trees
  const planning::GrowStatus grown = tree_planner->grow(q, rng, cancel);
  out.timings.tree_s = secondsSince(t0);
  out.timings.tree_cpu_s = cpuSecondsSince(c0);
  if (grown == planning::GrowStatus::kCanceled) {
    out.status = ViewStatus::kCanceled;
    return out;
  }
  const planning::SearchTree& tree = tree_planner->tree();
  out.tree_size = static_cast<int>(tree.size());

  t0 = Clock::now();
  c0 = std::clock();
  const std::vector<double> gains = predictGains(grid, tree);
  out.timings.gain_s = secondsSince(t0);
  out.timings.gain_cpu_s = cpuSecondsSince(c0);

  t0 = Clock::now();
  const double root_cost = tree.node(0).cost;
  double best_utility = 0.0;
  for (std::size_t i = 1; i < tree.size(); ++i) {
    const double v = gains[i];
    if (v <= min_gain_) continue;
    const double c = epsilon_ + tree.node(static_cast<int>(i)).cost - root_cost;
    const double u = utility_ ? std::pow(v, alpha_) * std::pow(c, alpha_ - 1.0) : v;
    if (u > best_utility) {
      best_utility = u;
      out.best = static_cast<int>(i);
    }
  }
  if (out.best >= 0) {
    out.status = ViewStatus::kChosen;
    out.path = tree.pathTo(out.best);
    out.predicted_gain = gains[static_cast<std::size_t>(out.best)];
    out.predicted_cost = epsilon_ + tree.node(out.best).cost - root_cost;
    out.utility = best_utility;
  }
  out.timings.utility_s = secondsSince(t0);
  return out;
}

}  // namespace tauex::exploration
