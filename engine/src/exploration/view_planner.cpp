#include "tauex/exploration/view_planner.hpp"

#include <algorithm>
#include <atomic>
#include <cassert>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <ctime>

#include "tauex/core/error.hpp"
#include "tauex/core/parallel.hpp"
#include "tauex/cost/factory.hpp"
#include "tauex/exploration/algorithms.hpp"
#include "tauex/planning/rrt.hpp"
#include "tauex/robot/arm_pose.hpp"
#include "tauex/sensor/gain_bound.hpp"
#include "tauex/session/map_validity_checker.hpp"

namespace tauex::exploration {
namespace {

// ViewPlanner::setAdaptiveBoundOrder.
std::atomic<bool> g_adaptive_bound_order{true};

// The registry's variant of `algorithm`, which must be one of Algorithm 5's.
const Algorithm5Variant& variantOf(const std::string& algorithm) {
  const ExplorationAlgorithm& entry = explorationAlgorithm(algorithm);
  if (!entry.variant) {
    throw Error(ErrorCode::kUnknownAlgorithm, "algorithm",
                "'" + algorithm + "' is not a variant of Algorithm 5");
  }
  return *entry.variant;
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
      predictor_(robot_, X_WB,
                 sensor::stridedGainOptions(checked(robot_).sensor(),
                                            static_cast<int>(params.getInt("gain_stride")))) {
  const Algorithm5Variant& v = variantOf(algorithm);
  planner_ = v.planner;
  utility_ = v.utility;
  alpha_ = utility_ ? params.getDouble("alpha") : 1.0;
  epsilon_ = params.getDouble("epsilon");
  min_gain_ = params.getDouble("min_gain");
  prune_ = params.has("prune_gain") ? params.getBool("prune_gain") : true;
  settings_.step = params.getDouble("step");
  settings_.iterations = params.getInt("K");
  settings_.rewire_factor = params.getDouble("rewire_factor");
  edge_cost_ = makeEdgeCost(robot_, v.cost, params);
  threads_ = resolveThreads(threads);
}

std::vector<double> ViewPlanner::predictGains(const map::DenseGrid& grid,
                                              const planning::SearchTree& tree) const {
  std::vector<double> gains(tree.size(), 0.0);
  parallelFor(
      tree.size(), threads_,
      [&](std::size_t i) {
        thread_local robot::ArmPose pose;
        robot::poseArm(*robot_, X_WB_, tree.node(static_cast<int>(i)).q, pose);
        gains[i] = predictor_.predict(grid, pose.X_WS, pose.capsules);
      },
      kGainGrain);
  return gains;
}

double ViewPlanner::utilityOf(double v, double c) const {
  return utility_ ? std::pow(v, alpha_) * std::pow(c, alpha_ - 1.0) : v;
}

int ViewPlanner::bestNode(const map::DenseGrid& grid, const planning::SearchTree& tree,
                          std::vector<double>& gains, ViewChoice& out) const {
  const std::size_t n = tree.size();
  const double root_cost = tree.node(0).cost;
  const auto costOf = [&](std::size_t i) {
    return epsilon_ + tree.node(static_cast<int>(i)).cost - root_cost;
  };
  int best = -1;
  double best_u = 0.0;
  // The full search's rule: the largest utility, ties to the lower index.
  const auto consider = [&](std::size_t i) {
    const double v = gains[i];
    if (v <= min_gain_) return;
    const double u = utilityOf(v, costOf(i));
    if (u > best_u || (u == best_u && best >= 0 && static_cast<int>(i) < best)) {
      best_u = u;
      best = static_cast<int>(i);
    }
  };
  gains.assign(n, 0.0);
  if (!prune_) {
    gains = predictGains(grid, tree);
    out.gains_predicted = n > 0 ? static_cast<int>(n) - 1 : 0;
    for (std::size_t i = 1; i < n; ++i) consider(i);
    return best;
  }

  // Bounds hold up to rounding; widen them far beyond it so pruning stays exact.
  const auto widened = [](double v) {
    return v * (1.0 + 1e-9) + 1e-12;
  };
  const double v_max = widened(predictor_.patternBound());
  if (v_max <= min_gain_) return -1;
  std::vector<std::size_t> order;
  std::vector<double> first_bound(n, 0.0);
  order.reserve(n);
  for (std::size_t i = 1; i < n; ++i) {
    first_bound[i] = utilityOf(v_max, costOf(i));
    order.push_back(i);
  }
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return first_bound[a] > first_bound[b];
  });
  const sensor::UnknownBlocks blocks(grid, kBoundBlock);
  // The gain a node of cost c needs to reach utility u and to exceed min_gain, slightly under
  // it: a node whose gain lies below cannot win nor tie.
  const auto neededGain = [&](double u, double c) {
    double v = u;
    if (utility_) v = alpha_ > 0.0 ? std::pow(u * std::pow(c, 1.0 - alpha_), 1.0 / alpha_) : 0.0;
    return std::max(v, min_gain_) * (1.0 - 1e-6);
  };
  enum : std::uint8_t { kPruned, kRuledOutCoarse, kBounded, kPredicted };
  std::vector<std::uint8_t> what(kMaxBatch), coarse_tried(kMaxBatch);
  // Either bound rules a node out exactly, so which goes first is a matter of speed: the coarse
  // one is cheaper but rules out fewer nodes (late in a run hardly any). Once it has ruled out
  // fewer than half the nodes it was tried on, a batch tries it first only on every
  // kCoarseProbe-th node, which keeps the count up to date.
  long coarse_count = 0, coarse_ruled_out = 0;
  std::size_t batch = kFirstBatch;
  for (std::size_t start = 0; start < order.size();
       start += batch, batch = std::min(2 * batch, kMaxBatch)) {
    if (first_bound[order[start]] < best_u) break;  // every later node is bounded lower
    const std::size_t count = std::min(batch, order.size() - start);
    const double u_floor = best_u;
    const bool coarse_first =
        !occlusion_bound_ || !g_adaptive_bound_order.load() || 2 * coarse_ruled_out >= coarse_count;
    parallelFor(
        count, threads_,
        [&](std::size_t k) {
          const std::size_t i = order[start + k];
          what[k] = kPruned;
          if (first_bound[i] < u_floor) return;
          thread_local robot::ArmPose pose;
          robot::poseArm(*robot_, X_WB_, tree.node(static_cast<int>(i)).q, pose);
          what[k] = kBounded;
          // A bound below the needed gain (a bound stopped early is not) rules the node out.
          const double needed = neededGain(u_floor, costOf(i));
          coarse_tried[k] = coarse_first || k % kCoarseProbe == 0;
          if (coarse_tried[k] &&
              widened(predictor_.upperBound(blocks, pose.X_WS, needed)) < needed) {
            what[k] = kRuledOutCoarse;
            return;
          }
          if (occlusion_bound_ &&
              widened(predictor_.occlusionBound(grid, blocks, pose.X_WS, needed)) < needed) {
            return;
          }
          what[k] = kPredicted;
          gains[i] = predictor_.predict(grid, pose.X_WS, pose.capsules);
        },
        2);
    for (std::size_t k = 0; k < count; ++k) {
      out.gains_bounded += what[k] != kPruned ? 1 : 0;
      coarse_count += what[k] != kPruned && coarse_tried[k] ? 1 : 0;
      coarse_ruled_out += what[k] == kRuledOutCoarse ? 1 : 0;
      if (what[k] == kPredicted) {
        ++out.gains_predicted;
        consider(order[start + k]);
      }
    }
  }
  return best;
}

void ViewPlanner::setAdaptiveBoundOrder(bool on) {
  g_adaptive_bound_order.store(on);
}

ViewChoice ViewPlanner::choose(const map::DenseGrid& grid, const VecX& q, Rng& rng,
                               const CancelToken* cancel,
                               std::shared_ptr<const session::MapValidityChecker> checker) const {
  using Clock = std::chrono::steady_clock;
  ViewChoice out;
  auto t0 = Clock::now();
  // Self-filtered at q: the map's view of the arm's own volume is not an obstacle.
  if (checker == nullptr)
    checker = std::make_shared<session::MapValidityChecker>(robot_, X_WB_, grid, q);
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
  tree_planner->setThreads(threads_);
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
  std::vector<double> gains;
  out.best = bestNode(grid, tree, gains, out);
  out.timings.gain_s = secondsSince(t0);
  out.timings.gain_cpu_s = cpuSecondsSince(c0);

  t0 = Clock::now();
  if (out.best >= 0) {
    const double root_cost = tree.node(0).cost;
    out.status = ViewStatus::kChosen;
    out.path = tree.pathTo(out.best);
    out.predicted_gain = gains[static_cast<std::size_t>(out.best)];
    out.predicted_cost = epsilon_ + tree.node(out.best).cost - root_cost;
    out.utility = utilityOf(out.predicted_gain, out.predicted_cost);
  }
  out.timings.utility_s = secondsSince(t0);
  return out;
}

}  // namespace tauex::exploration
