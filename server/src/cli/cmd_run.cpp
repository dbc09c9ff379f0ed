#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>

#include "cli/args.hpp"
#include "cli/output.hpp"

#include "jobs/run_metrics.hpp"
#include "storage/run_csv.hpp"
#include "tauex/core/error.hpp"
#include "tauex/io/catalog.hpp"
#include "tauex/io/event_json.hpp"
#include "tauex/io/json_reader.hpp"
#include "tauex/io/json_util.hpp"
#include "tauex/io/run_request_io.hpp"
#include "tauex/io/scene_placement.hpp"
#include "tauex/runs/run.hpp"

namespace tauex::cli {
namespace {

namespace fs = std::filesystem;

constexpr const char* kUsage = R"(usage: tauex run SCENARIO.json --out DIR [--threads N] [--quiet]
                 [--scenes-dir DIR] [--json]

Runs one exploration or coverage from a scenario file, the same JSON that POST /api/v1/runs
takes:

  {"kind": "exploration", "robot": "arm6", "scene": "E1", "algorithm": "exp_tau_rrt_star",
   "params": {"K": 3000, "alpha": 0.5}, "budget": {"energy_max": 50, "time_max": 600},
   "seed": 1, "label": "first try"}

or {"kind": "coverage", "scene": "E1", "algorithm": "cover_optimal", "params": {"K": 300},
"seed": 1} (Algorithms 1 and 2 on the scene's coverage_goal; summary.json adds set_size,
covered_fraction, ed_length, ista_cost, energy; no map files). kind defaults to exploration,
robot to the scene's robot; unknown keys are errors. `tauex run --help-algorithms` lists the
algorithms and their parameters. Written to DIR: summary.json,
trace.csv (simulated time, energy, volumes per sensing, torque ratio per step), trajectory.csv,
events.jsonl, map.ot and map.bt (open them with octovis). Progress goes to stderr.

  --out DIR         output directory (created)
  --threads N       threads that grow the tree, score its nodes and sense during each motion
                    (default: all cores; results do not depend on it)
  --quiet           no progress bar
  --json            print summary.json on stdout instead of the text summary
  --scenes-dir DIR  where robots/ and scenes live (default: the built-in scenes directory)
)";

void listAlgorithms() {
  for (const auto& a : runs::runAlgorithms()) {
    std::cout << a.name << " (" << a.kind << ", " << a.title << "): " << a.summary << "\n";
    Table t({"  parameter", "default", "range", "unit", "doc"});
    for (const auto& s : a.params) {
      const nlohmann::json j = io::toJson(s);
      t.addRow({"  " + s.name, j["default"].dump(),
                j.contains("min") ? "[" + j["min"].dump() + ", " + j["max"].dump() + "]" : "",
                s.unit, s.doc});
    }
    t.print(std::cout);
    std::cout << "\n";
  }
}

std::ofstream openFile(const std::string& path) {
  std::ofstream f(path, std::ios::trunc);
  TAUEX_CHECK(f.good(), ErrorCode::kIoError, path, "cannot create file");
  f << std::setprecision(10);
  return f;
}

/// Writes a run's events to files in a directory as they arrive: events.jsonl (every event,
/// voxel changes included), trace.csv (one row per sensing and per executed step: simulated
/// time, energy, volumes in the server::kTraceCsvHeader columns; no wall-clock values, so the
/// same run gives the same bytes) and trajectory.csv (executed joint samples).
class RunRecorder : public EventSink {
 public:
  /// \throws tauex::Error (io_error) if the files cannot be created.
  RunRecorder(const std::string& dir, int dof)
      : events_(openFile(dir + "/events.jsonl")),
        trace_(openFile(dir + "/trace.csv")),
        trajectory_(openFile(dir + "/trajectory.csv")),
        trace_writer_(trace_) {
    trajectory_ << "t_s";
    for (int i = 0; i < dof; ++i) trajectory_ << ",q" << i;
    trajectory_ << "\n";
  }

  void onEvent(const Event& event) override {
    events_ << io::eventToJson(event).dump() << '\n';
    trace_writer_.onEvent(event);
    if (const auto* m = std::get_if<RobotMoved>(&event)) {
      for (std::size_t i = 0; i < m->t.size(); ++i) {
        trajectory_ << m->t[i];
        for (Eigen::Index k = 0; k < m->q[i].size(); ++k) trajectory_ << ',' << m->q[i][k];
        trajectory_ << '\n';
      }
    } else if (std::holds_alternative<Finished>(event)) {
      events_.flush();
      trajectory_.flush();
    }
    if (listener_) listener_(event);
  }

  /// Called after each event with it (for progress display).
  void setListener(std::function<void(const Event&)> fn) { listener_ = std::move(fn); }

  double energy() const { return trace_writer_.energy(); }
  int steps() const { return trace_writer_.steps(); }

 private:
  std::ofstream events_, trace_, trajectory_;
  server::TraceCsvWriter trace_writer_;
  std::function<void(const Event&)> listener_;
};

int run(const std::vector<std::string>& argv) {
  const Args args(argv, {"out", "threads", "scenes-dir"}, {"help-algorithms", "quiet", "json"});
  if (args.help(kUsage)) return 0;
  if (args.flag("help-algorithms")) {
    listAlgorithms();
    return 0;
  }
  TAUEX_CHECK(args.positionals().size() == 1, ErrorCode::kInvalidArgument, "run",
              "expected one scenario file (see tauex run --help)");
  const std::string out = args.required("out");
  const int threads = static_cast<int>(args.integer("threads", 0, 0, 256));

  const io::Catalog catalog = loadCatalog(args.option("scenes-dir", io::Catalog::defaultDir()));
  const std::string file = args.positionals()[0];
  const RunRequest request = io::withFileContext(file, [&] {
    return io::runRequestFromJson(io::readJsonFile(file), catalog, runs::runAlgorithms());
  });

  std::error_code ec;
  fs::create_directories(out, ec);
  TAUEX_CHECK(!ec, ErrorCode::kIoError, out, "cannot create directory: " + ec.message());

  session::RunSetup setup;
  setup.robot = catalog.robot(request.robot);
  const auto own = catalog.scene(request.scene).scene;
  setup.scene = io::placeRobot(own, *setup.robot, ErrorCode::kInvalidScenario, "robot",
                               io::kPlacementMargin, catalog.robot(own->robot).get());
  setup.request = request;
  setup.threads = threads;

  RunRecorder recorder(out, setup.robot->dof());
  const bool exploring = request.kind == "exploration";
  const long long max_steps =
      request.params.has("max_iterations") ? request.params.getInt("max_iterations") : 1;
  ProgressBar bar(request.algorithm + " " + request.scene, 1000, exploring && !args.flag("quiet"));
  recorder.setListener([&](const Event& e) {
    double frac = static_cast<double>(recorder.steps()) / static_cast<double>(max_steps);
    if (std::isfinite(request.budget.energy_max)) {
      frac = std::max(frac, recorder.energy() / request.budget.energy_max);
    }
    // What was unknown at the start is what is unknown now plus what has been explored.
    if (const auto* s = std::get_if<ScanApplied>(&e)) {
      frac = std::max(
          frac, s->volumes.explored / std::max(1e-9, s->volumes.explored + s->volumes.unknown));
    }
    bar.update(static_cast<long>(std::min(1.0, frac) * 1000));
  });
  const runs::RunOutcome outcome =
      runs::execute(setup, recorder, nullptr, exploring ? out : std::string());
  bar.finish();

  const Finished& fin = outcome.finished;
  nlohmann::json summary = {{"status", runStatusName(outcome.status)},
                            {"stop_reason", stopReasonName(fin.reason)}};
  if (exploring) summary["volumes"] = io::toJson(fin.volumes);
  summary.update(server::outcomeMetrics(outcome));
  summary.update({{"seed", request.seed},
                  {"algorithm", request.algorithm},
                  {"scene", request.scene},
                  {"robot", request.robot},
                  {"params", io::paramsToJson(request.params)},
                  {"request", io::runRequestToJson(request)},
                  {"label", request.label}});
  if (!fin.message.empty()) summary["message"] = fin.message;
  io::writeTextFile(out + "/summary.json", summary.dump(2) + "\n");
  const int code = outcome.status == RunStatus::kFailed ? 1 : 0;
  if (args.flag("json")) {
    std::cout << summary.dump(2) << "\n";
    return code;
  }
  std::cout << "status        " << runStatusName(outcome.status)
            << (fin.message.empty() ? "" : ": " + fin.message) << "\n"
            << "stop reason   " << stopReasonName(fin.reason) << "\n";
  if (outcome.coverage) {
    const coverage::CoverageRunSummary& c = *outcome.coverage;
    std::cout << "set size      " << c.result.set_size << " of " << c.result.tree_size
              << " tree nodes\n"
              << "covered       " << fixed(c.result.covered_fraction, 4) << " of the goal cells ("
              << fixed(c.result.covered_fraction_coverable, 4) << " of the coverable)\n"
              << "ED / ISTA     " << fixed(c.ed_length, 3) << " rad / " << fixed(c.ista_cost, 3)
              << "\n"
              << "energy        " << fixed(c.energy, 3) << " (" << fixed(c.duration_s, 2)
              << " s simulated, " << fixed(c.wall_time_s, 1) << " s wall)\n";
  } else {
    std::cout << "explored      " << fixed(fin.volumes.explored, 4) << " m³ (unknown "
              << fixed(fin.volumes.unknown, 3) << ", free " << fixed(fin.volumes.free, 3)
              << ", occupied " << fixed(fin.volumes.occupied, 3) << ")\n"
              << "energy        " << fixed(fin.energy, 3) << "\n"
              << "time          " << fixed(fin.t, 2) << " s simulated, "
              << fixed(outcome.wall_time_s, 1) << " s wall, " << fin.steps << " steps, "
              << fin.scans << " scans\n"
              << "torque ratio  " << fixed(fin.max_torque_ratio, 3)
              << (fin.max_torque_ratio > 1.0 ? " (a torque limit was exceeded)"
                                             : " (within limits)")
              << "\n";
  }
  std::cout << "written to    " << out << "\n";
  return code;
}

}  // namespace

Command runCommand() {
  return {"run", "run an exploration or coverage scenario and write its results", &run};
}

}  // namespace tauex::cli
