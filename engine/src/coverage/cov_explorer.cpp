#include "tauex/coverage/cov_explorer.hpp"

#include <cmath>

#include "scene_problem.hpp"
#include "tauex/core/error.hpp"
#include "tauex/core/random.hpp"
#include "tauex/cost/energy.hpp"
#include "tauex/coverage/algorithms.hpp"
#include "tauex/exploration/algorithms.hpp"
#include "tauex/sensor/range_sensor.hpp"
#include "tauex/sensor/scene_ray_caster.hpp"

namespace tauex::coverage {

struct CovExplorer::Impl {
  exploration::ExplorationSetup setup;
  const ParamSet& p() const { return setup.request.params; }

  map::OccupancyMap map;
  std::shared_ptr<const sensor::SceneRayCaster> world;
  sensor::RangeSensor sensor;
  CoverageResult result;

  EventSink* sink = nullptr;
  const CancelToken* cancel = nullptr;
  int step = 0;
  int completed_steps = 0;
  double t = 0.0;       // simulated time [s]
  double energy = 0.0;  // true energy so far
  VecX q;               // current configuration

  explicit Impl(exploration::ExplorationSetup s)
      : setup(std::move(s)),
        map(sensor::mapConfigFor(*setup.scene, setup.request.params.getDouble("resolution"))),
        world(std::make_shared<sensor::SceneRayCaster>(*setup.scene)),
        sensor(setup.robot, world, setup.scene->X_WB) {
    q = setup.scene->start.empty()
            ? setup.robot->home()
            : VecX(Eigen::Map<const VecX>(setup.scene->start.data(),
                                          static_cast<Eigen::Index>(setup.scene->start.size())));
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

  // Executes `path` from the current configuration as Algorithm 5 executes its paths: sensing
  // at every vertex after the first and every sense_step of travel, stopping at a budget
  // mid-path (and sensing there). Per sensing: RobotMoved, EnergySpent, ScanApplied. Returns
  // the stop reason, or "" when the path was executed to its end.
  std::string executeAndSense(const std::vector<VecX>& path, double predicted_gain) {
    const exploration::Budget& budget = setup.request.budget;
    const double t0 = t, e0 = energy;
    struct Sample {
      double t;  // since the start of the path [s]
      VecX q;
      double energy;  // spent on the path so far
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
    if (samples.empty() || r.end_time > samples.back().t) {
      samples.push_back({r.end_time, r.final_q, r.energy});
    }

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
    const double sample_period = 0.02;  // about 50 joint samples per simulated second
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
      if (last && !stop.empty()) due = true;  // an interrupted motion senses where it stopped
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
      sense(next >= sense_times.size() ? predicted_gain : 0.0);
    }
    return stop;
  }

  Finished run() {
    step = 0;
    sense(0.0);
    step = 1;
    if (cancel != nullptr && cancel->canceled()) return finish("canceled");
    const ParamSet& params = p();
    const CoverageProblem problem =
        sceneProblem(setup.robot, setup.scene, params, true, setup.request.seed, world);
    if (!problem.checker->isValid(q)) {
      return finish("no_valid_start", "the start configuration is in collision with the scene");
    }
    Rng rng(setup.request.seed);
    CoverageSettings settings = coverageSettings(params);
    settings.target_of_tree = true;
    result = coverOptimal(problem, settings, rng, cancel);
    if (!result.success) {
      if (result.message == "canceled") return finish("canceled");
      return finish("failed", result.message);
    }
    PlanChosen plan;
    plan.step = step;
    plan.path = result.path;
    plan.predicted_gain =
        static_cast<double>(result.covered_cells) * std::pow(problem.goal->resolution(), 3);
    plan.predicted_cost = result.path_cost;
    plan.tree_size = static_cast<int>(result.tree_size);
    emit(plan);
    const std::string stop = executeAndSense(plan.path, plan.predicted_gain);
    completed_steps = 1;
    return finish(stop.empty() ? "completed" : stop);
  }
};

CovExplorer::CovExplorer(exploration::ExplorationSetup setup) {
  TAUEX_CHECK(setup.robot != nullptr && setup.scene != nullptr, ErrorCode::kInvalidArgument,
              "setup", "robot and scene are required");
  TAUEX_CHECK(setup.request.kind == "exploration", ErrorCode::kInvalidScenario, "kind",
              "COV runs exploration requests");
  TAUEX_CHECK(setup.request.algorithm == covAlgorithm().name, ErrorCode::kUnknownAlgorithm,
              "algorithm", "'" + setup.request.algorithm + "' is not cov");
  TAUEX_CHECK(setup.scene->robot == setup.robot->id(), ErrorCode::kInvalidScenario, "robot",
              "scene '" + setup.scene->id + "' is made for robot '" + setup.scene->robot + "'");
  impl_ = std::make_unique<Impl>(std::move(setup));
}

CovExplorer::~CovExplorer() = default;

Finished CovExplorer::run(EventSink& sink, const CancelToken* cancel) {
  impl_->sink = &sink;
  impl_->cancel = cancel;
  return impl_->run();
}

const map::OccupancyMap& CovExplorer::map() const {
  return impl_->map;
}

const CoverageResult& CovExplorer::coverage() const {
  return impl_->result;
}

namespace {

template <class Run>
class RunAdapter final : public ExplorationRun {
 public:
  explicit RunAdapter(exploration::ExplorationSetup setup) : run_(std::move(setup)) {}
  Finished run(EventSink& sink, const CancelToken* cancel) override {
    return run_.run(sink, cancel);
  }
  const map::OccupancyMap& map() const override { return run_.map(); }

 private:
  Run run_;
};

}  // namespace

std::vector<AlgorithmInfo> explorationRunAlgorithms() {
  std::vector<AlgorithmInfo> all = exploration::explorationAlgorithms();
  all.push_back(covAlgorithm());
  return all;
}

std::unique_ptr<ExplorationRun> makeExplorationRun(exploration::ExplorationSetup setup) {
  if (setup.request.algorithm == covAlgorithm().name) {
    return std::make_unique<RunAdapter<CovExplorer>>(std::move(setup));
  }
  return std::make_unique<RunAdapter<exploration::Explorer>>(std::move(setup));
}

}  // namespace tauex::coverage
