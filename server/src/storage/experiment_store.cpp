#include <filesystem>

#include "storage/sqlite.hpp"
#include "storage/store.hpp"

// The experiment records of the store.

namespace tauex::server {

namespace fs = std::filesystem;
using sqlite::Statement;
using sqlite::statusColumn;

namespace {

constexpr const char* kExperimentColumns =
    "id, ordinal, created_at, started_at, finished_at, label, definition, status, done, total, "
    "error";

ExperimentRecord readExperiment(const Statement& s) {
  ExperimentRecord r;
  r.id = s.text(0);
  r.ordinal = s.integer(1);
  r.created_at = s.text(2);
  r.started_at = s.text(3);
  r.finished_at = s.text(4);
  r.label = s.text(5);
  r.definition = nlohmann::json::parse(s.text(6));
  r.status = statusColumn(s.text(7));
  r.done = s.integer(8);
  r.total = s.integer(9);
  r.error = s.text(10);
  return r;
}

}  // namespace

void Store::insertExperiment(ExperimentRecord& e) {
  std::lock_guard<std::mutex> lock(mutex_);
  {
    Statement next(db_, "SELECT COALESCE(MAX(ordinal), 0) + 1 FROM experiments");
    next.step();
    e.ordinal = next.integer(0);
  }
  Statement s(db_,
              "INSERT INTO experiments (id, ordinal, created_at, started_at, finished_at, label, "
              "definition, status, done, total, error) VALUES (?,?,?,?,?,?,?,?,?,?,?)");
  s.bind(1, e.id)
      .bind(2, e.ordinal)
      .bind(3, e.created_at)
      .bind(4, e.started_at)
      .bind(5, e.finished_at)
      .bind(6, e.label)
      .bind(7, e.definition.dump())
      .bind(8, runStatusName(e.status))
      .bind(9, e.done)
      .bind(10, e.total)
      .bind(11, e.error)
      .step();
}

void Store::updateExperiment(const ExperimentRecord& e) {
  std::lock_guard<std::mutex> lock(mutex_);
  writeWithReserve([&] {
    Statement s(db_,
                "UPDATE experiments SET started_at=?, finished_at=?, status=?, done=?, total=?, "
                "error=? WHERE id=?");
    s.bind(1, e.started_at)
        .bind(2, e.finished_at)
        .bind(3, runStatusName(e.status))
        .bind(4, e.done)
        .bind(5, e.total)
        .bind(6, e.error)
        .bind(7, e.id)
        .step();
  });
}

std::optional<ExperimentRecord> Store::experiment(const std::string& id) const {
  std::lock_guard<std::mutex> lock(read_mutex_);
  Statement s(
      reader_,
      (std::string("SELECT ") + kExperimentColumns + " FROM experiments WHERE id=?").c_str());
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  return readExperiment(s);
}

std::vector<ExperimentRecord> Store::experiments(std::size_t limit, std::int64_t before,
                                                 const std::string& status) const {
  std::lock_guard<std::mutex> lock(read_mutex_);
  const std::string sql = std::string("SELECT ") + kExperimentColumns +
                          " FROM experiments WHERE (?1 = 0 OR ordinal < ?1) AND (?2 = '' OR "
                          "status = ?2) ORDER BY ordinal DESC LIMIT ?3";
  Statement s(reader_, sql.c_str());
  s.bind(1, before).bind(2, status).bind(3, static_cast<std::int64_t>(limit));
  std::vector<ExperimentRecord> out;
  while (s.step()) out.push_back(readExperiment(s));
  return out;
}

std::vector<std::string> Store::recoverExperiments() {
  std::lock_guard<std::mutex> lock(mutex_);
  Statement(db_, "UPDATE experiments SET status='queued' WHERE status='running'").step();
  std::vector<std::string> queued;
  Statement q(db_, "SELECT id FROM experiments WHERE status='queued' ORDER BY ordinal");
  while (q.step()) queued.push_back(q.text(0));
  return queued;
}

void Store::deleteExperiment(const std::string& id) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    Statement(db_, "DELETE FROM experiments WHERE id=?").bind(1, id).step();
  }
  std::error_code ec;
  fs::remove_all(fs::path(data_dir_) / "experiments" / id, ec);
}

void Store::setExperimentJobs(const std::string& id, const nlohmann::json& jobs) {
  std::lock_guard<std::mutex> lock(mutex_);
  Statement(db_, "INSERT OR REPLACE INTO experiment_jobs (experiment_id, jobs) VALUES (?, ?)")
      .bind(1, id)
      .bind(2, jobs.dump())
      .step();
}

nlohmann::json Store::experimentJobs(const std::string& id) const {
  std::lock_guard<std::mutex> lock(read_mutex_);
  Statement s(reader_, "SELECT jobs FROM experiment_jobs WHERE experiment_id=?");
  s.bind(1, id);
  if (!s.step()) return nlohmann::json::object();
  return nlohmann::json::parse(s.text(0));
}

std::string Store::experimentDir(const std::string& experiment_id) const {
  const fs::path dir = fs::path(data_dir_) / "experiments" / experiment_id;
  std::error_code ec;
  fs::create_directories(dir, ec);
  return dir.string();
}

}  // namespace tauex::server
