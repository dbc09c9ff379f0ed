#pragma once

#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "tauex/core/cancel.hpp"
#include "tauex/core/events.hpp"
#include "tauex/session/run_setup.hpp"

namespace tauex::server {

/// Everything a run needs, validated: the engine's set-up (the robot and scene, shared and
/// immutable; the request with the algorithm's parameters checked against their ranges, the
/// budgets (infinity: none) and the seed), the run's id and where it may write files (octree
/// snapshots: map.ot, map.bt).
struct Scenario {
  std::string run_id;
  session::RunSetup setup;
  std::string run_dir;
};

/// What a run reports when it returns.
struct RunSummary {
  RunStatus status = RunStatus::kSucceeded;  ///< succeeded, failed or canceled
  std::string stop_reason;                   ///< the name of Finished::reason
  nlohmann::json metrics = nlohmann::json::object();
  std::string error;  ///< message when failed
};

/// The seam between the server and the engine: runs one scenario on the calling (worker)
/// thread, emitting its events to `sink` in order and polling `cancel` once per step. The
/// server's is executeRun (jobs/engine_executor.hpp), the engine's runs::execute for every
/// algorithm; tests pass their own.
using RunExecutor =
    std::function<RunSummary(const Scenario& scenario, EventSink& sink, CancelToken& cancel)>;

}  // namespace tauex::server
