#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "tauex/cost/energy.hpp"
#include "tauex/geometry/scene.hpp"
#include "tauex/robot/robot_model.hpp"

namespace tauex::experiments {

/// Progress of a protocol: the stage ("plan", "simulate 0.4 rad/s", …) and instances done of
/// total in that stage. Called under a lock, from worker threads.
using ExperimentProgress = std::function<void(const std::string& stage, long done, long total)>;

/// Runs body(i) for i in [0, count) on `threads` worker threads (≤ 0: the hardware
/// concurrency). Instances are independent; an exception thrown by a body is rethrown here
/// (from the first worker that threw) after all workers stopped. `progress` (may be empty) is
/// called under a lock after each instance.
void parallelFor(long count, int threads, const std::function<void(long)>& body,
                 const std::function<void(long done)>& progress = {});

/// The ISTA-quality protocol (dissertation Fig. 3.4).
struct IstaQualityOptions {
  long paths = 5000;                ///< random paths
  std::vector<double> speeds;       ///< [rad/s]; empty → 0.2, 0.4, … (see maxSpeed)
  double max_speed = 3.0;           ///< last speed of the default series [rad/s]
  long long rrt_iterations = 3000;  ///< RRT iteration limit per path
  double step = 1.0;                ///< RRT extension step, the same for every path [rad]
  int ista_samples = 5;             ///< ISTA m
  double ista_dt = 0.1;             ///< ISTA Δt [s]
  std::uint64_t seed = 1;           ///< path i uses Rng(seed).split(i)
  int threads = 0;                  ///< worker threads (≤ 0: all cores)
  /// Plant of the simulated executions that give the true energies (Simbody: the reference;
  /// fast: the engine's forward dynamics, held to Simbody within 1e-4 relative energy).
  cost::ExecutionOptions::Dynamics dynamics = cost::ExecutionOptions::Dynamics::kSimbody;
};

/// One speed of the ISTA-quality protocol.
struct IstaQualityRow {
  double speed = 0;                ///< average joint speed [rad/s]
  double rho_ista = 0;             ///< Spearman ρ of ISTA against the true energy (admissible)
  double rho_ed = 0;               ///< Spearman ρ of ED against the true energy (admissible)
  double rho_ista_static = 0;      ///< Spearman ρ of ISTA's static part against the true energy
  double admissible_fraction = 0;  ///< fraction of the paths executed within the torque limits
  long paths = 0;                  ///< admissible paths the ρ are computed over
};

/// A planned path scored by ED [rad], ISTA and ISTA's static part [N²·m²·s] (zero: no path).
struct PathScores {
  double ed = 0;
  double ista = 0;
  /// ISTA's static part (IstaCost::staticEdgeCost summed over the edges): the same samples with
  /// q̇ = q̈ = 0, Σ |g(q(t_i))|² Δt; the rest of ISTA comes from the accelerations of edges that
  /// last a fixed (m−1)Δt.
  double ista_static = 0;
  std::size_t vertices = 0;
};

/// Per path: its scores and true energy per simulated speed [N²·m²·s] (NaN where inadmissible
/// or not simulated).
struct IstaQualityPath : PathScores {
  std::vector<double> energy;
};

struct IstaQualityResult {
  std::vector<IstaQualityRow> rows;    ///< one per speed simulated
  std::vector<IstaQualityPath> paths;  ///< every path found
  long attempts = 0;  ///< start/goal pairs drawn (pairs RRT did not join are redrawn)
};

/// Draws `paths` start/goal pairs uniformly in C_free of `scene`, joins each by RRT (ED cost,
/// the same step for all), scores each path by ED and ISTA, executes it at each speed (true
/// energy, admissibility), and ranks. With the default speed series, simulation stops after the
/// first speed at which fewer than half of the paths are admissible.
/// Results do not depend on the thread count.
/// \throws tauex::Error (invalid_argument) for paths < 3 or bad speeds; errors of the parts.
IstaQualityResult runIstaQuality(std::shared_ptr<const robot::RobotModel> model,
                                 std::shared_ptr<const geometry::Scene> scene,
                                 const IstaQualityOptions& options,
                                 const ExperimentProgress& progress = {});

/// The τ-RRT* vs d-RRT* protocol (Table 3.1, Fig. 3.6).
struct EnergyTableOptions {
  long instances = 100;                                          ///< random start/goal pairs
  long long iterations = 3000;                                   ///< RRT* iterations
  std::vector<double> speeds = {0.5, 0.6, 0.8, 1.0, 1.2, 1.6};   ///< [rad/s]
  std::vector<long long> checkpoints = {500, 1000, 2000, 3000};  ///< run-time ratio iterations
  double step = 1.0;       ///< extension step of both planners [rad]
  int ista_samples = 5;    ///< ISTA m of τ-RRT*'s cost
  double ista_dt = 0.1;    ///< ISTA Δt of τ-RRT*'s cost [s]; an edge lasts (m−1)Δt
  std::uint64_t seed = 1;  ///< instance i uses Rng(seed).split(i) for its pair and planners
  int threads = 0;         ///< worker threads (≤ 0: all cores)
  /// Plant of the simulated executions (as IstaQualityOptions::dynamics).
  cost::ExecutionOptions::Dynamics dynamics = cost::ExecutionOptions::Dynamics::kSimbody;
};

/// One speed row of Table 3.1: means over the instances where both planners found a path
/// executed admissibly at that speed.
struct EnergyTableRow {
  double speed = 0;       ///< [rad/s]
  double energy_tau = 0;  ///< mean true energy of the τ-RRT* paths [N²·m²·s]
  double energy_d = 0;    ///< mean true energy of the d-RRT* paths [N²·m²·s]
  double saving_pct = 0;  ///< 100 (1 − energy_tau / energy_d)
  double p_value = 1;     ///< Wilcoxon signed-rank, paired per instance, two-sided
  long instances = 0;     ///< pairs the row is computed over
};

/// Mean planning time at an iteration checkpoint (instances where the run reached it).
struct RuntimeRow {
  long long iterations = 0;
  double time_tau_s = 0;  ///< mean wall-clock time of τ-RRT* to reach the checkpoint [s]
  double time_d_s = 0;    ///< the same for d-RRT* [s]
  double ratio = 0;       ///< time_tau_s / time_d_s
  long instances = 0;
};

/// Per instance: found flags, the two paths' scores and true energies per speed (NaN if not
/// found/inadmissible).
struct EnergyTableInstance {
  bool found_tau = false, found_d = false;
  PathScores scores_tau, scores_d;
  std::vector<double> energy_tau, energy_d;
  std::vector<double> time_tau_s,
      time_d_s;  ///< wall-clock time at each checkpoint (NaN: not reached)
};

struct EnergyTableResult {
  std::vector<EnergyTableRow> rows;
  std::vector<RuntimeRow> runtime;
  std::vector<EnergyTableInstance> instances;
};

/// For each instance draws start and goal uniformly in C_free, plans with τ-RRT* (rrt_star +
/// ISTA) and d-RRT* (rrt_star + ED) from the same Rng state, and executes both paths at every
/// speed. Energies do not depend on the thread count (timings do, they are wall clock).
/// \throws tauex::Error (invalid_argument) for instances < 1 or bad speeds/checkpoints.
EnergyTableResult runEnergyTable(std::shared_ptr<const robot::RobotModel> model,
                                 std::shared_ptr<const geometry::Scene> scene,
                                 const EnergyTableOptions& options,
                                 const ExperimentProgress& progress = {});

}  // namespace tauex::experiments
