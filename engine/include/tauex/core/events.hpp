#pragma once

#include <cstdint>
#include <map>
#include <string>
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

/// The run ended.
struct Finished {
  std::string reason;  ///< no_informative_configuration, energy_budget, time_budget,
                       ///< max_iterations, canceled, no_valid_start, completed, failed
  int steps = 0;
  double t = 0.0;
  double energy = 0.0;
  MapVolumes volumes;
  std::string message;  ///< detail for "failed"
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
