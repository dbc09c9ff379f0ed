#pragma once

#include <chrono>
#include <functional>
#include <string>
#include <vector>

#include "storage/store.hpp"
#include "tauex/core/cancel.hpp"
#include "tauex/experiments/exploration_study.hpp"

namespace tauex::server {

/// How `tauex serve --executor slurm` submits experiments (its --slurm-* flags).
struct SlurmOptions {
  std::string partition;                 ///< sbatch --partition ("": the cluster's default)
  int shards = 4;                        ///< array tasks per experiment (at most its runs)
  std::string time_limit = "01:00:00";   ///< sbatch --time of each task
  int cpus_per_task = 1;                 ///< sbatch --cpus-per-task, also each task's --jobs
  std::vector<std::string> sbatch_args;  ///< further sbatch options, e.g. --qos=long
  std::string tauex;                     ///< the tauex the tasks run (on the shared filesystem)
  std::string scenes_dir;                ///< the built-in scenes the tasks load (--scenes-dir)
  std::chrono::milliseconds poll{2000};  ///< how often squeue is asked
};

/// The result of one command: exit status and what it wrote to stdout and stderr (joined).
struct CommandResult {
  int status = -1;  ///< exit code; -1 if it could not be started or died of a signal
  std::string output;
};

/// Runs `argv` (argv[0] looked up in PATH) without a shell and waits for it.
CommandResult runCommand(const std::vector<std::string>& argv);

/// Splits "--qos=long --account lab" at white space (no quoting).
std::vector<std::string> splitSbatchArgs(const std::string& text);

/// Runs the study of an experiment as a Slurm job array over its study directory, which must
/// be on a filesystem the compute nodes share (the server's data directory): one array task
/// per shard, each `tauex experiment exploration --out DIR --shard I/N` with the study's flags
/// (so the tasks write the same run files the local executor writes, and a requeued task
/// resumes keeping its finished runs). The array's job id is kept in the store
/// (ExperimentStore::setJobs), so a restarted server waits for the same array instead of
/// submitting again.
class SlurmExecutor {
 public:
  SlurmExecutor(SlurmOptions options, Store& store);

  /// Submits the study of experiment `id` (or finds its array in the store) and waits until
  /// no task of the array is left in the queue (the runs may be complete or not), calling
  /// `progress(done, total)` with the runs present in `dir` on every poll. When `cancel` fires
  /// the array is scancel'ed, or left running while `detach()` is true.
  /// \throws tauex::Error (io_error) if sbatch fails, with its message.
  void run(const std::string& id, const experiments::ExplorationStudyDefinition& definition,
           const std::string& dir, const CancelToken& cancel, const std::function<bool()>& detach,
           const std::function<void(long done, long total)>& progress);

  /// What the array's tasks ended as, e.g. "3 COMPLETED, 1 CANCELLED (task 2)" (from
  /// `scontrol show job`; "" when Slurm no longer knows the job).
  std::string taskSummary(const std::string& job_id) const;

  /// The sbatch command line that submits experiment `id` (script path last).
  std::vector<std::string> sbatchCommand(const std::string& id, const std::string& dir,
                                         int shards) const;

  /// The batch script of one array task for this study.
  std::string taskScript(const experiments::ExplorationStudyDefinition& definition,
                         const std::string& dir, int shards) const;

 private:
  std::string submit(const std::string& id,
                     const experiments::ExplorationStudyDefinition& definition,
                     const std::string& dir);
  /// True while a task of the job is pending, running or completing; false once none is.
  /// Transient squeue failures (controller unreachable) count as still active.
  bool active(const std::string& job_id) const;

  SlurmOptions options_;
  Store& store_;
};

}  // namespace tauex::server
