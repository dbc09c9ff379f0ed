#include "jobs/experiment_manager.hpp"

#include <chrono>
#include <filesystem>
#include <functional>
#include <thread>

#include <gtest/gtest.h>

#include "http/problem.hpp"
#include "jobs/experiment_study.hpp"
#include "tauex/io/json_reader.hpp"
#include "tauex/runs/run.hpp"
#include "temp_dir.hpp"
#include "testing/matchers.hpp"

namespace tauex::server {
namespace {

namespace fs = std::filesystem;

// Two algorithms on E1 with two seeds, a few small iterations each (well under a second).
const nlohmann::json kTiny = {
    {"algorithms", {"exp_tau_rrt_star", "rf"}},
    {"scenes", {"E1"}},
    {"seeds", {1, 2}},
    {"budgets", {0, 0.1, 0.2}},
    {"params", {{"K", 20}, {"max_iterations", 3}, {"resolution", 0.08}, {"gain_stride", 6}}},
    {"label", "tiny"}};

ExperimentRecord waitUntilEnded(const ExperimentManager& m, const std::string& id) {
  for (int i = 0; i < 6000; ++i) {
    const ExperimentRecord e = m.get(id);
    if (isTerminal(e.status)) return e;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ADD_FAILURE() << "experiment " << id << " did not end";
  return m.get(id);
}

class ExperimentManagerTest : public ::testing::Test {
 protected:
  testing::TempDir dir_;
  Store store_{dir_.str()};
  SceneLibrary library_{tauex::testing::scenesDir(), store_};
};

TEST_F(ExperimentManagerTest, RunsTheStudyAndWritesWhatTheEngineAggregates) {
  ExperimentManager m(store_, library_, runs::explorationRunAlgorithms(), {}, {});
  const ExperimentRecord created = m.create(kTiny);
  EXPECT_EQ(created.status, RunStatus::kQueued);
  EXPECT_EQ(created.total, 4);
  EXPECT_EQ(created.label, "tiny");
  // Results only once it has succeeded.
  const ExperimentRecord e = waitUntilEnded(m, created.id);
  ASSERT_EQ(e.status, RunStatus::kSucceeded) << e.error;
  EXPECT_EQ(e.done, 4);
  EXPECT_FALSE(e.started_at.empty());
  EXPECT_FALSE(e.finished_at.empty());

  const std::string dir = m.resultsDir(e.id);
  EXPECT_EQ(fs::path(dir), fs::path(dir_.str()) / "experiments" / e.id);
  // results.json is the engine's aggregate of the run files in the directory.
  const auto d = studyDefinitionFromJson(e.definition, "definition");
  EXPECT_EQ(d.algorithms, (std::vector<std::string>{"exp_tau_rrt_star", "rf"}));
  const nlohmann::json results = io::readJsonFile(dir + "/results.json");
  nlohmann::json expected = studyResultsJson(experiments::loadStudyResults(d, dir));
  expected["timing"] = results["timing"];
  EXPECT_EQ(results, expected);
  ASSERT_EQ(results["curves"].size(), 2u);
  EXPECT_EQ(results["curves"][0]["points"].size(), 3u);
  EXPECT_EQ(results["curves"][0]["points"][2]["n"], 2);
  for (const auto& f : experiments::studyFigures(d)) {
    EXPECT_TRUE(fs::exists(dir + "/" + f.name + ".svg")) << f.name;
  }
  EXPECT_TRUE(fs::exists(dir + "/curves.csv"));
  EXPECT_THROW(m.cancel(e.id), HttpError);
}

TEST_F(ExperimentManagerTest, NotFoundAndNotFinishedAreProblems) {
  ExperimentManager m(store_, library_, runs::explorationRunAlgorithms(), {}, {});
  try {
    m.get("nope");
    ADD_FAILURE();
  } catch (const HttpError& e) {
    EXPECT_EQ(e.problem().code, "experiment_not_found");
  }
  ExperimentRecord queued;
  queued.id = "q1";
  queued.created_at = nowRfc3339();
  queued.definition = studyDefinitionJson({});
  store_.experiments().insert(queued);
  try {
    m.resultsDir("q1");
    ADD_FAILURE();
  } catch (const HttpError& e) {
    EXPECT_EQ(e.problem().status, 409);
    EXPECT_EQ(e.problem().code, "experiment_not_finished");
  }
}

TEST_F(ExperimentManagerTest, ACanceledQueuedExperimentNeverRuns) {
  // The worker is busy with a first experiment whose runs wait for a gate.
  std::atomic<bool> open{false};
  std::atomic<int> runs{0};
  experiments::StudyRunner runner = [&](const session::RunSetup& setup, EventSink& sink,
                                        const CancelToken* cancel) {
    while (!open && !(cancel && cancel->canceled())) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    ++runs;
    return runs::makeExplorationRun(setup)->run(sink, cancel);
  };
  ExperimentManager m(store_, library_, runs::explorationRunAlgorithms(), runner, {});
  const ExperimentRecord first = m.create(kTiny);
  const ExperimentRecord second = m.create(kTiny);
  const ExperimentRecord canceled = m.cancel(second.id);
  EXPECT_EQ(canceled.status, RunStatus::kCanceled);
  EXPECT_EQ(m.get(second.id).status, RunStatus::kCanceled);
  open = true;
  EXPECT_EQ(waitUntilEnded(m, first.id).status, RunStatus::kSucceeded);
  EXPECT_EQ(runs, 4);
  EXPECT_EQ(m.get(second.id).status, RunStatus::kCanceled);
  try {
    m.resultsDir(second.id);
    ADD_FAILURE();
  } catch (const HttpError& e) {
    EXPECT_EQ(e.problem().code, "experiment_has_no_results");
  }
}

std::string problemCode(const std::function<void()>& f) {
  try {
    f();
  } catch (const HttpError& e) {
    return std::to_string(e.problem().status) + " " + e.problem().code;
  }
  return "no error";
}

TEST_F(ExperimentManagerTest, OnlyAnEndedExperimentIsDeletedWithItsDirectory) {
  // The worker runs a first experiment whose runs wait for a gate; a second one is queued.
  std::atomic<bool> open{false};
  experiments::StudyRunner runner = [&](const session::RunSetup& setup, EventSink& sink,
                                        const CancelToken* cancel) {
    while (!open) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    return runs::makeExplorationRun(setup)->run(sink, cancel);
  };
  ExperimentManager m(store_, library_, runs::explorationRunAlgorithms(), runner, {});
  const ExperimentRecord first = m.create(kTiny);
  const ExperimentRecord second = m.create(kTiny);
  // Queued or running: 409, and nothing is deleted.
  EXPECT_EQ(problemCode([&] {
              m.remove(first.id);
            }),
            "409 experiment_active");
  EXPECT_EQ(problemCode([&] {
              m.remove(second.id);
            }),
            "409 experiment_active");
  EXPECT_EQ(problemCode([&] {
              m.remove("nope");
            }),
            "404 experiment_not_found");
  EXPECT_TRUE(store_.experiments().get(first.id).has_value());
  // Canceled while queued: deleted at once, and the worker that comes to it later skips it.
  m.cancel(second.id);
  m.remove(second.id);
  EXPECT_EQ(problemCode([&] {
              m.get(second.id);
            }),
            "404 experiment_not_found");
  open = true;
  ASSERT_EQ(waitUntilEnded(m, first.id).status, RunStatus::kSucceeded);
  const fs::path dir = fs::path(dir_.str()) / "experiments";
  ASSERT_TRUE(fs::exists(dir / first.id / "results.json"));
  EXPECT_FALSE(fs::exists(dir / second.id));
  m.remove(first.id);
  EXPECT_FALSE(fs::exists(dir / first.id));
  EXPECT_EQ(problemCode([&] {
              m.get(first.id);
            }),
            "404 experiment_not_found");
  EXPECT_EQ(problemCode([&] {
              m.remove(first.id);
            }),
            "404 experiment_not_found");
  EXPECT_TRUE(store_.experiments().list(10, 0, "").empty());
}

TEST_F(ExperimentManagerTest, TooManyActiveExperimentsGet429) {
  ExperimentLimits limits;
  limits.max_active = 1;
  std::atomic<bool> open{false};
  experiments::StudyRunner runner = [&](const session::RunSetup& setup, EventSink& sink,
                                        const CancelToken* cancel) {
    while (!open) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    return runs::makeExplorationRun(setup)->run(sink, cancel);
  };
  ExperimentManager m(store_, library_, runs::explorationRunAlgorithms(), runner, limits);
  const ExperimentRecord first = m.create(kTiny);
  try {
    m.create(kTiny);
    ADD_FAILURE();
  } catch (const HttpError& e) {
    EXPECT_EQ(e.problem().status, 429);
    EXPECT_EQ(e.problem().code, "too_many_experiments");
  }
  open = true;
  EXPECT_EQ(waitUntilEnded(m, first.id).status, RunStatus::kSucceeded);
}

TEST_F(ExperimentManagerTest, AStoppedExperimentResumesWithTheSameResults) {
  // Uninterrupted reference.
  std::string reference_dir;
  {
    ExperimentManager m(store_, library_, runs::explorationRunAlgorithms(), {}, {});
    const ExperimentRecord e = waitUntilEnded(m, m.create(kTiny).id);
    ASSERT_EQ(e.status, RunStatus::kSucceeded) << e.error;
    reference_dir = m.resultsDir(e.id);
  }
  // The server stops after the second run has finished: the experiment stays queued with its
  // two run files.
  std::string id;
  {
    std::atomic<int> started{0};
    experiments::StudyRunner runner = [&](const session::RunSetup& setup, EventSink& sink,
                                          const CancelToken* cancel) {
      // The third run is in flight when the server stops.
      if (++started == 3) {
        while (!cancel->canceled()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
      return runs::makeExplorationRun(setup)->run(sink, cancel);
    };
    ExperimentManager m(store_, library_, runs::explorationRunAlgorithms(), runner, {});
    id = m.create(kTiny).id;
    for (int i = 0; i < 6000 && started < 3; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ASSERT_EQ(started, 3);
    m.shutdown();
    EXPECT_EQ(started, 3) << "no run starts after the stop";
    const ExperimentRecord stopped = m.get(id);
    EXPECT_EQ(stopped.status, RunStatus::kQueued);
    EXPECT_EQ(stopped.done, 2);
    EXPECT_TRUE(stopped.finished_at.empty());
  }
  // The next start resumes it: two runs left.
  std::atomic<int> ran{0};
  experiments::StudyRunner counting = [&](const session::RunSetup& setup, EventSink& sink,
                                          const CancelToken* cancel) {
    ++ran;
    return runs::makeExplorationRun(setup)->run(sink, cancel);
  };
  ExperimentManager m(store_, library_, runs::explorationRunAlgorithms(), counting, {});
  const std::vector<std::string> queued = store_.experiments().recover();
  ASSERT_EQ(queued, std::vector<std::string>{id});
  m.resume(queued);
  const ExperimentRecord e = waitUntilEnded(m, id);
  ASSERT_EQ(e.status, RunStatus::kSucceeded) << e.error;
  EXPECT_EQ(ran, 2);
  nlohmann::json resumed = io::readJsonFile(m.resultsDir(id) + "/results.json");
  nlohmann::json reference = io::readJsonFile(reference_dir + "/results.json");
  resumed.erase("timing");
  reference.erase("timing");
  EXPECT_EQ(resumed, reference);
}

TEST_F(ExperimentManagerTest, StoreRecoveryRequeuesRunningExperimentsAndKeepsFinishedOnes) {
  for (const auto& [id, status] :
       std::vector<std::pair<std::string, RunStatus>>{{"a", RunStatus::kSucceeded},
                                                      {"b", RunStatus::kRunning},
                                                      {"c", RunStatus::kQueued},
                                                      {"d", RunStatus::kCanceled}}) {
    ExperimentRecord e;
    e.id = id;
    e.created_at = nowRfc3339();
    e.status = status;
    e.definition = {{"x", id}};
    e.total = 4;
    store_.experiments().insert(e);
  }
  EXPECT_EQ(store_.experiments().recover(), (std::vector<std::string>{"b", "c"}));
  EXPECT_EQ(store_.experiments().get("a")->status, RunStatus::kSucceeded);
  EXPECT_EQ(store_.experiments().get("b")->status, RunStatus::kQueued);
  EXPECT_EQ(store_.experiments().get("d")->definition, (nlohmann::json{{"x", "d"}}));
  // Newest first, paged by ordinal, filtered by status.
  const auto page = store_.experiments().list(2, 0, "");
  ASSERT_EQ(page.size(), 2u);
  EXPECT_EQ(page[0].id, "d");
  EXPECT_EQ(store_.experiments().list(10, page[1].ordinal, "").size(), 2u);
  EXPECT_EQ(store_.experiments().list(10, 0, "queued").size(), 2u);
  // A definition that can no longer be read is interrupted on resume, not lost.
  ExperimentManager m(store_, library_, runs::explorationRunAlgorithms(), {}, {});
  m.resume({"b"});
  EXPECT_EQ(m.get("b").status, RunStatus::kInterrupted);
  EXPECT_NE(m.get("b").error.find("cannot resume"), std::string::npos);
}

}  // namespace
}  // namespace tauex::server
