#pragma once

#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "tauex/core/cancel.hpp"
#include "tauex/core/params.hpp"
#include "tauex/core/random.hpp"
#include "tauex/core/types.hpp"
#include "tauex/cost/cost.hpp"
#include "tauex/planning/validity_checker.hpp"

namespace tauex::planning {

/// How a planning query ended.
enum class PlanStatus {
  kSolved,        ///< a path from the start into the goal region was found
  kNoPath,        ///< the iteration or time limit was reached without a path
  kInvalidStart,  ///< the start configuration is not valid
  kInvalidGoal,   ///< the goal configuration is not valid
  kCanceled,      ///< the cancel token was set before a path was found
};

/// Stable name of a PlanStatus: "solved", "no_path", "invalid_start", "invalid_goal",
/// "canceled".
const char* planStatusName(PlanStatus status);

/// Settings shared by every planner. The extension step must be the same for every planner
/// compared: ISTA charges even a zero-length edge (0.4·|g(q)|²), so the number of edges counts.
struct PlannerSettings {
  double step = 1.0;         ///< extension step (longest new edge) [rad]
  double goal_radius = 0.2;  ///< the goal region is the ball of this radius around the goal [rad]
  double goal_bias = 0.05;   ///< probability of sampling the goal configuration
  long long iterations = 3000;                                  ///< iteration limit (samples drawn)
  double time_limit = std::numeric_limits<double>::infinity();  ///< [s], wall clock
  double rewire_factor = 1.1;  ///< RRT*: γ = rewire_factor · γ*, Karaman–Frazzoli's bound
  bool stop_at_first = false;  ///< RRT*: stop when the first path is found
  int neighbors = 10;          ///< PRM: neighbours each milestone is connected to
};

/// The outcome of a planning query.
struct PlanResult {
  PlanStatus status = PlanStatus::kNoPath;
  std::vector<VecX> path;  ///< start … goal-region configuration [rad] (empty without a path)
  double cost = std::numeric_limits<double>::infinity();  ///< path cost under the planner's cost
  long long iterations = 0;                               ///< iterations run
  std::size_t tree_size = 0;   ///< nodes in the tree or roadmap at the end
  double planning_time_s = 0;  ///< wall-clock time of the query [s]
  bool found() const { return status == PlanStatus::kSolved; }
};

/// Called after each iteration with the iteration count and the best cost so far (+∞ without a
/// path).
using ProgressFn = std::function<void(long long iteration, double best_cost)>;

/// A motion planner over a box of joint space: finds a valid path from a start to the ball of
/// settings().goal_radius around a goal, minimising the additive cost `cost`. Every random
/// choice comes from the Rng passed to solve (same seed, same inputs → same path).
class Planner {
 public:
  /// \param lower, upper the sampling box [rad] (usually the joint limits), same size.
  /// \throws tauex::Error (invalid_argument / invalid_parameter) for missing parts, boxes of
  ///         different sizes or empty, or settings out of range (naming the setting).
  Planner(std::shared_ptr<const ValidityChecker> checker,
          std::shared_ptr<const cost::EdgeCost> cost, VecX lower, VecX upper,
          PlannerSettings settings);
  virtual ~Planner() = default;

  /// Registered name: "rrt", "rrt_star", "prm".
  virtual std::string name() const = 0;

  /// Plans from start to the goal region around goal.
  /// \throws tauex::Error (invalid_argument) if start or goal has the wrong size.
  PlanResult solve(const VecX& start, const VecX& goal, Rng& rng,
                   const CancelToken* cancel = nullptr);

  void setProgressCallback(ProgressFn fn) { progress_ = std::move(fn); }

  const PlannerSettings& settings() const { return settings_; }
  const ValidityChecker& checker() const { return *checker_; }
  const cost::EdgeCost& cost() const { return *cost_; }
  int dimension() const { return static_cast<int>(lower_.size()); }

 protected:
  /// The planner proper, called by solve once start and goal are known valid. Fills status
  /// (kSolved / kNoPath / kCanceled), path, cost, iterations and tree_size.
  virtual void doSolve(const VecX& start, const VecX& goal, Rng& rng, const CancelToken* cancel,
                       PlanResult& result) = 0;

  /// A uniform sample of the box.
  VecX sampleUniform(Rng& rng) const;
  /// from moved toward `to` by at most settings().step.
  VecX steer(const VecX& from, const VecX& to) const;
  /// Whether the iteration, time or cancel limit stops the query after `iteration` iterations.
  bool shouldStop(long long iteration, const CancelToken* cancel) const;
  /// Restarts the wall clock of the time limit (solve does it; other entry points call it).
  void markStart();
  void reportProgress(long long iteration, double best) const {
    if (progress_) progress_(iteration, best);
  }

  std::shared_ptr<const ValidityChecker> checker_;
  std::shared_ptr<const cost::EdgeCost> cost_;
  VecX lower_, upper_;
  PlannerSettings settings_;

 private:
  ProgressFn progress_;
  double start_time_s_ = 0;
};

/// The settings as declared parameters with defaults and ranges (names "step", "goal_radius",
/// "goal_bias", "iterations", "time_limit", plus "rewire_factor" and "stop_at_first" for
/// rrt_star and "neighbors" for prm).
/// \throws tauex::Error (unknown_algorithm) for an unknown planner name.
std::vector<ParamSpec> plannerParamSpecs(const std::string& planner);

/// Settings from checked parameter values (see plannerParamSpecs).
PlannerSettings plannerSettings(const std::string& planner, const ParamSet& params);

/// A planner by name, over the joint-limit box of `lower`/`upper`.
/// \throws tauex::Error (unknown_algorithm) listing the known names.
std::unique_ptr<Planner> makePlanner(const std::string& name,
                                     std::shared_ptr<const ValidityChecker> checker,
                                     std::shared_ptr<const cost::EdgeCost> cost, VecX lower,
                                     VecX upper, PlannerSettings settings);

}  // namespace tauex::planning
