#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include <nlohmann/json.hpp>

#include "tauex/core/events.hpp"

struct sqlite3;

namespace tauex::server {

/// The record of one run as stored and as GET /runs/{id} reports it.
struct RunRecord {
  std::string id;
  std::int64_t ordinal = 0;  ///< creation order (newest has the largest), for paging
  std::string created_at;    ///< RFC 3339 UTC
  std::string started_at;    ///< "" until running
  std::string finished_at;   ///< "" until finished
  std::string kind;          ///< exploration | coverage
  std::string robot;
  std::string scene;
  std::string algorithm;
  nlohmann::json params = nlohmann::json::object();
  double energy_max = 0.0;  ///< budget J_max (0: none)
  double time_max = 0.0;    ///< budget T_max [s] (0: none)
  std::uint64_t seed = 0;
  std::string label;
  RunStatus status = RunStatus::kQueued;
  double progress = 0.0;  ///< in [0, 1]
  std::string stop_reason;
  nlohmann::json metrics = nlohmann::json::object();
  std::string error;
};

/// One sample of a run's trace.
struct TraceRow {
  int step = 0;
  double t = 0.0;         ///< simulated time [s]
  double energy = 0.0;    ///< energy spent so far
  double explored = 0.0;  ///< explored volume [m³]
  double unknown = 0.0;   ///< unknown volume [m³]
  /// Max |τ_i| / limit_i of the motion since the previous sample (0 for the first; runs stored
  /// before the column existed read 0).
  double torque_ratio = 0.0;
};

/// The record of one experiment (a study of algorithms × scenes × seeds × budgets) as stored
/// and as GET /experiments/{id} reports it.
struct ExperimentRecord {
  std::string id;
  std::int64_t ordinal = 0;  ///< creation order (newest has the largest), for paging
  std::string created_at;    ///< RFC 3339 UTC
  std::string started_at;    ///< "" until it first runs
  std::string finished_at;   ///< "" until finished
  std::string label;
  /// The study definition (jobs/experiment_study.hpp studyDefinitionJson).
  nlohmann::json definition = nlohmann::json::object();
  RunStatus status = RunStatus::kQueued;
  std::int64_t done = 0;   ///< runs finished (their files are in the study directory)
  std::int64_t total = 0;  ///< runs of the study
  std::string error;
};

/// Persistent state of the server in one SQLite database (WAL, synchronous=FULL): uploaded
/// scenes, runs with their parameters and metrics, traces and trajectories. One writing
/// connection behind a mutex, so there is exactly one writer; reads go through a second,
/// read-only connection behind its own mutex, so that with WAL they never wait for a writer's
/// commit (and its fsync) and see every commit made before they start. Run records are also
/// kept in memory as this process last wrote or read them (at most kMaxCachedRuns), so that
/// polling a run's status costs no query. Octree files live next to the database. Every
/// failed write throws StorageError (full() on a full disk) and rolls its transaction back;
/// 1 MiB of the data directory is held in reserve and released to record a run's or an
/// experiment's end when the disk is full.
class Store {
 public:
  /// Opens (creating if needed) DATA_DIR/tauex.db and creates DATA_DIR.
  /// \throws tauex::Error io_error when the directory or database cannot be opened.
  explicit Store(const std::string& data_dir);
  ~Store();
  Store(const Store&) = delete;
  Store& operator=(const Store&) = delete;

  const std::string& dataDir() const { return data_dir_; }
  /// Directory of a run's files (octree snapshots), created on demand.
  std::string runDir(const std::string& run_id) const;

  /// Recovery after a restart: runs left `running` become `interrupted` (stop reason
  /// server_restart). \return the ids of runs left `queued`, oldest first.
  std::vector<std::string> recover();

  void putScene(const std::string& id, const nlohmann::json& upload);
  /// Uploaded scenes in upload order: (id, upload document).
  std::vector<std::pair<std::string, nlohmann::json>> scenes() const;

  void putRobot(const std::string& id, const nlohmann::json& upload);
  /// Uploaded robots in upload order: (id, upload document).
  std::vector<std::pair<std::string, nlohmann::json>> robots() const;

  void insertRun(RunRecord& run);  ///< sets ordinal
  void updateRun(const RunRecord& run);
  /// The run's record: from memory when cached, else from the database (and then cached).
  std::optional<RunRecord> run(const std::string& id) const;
  /// The run's record from memory only, without touching the database: nullptr when this
  /// process has not written or read it since the last eviction (then use run()). A cached
  /// record is never older than the last committed write: every write replaces or drops the
  /// entry. The record a pointer points to never changes; a later write makes a new one.
  std::shared_ptr<const RunRecord> cachedRun(const std::string& id) const;
  /// Runs newest first, with ordinal < before (0: no bound), optionally of one status, one
  /// scene and one algorithm ("" for any).
  std::vector<RunRecord> runs(std::size_t limit, std::int64_t before, const std::string& status,
                              const std::string& scene = "",
                              const std::string& algorithm = "") const;
  /// Deletes a run, its trace, trajectory and files.
  void deleteRun(const std::string& id);

  void insertExperiment(ExperimentRecord& experiment);  ///< sets ordinal
  void updateExperiment(const ExperimentRecord& experiment);
  std::optional<ExperimentRecord> experiment(const std::string& id) const;
  /// Experiments newest first, with ordinal < before (0: no bound), optionally of one status.
  std::vector<ExperimentRecord> experiments(std::size_t limit, std::int64_t before,
                                            const std::string& status) const;
  /// Recovery after a restart: experiments left `running` are queued again (their study
  /// directories hold the runs they finished). \return the ids of the queued ones, oldest first.
  std::vector<std::string> recoverExperiments();
  /// Deletes an experiment's record and its study directory (DATA_DIR/experiments/ID).
  void deleteExperiment(const std::string& id);
  /// Records the jobs an external scheduler runs an experiment as (e.g. {"executor": "slurm",
  /// "array_job": "123", ...}), so that a restarted server finds them again; replaces what was
  /// recorded. Removed with the experiment.
  void setExperimentJobs(const std::string& id, const nlohmann::json& jobs);
  /// What setExperimentJobs recorded for the experiment; an empty object if nothing.
  nlohmann::json experimentJobs(const std::string& id) const;
  /// DATA_DIR/experiments/ID: the study directory of an experiment, created on demand.
  std::string experimentDir(const std::string& experiment_id) const;

  void appendTrace(const std::string& run_id, const std::vector<TraceRow>& rows);
  std::vector<TraceRow> trace(const std::string& run_id) const;
  /// Appends joint samples (t [s], q [rad]).
  void appendTrajectory(const std::string& run_id,
                        const std::vector<std::pair<double, std::vector<double>>>& samples);
  std::vector<std::pair<double, std::vector<double>>> trajectory(const std::string& run_id) const;

 private:
  // An upload kept in `table` (scenes, robots), and all of them in upload order.
  void putUpload(const char* table, const std::string& id, const nlohmann::json& upload);
  std::vector<std::pair<std::string, nlohmann::json>> uploads(const char* table) const;
  void exec(const char* sql) const;
  /// Takes DATA_DIR/.space-reserve (1 MiB) if it is not held; no space: stays without.
  void holdReserve();
  /// Gives the reserve back to the file system. \return false when it was not held.
  bool releaseReserve();
  /// Runs `write`; when it fails because the disk is full, releases the reserve and runs it
  /// once more, so that the end of a run or experiment is recorded on a full disk.
  void writeWithReserve(const std::function<void()>& write);
  /// Caches `record` unless a write happened since `generation` was read (it may be stale).
  void cacheRead(std::shared_ptr<const RunRecord> record, std::uint64_t generation) const;

  static constexpr std::size_t kMaxCachedRuns = 4096;  ///< the cache is emptied beyond this

  std::string data_dir_;
  bool reserve_held_ = false;  ///< guarded by mutex_ (after construction)
  sqlite3* db_ = nullptr;
  mutable std::mutex mutex_;
  sqlite3* reader_ = nullptr;  ///< read-only connection for the const queries
  mutable std::mutex read_mutex_;
  mutable std::mutex cache_mutex_;  ///< guards cache_ and cache_generation_
  mutable std::unordered_map<std::string, std::shared_ptr<const RunRecord>> cache_;
  mutable std::uint64_t cache_generation_ = 0;  ///< incremented after every committed run write
};

/// The current time as RFC 3339 UTC with milliseconds ("2026-01-02T03:04:05.678Z").
std::string nowRfc3339();

}  // namespace tauex::server
