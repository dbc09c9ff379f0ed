#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "tauex/core/params.hpp"
#include "tauex/cost/cost.hpp"
#include "tauex/robot/robot_model.hpp"

namespace tauex::cost {

/// How a path is executed in simulation.
struct ExecutionOptions {
  /// Wanted average joint speed [rad/s] of the cubic-spline reference: T = length / speed.
  /// Used when `duration` is 0.
  double speed = 0.8;
  /// Duration T [s] of the reference; > 0 overrides `speed` (needed for a zero-length path).
  double duration = 0.0;
  /// Controller sample rate [Hz]; the torque is held constant between samples.
  double control_rate = 1000.0;
  /// Controller gains of the composite law τ = ID(q, q̇, q̈_ref + Kp e + Kd ė + Ki ∫e). The
  /// defaults place the three error poles at −20 rad/s: Kp = 3ω², Kd = 3ω, Ki = ω³.
  double kp = 1200.0;  ///< [1/s²]
  double kd = 60.0;    ///< [1/s]
  double ki = 8000.0;  ///< [1/s³]
  /// Error-controlled integrators of the forward simulation. Runge–Kutta 3 needs 3 dynamics
  /// evaluations a step against Merson's 5 and gives the same energy to ~1e-9 here.
  enum class Integrator { kRungeKutta3, kRungeKuttaMerson };
  Integrator integrator = Integrator::kRungeKutta3;
  /// Integrator relative accuracy (Simbody plant).
  double accuracy = 1e-6;
  /// The plant the controller drives. kSimbody: the Simbody system of record, error-controlled
  /// (`integrator`, `accuracy`), the controller a periodic event writing discrete forces.
  /// kFast: the engine's own forward dynamics (robot::ForwardDynamics: composite-rigid-body mass
  /// matrix, RNEA bias, Cholesky) integrated by Runge–Kutta 4 over each control period with the
  /// torque held, `fast_substeps` steps per period; no event machinery. Same controller, same
  /// energy sum; a unit test holds the two within 1e-4 relative energy and 1e-5 rad.
  enum class Dynamics { kSimbody, kFast };
  Dynamics dynamics = Dynamics::kSimbody;
  /// Runge–Kutta 4 steps per control period of the fast plant (≥ 1).
  int fast_substeps = 1;
  /// Keep every n-th control step in ExecutionResult::samples (0 = keep none; the first and
  /// last steps are always kept when n > 0).
  int record_every = 10;
  /// Called at every control step with the time [s], the configuration [rad] and the energy
  /// spent so far [N²·m²·s]; returning false stops the execution after that step.
  std::function<bool(double t, const VecX& q, double energy_so_far)> on_step;
  /// Called at every control step, before on_step, with the time [s] and the joint torques
  /// [N·m] computed there and held from t on (the torques whose squares the energy sums).
  std::function<void(double t, const VecX& tau)> on_torque;
};

/// One recorded control step of an execution.
struct ExecutionSample {
  double t = 0.0;  ///< [s]
  VecX q;          ///< configuration [rad], size dof()
  VecX q_ref;      ///< reference configuration [rad]
  VecX tau;        ///< joint torques held from t on [N·m]
};

/// What a simulated execution did.
struct ExecutionResult {
  double energy = 0.0;              ///< J = ∫τᵀτ dt = Σ τ_kᵀτ_k h [N²·m²·s]
  double duration = 0.0;            ///< reference duration T [s]
  double end_time = 0.0;            ///< simulated time reached [s] (< duration if stopped early)
  bool stopped = false;             ///< stopped early by on_step
  double max_tracking_error = 0.0;  ///< max over control steps of max_j |q_ref,j − q_j| [rad]
  VecX max_torque;                  ///< max |τ_j| per joint [N·m], size dof()
  /// No |τ_j| exceeded the joint's torque limit (torques are never clipped).
  bool admissible = true;
  std::vector<double> vertex_times;      ///< reference time of each path vertex [s]
  std::vector<ExecutionSample> samples;  ///< the executed trajectory, decimated
  VecX final_q;                          ///< configuration at end_time [rad]
};

/// The run parameter that selects the plant: "dynamics", "fast" or "simbody", default `def`.
ParamSpec dynamicsParam(const std::string& def = "fast");

/// The plant called `name` ("fast" or "simbody").
/// \throws tauex::Error (invalid_parameter, "dynamics") for another name.
ExecutionOptions::Dynamics dynamicsByName(const std::string& name);

/// Executes `path` in a forward simulation: a cubic-spline reference through the path (zero
/// velocity at both ends), tracked by the composite inverse-dynamics/PID controller sampled at
/// `control_rate` with zero-order hold, on the plant of options.dynamics: Simbody (by default; a
/// PeriodicEventHandler writing Force::DiscreteForces, integrated at `accuracy`, ≤ 1e-6 by
/// default) or the fast forward dynamics. The robot starts at rest at path[0].
/// \throws tauex::Error (invalid_path) naming the vertex for wrong sizes, non-finite values or
///         joints outside their limits; (invalid_argument) for speed/duration/rate/gains out of
///         range.
ExecutionResult executePath(const robot::RobotModel& model, const std::vector<VecX>& path,
                            const ExecutionOptions& options = {});

/// The reference time of each vertex of `path` [s] in executePath(model, path, options)
/// (ExecutionResult::vertex_times), known before the path is executed.
/// \throws tauex::Error as executePath does for the same arguments.
std::vector<double> referenceVertexTimes(const robot::RobotModel& model,
                                         const std::vector<VecX>& path,
                                         const ExecutionOptions& options);

/// The true energy as an edge cost ("energy"): each edge executed alone, from rest to rest, by
/// executePath. Slow (a simulation per edge); asymmetric. Thread-safe.
class EnergyCost final : public EdgeCost {
 public:
  EnergyCost(std::shared_ptr<const robot::RobotModel> model, ExecutionOptions options = {});
  std::string name() const override { return "energy"; }
  double edgeCost(const VecX& from, const VecX& to) const override;
  bool symmetric() const override { return false; }

 private:
  std::shared_ptr<const robot::RobotModel> model_;
  ExecutionOptions options_;
};

}  // namespace tauex::cost
