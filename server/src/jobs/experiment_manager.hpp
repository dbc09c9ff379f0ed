#pragma once

#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "jobs/slurm_executor.hpp"
#include "library/scene_library.hpp"
#include "pool/job_pool.hpp"
#include "storage/store.hpp"
#include "tauex/core/algorithm_info.hpp"
#include "tauex/core/cancel.hpp"
#include "tauex/experiments/exploration_study.hpp"
#include "tauex/runs/run.hpp"

namespace tauex::server {

/// Limits of the experiments resource (flags of `tauex serve`).
struct ExperimentLimits {
  std::size_t max_runs = 2000;  ///< runs (algorithms × scenes × seeds) per experiment
  std::size_t max_active = 8;   ///< experiments queued or running at once (then 429)
};

/// Runs experiments: the chapter-5 exploration study of the engine
/// (experiments::runStudy) over algorithms × scenes × seeds × budgets, one experiment at a
/// time on its own single worker thread, its runs one after another (each single-threaded, at
/// a lowered thread priority), so at most one core goes to experiments and interactive runs
/// keep their own --max-runs workers. An experiment is validated completely before it is
/// stored; its study directory is ExperimentStore::dir(id) (the layout of `tauex experiment
/// exploration --out DIR`: study.json, runs/, and when it succeeds results.json, curves.csv,
/// thresholds.csv, runs.csv and a CSV and SVG per figure). An experiment that was queued or
/// running when the server stopped is queued again on the next start and resumes: the runs it
/// finished are kept, the others run, and the results equal those of an uninterrupted study.
class ExperimentManager {
 public:
  /// \param algorithms the exploration algorithms a study may use (with their parameters).
  /// \param runner runs one study run; empty: the engine's (runs::execute).
  /// \param cpus the CPUs of the experiment worker (empty: wherever the OS puts it).
  /// \param slurm when set, every experiment runs as a Slurm job array (SlurmExecutor) instead
  ///        of on the server's CPUs, up to limits.max_active at once; its scenes must be
  ///        built-in ones (the tasks load them from the scenes directory). The results are
  ///        written here, as the local executor writes them.
  ExperimentManager(Store& store, SceneLibrary& library, std::vector<AlgorithmInfo> algorithms,
                    experiments::StudyRunner runner, ExperimentLimits limits,
                    std::vector<int> cpus = {}, std::shared_ptr<SlurmExecutor> slurm = nullptr);
  ~ExperimentManager();
  ExperimentManager(const ExperimentManager&) = delete;
  ExperimentManager& operator=(const ExperimentManager&) = delete;

  /// Validates a POST /experiments body (experimentRequestFromJson) and queues the experiment.
  /// \throws tauex::Error naming the field; HttpError 422 too_many_experiment_runs, 429
  ///         too_many_experiments, 503 shutting_down.
  ExperimentRecord create(const nlohmann::json& body);

  /// Queues experiments left queued or running by an earlier server process (ids from
  /// ExperimentStore::recover). One that can no longer run (its scene is gone) is marked
  /// interrupted with the reason in `error`.
  void resume(const std::vector<std::string>& ids);

  /// \throws HttpError 404 experiment_not_found.
  ExperimentRecord get(const std::string& id) const;
  /// A queued experiment is canceled at once, a running one after the run in flight stops (at
  /// its next step); the runs it finished stay in its directory.
  /// \throws HttpError 404 experiment_not_found, 409 experiment_finished.
  ExperimentRecord cancel(const std::string& id);
  /// Deletes an experiment that has ended (succeeded, failed, canceled, interrupted): its record
  /// and its study directory with every run file and result.
  /// \throws HttpError 404 experiment_not_found, 409 experiment_active (queued or running:
  ///         cancel it first).
  void remove(const std::string& id);
  /// The directory holding the results of a succeeded experiment.
  /// \throws HttpError 404 experiment_not_found, 409 experiment_not_finished (queued or
  ///         running), 409 experiment_has_no_results (failed, canceled, interrupted).
  std::string resultsDir(const std::string& id) const;

  Store& store() { return store_; }
  std::size_t activeExperiments() const;
  const ExperimentLimits& limits() const { return limits_; }

  /// Stops accepting experiments, stops the running one after its run in flight (it stays
  /// queued, to resume on the next start) and joins the worker. Idempotent.
  void shutdown();

 private:
  void enqueue(const ExperimentRecord& record);
  void execute(ExperimentRecord record, const std::shared_ptr<CancelToken>& cancel);
  experiments::StudyEnvironment environment(
      const experiments::ExplorationStudyDefinition& definition) const;

  Store& store_;
  SceneLibrary& library_;
  std::vector<AlgorithmInfo> algorithms_;
  experiments::StudyRunner runner_;
  ExperimentLimits limits_;
  std::shared_ptr<SlurmExecutor> slurm_;
  mutable std::mutex mutex_;
  struct Active {
    std::shared_ptr<CancelToken> cancel;
    bool started = false;
  };
  std::map<std::string, Active> active_;
  std::atomic<bool> shutting_down_{false};
  JobPool pool_;
};

/// The record as the API reports it (GET /experiments/{id}).
nlohmann::json experimentJson(const ExperimentRecord& experiment);

}  // namespace tauex::server
