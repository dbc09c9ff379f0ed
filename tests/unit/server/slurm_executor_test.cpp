#include "jobs/slurm_executor.hpp"

#include <algorithm>

#include <gtest/gtest.h>

#include "temp_dir.hpp"

namespace tauex::server {
namespace {

experiments::ExplorationStudyDefinition tinyStudy() {
  experiments::ExplorationStudyDefinition d;
  d.algorithms = {"exp_tau_rrt_star", "rf"};
  d.scenes = {"E1"};
  d.seeds = {1, 2, 7};
  d.budgets = {0, 0.1, 0.2};
  d.energy_unit = 320;
  d.params = {{"K", 20}, {"max_iterations", 3}};
  return d;
}

TEST(SlurmExecutor, TaskScriptRunsOneShardWithTheExactStudyFlags) {
  testing::TempDir dir;
  Store store(dir.str());
  SlurmOptions o;
  o.tauex = "/shared/it's/tauex";
  o.scenes_dir = "/shared/scenes";
  const SlurmExecutor slurm(o, store);
  const std::string script = slurm.taskScript(tinyStudy(), "/data/experiments/x", 3);
  EXPECT_EQ(script.rfind("#!/bin/bash\n", 0), 0u);
  EXPECT_NE(script.find("exec '/shared/it'\\''s/tauex' experiment exploration --out "
                        "'/data/experiments/x'"),
            std::string::npos)
      << script;
  EXPECT_NE(script.find("--algorithms 'exp_tau_rrt_star,rf' --scenes 'E1'"), std::string::npos);
  EXPECT_NE(script.find("--seeds 1,2,7"), std::string::npos);
  // 17 significant digits: the task reads back the very doubles of the definition.
  EXPECT_NE(script.find("--budgets 0,0.10000000000000001,0.20000000000000001"), std::string::npos)
      << script;
  EXPECT_NE(script.find("--energy-unit 320"), std::string::npos);
  EXPECT_NE(script.find("--params 'K=20,max_iterations=3'"), std::string::npos);
  EXPECT_NE(script.find("--scenes-dir '/shared/scenes'"), std::string::npos);
  EXPECT_NE(script.find("--shard \"$SLURM_ARRAY_TASK_ID/3\" --jobs \"${SLURM_CPUS_PER_TASK:-1}\""),
            std::string::npos);
}

TEST(SlurmExecutor, SbatchSubmitsAnArrayWithTheOptions) {
  testing::TempDir dir;
  Store store(dir.str());
  SlurmOptions o;
  o.tauex = "/bin/tauex";
  o.partition = "batch";
  o.time_limit = "00:30:00";
  o.cpus_per_task = 2;
  o.sbatch_args = splitSbatchArgs("  --qos=long   --account lab ");
  EXPECT_EQ(o.sbatch_args, (std::vector<std::string>{"--qos=long", "--account", "lab"}));
  const SlurmExecutor slurm(o, store);
  const auto argv = slurm.sbatchCommand("abc", "/data/experiments/abc", 4);
  const auto has = [&](const std::string& a) {
    return std::find(argv.begin(), argv.end(), a) != argv.end();
  };
  EXPECT_EQ(argv.front(), "sbatch");
  EXPECT_TRUE(has("--parsable"));
  EXPECT_TRUE(has("--array=0-3"));
  EXPECT_TRUE(has("--requeue"));
  EXPECT_TRUE(has("--time=00:30:00"));
  EXPECT_TRUE(has("--cpus-per-task=2"));
  EXPECT_TRUE(has("--partition=batch"));
  EXPECT_TRUE(has("--job-name=tauex-abc"));
  EXPECT_TRUE(has("--output=/data/experiments/abc/slurm/task-%A_%a.out"));
  EXPECT_TRUE(has("--qos=long") && has("--account") && has("lab"));
  EXPECT_EQ(argv.back(), "/data/experiments/abc/slurm/study.sbatch");
  o.partition = "";
  const auto plain = SlurmExecutor(o, store).sbatchCommand("abc", "/d", 1);
  EXPECT_TRUE(std::none_of(plain.begin(), plain.end(), [](const std::string& a) {
    return a.rfind("--partition", 0) == 0;
  }));
  o.shards = 0;
  EXPECT_THROW(SlurmExecutor(o, store), Error);
}

TEST(SlurmExecutor, RunCommandReturnsStatusAndOutput) {
  const CommandResult r = runCommand({"sh", "-c", "echo out; echo err >&2; exit 3"});
  EXPECT_EQ(r.status, 3);
  EXPECT_NE(r.output.find("out"), std::string::npos);
  EXPECT_NE(r.output.find("err"), std::string::npos);
  const CommandResult missing = runCommand({"tauex-no-such-command"});
  EXPECT_NE(missing.status, 0);
}

TEST(SlurmExecutor, StoreKeepsTheJobsOfAnExperimentUntilItIsDeleted) {
  testing::TempDir dir;
  Store store(dir.str());
  ExperimentRecord e;
  e.id = "e1";
  e.created_at = nowRfc3339();
  store.experiments().insert(e);
  EXPECT_EQ(store.experiments().jobs("e1"), nlohmann::json::object());
  store.experiments().setJobs("e1", {{"executor", "slurm"}, {"array_job", "41"}});
  store.experiments().setJobs("e1", {{"executor", "slurm"}, {"array_job", "42"}});
  EXPECT_EQ(store.experiments().jobs("e1").at("array_job"), "42");
  {
    Store reopened(dir.str());
    EXPECT_EQ(reopened.experiments().jobs("e1").at("array_job"), "42");
  }
  store.experiments().remove("e1");
  EXPECT_EQ(store.experiments().jobs("e1"), nlohmann::json::object());
}

}  // namespace
}  // namespace tauex::server
