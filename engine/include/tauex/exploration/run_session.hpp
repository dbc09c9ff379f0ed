#pragma once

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
#include "tauex/exploration/explorer.hpp"
#include "tauex/exploration/map_validity_checker.hpp"
#include "tauex/map/occupancy_map.hpp"
#include "tauex/sensor/gain_predictor.hpp"
#include "tauex/sensor/range_sensor.hpp"
#include "tauex/sensor/scene_ray_caster.hpp"

namespace tauex::exploration {

/// What every exploration algorithm of one run shares: the map the robot builds, the simulated
/// sensor over the ground-truth scene, the gain predictor, the run's seeded RNG, the clock and
/// energy so far, and the plan-move-sense step that executes a path in simulation (true energy
/// from the computed-torque controller), stops it mid-path at a budget or cancellation, senses
/// on the way and emits RobotMoved, EnergySpent and ScanApplied. Algorithm 5 (Explorer), the
/// baselines (rf, mer, set) and COV (coverage::CovExplorer) run on it, so they emit the same
/// events and summaries. Reads the parameters "resolution", "speed", "sense_step" and, when
/// the algorithm declares it, "gain_stride" (else every third ray predicts gain). Starts at
/// scene.start, or at the robot's home when the scene gives none. One per run; not
/// thread-safe.
struct RunSession {
  explicit RunSession(ExplorationSetup s);
  virtual ~RunSession() = default;
  RunSession(const RunSession&) = delete;
  RunSession& operator=(const RunSession&) = delete;

  ExplorationSetup setup;
  map::OccupancyMap map;
  std::shared_ptr<const sensor::SceneRayCaster> world;
  sensor::RangeSensor sensor;
  sensor::GainPredictor predictor;
  Rng rng;

  EventSink* sink = nullptr;
  const CancelToken* cancel = nullptr;
  int step = 0;                   ///< index of the current iteration (plan-move-sense)
  int completed_steps = 0;        ///< iterations that chose and executed a path
  double t = 0.0;                 ///< simulated time [s]
  double energy = 0.0;            ///< true energy so far [N²·m²·s]
  VecX q;                         ///< current configuration [rad]
  VecX target;                    ///< end of the last planned path [rad] (empty before the first)
  double max_torque_ratio = 0.0;  ///< max of the emitted EnergySpent::torque_ratio
  int scans = 0;                  ///< scans integrated so far
  std::map<std::string, double> metrics;  ///< the algorithm's own figures, for Finished::metrics

  const ParamSet& p() const { return setup.request.params; }
  bool canceled() const { return cancel != nullptr && cancel->canceled(); }
  void emit(const Event& e) const { sink->onEvent(e); }

  /// Senses at the current configuration, integrates the scan, emits ScanApplied.
  void sense(double predicted_gain);
  /// Emits and returns the Finished event (with `metrics`).
  Finished finish(StopReason reason, const std::string& message = "");
  /// Executes `path` (path[0] ≈ q) in simulation, sensing at every vertex after the first (and
  /// every sense_step of travel) and where a budget or cancellation stops it mid-path. Emits,
  /// per stretch of motion up to a sensing point: RobotMoved, EnergySpent, ScanApplied (the last
  /// one carries predicted_gain). Returns the stop reason (kEnergyBudget, kTimeBudget,
  /// kCanceled) or std::nullopt when the path was executed to its end.
  std::optional<StopReason> executeAndSense(const std::vector<VecX>& path, double predicted_gain);

  /// Validity in the current map (unknown blocks), self-filtered at the current configuration q
  /// (MapValidityChecker: occupied cells meeting the arm where it stands are free); a new
  /// snapshot each call.
  std::shared_ptr<MapValidityChecker> checker() const;
  /// Threads for scoring (setup.threads, 0: all cores), in [1, 64].
  int threadCount() const;
  /// Calls f(i) for i in [0, n) on threadCount() threads (tauex::parallelFor, chunks of 16);
  /// f must only write its own slot.
  template <typename F>
  void parallelFor(std::size_t n, F&& f) const;
  /// Predicted gain v [m³] of each configuration in the current map (independent of threads).
  std::vector<double> predictGains(const std::vector<VecX>& qs) const;
};

template <typename F>
void RunSession::parallelFor(std::size_t n, F&& f) const {
  tauex::parallelFor(n, threadCount(), std::forward<F>(f), 16);
}

}  // namespace tauex::exploration
