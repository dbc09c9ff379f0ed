#include "jobs/slurm_executor.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iomanip>
#include <map>
#include <sstream>
#include <thread>

#include <sys/wait.h>

#include "tauex/core/error.hpp"
#include "tauex/io/json_reader.hpp"

extern char** environ;

namespace tauex::server {

namespace {

namespace fs = std::filesystem;

/// 17 significant digits: the task parses back the same double.
std::string exact(double v) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

/// Single-quoted for bash.
std::string quoted(const std::string& s) {
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? "'\\''" : std::string(1, c);
  return out + "'";
}

/// The items, comma-separated, doubles with 17 significant digits (as exact() writes them).
template <typename T>
std::string joined(const std::vector<T>& items) {
  std::ostringstream os;
  os << std::setprecision(17);
  for (std::size_t i = 0; i < items.size(); ++i) os << (i ? "," : "") << items[i];
  return os.str();
}

}  // namespace

CommandResult runCommand(const std::vector<std::string>& argv) {
  CommandResult result;
  if (argv.empty()) return result;
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) return result;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, fds[1], 1);
  posix_spawn_file_actions_adddup2(&actions, fds[1], 2);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int spawned = ::posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[1]);
  if (spawned != 0) {
    ::close(fds[0]);
    result.output = argv[0] + ": cannot start: " + std::strerror(spawned);
    return result;
  }
  char buf[4096];
  for (;;) {
    const ssize_t n = ::read(fds[0], buf, sizeof(buf));
    if (n > 0) {
      result.output.append(buf, static_cast<std::size_t>(n));
    } else if (n == 0 || errno != EINTR) {
      break;
    }
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  result.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

std::vector<std::string> splitSbatchArgs(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  std::string item;
  while (in >> item) out.push_back(item);
  return out;
}

SlurmExecutor::SlurmExecutor(SlurmOptions options, Store& store)
    : options_(std::move(options)), store_(store) {
  if (options_.tauex.empty()) {
    std::error_code ec;
    options_.tauex = fs::read_symlink("/proc/self/exe", ec).string();
  }
  options_.tauex = fs::absolute(options_.tauex).string();
  if (!options_.scenes_dir.empty())
    options_.scenes_dir = fs::absolute(options_.scenes_dir).string();
  TAUEX_CHECK(options_.shards >= 1, ErrorCode::kInvalidArgument, "--slurm-shards",
              "must be at least 1");
  TAUEX_CHECK(options_.cpus_per_task >= 1, ErrorCode::kInvalidArgument, "--slurm-cpus-per-task",
              "must be at least 1");
}

std::string SlurmExecutor::taskScript(const experiments::ExplorationStudyDefinition& d,
                                      const std::string& dir, int shards) const {
  std::ostringstream os;
  os << "#!/bin/bash\n"
     << "# One shard of a tauex experiment (written by tauex serve --executor slurm).\n"
     << "set -euo pipefail\n"
     << "exec " << quoted(options_.tauex) << " experiment exploration --out " << quoted(dir)
     << " \\\n  --algorithms " << quoted(joined(d.algorithms)) << " --scenes "
     << quoted(joined(d.scenes)) << " \\\n  --seeds " << joined(d.seeds) << " \\\n  --budgets "
     << joined(d.budgets) << " --energy-unit " << exact(d.energy_unit);
  if (!d.robot.empty()) os << " --robot " << quoted(d.robot);
  os << " --explorable-samples " << d.explorable_samples;
  if (!d.params.empty()) {
    std::vector<std::string> params;
    for (const auto& [name, value] : d.params) params.push_back(name + "=" + exact(value));
    os << " \\\n  --params " << quoted(joined(params));
  }
  if (!options_.scenes_dir.empty()) os << " \\\n  --scenes-dir " << quoted(options_.scenes_dir);
  os << " \\\n  --shard \"$SLURM_ARRAY_TASK_ID/" << shards
     << "\" --jobs \"${SLURM_CPUS_PER_TASK:-1}\" --quiet\n";
  return os.str();
}

std::vector<std::string> SlurmExecutor::sbatchCommand(const std::string& id, const std::string& dir,
                                                      int shards) const {
  const fs::path slurm_dir = fs::path(dir) / "slurm";
  std::vector<std::string> argv = {"sbatch",
                                   "--parsable",
                                   "--array=0-" + std::to_string(shards - 1),
                                   "--job-name=tauex-" + id,
                                   "--requeue",
                                   "--time=" + options_.time_limit,
                                   "--cpus-per-task=" + std::to_string(options_.cpus_per_task),
                                   "--chdir=" + slurm_dir.string(),
                                   "--output=" + (slurm_dir / "task-%A_%a.out").string()};
  if (!options_.partition.empty()) argv.push_back("--partition=" + options_.partition);
  argv.insert(argv.end(), options_.sbatch_args.begin(), options_.sbatch_args.end());
  argv.push_back((slurm_dir / "study.sbatch").string());
  return argv;
}

std::string SlurmExecutor::submit(const std::string& id,
                                  const experiments::ExplorationStudyDefinition& d,
                                  const std::string& dir) {
  const long runs = static_cast<long>(experiments::studyRuns(d).size());
  const int shards = static_cast<int>(std::max(1L, std::min<long>(options_.shards, runs)));
  const fs::path slurm_dir = fs::path(dir) / "slurm";
  std::error_code ec;
  fs::create_directories(slurm_dir, ec);
  TAUEX_CHECK(!ec, ErrorCode::kIoError, slurm_dir.string(), "cannot create: " + ec.message());
  const std::string script = (slurm_dir / "study.sbatch").string();
  io::writeTextFile(script, taskScript(d, dir, shards));
  fs::permissions(script, fs::perms::owner_all | fs::perms::group_read | fs::perms::others_read,
                  ec);
  const CommandResult r = runCommand(sbatchCommand(id, dir, shards));
  std::string job = r.output.substr(0, r.output.find_first_of(";\n"));
  const bool numeric = !job.empty() && job.find_first_not_of("0123456789") == std::string::npos;
  TAUEX_CHECK(r.status == 0 && numeric, ErrorCode::kIoError, "slurm",
              "sbatch failed (exit " + std::to_string(r.status) + "): " + r.output);
  store_.experiments().setJobs(
      id, {{"executor", "slurm"}, {"array_job", job}, {"shards", shards}, {"script", script}});
  return job;
}

bool SlurmExecutor::active(const std::string& job_id) const {
  const CommandResult r = runCommand({"squeue", "--noheader", "--array", "--jobs", job_id,
                                      "--states=PD,R,CG,S,CF,RQ,RS", "--format=%i %T"});
  if (r.status == 0) return r.output.find_first_not_of(" \n") != std::string::npos;
  // Slurm has forgotten the job (past MinJobAge): it has ended. Anything else (controller
  // down, timeouts) is taken as still active, to be asked again.
  return r.output.find("Invalid job id") == std::string::npos;
}

std::string SlurmExecutor::taskSummary(const std::string& job_id) const {
  const CommandResult r = runCommand({"scontrol", "--oneliner", "show", "job", job_id});
  if (r.status != 0) return "";
  std::map<std::string, int> counts;
  std::map<std::string, std::string> tasks;  // state -> task ids, for those not COMPLETED
  std::istringstream in(r.output);
  std::string line;
  while (std::getline(in, line)) {
    std::string state, task, w;
    std::istringstream words(line);
    while (words >> w) {
      if (w.rfind("JobState=", 0) == 0) state = w.substr(9);
      if (w.rfind("ArrayTaskId=", 0) == 0) task = w.substr(12);
    }
    if (state.empty()) continue;
    ++counts[state];
    if (state != "COMPLETED" && !task.empty()) {
      tasks[state] += (tasks[state].empty() ? "" : ",") + task;
    }
  }
  std::string out;
  for (const auto& [state, n] : counts) {
    out += (out.empty() ? "" : ", ") + std::to_string(n) + " " + state;
    if (tasks.count(state) != 0) out += " (task " + tasks[state] + ")";
  }
  return out;
}

void SlurmExecutor::run(const std::string& id, const experiments::ExplorationStudyDefinition& d,
                        const std::string& study_dir, const CancelToken& cancel,
                        const std::function<bool()>& detach,
                        const std::function<void(long, long)>& progress) {
  const std::string dir = fs::absolute(study_dir).string();
  const long total = static_cast<long>(experiments::studyRuns(d).size());
  const auto report = [&] {
    if (progress) {
      progress(total - static_cast<long>(experiments::missingRuns(d, dir).size()), total);
    }
  };
  const nlohmann::json jobs = store_.experiments().jobs(id);
  std::string job = jobs.value("array_job", std::string());
  if (job.empty()) {
    if (cancel.canceled()) return;
    job = submit(id, d, dir);
  }
  auto next = std::chrono::steady_clock::now();
  for (;;) {
    if (cancel.canceled()) {
      if (detach && detach()) return;
      runCommand({"scancel", job});
      return report();
    }
    if (std::chrono::steady_clock::now() >= next) {
      const bool still = active(job);
      report();
      if (!still) return;
      next = std::chrono::steady_clock::now() + options_.poll;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

}  // namespace tauex::server
