#include "tauex/exploration/explorer.hpp"

#include <algorithm>
#include <cmath>
#include <thread>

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
  throw Error(ErrorCode::kUnknownAlgorithm, "algorithm",
              "'" + algorithm + "' is not a variant of Algorithm 5");
}

}  // namespace

struct Explorer::Impl {
  ExplorationSetup setup;
  Variant variant;
  const ParamSet& p() const { return setup.request.params; }

  map::OccupancyMap map;
  std::shared_ptr<const sensor::SceneRayCaster> world;
  sensor::RangeSensor sensor;
  sensor::GainPredictor predictor;
  std::shared_ptr<const cost::EdgeCost> edge_cost;
  Rng rng;

  EventSink* sink = nullptr;
  const CancelToken* cancel = nullptr;
  int step = 0;             // index of the current iteration (plan-move-sense)
  int completed_steps = 0;  // iterations that chose and executed a path
  double t = 0.0;           // simulated time [s]
  double energy = 0.0;      // true energy so far
  VecX q;                   // current configuration

  explicit Impl(ExplorationSetup s)
      : setup(std::move(s)),
        variant(variantOf(setup.request.algorithm)),
        map(sensor::mapConfigFor(*setup.scene, setup.request.params.getDouble("resolution"))),
        world(std::make_shared<sensor::SceneRayCaster>(*setup.scene)),
        sensor(setup.robot, world, setup.scene->X_WB),
        predictor(setup.robot, setup.scene->X_WB, gainOptions(setup)),
        edge_cost(makeEdgeCost(setup, variant)),
        rng(setup.request.seed) {
    q = Eigen::Map<const VecX>(setup.scene->start.data(),
                               static_cast<Eigen::Index>(setup.scene->start.size()));
  }

  static sensor::GainOptions gainOptions(const ExplorationSetup& s) {
    const auto& spec = s.robot->sensor();
    const int stride = static_cast<int>(s.request.params.getInt("gain_stride"));
    sensor::GainOptions o;
    o.pattern_rows = std::max(1, spec.rows / stride);
    o.pattern_cols = std::max(1, spec.cols / stride);
    return o;
  }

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

  void emit(const Event& e) const { sink->onEvent(e); }

  // Senses at the current configuration, integrates the scan, emits ScanApplied.
  void sense(double predicted_gain) {
    const double explored_before = map.volumes().explored;
    ScanApplied e;
    e.step = step;
    e.t = t;
    e.changes = map.integrateScan(sensor.scan(q));
    e.volumes = map.volumes();
    e.predicted_gain = predicted_gain;
    e.obtained_gain = e.volumes.explored - explored_before;
    e.energy = energy;
    emit(e);
  }

  Finished finish(const std::string& reason, const std::string& message = "") {
    Finished f;
    f.reason = reason;
    f.steps = completed_steps;
    f.t = t;
    f.energy = energy;
    f.volumes = map.volumes();
    f.message = message;
    emit(f);
    return f;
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

  // Executes `path` from the current configuration, sensing at every vertex after the first
  // (and every sense_step of travel); stops at a budget, mid-path. Emits, per stretch of motion
  // up to a sensing point: RobotMoved, EnergySpent, ScanApplied. Returns the stop reason or "".
  std::string executeAndSense(const std::vector<VecX>& path, double predicted_gain) {
    const Budget& budget = setup.request.budget;
    const double t0 = t, e0 = energy;
    struct Sample {
      double t;  // since the start of this path [s]
      VecX q;
      double energy;  // spent on this path so far
    };
    std::vector<Sample> samples;
    std::string stop;
    cost::ExecutionOptions opt;
    opt.speed = p().getDouble("speed");
    opt.record_every = 0;
    opt.on_step = [&](double ts, const VecX& qs, double es) {
      samples.push_back({ts, qs, es});
      if (e0 + es >= budget.energy_max) {
        stop = "energy_budget";
        return false;
      }
      if (t0 + ts >= budget.time_max) {
        stop = "time_budget";
        return false;
      }
      if (cancel != nullptr && cancel->canceled()) {
        stop = "canceled";
        return false;
      }
      return true;
    };
    const cost::ExecutionResult r = cost::executePath(*setup.robot, path, opt);
    // The controller reports each step before it acts; the state the motion ends in (at
    // end_time, where the last vertex is reached) comes with the result.
    if (samples.empty() || r.end_time > samples.back().t) {
      samples.push_back({r.end_time, r.final_q, r.energy});
    }

    // Sensing times along the reference: every sense_step of travel and every vertex.
    const double sense_step = p().getDouble("sense_step");
    std::vector<double> sense_times;
    for (std::size_t k = 1; k < r.vertex_times.size() && k < path.size(); ++k) {
      const double ta = r.vertex_times[k - 1], tb = r.vertex_times[k];
      const double len = (path[k] - path[k - 1]).norm();
      if (sense_step > 0 && len > sense_step) {
        const int n = static_cast<int>(std::ceil(len / sense_step)) - 1;
        for (int i = 1; i <= n; ++i) sense_times.push_back(ta + (tb - ta) * i / (n + 1));
      }
      sense_times.push_back(tb);
    }
    // Stream about 50 joint samples per simulated second.
    const double sample_period = 0.02;
    RobotMoved moved;
    double last_sample_t = -1.0;
    std::size_t next = 0;
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const Sample& s = samples[i];
      const bool last = i + 1 == samples.size();
      q = s.q;
      t = t0 + s.t;
      energy = e0 + s.energy;
      if (s.t - last_sample_t >= sample_period - 1e-12 || last) {
        moved.t.push_back(t);
        moved.q.push_back(q);
        last_sample_t = s.t;
      }
      bool due = false;
      while (next < sense_times.size() && sense_times[next] <= s.t + 1e-9) {
        due = true;
        ++next;
      }
      // An interrupted motion senses where it stopped.
      if (last && !stop.empty()) due = true;
      if (!due) continue;
      if (moved.t.empty() || moved.t.back() != t) {
        moved.t.push_back(t);
        moved.q.push_back(q);
      }
      moved.step = step;
      emit(moved);
      moved = RobotMoved{};
      EnergySpent spent;
      spent.step = step;
      spent.t = t;
      spent.energy = energy;
      emit(spent);
      // The prediction was made for the end of the path.
      const bool at_end = next >= sense_times.size();
      sense(at_end ? predicted_gain : 0.0);
    }
    return stop;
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
  return impl_->run();
}

const map::OccupancyMap& Explorer::map() const {
  return impl_->map;
}

}  // namespace tauex::exploration
