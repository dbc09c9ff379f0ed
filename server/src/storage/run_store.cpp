#include <filesystem>

#include "storage/sqlite.hpp"
#include "storage/store.hpp"

// The run records of the store, with their traces and trajectories.

namespace tauex::server {

namespace fs = std::filesystem;
using sqlite::Statement;
using sqlite::statusColumn;
using sqlite::Transaction;

namespace {

constexpr const char* kRunColumns =
    "id, ordinal, created_at, started_at, finished_at, kind, robot, scene, algorithm, params, "
    "energy_max, time_max, seed, label, status, progress, stop_reason, metrics, error";

RunRecord readRun(const Statement& s) {
  RunRecord r;
  r.id = s.text(0);
  r.ordinal = s.integer(1);
  r.created_at = s.text(2);
  r.started_at = s.text(3);
  r.finished_at = s.text(4);
  r.kind = s.text(5);
  r.robot = s.text(6);
  r.scene = s.text(7);
  r.algorithm = s.text(8);
  r.params = nlohmann::json::parse(s.text(9));
  r.energy_max = s.real(10);
  r.time_max = s.real(11);
  r.seed = static_cast<std::uint64_t>(std::stoull(s.text(12)));
  r.label = s.text(13);
  r.status = statusColumn(s.text(14));
  r.progress = s.real(15);
  r.stop_reason = s.text(16);
  r.metrics = nlohmann::json::parse(s.text(17));
  r.error = s.text(18);
  return r;
}

}  // namespace

void Store::insertRun(RunRecord& run) {
  std::lock_guard<std::mutex> lock(mutex_);
  {
    Statement next(db_, "SELECT COALESCE(MAX(ordinal), 0) + 1 FROM runs");
    next.step();
    run.ordinal = next.integer(0);
  }
  Statement s(db_,
              "INSERT INTO runs (id, ordinal, created_at, started_at, finished_at, kind, robot, "
              "scene, algorithm, params, energy_max, time_max, seed, label, status, progress, "
              "stop_reason, metrics, error) VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)");
  s.bind(1, run.id)
      .bind(2, run.ordinal)
      .bind(3, run.created_at)
      .bind(4, run.started_at)
      .bind(5, run.finished_at)
      .bind(6, run.kind)
      .bind(7, run.robot)
      .bind(8, run.scene)
      .bind(9, run.algorithm)
      .bind(10, run.params.dump())
      .bind(11, run.energy_max)
      .bind(12, run.time_max)
      .bind(13, std::to_string(run.seed))
      .bind(14, run.label)
      .bind(15, runStatusName(run.status))
      .bind(16, run.progress)
      .bind(17, run.stop_reason)
      .bind(18, run.metrics.dump())
      .bind(19, run.error)
      .step();
  holdReserve();
  std::lock_guard<std::mutex> cache_lock(cache_mutex_);
  ++cache_generation_;
  if (cache_.size() >= kMaxCachedRuns) cache_.clear();
  cache_[run.id] = std::make_shared<const RunRecord>(run);
}

void Store::updateRun(const RunRecord& run) {
  std::lock_guard<std::mutex> lock(mutex_);
  // A run's end must be recorded even on a full disk: the reserve is given up for it.
  writeWithReserve([&] {
    Statement s(db_,
                "UPDATE runs SET started_at=?, finished_at=?, status=?, progress=?, "
                "stop_reason=?, metrics=?, error=? WHERE id=?");
    s.bind(1, run.started_at)
        .bind(2, run.finished_at)
        .bind(3, runStatusName(run.status))
        .bind(4, run.progress)
        .bind(5, run.stop_reason)
        .bind(6, run.metrics.dump())
        .bind(7, run.error)
        .bind(8, run.id)
        .step();
  });
  // The columns above are the only ones a run's life changes; the cached rest stays.
  std::lock_guard<std::mutex> cache_lock(cache_mutex_);
  ++cache_generation_;
  const auto it = cache_.find(run.id);
  if (it == cache_.end()) return;
  auto updated = std::make_shared<RunRecord>(*it->second);
  updated->started_at = run.started_at;
  updated->finished_at = run.finished_at;
  updated->status = run.status;
  updated->progress = run.progress;
  updated->stop_reason = run.stop_reason;
  updated->metrics = run.metrics;
  updated->error = run.error;
  it->second = std::move(updated);
}

std::shared_ptr<const RunRecord> Store::cachedRun(const std::string& id) const {
  std::lock_guard<std::mutex> lock(cache_mutex_);
  const auto it = cache_.find(id);
  return it == cache_.end() ? nullptr : it->second;
}

void Store::cacheRead(std::shared_ptr<const RunRecord> record, std::uint64_t generation) const {
  std::lock_guard<std::mutex> lock(cache_mutex_);
  if (generation != cache_generation_) return;
  if (cache_.size() >= kMaxCachedRuns) cache_.clear();
  cache_.emplace(record->id, std::move(record));
}

std::optional<RunRecord> Store::run(const std::string& id) const {
  if (auto cached = cachedRun(id)) return *cached;
  std::uint64_t generation = 0;
  {
    std::lock_guard<std::mutex> lock(cache_mutex_);
    generation = cache_generation_;
  }
  std::shared_ptr<const RunRecord> record;
  {
    std::lock_guard<std::mutex> lock(read_mutex_);
    Statement s(reader_, (std::string("SELECT ") + kRunColumns + " FROM runs WHERE id=?").c_str());
    s.bind(1, id);
    if (!s.step()) return std::nullopt;
    record = std::make_shared<const RunRecord>(readRun(s));
  }
  cacheRead(record, generation);
  return *record;
}

std::vector<RunRecord> Store::runs(std::size_t limit, std::int64_t before,
                                   const std::string& status, const std::string& scene,
                                   const std::string& algorithm) const {
  std::lock_guard<std::mutex> lock(read_mutex_);
  const std::string sql = std::string("SELECT ") + kRunColumns +
                          " FROM runs WHERE (?1 = 0 OR ordinal < ?1) AND (?2 = '' OR status = ?2)"
                          " AND (?4 = '' OR scene = ?4) AND (?5 = '' OR algorithm = ?5)"
                          " ORDER BY ordinal DESC LIMIT ?3";
  Statement s(reader_, sql.c_str());
  s.bind(1, before).bind(2, status).bind(3, static_cast<std::int64_t>(limit));
  s.bind(4, scene).bind(5, algorithm);
  std::vector<RunRecord> out;
  while (s.step()) out.push_back(readRun(s));
  return out;
}

void Store::deleteRun(const std::string& id) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    Transaction transaction(db_);
    Statement(db_, "DELETE FROM traces WHERE run_id=?").bind(1, id).step();
    Statement(db_, "DELETE FROM trajectories WHERE run_id=?").bind(1, id).step();
    Statement(db_, "DELETE FROM runs WHERE id=?").bind(1, id).step();
    transaction.commit();
    std::lock_guard<std::mutex> cache_lock(cache_mutex_);
    ++cache_generation_;
    cache_.erase(id);
  }
  std::error_code ec;
  fs::remove_all(fs::path(data_dir_) / "runs" / id, ec);
}

void Store::appendTrace(const std::string& run_id, const std::vector<TraceRow>& rows) {
  std::lock_guard<std::mutex> lock(mutex_);
  Transaction transaction(db_);
  for (const auto& r : rows) {
    Statement s(db_,
                "INSERT INTO traces (run_id, step, t, energy, explored, unknown, torque_ratio) "
                "VALUES (?,?,?,?,?,?,?)");
    s.bind(1, run_id)
        .bind(2, static_cast<std::int64_t>(r.step))
        .bind(3, r.t)
        .bind(4, r.energy)
        .bind(5, r.explored)
        .bind(6, r.unknown)
        .bind(7, r.torque_ratio)
        .step();
  }
  transaction.commit();
}

std::vector<TraceRow> Store::trace(const std::string& run_id) const {
  std::lock_guard<std::mutex> lock(read_mutex_);
  Statement s(reader_,
              "SELECT step, t, energy, explored, unknown, torque_ratio FROM traces WHERE run_id=? "
              "ORDER BY rowid");
  s.bind(1, run_id);
  std::vector<TraceRow> out;
  while (s.step()) {
    out.push_back(
        {static_cast<int>(s.integer(0)), s.real(1), s.real(2), s.real(3), s.real(4), s.real(5)});
  }
  return out;
}

void Store::appendTrajectory(const std::string& run_id,
                             const std::vector<std::pair<double, std::vector<double>>>& samples) {
  std::lock_guard<std::mutex> lock(mutex_);
  Transaction transaction(db_);
  for (const auto& [t, q] : samples) {
    Statement s(db_, "INSERT INTO trajectories (run_id, t, q) VALUES (?,?,?)");
    s.bind(1, run_id).bind(2, t).bind(3, nlohmann::json(q).dump()).step();
  }
  transaction.commit();
}

std::vector<std::pair<double, std::vector<double>>> Store::trajectory(
    const std::string& run_id) const {
  std::lock_guard<std::mutex> lock(read_mutex_);
  Statement s(reader_, "SELECT t, q FROM trajectories WHERE run_id=? ORDER BY rowid");
  s.bind(1, run_id);
  std::vector<std::pair<double, std::vector<double>>> out;
  while (s.step()) {
    out.emplace_back(s.real(0), nlohmann::json::parse(s.text(1)).get<std::vector<double>>());
  }
  return out;
}

}  // namespace tauex::server
