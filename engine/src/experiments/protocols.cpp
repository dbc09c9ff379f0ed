#include "tauex/experiments/protocols.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>

#include "tauex/core/error.hpp"
#include "tauex/core/parallel.hpp"
#include "tauex/cost/factory.hpp"
#include "tauex/cost/ista.hpp"
#include "tauex/experiments/statistics.hpp"
#include "tauex/planning/planner.hpp"
#include "tauex/planning/scene_validity_checker.hpp"

namespace tauex::experiments {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string speedLabel(double speed) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.2f", speed);
  return buf;
}

/// True energy of `path` at `speed`, NaN if the execution exceeds a torque limit.
double trueEnergy(const robot::RobotModel& model, const std::vector<VecX>& path, double speed,
                  cost::ExecutionOptions::Dynamics dynamics) {
  cost::ExecutionOptions options;
  options.speed = speed;
  options.dynamics = dynamics;
  options.record_every = 0;
  const cost::ExecutionResult e = cost::executePath(model, path, options);
  return e.admissible ? e.energy : kNaN;
}

void checkSpeeds(const std::vector<double>& speeds, const char* where) {
  for (double v : speeds) {
    TAUEX_CHECK(std::isfinite(v) && v > 0, ErrorCode::kInvalidArgument, where,
                "speeds must be positive [rad/s]");
  }
}

// A configuration drawn uniformly in the joint-limit box until `checker` finds it valid (at most
// 100000 draws). \throws tauex::Error (invalid_scenario) if none is found.
VecX sampleValid(const robot::RobotModel& model, const planning::ValidityChecker& checker,
                 Rng& rng) {
  for (int attempt = 0; attempt < 100000; ++attempt) {
    VecX q = rng.uniform(model.lowerLimits(), model.upperLimits());
    if (checker.isValid(q)) return q;
  }
  throw Error(ErrorCode::kInvalidScenario, "scene", "found no valid configuration");
}

// The three scores of a path: ED, ISTA with m samples of Δt, and that ISTA's static part.
struct PathScorer {
  PathScorer(const std::shared_ptr<const robot::RobotModel>& model, int samples, double dt)
      : ed(cost::makeCost("ed", model)),
        ista(makeIsta(model, samples, dt)),
        ista_static(model, cost::IstaOptions{samples, dt, 0.0}) {}

  PathScores score(const std::vector<VecX>& path) const {
    PathScores s;
    s.ed = cost::pathCost(*ed, path);
    s.ista = cost::pathCost(*ista, path);
    for (std::size_t k = 1; k < path.size(); ++k) {
      s.ista_static += ista_static.staticEdgeCost(path[k - 1], path[k]);
    }
    s.vertices = path.size();
    return s;
  }

  std::shared_ptr<const cost::EdgeCost> ed, ista;
  cost::IstaCost ista_static;  // the same m and Δt as `ista`

 private:
  // Through the factory, so that bad values are reported as the parameters ista_samples/ista_dt.
  static std::shared_ptr<const cost::EdgeCost> makeIsta(
      const std::shared_ptr<const robot::RobotModel>& model, int samples, double dt) {
    ParamSet params(cost::costParams("ista"));
    params.setNumber("m", samples, "ista_samples");
    params.setNumber("dt", dt, "ista_dt");
    return cost::makeCost("ista", model, params);
  }
};

}  // namespace

void parallelFor(long count, int threads, const std::function<void(long)>& body,
                 const std::function<void(long)>& progress) {
  if (count <= 0) return;
  std::mutex mutex;
  long done = 0;
  tauex::parallelFor(static_cast<std::size_t>(count), threads, [&](std::size_t i) {
    body(static_cast<long>(i));
    if (progress) {
      std::lock_guard<std::mutex> lock(mutex);
      progress(++done);
    }
  });
}

IstaQualityResult runIstaQuality(std::shared_ptr<const robot::RobotModel> model,
                                 std::shared_ptr<const geometry::Scene> scene,
                                 const IstaQualityOptions& options,
                                 const ExperimentProgress& progress) {
  TAUEX_CHECK(options.paths >= 3, ErrorCode::kInvalidArgument, "paths", "needs at least 3 paths");
  TAUEX_CHECK(options.rrt_iterations >= 1, ErrorCode::kInvalidArgument, "iterations",
              "must be positive");
  checkSpeeds(options.speeds, "speeds");
  TAUEX_CHECK(options.speeds.size() > 0 || options.max_speed >= 0.2, ErrorCode::kInvalidArgument,
              "max_speed", "must be at least 0.2 rad/s");
  auto checker = std::make_shared<planning::SceneValidityChecker>(model, scene);
  const PathScorer scorer(model, options.ista_samples, options.ista_dt);
  planning::PlannerSettings settings;
  settings.step = options.step;
  settings.iterations = options.rrt_iterations;

  const long n = options.paths;
  std::vector<std::vector<VecX>> paths(static_cast<std::size_t>(n));
  std::vector<long> attempts(static_cast<std::size_t>(n), 0);
  auto report = [&](const std::string& stage, long total) {
    return [&progress, stage, total](long done) {
      if (progress) progress(stage, done, total);
    };
  };
  parallelFor(
      n, options.threads,
      [&](long i) {
        Rng rng = Rng(options.seed).split(static_cast<std::uint64_t>(i));
        for (int attempt = 0; attempt < 1000; ++attempt) {
          ++attempts[static_cast<std::size_t>(i)];
          const VecX start = sampleValid(*model, *checker, rng);
          const VecX goal = sampleValid(*model, *checker, rng);
          auto planner = planning::makePlanner("rrt", checker, scorer.ed, model->lowerLimits(),
                                               model->upperLimits(), settings);
          Rng plan_rng = rng.split(1);
          planning::PlanResult r = planner->solve(start, goal, plan_rng);
          if (r.found() && r.path.size() >= 2) {
            paths[static_cast<std::size_t>(i)] = std::move(r.path);
            return;
          }
        }
        throw Error(ErrorCode::kInvalidScenario, "scene",
                    "RRT joined none of 1000 random start/goal pairs");
      },
      report("plan paths", n));

  IstaQualityResult result;
  result.paths.resize(paths.size());
  for (std::size_t i = 0; i < paths.size(); ++i) {
    static_cast<PathScores&>(result.paths[i]) = scorer.score(paths[i]);
    result.attempts += attempts[i];
  }

  std::vector<double> speeds = options.speeds;
  const bool default_series = speeds.empty();
  if (default_series) {
    for (int k = 1; 0.2 * k <= options.max_speed + 1e-9; ++k) speeds.push_back(0.2 * k);
  }
  for (double speed : speeds) {
    std::vector<double> energy(static_cast<std::size_t>(n), kNaN);
    parallelFor(
        n, options.threads,
        [&](long i) {
          energy[static_cast<std::size_t>(i)] =
              trueEnergy(*model, paths[static_cast<std::size_t>(i)], speed, options.dynamics);
        },
        report("simulate at " + speedLabel(speed) + " rad/s", n));
    std::vector<double> e, s_ista, s_ed, s_static;
    for (std::size_t i = 0; i < paths.size(); ++i) {
      auto& p = result.paths[i];
      p.energy.push_back(energy[i]);
      if (std::isnan(energy[i])) continue;
      e.push_back(energy[i]);
      s_ista.push_back(p.ista);
      s_ed.push_back(p.ed);
      s_static.push_back(p.ista_static);
    }
    IstaQualityRow row;
    row.speed = speed;
    row.paths = static_cast<long>(e.size());
    row.admissible_fraction = static_cast<double>(e.size()) / static_cast<double>(n);
    row.rho_ista = e.size() >= 2 ? spearmanRho(s_ista, e) : kNaN;
    row.rho_ed = e.size() >= 2 ? spearmanRho(s_ed, e) : kNaN;
    row.rho_ista_static = e.size() >= 2 ? spearmanRho(s_static, e) : kNaN;
    result.rows.push_back(row);
    if (default_series && row.admissible_fraction < 0.5) break;
  }
  return result;
}

EnergyTableResult runEnergyTable(std::shared_ptr<const robot::RobotModel> model,
                                 std::shared_ptr<const geometry::Scene> scene,
                                 const EnergyTableOptions& options,
                                 const ExperimentProgress& progress) {
  TAUEX_CHECK(options.instances >= 1, ErrorCode::kInvalidArgument, "instances",
              "needs at least 1 instance");
  TAUEX_CHECK(options.iterations >= 1, ErrorCode::kInvalidArgument, "iterations",
              "must be positive");
  checkSpeeds(options.speeds, "speeds");
  std::vector<long long> checkpoints;
  for (long long c : options.checkpoints) {
    TAUEX_CHECK(c >= 1, ErrorCode::kInvalidArgument, "checkpoints", "must be positive");
    if (c <= options.iterations) checkpoints.push_back(c);
  }
  std::sort(checkpoints.begin(), checkpoints.end());
  checkpoints.erase(std::unique(checkpoints.begin(), checkpoints.end()), checkpoints.end());

  auto checker = std::make_shared<planning::SceneValidityChecker>(model, scene);
  const PathScorer scorer(model, options.ista_samples, options.ista_dt);
  planning::PlannerSettings settings;
  settings.step = options.step;
  settings.iterations = options.iterations;

  const long n = options.instances;
  EnergyTableResult result;
  result.instances.resize(static_cast<std::size_t>(n));
  parallelFor(
      n, options.threads,
      [&](long i) {
        EnergyTableInstance& inst = result.instances[static_cast<std::size_t>(i)];
        Rng rng = Rng(options.seed).split(static_cast<std::uint64_t>(i));
        const VecX start = sampleValid(*model, *checker, rng);
        const VecX goal = sampleValid(*model, *checker, rng);
        const Rng plan_rng = rng.split(1);
        auto plan = [&](const std::shared_ptr<const cost::EdgeCost>& cost, bool& found,
                        PathScores& scores, std::vector<double>& energies,
                        std::vector<double>& times) {
          auto planner = planning::makePlanner("rrt_star", checker, cost, model->lowerLimits(),
                                               model->upperLimits(), settings);
          times.assign(checkpoints.size(), kNaN);
          const auto t0 = std::chrono::steady_clock::now();
          planner->setProgressCallback([&](long long iteration, double) {
            for (std::size_t c = 0; c < checkpoints.size(); ++c) {
              if (iteration == checkpoints[c]) {
                times[c] =
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
              }
            }
          });
          Rng r = plan_rng;
          const planning::PlanResult res = planner->solve(start, goal, r);
          found = res.found() && res.path.size() >= 2;
          energies.assign(options.speeds.size(), kNaN);
          if (!found) return;
          scores = scorer.score(res.path);
          for (std::size_t k = 0; k < options.speeds.size(); ++k) {
            energies[k] = trueEnergy(*model, res.path, options.speeds[k], options.dynamics);
          }
        };
        plan(scorer.ista, inst.found_tau, inst.scores_tau, inst.energy_tau, inst.time_tau_s);
        plan(scorer.ed, inst.found_d, inst.scores_d, inst.energy_d, inst.time_d_s);
      },
      [&](long done) {
        if (progress) progress("plan and simulate", done, n);
      });

  // Entry k of both planners' series, over the instances where both are numbers.
  const auto paired = [&](std::vector<double> EnergyTableInstance::*tau_series,
                          std::vector<double> EnergyTableInstance::*d_series, std::size_t k) {
    std::pair<std::vector<double>, std::vector<double>> out;
    for (const auto& inst : result.instances) {
      const double tau = (inst.*tau_series)[k], d = (inst.*d_series)[k];
      if (std::isnan(tau) || std::isnan(d)) continue;
      out.first.push_back(tau);
      out.second.push_back(d);
    }
    return out;
  };
  for (std::size_t k = 0; k < options.speeds.size(); ++k) {
    const auto [tau, d] =
        paired(&EnergyTableInstance::energy_tau, &EnergyTableInstance::energy_d, k);
    EnergyTableRow row;
    row.speed = options.speeds[k];
    row.instances = static_cast<long>(tau.size());
    row.energy_tau = mean(tau);
    row.energy_d = mean(d);
    row.saving_pct = 100.0 * (1.0 - row.energy_tau / row.energy_d);
    row.p_value = wilcoxonSignedRank(tau, d).p_value;
    result.rows.push_back(row);
  }
  for (std::size_t c = 0; c < checkpoints.size(); ++c) {
    const auto [tau, d] =
        paired(&EnergyTableInstance::time_tau_s, &EnergyTableInstance::time_d_s, c);
    RuntimeRow row;
    row.iterations = checkpoints[c];
    row.instances = static_cast<long>(tau.size());
    row.time_tau_s = mean(tau);
    row.time_d_s = mean(d);
    row.ratio = row.time_tau_s / row.time_d_s;
    result.runtime.push_back(row);
  }
  return result;
}

}  // namespace tauex::experiments
