#include "storage/store.hpp"

#include <filesystem>
#include <fstream>
#include <thread>

#include <gtest/gtest.h>
#include <sqlite3.h>

#include "storage/durable_file.hpp"
#include "temp_dir.hpp"

namespace tauex::server {
namespace {

RunRecord runWith(const std::string& id, const std::string& status) {
  RunRecord r;
  r.id = id;
  r.created_at = nowRfc3339();
  r.request = {{"kind", "exploration"},
               {"robot", "arm6"},
               {"scene", "E1"},
               {"algorithm", "exp_tau_rrt_star"},
               {"params", {{"alpha", 0.5}}},
               {"budget", {{"energy_max", 100.0}}},
               {"seed", 42u}};
  r.status = parseRunStatus(status).value();
  return r;
}

TEST(Store, AFailedWriteRollsBackAndLaterWritesCommit) {
  testing::TempDir dir;
  Store store(dir.str());
  // A trace row of an unknown run violates the foreign key: the write fails mid-transaction.
  EXPECT_THROW(store.runs().appendTrace("nobody", {{1, 0.5, 2.0, 0.1, 3.0}}), StorageError);
  EXPECT_THROW(store.runs().appendTrajectory("nobody", {{0.0, {0, 0, 0, 0, 0, 0}}}), StorageError);
  // Later writes are not swallowed by a transaction left open: the reader sees them.
  RunRecord r = runWith("a", "running");
  store.runs().insert(r);
  store.runs().appendTrace("a", {{1, 0.5, 2.0, 0.1, 3.0}});
  store.runs().appendTrajectory("a", {{0.0, {0, 0, 0, 0, 0, 0}}});
  EXPECT_EQ(store.runs().trace("a").size(), 1u);
  EXPECT_EQ(store.runs().trajectory("a").size(), 1u);
  // The space reserve is held in the data directory.
  EXPECT_EQ(std::filesystem::file_size(std::filesystem::path(dir.str()) / ".space-reserve"),
            1u << 20);
}

TEST(Store, TraceRowsKeepTheirTorqueRatioAndOlderDatabasesGainTheColumn) {
  testing::TempDir dir;
  {
    // A database of an earlier version: traces without torque_ratio, one row stored.
    Store store(dir.str());
    RunRecord r = runWith("old", "succeeded");
    store.runs().insert(r);
  }
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open((std::filesystem::path(dir.str()) / "tauex.db").string().c_str(), &db),
              SQLITE_OK);
    const char* sql =
        "DROP TABLE traces; CREATE TABLE traces (run_id TEXT NOT NULL REFERENCES runs(id) ON "
        "DELETE CASCADE, step INTEGER NOT NULL, t REAL NOT NULL, energy REAL NOT NULL, explored "
        "REAL NOT NULL, unknown REAL NOT NULL); INSERT INTO traces VALUES ('old', 1, 0.5, 2.0, "
        "0.1, 3.0);";
    ASSERT_EQ(sqlite3_exec(db, sql, nullptr, nullptr, nullptr), SQLITE_OK);
    sqlite3_close(db);
  }
  Store store(dir.str());
  ASSERT_EQ(store.runs().trace("old").size(), 1u);
  EXPECT_EQ(store.runs().trace("old")[0].torque_ratio, 0.0);
  EXPECT_DOUBLE_EQ(store.runs().trace("old")[0].energy, 2.0);
  RunRecord r = runWith("new", "running");
  store.runs().insert(r);
  store.runs().appendTrace("new", {{1, 0.5, 2.0, 0.1, 3.0, 0.75}});
  ASSERT_EQ(store.runs().trace("new").size(), 1u);
  EXPECT_EQ(store.runs().trace("new")[0].torque_ratio, 0.75);
}

TEST(Store, OlderDatabasesKeepTheirRunRequests) {
  testing::TempDir dir;
  std::filesystem::create_directories(dir.str());
  {
    // A database of an earlier version: the request in a column per field, 0 for no budget.
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open((std::filesystem::path(dir.str()) / "tauex.db").string().c_str(), &db),
              SQLITE_OK);
    const char* sql =
        "CREATE TABLE runs (id TEXT PRIMARY KEY, ordinal INTEGER NOT NULL UNIQUE, created_at TEXT "
        "NOT NULL, started_at TEXT NOT NULL, finished_at TEXT NOT NULL, kind TEXT NOT NULL, robot "
        "TEXT NOT NULL, scene TEXT NOT NULL, algorithm TEXT NOT NULL, params TEXT NOT NULL, "
        "energy_max REAL NOT NULL, time_max REAL NOT NULL, seed TEXT NOT NULL, label TEXT NOT "
        "NULL, status TEXT NOT NULL, progress REAL NOT NULL, stop_reason TEXT NOT NULL, metrics "
        "TEXT NOT NULL, error TEXT NOT NULL); CREATE INDEX runs_status ON runs(status, ordinal); "
        "INSERT INTO runs VALUES ('old', 1, 't0', 't1', 't2', 'exploration', 'arm6', 'E1', 'rf', "
        "'{\"K\":30,\"alpha\":0.1}', 0.1, 0, '42', 'it''s \"old\"', 'succeeded', 1.0, 'budget', "
        "'{\"energy\":1.5}', '');";
    ASSERT_EQ(sqlite3_exec(db, sql, nullptr, nullptr, nullptr), SQLITE_OK);
    sqlite3_close(db);
  }
  Store store(dir.str());
  const RunRecord r = *store.runs().get("old");
  EXPECT_EQ(r.request, nlohmann::json::parse(R"({"kind": "exploration", "robot": "arm6",
      "scene": "E1", "algorithm": "rf", "params": {"K": 30, "alpha": 0.1},
      "budget": {"energy_max": 0.1}, "seed": 42, "label": "it's \"old\""})"));
  EXPECT_EQ(r.request.at("budget").at("energy_max").get<double>(), 0.1);
  EXPECT_EQ(r.status, RunStatus::kSucceeded);
  EXPECT_EQ(r.metrics.at("energy"), 1.5);
  EXPECT_EQ(store.runs().list(10, 0, "", "E1", "rf").size(), 1u);
  RunRecord n = runWith("new", "queued");
  store.runs().insert(n);
  EXPECT_EQ(store.runs().get("new")->request, n.request);
}

TEST(Store, RecoveryInterruptsRunningAndRequeuesQueued) {
  testing::TempDir dir;
  {
    Store store(dir.str());
    for (const auto& [id, status] : std::vector<std::pair<std::string, std::string>>{
             {"a", "succeeded"}, {"b", "running"}, {"c", "queued"}, {"d", "queued"}}) {
      RunRecord r = runWith(id, status);
      store.runs().insert(r);
    }
    store.runs().appendTrace("a", {{1, 0.5, 2.0, 0.1, 3.0}, {2, 1.0, 4.0, 0.2, 2.9}});
    store.runs().appendTrajectory("a", {{0.0, {0, 0, 0, 0, 0, 0}}, {0.1, {1, 2, 3, 4, 5, 6}}});
    std::ofstream(std::filesystem::path(store.runs().dir("a")) / "map.ot") << "octree";
  }  // the process "dies" here with b running
  Store store(dir.str());
  const std::vector<std::string> queued = store.runs().recover();
  EXPECT_EQ(queued, (std::vector<std::string>{"c", "d"}));
  EXPECT_EQ(store.runs().get("b")->status, RunStatus::kInterrupted);
  EXPECT_EQ(store.runs().get("b")->stop_reason, "server_restart");
  EXPECT_FALSE(store.runs().get("b")->finished_at.empty());
  // Finished runs and their data are untouched.
  const RunRecord a = *store.runs().get("a");
  EXPECT_EQ(a.status, RunStatus::kSucceeded);
  EXPECT_EQ(a.request.at("params").at("alpha"), 0.5);
  EXPECT_EQ(a.request.at("seed"), 42u);
  ASSERT_EQ(store.runs().trace("a").size(), 2u);
  EXPECT_DOUBLE_EQ(store.runs().trace("a")[1].energy, 4.0);
  ASSERT_EQ(store.runs().trajectory("a").size(), 2u);
  EXPECT_EQ(store.runs().trajectory("a")[1].second[5], 6.0);
  EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(store.runs().dir("a")) / "map.ot"));
}

TEST(Store, RunsPageNewestFirstWithStatusFilter) {
  testing::TempDir dir;
  Store store(dir.str());
  for (int i = 0; i < 7; ++i) {
    RunRecord r = runWith("r" + std::to_string(i), i % 2 == 0 ? "succeeded" : "failed");
    store.runs().insert(r);
    EXPECT_EQ(r.ordinal, i + 1);
  }
  const std::vector<RunRecord> first = store.runs().list(3, 0, "");
  ASSERT_EQ(first.size(), 3u);
  EXPECT_EQ(first[0].id, "r6");
  EXPECT_EQ(first[2].id, "r4");
  const std::vector<RunRecord> second = store.runs().list(3, first.back().ordinal, "");
  EXPECT_EQ(second[0].id, "r3");
  const std::vector<RunRecord> failed = store.runs().list(10, 0, "failed");
  ASSERT_EQ(failed.size(), 3u);
  for (const auto& r : failed) EXPECT_EQ(r.status, RunStatus::kFailed);
}

TEST(Store, RunsFilteredBySceneAndAlgorithmPageWithTheFilter) {
  testing::TempDir dir;
  Store store(dir.str());
  for (int i = 0; i < 8; ++i) {
    RunRecord r = runWith("r" + std::to_string(i), i % 2 == 0 ? "succeeded" : "failed");
    r.request["scene"] = i < 4 ? "E1" : "E2";
    r.request["algorithm"] = i % 4 < 2 ? "rf" : "exp_tau_rrt_star";
    store.runs().insert(r);
  }
  std::vector<std::string> ids;
  for (const auto& r : store.runs().list(10, 0, "", "E2", "")) ids.push_back(r.id);
  EXPECT_EQ(ids, (std::vector<std::string>{"r7", "r6", "r5", "r4"}));
  ids.clear();
  for (const auto& r : store.runs().list(10, 0, "", "", "rf")) ids.push_back(r.id);
  EXPECT_EQ(ids, (std::vector<std::string>{"r5", "r4", "r1", "r0"}));
  ids.clear();
  for (const auto& r : store.runs().list(10, 0, "succeeded", "E1", "exp_tau_rrt_star")) {
    ids.push_back(r.id);
  }
  EXPECT_EQ(ids, (std::vector<std::string>{"r2"}));
  // The next page of a filtered list continues below the last ordinal with the same filter.
  const std::vector<RunRecord> first = store.runs().list(1, 0, "", "E2", "rf");
  ASSERT_EQ(first.size(), 1u);
  EXPECT_EQ(first[0].id, "r5");
  const std::vector<RunRecord> second = store.runs().list(1, first[0].ordinal, "", "E2", "rf");
  ASSERT_EQ(second.size(), 1u);
  EXPECT_EQ(second[0].id, "r4");
  EXPECT_TRUE(store.runs().list(1, second[0].ordinal, "", "E2", "rf").empty());
  EXPECT_TRUE(store.runs().list(10, 0, "", "nowhere", "").empty());
}

TEST(Store, UpdateAndDelete) {
  testing::TempDir dir;
  Store store(dir.str());
  RunRecord r = runWith("x", "queued");
  store.runs().insert(r);
  r.status = RunStatus::kCanceled;
  r.metrics = {{"energy", 1.5}};
  store.runs().update(r);
  EXPECT_EQ(store.runs().get("x")->status, RunStatus::kCanceled);
  EXPECT_EQ(store.runs().get("x")->metrics.at("energy"), 1.5);
  store.runs().appendTrace("x", {{1, 0, 0, 0, 0}});
  const std::string files = store.runs().dir("x");
  store.runs().remove("x");
  EXPECT_FALSE(store.runs().get("x").has_value());
  EXPECT_TRUE(store.runs().trace("x").empty());
  EXPECT_FALSE(std::filesystem::exists(files));
}

TEST(Store, CachedRecordsAreTheCommittedOnes) {
  testing::TempDir dir;
  Store store(dir.str());
  EXPECT_EQ(store.runs().cached("x"), nullptr);
  RunRecord r = runWith("x", "queued");
  store.runs().insert(r);
  const std::shared_ptr<const RunRecord> inserted = store.runs().cached("x");
  ASSERT_NE(inserted, nullptr);
  r.status = RunStatus::kRunning;
  r.started_at = nowRfc3339();
  r.progress = 0.25;
  r.metrics = {{"energy", 2.5}, {"steps", 3}};
  store.runs().update(r);
  const std::shared_ptr<const RunRecord> updated = store.runs().cached("x");
  ASSERT_NE(updated, nullptr);
  EXPECT_NE(updated, inserted);  // a write makes a new record; the old one is unchanged
  EXPECT_EQ(inserted->status, RunStatus::kQueued);
  EXPECT_EQ(updated->status, RunStatus::kRunning);
  // What memory says is what the database says: a second store on the same files reads it.
  Store reader(dir.str());
  EXPECT_EQ(reader.runs().cached("x"), nullptr);
  const RunRecord stored = *reader.runs().get("x");
  for (const RunRecord* m : {updated.get(), &stored}) {
    EXPECT_EQ(m->id, "x");
    EXPECT_EQ(m->ordinal, r.ordinal);
    EXPECT_EQ(m->created_at, r.created_at);
    EXPECT_EQ(m->started_at, r.started_at);
    EXPECT_EQ(m->status, RunStatus::kRunning);
    EXPECT_EQ(m->progress, 0.25);
    EXPECT_EQ(m->metrics, r.metrics);
    EXPECT_EQ(m->request.at("params"), r.request.at("params"));
    EXPECT_EQ(m->request.at("budget").at("energy_max"), 100);
    EXPECT_EQ(m->request.at("seed"), 42u);
  }
  ASSERT_NE(reader.runs().cached("x"), nullptr);  // the read is cached
  store.runs().remove("x");
  EXPECT_EQ(store.runs().cached("x"), nullptr);
  EXPECT_FALSE(store.runs().get("x").has_value());
}

TEST(Store, RecoveryDropsTheCache) {
  testing::TempDir dir;
  Store store(dir.str());
  RunRecord r = runWith("b", "running");
  store.runs().insert(r);
  ASSERT_NE(store.runs().cached("b"), nullptr);
  store.runs().recover();
  EXPECT_EQ(store.runs().cached("b"), nullptr);
  EXPECT_EQ(store.runs().get("b")->status, RunStatus::kInterrupted);
}

TEST(Store, ScenesSurviveReopening) {
  testing::TempDir dir;
  {
    Store store(dir.str());
    store.putUpload("scenes", "s1", {{"id", "s1"}});
    store.putUpload("scenes", "s2",
                    {{"scene", {{"id", "s2"}}}, {"files", nlohmann::json::object()}});
  }
  Store store(dir.str());
  const auto scenes = store.uploads("scenes");
  ASSERT_EQ(scenes.size(), 2u);
  EXPECT_EQ(scenes[0].first, "s1");
  EXPECT_EQ(scenes[1].second.at("scene").at("id"), "s2");
}

TEST(Store, ReadsSeeEveryCommitWhileAWriterAppends) {
  // Reads use their own connection: each one sees every commit made before it started, so
  // the trace a reader sees only grows and the run record is never older than the trace.
  testing::TempDir dir;
  Store store(dir.str());
  RunRecord r = runWith("w", "running");
  store.runs().insert(r);
  ASSERT_TRUE(store.runs().get("w").has_value());
  constexpr int kRows = 200;
  std::thread writer([&] {
    for (int k = 1; k <= kRows; ++k) {
      store.runs().appendTrace("w", {{k, 0.1 * k, 1.0 * k, 0.01 * k, 1.0}});
      r.progress = static_cast<double>(k) / kRows;
      store.runs().update(r);
    }
  });
  std::size_t seen = 0;
  for (int i = 0; i < 100000 && seen < static_cast<std::size_t>(kRows); ++i) {
    const double progress = store.runs().get("w")->progress;
    const std::vector<TraceRow> rows = store.runs().trace("w");
    ASSERT_GE(rows.size(), seen);
    seen = rows.size();
    // updateRun(k) commits after appendTrace(k): a progress of k / kRows means k rows exist.
    EXPECT_LE(progress * kRows, static_cast<double>(rows.size()) + 1e-9);
    for (std::size_t k = 0; k < rows.size(); ++k) ASSERT_EQ(rows[k].step, static_cast<int>(k) + 1);
  }
  writer.join();
  EXPECT_EQ(store.runs().trace("w").size(), static_cast<std::size_t>(kRows));
  EXPECT_DOUBLE_EQ(store.runs().get("w")->progress, 1.0);
}

}  // namespace
}  // namespace tauex::server
