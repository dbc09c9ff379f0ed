#pragma once

#include <cstdint>
#include <iosfwd>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "tauex/core/types.hpp"

namespace tauex {

/// State of one map voxel as the stream reports it.
enum class VoxelState : std::uint8_t { kUnknown = 0, kFree = 1, kOccupied = 2 };

/// One voxel whose state changed: its octree key (OctoMap's 16-bit key per axis at the map's
/// finest depth) and its new state.
struct VoxelChange {
  std::uint16_t key[3] = {0, 0, 0};
  VoxelState state = VoxelState::kUnknown;
};

/// Volumes of the map at one instant [m³]. unknown + free + occupied = workspace;
/// explored = initially unknown volume that is no longer unknown.
struct MapVolumes {
  double unknown = 0.0;
  double free = 0.0;
  double occupied = 0.0;
  double explored = 0.0;
};

/// A sensor scan was integrated into the map.
struct ScanApplied {
  int step = 0;
  double t = 0.0;  ///< simulated time [s]
  std::vector<VoxelChange> changes;
  MapVolumes volumes;
  double predicted_gain = 0.0;  ///< gain predicted for this pose [m³] (0 if none)
  double obtained_gain = 0.0;   ///< newly explored volume [m³]
  double energy = 0.0;          ///< energy spent when the scan was taken
};

/// The robot moved: joint samples with their simulated times.
struct RobotMoved {
  int step = 0;
  std::vector<double> t;  ///< [s]
  std::vector<VecX> q;    ///< planning configurations [rad]
};

/// Energy spent so far (true ∫τᵀτ dt of the simulated execution) [J-like units, N²·m²·s],
/// after one stretch of motion (up to a sensing point).
struct EnergySpent {
  int step = 0;
  double t = 0.0;
  double energy = 0.0;
  /// Torque admissibility of the stretch: max over its control steps and the joints of
  /// |τ_i| / limit_i, the true torques of the simulated execution (the ones the energy sums).
  /// > 1: some joint exceeded its torque limit (torques are never clipped).
  double torque_ratio = 0.0;
};

/// The planner chose the next path.
struct PlanChosen {
  int step = 0;
  std::vector<VecX> path;
  double predicted_gain = 0.0;  ///< v_k [m³]
  double predicted_cost = 0.0;  ///< c_k (ISTA or ED of the path)
  double utility = 0.0;         ///< U = v^α c^(α−1)
  int tree_size = 0;
};

/// Why a run ended. Its name (stopReasonName) is what files, the API and the stream carry.
enum class StopReason : std::uint8_t {
  kNoInformativeConfiguration,  ///< "no_informative_configuration": nothing left worth a move
  kEnergyBudget,                ///< "energy_budget": J_max reached
  kTimeBudget,                  ///< "time_budget": T_max reached
  kMaxIterations,               ///< "max_iterations": the iteration limit used up
  kCanceled,                    ///< "canceled"
  kNoValidStart,                ///< "no_valid_start": the start configuration is in collision
  kCompleted,                   ///< "completed": a planned path (COV's) executed to its end
  kFailed,                      ///< "failed": see Finished::message
};

/// The name of a stop reason, e.g. "energy_budget".
const char* stopReasonName(StopReason reason);

/// Writes stopReasonName(reason).
std::ostream& operator<<(std::ostream& out, StopReason reason);

/// Where a run stands, as the server lists it. Its name (runStatusName) is the API's.
enum class RunStatus : std::uint8_t {
  kQueued,       ///< "queued"
  kRunning,      ///< "running"
  kSucceeded,    ///< "succeeded"
  kFailed,       ///< "failed"
  kCanceled,     ///< "canceled"
  kInterrupted,  ///< "interrupted": the server stopped while it ran or waited
};

/// The name of a run status, e.g. "succeeded".
const char* runStatusName(RunStatus status);

/// The run status of that name, or std::nullopt for any other string.
std::optional<RunStatus> parseRunStatus(std::string_view name);

/// Writes runStatusName(status).
std::ostream& operator<<(std::ostream& out, RunStatus status);

/// Whether a run in this status has ended (succeeded, failed, canceled or interrupted).
bool isTerminal(RunStatus status);

/// The status of a run that ended for `reason`: canceled for kCanceled, failed for kFailed and
/// kNoValidStart, succeeded otherwise.
RunStatus statusOf(StopReason reason);

/// The run ended.
struct Finished {
  StopReason reason = StopReason::kFailed;
  int steps = 0;
  double t = 0.0;
  double energy = 0.0;
  MapVolumes volumes;
  std::string message;  ///< detail for kFailed and kNoValidStart
  /// Max of EnergySpent::torque_ratio over the run (0 if nothing was executed); > 1: some step
  /// exceeded a torque limit.
  double max_torque_ratio = 0.0;
  int scans = 0;  ///< sensor scans integrated (ScanApplied events), the first one included
  /// Figures of the algorithm's own (empty for most): COV's cover_size |A|, tree_size,
  /// rrt_star_failures, fallback_legs and pairs (see CovExplorer).
  std::map<std::string, double> metrics;
};

using Event = std::variant<ScanApplied, RobotMoved, EnergySpent, PlanChosen, Finished>;

/// Receives a run's events, in order, on the run's thread. The engine never knows who listens
/// (the CLI writes files, the server streams and stores).
class EventSink {
 public:
  virtual ~EventSink() = default;
  virtual void onEvent(const Event& event) = 0;
};

}  // namespace tauex
