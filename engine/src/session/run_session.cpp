#include "tauex/session/run_session.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>

#include "tauex/core/error.hpp"
#include "tauex/cost/energy.hpp"

namespace tauex::session {
namespace {

sensor::GainOptions gainOptions(const RunSetup& s) {
  const ParamSet& p = s.request.params;
  return sensor::stridedGainOptions(s.robot->sensor(),
                                    p.has("gain_stride") ? static_cast<int>(p.getInt("gain_stride"))
                                                         : sensor::kDefaultGainStride);
}

// RunSession::setSensingDuringMotion, RunSession::setScansOnThreads.
std::atomic<bool> g_sense_during_motion{true};
std::atomic<bool> g_scans_on_threads{true};

// The scans due during a motion, handed from the thread simulating it to the thread taking
// them, in order.
class ScanQueue {
 public:
  // Another configuration to sense at (sample `index` of the motion).
  void push(std::size_t index, const VecX& q) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      pending_.push_back({index, q});
    }
    ready_.notify_one();
  }
  // No more configurations will come.
  void close() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      closed_ = true;
    }
    ready_.notify_one();
  }
  // The next configuration, or false once closed and drained.
  bool pop(std::size_t& index, VecX& q) {
    std::unique_lock<std::mutex> lock(mutex_);
    ready_.wait(lock, [&] {
      return closed_ || !pending_.empty();
    });
    if (pending_.empty()) return false;
    index = pending_.front().first;
    q = std::move(pending_.front().second);
    pending_.pop_front();
    return true;
  }

 private:
  std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<std::pair<std::size_t, VecX>> pending_;
  bool closed_ = false;
};

}  // namespace

RunSetup checkedSetup(RunSetup setup, const std::string& runner) {
  TAUEX_CHECK(setup.robot != nullptr && setup.scene != nullptr, ErrorCode::kInvalidArgument,
              "setup", "robot and scene are required");
  TAUEX_CHECK(setup.request.kind == "exploration", ErrorCode::kInvalidScenario, "kind",
              runner + " runs exploration requests");
  TAUEX_CHECK(setup.scene->robot == setup.robot->id(), ErrorCode::kInvalidScenario, "robot",
              "scene '" + setup.scene->id + "' is made for robot '" + setup.scene->robot + "'");
  return setup;
}

void RunSession::setSensingDuringMotion(bool on) {
  g_sense_during_motion.store(on);
}

void RunSession::setScansOnThreads(bool on) {
  g_scans_on_threads.store(on);
}

RunSession::RunSession(RunSetup s)
    : setup_(std::move(s)),
      map_(sensor::mapConfigFor(*setup_.scene, setup_.request.params.getDouble("resolution"))),
      world_(std::make_shared<sensor::SceneRayCaster>(*setup_.scene)),
      sensor_(setup_.robot, world_, setup_.scene->X_WB),
      predictor_(setup_.robot, setup_.scene->X_WB, gainOptions(setup_)),
      rng_(setup_.request.seed) {
  q_ = setup_.scene->startOr(setup_.robot->home());
}

void RunSession::sense(double predicted_gain) {
  emitScan(takeScan(q_, g_scans_on_threads.load(std::memory_order_relaxed) ? threadCount() : 1),
           predicted_gain);
}

RunSession::Sensed RunSession::takeScan(const VecX& q, int threads) {
  const double explored_before = map_.volumes().explored;
  Sensed out;
  out.changes = map_.integrateScan(sensor_.scan(q, nullptr, threads), threads);
  ++scans_;
  out.volumes = map_.volumes();
  out.obtained_gain = out.volumes.explored - explored_before;
  return out;
}

void RunSession::emitScan(Sensed sensed, double predicted_gain) {
  ScanApplied e;
  e.step = step_;
  e.t = t_;
  e.changes = std::move(sensed.changes);
  e.volumes = sensed.volumes;
  e.predicted_gain = predicted_gain;
  e.obtained_gain = sensed.obtained_gain;
  e.energy = energy_;
  emit(e);
}

Finished RunSession::finish(StopReason reason, const std::string& message) {
  Finished f;
  f.reason = reason;
  f.steps = completed_steps_;
  f.t = t_;
  f.energy = energy_;
  f.volumes = map_.volumes();
  f.message = message;
  f.max_torque_ratio = max_torque_ratio_;
  f.scans = scans_;
  f.metrics = metrics_;
  emit(f);
  return f;
}

std::optional<StopReason> RunSession::executeAndSense(const std::vector<VecX>& path,
                                                      double predicted_gain) {
  const Budget& budget = setup_.request.budget;
  const double t0 = t_, e0 = energy_;
  struct Sample {
    double t;  // since the start of this path [s]
    VecX q;
    double energy;        // spent on this path so far
    double torque_ratio;  // max_i |τ_i| / limit_i of the torque computed at t
  };
  const VecX& limits = setup_.robot->torqueLimits();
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
  // Sensing times along the reference: every sense_step of travel and every vertex.
  const std::vector<double> vertex_times = cost::referenceVertexTimes(*setup_.robot, path, opt);
  const double sense_step = p().getDouble("sense_step");
  std::vector<double> sense_times;
  for (std::size_t k = 1; k < vertex_times.size() && k < path.size(); ++k) {
    const double ta = vertex_times[k - 1], tb = vertex_times[k];
    const double len = (path[k] - path[k - 1]).norm();
    if (sense_step > 0 && len > sense_step) {
      const int n = static_cast<int>(std::ceil(len / sense_step)) - 1;
      for (int i = 1; i <= n; ++i) sense_times.push_back(ta + (tb - ta) * i / (n + 1));
    }
    sense_times.push_back(tb);
  }
  // A sample is due for sensing when it reaches the next sensing times.
  const auto due = [&](std::size_t& next, double t) {
    bool reached = false;
    while (next < sense_times.size() && sense_times[next] <= t + 1e-9) {
      reached = true;
      ++next;
    }
    return reached;
  };

  // Sensing during the motion: the samples due as they are simulated go to `ahead`.
  const bool during = threadCount() > 1 && g_sense_during_motion.load(std::memory_order_relaxed);
  ScanQueue ahead;
  std::size_t ahead_next = 0;
  opt.on_step = [&](double ts, const VecX& qs, double es) {
    samples.push_back({ts, qs, es, torque_ratio});
    if (during && due(ahead_next, ts)) ahead.push(samples.size() - 1, qs);
    if (e0 + es >= budget.energy_max) {
      stop = StopReason::kEnergyBudget;
      return false;
    }
    if (t0 + ts >= budget.time_max) {
      stop = StopReason::kTimeBudget;
      return false;
    }
    if (canceled()) {
      stop = StopReason::kCanceled;
      return false;
    }
    return true;
  };
  cost::ExecutionResult r;
  std::vector<std::pair<std::size_t, Sensed>> sensed;  // (sample, scan) taken during the motion
  std::exception_ptr sensing_error;
  if (!during) {
    r = cost::executePath(*setup_.robot, path, opt);
  } else {
    tauex::parallelFor(2, 2, [&](std::size_t task) {
      if (task == 0) {
        struct Closer {
          ScanQueue& queue;
          ~Closer() { queue.close(); }
        } closer{ahead};
        r = cost::executePath(*setup_.robot, path, opt);
        return;
      }
      std::size_t index = 0;
      VecX q;
      while (ahead.pop(index, q)) {
        try {
          sensed.emplace_back(index, takeScan(q, 1));  // this thread is the scans' own
        } catch (...) {
          sensing_error = std::current_exception();
          return;
        }
      }
    });
  }
  // The controller reports each step before it acts; the state the motion ends in (at
  // end_time, where the last vertex is reached) comes with the result.
  if (samples.empty() || r.end_time > samples.back().t) {
    samples.push_back({r.end_time, r.final_q, r.energy, 0.0});
  }

  // Stream about 50 joint samples per simulated second.
  const double sample_period = 0.02;
  RobotMoved moved;
  double stretch_ratio = 0.0;  // of the control steps since the last sensing
  double last_sample_t = -1.0;
  std::size_t next = 0;
  std::size_t taken = 0;  // scans of `sensed` emitted
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const Sample& s = samples[i];
    const bool last = i + 1 == samples.size();
    q_ = s.q;
    t_ = t0 + s.t;
    energy_ = e0 + s.energy;
    stretch_ratio = std::max(stretch_ratio, s.torque_ratio);
    if (s.t - last_sample_t >= sample_period - 1e-12 || last) {
      moved.t.push_back(t_);
      moved.q.push_back(q_);
      last_sample_t = s.t;
    }
    // An interrupted motion senses where it stopped.
    if (!due(next, s.t) && !(last && stop)) continue;
    if (moved.t.empty() || moved.t.back() != t_) {
      moved.t.push_back(t_);
      moved.q.push_back(q_);
    }
    moved.step = step_;
    emit(moved);
    moved = RobotMoved{};
    EnergySpent spent;
    spent.step = step_;
    spent.t = t_;
    spent.energy = energy_;
    spent.torque_ratio = stretch_ratio;
    max_torque_ratio_ = std::max(max_torque_ratio_, stretch_ratio);
    stretch_ratio = 0.0;
    emit(spent);
    // The prediction was made for the end of the path.
    const double predicted = next >= sense_times.size() ? predicted_gain : 0.0;
    if (taken < sensed.size() && sensed[taken].first == i) {
      emitScan(std::move(sensed[taken++].second), predicted);
    } else {
      if (sensing_error) std::rethrow_exception(sensing_error);
      sense(predicted);
    }
  }
  return stop;
}

std::shared_ptr<MapValidityChecker> RunSession::checker() const {
  auto c = std::make_shared<MapValidityChecker>(setup_.robot, setup_.scene->X_WB, map_.grid(), q_);
  c->setMotionCertificates(setup_.motion_certificates);
  return c;
}

int RunSession::threadCount() const {
  return resolveThreads(setup_.threads);
}

std::vector<double> RunSession::predictGains(const std::vector<VecX>& qs) const {
  std::vector<double> gains(qs.size(), 0.0);
  const auto& grid = map_.grid();
  parallelFor(qs.size(), [&](std::size_t i) {
    gains[i] = predictor_.predict(grid, qs[i]);
  });
  return gains;
}

void RunSession::bind(EventSink& sink, const CancelToken* cancel) {
  sink_ = &sink;
  cancel_ = cancel;
}

std::optional<StopReason> RunSession::execute(PlanChosen plan) {
  plan.step = step_;
  emit(plan);
  const std::optional<StopReason> stop = executeAndSense(plan.path, plan.predicted_gain);
  ++completed_steps_;
  target_ = plan.path.back();
  return stop;
}

Finished RunSession::runIterations(const Iteration& iteration) {
  const long long max_iterations = p().getInt("max_iterations");
  sense(0.0);
  for (step_ = 1; step_ <= max_iterations; ++step_) {
    if (canceled()) return finish(StopReason::kCanceled);
    const std::shared_ptr<const MapValidityChecker> root_checker = checker();
    VecX q0;
    if (!planningRoot(*root_checker, q0)) {
      return finish(step_ == 1 ? StopReason::kNoValidStart : StopReason::kFailed,
                    "the current configuration is in collision with the map");
    }
    if (std::optional<Finished> finished = iteration(root_checker, q0)) {
      return *std::move(finished);
    }
  }
  return finish(StopReason::kMaxIterations);
}

void RunSession::beginSingleStep() {
  sense(0.0);
  step_ = 1;
}

bool RunSession::planningRoot(const MapValidityChecker& checker, VecX& root) const {
  const auto take = [&](const VecX& q) {
    if (!checker.isValid(q)) return false;
    root = q;
    return true;
  };
  return take(q_) ||
         (target_.size() == q_.size() && (target_ - q_).norm() <= 0.05 && take(target_)) ||
         take(q_.cwiseMax(robot().lowerLimits()).cwiseMin(robot().upperLimits()));
}

}  // namespace tauex::session
