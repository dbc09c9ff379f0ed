#pragma once

#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "library/scene_library.hpp"
#include "pool/job_pool.hpp"
#include "storage/store.hpp"
#include "stream/run_hub.hpp"
#include "tauex/core/algorithm_info.hpp"
#include "tauex/runs/run.hpp"

namespace tauex::server {

/// How the server executes a run on a worker thread: runs::execute (one thread per run: several
/// runs share the machine), events to `sink` in order, polling `cancel` once per step, an
/// exploration's final octree as map.ot and map.bt into `map_dir`; tests pass their own.
using RunExecutor =
    std::function<runs::RunOutcome(const session::RunSetup& setup, EventSink& sink,
                                   const CancelToken* cancel, const std::string& map_dir)>;

/// Creates, executes, cancels and deletes runs. A run is validated completely before it is
/// stored (the row exists before the client hears 202), executes on the job pool through the
/// RunExecutor, streams through its RunHub and ends with its record updated, its outcome as
/// metrics (outcomeMetrics).
class RunManager {
 public:
  /// \param algorithms the algorithms runs may use (runs::runAlgorithms() for the engine's).
  /// \param max_runs most runs queued or running at once (also the number of workers).
  /// \param cpus the CPUs the workers run on (empty: wherever the OS puts them).
  RunManager(Store& store, SceneLibrary& library, std::vector<AlgorithmInfo> algorithms,
             std::size_t max_runs, std::vector<int> cpus = {},
             RunExecutor executor = runs::execute);
  ~RunManager();

  /// Validates a POST /runs body and queues the run.
  /// \throws tauex::Error invalid_scenario / invalid_parameter naming the field,
  ///         unknown_algorithm listing the known ones, unknown_scene / unknown_robot;
  ///         HttpError 429 too_many_runs when max_runs are active.
  RunRecord create(const nlohmann::json& body);

  /// Queues runs that were left queued by an earlier server process.
  void resume(const std::vector<std::string>& run_ids);

  /// \throws HttpError 404 run_not_found.
  RunRecord get(const std::string& id) const;
  /// Requests cancellation; a queued run is canceled at once, a running one at its next step.
  /// \throws HttpError 404 run_not_found, 409 run_finished when it has ended already.
  RunRecord cancel(const std::string& id);
  /// Deletes a finished run with its trace, trajectory and files.
  /// \throws HttpError 404 run_not_found, 409 run_active when it is queued or running.
  void remove(const std::string& id);

  /// The run's hub (live while it runs; rebuilt from the stored record for older runs).
  /// \throws HttpError 404 run_not_found, 500 stream_unavailable when the stored picture of a
  ///         finished run cannot be read.
  std::shared_ptr<RunHub> hub(const std::string& id);

  static constexpr std::size_t kMaxIdleHubs = 64;

  const std::vector<AlgorithmInfo>& algorithms() const { return algorithms_; }
  Store& store() { return store_; }
  std::size_t activeRuns() const;
  std::size_t maxRuns() const { return max_runs_; }

  /// Stops accepting runs, cancels the running ones (recorded as interrupted), leaves queued
  /// ones queued for the next start and joins the workers.
  void shutdown();

 private:
  struct Active {
    std::shared_ptr<CancelToken> cancel;
    bool started = false;
  };
  void enqueue(const RunRecord& record, session::RunSetup setup);
  void execute(RunRecord record, const session::RunSetup& setup,
               std::shared_ptr<CancelToken> cancel, std::shared_ptr<RunHub> hub);
  /// A run's engine set-up, validated (the robot placed in the scene, the request's parameters
  /// checked against their ranges, budgets with infinity for none).
  session::RunSetup runSetup(const RunRecord& record) const;
  std::shared_ptr<RunHub> makeHub(const RunRecord& record) const;
  void evictIdleHubsLocked();

  struct CachedHub {
    std::shared_ptr<RunHub> hub;
    std::uint64_t used = 0;  ///< hub_clock_ at the last use
  };

  Store& store_;
  SceneLibrary& library_;
  std::vector<AlgorithmInfo> algorithms_;
  RunExecutor executor_;
  std::size_t max_runs_;
  mutable std::mutex mutex_;
  std::map<std::string, Active> active_;
  std::map<std::string, CachedHub> hubs_;
  std::uint64_t hub_clock_ = 0;
  std::atomic<bool> shutting_down_{false};
  JobPool pool_;
};

/// A new run id: 16 hex digits from a random source.
std::string newRunId();

/// The record as the API reports it (GET /runs/{id}): its request, status and links.
nlohmann::json runJson(const RunRecord& run);

}  // namespace tauex::server
