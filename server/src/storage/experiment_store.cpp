#include "storage/experiment_store.hpp"

namespace tauex::server {

using sqlite::execSql;
using sqlite::Statement;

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
  r.status = sqlite::statusColumn(s.text(7));
  r.done = s.integer(8);
  r.total = s.integer(9);
  r.error = s.text(10);
  return r;
}

}  // namespace

ExperimentStore::ExperimentStore(sqlite::Database& database) : database_(database) {
  const auto c = database_.writer();
  execSql(c.db,
          "CREATE TABLE IF NOT EXISTS experiments (id TEXT PRIMARY KEY, ordinal INTEGER NOT NULL "
          "UNIQUE, created_at TEXT NOT NULL, started_at TEXT NOT NULL, finished_at TEXT NOT NULL, "
          "label TEXT NOT NULL, definition TEXT NOT NULL, status TEXT NOT NULL, done INTEGER NOT "
          "NULL, total INTEGER NOT NULL, error TEXT NOT NULL)");
  execSql(c.db, "CREATE INDEX IF NOT EXISTS experiments_status ON experiments(status, ordinal)");
  // Added with the Slurm executor: the scheduler jobs of an experiment.
  execSql(c.db,
          "CREATE TABLE IF NOT EXISTS experiment_jobs (experiment_id TEXT PRIMARY KEY REFERENCES "
          "experiments(id) ON DELETE CASCADE, jobs TEXT NOT NULL)");
}

void ExperimentStore::insert(ExperimentRecord& e) {
  const auto c = database_.writer();
  e.ordinal = sqlite::nextOrdinal(c.db, "experiments");
  Statement s(c.db, std::string("INSERT INTO experiments (") + kExperimentColumns +
                        ") VALUES (?,?,?,?,?,?,?,?,?,?,?)");
  s.bindAll(e.id, e.ordinal, e.created_at, e.started_at, e.finished_at, e.label,
            e.definition.dump(), runStatusName(e.status), e.done, e.total, e.error)
      .step();
}

void ExperimentStore::update(const ExperimentRecord& e) {
  const auto c = database_.writer();
  database_.writeWithReserve([&] {
    Statement s(c.db,
                "UPDATE experiments SET started_at=?, finished_at=?, status=?, done=?, total=?, "
                "error=? WHERE id=?");
    s.bindAll(e.started_at, e.finished_at, runStatusName(e.status), e.done, e.total, e.error, e.id)
        .step();
  });
}

std::optional<ExperimentRecord> ExperimentStore::get(const std::string& id) const {
  const auto c = database_.reader();
  Statement s(c.db, std::string("SELECT ") + kExperimentColumns + " FROM experiments WHERE id=?");
  if (!s.bind(1, id).step()) return std::nullopt;
  return readExperiment(s);
}

std::vector<ExperimentRecord> ExperimentStore::list(std::size_t limit, std::int64_t before,
                                                    const std::string& status) const {
  const auto c = database_.reader();
  Statement s(c.db, std::string("SELECT ") + kExperimentColumns +
                        " FROM experiments WHERE (?1 = 0 OR ordinal < ?1) AND (?2 = '' OR "
                        "status = ?2) ORDER BY ordinal DESC LIMIT ?3");
  s.bindAll(before, status, static_cast<std::int64_t>(limit));
  std::vector<ExperimentRecord> out;
  while (s.step()) out.push_back(readExperiment(s));
  return out;
}

std::vector<std::string> ExperimentStore::recover() {
  const auto c = database_.writer();
  Statement(c.db, "UPDATE experiments SET status='queued' WHERE status='running'").step();
  std::vector<std::string> queued;
  Statement q(c.db, "SELECT id FROM experiments WHERE status='queued' ORDER BY ordinal");
  while (q.step()) queued.push_back(q.text(0));
  return queued;
}

void ExperimentStore::remove(const std::string& id) {
  {
    const auto c = database_.writer();
    Statement(c.db, "DELETE FROM experiments WHERE id=?").bind(1, id).step();
  }
  database_.removeFolder("experiments", id);
}

void ExperimentStore::setJobs(const std::string& id, const nlohmann::json& jobs) {
  const auto c = database_.writer();
  Statement(c.db, "INSERT OR REPLACE INTO experiment_jobs (experiment_id, jobs) VALUES (?, ?)")
      .bindAll(id, jobs.dump())
      .step();
}

nlohmann::json ExperimentStore::jobs(const std::string& id) const {
  const auto c = database_.reader();
  Statement s(c.db, "SELECT jobs FROM experiment_jobs WHERE experiment_id=?");
  if (!s.bind(1, id).step()) return nlohmann::json::object();
  return nlohmann::json::parse(s.text(0));
}

std::string ExperimentStore::dir(const std::string& experiment_id) const {
  return database_.folder("experiments", experiment_id);
}

}  // namespace tauex::server
