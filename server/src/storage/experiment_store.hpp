#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "storage/sqlite.hpp"
#include "tauex/core/events.hpp"

namespace tauex::server {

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

/// The experiments of the database, the scheduler jobs recorded for them and their study
/// directories (DATA_DIR/experiments/ID). Every failed write throws StorageError and rolls its
/// transaction back; update() uses the database's reserve to record an experiment's end on a
/// full disk.
class ExperimentStore {
 public:
  /// Creates (or migrates) the tables of experiments and their jobs.
  explicit ExperimentStore(sqlite::Database& database);

  void insert(ExperimentRecord& experiment);  ///< sets ordinal
  void update(const ExperimentRecord& experiment);
  std::optional<ExperimentRecord> get(const std::string& id) const;
  /// Experiments newest first, with ordinal < before (0: no bound), optionally of one status.
  std::vector<ExperimentRecord> list(std::size_t limit, std::int64_t before,
                                     const std::string& status) const;
  /// Recovery after a restart: experiments left `running` are queued again (their study
  /// directories hold the runs they finished). \return the ids of the queued ones, oldest first.
  std::vector<std::string> recover();
  /// Deletes an experiment's record and its study directory.
  void remove(const std::string& id);
  /// Records the jobs an external scheduler runs an experiment as (e.g. {"executor": "slurm",
  /// "array_job": "123", ...}), so that a restarted server finds them again; replaces what was
  /// recorded. Removed with the experiment.
  void setJobs(const std::string& id, const nlohmann::json& jobs);
  /// What setJobs recorded for the experiment; an empty object if nothing.
  nlohmann::json jobs(const std::string& id) const;
  /// The study directory of an experiment, created on demand.
  std::string dir(const std::string& experiment_id) const;

 private:
  sqlite::Database& database_;
};

}  // namespace tauex::server
