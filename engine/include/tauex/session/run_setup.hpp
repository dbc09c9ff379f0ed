#pragma once

#include <memory>
#include <string>

#include "tauex/core/cancel.hpp"
#include "tauex/core/events.hpp"
#include "tauex/core/run_request.hpp"
#include "tauex/geometry/scene.hpp"
#include "tauex/map/occupancy_map.hpp"
#include "tauex/robot/robot_model.hpp"

namespace tauex::session {

/// What an exploration run needs: the robot, the ground-truth scene the simulated sensor sees
/// (the planner never does), and the request (algorithm, parameters, budget, seed).
struct RunSetup {
  std::shared_ptr<const robot::RobotModel> robot;
  std::shared_ptr<const geometry::Scene> scene;
  RunRequest request;
  /// Threads that score tree nodes (0: all cores). The result does not depend on it.
  int threads = 0;
  /// Motion checks prove runs of states free at once (MapValidityChecker::isMotionValid);
  /// off: every state checked one by one. The result does not depend on it.
  bool motion_certificates = true;
  /// Algorithm 5's pruned gain search also rules nodes out by an occlusion-aware gain bound
  /// (exploration::ViewPlanner::setOcclusionBound). The result does not depend on it.
  bool occlusion_bound = true;
};

/// `setup` for a run of exploration requests by `runner` (named in the message).
/// \throws tauex::Error (invalid_argument) without a robot or scene, (invalid_scenario) for
///         another kind or a scene made for another robot.
RunSetup checkedSetup(RunSetup setup, const std::string& runner);

/// An exploration run of any algorithm (Algorithm 5 and its variants, the baselines, COV): each
/// runs on a RunSession, so all emit the same events and summaries.
class ExplorationRun {
 public:
  virtual ~ExplorationRun() = default;
  /// Runs to the end, sending every event to `sink`; returns the Finished event (also sent).
  virtual Finished run(EventSink& sink, const CancelToken* cancel = nullptr) = 0;
  /// The map as the robot built it (after run: the final map).
  virtual const map::OccupancyMap& map() const = 0;
};

}  // namespace tauex::session
