#include "exploration/execution.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "tauex/core/error.hpp"
#include "tauex/cost/energy.hpp"
#include "tauex/cost/factory.hpp"
#include "tauex/planning/rrt.hpp"
#include "tauex/robot/collision_geometry.hpp"
#include "tauex/robot/kinematics.hpp"

namespace tauex::exploration {
namespace {

sensor::GainOptions gainOptions(const ExplorationSetup& s) {
  const ParamSet& p = s.request.params;
  return sensor::stridedGainOptions(s.robot->sensor(),
                                    p.has("gain_stride") ? static_cast<int>(p.getInt("gain_stride"))
                                                         : sensor::kDefaultGainStride);
}

}  // namespace

RunSession::RunSession(ExplorationSetup s)
    : setup(std::move(s)),
      map(sensor::mapConfigFor(*setup.scene, setup.request.params.getDouble("resolution"))),
      world(std::make_shared<sensor::SceneRayCaster>(*setup.scene)),
      sensor(setup.robot, world, setup.scene->X_WB),
      predictor(setup.robot, setup.scene->X_WB, gainOptions(setup)),
      rng(setup.request.seed) {
  q = setup.scene->start.empty()
          ? setup.robot->home()
          : VecX(Eigen::Map<const VecX>(setup.scene->start.data(),
                                        static_cast<Eigen::Index>(setup.scene->start.size())));
}

void RunSession::sense(double predicted_gain) {
  const double explored_before = map.volumes().explored;
  ScanApplied e;
  e.step = step;
  e.t = t;
  e.changes = map.integrateScan(sensor.scan(q));
  ++scans;
  e.volumes = map.volumes();
  e.predicted_gain = predicted_gain;
  e.obtained_gain = e.volumes.explored - explored_before;
  e.energy = energy;
  emit(e);
}

Finished RunSession::finish(StopReason reason, const std::string& message) {
  Finished f;
  f.reason = reason;
  f.steps = completed_steps;
  f.t = t;
  f.energy = energy;
  f.volumes = map.volumes();
  f.message = message;
  f.max_torque_ratio = max_torque_ratio;
  f.scans = scans;
  f.metrics = metrics;
  emit(f);
  return f;
}

std::optional<StopReason> RunSession::executeAndSense(const std::vector<VecX>& path,
                                                      double predicted_gain) {
  const Budget& budget = setup.request.budget;
  const double t0 = t, e0 = energy;
  struct Sample {
    double t;  // since the start of this path [s]
    VecX q;
    double energy;        // spent on this path so far
    double torque_ratio;  // max_i |τ_i| / limit_i of the torque computed at t
  };
  const VecX& limits = setup.robot->torqueLimits();
  double torque_ratio = 0.0;
  std::vector<Sample> samples;
  std::optional<StopReason> stop;
  cost::ExecutionOptions opt;
  opt.speed = p().getDouble("speed");
  opt.dynamics = cost::dynamicsByName(p().has("dynamics") ? p().getString("dynamics") : "fast");
  opt.record_every = 0;
  opt.on_torque = [&](double, const VecX& tau) {
    torque_ratio = (tau.array().abs() / limits.array()).maxCoeff();
  };
  opt.on_step = [&](double ts, const VecX& qs, double es) {
    samples.push_back({ts, qs, es, torque_ratio});
    if (e0 + es >= budget.energy_max) {
      stop = StopReason::kEnergyBudget;
      return false;
    }
    if (t0 + ts >= budget.time_max) {
      stop = StopReason::kTimeBudget;
      return false;
    }
    if (cancel != nullptr && cancel->canceled()) {
      stop = StopReason::kCanceled;
      return false;
    }
    return true;
  };
  const cost::ExecutionResult r = cost::executePath(*setup.robot, path, opt);
  // The controller reports each step before it acts; the state the motion ends in (at
  // end_time, where the last vertex is reached) comes with the result.
  if (samples.empty() || r.end_time > samples.back().t) {
    samples.push_back({r.end_time, r.final_q, r.energy, 0.0});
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
  double stretch_ratio = 0.0;  // of the control steps since the last sensing
  double last_sample_t = -1.0;
  std::size_t next = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const Sample& s = samples[i];
    const bool last = i + 1 == samples.size();
    q = s.q;
    t = t0 + s.t;
    energy = e0 + s.energy;
    stretch_ratio = std::max(stretch_ratio, s.torque_ratio);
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
    if (last && stop) due = true;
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
    spent.torque_ratio = stretch_ratio;
    max_torque_ratio = std::max(max_torque_ratio, stretch_ratio);
    stretch_ratio = 0.0;
    emit(spent);
    // The prediction was made for the end of the path.
    const bool at_end = next >= sense_times.size();
    sense(at_end ? predicted_gain : 0.0);
  }
  return stop;
}

std::shared_ptr<MapValidityChecker> RunSession::checker() const {
  auto c = std::make_shared<MapValidityChecker>(setup.robot, setup.scene->X_WB, map.grid(), q);
  c->setMotionCertificates(setup.motion_certificates);
  return c;
}

int RunSession::threadCount() const {
  return resolveThreads(setup.threads);
}

std::vector<double> RunSession::predictGains(const std::vector<VecX>& qs) const {
  std::vector<double> gains(qs.size(), 0.0);
  const auto& grid = map.grid();
  parallelFor(qs.size(), [&](std::size_t i) {
    gains[i] = predictor.predict(grid, qs[i]);
  });
  return gains;
}

namespace baseline {

Finished runIterations(RunSession& s, const Iteration& iteration) {
  const long long max_iterations = s.p().getInt("max_iterations");
  s.sense(0.0);
  for (s.step = 1; s.step <= max_iterations; ++s.step) {
    if (s.canceled()) return s.finish(StopReason::kCanceled);
    const std::shared_ptr<const MapValidityChecker> checker = s.checker();
    VecX q0;
    if (!planningRoot(s, *checker, q0)) {
      return s.finish(s.step == 1 ? StopReason::kNoValidStart : StopReason::kFailed,
                      "the current configuration is in collision with the map");
    }
    if (std::optional<Finished> finished = iteration(checker, q0)) return *std::move(finished);
  }
  return s.finish(StopReason::kMaxIterations);
}

std::vector<std::size_t> byDecreasing(const std::vector<double>& score) {
  std::vector<std::size_t> order(score.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return score[a] > score[b];
  });
  return order;
}

std::shared_ptr<const cost::EdgeCost> edCost(const RunSession& s) {
  return cost::makeCost("ed", s.setup.robot, ParamSet(cost::costParams("ed")));
}

std::vector<VecX> connect(RunSession& s, const std::shared_ptr<const MapValidityChecker>& checker,
                          const VecX& from, const VecX& to) {
  if (checker->isMotionValid(from, to)) return {from, to};
  planning::PlannerSettings settings;
  settings.step = s.p().getDouble("step");
  settings.iterations = s.p().getInt("plan_iterations");
  const auto& model = *s.setup.robot;
  auto planner = planning::makePlanner("rrt", checker, edCost(s), model.lowerLimits(),
                                       model.upperLimits(), settings);
  const planning::PlanResult r = planner->solve(from, to, s.rng, s.cancel);
  if (!r.found()) return {};
  std::vector<VecX> path = r.path;
  if ((path.back() - to).norm() > 1e-12) {
    if (!checker->isMotionValid(path.back(), to)) return {};
    path.push_back(to);
  }
  return path;
}

std::vector<VecX> sampleValid(RunSession& s, const MapValidityChecker& checker, std::size_t n,
                              std::size_t attempts) {
  const VecX& lo = s.setup.robot->lowerLimits();
  const VecX& hi = s.setup.robot->upperLimits();
  std::vector<VecX> out;
  VecX x(lo.size());
  for (std::size_t a = 0; a < attempts && out.size() < n; ++a) {
    for (Eigen::Index j = 0; j < x.size(); ++j) x[j] = s.rng.uniform(lo[j], hi[j]);
    if (checker.isValid(x)) out.push_back(x);
  }
  return out;
}

bool planningRoot(const RunSession& s, const MapValidityChecker& checker, VecX& root) {
  if (checker.isValid(s.q)) {
    root = s.q;
    return true;
  }
  if (s.target.size() == s.q.size() && (s.target - s.q).norm() <= 0.05 &&
      checker.isValid(s.target)) {
    root = s.target;
    return true;
  }
  const VecX projected =
      s.q.cwiseMax(s.setup.robot->lowerLimits()).cwiseMin(s.setup.robot->upperLimits());
  if (checker.isValid(projected)) {
    root = projected;
    return true;
  }
  return false;
}

double pathLength(const std::vector<VecX>& path) {
  double len = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) len += (path[i] - path[i - 1]).norm();
  return len;
}

std::optional<StopReason> move(RunSession& s, const std::vector<VecX>& path, double predicted_gain,
                               double predicted_cost, double utility, int tree_size) {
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
  plan.step = s.step;
  plan.path = merged;
  plan.predicted_gain = predicted_gain;
  plan.predicted_cost = predicted_cost;
  plan.utility = utility;
  plan.tree_size = tree_size;
  s.emit(plan);
  const std::optional<StopReason> stop = s.executeAndSense(merged, predicted_gain);
  ++s.completed_steps;
  s.target = merged.back();
  return stop;
}

}  // namespace baseline

}  // namespace tauex::exploration
