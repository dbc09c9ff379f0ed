#include "tauex/cost/energy.hpp"

#include <Simbody.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <utility>

#include "tauex/core/error.hpp"
#include "tauex/robot/rnea.hpp"
#include "tauex/robot/simbody_model.hpp"
#include "tauex/trajectory/cubic_spline.hpp"

namespace tauex::cost {
namespace {

void checkOptions(const ExecutionOptions& o) {
  const auto positive = [](double v) {
    return std::isfinite(v) && v > 0.0;
  };
  const auto non_negative = [](double v) {
    return std::isfinite(v) && v >= 0.0;
  };
  TAUEX_CHECK(non_negative(o.duration), ErrorCode::kInvalidArgument, "duration", "must be ≥ 0 [s]");
  if (o.duration == 0.0) {
    TAUEX_CHECK(positive(o.speed), ErrorCode::kInvalidArgument, "speed",
                "the average joint speed must be positive [rad/s]");
  }
  TAUEX_CHECK(positive(o.control_rate), ErrorCode::kInvalidArgument, "control_rate",
              "must be positive [Hz]");
  TAUEX_CHECK(non_negative(o.kp), ErrorCode::kInvalidArgument, "kp", "must be ≥ 0");
  TAUEX_CHECK(non_negative(o.kd), ErrorCode::kInvalidArgument, "kd", "must be ≥ 0");
  TAUEX_CHECK(non_negative(o.ki), ErrorCode::kInvalidArgument, "ki", "must be ≥ 0");
  TAUEX_CHECK(positive(o.accuracy) && o.accuracy < 1.0, ErrorCode::kInvalidArgument, "accuracy",
              "must be in (0, 1)");
  TAUEX_CHECK(o.record_every >= 0, ErrorCode::kInvalidArgument, "record_every", "must be ≥ 0");
}

// The sampled controller: everything one execution accumulates.
struct ControlLoop {
  const robot::RobotModel* model = nullptr;
  const robot::Rnea* rnea = nullptr;
  const trajectory::CubicSplineTrajectory* reference = nullptr;
  const ExecutionOptions* options = nullptr;
  SimTK::Force::DiscreteForces* discrete = nullptr;
  double h = 0.0;

  VecX integral, tau, q, qd, q_ref, qd_ref, qdd_ref;
  double t_prev = -1.0;
  long long steps = 0;
  bool stop = false;
  ExecutionResult result;

  // One control step at the state's time: account the energy of the torque held since the
  // previous step, then compute and apply the next torque.
  void step(SimTK::State& s) {
    const double t = s.getTime();
    if (t <= t_prev) return;  // the same sample time seen twice
    const int n = model->dof();
    if (t_prev >= 0.0) {
      result.energy += tau.squaredNorm() * (t - t_prev);
      integral += (q_ref - q) * (t - t_prev);
    }
    for (int k = 0; k < n; ++k) {
      q[k] = s.getQ()[k];
      qd[k] = s.getU()[k];
    }
    reference->evaluate(t, q_ref, qd_ref, qdd_ref);
    const VecX e = q_ref - q;
    const VecX ed = qd_ref - qd;
    const VecX a = qdd_ref + options->kp * e + options->kd * ed + options->ki * integral;
    tau = rnea->inverseDynamics(q, qd, a);
    result.max_tracking_error = std::max(result.max_tracking_error, e.cwiseAbs().maxCoeff());
    result.max_torque = result.max_torque.cwiseMax(tau.cwiseAbs());
    SimTK::Vector f(n);
    for (int k = 0; k < n; ++k) f[k] = tau[k];
    discrete->setAllMobilityForces(s, f);
    t_prev = t;
    if (options->record_every > 0 && steps % options->record_every == 0) record(t);
    ++steps;
    if (options->on_step && !options->on_step(t, q, result.energy)) stop = true;
  }

  void record(double t) { result.samples.push_back({t, q, q_ref, tau}); }

  void finish(double t_end) {
    if (t_end > t_prev) result.energy += tau.squaredNorm() * (t_end - t_prev);
    if (options->record_every > 0 && (result.samples.empty() || result.samples.back().t < t_prev)) {
      record(t_prev);
    }
  }
};

class ControllerEvent : public SimTK::PeriodicEventHandler {
 public:
  ControllerEvent(ControlLoop* loop, double interval)
      : SimTK::PeriodicEventHandler(interval), loop_(loop) {}
  void handleEvent(SimTK::State& state, SimTK::Real /*accuracy*/,
                   bool& should_terminate) const override {
    loop_->step(state);
    if (loop_->stop) should_terminate = true;
  }

 private:
  ControlLoop* loop_;
};

}  // namespace

ExecutionResult executePath(const robot::RobotModel& model, const std::vector<VecX>& path,
                            const ExecutionOptions& options) {
  checkOptions(options);
  TAUEX_CHECK(!path.empty(), ErrorCode::kInvalidPath, "path", "the path is empty");
  for (std::size_t k = 0; k < path.size(); ++k) {
    model.checkConfiguration(path[k], "path[" + std::to_string(k) + "]", ErrorCode::kInvalidPath);
  }
  const trajectory::CubicSplineTrajectory reference =
      options.duration > 0.0
          ? trajectory::CubicSplineTrajectory::withDuration(path, options.duration)
          : trajectory::CubicSplineTrajectory::withAverageSpeed(path, options.speed);
  const robot::Rnea rnea(model);
  const int n = model.dof();

  ControlLoop loop;
  loop.model = &model;
  loop.rnea = &rnea;
  loop.reference = &reference;
  loop.options = &options;
  loop.h = 1.0 / options.control_rate;
  loop.integral = VecX::Zero(n);
  loop.tau = VecX::Zero(n);
  loop.q = path.front();
  loop.qd = VecX::Zero(n);
  loop.result.duration = reference.duration();
  loop.result.vertex_times = reference.vertexTimes();
  loop.result.max_torque = VecX::Zero(n);

  robot::SimbodyModel sim(model);
  SimTK::Force::DiscreteForces discrete(sim.forces(), sim.matter());
  loop.discrete = &discrete;
  sim.system().addEventHandler(new ControllerEvent(&loop, loop.h));  // the system owns it
  sim.realizeTopology();
  SimTK::State& s = sim.state();
  sim.setState(s, path.front(), VecX::Zero(n));
  s.setTime(0.0);
  sim.system().realize(s, SimTK::Stage::Velocity);
  loop.step(s);

  const double T = reference.duration();
  if (T > 0.0 && !loop.stop) {
    std::unique_ptr<SimTK::Integrator> integrator_ptr;
    if (options.integrator == ExecutionOptions::Integrator::kRungeKuttaMerson) {
      integrator_ptr = std::make_unique<SimTK::RungeKuttaMersonIntegrator>(sim.system());
    } else {
      integrator_ptr = std::make_unique<SimTK::RungeKutta3Integrator>(sim.system());
    }
    SimTK::Integrator& integrator = *integrator_ptr;
    integrator.setAccuracy(options.accuracy);
    integrator.setInitialStepSize(loop.h);
    SimTK::TimeStepper stepper(sim.system(), integrator);
    stepper.initialize(s);
    stepper.stepTo(T);
    const SimTK::State& end = integrator.getState();
    loop.finish(end.getTime());
    loop.result.end_time = end.getTime();
    VecX qd;
    sim.getState(end, loop.result.final_q, qd);
  } else {
    loop.finish(0.0);
    loop.result.final_q = path.front();
  }
  loop.result.stopped = loop.stop;
  loop.result.admissible = (loop.result.max_torque.array() <= model.torqueLimits().array()).all();
  return std::move(loop.result);
}

EnergyCost::EnergyCost(std::shared_ptr<const robot::RobotModel> model, ExecutionOptions options)
    : model_(std::move(model)), options_(std::move(options)) {
  checkOptions(options_);
  TAUEX_CHECK(options_.duration > 0.0 || options_.speed > 0.0, ErrorCode::kInvalidParameter,
              "speed", "must be positive");
  options_.record_every = 0;
  options_.on_step = nullptr;
}

double EnergyCost::edgeCost(const VecX& from, const VecX& to) const {
  return executePath(*model_, {from, to}, options_).energy;
}

}  // namespace tauex::cost
