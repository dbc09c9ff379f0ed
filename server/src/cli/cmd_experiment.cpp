#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli/args.hpp"
#include "cli/output.hpp"

#include "tauex/core/error.hpp"
#include "tauex/experiments/illustrations.hpp"
#include "tauex/experiments/protocols.hpp"
#include "tauex/experiments/svg_plot.hpp"
#include "tauex/io/catalog.hpp"
#include "tauex/io/json_reader.hpp"
#include "tauex/io/scene_placement.hpp"

namespace tauex::cli {
namespace {

constexpr const char* kUsage =
    R"(usage: tauex experiment NAME --out DIR [--paths N] [--instances N] [--iterations K]
                        [--seed S] [--threads N] [--speeds v1,v2,...] [--max-speed V]
                        [--scene ID] [--robot ID] [--scenes-dir DIR] [--quiet]
       tauex experiment exploration --out DIR [...]   (tauex experiment exploration --help)
       tauex experiment merge OUT DIR...
       tauex experiment report DIR[=LABEL]...   (tauex experiment report --help)
       tauex experiment shards --shards N [...]    (the shard plan of a study as JSON)

Runs one of the chapter-3 experiments on four_spheres with arm6 (or --scene ID and --robot ID:
another robot is placed at the scene's base) and writes results.json, a CSV and an SVG plot
into DIR. Instances run on --threads worker threads; instance i is seeded from
(seed, i), so the numbers do not depend on the thread count (run times do).

  ista-quality   Fig. 3.4: N random RRT paths scored by ED, ISTA (m=5, dt=0.1) and the true
                 energy at 0.2, 0.4, ... rad/s (until fewer than half are admissible, or at
                 --speeds); Spearman rho of ISTA, ED and ISTA's static part (the same
                 samples at rest: |g|² only) against the true energy per speed; paths.csv
                 holds every path's scores. --paths N (default 5000), --iterations K RRT
                 limit (default 3000).
  energy-table   Table 3.1, Fig. 3.6: N random instances planned by tau-RRT* (ISTA) and d-RRT*
                 (ED) from the same seed; true energy at 0.5, 0.6, 0.8, 1.0, 1.2, 1.6 rad/s
                 (or --speeds), saving and Wilcoxon signed-rank p-value; run-time ratio at
                 500, 1000, 2000, 3000 iterations; instances.csv scores both paths of each
                 instance (ED, ISTA, its static part). --instances N (default 100),
                 --iterations K (default 3000).
  illustrations  Figs. 3.7-3.9: tau-RRT* and d-RRT* in 2-D joint subspaces (shoulder around a
                 sphere; shoulder + elbow lowering the arm in an empty scene) at 1000 and 5000
                 iterations (or --iterations K); SVG of tree and path with each path's energy
                 at 0.8 rad/s.
  exploration    Figs. 5.5-5.8: the chapter-5 study on E1/E2/E3 (its own flags: tauex
                 experiment exploration --help); merge joins its shards; report tests
                 the dissertation's chapter-5 claims on finished studies.

  --ista-m M, --ista-dt S   ISTA's samples per edge and time step (defaults 5, 0.1 s; an edge
                     lasts (m-1)dt): the cost of tau-RRT* and the ISTA column of ista-quality
  --dynamics P       plant of the executions that give the true energies: simbody (default,
                     the reference) or fast (the engine's forward dynamics, about 10x faster,
                     held to Simbody within 1e-4 relative energy by the unit tests)
  --out DIR          output directory (created)
  --seed S           random seed (default 1)
  --threads N        worker threads (default: all cores)
  --quiet            no progress bar
  --json             print the study table (results.json of DIR, or of OUT for merge) on
                     stdout instead of the text tables; every experiment and merge, not report
)";

// A positive integer option.
long positiveInteger(const Args& args, const std::string& name, long fallback) {
  return static_cast<long>(args.integer(name, fallback, 1, 999999999999));
}

// The options ista-quality and energy-table share: --ista-m M and --ista-dt S (ISTA's samples
// per edge and time step; an edge lasts (m−1)Δt), --dynamics simbody|fast (the plant of the
// executions), --speeds (positive), the seed and threads.
template <typename Options>
void sharedOptions(const Args& args, std::uint64_t seed, int threads, Options& o) {
  o.ista_samples = static_cast<int>(positiveInteger(args, "ista-m", o.ista_samples));
  if (auto v = args.number("ista-dt")) {
    TAUEX_CHECK(std::isfinite(*v) && *v > 0.0, ErrorCode::kInvalidArgument, "ista-dt",
                "must be a positive time step [s]");
    o.ista_dt = *v;
  }
  const std::string plant = args.option("dynamics", "simbody");
  TAUEX_CHECK(plant == "simbody" || plant == "fast", ErrorCode::kInvalidArgument, "dynamics",
              "expected simbody or fast, got '" + plant + "'");
  o.dynamics = plant == "fast" ? cost::ExecutionOptions::Dynamics::kFast
                               : cost::ExecutionOptions::Dynamics::kSimbody;
  o.seed = seed;
  o.threads = threads;
  if (auto s = args.option("speeds")) {
    o.speeds = parseNumberList(*s, "--speeds");
    for (const double v : o.speeds) {
      TAUEX_CHECK(v > 0, ErrorCode::kInvalidArgument, "--speeds",
                  "'" + std::to_string(v) + "' is not a positive number");
    }
    TAUEX_CHECK(!o.speeds.empty(), ErrorCode::kInvalidArgument, "--speeds",
                "needs at least one value");
  }
}

void writeFile(const std::filesystem::path& path, const std::string& text) {
  io::writeTextFile(path.string(), text);
}

std::string csvNumber(double v) {
  if (!std::isfinite(v)) return "";
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

/// A progress bar per stage on stderr.
class StageProgress {
 public:
  explicit StageProgress(bool enabled) : enabled_(enabled) {}
  ~StageProgress() {
    if (bar_) bar_->finish();
  }
  void operator()(const std::string& stage, long done, long total) {
    if (stage != stage_) {
      if (bar_) bar_->finish();
      bar_ = std::make_unique<ProgressBar>(stage, total, enabled_);
      stage_ = stage;
    }
    bar_->update(done);
  }

 private:
  bool enabled_;
  std::string stage_;
  std::unique_ptr<ProgressBar> bar_;
};

int runIstaQuality(const Args& args, const std::shared_ptr<const robot::RobotModel>& model,
                   const std::shared_ptr<const geometry::Scene>& scene,
                   const std::filesystem::path& out, std::uint64_t seed, int threads) {
  experiments::IstaQualityOptions o;
  o.paths = positiveInteger(args, "paths", 5000);
  o.rrt_iterations = positiveInteger(args, "iterations", 3000);
  sharedOptions(args, seed, threads, o);
  if (auto v = args.number("max-speed")) o.max_speed = *v;
  StageProgress progress(!args.flag("quiet"));
  const experiments::IstaQualityResult r =
      experiments::runIstaQuality(model, scene, o, std::ref(progress));

  nlohmann::json rows = nlohmann::json::array();
  std::ostringstream csv;
  csv << "speed,rho_ista,rho_ed,rho_ista_static,admissible_fraction,paths\n";
  experiments::PlotSeries s_ista{"ISTA (m=" + std::to_string(o.ista_samples) +
                                 ", dt=" + fixed(o.ista_dt, 2) + " s)"};
  experiments::PlotSeries s_ed{"ED"};
  experiments::PlotSeries s_static{"ISTA's static part"};
  Table t({"speed [rad/s]", "rho ISTA", "rho ED", "rho static", "admissible", "paths"});
  for (const auto& row : r.rows) {
    rows.push_back({{"speed", row.speed},
                    {"rho_ista", row.rho_ista},
                    {"rho_ed", row.rho_ed},
                    {"rho_ista_static", row.rho_ista_static},
                    {"admissible_fraction", row.admissible_fraction},
                    {"paths", row.paths}});
    csv << csvNumber(row.speed) << ',' << csvNumber(row.rho_ista) << ',' << csvNumber(row.rho_ed)
        << ',' << csvNumber(row.rho_ista_static) << ',' << csvNumber(row.admissible_fraction) << ','
        << row.paths << '\n';
    s_ista.add(row.speed, row.rho_ista);
    s_ed.add(row.speed, row.rho_ed);
    s_static.add(row.speed, row.rho_ista_static);
    t.addRow({fixed(row.speed, 2), fixed(row.rho_ista, 4), fixed(row.rho_ed, 4),
              fixed(row.rho_ista_static, 4), fixed(row.admissible_fraction, 3),
              std::to_string(row.paths)});
  }
  // Per path: ED, ISTA, ISTA's static part and the true energy at each simulated speed.
  std::ostringstream paths_csv;
  paths_csv << "path,vertices,ed,ista,ista_static";
  for (const auto& row : r.rows) paths_csv << ",energy_" << csvNumber(row.speed);
  paths_csv << '\n';
  std::size_t vertices = 0;
  std::vector<double> static_share;
  for (std::size_t i = 0; i < r.paths.size(); ++i) {
    const auto& p = r.paths[i];
    vertices += p.vertices;
    if (p.ista > 0) static_share.push_back(p.ista_static / p.ista);
    paths_csv << i << ',' << p.vertices << ',' << csvNumber(p.ed) << ',' << csvNumber(p.ista) << ','
              << csvNumber(p.ista_static);
    for (std::size_t k = 0; k < r.rows.size(); ++k)
      paths_csv << ',' << (k < p.energy.size() ? csvNumber(p.energy[k]) : std::string());
    paths_csv << '\n';
  }
  std::sort(static_share.begin(), static_share.end());
  const double median_static_share =
      static_share.empty() ? 0.0 : static_share[static_share.size() / 2];
  const nlohmann::json doc = {
      {"experiment", "ista-quality"},
      {"robot", model->id()},
      {"scene", scene->id},
      {"seed", seed},
      {"paths", o.paths},
      {"rrt_iterations", o.rrt_iterations},
      {"step", o.step},
      {"ista", {{"m", o.ista_samples}, {"dt", o.ista_dt}}},
      {"dynamics", args.option("dynamics").value_or("simbody")},
      {"pairs_drawn", r.attempts},
      {"mean_vertices", static_cast<double>(vertices) / static_cast<double>(r.paths.size())},
      {"median_ista_static_share", median_static_share},
      {"rows", rows}};
  writeFile(out / "results.json", doc.dump(2) + "\n");
  writeFile(out / "ista_quality.csv", csv.str());
  writeFile(out / "paths.csv", paths_csv.str());
  experiments::PlotOptions plot;
  plot.title = "Spearman rho against the true energy (" + std::to_string(o.paths) + " paths)";
  plot.x_label = "average joint speed [rad/s]";
  plot.y_label = "Spearman rho";
  plot.y_max = 1.0;
  writeFile(out / "ista_quality.svg", experiments::svgPlot({s_ista, s_ed, s_static}, plot));
  t.print(std::cout);
  std::cout << "median share of ISTA's static part (|g|² at its samples): "
            << fixed(median_static_share, 3) << '\n';
  std::cout << "wrote " << (out / "results.json").string()
            << ", ista_quality.csv, paths.csv, ista_quality.svg\n";
  return 0;
}

int runEnergyTable(const Args& args, const std::shared_ptr<const robot::RobotModel>& model,
                   const std::shared_ptr<const geometry::Scene>& scene,
                   const std::filesystem::path& out, std::uint64_t seed, int threads) {
  experiments::EnergyTableOptions o;
  o.instances = positiveInteger(args, "instances", 100);
  o.iterations = positiveInteger(args, "iterations", 3000);
  sharedOptions(args, seed, threads, o);
  StageProgress progress(!args.flag("quiet"));
  const experiments::EnergyTableResult r =
      experiments::runEnergyTable(model, scene, o, std::ref(progress));

  nlohmann::json rows = nlohmann::json::array();
  std::ostringstream csv;
  csv << "speed,energy_tau,energy_d,saving_pct,p_value,instances\n";
  Table t(
      {"speed [rad/s]", "tau-RRT* [N²·m²·s]", "d-RRT* [N²·m²·s]", "saving [%]", "p", "instances"});
  experiments::PlotSeries e_tau{"tau-RRT*"};
  experiments::PlotSeries e_d{"d-RRT*"};
  for (const auto& row : r.rows) {
    rows.push_back({{"speed", row.speed},
                    {"energy_tau", row.energy_tau},
                    {"energy_d", row.energy_d},
                    {"saving_pct", row.saving_pct},
                    {"p_value", row.p_value},
                    {"instances", row.instances}});
    csv << csvNumber(row.speed) << ',' << csvNumber(row.energy_tau) << ','
        << csvNumber(row.energy_d) << ',' << csvNumber(row.saving_pct) << ','
        << csvNumber(row.p_value) << ',' << row.instances << '\n';
    t.addRow({fixed(row.speed, 2), fixed(row.energy_tau, 2), fixed(row.energy_d, 2),
              fixed(row.saving_pct, 1), fixed(row.p_value, 4), std::to_string(row.instances)});
    e_tau.add(row.speed, row.energy_tau);
    e_d.add(row.speed, row.energy_d);
  }
  nlohmann::json runtime = nlohmann::json::array();
  std::ostringstream rcsv;
  rcsv << "iterations,time_tau_s,time_d_s,ratio,instances\n";
  experiments::PlotSeries ratio{"tau-RRT* / d-RRT*"};
  Table rt({"iterations", "tau-RRT* [s]", "d-RRT* [s]", "ratio"});
  for (const auto& row : r.runtime) {
    runtime.push_back({{"iterations", row.iterations},
                       {"time_tau_s", row.time_tau_s},
                       {"time_d_s", row.time_d_s},
                       {"ratio", row.ratio},
                       {"instances", row.instances}});
    rcsv << row.iterations << ',' << csvNumber(row.time_tau_s) << ',' << csvNumber(row.time_d_s)
         << ',' << csvNumber(row.ratio) << ',' << row.instances << '\n';
    rt.addRow({std::to_string(row.iterations), fixed(row.time_tau_s, 4), fixed(row.time_d_s, 4),
               fixed(row.ratio, 3)});
    ratio.add(static_cast<double>(row.iterations), row.ratio);
  }
  // Per instance and planner: the path's ED, ISTA, ISTA's static part and true energies; and
  // their means over the instances both planners solved, to see what tau-RRT* traded.
  std::ostringstream icsv;
  icsv << "instance,planner,found,vertices,ed,ista,ista_static";
  for (double v : o.speeds) icsv << ",energy_" << csvNumber(v);
  icsv << '\n';
  double sum[2][4] = {};
  long both = 0, found_tau = 0, found_d = 0;
  for (std::size_t i = 0; i < r.instances.size(); ++i) {
    const auto& inst = r.instances[i];
    const experiments::PathScores* scores[2] = {&inst.scores_tau, &inst.scores_d};
    const bool found[2] = {inst.found_tau, inst.found_d};
    const std::vector<double>* energies[2] = {&inst.energy_tau, &inst.energy_d};
    found_tau += found[0] ? 1 : 0;
    found_d += found[1] ? 1 : 0;
    for (int k = 0; k < 2; ++k) {
      icsv << i << ',' << (k == 0 ? "tau" : "d") << ',' << (found[k] ? 1 : 0) << ','
           << scores[k]->vertices << ',' << csvNumber(scores[k]->ed) << ','
           << csvNumber(scores[k]->ista) << ',' << csvNumber(scores[k]->ista_static);
      for (double e : *energies[k]) icsv << ',' << csvNumber(e);
      icsv << '\n';
    }
    if (!inst.found_tau || !inst.found_d) continue;
    ++both;
    for (int k = 0; k < 2; ++k) {
      sum[k][0] += static_cast<double>(scores[k]->vertices);
      sum[k][1] += scores[k]->ed;
      sum[k][2] += scores[k]->ista;
      sum[k][3] += scores[k]->ista_static;
    }
  }
  nlohmann::json path_scores = nlohmann::json::object();
  Table ps({"planner", "vertices", "ED [rad]", "ISTA", "static part", "dynamic part"});
  for (int k = 0; k < 2; ++k) {
    const double b = both > 0 ? static_cast<double>(both) : 1.0;
    const double v = sum[k][0] / b, e = sum[k][1] / b, ista = sum[k][2] / b, st = sum[k][3] / b;
    path_scores[k == 0 ? "tau" : "d"] = {
        {"vertices", v}, {"ed", e}, {"ista", ista}, {"ista_static", st}, {"instances", both}};
    ps.addRow({k == 0 ? "tau-RRT*" : "d-RRT*", fixed(v, 2), fixed(e, 3), fixed(ista, 2),
               fixed(st, 2), fixed(ista - st, 2)});
  }
  const nlohmann::json doc = {{"experiment", "energy-table"},
                              {"robot", model->id()},
                              {"scene", scene->id},
                              {"seed", seed},
                              {"instances", o.instances},
                              {"iterations", o.iterations},
                              {"step", o.step},
                              {"ista", {{"m", o.ista_samples}, {"dt", o.ista_dt}}},
                              {"dynamics", args.option("dynamics").value_or("simbody")},
                              {"found_tau", found_tau},
                              {"found_d", found_d},
                              {"significance_test", "wilcoxon_signed_rank_normal_approximation"},
                              {"rows", rows},
                              {"path_scores", path_scores},
                              {"runtime", runtime}};
  writeFile(out / "results.json", doc.dump(2) + "\n");
  writeFile(out / "energy_table.csv", csv.str());
  writeFile(out / "runtime_ratio.csv", rcsv.str());
  writeFile(out / "instances.csv", icsv.str());
  experiments::PlotOptions plot;
  plot.title = "Mean true energy (" + std::to_string(o.instances) + " instances, " +
               std::to_string(o.iterations) + " iterations)";
  plot.x_label = "average joint speed [rad/s]";
  plot.y_label = "energy [N²·m²·s]";
  plot.y_min = 0.0;
  writeFile(out / "energy_table.svg", experiments::svgPlot({e_tau, e_d}, plot));
  experiments::PlotOptions rplot;
  rplot.title = "Planning time ratio tau-RRT* / d-RRT*";
  rplot.x_label = "iterations";
  rplot.y_label = "time ratio";
  rplot.y_min = 0.0;
  writeFile(out / "runtime_ratio.svg", experiments::svgPlot({ratio}, rplot));
  std::cout << "tau-RRT* found " << found_tau << ", d-RRT* found " << found_d << " of "
            << o.instances << " instances\n";
  t.print(std::cout);
  rt.print(std::cout);
  std::cout << "path scores, means over the " << both << " instances both planners solved:\n";
  ps.print(std::cout);
  std::cout << "wrote " << (out / "results.json").string()
            << ", energy_table.csv/.svg, runtime_ratio.csv/.svg, instances.csv\n";
  return 0;
}

int runIllustrations(const Args& args, const std::shared_ptr<const robot::RobotModel>& model,
                     const std::shared_ptr<const geometry::Scene>& scene,
                     const std::filesystem::path& out, std::uint64_t seed, int threads) {
  experiments::IllustrationOptions o;
  if (args.number("iterations")) o.iterations = {positiveInteger(args, "iterations", 1000)};
  o.seed = seed;
  o.threads = threads;
  const experiments::IllustrationResult r = experiments::runIllustrations(model, scene, o);
  nlohmann::json runs = nlohmann::json::array();
  Table t({"scenario", "planner", "iterations", "found", "energy [N²·m²·s]", "admissible", "ista",
           "ed [rad]", "vertices"});
  for (const auto& run : r.runs) {
    nlohmann::json path = nlohmann::json::array();
    for (const auto& q : run.path) path.push_back({q[0], q[1]});
    runs.push_back({{"scenario", run.scenario},
                    {"planner", run.planner},
                    {"iterations", run.iterations},
                    {"found", run.found},
                    {"energy", run.energy},
                    {"admissible", run.admissible},
                    {"ista", run.ista},
                    {"ed", run.ed},
                    {"tree_edges", run.tree_edges.size()},
                    {"path", path}});
    t.addRow({run.scenario, run.planner, std::to_string(run.iterations), run.found ? "yes" : "no",
              fixed(run.energy, 3), run.admissible ? "yes" : "no", fixed(run.ista, 3),
              fixed(run.ed, 3), std::to_string(run.path.size())});
  }
  nlohmann::json scenarios = nlohmann::json::array();
  for (const auto& sc : r.scenarios) {
    scenarios.push_back({{"name", sc.name},
                         {"joints", {sc.joint_names[0], sc.joint_names[1]}},
                         {"start", {sc.start[0], sc.start[1]}},
                         {"goal", {sc.goal[0], sc.goal[1]}}});
    for (long long it : o.iterations) {
      std::vector<experiments::PlotSeries> series;
      experiments::PlotSeries blocked;
      blocked.style = experiments::PlotSeries::Style::kScatter;
      blocked.color = "#bbbbbb";
      blocked.marker_radius = 2.5;
      for (const auto& b : sc.blocked) blocked.add(b[0], b[1]);
      if (!blocked.x.empty()) {
        blocked.label = "collision";
        series.push_back(blocked);
      }
      std::vector<std::string> notes;
      for (const auto& run : r.runs) {
        if (run.scenario != sc.name || run.iterations != it) continue;
        const bool tau = run.planner == "tau-RRT*";
        experiments::PlotSeries tree;
        tree.style = experiments::PlotSeries::Style::kSegments;
        tree.color = tau ? "#9ecae1" : "#fcbba1";
        tree.width = 0.6;
        for (const auto& e : run.tree_edges) {
          tree.x.insert(tree.x.end(), {e[0], e[2]});
          tree.y.insert(tree.y.end(), {e[1], e[3]});
        }
        series.push_back(tree);
        experiments::PlotSeries path{run.planner + " path"};
        path.color = tau ? "#08519c" : "#a50f15";
        path.width = 2.5;
        for (const auto& q : run.path) path.add(q[0], q[1]);
        series.push_back(path);
        notes.push_back(run.planner + ": " +
                        (run.found ? "energy " + fixed(run.energy, 2) + " N²·m²·s at " +
                                         fixed(o.speed, 1) + " rad/s" +
                                         (run.admissible ? "" : " (exceeds a torque limit)") +
                                         ", ED " + fixed(run.ed, 2) + " rad"
                                   : std::string("no path")));
      }
      experiments::PlotOptions plot;
      plot.title =
          sc.name + ": tau-RRT* (blue) and d-RRT* (red), " + std::to_string(it) + " iterations";
      plot.x_label = sc.joint_names[0] + " [rad]";
      plot.y_label = sc.joint_names[1] + " [rad]";
      plot.x_min = sc.lower[0];
      plot.x_max = sc.upper[0];
      plot.y_min = sc.lower[1];
      plot.y_max = sc.upper[1];
      plot.width = 640;
      plot.height = 560;
      plot.notes = notes;
      writeFile(out / (sc.name + "_" + std::to_string(it) + ".svg"),
                experiments::svgPlot(series, plot));
    }
  }
  const nlohmann::json doc = {{"experiment", "illustrations"},
                              {"robot", model->id()},
                              {"scene", scene->id},
                              {"seed", seed},
                              {"speed", o.speed},
                              {"step", o.step},
                              {"scenarios", scenarios},
                              {"runs", runs}};
  writeFile(out / "results.json", doc.dump(2) + "\n");
  t.print(std::cout);
  std::cout << "wrote " << (out / "results.json").string() << " and one SVG per scenario and "
            << "iteration limit\n";
  return 0;
}

int runExperiment(const std::vector<std::string>& argv) {
  if (!argv.empty() && argv.front() == "exploration") return runExplorationStudyCommand(argv);
  if (!argv.empty() && argv.front() == "merge") return runStudyMergeCommand(argv);
  if (!argv.empty() && argv.front() == "report") return runStudyReportCommand(argv);
  if (!argv.empty() && argv.front() == "shards") return runStudyShardsCommand(argv);
  const Args args(argv,
                  {"out", "paths", "instances", "iterations", "seed", "threads", "speeds",
                   "max-speed", "scenes-dir", "scene", "robot", "ista-m", "ista-dt", "dynamics"},
                  {"quiet"});
  if (args.help(kUsage)) return 0;
  TAUEX_CHECK(args.positionals().size() == 1, ErrorCode::kInvalidArgument, "experiment",
              "expected one experiment name: ista-quality, energy-table, illustrations, "
              "exploration or merge, first (see tauex experiment --help)");
  const std::string name = args.positionals()[0];
  TAUEX_CHECK(name == "ista-quality" || name == "energy-table" || name == "illustrations",
              ErrorCode::kInvalidArgument, "experiment",
              "unknown experiment '" + name +
                  "' (ista-quality, energy-table, illustrations, exploration, merge; the name "
                  "comes first)");
  const std::filesystem::path out(args.required("out"));
  std::filesystem::create_directories(out);
  const auto seed = static_cast<std::uint64_t>(args.integer("seed", 1, 0, kMaxSeed));
  const int threads = static_cast<int>(positiveInteger(args, "threads", 0));

  const io::Catalog catalog = loadCatalog(args.option("scenes-dir", io::Catalog::defaultDir()));
  const io::SceneEntry& entry = catalog.scene(args.option("scene", "four_spheres"));
  const auto model = catalog.robot(args.option("robot", entry.scene->robot));
  // Another robot than the scene's is placed at its base (io/scene_placement.hpp).
  const auto scene_ptr =
      io::placeRobot(entry.scene, *model, ErrorCode::kInvalidArgument, "--robot",
                     io::kPlacementMargin, catalog.robot(entry.scene->robot).get());
  if (name == "ista-quality") return runIstaQuality(args, model, scene_ptr, out, seed, threads);
  if (name == "illustrations") return runIllustrations(args, model, scene_ptr, out, seed, threads);
  return runEnergyTable(args, model, scene_ptr, out, seed, threads);
}

/// `--json`: the experiment runs with its text output silenced, then its results.json (the
/// directory of --out, or OUT of merge) is printed; `null` if it wrote none (a shard).
int run(const std::vector<std::string>& argv) {
  if (!argv.empty() && argv.front() == "report") return runExperiment(argv);  // Markdown/CSV
  std::vector<std::string> rest = argv;
  const auto flags = std::remove(rest.begin(), rest.end(), "--json");
  const bool json = flags != rest.end();
  rest.erase(flags, rest.end());
  if (!json) return runExperiment(rest);
  std::string dir;
  for (std::size_t i = 0; i + 1 < rest.size(); ++i) {
    if (rest[i] == "--out") dir = rest[i + 1];
  }
  if (!rest.empty() && rest.front() == "merge" && rest.size() > 1) dir = rest[1];
  std::ostringstream silenced;
  std::streambuf* const text = std::cout.rdbuf(silenced.rdbuf());
  int status = 0;
  try {
    status = runExperiment(rest);
  } catch (...) {
    std::cout.rdbuf(text);
    throw;
  }
  std::cout.rdbuf(text);
  const std::filesystem::path results = std::filesystem::path(dir) / "results.json";
  const bool wrote = !dir.empty() && std::filesystem::exists(results);
  std::cout << (wrote ? io::readJsonFile(results.string()).dump(2) : "null") << "\n";
  return status;
}

}  // namespace

Command experimentCommand() {
  return {"experiment",
          "run an experiment (ista-quality, energy-table, illustrations; exploration, merge)",
          &run};
}

}  // namespace tauex::cli
