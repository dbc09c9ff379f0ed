#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tauex/core/algorithm_info.hpp"
#include "tauex/core/cancel.hpp"
#include "tauex/core/events.hpp"
#include "tauex/core/params.hpp"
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
/// thread, emitting its events to `sink` in order and polling `cancel` once per step.
/// Implementations wrap an exploration or coverage algorithm of the engine.
class RunExecutor {
 public:
  virtual ~RunExecutor() = default;
  virtual RunSummary run(const Scenario& scenario, EventSink& sink, CancelToken& cancel) = 0;
};

/// One algorithm that runs can use: its name, kind, documentation and declared parameters,
/// and how to make its executor.
struct AlgorithmEntry {
  std::string name;
  std::string kind;  ///< exploration | coverage
  std::string summary;
  std::vector<ParamSpec> params;
  std::function<std::unique_ptr<RunExecutor>()> make_executor;
};

/// The algorithms the server offers, by name. Adding one is one `add` call with the engine's
/// own parameter declarations; GET /algorithms and POST /runs read only this list.
class AlgorithmRegistry {
 public:
  void add(AlgorithmEntry entry);
  const AlgorithmEntry* find(const std::string& name) const;
  const std::vector<AlgorithmEntry>& entries() const { return entries_; }
  /// The algorithms as the engine's request parser takes them (io::runRequestFromJson).
  std::vector<AlgorithmInfo> infos() const;

 private:
  std::vector<AlgorithmEntry> entries_;
};

/// The server's algorithms: every exploration and coverage algorithm the engine provides
/// (runs::runAlgorithms()), each run by an EngineExecutor; other executors (e.g. for tests) add
/// their own entries.
AlgorithmRegistry defaultAlgorithms();

}  // namespace tauex::server
