#include "tauex/exploration/explorer.hpp"

#include <algorithm>
#include <cmath>
#include <thread>

#include "exploration/execution.hpp"
#include "tauex/core/error.hpp"
#include "tauex/core/random.hpp"
#include "tauex/cost/energy.hpp"
#include "tauex/cost/factory.hpp"
#include "tauex/exploration/map_validity_checker.hpp"
#include "tauex/planning/rrt.hpp"
#include "tauex/robot/collision_geometry.hpp"
#include "tauex/robot/kinematics.hpp"
#include "tauex/sensor/gain_predictor.hpp"
#include "tauex/sensor/range_sensor.hpp"
#include "tauex/sensor/scene_ray_caster.hpp"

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
  // The baselines (rf, mer, set) run on the same session; they plan with RRT under ED.
  if (baselineRun(algorithm) != nullptr) return {"rrt", "ed", false};
  throw Error(ErrorCode::kUnknownAlgorithm, "algorithm",
              "'" + algorithm + "' is not a variant of Algorithm 5");
}

}  // namespace

struct Explorer::Impl : RunSession {
  Variant variant;
  std::shared_ptr<const cost::EdgeCost> edge_cost;

  explicit Impl(ExplorationSetup s)
      : RunSession(std::move(s)),
        variant(variantOf(setup.request.algorithm)),
        edge_cost(makeEdgeCost(setup, variant)) {}

  static std::shared_ptr<const cost::EdgeCost> makeEdgeCost(const ExplorationSetup& s,
                                                            const Variant& v) {
    ParamSet cp(cost::costParams(v.cost));
    for (const auto& spec : cp.specs()) {
      if (spec.name != "epsilon" && s.request.params.has(spec.name)) {
        cp.setNumber(spec.name, s.request.params.getDouble(spec.name));
      }
    }
    return cost::makeCost(v.cost, s.robot, cp);
  }

  // Predicted gain of every tree node, on `threads` threads (deterministic: each node's value
  // depends only on the node).
  std::vector<double> predictGains(const planning::SearchTree& tree) const {
    std::vector<double> gains(tree.size(), 0.0);
    int threads =
        setup.threads > 0 ? setup.threads : static_cast<int>(std::thread::hardware_concurrency());
    threads = std::clamp(threads, 1, 64);
    const auto& grid = map.grid();
    auto work = [&](std::size_t begin, std::size_t end) {
      std::vector<robot::WorldCapsule> capsules;
      for (std::size_t i = begin; i < end; ++i) {
        const VecX& qi = tree.node(static_cast<int>(i)).q;
        robot::worldCapsules(*setup.robot, setup.scene->X_WB, qi, capsules);
        gains[i] = predictor.predict(grid, sensor.sensorPose(qi), capsules);
      }
    };
    const std::size_t n = tree.size();
    if (threads == 1 || n < 64) {
      work(0, n);
      return gains;
    }
    std::vector<std::thread> pool;
    const std::size_t chunk =
        (n + static_cast<std::size_t>(threads) - 1) / static_cast<std::size_t>(threads);
    for (std::size_t b = 0; b < n; b += chunk) pool.emplace_back(work, b, std::min(n, b + chunk));
    for (auto& th : pool) th.join();
    return gains;
  }

  Finished run() {
    const auto& model = *setup.robot;
    sense(0.0);
    const double alpha = variant.utility ? p().getDouble("alpha") : 1.0;
    const double epsilon = p().getDouble("epsilon");
    const double min_gain = p().getDouble("min_gain");
    planning::PlannerSettings settings;
    settings.step = p().getDouble("step");
    settings.iterations = p().getInt("K");
    settings.rewire_factor = p().getDouble("rewire_factor");
    const long long max_iterations = p().getInt("max_iterations");

    for (step = 1; step <= max_iterations; ++step) {
      if (cancel != nullptr && cancel->canceled()) return finish("canceled");
      auto checker =
          std::make_shared<MapValidityChecker>(setup.robot, setup.scene->X_WB, map.grid());
      if (!checker->isValid(q)) {
        return finish(step == 1 ? "no_valid_start" : "failed",
                      "the current configuration is in collision with the map");
      }
      auto planner = planning::makePlanner(variant.planner, checker, edge_cost, model.lowerLimits(),
                                           model.upperLimits(), settings);
      auto* tree_planner = dynamic_cast<planning::TreePlanner*>(planner.get());
      TAUEX_CHECK(tree_planner != nullptr, ErrorCode::kInvalidScenario, "algorithm",
                  "planner '" + variant.planner + "' does not grow a tree");
      if (tree_planner->grow(q, rng, cancel) == planning::GrowStatus::kCanceled) {
        return finish("canceled");
      }
      const planning::SearchTree& tree = tree_planner->tree();
      const std::vector<double> gains = predictGains(tree);
      const double root_cost = tree.node(0).cost;
      int best = -1;
      double best_utility = 0.0;
      for (std::size_t i = 1; i < tree.size(); ++i) {
        const double v = gains[i];
        if (v <= min_gain) continue;
        const double c = epsilon + tree.node(static_cast<int>(i)).cost - root_cost;
        const double u = variant.utility ? std::pow(v, alpha) * std::pow(c, alpha - 1.0) : v;
        if (u > best_utility) {
          best_utility = u;
          best = static_cast<int>(i);
        }
      }
      if (best < 0) return finish("no_informative_configuration");
      PlanChosen plan;
      plan.step = step;
      plan.path = tree.pathTo(best);
      plan.predicted_gain = gains[static_cast<std::size_t>(best)];
      plan.predicted_cost = epsilon + tree.node(best).cost - root_cost;
      plan.utility = best_utility;
      plan.tree_size = static_cast<int>(tree.size());
      emit(plan);
      const std::string stop = executeAndSense(plan.path, plan.predicted_gain);
      ++completed_steps;
      if (!stop.empty()) return finish(stop);
    }
    return finish("max_iterations");
  }
};

Explorer::Explorer(ExplorationSetup setup) {
  TAUEX_CHECK(setup.robot != nullptr && setup.scene != nullptr, ErrorCode::kInvalidArgument,
              "setup", "robot and scene are required");
  TAUEX_CHECK(setup.request.kind == "exploration", ErrorCode::kInvalidScenario, "kind",
              "an Explorer runs exploration requests");
  TAUEX_CHECK(setup.scene->robot == setup.robot->id(), ErrorCode::kInvalidScenario, "robot",
              "scene '" + setup.scene->id + "' is made for robot '" + setup.scene->robot + "'");
  impl_ = std::make_unique<Impl>(std::move(setup));
}

Explorer::~Explorer() = default;

Finished Explorer::run(EventSink& sink, const CancelToken* cancel) {
  impl_->sink = &sink;
  impl_->cancel = cancel;
  if (const BaselineRun baseline = baselineRun(impl_->setup.request.algorithm)) {
    return baseline(*impl_);
  }
  return impl_->run();
}

const map::OccupancyMap& Explorer::map() const {
  return impl_->map;
}

}  // namespace tauex::exploration
