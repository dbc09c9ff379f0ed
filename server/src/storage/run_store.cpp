#include "storage/run_store.hpp"

#include "storage/store.hpp"

namespace tauex::server {

using sqlite::execSql;
using sqlite::Statement;
using sqlite::Transaction;

namespace {

constexpr const char* kRunColumns =
    "id, ordinal, created_at, started_at, finished_at, request, status, progress, stop_reason, "
    "metrics, error";

RunRecord readRun(const Statement& s) {
  RunRecord r;
  r.id = s.text(0);
  r.ordinal = s.integer(1);
  r.created_at = s.text(2);
  r.started_at = s.text(3);
  r.finished_at = s.text(4);
  r.request = nlohmann::json::parse(s.text(5));
  r.status = sqlite::statusColumn(s.text(6));
  r.progress = s.real(7);
  r.stop_reason = s.text(8);
  r.metrics = nlohmann::json::parse(s.text(9));
  r.error = s.text(10);
  return r;
}

bool hasColumn(sqlite3* db, const std::string& table, const std::string& column) {
  Statement columns(db, "PRAGMA table_info(" + table + ")");
  while (columns.step()) {
    if (columns.text(1) == column) return true;
  }
  return false;
}

}  // namespace

RunStore::RunStore(sqlite::Database& database) : database_(database) {
  const auto c = database_.writer();
  execSql(c.db,
          "CREATE TABLE IF NOT EXISTS runs (id TEXT PRIMARY KEY, ordinal INTEGER NOT NULL UNIQUE, "
          "created_at TEXT NOT NULL, started_at TEXT NOT NULL, finished_at TEXT NOT NULL, "
          "request TEXT NOT NULL, status TEXT NOT NULL, progress REAL NOT NULL, "
          "stop_reason TEXT NOT NULL, metrics TEXT NOT NULL, error TEXT NOT NULL)");
  // Databases from before the request was one document (a column per field, budgets of 0 for
  // none): their rows' requests are made of those columns, which are then dropped.
  if (!hasColumn(c.db, "runs", "request")) {
    Transaction migration(c.db);
    execSql(c.db, "ALTER TABLE runs ADD COLUMN request TEXT NOT NULL DEFAULT '{}'");
    execSql(c.db,
            "UPDATE runs SET request = json_object('kind', kind, 'robot', robot, 'scene', scene, "
            "'algorithm', algorithm, 'params', json(params), 'budget', json_patch("
            "CASE WHEN energy_max > 0 THEN json_object('energy_max', json(printf('%!.17g', "
            "energy_max))) ELSE '{}' END, CASE WHEN time_max > 0 THEN json_object('time_max', "
            "json(printf('%!.17g', time_max))) ELSE '{}' END), 'seed', CAST(seed AS INTEGER), "
            "'label', label)");
    for (const char* column : {"kind", "robot", "scene", "algorithm", "params", "energy_max",
                               "time_max", "seed", "label"}) {
      execSql(c.db, std::string("ALTER TABLE runs DROP COLUMN ") + column);
    }
    migration.commit();
  }
  execSql(c.db, "CREATE INDEX IF NOT EXISTS runs_status ON runs(status, ordinal)");
  execSql(c.db,
          "CREATE TABLE IF NOT EXISTS traces (run_id TEXT NOT NULL REFERENCES runs(id) ON DELETE "
          "CASCADE, step INTEGER NOT NULL, t REAL NOT NULL, energy REAL NOT NULL, explored REAL "
          "NOT NULL, unknown REAL NOT NULL)");
  execSql(c.db, "CREATE INDEX IF NOT EXISTS traces_run ON traces(run_id)");
  // Added with torque admissibility: older databases gain the column (0 for their rows).
  if (!hasColumn(c.db, "traces", "torque_ratio")) {
    execSql(c.db, "ALTER TABLE traces ADD COLUMN torque_ratio REAL NOT NULL DEFAULT 0");
  }
  execSql(c.db,
          "CREATE TABLE IF NOT EXISTS trajectories (run_id TEXT NOT NULL REFERENCES runs(id) ON "
          "DELETE CASCADE, t REAL NOT NULL, q TEXT NOT NULL)");
  execSql(c.db, "CREATE INDEX IF NOT EXISTS trajectories_run ON trajectories(run_id)");
}

std::string RunStore::dir(const std::string& run_id) const {
  return database_.folder("runs", run_id);
}

std::vector<std::string> RunStore::recover() {
  const auto c = database_.writer();
  Statement mark(c.db,
                 "UPDATE runs SET status='interrupted', stop_reason='server_restart', "
                 "finished_at=? WHERE status='running'");
  mark.bind(1, nowRfc3339()).step();
  std::vector<std::string> queued;
  Statement q(c.db, "SELECT id FROM runs WHERE status='queued' ORDER BY ordinal");
  while (q.step()) queued.push_back(q.text(0));
  std::lock_guard<std::mutex> cache_lock(cache_mutex_);
  cache_.clear();
  ++cache_generation_;
  return queued;
}

void RunStore::insert(RunRecord& run) {
  const auto c = database_.writer();
  run.ordinal = sqlite::nextOrdinal(c.db, "runs");
  Statement s(c.db,
              std::string("INSERT INTO runs (") + kRunColumns + ") VALUES (?,?,?,?,?,?,?,?,?,?,?)");
  s.bindAll(run.id, run.ordinal, run.created_at, run.started_at, run.finished_at,
            run.request.dump(), runStatusName(run.status), run.progress, run.stop_reason,
            run.metrics.dump(), run.error)
      .step();
  database_.holdReserve();
  std::lock_guard<std::mutex> cache_lock(cache_mutex_);
  ++cache_generation_;
  if (cache_.size() >= kMaxCachedRuns) cache_.clear();
  cache_[run.id] = std::make_shared<const RunRecord>(run);
}

void RunStore::update(const RunRecord& run) {
  const auto c = database_.writer();
  // A run's end must be recorded even on a full disk: the reserve is given up for it.
  database_.writeWithReserve([&] {
    Statement s(c.db,
                "UPDATE runs SET started_at=?, finished_at=?, status=?, progress=?, "
                "stop_reason=?, metrics=?, error=? WHERE id=?");
    s.bindAll(run.started_at, run.finished_at, runStatusName(run.status), run.progress,
              run.stop_reason, run.metrics.dump(), run.error, run.id)
        .step();
  });
  // The columns above are the only ones a run's life changes; the cached rest stays.
  std::lock_guard<std::mutex> cache_lock(cache_mutex_);
  ++cache_generation_;
  const auto it = cache_.find(run.id);
  if (it == cache_.end()) return;
  auto updated = std::make_shared<RunRecord>(run);
  updated->ordinal = it->second->ordinal;
  updated->created_at = it->second->created_at;
  updated->request = it->second->request;
  it->second = std::move(updated);
}

std::shared_ptr<const RunRecord> RunStore::cached(const std::string& id) const {
  std::lock_guard<std::mutex> lock(cache_mutex_);
  const auto it = cache_.find(id);
  return it == cache_.end() ? nullptr : it->second;
}

std::optional<RunRecord> RunStore::get(const std::string& id) const {
  if (auto hit = cached(id)) return *hit;
  std::uint64_t generation = 0;
  {
    std::lock_guard<std::mutex> lock(cache_mutex_);
    generation = cache_generation_;
  }
  std::shared_ptr<const RunRecord> record;
  {
    const auto c = database_.reader();
    Statement s(c.db, std::string("SELECT ") + kRunColumns + " FROM runs WHERE id=?");
    if (!s.bind(1, id).step()) return std::nullopt;
    record = std::make_shared<const RunRecord>(readRun(s));
  }
  {
    // Cached unless a write happened since `generation` was read (the record may be stale).
    std::lock_guard<std::mutex> lock(cache_mutex_);
    if (generation == cache_generation_) {
      if (cache_.size() >= kMaxCachedRuns) cache_.clear();
      cache_.emplace(id, record);
    }
  }
  return *record;
}

std::vector<RunRecord> RunStore::list(std::size_t limit, std::int64_t before,
                                      const std::string& status, const std::string& scene,
                                      const std::string& algorithm) const {
  const auto c = database_.reader();
  Statement s(c.db, std::string("SELECT ") + kRunColumns +
                        " FROM runs WHERE (?1 = 0 OR ordinal < ?1) AND (?2 = '' OR status = ?2)"
                        " AND (?4 = '' OR json_extract(request, '$.scene') = ?4)"
                        " AND (?5 = '' OR json_extract(request, '$.algorithm') = ?5)"
                        " ORDER BY ordinal DESC LIMIT ?3");
  s.bindAll(before, status, static_cast<std::int64_t>(limit), scene, algorithm);
  std::vector<RunRecord> out;
  while (s.step()) out.push_back(readRun(s));
  return out;
}

void RunStore::remove(const std::string& id) {
  {
    const auto c = database_.writer();
    // Its trace and trajectory rows go with it (ON DELETE CASCADE).
    Statement(c.db, "DELETE FROM runs WHERE id=?").bind(1, id).step();
    std::lock_guard<std::mutex> cache_lock(cache_mutex_);
    ++cache_generation_;
    cache_.erase(id);
  }
  database_.removeFolder("runs", id);
}

void RunStore::appendTrace(const std::string& run_id, const std::vector<TraceRow>& rows) {
  const auto c = database_.writer();
  Transaction transaction(c.db);
  for (const auto& r : rows) {
    Statement s(c.db,
                "INSERT INTO traces (run_id, step, t, energy, explored, unknown, torque_ratio) "
                "VALUES (?,?,?,?,?,?,?)");
    s.bindAll(run_id, static_cast<std::int64_t>(r.step), r.t, r.energy, r.explored, r.unknown,
              r.torque_ratio)
        .step();
  }
  transaction.commit();
}

std::vector<TraceRow> RunStore::trace(const std::string& run_id) const {
  const auto c = database_.reader();
  Statement s(c.db,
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

void RunStore::appendTrajectory(
    const std::string& run_id, const std::vector<std::pair<double, std::vector<double>>>& samples) {
  const auto c = database_.writer();
  Transaction transaction(c.db);
  for (const auto& [t, q] : samples) {
    Statement s(c.db, "INSERT INTO trajectories (run_id, t, q) VALUES (?,?,?)");
    s.bindAll(run_id, t, nlohmann::json(q).dump()).step();
  }
  transaction.commit();
}

std::vector<std::pair<double, std::vector<double>>> RunStore::trajectory(
    const std::string& run_id) const {
  const auto c = database_.reader();
  Statement s(c.db, "SELECT t, q FROM trajectories WHERE run_id=? ORDER BY rowid");
  s.bind(1, run_id);
  std::vector<std::pair<double, std::vector<double>>> out;
  while (s.step()) {
    out.emplace_back(s.real(0), nlohmann::json::parse(s.text(1)).get<std::vector<double>>());
  }
  return out;
}

}  // namespace tauex::server
