#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "cli/args.hpp"

#include "api/api.hpp"
#include "jobs/experiment_manager.hpp"
#include "jobs/run_manager.hpp"
#include "library/scene_library.hpp"
#include "net/http_server.hpp"
#include "pool/cpu_affinity.hpp"
#include "storage/store.hpp"
#include "tauex/core/error.hpp"
#include "tauex/io/catalog.hpp"
#include "tauex/runs/run.hpp"

namespace tauex::cli {
namespace {

namespace fs = std::filesystem;

constexpr const char* kUsage =
    R"(usage: tauex serve [--bind ADDR] [--port N] [--data-dir DIR] [--token-file FILE]
                   [--token T] [--allowed-hosts LIST] [--max-runs N] [--threads N]
                   [--scenes-dir DIR] [--web-dir DIR] [--max-body BYTES]
                   [--max-scene-body BYTES] [--max-header BYTES] [--idle-timeout S]
                   [--handshake-timeout S] [--drain-timeout S] [--stream-queue N]
                   [--allow-origin ORIGIN] [--max-connections N] [--max-viewers N]
                   [--max-plan-iterations N] [--max-plans N] [--max-experiment-runs N]
                   [--max-experiments N] [--run-cpus LIST] [--io-cpus LIST]
                   [--executor local|slurm] [--slurm-partition P] [--slurm-shards N]
                   [--slurm-time T] [--slurm-cpus-per-task N] [--slurm-sbatch-args ARGS]
                   [--slurm-tauex PATH] [--slurm-poll S]
                   [--access-log FILE] [--no-access-log]

Runs the tauex server: the REST + WebSocket API under /api/v1 (contract: api/openapi.yaml,
also served at /api/v1/openapi.yaml) and the web client from web/dist at /. Prints the URL
when it listens; SIGINT or SIGTERM stop it cleanly (running runs are recorded as interrupted,
queued ones run on the next start; experiments queued or running resume on the next start).

  --bind ADDR              address to listen on (default 127.0.0.1)
  --port N                 port (default 8080; 0 picks a free one and prints it)
  --data-dir DIR           database, uploaded scenes and run files (default: build/tauex-data
                           in the source tree; ~/.local/share/tauex when installed)
  --token-file FILE        require 'Authorization: Bearer T' for mutating calls and streams,
                           T the first line of FILE (browsers pass it as the WebSocket
                           subprotocols 'bearer, T'); without it the environment variable
                           TAUEX_TOKEN gives the token when set
  --token T                the token itself (visible to every user in ps: prefer the above)
  --allowed-hosts LIST     host names the server answers for, comma-separated (the Host
                           header, port ignored; '*' any). Default when bound to a loopback
                           address: localhost,127.0.0.1,::1; required for any other address
  --max-runs N             runs queued or running at once; more get 429 (default 2)
  --threads N              I/O threads (default 2)
  --scenes-dir DIR         built-in robots and scenes (default: the shipped scenes/; JSON
                           files there that are not scenes are skipped with a warning)
  --web-dir DIR            static client (default: the source tree's web/dist, or
                           share/tauex/web of an installed tauex)
  --max-body BYTES         request body limit (default 1048576)
  --max-scene-body BYTES   body limit of POST /api/v1/scenes (default 16777216)
  --max-header BYTES       request header limit (default 8192)
  --idle-timeout S         seconds to read a request or write a response (default 30)
  --handshake-timeout S    seconds for a WebSocket handshake (default 10)
  --drain-timeout S        seconds to read what a client still sends after its request was
                           refused (body or header over the limit), in all (default 5)
  --stream-queue N         frames a stream client may lag before it is resynced (default 1024)
  --allow-origin ORIGIN    a further browser Origin allowed to open streams
  --max-connections N      open connections, HTTP and streams; more are answered 503
                           too_many_connections (default 4096, kept below the descriptor limit)
  --max-viewers N          stream clients of one run; more get 429 too_many_viewers (default 64)
  --max-plan-iterations N  cap on "iterations" of POST /api/v1/plans (default 20000)
  --max-plans N            plans queued or computing at once; more get 429 (default 4)
  --max-experiment-runs N  runs (algorithms x scenes x seeds) one experiment may have; more get
                           422 too_many_experiment_runs (default 2000). Experiments run one at
                           a time on one worker of their own, besides the --max-runs workers
  --max-experiments N      experiments queued or running at once; more get 429 (default 8)
  --run-cpus LIST          CPUs for runs, plans and experiments, e.g. 0 or 0-2 (default: any)
  --io-cpus LIST           CPUs for the I/O and request threads, e.g. 3 (default: any). With
                           both, status polls and streams cannot take CPU time from the runs
  --executor E             where experiments run: local (default: the server's own worker) or
                           slurm: each POST /experiments becomes a Slurm job array over its
                           study directory in --data-dir, which must be on a filesystem the
                           compute nodes share (docs/cluster.md); up to --max-experiments at once
  --slurm-partition P      sbatch --partition (default: the cluster's default partition)
  --slurm-shards N         array tasks per experiment, at most its runs (default 4)
  --slurm-time T           sbatch --time of each task (default 01:00:00)
  --slurm-cpus-per-task N  sbatch --cpus-per-task, also the runs at a time of a task (default 1)
  --slurm-sbatch-args A    further sbatch options, split at spaces, e.g. "--qos=long"
  --slurm-tauex PATH       the tauex the tasks run (default: this executable)
  --slurm-poll S           seconds between squeue polls (default 2)
  --access-log FILE        one line per request (time, peer, method, path, status, bytes,
                           duration) appended to FILE; '-' standard output (the default)
  --no-access-log          no access log
)";

/// The token: --token-file's first line, else --token, else $TAUEX_TOKEN, else none.
std::string serverToken(const Args& args) {
  const auto file = args.option("token-file");
  TAUEX_CHECK(!(file && args.option("token")), ErrorCode::kInvalidArgument, "--token-file",
              "give --token-file or --token, not both");
  std::string token;
  if (file) {
    std::ifstream in(*file);
    TAUEX_CHECK(static_cast<bool>(in), ErrorCode::kInvalidArgument, "--token-file",
                "cannot read '" + *file + "'");
    std::getline(in, token);
    token.erase(token.find_last_not_of(" \t\n\v\f\r") + 1);  // trailing white space
    TAUEX_CHECK(!token.empty(), ErrorCode::kInvalidArgument, "--token-file",
                "'" + *file + "' has no token on its first line");
    return token;
  }
  if (auto given = args.option("token")) return *given;
  const char* env = std::getenv("TAUEX_TOKEN");
  return env != nullptr ? std::string(env) : std::string();
}

int run(const std::vector<std::string>& argv) {
  // Every option the usage lists with a value takes one.
  const Args args(argv, usageValueOptions(kUsage), {"no-access-log"});
  if (args.help(kUsage)) return 0;
  TAUEX_CHECK(
      args.positionals().empty(), ErrorCode::kInvalidArgument, "serve",
      "unexpected argument '" + (args.positionals().empty() ? "" : args.positionals()[0]) + "'");
  server::ServerConfig config;
  config.bind = args.option("bind", "127.0.0.1");
  config.port = static_cast<std::uint16_t>(args.integer("port", 8080, 0, 65535));
  config.io_threads = args.integer("threads", 2, 1, 64);
  config.max_body = args.integer("max-body", 1 << 20, 1, 1 << 30);
  config.max_scene_body = args.integer("max-scene-body", 16 << 20, 1, 1 << 30);
  config.max_header = args.integer("max-header", 8192, 1, 1 << 20);
  config.idle_timeout = std::chrono::seconds(args.integer("idle-timeout", 30, 1, 3600));
  config.handshake_timeout = std::chrono::seconds(args.integer("handshake-timeout", 10, 1, 3600));
  config.stream_queue_frames = args.integer("stream-queue", 1024, 1, 1 << 20);
  config.drain_timeout = std::chrono::seconds(args.integer("drain-timeout", 5, 1, 3600));
  if (auto origin = args.option("allow-origin")) config.allowed_origins.push_back(*origin);
  if (auto hosts = args.option("allowed-hosts")) {
    config.allowed_hosts = server::commaList(*hosts);
    TAUEX_CHECK(!config.allowed_hosts.empty(), ErrorCode::kInvalidArgument, "--allowed-hosts",
                "names no host");
  }
  config.max_connections = args.integer("max-connections", 4096, 1, 1 << 20);
  config.max_viewers = args.integer("max-viewers", 64, 1, 1 << 20);
  config.access_log = args.flag("no-access-log") ? "" : args.option("access-log", "-");
  const std::size_t max_runs = args.integer("max-runs", 2, 1, 256);

  server::ApiConfig api_config;
  api_config.token = serverToken(args);
  api_config.web_dir = args.option("web-dir", server::defaultWebDir());
  api_config.openapi_file = server::defaultOpenapiFile();
  api_config.build_type = server::buildType();
  api_config.max_plan_iterations = args.integer("max-plan-iterations", 20000, 1, 10000000);
  api_config.max_plans = args.integer("max-plans", 4, 1, 256);

  server::ExperimentLimits experiment_limits;
  experiment_limits.max_runs = args.integer("max-experiment-runs", 2000, 1, 1000000);
  experiment_limits.max_active = args.integer("max-experiments", 8, 1, 1024);

  std::vector<int> run_cpus, io_cpus;
  if (auto list = args.option("run-cpus")) run_cpus = server::parseCpuList(*list, "--run-cpus");
  if (auto list = args.option("io-cpus")) io_cpus = server::parseCpuList(*list, "--io-cpus");
  api_config.plan_cpus = run_cpus;
  // Every thread started from here on (I/O, request handlers, SQLite) inherits the I/O CPUs;
  // the run, plan and experiment workers restrict themselves to the run CPUs.
  TAUEX_CHECK(server::pinCurrentThread(io_cpus), ErrorCode::kInvalidArgument, "--io-cpus",
              "the operating system refused to restrict the server to these CPUs");

  const std::string executor = args.option("executor", "local");
  TAUEX_CHECK(executor == "local" || executor == "slurm", ErrorCode::kInvalidArgument, "--executor",
              "must be local or slurm, not '" + executor + "'");
  const std::string scenes_dir = args.option("scenes-dir", io::Catalog::defaultDir());
  server::SlurmOptions slurm;
  slurm.partition = args.option("slurm-partition", "");
  slurm.shards = static_cast<int>(args.integer("slurm-shards", 4, 1, 100000));
  slurm.time_limit = args.option("slurm-time", "01:00:00");
  TAUEX_CHECK(!slurm.time_limit.empty() &&
                  slurm.time_limit.find_first_not_of("0123456789:-") == std::string::npos,
              ErrorCode::kInvalidArgument, "--slurm-time",
              "must be a Slurm time limit such as 30, 01:00:00 or 1-00:00:00");
  slurm.cpus_per_task = static_cast<int>(args.integer("slurm-cpus-per-task", 1, 1, 256));
  slurm.sbatch_args = server::splitSbatchArgs(args.option("slurm-sbatch-args", ""));
  slurm.tauex = args.option("slurm-tauex", "");
  slurm.scenes_dir = scenes_dir;
  const double poll = args.number("slurm-poll").value_or(2.0);
  TAUEX_CHECK(poll >= 0.05 && poll <= 600, ErrorCode::kInvalidArgument, "--slurm-poll",
              "must be from 0.05 to 600 seconds");
  slurm.poll = std::chrono::milliseconds(static_cast<long>(poll * 1000));

  server::Store store(args.option("data-dir", server::defaultDataDir()));
  const std::vector<std::string> queued = store.runs().recover();
  const std::vector<std::string> queued_experiments = store.experiments().recover();
  server::SceneLibrary library(scenes_dir, store);
  server::RunManager runs(store, library, runs::runAlgorithms(), max_runs, run_cpus);
  server::ExperimentManager experiments(
      store, library, runs::explorationRunAlgorithms(), {}, experiment_limits, run_cpus,
      executor == "slurm" ? std::make_shared<server::SlurmExecutor>(slurm, store) : nullptr);
  server::Api api(api_config, library, runs, &experiments);
  server::HttpServer http(config, api);
  const std::uint16_t bound = http.start();
  runs.resume(queued);
  experiments.resume(queued_experiments);
  std::cout << "tauex serve: listening on http://" << config.bind << ":" << bound << "/ (data "
            << fs::absolute(store.dataDir()).string() << ", "
            << (api.tokenRequired() ? "token required" : "no token") << ", experiments on "
            << (executor == "slurm" ? "slurm" : "this machine") << ")" << std::endl;
  const int sig = server::HttpServer::waitForSignal();
  std::cout << "tauex serve: signal " << sig << ", shutting down" << std::endl;
  runs.shutdown();
  experiments.shutdown();
  http.stop();
  std::cout << "tauex serve: stopped" << std::endl;
  return 0;
}

}  // namespace

Command serveCommand() {
  return {"serve", "run the REST + WebSocket server", &run};
}

}  // namespace tauex::cli
