#pragma once

#include "jobs/run_executor.hpp"

namespace tauex::server {

/// Runs an exploration algorithm of the engine (Algorithm 5 and its variants) for the server:
/// the engine's Explorer on the worker thread, events to the run's sink, the final octree as
/// map.ot and map.bt in the run's directory, and the final volumes, energy and times as metrics.
class ExplorationExecutor final : public RunExecutor {
 public:
  RunSummary run(const Scenario& scenario, EventSink& sink, CancelToken& cancel) override;
};

/// Adds every exploration algorithm of the engine to `registry`.
void addExplorationAlgorithms(AlgorithmRegistry& registry);

}  // namespace tauex::server
