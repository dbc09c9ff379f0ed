#include "tauex/coverage/coverage_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "scene_problem.hpp"
#include "tauex/core/error.hpp"
#include "tauex/cost/energy.hpp"
#include "tauex/cost/factory.hpp"
#include "tauex/coverage/algorithms.hpp"
#include "tauex/coverage/explorable_region.hpp"
#include "tauex/planning/scene_validity_checker.hpp"

namespace tauex::coverage {

CoverageProblem sceneProblem(const std::shared_ptr<const robot::RobotModel>& robot,
                             const std::shared_ptr<const geometry::Scene>& scene,
                             const ParamSet& params, bool explorable, std::uint64_t seed,
                             const std::shared_ptr<const sensor::SceneRayCaster>& caster) {
  CoverageProblem p;
  auto checker = std::make_shared<planning::SceneValidityChecker>(robot, scene);
  p.checker = checker;
  p.cost = cost::makeCost(params.getString("cost"), robot);
  auto goal = std::make_shared<GoalRegion>(explorable ? scene->workspace : scene->coverage_goal,
                                           params.getDouble("resolution"));
  p.goal = goal;
  if (params.has("coverage") && params.getString("coverage") == "tool") {
    p.coverage =
        std::make_shared<ToolCoverage>(robot, scene->X_WB, goal, params.getDouble("tool_radius"));
  } else {
    p.coverage = std::make_shared<SensorCoverage>(
        std::make_shared<sensor::RangeSensor>(robot, caster, scene->X_WB), goal);
  }
  p.lower = robot->lowerLimits();
  p.upper = robot->upperLimits();
  p.q_init = scene->startOr(robot->home());
  if (explorable) {
    Rng sampler = Rng(seed).split(kExplorableStream);
    p.coverable = explorableRegion(*goal, *scene, *p.coverage, *checker, p.lower, p.upper, p.q_init,
                                   params.getInt("explorable_samples"), sampler)
                      .cells;
  } else {
    p.coverable = goal->coverableCells(*scene);
  }
  return p;
}

CoverageRunSummary runCoverage(std::shared_ptr<const robot::RobotModel> robot,
                               std::shared_ptr<const geometry::Scene> scene,
                               const RunRequest& request, EventSink& sink,
                               const CancelToken* cancel) {
  using Clock = std::chrono::steady_clock;
  const auto wall0 = Clock::now();
  TAUEX_CHECK(robot != nullptr && scene != nullptr, ErrorCode::kInvalidArgument, "setup",
              "robot and scene are required");
  const CoveragePlan planner = coveragePlan(request.algorithm);
  const ParamSet& params = request.params;
  const bool explorable = params.has("goal") && params.getString("goal") == "explorable";
  TAUEX_CHECK(explorable || scene->coverage_goal.volume() > 0, ErrorCode::kInvalidScenario,
              "scene.coverage_goal", "the scene declares no coverage goal region");
  const CoverageSettings settings = coverageSettings(params);
  const CoverageProblem p = sceneProblem(robot, scene, params, explorable, request.seed,
                                         std::make_shared<sensor::SceneRayCaster>(*scene));
  const auto& goal = p.goal;

  Rng rng(request.seed);
  CoverageRunSummary out;
  out.result = planner(p, settings, rng, cancel);
  const CoverageResult& r = out.result;
  const double cell = std::pow(goal->resolution(), 3);
  // The explorable region is the goal: fractions and volumes count its cells, not the box's.
  if (explorable) {
    out.result.goal_cells = p.coverable.size();
    out.result.covered_fraction = out.result.covered_fraction_coverable;
  }
  out.goal_volume = static_cast<double>(out.result.goal_cells) * cell;

  Finished& fin = out.finished;
  fin.steps = 1;
  if (!r.success) {
    fin.reason = r.message == "canceled" ? StopReason::kCanceled : StopReason::kFailed;
    fin.message = r.message;
    fin.volumes.unknown = out.goal_volume;
    sink.onEvent(fin);
    out.wall_time_s = std::chrono::duration<double>(Clock::now() - wall0).count();
    return out;
  }
  out.ed_length = cost::pathCost(cost::EuclideanCost(), r.path);
  out.ista_cost = cost::pathCost(*cost::makeCost("ista", robot), r.path);

  PlanChosen plan;
  plan.step = 1;
  plan.path = r.path;
  plan.predicted_gain = static_cast<double>(r.covered_cells) * cell;
  plan.predicted_cost = r.path_cost;
  plan.tree_size = static_cast<int>(r.tree_size);
  sink.onEvent(plan);

  // Coverage after each vertex (F restricted to the coverable cells, as the planner counts).
  std::vector<char> coverable(goal->size(), 0), seen(goal->size(), 0);
  for (ElementId id : p.coverable) coverable[id] = 1;
  std::vector<std::size_t> covered_after(r.path.size(), 0);
  std::size_t covered = 0;
  for (std::size_t k = 0; k < r.path.size(); ++k) {
    for (ElementId id : p.coverage->covered(r.path[k])) {
      if (coverable[id] && !seen[id]) {
        seen[id] = 1;
        ++covered;
      }
    }
    covered_after[k] = covered;
  }
  auto volumesFor = [&](std::size_t n) {
    MapVolumes v;
    v.explored = v.free = static_cast<double>(n) * cell;
    v.unknown = out.goal_volume - v.explored;
    return v;
  };
  ScanApplied first;
  first.step = 1;
  first.volumes = volumesFor(covered_after[0]);
  first.obtained_gain = first.volumes.explored;
  sink.onEvent(first);

  struct Sample {
    double t;
    VecX q;
    double energy;
    double torque_ratio;  // max_i |τ_i| / limit_i of the torque computed at t
  };
  std::vector<Sample> samples;
  const VecX& limits = robot->torqueLimits();
  double torque_ratio = 0.0;
  cost::ExecutionOptions opt;
  opt.speed = params.getDouble("speed");
  opt.record_every = 0;
  if (r.path.size() < 2) opt.duration = 0.1;
  opt.on_torque = [&](double, const VecX& tau) {
    torque_ratio = (tau.array().abs() / limits.array()).maxCoeff();
  };
  opt.on_step = [&](double ts, const VecX& qs, double es) {
    samples.push_back({ts, qs, es, torque_ratio});
    return cancel == nullptr || !cancel->canceled();
  };
  const cost::ExecutionResult ex = cost::executePath(*robot, r.path, opt);
  out.energy = ex.energy;
  out.duration_s = ex.end_time;
  out.admissible = ex.admissible;

  RobotMoved moved;
  moved.step = 1;
  double last_t = -1;
  std::size_t vertex = 1;
  std::size_t reported = covered_after[0];
  double stretch_ratio = 0.0;
  int scans = 1;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const Sample& s = samples[i];
    const bool last = i + 1 == samples.size();
    stretch_ratio = std::max(stretch_ratio, s.torque_ratio);
    if (s.t - last_t >= 0.02 - 1e-12 || last) {
      moved.t.push_back(s.t);
      moved.q.push_back(s.q);
      last_t = s.t;
    }
    std::size_t now = reported;
    while (vertex < r.path.size() && vertex < ex.vertex_times.size() &&
           ex.vertex_times[vertex] <= s.t + 1e-9) {
      now = covered_after[vertex];
      ++vertex;
    }
    if (now == reported && !last) continue;
    if (moved.t.empty() || moved.t.back() != s.t) {
      moved.t.push_back(s.t);
      moved.q.push_back(s.q);
    }
    sink.onEvent(moved);
    moved = RobotMoved{};
    moved.step = 1;
    EnergySpent spent;
    spent.step = 1;
    spent.t = s.t;
    spent.energy = s.energy;
    spent.torque_ratio = stretch_ratio;
    fin.max_torque_ratio = std::max(fin.max_torque_ratio, stretch_ratio);
    stretch_ratio = 0.0;
    sink.onEvent(spent);
    ScanApplied scan;
    scan.step = 1;
    scan.t = s.t;
    scan.volumes = volumesFor(now);
    scan.obtained_gain = static_cast<double>(now - reported) * cell;
    scan.energy = s.energy;
    sink.onEvent(scan);
    ++scans;
    reported = now;
  }
  out.covered_volume = static_cast<double>(r.covered_cells) * cell;
  fin.reason = ex.stopped ? StopReason::kCanceled : StopReason::kCompleted;
  fin.t = ex.end_time;
  fin.energy = ex.energy;
  fin.volumes = volumesFor(reported);
  fin.scans = scans;
  sink.onEvent(fin);
  out.wall_time_s = std::chrono::duration<double>(Clock::now() - wall0).count();
  return out;
}

}  // namespace tauex::coverage
