#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tauex/core/algorithm_info.hpp"
#include "tauex/core/cancel.hpp"
#include "tauex/core/events.hpp"
#include "tauex/coverage/coverage_run.hpp"
#include "tauex/session/run_setup.hpp"

namespace tauex::runs {

/// Every exploration algorithm (exploration::explorationAlgorithms() followed by COV,
/// coverage::covAlgorithm()), in the order users see them.
const std::vector<AlgorithmInfo>& explorationRunAlgorithms();

/// Every algorithm a run can name: the exploration ones, then the coverage ones
/// (coverage::coverageAlgorithms()).
const std::vector<AlgorithmInfo>& runAlgorithms();

/// The run of setup.request.algorithm: a coverage::CovExplorer for COV, an
/// exploration::Explorer for the exploration module's algorithms.
/// \throws tauex::Error (unknown_algorithm) for any other name, else as their constructors.
std::unique_ptr<session::ExplorationRun> makeExplorationRun(session::RunSetup setup);

/// How one run ended.
struct RunOutcome {
  RunStatus status = RunStatus::kFailed;
  Finished finished;         ///< the run's Finished event (both kinds)
  double wall_time_s = 0.0;  ///< planning, execution and sensing [s]
  /// Coverage runs: Algorithm 1's or 2's result and its execution.
  std::optional<coverage::CoverageRunSummary> coverage;
};

/// Runs `setup` to its end, every event to `sink` in order, polling `cancel`: an exploration
/// request (Algorithm 5, the baselines, COV) or a coverage request (Algorithms 1 and 2 in the
/// known scene, from setup.scene's start). An exploration run writes its final map into
/// `map_dir` as map.ot (full) and map.bt (binary) unless map_dir is empty; a coverage run maps
/// nothing. The CLI (`tauex run`), the server's job pool and nothing else execute runs, both
/// through here.
/// \throws tauex::Error as makeExplorationRun and coverage::runCoverage; io_error if a map
///         file cannot be written.
RunOutcome execute(const session::RunSetup& setup, EventSink& sink,
                   const CancelToken* cancel = nullptr, const std::string& map_dir = "");

}  // namespace tauex::runs
