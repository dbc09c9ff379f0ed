#pragma once

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "tauex/core/cancel.hpp"
#include "tauex/core/events.hpp"
#include "tauex/core/parallel.hpp"
#include "tauex/core/random.hpp"
#include "tauex/map/occupancy_map.hpp"
#include "tauex/sensor/gain_predictor.hpp"
#include "tauex/sensor/range_sensor.hpp"
#include "tauex/sensor/scene_ray_caster.hpp"
#include "tauex/session/map_validity_checker.hpp"
#include "tauex/session/run_setup.hpp"

namespace tauex::session {

/// The step loop every exploration algorithm of one run runs on: the map the robot builds, the
/// simulated sensor over the ground-truth scene, the gain predictor, the run's seeded RNG, the
/// clock and energy so far, and the plan-move-sense step that executes a path in simulation
/// (true energy from the computed-torque controller), stops it mid-path at a budget or
/// cancellation, senses on the way and emits RobotMoved, EnergySpent and ScanApplied.
/// Algorithm 5 (exploration::Explorer), the baselines (rf, mer, set) and COV
/// (coverage::CovExplorer) run on it, so they emit the same events and summaries. Reads the
/// parameters "resolution", "speed", "sense_step", "max_iterations" and, when the algorithm
/// declares it, "gain_stride" (else sensor::kDefaultGainStride). Starts at scene.start, or at
/// the robot's home when the scene gives none. Its state changes only through sense, execute
/// and finish. One per run; not thread-safe.
class RunSession {
 public:
  explicit RunSession(RunSetup setup);
  RunSession(const RunSession&) = delete;
  RunSession& operator=(const RunSession&) = delete;

  /// Where the events go and what is polled for cancellation; before the run.
  void bind(EventSink& sink, const CancelToken* cancel);

  const RunSetup& setup() const { return setup_; }
  const robot::RobotModel& robot() const { return *setup_.robot; }
  const ParamSet& p() const { return setup_.request.params; }
  const map::OccupancyMap& map() const { return map_; }
  const std::shared_ptr<const sensor::SceneRayCaster>& world() const { return world_; }
  const sensor::RangeSensor& sensor() const { return sensor_; }
  const sensor::GainPredictor& predictor() const { return predictor_; }
  Rng& rng() { return rng_; }
  const CancelToken* cancel() const { return cancel_; }
  bool canceled() const { return cancel_ != nullptr && cancel_->canceled(); }
  /// Index of the current iteration (plan-move-sense; 0: the first sensing).
  int step() const { return step_; }
  /// The current configuration [rad].
  const VecX& q() const { return q_; }
  /// The algorithm's own figures, for Finished::metrics.
  void setMetrics(std::map<std::string, double> metrics) { metrics_ = std::move(metrics); }
  void emit(const Event& e) const { sink_->onEvent(e); }

  /// Senses at the current configuration, integrates the scan, emits ScanApplied.
  void sense(double predicted_gain);
  /// Integrates a scan taken elsewhere into the map (no event, not counted as a sensing).
  void integrate(const map::Scan& scan) { map_.integrateScan(scan); }
  /// Emits and returns the Finished event (with the metrics).
  Finished finish(StopReason reason, const std::string& message = "");
  /// Executes `path` (path[0] ≈ q) in simulation, sensing at every vertex after the first (and
  /// every sense_step of travel) and where a budget or cancellation stops it mid-path. Emits,
  /// per stretch of motion up to a sensing point: RobotMoved, EnergySpent, ScanApplied (the last
  /// one carries predicted_gain). Returns the stop reason (kEnergyBudget, kTimeBudget,
  /// kCanceled) or std::nullopt when the path was executed to its end. On several threads
  /// (threadCount() > 1, setSensingDuringMotion), the scans due during the motion are taken and
  /// integrated on a second thread while the motion is still being simulated: each depends only
  /// on the configuration reached and on the scans before it, so the map and every event are
  /// the same.
  std::optional<StopReason> executeAndSense(const std::vector<VecX>& path, double predicted_gain);
  /// Whether executeAndSense senses during the motion on several threads (default on),
  /// process-wide.
  static void setSensingDuringMotion(bool on);
  /// Whether a scan taken on the run's own thread (where the robot stands, at the end of a
  /// motion) reads and marches its rays on threadCount() threads (default on), process-wide:
  /// the map and every event are the same.
  static void setScansOnThreads(bool on);
  /// One iteration's move: emits `plan` (its step set to this one), executes and senses its
  /// path, counts the step as completed and records the path's end as the planned target.
  std::optional<StopReason> execute(PlanChosen plan);

  /// One iteration from `q0`, the planning root (valid for `checker`, the map's checker at the
  /// start of the iteration): std::nullopt to go on with the next iteration, or the Finished
  /// event of finish(...) to end the run.
  using Iteration = std::function<std::optional<Finished>(
      const std::shared_ptr<const MapValidityChecker>& checker, const VecX& q0)>;
  /// The loop of Algorithm 5 and the baselines: the first sensing where the robot stands, then
  /// iterations step = 1 .. "max_iterations", each after a cancellation check and from the
  /// planning root; when they are used up, kMaxIterations. The planning root is q when it is
  /// valid in checker(); else (the controller's tracking error left the arm touching a blocked
  /// cell or a hair past a joint limit its path touched) the end of the last planned path when
  /// it is valid and within 0.05 rad of q — executions start from their path's first vertex, so
  /// the error does not accumulate; else q projected onto the joint limits when that is valid.
  /// None valid: kNoValidStart in the first iteration, kFailed later. Returns the Finished event
  /// (also emitted).
  Finished runIterations(const Iteration& iteration);
  /// COV's single iteration: the first sensing where the robot stands, then step 1.
  void beginSingleStep();

  /// Validity in the current map (unknown blocks), self-filtered at the current configuration q
  /// (MapValidityChecker: occupied cells meeting the arm where it stands are free); a new
  /// snapshot each call.
  std::shared_ptr<MapValidityChecker> checker() const;
  /// Threads for scoring (setup.threads, 0: all cores), in [1, 64].
  int threadCount() const;
  /// Calls f(i) for i in [0, n) on threadCount() threads (tauex::parallelFor, chunks of 16);
  /// f must only write its own slot.
  template <typename F>
  void parallelFor(std::size_t n, F&& f) const {
    tauex::parallelFor(n, threadCount(), std::forward<F>(f), 16);
  }
  /// Predicted gain v [m³] of each configuration in the current map (independent of threads).
  std::vector<double> predictGains(const std::vector<VecX>& qs) const;

 private:
  /// What sense() emits beyond the clock: the scan's changes and the volumes after it.
  struct Sensed {
    std::vector<VoxelChange> changes;
    MapVolumes volumes;
    double obtained_gain = 0.0;
  };
  /// Takes the scan at q and integrates it, reading and marching its rays on `threads`.
  Sensed takeScan(const VecX& q, int threads);
  /// Emits ScanApplied for `sensed`, at the current step, time and energy.
  void emitScan(Sensed sensed, double predicted_gain);
  bool planningRoot(const MapValidityChecker& checker, VecX& root) const;

  RunSetup setup_;
  map::OccupancyMap map_;
  std::shared_ptr<const sensor::SceneRayCaster> world_;
  sensor::RangeSensor sensor_;
  sensor::GainPredictor predictor_;
  Rng rng_;
  EventSink* sink_ = nullptr;
  const CancelToken* cancel_ = nullptr;
  int step_ = 0;
  int completed_steps_ = 0;        // iterations that chose and executed a path
  double t_ = 0.0;                 // simulated time [s]
  double energy_ = 0.0;            // true energy so far [N²·m²·s]
  VecX q_;                         // current configuration [rad]
  VecX target_;                    // end of the last planned path [rad] (empty before the first)
  double max_torque_ratio_ = 0.0;  // max of the emitted EnergySpent::torque_ratio
  int scans_ = 0;                  // scans integrated so far
  std::map<std::string, double> metrics_;
};

}  // namespace tauex::session
