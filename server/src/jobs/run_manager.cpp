#include "jobs/run_manager.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>

#include "http/problem.hpp"
#include "jobs/run_metrics.hpp"
#include "storage/durable_file.hpp"
#include "storage/run_csv.hpp"
#include "tauex/io/json_reader.hpp"
#include "tauex/io/run_request_io.hpp"
#include "tauex/io/scene_placement.hpp"

namespace tauex::server {

std::string newRunId() {
  static std::mutex mutex;
  static std::random_device device;
  static std::mt19937_64 engine(device());
  std::lock_guard<std::mutex> lock(mutex);
  char id[17];
  std::snprintf(id, sizeof id, "%016llx", static_cast<unsigned long long>(engine()));
  return id;
}

namespace {

// Files in a run's directory that keep what its stream showed when it ended.
constexpr const char* kPictureState = "stream_state.json";
constexpr const char* kPictureVoxels = "stream_voxels.bin";

}  // namespace

nlohmann::json runJson(const RunRecord& run) {
  const auto optional = [](const std::string& s) {
    return s.empty() ? nlohmann::json() : nlohmann::json(s);
  };
  nlohmann::json j = run.request;
  j.update({{"id", run.id},
            {"status", runStatusName(run.status)},
            {"progress", run.progress},
            {"stop_reason", optional(run.stop_reason)},
            {"metrics", run.metrics},
            {"error", optional(run.error)},
            {"created_at", run.created_at},
            {"started_at", optional(run.started_at)},
            {"finished_at", optional(run.finished_at)},
            {"links",
             {{"self", "/api/v1/runs/" + run.id},
              {"stream", "/api/v1/runs/" + run.id + "/stream"},
              {"trace", "/api/v1/runs/" + run.id + "/trace"},
              {"trajectory", "/api/v1/runs/" + run.id + "/trajectory"},
              {"map", "/api/v1/runs/" + run.id + "/map"}}}});
  return j;
}

RunManager::RunManager(Store& store, SceneLibrary& library, std::vector<AlgorithmInfo> algorithms,
                       std::size_t max_runs, std::vector<int> cpus, RunExecutor executor)
    : store_(store),
      library_(library),
      algorithms_(std::move(algorithms)),
      executor_(std::move(executor)),
      max_runs_(std::max<std::size_t>(1, max_runs)),
      pool_(max_runs_, std::move(cpus)) {}

RunManager::~RunManager() {
  shutdown();
}

RunRecord RunManager::create(const nlohmann::json& body) {
  RunRecord run;
  run.request = io::runRequestToJson(library_.runRequest(body, algorithms_));
  run.id = newRunId();
  run.created_at = nowRfc3339();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (shutting_down_) throw HttpError(503, "shutting_down", "the server is shutting down");
    if (active_.size() >= max_runs_) {
      throw HttpError(429, "too_many_runs",
                      std::to_string(active_.size()) + " runs are active (at most " +
                          std::to_string(max_runs_) + "); retry when one has finished")
          .withHeader("Retry-After", "5");
    }
    store_.runs().insert(run);
  }
  enqueue(run, runSetup(run));
  return run;
}

session::RunSetup RunManager::runSetup(const RunRecord& record) const {
  session::RunSetup setup;
  setup.request = library_.runRequest(record.request, algorithms_);
  setup.robot = library_.robot(setup.request.robot);
  const auto own = library_.scene(setup.request.scene).scene;
  setup.scene = io::placeRobot(own, *setup.robot, ErrorCode::kInvalidScenario, "robot",
                               io::kPlacementMargin, library_.robot(own->robot).get());
  // Several runs may share the machine: each scores its tree on one thread.
  setup.threads = 1;
  return setup;
}

std::shared_ptr<RunHub> RunManager::makeHub(const RunRecord& record) const {
  StreamInfo info;
  info.run_id = record.id;
  info.robot = record.request.value("robot", "");
  info.scene = record.request.value("scene", "");
  info.algorithm = record.request.value("algorithm", "");
  try {
    const auto scene = library_.scene(info.scene).scene;
    // The run's octree cell size: its declared parameter when the algorithm has one.
    const nlohmann::json params = record.request.value("params", nlohmann::json::object());
    const auto resolution = params.find("resolution");
    info.map_resolution =
        resolution != params.end() && resolution->is_number() ? resolution->get<double>() : 0.04;
    for (int i = 0; i < 3; ++i) {
      info.map_min[i] = scene->workspace.min[i];
      info.map_max[i] = scene->workspace.max[i];
    }
  } catch (const Error&) {
    // A stored run whose uploaded scene is gone still has a stream, without map bounds.
  }
  auto hub = std::make_shared<RunHub>(info);
  // A run that ended in an earlier process (or before its hub was dropped) shows the picture
  // its viewers last saw.
  if (isTerminal(record.status)) {
    const std::string dir = store_.runs().dir(record.id);
    std::error_code ec;
    if (std::filesystem::exists(dir + "/" + kPictureVoxels, ec)) {
      try {
        hub->restorePicture(
            io::parseJson(io::readTextFile(dir + "/" + kPictureState), kPictureState),
            io::readTextFile(dir + "/" + kPictureVoxels));
      } catch (const std::exception& e) {
        std::cerr << "tauex serve: run " << record.id << ": stored picture: " << e.what() << "\n";
        throw HttpError(500, "stream_unavailable",
                        "the stored picture of run '" + record.id +
                            "' cannot be read (its files are damaged); its record, trace and "
                            "trajectory are unaffected");
      }
    }
  }
  hub->publishStatus(record.status, record.progress);
  return hub;
}

void RunManager::enqueue(const RunRecord& record, session::RunSetup setup) {
  auto cancel = std::make_shared<CancelToken>();
  auto hub = makeHub(record);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    active_[record.id] = Active{cancel, false};
    hubs_[record.id] = CachedHub{hub, ++hub_clock_};
  }
  pool_.submit([this, record, setup = std::move(setup), cancel, hub]() mutable {
    execute(std::move(record), setup, cancel, hub);
  });
}

void RunManager::resume(const std::vector<std::string>& run_ids) {
  for (const auto& id : run_ids) {
    std::optional<RunRecord> record = store_.runs().get(id);
    if (!record || record->status != RunStatus::kQueued) continue;
    try {
      enqueue(*record, runSetup(*record));
    } catch (const Error& e) {
      record->status = RunStatus::kFailed;
      record->stop_reason = stopReasonName(StopReason::kFailed);
      record->error = std::string("cannot resume after restart: ") + e.what();
      record->finished_at = nowRfc3339();
      store_.runs().update(*record);
    }
  }
}

/// Forwards a run's events to its hub and records its trace and trajectory.
class RecordingSink : public EventSink {
 public:
  RecordingSink(Store& store, RunRecord& record, RunHub& hub, const std::string& trace_file)
      : store_(store),
        record_(record),
        hub_(hub),
        trace_file_(trace_file, std::ios::trunc),
        trace_csv_(trace_file_) {}

  void onEvent(const Event& event) override {
    trace_csv_.onEvent(event);
    if (const auto* scan = std::get_if<ScanApplied>(&event)) {
      row_.step = scan->step;
      row_.t = scan->t;
      row_.explored = scan->volumes.explored;
      row_.unknown = scan->volumes.unknown;
      store_.runs().appendTrace(record_.id, {row_});
      row_.torque_ratio = 0.0;
    } else if (const auto* energy = std::get_if<EnergySpent>(&event)) {
      row_.energy = energy->energy;
      row_.t = energy->t;
      row_.torque_ratio = std::max(row_.torque_ratio, energy->torque_ratio);
    } else if (const auto* moved = std::get_if<RobotMoved>(&event)) {
      std::vector<std::pair<double, std::vector<double>>> samples;
      for (std::size_t i = 0; i < moved->q.size(); ++i) {
        const VecX& q = moved->q[i];
        samples.emplace_back(i < moved->t.size() ? moved->t[i] : 0.0,
                             std::vector<double>(q.data(), q.data() + q.size()));
      }
      store_.runs().appendTrajectory(record_.id, samples);
    }
    hub_.onEvent(event);
  }

 private:
  Store& store_;
  RunRecord& record_;
  RunHub& hub_;
  std::ofstream trace_file_;  ///< the run directory's trace.csv, as `tauex run` writes it
  TraceCsvWriter trace_csv_;
  TraceRow row_;
};

void RunManager::execute(RunRecord record, const session::RunSetup& setup,
                         std::shared_ptr<CancelToken> cancel, std::shared_ptr<RunHub> hub) {
  // Whatever fails below, the run leaves the active set (its slot is freed) and its end is
  // recorded as far as the disk allows; nothing escapes to the worker.
  struct Release {
    RunManager& manager;
    const std::string& id;
    ~Release() {
      std::lock_guard<std::mutex> lock(manager.mutex_);
      manager.active_.erase(id);
      manager.evictIdleHubsLocked();
    }
  } release{*this, record.id};
  const std::string run_dir = store_.runs().dir(record.id);
  const auto finish = [&] {
    try {
      const auto [state, voxels] = hub->finalPicture();
      writeFileDurably(run_dir + "/" + kPictureState, state.dump());
      writeFileDurably(run_dir + "/" + kPictureVoxels, voxels);
    } catch (const StorageError& e) {
      // The stored picture is optional (a later viewer sees the run without its map); the
      // record is not.
      std::error_code ec;
      std::filesystem::remove(run_dir + "/" + kPictureVoxels, ec);
      std::cerr << "tauex serve: run " << record.id << ": " << e.what() << "\n";
      if (e.full() && record.status == RunStatus::kSucceeded) {
        record.status = RunStatus::kFailed;
        record.stop_reason = "storage_full";
        record.error = std::string(
                           "storage_full: the data directory is full; the run's final "
                           "picture could not be stored (") +
                       e.what() + ")";
      }
    }
    try {
      store_.runs().update(record);
    } catch (const std::exception& e) {
      std::cerr << "tauex serve: run " << record.id << ": cannot record its end ("
                << runStatusName(record.status) << "): " << e.what() << "\n";
    }
    hub->publishStatus(record.status, record.progress);
  };
  if (shutting_down_) return;  // stays queued for the next start
  if (cancel->canceled()) {
    record.status = RunStatus::kCanceled;
    record.stop_reason = stopReasonName(StopReason::kCanceled);
    record.finished_at = nowRfc3339();
    return finish();
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    active_[record.id].started = true;
  }
  try {
    record.status = RunStatus::kRunning;
    record.started_at = nowRfc3339();
    store_.runs().update(record);
    hub->publishStatus(record.status, record.progress);
    RecordingSink sink(store_, record, *hub, run_dir + "/" + kTraceCsvFile);
    const runs::RunOutcome outcome = executor_(setup, sink, cancel.get(), run_dir);
    record.status = outcome.status;
    record.stop_reason = stopReasonName(outcome.finished.reason);
    record.metrics = outcomeMetrics(outcome);
    record.error = outcome.status != RunStatus::kFailed ? ""
                   : outcome.finished.message.empty()   ? record.stop_reason
                                                        : outcome.finished.message;
  } catch (const std::exception& e) {
    // A full data directory stops the run at what it had recorded; the record says so.
    const auto* storage = dynamic_cast<const StorageError*>(&e);
    const bool full = storage != nullptr && storage->full();
    record.status = RunStatus::kFailed;
    record.stop_reason = full ? "storage_full" : stopReasonName(StopReason::kFailed);
    record.metrics = nlohmann::json::object();
    record.error = full ? std::string(
                              "storage_full: the data directory is full; the run "
                              "stopped at what it had recorded (") +
                              e.what() + ")"
                        : std::string(e.what());
  }
  if (shutting_down_ && record.status == RunStatus::kCanceled) {
    record.status = RunStatus::kInterrupted;
    record.stop_reason = "server_shutdown";
  }
  record.progress = record.status == RunStatus::kSucceeded ? 1.0 : record.progress;
  record.finished_at = nowRfc3339();
  finish();
}

RunRecord RunManager::get(const std::string& id) const {
  std::optional<RunRecord> r = store_.runs().get(id);
  if (!r) throw HttpError(404, "run_not_found", "no run with id '" + id + "'");
  return *r;
}

RunRecord RunManager::cancel(const std::string& id) {
  RunRecord r = get(id);
  if (isTerminal(r.status)) {
    throw HttpError(409, "run_finished",
                    "run '" + id + "' has ended already (" + runStatusName(r.status) + ")");
  }
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = active_.find(id);
  if (it != active_.end()) it->second.cancel->cancel();
  return r;
}

void RunManager::remove(const std::string& id) {
  const RunRecord r = get(id);
  if (!isTerminal(r.status)) {
    throw HttpError(
        409, "run_active",
        "run '" + id + "' is " + runStatusName(r.status) + "; cancel it before deleting it");
  }
  store_.runs().remove(id);
  std::lock_guard<std::mutex> lock(mutex_);
  hubs_.erase(id);
}

std::shared_ptr<RunHub> RunManager::hub(const std::string& id) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = hubs_.find(id);
    if (it != hubs_.end()) {
      it->second.used = ++hub_clock_;
      return it->second.hub;
    }
  }
  auto h = makeHub(get(id));
  std::lock_guard<std::mutex> lock(mutex_);
  const auto [it, inserted] = hubs_.emplace(id, CachedHub{h, ++hub_clock_});
  if (inserted) evictIdleHubsLocked();
  return it->second.hub;
}

void RunManager::evictIdleHubsLocked() {
  // The hubs of active runs stay; of the others the least recently used go beyond the bound
  // (their viewers keep their own reference; the next viewer rebuilds one from the files).
  std::size_t idle = hubs_.size() - std::min(hubs_.size(), active_.size());
  while (idle > kMaxIdleHubs) {
    auto oldest = hubs_.end();
    for (auto it = hubs_.begin(); it != hubs_.end(); ++it) {
      if (active_.count(it->first) != 0) continue;
      if (oldest == hubs_.end() || it->second.used < oldest->second.used) oldest = it;
    }
    if (oldest == hubs_.end()) return;
    hubs_.erase(oldest);
    --idle;
  }
}

std::size_t RunManager::activeRuns() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return active_.size();
}

void RunManager::shutdown() {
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
