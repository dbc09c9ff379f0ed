#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "storage/sqlite.hpp"
#include "tauex/core/events.hpp"

namespace tauex::server {

/// The record of one run as stored and as GET /runs/{id} reports it.
struct RunRecord {
  std::string id;
  std::int64_t ordinal = 0;  ///< creation order (newest has the largest), for paging
  std::string created_at;    ///< RFC 3339 UTC
  std::string started_at;    ///< "" until running
  std::string finished_at;   ///< "" until finished
  /// The request as POST /runs takes it (io::runRequestToJson): kind, robot, scene, algorithm,
  /// params (every parameter of the algorithm), budget (the limits it sets), seed, label.
  nlohmann::json request = nlohmann::json::object();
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

/// The runs of the database, with their traces and trajectories and the directory of each
/// run's files (DATA_DIR/runs/ID: octree snapshots). Records are also kept in memory as this
/// process last wrote or read them (at most kMaxCachedRuns), so that polling a run's status costs
/// no query. Every failed write throws StorageError (full() on a full disk) and rolls its
/// transaction back; update() uses the database's reserve to record a run's end on a full disk.
class RunStore {
 public:
  /// Creates (or migrates) the tables of runs, traces and trajectories.
  explicit RunStore(sqlite::Database& database);

  /// Directory of a run's files, created on demand.
  std::string dir(const std::string& run_id) const;
  /// Recovery after a restart: runs left `running` become `interrupted` (stop reason
  /// server_restart). \return the ids of runs left `queued`, oldest first.
  std::vector<std::string> recover();

  void insert(RunRecord& run);  ///< sets ordinal
  void update(const RunRecord& run);
  /// The run's record: from memory when cached, else from the database (and then cached).
  std::optional<RunRecord> get(const std::string& id) const;
  /// The run's record from memory only, without touching the database: nullptr when this
  /// process has not written or read it since the last eviction (then use get()). A cached
  /// record is never older than the last committed write: every write replaces or drops the
  /// entry. The record a pointer points to never changes; a later write makes a new one.
  std::shared_ptr<const RunRecord> cached(const std::string& id) const;
  /// Runs newest first, with ordinal < before (0: no bound), optionally of one status, one
  /// scene and one algorithm ("" for any).
  std::vector<RunRecord> list(std::size_t limit, std::int64_t before, const std::string& status,
                              const std::string& scene = "",
                              const std::string& algorithm = "") const;
  /// Deletes a run, its trace, trajectory and files.
  void remove(const std::string& id);

  void appendTrace(const std::string& run_id, const std::vector<TraceRow>& rows);
  std::vector<TraceRow> trace(const std::string& run_id) const;
  /// Appends joint samples (t [s], q [rad]).
  void appendTrajectory(const std::string& run_id,
                        const std::vector<std::pair<double, std::vector<double>>>& samples);
  std::vector<std::pair<double, std::vector<double>>> trajectory(const std::string& run_id) const;

 private:
  static constexpr std::size_t kMaxCachedRuns = 4096;  ///< the cache is emptied beyond this

  sqlite::Database& database_;
  mutable std::mutex cache_mutex_;  ///< guards cache_ and cache_generation_
  mutable std::unordered_map<std::string, std::shared_ptr<const RunRecord>> cache_;
  mutable std::uint64_t cache_generation_ = 0;  ///< incremented after every committed run write
};

}  // namespace tauex::server
