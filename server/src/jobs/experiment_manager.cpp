#include "jobs/experiment_manager.hpp"

#include <unistd.h>

#include <iostream>

#include <sys/resource.h>
#include <sys/syscall.h>

#include "http/problem.hpp"
#include "jobs/experiment_request.hpp"
#include "jobs/experiment_study.hpp"
#include "jobs/run_manager.hpp"
#include "storage/durable_file.hpp"
#include "tauex/core/error.hpp"
#include "tauex/io/scene_placement.hpp"

namespace tauex::server {

namespace {

// Nice increment of the experiment worker: a study's runs yield to interactive runs and I/O.
constexpr int kExperimentNice = 10;

void lowerThreadPriority() {
  // Linux: the nice value of one thread (a failure only leaves the priority as it was).
  const auto tid = static_cast<id_t>(::syscall(SYS_gettid));
  const int current = ::getpriority(PRIO_PROCESS, tid);
  if (current < kExperimentNice) (void)::setpriority(PRIO_PROCESS, tid, kExperimentNice);
}

}  // namespace

nlohmann::json experimentJson(const ExperimentRecord& e) {
  const auto optional = [](const std::string& s) {
    return s.empty() ? nlohmann::json() : nlohmann::json(s);
  };
  const std::string self = "/api/v1/experiments/" + e.id;
  return {
      {"id", e.id},
      {"label", e.label},
      {"status", runStatusName(e.status)},
      {"definition", e.definition},
      {"progress", {{"done", e.done}, {"total", e.total}}},
      {"error", optional(e.error)},
      {"created_at", e.created_at},
      {"started_at", optional(e.started_at)},
      {"finished_at", optional(e.finished_at)},
      {"links", {{"self", self}, {"results", self + "/results"}, {"cancel", self + "/cancel"}}}};
}

ExperimentManager::ExperimentManager(Store& store, SceneLibrary& library,
                                     std::vector<AlgorithmInfo> algorithms,
                                     experiments::StudyRunner runner, ExperimentLimits limits,
                                     std::vector<int> cpus, std::shared_ptr<SlurmExecutor> slurm)
    : store_(store),
      library_(library),
      algorithms_(std::move(algorithms)),
      runner_(std::move(runner)),
      limits_(limits),
      slurm_(std::move(slurm)),
      // On Slurm a worker only waits for its job array, so every active experiment has one.
      pool_(slurm_ ? std::max<std::size_t>(1, limits.max_active) : 1, std::move(cpus)) {}

ExperimentManager::~ExperimentManager() {
  shutdown();
}

ExperimentRecord ExperimentManager::create(const nlohmann::json& body) {
  std::vector<std::string> scenes;
  for (const auto& entry : library_.scenes()) scenes.push_back(entry.scene->id);
  const auto unit_of = [this](const experiments::ExplorationStudyDefinition& d) {
    std::vector<std::shared_ptr<const robot::RobotModel>> robots;
    for (const auto& name : d.scenes) {
      robots.push_back(
          library_.robot(d.robot.empty() ? library_.scene(name).scene->robot : d.robot));
    }
    return experiments::studyEnergyUnit(robots, "energy_unit");
  };
  const ExperimentRequest request =
      experimentRequestFromJson(body, algorithms_, scenes, limits_.max_runs, unit_of);
  // The robot exists and fits every scene (400 unknown_robot / 422 invalid_scenario at robot).
  (void)environment(request.definition);
  ExperimentRecord record;
  record.id = newRunId();
  record.created_at = nowRfc3339();
  record.label = request.label;
  record.definition = studyDefinitionJson(request.definition);
  record.total = static_cast<std::int64_t>(experiments::studyRuns(request.definition).size());
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (shutting_down_) throw HttpError(503, "shutting_down", "the server is shutting down");
    if (active_.size() >= limits_.max_active) {
      throw HttpError(429, "too_many_experiments",
                      std::to_string(active_.size()) + " experiments are queued or running (at " +
                          "most " + std::to_string(limits_.max_active) +
                          "); retry when one has finished")
          .withHeader("Retry-After", "60");
    }
    store_.experiments().insert(record);
    active_[record.id] = Active{std::make_shared<CancelToken>(), false};
  }
  enqueue(record);
  return record;
}

void ExperimentManager::enqueue(const ExperimentRecord& record) {
  std::shared_ptr<CancelToken> cancel;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto& slot = active_[record.id];
    if (!slot.cancel) slot.cancel = std::make_shared<CancelToken>();
    cancel = slot.cancel;
  }
  pool_.submit([this, record, cancel]() mutable {
    execute(std::move(record), cancel);
  });
}

void ExperimentManager::resume(const std::vector<std::string>& ids) {
  for (const auto& id : ids) {
    std::optional<ExperimentRecord> record = store_.experiments().get(id);
    if (!record || record->status != RunStatus::kQueued) continue;
    try {
      environment(studyDefinitionFromJson(record->definition, "definition"));
    } catch (const Error& e) {
      record->status = RunStatus::kInterrupted;
      record->error = std::string("cannot resume after restart: ") + e.what();
      record->finished_at = nowRfc3339();
      store_.experiments().update(*record);
      continue;
    }
    enqueue(*record);
  }
}

experiments::StudyEnvironment ExperimentManager::environment(
    const experiments::ExplorationStudyDefinition& d) const {
  experiments::StudyEnvironment env;
  env.algorithms = algorithms_;
  for (const auto& name : d.scenes) {
    auto scene = library_.scene(name).scene;
    if (!d.robot.empty()) {
      scene = io::placeRobot(scene, *library_.robot(d.robot), ErrorCode::kInvalidScenario, "robot",
                             io::kPlacementMargin, library_.robot(scene->robot).get());
    }
    env.scenes[name] = scene;
    env.robots[scene->robot] = library_.robot(scene->robot);
  }
  env.runner = runner_;
  return env;
}

void ExperimentManager::execute(ExperimentRecord record,
                                const std::shared_ptr<CancelToken>& cancel) {
  // Whatever fails below, the experiment leaves the active set; nothing escapes the worker.
  struct Release {
    ExperimentManager& manager;
    const std::string& id;
    ~Release() {
      std::lock_guard<std::mutex> lock(manager.mutex_);
      manager.active_.erase(id);
    }
  } release{*this, record.id};
  {
    std::lock_guard<std::mutex> lock(mutex_);
    // Shutdown: it stays queued for the next start; canceled while queued: cancel() has
    // recorded it.
    if (shutting_down_ || cancel->canceled()) return;
    active_[record.id].started = true;
  }
  lowerThreadPriority();
  try {
    record.status = RunStatus::kRunning;
    if (record.started_at.empty()) record.started_at = nowRfc3339();
    store_.experiments().update(record);
    const experiments::ExplorationStudyDefinition d =
        studyDefinitionFromJson(record.definition, "definition");
    const std::string dir = store_.experiments().dir(record.id);
    claimStudyDirectory(dir, d);
    const auto progress = [&](long done, long total) {
      if (done == record.done && total == record.total) return;
      record.done = done;
      record.total = total;
      store_.experiments().update(record);
    };
    if (slurm_) {
      for (const auto& name : d.scenes) {
        TAUEX_CHECK(library_.scene(name).builtin, ErrorCode::kInvalidArgument, "scenes",
                    "'" + name +
                        "' is an uploaded scene; the Slurm executor's tasks load the "
                        "built-in scenes only");
      }
      slurm_->run(
          record.id, d, dir, *cancel,
          [this] {
            return shutting_down_.load();
          },
          progress);
    } else {
      experiments::runStudy(
          d, {0, 1}, environment(d), dir, 1,
          [&](long done, long total, const experiments::StudyRunKey&) {
            progress(done, total);
          },
          cancel.get());
    }
    if (cancel->canceled()) {
      // Shutdown: queued again, to resume on the next start. Cancel: the end.
      record.status = shutting_down_ ? RunStatus::kQueued : RunStatus::kCanceled;
    } else {
      if (slurm_) {
        // The array has ended: every run must be there, else say what the tasks ended as.
        const auto missing = experiments::missingRuns(d, dir);
        const std::string job = store_.experiments().jobs(record.id).value("array_job", "");
        TAUEX_CHECK(missing.empty(), ErrorCode::kInvalidArgument, "slurm",
                    std::to_string(missing.size()) + " of " + std::to_string(record.total) +
                        " runs are missing after Slurm job " + job + " ended (" +
                        slurm_->taskSummary(job) + "); see " + dir + "/slurm");
      }
      writeStudyResults(dir, experiments::loadStudyResults(d, dir));
      record.status = RunStatus::kSucceeded;
    }
  } catch (const std::exception& e) {
    const auto* storage = dynamic_cast<const StorageError*>(&e);
    record.status = RunStatus::kFailed;
    record.error = storage != nullptr && storage->full()
                       ? std::string("storage_full: the data directory is full (") + e.what() + ")"
                       : std::string(e.what());
  }
  if (isTerminal(record.status)) record.finished_at = nowRfc3339();
  try {
    store_.experiments().update(record);
  } catch (const std::exception& e) {
    std::cerr << "tauex serve: experiment " << record.id << ": cannot record its end ("
              << runStatusName(record.status) << "): " << e.what() << "\n";
  }
}

ExperimentRecord ExperimentManager::get(const std::string& id) const {
  std::optional<ExperimentRecord> e = store_.experiments().get(id);
  if (!e) throw HttpError(404, "experiment_not_found", "no experiment with id '" + id + "'");
  return *e;
}

ExperimentRecord ExperimentManager::cancel(const std::string& id) {
  ExperimentRecord e = get(id);
  if (isTerminal(e.status)) {
    throw HttpError(409, "experiment_finished",
                    "experiment '" + id + "' has ended already (" + runStatusName(e.status) + ")");
  }
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = active_.find(id);
  if (it == active_.end()) return e;
  it->second.cancel->cancel();
  if (!it->second.started) {
    // Not started yet: canceled now (the worker drops it when it comes to it).
    e.status = RunStatus::kCanceled;
    e.finished_at = nowRfc3339();
    store_.experiments().update(e);
  }
  return e;
}

void ExperimentManager::remove(const std::string& id) {
  // Under the lock, so that no cancel() of a queued experiment writes its record meanwhile.
  std::lock_guard<std::mutex> lock(mutex_);
  const ExperimentRecord e = get(id);
  if (!isTerminal(e.status)) {
    throw HttpError(
        409, "experiment_active",
        "experiment '" + id + "' is " + runStatusName(e.status) + "; cancel it before deleting it");
  }
  store_.experiments().remove(id);
}

std::string ExperimentManager::resultsDir(const std::string& id) const {
  const ExperimentRecord e = get(id);
  if (!isTerminal(e.status)) {
    throw HttpError(409, "experiment_not_finished",
                    "experiment '" + id + "' is " + runStatusName(e.status) + " (" +
                        std::to_string(e.done) + " of " + std::to_string(e.total) +
                        " runs done); its results come when it " + "has succeeded")
        .withHeader("Retry-After", "5");
  }
  if (e.status != RunStatus::kSucceeded) {
    throw HttpError(409, "experiment_has_no_results",
                    "experiment '" + id + "' ended " + runStatusName(e.status) +
                        " and has no results" + (e.error.empty() ? "" : ": " + e.error));
  }
  return store_.experiments().dir(id);
}

std::size_t ExperimentManager::activeExperiments() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return active_.size();
}

void ExperimentManager::shutdown() {
  if (shutting_down_.exchange(true)) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto& [id, a] : active_) {
      if (a.started) a.cancel->cancel();
    }
  }
  pool_.stop();
}

}  // namespace tauex::server
