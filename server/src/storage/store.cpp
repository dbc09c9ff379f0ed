#include "storage/store.hpp"

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>

#include <sqlite3.h>

#include "storage/durable_file.hpp"
#include "storage/sqlite.hpp"
#include "tauex/core/error.hpp"

namespace tauex::server {

namespace fs = std::filesystem;
using sqlite::execSql;
using sqlite::Statement;

std::string nowRfc3339() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  const auto ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900,
                tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, static_cast<int>(ms));
  return buf;
}

namespace {

constexpr std::size_t kReserveBytes = 1u << 20;  ///< space held back to record failures
constexpr const char* kReserveFile = ".space-reserve";

}  // namespace

Store::Store(const std::string& data_dir) : data_dir_(data_dir) {
  std::error_code ec;
  fs::create_directories(data_dir_, ec);
  TAUEX_CHECK(!ec, ErrorCode::kIoError, data_dir_,
              "cannot create the data directory: " + ec.message());
  const std::string path = (fs::path(data_dir_) / "tauex.db").string();
  if (sqlite3_open_v2(path.c_str(), &db_,
                      SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_FULLMUTEX,
                      nullptr) != SQLITE_OK) {
    const std::string message = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw Error(ErrorCode::kIoError, path, "cannot open the database: " + message);
  }
  sqlite3_busy_timeout(db_, 5000);
  exec("PRAGMA journal_mode=WAL");
  exec("PRAGMA synchronous=FULL");
  exec("PRAGMA foreign_keys=ON");
  exec(
      "CREATE TABLE IF NOT EXISTS scenes (id TEXT PRIMARY KEY, ordinal INTEGER NOT NULL, "
      "upload TEXT NOT NULL, created_at TEXT NOT NULL)");
  exec(
      "CREATE TABLE IF NOT EXISTS runs (id TEXT PRIMARY KEY, ordinal INTEGER NOT NULL UNIQUE, "
      "created_at TEXT NOT NULL, started_at TEXT NOT NULL, finished_at TEXT NOT NULL, "
      "kind TEXT NOT NULL, robot TEXT NOT NULL, scene TEXT NOT NULL, algorithm TEXT NOT NULL, "
      "params TEXT NOT NULL, energy_max REAL NOT NULL, time_max REAL NOT NULL, "
      "seed TEXT NOT NULL, label TEXT NOT NULL, status TEXT NOT NULL, progress REAL NOT NULL, "
      "stop_reason TEXT NOT NULL, metrics TEXT NOT NULL, error TEXT NOT NULL)");
  exec("CREATE INDEX IF NOT EXISTS runs_status ON runs(status, ordinal)");
  exec(
      "CREATE TABLE IF NOT EXISTS traces (run_id TEXT NOT NULL REFERENCES runs(id) ON DELETE "
      "CASCADE, step INTEGER NOT NULL, t REAL NOT NULL, energy REAL NOT NULL, explored REAL NOT "
      "NULL, unknown REAL NOT NULL)");
  exec("CREATE INDEX IF NOT EXISTS traces_run ON traces(run_id)");
  // Added with torque admissibility: older databases gain the column (0 for their rows).
  {
    bool has_torque_ratio = false;
    Statement columns(db_, "PRAGMA table_info(traces)");
    while (columns.step()) has_torque_ratio |= columns.text(1) == "torque_ratio";
    if (!has_torque_ratio) {
      exec("ALTER TABLE traces ADD COLUMN torque_ratio REAL NOT NULL DEFAULT 0");
    }
  }
  exec(
      "CREATE TABLE IF NOT EXISTS trajectories (run_id TEXT NOT NULL REFERENCES runs(id) ON "
      "DELETE CASCADE, t REAL NOT NULL, q TEXT NOT NULL)");
  exec("CREATE INDEX IF NOT EXISTS trajectories_run ON trajectories(run_id)");
  // Added with the experiments resource; CREATE ... IF NOT EXISTS migrates older databases.
  exec(
      "CREATE TABLE IF NOT EXISTS experiments (id TEXT PRIMARY KEY, ordinal INTEGER NOT NULL "
      "UNIQUE, created_at TEXT NOT NULL, started_at TEXT NOT NULL, finished_at TEXT NOT NULL, "
      "label TEXT NOT NULL, definition TEXT NOT NULL, status TEXT NOT NULL, done INTEGER NOT "
      "NULL, total INTEGER NOT NULL, error TEXT NOT NULL)");
  exec("CREATE INDEX IF NOT EXISTS experiments_status ON experiments(status, ordinal)");
  // Added with the Slurm executor: the scheduler jobs of an experiment.
  exec(
      "CREATE TABLE IF NOT EXISTS experiment_jobs (experiment_id TEXT PRIMARY KEY REFERENCES "
      "experiments(id) ON DELETE CASCADE, jobs TEXT NOT NULL)");
  // Added with robot uploads (POST /robots).
  exec(
      "CREATE TABLE IF NOT EXISTS robots (id TEXT PRIMARY KEY, ordinal INTEGER NOT NULL, "
      "upload TEXT NOT NULL, created_at TEXT NOT NULL)");
  if (sqlite3_open_v2(path.c_str(), &reader_, SQLITE_OPEN_READONLY | SQLITE_OPEN_FULLMUTEX,
                      nullptr) != SQLITE_OK) {
    const std::string message = reader_ ? sqlite3_errmsg(reader_) : "out of memory";
    sqlite3_close(reader_);
    sqlite3_close(db_);
    reader_ = nullptr;
    db_ = nullptr;
    throw Error(ErrorCode::kIoError, path, "cannot open the database for reading: " + message);
  }
  sqlite3_busy_timeout(reader_, 5000);
  holdReserve();
}

Store::~Store() {
  sqlite3_close(reader_);
  sqlite3_close(db_);
}

void Store::exec(const char* sql) const {
  execSql(db_, sql);
}

void Store::holdReserve() {
  if (reserve_held_) return;
  try {
    writeFileDurably((fs::path(data_dir_) / kReserveFile).string(),
                     std::string(kReserveBytes, '\0'));
    reserve_held_ = true;
  } catch (const StorageError&) {
    // No space for it now: taken again after a later successful insert.
  }
}

bool Store::releaseReserve() {
  if (!reserve_held_) return false;
  std::error_code ec;
  fs::remove(fs::path(data_dir_) / kReserveFile, ec);
  reserve_held_ = false;
  return true;
}

void Store::writeWithReserve(const std::function<void()>& write) {
  try {
    write();
  } catch (const StorageError& e) {
    if (!e.full() || !releaseReserve()) throw;
    write();
  }
}

std::string Store::runDir(const std::string& run_id) const {
  const fs::path dir = fs::path(data_dir_) / "runs" / run_id;
  std::error_code ec;
  fs::create_directories(dir, ec);
  return dir.string();
}

std::vector<std::string> Store::recover() {
  std::lock_guard<std::mutex> lock(mutex_);
  Statement mark(db_,
                 "UPDATE runs SET status='interrupted', stop_reason='server_restart', "
                 "finished_at=? WHERE status='running'");
  mark.bind(1, nowRfc3339()).step();
  std::vector<std::string> queued;
  Statement q(db_, "SELECT id FROM runs WHERE status='queued' ORDER BY ordinal");
  while (q.step()) queued.push_back(q.text(0));
  std::lock_guard<std::mutex> cache_lock(cache_mutex_);
  cache_.clear();
  ++cache_generation_;
  return queued;
}

void Store::putUpload(const char* table, const std::string& id, const nlohmann::json& upload) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::string t(table);
  const std::string sql = "INSERT INTO " + t + " (id, ordinal, upload, created_at) VALUES (?, " +
                          "(SELECT COALESCE(MAX(ordinal), 0) + 1 FROM " + t + "), ?, ?)";
  Statement s(db_, sql.c_str());
  s.bind(1, id).bind(2, upload.dump()).bind(3, nowRfc3339()).step();
}

std::vector<std::pair<std::string, nlohmann::json>> Store::uploads(const char* table) const {
  std::lock_guard<std::mutex> lock(read_mutex_);
  std::vector<std::pair<std::string, nlohmann::json>> out;
  const std::string sql = "SELECT id, upload FROM " + std::string(table) + " ORDER BY ordinal";
  Statement s(reader_, sql.c_str());
  while (s.step()) out.emplace_back(s.text(0), nlohmann::json::parse(s.text(1)));
  return out;
}

void Store::putScene(const std::string& id, const nlohmann::json& upload) {
  putUpload("scenes", id, upload);
}

std::vector<std::pair<std::string, nlohmann::json>> Store::scenes() const {
  return uploads("scenes");
}

void Store::putRobot(const std::string& id, const nlohmann::json& upload) {
  putUpload("robots", id, upload);
}

std::vector<std::pair<std::string, nlohmann::json>> Store::robots() const {
  return uploads("robots");
}

}  // namespace tauex::server
