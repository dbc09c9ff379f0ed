#include "tauex/cost/energy.hpp"

#include <Simbody.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <utility>

#include "tauex/core/error.hpp"
#include "tauex/robot/forward_dynamics.hpp"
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
  TAUEX_CHECK(o.fast_substeps >= 1, ErrorCode::kInvalidArgument, "fast_substeps", "must be ≥ 1");
}

// The sampled controller: everything one execution accumulates, whichever plant it drives.
struct ControlLoop {
  const robot::RobotModel* model = nullptr;
  const robot::Rnea* rnea = nullptr;
  const trajectory::CubicSplineTrajectory* reference = nullptr;
  const ExecutionOptions* options = nullptr;

  VecX integral, tau, q, qd, q_ref, qd_ref, qdd_ref, e, ed, a;
  double t_prev = -1.0;
  long long steps = 0;
  bool stop = false;
  ExecutionResult result;

  void init(const robot::RobotModel& m, const robot::Rnea& r,
            const trajectory::CubicSplineTrajectory& ref, const ExecutionOptions& o,
            const VecX& q0) {
    const int n = m.dof();
    model = &m;
    rnea = &r;
    reference = &ref;
    options = &o;
    integral = VecX::Zero(n);
    tau = VecX::Zero(n);
    q = q0;
    qd = VecX::Zero(n);
    result.duration = ref.duration();
    result.vertex_times = ref.vertexTimes();
    result.max_torque = VecX::Zero(n);
  }

  // One control step at time t in state (q_now, qd_now): account the energy of the torque held
  // since the previous step, then compute the next torque into `tau`. False if t was seen.
  template <typename Q, typename Qd>
  bool step(double t, const Q& q_now, const Qd& qd_now) {
    if (t <= t_prev) return false;  // the same sample time seen twice
    if (t_prev >= 0.0) {
      result.energy += tau.squaredNorm() * (t - t_prev);
      integral += (q_ref - q) * (t - t_prev);
    }
    q = q_now;
    qd = qd_now;
    reference->evaluate(t, q_ref, qd_ref, qdd_ref);
    e = q_ref - q;
    ed = qd_ref - qd;
    a = qdd_ref + options->kp * e + options->kd * ed + options->ki * integral;
    rnea->linkRotations(q, rotations);
    rnea->inverseDynamics(rotations, qd, a, tau_scratch);
    tau = tau_scratch;
    result.max_tracking_error = std::max(result.max_tracking_error, e.cwiseAbs().maxCoeff());
    result.max_torque = result.max_torque.cwiseMax(tau.cwiseAbs());
    t_prev = t;
    if (options->record_every > 0 && steps % options->record_every == 0) record(t);
    ++steps;
    if (options->on_torque) options->on_torque(t, tau);
    if (options->on_step && !options->on_step(t, q, result.energy)) stop = true;
    return true;
  }

  void record(double t) { result.samples.push_back({t, q, q_ref, tau}); }

  void finish(double t_end) {
    if (t_end > t_prev) result.energy += tau.squaredNorm() * (t_end - t_prev);
    if (options->record_every > 0 && (result.samples.empty() || result.samples.back().t < t_prev)) {
      record(t_prev);
    }
    result.end_time = t_end;
    result.stopped = stop;
    result.admissible = (result.max_torque.array() <= model->torqueLimits().array()).all();
  }

  robot::JointVec tau_scratch;
  robot::Rnea::Rotations rotations;  // the links' rotations at q, for the plant's next step
};

class ControllerEvent : public SimTK::PeriodicEventHandler {
 public:
  ControllerEvent(ControlLoop* loop, SimTK::Force::DiscreteForces* discrete, double interval)
      : SimTK::PeriodicEventHandler(interval), loop_(loop), discrete_(discrete) {}
  void handleEvent(SimTK::State& state, SimTK::Real /*accuracy*/,
                   bool& should_terminate) const override {
    apply(*loop_, *discrete_, state);
    if (loop_->stop) should_terminate = true;
  }

  // Samples the controller in `s` and holds its torque in the discrete forces.
  static void apply(ControlLoop& loop, SimTK::Force::DiscreteForces& discrete, SimTK::State& s) {
    const int n = loop.model->dof();
    robot::JointVec q(n), qd(n);
    for (int k = 0; k < n; ++k) {
      q[k] = s.getQ()[k];
      qd[k] = s.getU()[k];
    }
    if (!loop.step(s.getTime(), q, qd)) return;
    SimTK::Vector f(n);
    for (int k = 0; k < n; ++k) f[k] = loop.tau[k];
    discrete.setAllMobilityForces(s, f);
  }

 private:
  ControlLoop* loop_;
  SimTK::Force::DiscreteForces* discrete_;
};

// The Simbody plant: error-controlled integration, the controller as a periodic event.
void simulateSimbody(const robot::RobotModel& model, const std::vector<VecX>& path,
                     const ExecutionOptions& options, ControlLoop& loop) {
  const int n = model.dof();
  const double h = 1.0 / options.control_rate;
  robot::SimbodyModel sim(model);
  SimTK::Force::DiscreteForces discrete(sim.forces(), sim.matter());
  sim.system().addEventHandler(new ControllerEvent(&loop, &discrete, h));  // the system owns it
  sim.realizeTopology();
  SimTK::State& s = sim.state();
  sim.setState(s, path.front(), VecX::Zero(n));
  s.setTime(0.0);
  sim.system().realize(s, SimTK::Stage::Velocity);
  ControllerEvent::apply(loop, discrete, s);

  const double T = loop.reference->duration();
  if (T > 0.0 && !loop.stop) {
    std::unique_ptr<SimTK::Integrator> integrator_ptr;
    if (options.integrator == ExecutionOptions::Integrator::kRungeKuttaMerson) {
      integrator_ptr = std::make_unique<SimTK::RungeKuttaMersonIntegrator>(sim.system());
    } else {
      integrator_ptr = std::make_unique<SimTK::RungeKutta3Integrator>(sim.system());
    }
    SimTK::Integrator& integrator = *integrator_ptr;
    integrator.setAccuracy(options.accuracy);
    integrator.setInitialStepSize(h);
    SimTK::TimeStepper stepper(sim.system(), integrator);
    stepper.initialize(s);
    stepper.stepTo(T);
    const SimTK::State& end = integrator.getState();
    loop.finish(end.getTime());
    VecX qd;
    sim.getState(end, loop.result.final_q, qd);
  } else {
    loop.finish(0.0);
    loop.result.final_q = path.front();
  }
}

// The fast plant: Runge–Kutta 4 over each control period with the torque held, the controller
// sampled at t_k = k·h in between, up to the reference's end T (a shorter last period).
void simulateFast(const robot::RobotModel& model, const std::vector<VecX>& path,
                  const ExecutionOptions& options, ControlLoop& loop) {
  const int n = model.dof();
  const double h = 1.0 / options.control_rate;
  const robot::ForwardDynamics dynamics(model);
  robot::JointVec q = path.front(), qd = robot::JointVec::Zero(n);
  loop.step(0.0, q, qd);
  const double T = loop.reference->duration();
  double t = 0.0;
  for (long long k = 1; t < T && !loop.stop; ++k) {
    const double t_next = std::min(static_cast<double>(k) * h, T);
    // The controller has just sampled this state (t_prev == t): its link rotations hold.
    dynamics.integrate(q, qd, loop.tau, t_next - t, options.fast_substeps,
                       loop.t_prev == t ? &loop.rotations : nullptr);
    t = t_next;
    if (t < T) loop.step(t, q, qd);
  }
  loop.finish(t);
  loop.result.final_q = q;
}

}  // namespace

ParamSpec dynamicsParam(const std::string& def) {
  return ParamSpec::text("dynamics", def, {"fast", "simbody"},
                         "plant of the simulated execution that defines the true energy: fast "
                         "(the engine's forward dynamics, Runge-Kutta 4 per 1 kHz control period) "
                         "or simbody (the reference, error-controlled)");
}

ExecutionOptions::Dynamics dynamicsByName(const std::string& name) {
  if (name == "fast") return ExecutionOptions::Dynamics::kFast;
  if (name == "simbody") return ExecutionOptions::Dynamics::kSimbody;
  throw Error(ErrorCode::kInvalidParameter, "dynamics",
              "'" + name + "' is not a plant (fast or simbody)");
}

namespace {

// The reference executePath tracks, after checking what it is given.
trajectory::CubicSplineTrajectory checkedReference(const robot::RobotModel& model,
                                                   const std::vector<VecX>& path,
                                                   const ExecutionOptions& options) {
  checkOptions(options);
  TAUEX_CHECK(!path.empty(), ErrorCode::kInvalidPath, "path", "the path is empty");
  for (std::size_t k = 0; k < path.size(); ++k) {
    model.checkConfiguration(path[k], "path[" + std::to_string(k) + "]", ErrorCode::kInvalidPath);
  }
  return options.duration > 0.0
             ? trajectory::CubicSplineTrajectory::withDuration(path, options.duration)
             : trajectory::CubicSplineTrajectory::withAverageSpeed(path, options.speed);
}

}  // namespace

std::vector<double> referenceVertexTimes(const robot::RobotModel& model,
                                         const std::vector<VecX>& path,
                                         const ExecutionOptions& options) {
  return checkedReference(model, path, options).vertexTimes();
}

ExecutionResult executePath(const robot::RobotModel& model, const std::vector<VecX>& path,
                            const ExecutionOptions& options) {
  const trajectory::CubicSplineTrajectory reference = checkedReference(model, path, options);
  const robot::Rnea rnea(model);
  ControlLoop loop;
  loop.init(model, rnea, reference, options, path.front());
  if (options.dynamics == ExecutionOptions::Dynamics::kFast) {
    simulateFast(model, path, options, loop);
  } else {
    simulateSimbody(model, path, options, loop);
  }
  return std::move(loop.result);
}

EnergyCost::EnergyCost(std::shared_ptr<const robot::RobotModel> model, ExecutionOptions options)
    : model_(std::move(model)), options_(std::move(options)) {
  checkOptions(options_);
  TAUEX_CHECK(options_.duration > 0.0 || options_.speed > 0.0, ErrorCode::kInvalidParameter,
              "speed", "must be positive");
  options_.record_every = 0;
  options_.on_step = nullptr;
  options_.on_torque = nullptr;
}

double EnergyCost::edgeCost(const VecX& from, const VecX& to) const {
  return executePath(*model_, {from, to}, options_).energy;
}

}  // namespace tauex::cost
