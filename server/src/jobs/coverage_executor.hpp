#pragma once

#include "jobs/run_executor.hpp"

namespace tauex::server {

/// Runs a coverage algorithm of the engine (Algorithms 1 and 2 of chapter 4) for the server:
/// coverage::runCoverage on the worker thread, events to the run's sink, and the coverage
/// summary (set size, covered fraction, ED, ISTA, true energy) as metrics.
class CoverageExecutor final : public RunExecutor {
 public:
  RunSummary run(const Scenario& scenario, EventSink& sink, CancelToken& cancel) override;
};

/// Adds every coverage algorithm of the engine to `registry`.
void addCoverageAlgorithms(AlgorithmRegistry& registry);

}  // namespace tauex::server
