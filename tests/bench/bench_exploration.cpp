// Map, sensor and gain-prediction costs on scene E1 with arm6, side by side with the same rays
// through OctoMap's own insertPointCloud / castRay + computeRayKeys; one iteration of
// Algorithm 5 (K = 3000 tree + utility of every node) and a whole E1 run to its natural stop.
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include <benchmark/benchmark.h>
#include <octomap/OcTree.h>
#include <sys/resource.h>

#include "tauex/core/random.hpp"
#include "tauex/coverage/algorithms.hpp"
#include "tauex/coverage/cov_explorer.hpp"
#include "tauex/coverage/goal_region.hpp"
#include "tauex/exploration/algorithms.hpp"
#include "tauex/exploration/explorer.hpp"
#include "tauex/exploration/view_planner.hpp"
#include "tauex/io/catalog.hpp"
#include "tauex/map/occupancy_map.hpp"
#include "tauex/planning/rrt.hpp"
#include "tauex/robot/kinematics.hpp"
#include "tauex/runs/run.hpp"
#include "tauex/sensor/gain_predictor.hpp"
#include "tauex/sensor/range_sensor.hpp"
#include "tauex/session/map_validity_checker.hpp"
#include "tauex/session/run_session.hpp"

namespace {

using namespace tauex;

struct World {
  io::Catalog catalog = io::Catalog::load(io::Catalog::defaultDir());
  std::shared_ptr<const robot::RobotModel> model = catalog.robot("arm6");
  const geometry::Scene& scene = *catalog.scene("E1").scene;
  std::shared_ptr<const sensor::SceneRayCaster> caster =
      std::make_shared<sensor::SceneRayCaster>(scene);
  sensor::RangeSensor sensor{model, caster, scene.X_WB};
  std::vector<VecX> qs;                                     ///< seeded random configurations
  std::vector<map::Scan> scans;                             ///< their scans
  map::OccupancyMap explored{sensor::mapConfigFor(scene)};  ///< after 10 scans

  World() {
    Rng rng(42);
    for (int i = 0; i < 64; ++i) {
      VecX q(model->dof());
      for (int j = 0; j < model->dof(); ++j) {
        q[j] = rng.uniform(model->lowerLimits()[j], model->upperLimits()[j]);
      }
      qs.push_back(q);
      scans.push_back(sensor.scan(q));
    }
    for (int i = 0; i < 10; ++i) explored.integrateScan(scans[static_cast<std::size_t>(i)]);
  }
};

World& world() {
  static World w;
  return w;
}

void BM_SensorScan(benchmark::State& state) {
  World& w = world();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(w.sensor.scan(w.qs[i++ % w.qs.size()]));
  }
  state.counters["rays"] = 2500;
}
BENCHMARK(BM_SensorScan)->Unit(benchmark::kMillisecond);

void BM_MapIntegrateScan(benchmark::State& state) {
  World& w = world();
  map::OccupancyMap m(sensor::mapConfigFor(w.scene));
  std::size_t i = 0;
  std::size_t changes = 0;
  for (auto _ : state) {
    changes += m.integrateScan(w.scans[i++ % w.scans.size()]).size();
  }
  state.counters["changes_per_scan"] =
      static_cast<double>(changes) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_MapIntegrateScan)->Unit(benchmark::kMillisecond);

void BM_ScanAndMapUpdate(benchmark::State& state) {
  World& w = world();
  map::OccupancyMap m(sensor::mapConfigFor(w.scene));
  std::size_t i = 0;
  for (auto _ : state) {
    m.integrateScan(w.sensor.scan(w.qs[i++ % w.qs.size()]));
  }
}
BENCHMARK(BM_ScanAndMapUpdate)->Unit(benchmark::kMillisecond);

// The same endpoints through OctoMap's insertPointCloud (max range 1.5 m along each ray; our
// max-range rays are up to 1.17× longer at the image corners, so the work is comparable, not
// identical).
void BM_OctomapInsertPointCloud(benchmark::State& state) {
  World& w = world();
  std::vector<octomap::Pointcloud> clouds;
  for (const map::Scan& s : w.scans) {
    octomap::Pointcloud cloud;
    for (std::size_t r = 0; r < s.endpoints.size(); ++r) {
      if (s.outcomes[r] == map::RayOutcome::kNoReturn ||
          s.outcomes[r] == map::RayOutcome::kSelfOccluded) {
        continue;
      }
      const Vec3& p = s.endpoints[r];
      cloud.push_back(static_cast<float>(p.x()), static_cast<float>(p.y()),
                      static_cast<float>(p.z()));
    }
    clouds.push_back(cloud);
  }
  octomap::OcTree tree(0.04);
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % w.scans.size();
    const Vec3& o = w.scans[k].origin;
    tree.insertPointCloud(clouds[k],
                          octomap::point3d(static_cast<float>(o.x()), static_cast<float>(o.y()),
                                           static_cast<float>(o.z())),
                          1.5);
  }
}
BENCHMARK(BM_OctomapInsertPointCloud)->Unit(benchmark::kMillisecond);

void BM_GainPredict(benchmark::State& state) {
  World& w = world();
  const int n = static_cast<int>(state.range(0));
  const sensor::GainPredictor predictor(w.model, w.scene.X_WB, {n, n});
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(predictor.predict(w.explored.grid(), w.qs[i++ % w.qs.size()]));
  }
  state.counters["rays"] = n * n;
}
BENCHMARK(BM_GainPredict)->Arg(8)->Arg(16)->Arg(25)->Arg(50)->Unit(benchmark::kMicrosecond);

// The same pattern through the octree: castRay (ignoring unknown) finds where the ray stops,
// computeRayKeys + search count the unknown cells before it.
void BM_OctomapGain(benchmark::State& state) {
  World& w = world();
  const int n = static_cast<int>(state.range(0));
  const sensor::RayPattern pattern = sensor::rayPattern(w.model->sensor(), n, n);
  const octomap::OcTree& tree = w.explored.octree();
  const double cell = std::pow(0.04, 3);
  std::size_t i = 0;
  octomap::KeyRay keys;
  for (auto _ : state) {
    const Pose X_WS = w.scene.X_WB * robot::sensorPose(*w.model, w.qs[i++ % w.qs.size()]);
    const Vec3 o = X_WS.translation();
    const octomap::point3d origin(static_cast<float>(o.x()), static_cast<float>(o.y()),
                                  static_cast<float>(o.z()));
    double gain = 0;
    for (const Vec3& d_S : pattern.directions) {
      const Vec3 d = X_WS.linear() * d_S;
      const double range = 1.5 * d.norm();
      const octomap::point3d dir(static_cast<float>(d.x()), static_cast<float>(d.y()),
                                 static_cast<float>(d.z()));
      octomap::point3d end;
      if (!tree.castRay(origin, dir, end, true, range)) {
        end = origin + dir.normalized() * static_cast<float>(range);
      }
      if (!tree.computeRayKeys(origin, end, keys)) continue;
      for (const octomap::OcTreeKey& k : keys) gain += tree.search(k) == nullptr ? cell : 0.0;
    }
    benchmark::DoNotOptimize(gain);
  }
  state.counters["rays"] = n * n;
}
BENCHMARK(BM_OctomapGain)->Arg(16)->Arg(50)->Unit(benchmark::kMicrosecond);

void BM_MapValidityCheck(benchmark::State& state) {
  World& w = world();
  const session::MapValidityChecker checker(w.model, w.scene.X_WB, w.explored.grid());
  std::size_t i = 0, valid = 0;
  for (auto _ : state) valid += checker.isValid(w.qs[i++ % w.qs.size()]);
  state.counters["valid_fraction"] =
      static_cast<double>(valid) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_MapValidityCheck)->Unit(benchmark::kMicrosecond);

void BM_MapValidityCheckerBuild(benchmark::State& state) {
  World& w = world();
  for (auto _ : state) {
    const session::MapValidityChecker checker(w.model, w.scene.X_WB, w.explored.grid());
    benchmark::DoNotOptimize(&checker);
  }
}
BENCHMARK(BM_MapValidityCheckerBuild)->Unit(benchmark::kMillisecond);

// How well the prediction matches the gain obtained: 40 views in sequence on a fresh E1 map
// (prediction first, then the scan), for each pattern size. Counters: Σ obtained / Σ predicted,
// the mean absolute relative error per view (views with > 0.01 m³ predicted), the correlation.
void BM_PredictionAccuracy(benchmark::State& state) {
  World& w = world();
  const int n = static_cast<int>(state.range(0));
  const sensor::GainPredictor predictor(w.model, w.scene.X_WB, {n, n});
  double ratio = 0, mare = 0, corr = 0;
  for (auto _ : state) {
    map::OccupancyMap m(sensor::mapConfigFor(w.scene));
    std::vector<double> p, o;
    for (std::size_t i = 0; i < 40; ++i) {
      const VecX& q = w.qs[i % w.qs.size()];
      p.push_back(predictor.predict(m.grid(), q));
      const double before = m.volumes().explored;
      m.integrateScan(w.scans[i % w.scans.size()]);
      o.push_back(m.volumes().explored - before);
    }
    double sp = 0, so = 0, spp = 0, soo = 0, spo = 0, err = 0;
    int counted = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      sp += p[i];
      so += o[i];
      spp += p[i] * p[i];
      soo += o[i] * o[i];
      spo += p[i] * o[i];
      if (p[i] > 0.01) {
        err += std::abs(o[i] - p[i]) / p[i];
        ++counted;
      }
    }
    const double k = static_cast<double>(p.size());
    ratio = so / sp;
    mare = err / std::max(1, counted);
    corr = (spo - sp * so / k) / std::sqrt((spp - sp * sp / k) * (soo - so * so / k));
  }
  state.counters["obtained_over_predicted"] = ratio;
  state.counters["mean_abs_rel_error"] = mare;
  state.counters["correlation"] = corr;
}
BENCHMARK(BM_PredictionAccuracy)
    ->Arg(8)
    ->Arg(16)
    ->Arg(50)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

// The default parameters of an exploration algorithm.
ParamSet defaults(const std::string& algorithm) {
  return ParamSet(
      findAlgorithm(exploration::explorationAlgorithms(), algorithm, "exploration").params);
}

// Peak resident set size of this process so far [MiB].
double peakRssMiB() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

// Counts a run's scans and keeps the last configuration it moved to.
struct CountingSink : EventSink {
  long scans = 0;
  VecX q;
  void onEvent(const Event& e) override {
    scans += std::holds_alternative<ScanApplied>(e);
    if (const auto* m = std::get_if<RobotMoved>(&e); m != nullptr && !m->q.empty()) q = m->q.back();
  }
};

session::RunSetup e1Setup(const io::Catalog& catalog) {
  session::RunSetup setup;
  setup.robot = catalog.robot("arm6");
  setup.scene = catalog.scene("E1").scene;
  setup.request.scene = "E1";
  setup.request.algorithm = "exp_tau_rrt_star";
  setup.request.params = defaults("exp_tau_rrt_star");
  setup.request.seed = 1;
  setup.threads = 0;
  return setup;
}

// Where an iteration of Algorithm 5 starts: the map and the configuration.
struct IterationStart {
  map::DenseGrid grid;
  VecX q;
  double explored = 0;  ///< explored volume of the map [m³]
};

// The first iteration of an E1 run: the home configuration after the first scan.
const IterationStart& firstIteration() {
  static const IterationStart first = [] {
    World& w = world();
    map::OccupancyMap m(sensor::mapConfigFor(w.scene));
    const VecX home = w.model->home();
    m.integrateScan(w.sensor.scan(home));
    return IterationStart{m.grid(), home, m.volumes().explored};
  }();
  return first;
}

// The map and configuration of the E1 run (seed 1, defaults) after its first `iterations`.
IterationStart afterIterations(int iterations) {
  const io::Catalog catalog = io::Catalog::load(io::Catalog::defaultDir());
  session::RunSetup setup = e1Setup(catalog);
  setup.request.params.setNumber("max_iterations", iterations);
  exploration::Explorer explorer(setup);
  CountingSink sink;
  explorer.run(sink);
  return IterationStart{explorer.map().grid(), sink.q, explorer.map().volumes().explored};
}

// After 20 iterations, when much of the reachable space is free and the tree keeps most of its
// K samples; after 50 (of the run's 64), when little is left to see and few nodes lose to the
// best utility by their coarse bound.
const IterationStart& midRun() {
  static const IterationStart mid = afterIterations(20);
  return mid;
}
const IterationStart& lateRun() {
  static const IterationStart late = afterIterations(50);
  return late;
}

// One iteration of Algorithm 5 (exp_tau_rrt_star, defaults: K = 3000, 16 × 16 gain pattern) on
// E1 from `start` (first: firstIteration, mid_run: midRun, late_run: lateRun): grow τ-RRT* in the
// map's free space and score the nodes (predicted gain + ISTA path cost) — the same
// ViewPlanner::choose the Explorer calls. Arguments: threads, prune_gain (0: every node ray cast,
// 1: the exact pruned search), motion certificates (0: every state of a motion checked, 1: runs of
// states proved free at once; the map snapshot is then made outside the timed choice) and the
// bounds of the pruned search (0: the coarse bound alone, one ray at a time; 1: and the
// occlusion-aware bound; 2: both, marched fast: 8 rays at once, stopped once the rays left
// cannot reach the needed gain) and whether a tree grown on several threads looks ahead
// (planning::TreePlanner::setLookAhead). Counters: the
// wall-clock split in ms (map snapshot for collision checking, tree growth, gain search, best path)
// and the process CPU time of tree growth and gain search, averaged over the iterations; the tree
// size, the nodes whose coarse bound was marched and the nodes ray cast (the pruning rate is
// ray_cast / (tree_size − 1)).
void BM_Algorithm5Iteration(benchmark::State& state, const IterationStart& (*start)()) {
  World& w = world();
  const IterationStart& at = start();
  ParamSet params = defaults("exp_tau_rrt_star");
  params.setNumber("prune_gain", static_cast<double>(state.range(1)));
  exploration::ViewPlanner planner(w.model, w.scene.X_WB, "exp_tau_rrt_star", params,
                                   static_cast<int>(state.range(0)));
  planner.setOcclusionBound(state.range(3) >= 1);
  sensor::GainPredictor::setFastBoundMarch(state.range(3) == 2);
  planning::TreePlanner::setLookAhead(state.range(4) != 0);
  exploration::ViewTimings sum;
  exploration::ViewChoice choice;
  for (auto _ : state) {
    Rng rng(1);
    auto checker =
        std::make_shared<session::MapValidityChecker>(w.model, w.scene.X_WB, at.grid, at.q);
    checker->setMotionCertificates(state.range(2) != 0);
    choice = planner.choose(at.grid, at.q, rng, nullptr, checker);
    sum.checker_s += choice.timings.checker_s;
    sum.tree_s += choice.timings.tree_s;
    sum.gain_s += choice.timings.gain_s;
    sum.utility_s += choice.timings.utility_s;
    sum.tree_cpu_s += choice.timings.tree_cpu_s;
    sum.gain_cpu_s += choice.timings.gain_cpu_s;
  }
  const double k = 1e3 / static_cast<double>(state.iterations());
  state.counters["checker_ms"] = sum.checker_s * k;
  state.counters["tree_ms"] = sum.tree_s * k;
  state.counters["gain_ms"] = sum.gain_s * k;
  state.counters["utility_ms"] = sum.utility_s * k;
  state.counters["tree_cpu_ms"] = sum.tree_cpu_s * k;
  state.counters["gain_cpu_ms"] = sum.gain_cpu_s * k;
  state.counters["tree_size"] = choice.tree_size;
  state.counters["bounded"] = choice.gains_bounded;
  state.counters["ray_cast"] = choice.gains_predicted;
  state.counters["best_gain_m3"] = choice.predicted_gain;
  state.counters["explored_m3"] = at.explored;
  state.counters["threads"] = planner.threads();
  sensor::GainPredictor::setFastBoundMarch(true);
  planning::TreePlanner::setLookAhead(true);
}

// Every optimisation off, then each one added in turn (pruning, certificates, the
// occlusion-aware bound, the fast bound march), on 1 thread, and all on 2 without and with the
// tree's look-ahead; 3 timed iterations each,
// wall and process CPU time.
void iterationCases(benchmark::internal::Benchmark* b) {
  for (const auto& args : std::vector<std::vector<std::int64_t>>{{1, 0, 0, 0, 0},
                                                                 {1, 1, 0, 0, 0},
                                                                 {1, 1, 1, 0, 0},
                                                                 {1, 1, 1, 1, 0},
                                                                 {1, 1, 1, 2, 0},
                                                                 {2, 1, 1, 2, 0},
                                                                 {2, 1, 1, 2, 1}}) {
    b->Args(args);
  }
  b->ArgNames({"threads", "prune", "certify", "bounds", "ahead"})
      ->Iterations(3)
      ->UseRealTime()
      ->MeasureProcessCPUTime()
      ->Unit(benchmark::kMillisecond);
}
BENCHMARK_CAPTURE(BM_Algorithm5Iteration, first, &firstIteration)->Apply(iterationCases);
BENCHMARK_CAPTURE(BM_Algorithm5Iteration, mid_run, &midRun)->Apply(iterationCases);
BENCHMARK_CAPTURE(BM_Algorithm5Iteration, late_run, &lateRun)->Apply(iterationCases);

// COV's coverage function F(q) on E1 (4 cm goal cells, the full 50 × 50 ray pattern) at the
// seeded random configurations: the cells seen by one scan, made distinct by sorting every ray
// sample (arg 0, the reference) or by marking cells as the samples fall in them (arg 1). COV
// evaluates F at every tree node (K + K' per target) and along the whole path.
void BM_SensorCoverage(benchmark::State& state) {
  World& w = world();
  const auto goal = std::make_shared<coverage::GoalRegion>(w.scene.coverage_goal, 0.04);
  const coverage::SensorCoverage f(
      std::make_shared<sensor::RangeSensor>(w.model, w.caster, w.scene.X_WB), goal);
  coverage::SensorCoverage::setMarkedCells(state.range(0) != 0);
  std::size_t i = 0, cells = 0;
  for (auto _ : state) cells += f.covered(w.qs[i++ % w.qs.size()]).size();
  coverage::SensorCoverage::setMarkedCells(true);
  state.counters["cells"] = static_cast<double>(cells) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_SensorCoverage)
    ->Arg(0)
    ->Arg(1)
    ->ArgName("marked")
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);

// A whole COV run as the study runs it (E3, seed 1, the study's protocol: K = K' = 3000, whole
// path, sensing every 0.2 rad, 1000 explorable samples, the fast plant, 30 energy units), with
// SensorCoverage's marked cells off (arg 0) or on (arg 1): CPU time and the outcome.
void BM_CovRunE3(benchmark::State& state) {
  const io::Catalog catalog = io::Catalog::load(io::Catalog::defaultDir());
  Finished fin;
  CountingSink sink;
  coverage::SensorCoverage::setMarkedCells(state.range(0) != 0);
  for (auto _ : state) {
    session::RunSetup setup;
    setup.robot = catalog.robot("arm6");
    setup.scene = catalog.scene("E3").scene;
    setup.request.scene = "E3";
    setup.request.algorithm = "cov";
    setup.request.params = ParamSet(coverage::covAlgorithm().params);
    setup.request.params.setNumber("K", 3000);
    setup.request.params.setNumber("K_prime", 3000);
    setup.request.params.setNumber("step", 0.5);
    setup.request.params.setNumber("explorable_samples", 1000);
    setup.request.params.setNumber("coverage_target", 1.0);
    setup.request.params.setNumber("sense_step", 0.2);
    setup.request.params.setNumber("whole_path", 1);
    setup.request.params.setString("dynamics", "fast");
    setup.request.budget.energy_max = 6226.3414091183568;
    setup.request.seed = 1;
    setup.threads = 1;
    fin = runs::makeExplorationRun(setup)->run(sink);
  }
  coverage::SensorCoverage::setMarkedCells(true);
  state.SetLabel(stopReasonName(fin.reason));
  state.counters["explored_m3"] = fin.volumes.explored;
  state.counters["energy"] = fin.energy;
  state.counters["scans"] = static_cast<double>(sink.scans);
}
BENCHMARK(BM_CovRunE3)
    ->Arg(0)
    ->Arg(1)
    ->ArgName("marked")
    ->Iterations(1)
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kSecond);

// A whole E1 run of exp_tau_rrt_star to its natural stop (seed 1, defaults, no budget) with
// every optimisation off (arg 0: dynamics = simbody, prune_gain = false, no motion
// certificates, the coarse gain bound alone, one ray at a time), then each added in turn: the
// fast plant and pruning (1), motion certificates (2), the occlusion-aware gain bound (3) and
// the fast bound march (4), on several threads the tree's look-ahead (5), the refresh of only
// the octree's inner nodes above each scan's cells (6), on several threads sensing during the
// motion (7), the gain search's coarse bound put second where it rules out few nodes (8) and, on
// several threads, the look-ahead's nearest node re-checked against the nodes added since (9)
// and, on several threads, the scans outside the motion read and marched on them (10: every
// optimisation on), on 1 or 2 threads: wall time (real_time), CPU
// time of the process, the outcome, and the peak resident memory of the process (run one case
// alone, e.g. --benchmark_filter='BM_ExplorationRunE1/optimised:2/threads:1', for the run's own
// peak).
void BM_ExplorationRunE1(benchmark::State& state) {
  const io::Catalog catalog = io::Catalog::load(io::Catalog::defaultDir());
  const std::int64_t level = state.range(0);
  const bool optimised = level >= 1;
  sensor::GainPredictor::setFastBoundMarch(level >= 4);
  planning::TreePlanner::setLookAhead(level >= 5);
  map::OccupancyMap::setIncrementalInnerUpdate(level >= 6);
  session::RunSession::setSensingDuringMotion(level >= 7);
  exploration::ViewPlanner::setAdaptiveBoundOrder(level >= 8);
  planning::TreePlanner::setRecheckNewNodesOnly(level >= 9);
  session::RunSession::setScansOnThreads(level >= 10);
  Finished fin;
  CountingSink sink;
  for (auto _ : state) {
    session::RunSetup setup = e1Setup(catalog);
    setup.request.params.setString("dynamics", optimised ? "fast" : "simbody");
    setup.request.params.setNumber("prune_gain", optimised ? 1 : 0);
    setup.threads = static_cast<int>(state.range(1));
    setup.motion_certificates = level >= 2;
    setup.occlusion_bound = level >= 3;
    exploration::Explorer explorer(setup);
    fin = explorer.run(sink);
  }
  sensor::GainPredictor::setFastBoundMarch(true);
  planning::TreePlanner::setLookAhead(true);
  map::OccupancyMap::setIncrementalInnerUpdate(true);
  session::RunSession::setSensingDuringMotion(true);
  exploration::ViewPlanner::setAdaptiveBoundOrder(true);
  planning::TreePlanner::setRecheckNewNodesOnly(true);
  session::RunSession::setScansOnThreads(true);
  state.SetLabel(stopReasonName(fin.reason));
  state.counters["iterations"] = fin.steps;
  state.counters["scans"] = static_cast<double>(sink.scans);
  state.counters["explored_m3"] = fin.volumes.explored;
  state.counters["unknown_m3"] = fin.volumes.unknown;
  state.counters["energy"] = fin.energy;
  state.counters["simulated_s"] = fin.t;
  state.counters["peak_rss_MiB"] = peakRssMiB();
}
BENCHMARK(BM_ExplorationRunE1)
    ->ArgsProduct({{0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10}, {1, 2}})
    ->ArgNames({"optimised", "threads"})
    ->Iterations(1)
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
