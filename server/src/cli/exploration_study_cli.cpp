#include <algorithm>
#include <filesystem>
#include <iostream>
#include <map>
#include <numeric>
#include <set>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "cli/args.hpp"
#include "cli/output.hpp"

#include "jobs/experiment_study.hpp"
#include "tauex/core/error.hpp"
#include "tauex/experiments/exploration_study.hpp"
#include "tauex/io/catalog.hpp"
#include "tauex/io/scene_placement.hpp"
#include "tauex/runs/run.hpp"

namespace tauex::cli {
namespace {

constexpr const char* kExplorationStudyUsage =
    R"(usage: tauex experiment exploration --out DIR [--algorithms a,b,...] [--scenes E1,E2,...]
                        [--seeds 1-50 | 1,2,3] [--budgets 0:30:0.5 | 0,5,10]
                        [--energy-unit J] [--params name=value,...] [--robot ID]
                        [--explorable-samples N] [--jobs N]
                        [--shard I/N] [--scenes-dir DIR] [--quiet]
       tauex experiment merge OUT DIR...
       tauex experiment shards --shards N [study flags as above] [--measured DIR]

exploration: the chapter-5 study (Figs. 5.5-5.8). Every algorithm x scene x seed runs once, to
the largest budget; the explored volume at each J_max of the grid is that of the last sensing
whose energy was at most J_max, read off the run's trace. Each finished run is written at once
(atomically) to DIR/runs/<algorithm>/<scene>/<seed>.csv, so a study that was interrupted
resumes where it stopped (runs already in DIR are kept) and gives the same results. When DIR
holds every run: results.json (mean, std, 95 % CI and n of the explored volume per algorithm,
scene and budget; the energy each algorithm's mean curve needs to reach 90/95/99 % of the
scene's explorable volume, DIR/explorable/<scene>.csv: the volume scans from 2000 sampled
collision-free configurations explore, fixed before any run), curves.csv, thresholds.csv,
runs.csv (per run: stop reason, steps, energy, time, volume, scans, max torque ratio
max|tau_i|/limit_i and whether it exceeded 1) and per figure a CSV and an SVG
(fig5_5/5_6/5_7_variants_<scene>: the Algorithm 5 variants up to 10 units;
fig5_8_baselines_E1 and baselines_<scene>: EXP-tau-RRT* against the others, whole grid).

  --out DIR           study directory (created; resumed if it holds the same study)
  --algorithms LIST   exploration algorithms (default: Table 5.1's exp_tau_rrt_star,
                      exp_tau_rrt, exp_d_rrt_star, exp_tau_rrt_star_v, rf, mer_cspace, set,
                      cov)
  --scenes LIST       scenes (default: E1,E2,E3)
  --seeds LIST        seeds, ranges allowed (default: 1-50)
  --budgets GRID      J_max grid in energy units, START:STOP:STEP or a list (default 0:30:0.5:
                      the dissertation's 0-10 of Figs. 5.5-5.7 and 0-30 of Fig. 5.8)
  --energy-unit J     N²·m²·s per energy unit (default: the energy of holding the scenes'
                      robot still for one second in its heaviest pose, max ‖g(q)‖² x 1 s, fixed
                      by the robot alone; tauex robots holding ID prints it)
  --params LIST       parameter overrides applied to every algorithm that declares them, e.g.
                      K=1000,max_iterations=50 (tauex run --help-algorithms lists them). The
                      study's protocol, unless overridden here: every algorithm senses every
                      sense_step=0.2 rad of joint travel (sense_step=0: at path vertices only)
                      and stops when no configuration gains a whole cell (min_gain = half a
                      cell's volume at the run's resolution)
  --explorable-samples N
                      configurations scanned for each scene's explorable volume, the
                      thresholds' reference (default 2000)
  --robot ID          run every scene with this robot instead of its own, placed at the scene's
                      base and started at its home (e.g. arm6_near: arm6 with a near-range
                      depth camera; the study's sensor regime)
  --jobs N            runs at a time (default: hardware threads; each run is single-threaded)
  --shard I/N         run only shard I of N: the runs go longest first (by a per-algorithm
                      cost estimate, runs of equal cost in a fixed permutation of the study
                      order) to the shard with the least estimated cost so far, so every shard
                      gets a mix of algorithms, scenes and seeds (docs/cluster.md)
  --quiet             no progress bar

merge: joins the run files of shard directories DIR... (each made with the same study flags and
a different --shard) into OUT and writes the same results as one unsharded study.

shards: prints the plan of --shards N as JSON (per shard: runs, estimated cost, algorithms,
scenes, seeds; the slowest shard's estimated cost over the mean). --measured DIR also costs
every run at the mean wall time of the runs of its algorithm and scene found in study
directory DIR (e.g. a one-seed slice) and reports that balance too.
)";

namespace fs = std::filesystem;

std::vector<std::string> splitNames(const std::string& text, const std::string& where) {
  std::vector<std::string> names;
  std::string item;
  std::istringstream in(text);
  while (std::getline(in, item, ',')) {
    TAUEX_CHECK(!item.empty(), ErrorCode::kInvalidArgument, where, "has an empty name");
    names.push_back(item);
  }
  TAUEX_CHECK(!names.empty(), ErrorCode::kInvalidArgument, where, "needs at least one name");
  return names;
}

void printResults(const experiments::StudyResults& r) {
  const auto& d = r.definition;
  // A middle column: the end of Figs. 5.5-5.7 (10 units) or half the grid if that is shorter.
  // It is the largest budget of the grid not above that; a curve has a point per budget.
  const double target = d.budgets.back() > 10.0 ? 10.0 : d.budgets.back() / 2;
  std::size_t mid = 0;
  while (mid + 1 < d.budgets.size() && d.budgets[mid + 1] <= target) ++mid;
  for (const auto& scene : d.scenes) {
    std::cout << scene << " (reference volume " << fixed(r.reference_volume.at(scene), 3) << " m³, "
              << (r.reference_basis.at(scene) == "explorable" ? "explorable"
                                                              : "largest mean of any algorithm")
              << ")\n";
    Table t({"algorithm", "n", "V(" + fixed(d.budgets[mid], 1) + ") [m³]",
             "V(" + fixed(d.budgets.back(), 1) + ") [m³]", "J 90 % [u]", "J 95 % [u]", "J 99 % [u]",
             "stop reasons"});
    for (const auto& c : r.curves) {
      if (c.scene != scene) continue;
      std::vector<std::string> row = {
          c.algorithm, std::to_string(c.points.back().volume.n),
          fixed(c.points[mid].volume.mean, 3),
          fixed(c.points.back().volume.mean, 3) + " ± " + fixed(c.points.back().volume.ci95, 3)};
      for (const auto& th : r.thresholds) {
        if (th.scene == scene && th.algorithm == c.algorithm) {
          row.push_back(th.reached ? fixed(th.budget, 2) : "-");
        }
      }
      std::string reasons;
      for (const auto& [reason, count] : c.stop_reasons) {
        reasons += (reasons.empty() ? "" : ", ") + reason + " " + std::to_string(count);
      }
      row.push_back(reasons);
      t.addRow(row);
    }
    t.print(std::cout);
  }
  std::cout << "energies in units of " << fixed(d.energy_unit, 1) << " N²·m²·s\n";
}

void writeOutputs(const fs::path& dir, const experiments::StudyResults& r) {
  server::writeStudyResults(dir.string(), r);
  printResults(r);
  std::cout << "wrote " << (dir / "results.json").string()
            << ", curves.csv, thresholds.csv, runs.csv and a CSV and SVG per figure\n";
}

// The study definition of the flags --algorithms --scenes --seeds --budgets --energy-unit
// --params, validated; without --energy-unit, the unit of the scenes' robot (in `catalog`).
experiments::ExplorationStudyDefinition definitionFromArgs(
    const Args& args, const std::vector<AlgorithmInfo>& available, const io::Catalog& catalog) {
  experiments::ExplorationStudyDefinition d;
  d.algorithms = args.option("algorithms") ? splitNames(*args.option("algorithms"), "--algorithms")
                                           : experiments::studyAlgorithms(available);
  d.scenes = splitNames(args.option("scenes", "E1,E2,E3"), "--scenes");
  d.seeds = experiments::parseSeedList(args.option("seeds", "1-50"), "--seeds");
  d.budgets = experiments::parseBudgetList(args.option("budgets", "0:30:0.5"), "--budgets");
  d.robot = args.option("robot", "");
  if (auto n = args.number("explorable-samples")) {
    d.explorable_samples = experiments::explorableSamples(*n, "--explorable-samples");
  }
  if (!d.robot.empty()) catalog.robot(d.robot);  // unknown_robot, naming it
  if (auto unit = args.number("energy-unit")) {
    d.energy_unit = *unit;
    TAUEX_CHECK(d.energy_unit > 0, ErrorCode::kInvalidArgument, "--energy-unit",
                "must be a positive number of N²·m²·s");
  } else {
    std::vector<std::shared_ptr<const robot::RobotModel>> robots;
    for (const auto& name : d.scenes) {
      robots.push_back(catalog.robot(d.robot.empty() ? catalog.scene(name).scene->robot : d.robot));
    }
    d.energy_unit = experiments::studyEnergyUnit(robots, "--energy-unit");
  }
  if (auto p = args.option("params")) {
    d.params = experiments::parseParamOverrides(*p, "--params");
    std::sort(d.params.begin(), d.params.end());
  }
  experiments::validateStudy(d, available);
  return d;
}

// The mean and slowest of the shards' costs, and their ratio.
nlohmann::json balance(const std::vector<double>& loads) {
  const double sum = std::accumulate(loads.begin(), loads.end(), 0.0);
  const double slowest = loads.empty() ? 0.0 : *std::max_element(loads.begin(), loads.end());
  const double mean = loads.empty() ? 0.0 : sum / static_cast<double>(loads.size());
  return {
      {"mean", mean}, {"slowest", slowest}, {"slowest_over_mean", mean > 0 ? slowest / mean : 0.0}};
}

}  // namespace

int runExplorationStudyCommand(const std::vector<std::string>& argv) {
  const Args args(argv,
                  {"out", "algorithms", "scenes", "seeds", "budgets", "energy-unit", "params",
                   "jobs", "shard", "scenes-dir", "robot", "explorable-samples"},
                  {"quiet"});
  if (args.help(kExplorationStudyUsage)) return 0;
  TAUEX_CHECK(args.positionals().size() == 1, ErrorCode::kInvalidArgument, "experiment",
              "exploration takes no further arguments (see tauex experiment --help)");
  const fs::path dir(args.required("out"));

  // Algorithm 5, its variants, the baselines and COV (from the coverage module).
  const std::vector<AlgorithmInfo> available = runs::explorationRunAlgorithms();
  const io::Catalog catalog = loadCatalog(args.option("scenes-dir", io::Catalog::defaultDir()));
  const experiments::ExplorationStudyDefinition d = definitionFromArgs(args, available, catalog);
  const experiments::StudyShard shard =
      experiments::parseShard(args.option("shard", "0/1"), "--shard");
  const int jobs = static_cast<int>(
      args.integer("jobs", std::max(1u, std::thread::hardware_concurrency()), 1, 256));

  experiments::StudyEnvironment env;
  env.algorithms = available;
  for (const auto& name : d.scenes) {
    auto scene = catalog.scene(name).scene;
    if (!d.robot.empty()) {
      // Another robot than the scene's is placed at its base (io/scene_placement.hpp).
      scene = io::placeRobot(scene, *catalog.robot(d.robot), ErrorCode::kInvalidArgument, "--robot",
                             io::kPlacementMargin, catalog.robot(scene->robot).get());
    }
    env.scenes[name] = scene;
    env.robots[scene->robot] = catalog.robot(scene->robot);
  }

  server::claimStudyDirectory(dir.string(), d);
  const long shard_runs = static_cast<long>(experiments::shardRuns(d, shard).size());
  std::cerr << "exploration study: " << d.algorithms.size() << " algorithms x " << d.scenes.size()
            << " scenes x " << d.seeds.size() << " seeds = " << experiments::studyRuns(d).size()
            << " runs to J_max = " << d.budgets.back() << " units ("
            << d.budgets.back() * d.energy_unit << " N²·m²·s); shard " << shard.index << "/"
            << shard.count << ": " << shard_runs << " runs, " << jobs << " at a time\n";
  ProgressBar bar("exploration study", shard_runs, !args.flag("quiet"));
  const experiments::StudyRunSummary s = experiments::runStudy(
      d, shard, env, dir.string(), jobs, [&](long done, long, const experiments::StudyRunKey&) {
        bar.update(done);
      });
  bar.finish();
  std::cout << "ran " << s.ran << " runs, " << s.skipped << " were already in " << dir.string()
            << "\n";

  const auto missing = experiments::missingRuns(d, dir.string());
  if (!missing.empty()) {
    std::cout << missing.size() << " runs of the study are in other shards; when they are done, "
              << "join them with: tauex experiment merge OUT " << dir.string() << " ...\n";
    return 0;
  }
  writeOutputs(dir, experiments::loadStudyResults(d, dir.string()));
  return 0;
}

int runStudyMergeCommand(const std::vector<std::string>& argv) {
  const Args args(argv, {}, {"quiet"});
  if (args.help(kExplorationStudyUsage)) return 0;
  const auto& pos = args.positionals();
  TAUEX_CHECK(pos.size() >= 3, ErrorCode::kInvalidArgument, "merge",
              "expected OUT and at least one shard directory: tauex experiment merge OUT DIR...");
  const fs::path out(pos[1]);
  std::vector<std::string> shards(pos.begin() + 2, pos.end());
  const experiments::ExplorationStudyDefinition d = server::readStudyManifest(shards.front());
  for (const auto& s : shards) {
    TAUEX_CHECK(server::readStudyManifest(s) == d, ErrorCode::kInvalidArgument, s,
                "holds a different study than " + shards.front() + " (compare their study.json)");
  }
  server::claimStudyDirectory(out.string(), d);
  const long present = experiments::mergeRunFiles(d, shards, out.string());
  std::cout << "merged " << shards.size() << " directories: " << present << " of "
            << experiments::studyRuns(d).size() << " runs in " << out.string() << "\n";
  writeOutputs(out, experiments::loadStudyResults(d, out.string()));
  return 0;
}

int runStudyShardsCommand(const std::vector<std::string>& argv) {
  const Args args(argv,
                  {"shards", "algorithms", "scenes", "seeds", "budgets", "energy-unit", "params",
                   "measured", "scenes-dir", "robot", "explorable-samples"},
                  {});
  if (args.help(kExplorationStudyUsage)) return 0;
  TAUEX_CHECK(args.positionals().size() == 1, ErrorCode::kInvalidArgument, "experiment",
              "shards takes no further arguments (see tauex experiment exploration --help)");
  const int count = static_cast<int>(args.integer("shards", 0, 1, 100000));
  TAUEX_CHECK(count >= 1, ErrorCode::kInvalidArgument, "--shards", "is required");
  const experiments::ExplorationStudyDefinition d =
      definitionFromArgs(args, runs::explorationRunAlgorithms(),
                         loadCatalog(args.option("scenes-dir", io::Catalog::defaultDir())));
  const std::vector<experiments::StudyRunKey> runs = experiments::studyRuns(d);
  const std::vector<int> owner = experiments::shardAssignment(d, count);

  // Measured cost of an (algorithm, scene): the mean wall time of its runs in --measured DIR.
  std::map<std::pair<std::string, std::string>, std::pair<double, int>> measured;
  const auto measured_dir = args.option("measured");
  if (measured_dir) {
    TAUEX_CHECK(fs::is_directory(fs::path(*measured_dir) / "runs"), ErrorCode::kInvalidArgument,
                "--measured", *measured_dir + " is not a study directory (no runs/)");
    for (const auto& entry : fs::recursive_directory_iterator(fs::path(*measured_dir) / "runs")) {
      if (!entry.is_regular_file() || entry.path().extension() != ".csv") continue;
      const experiments::StudyRunTrace t = experiments::readRunTrace(entry.path().string());
      auto& m = measured[{t.key.algorithm, t.key.scene}];
      m.first += t.wall_time_s;
      m.second += 1;
    }
    for (const auto& a : d.algorithms) {
      for (const auto& s : d.scenes) {
        TAUEX_CHECK(measured.count({a, s}) == 1, ErrorCode::kInvalidArgument, "--measured",
                    *measured_dir + " has no run of " + a + " in " + s);
      }
    }
  }
  struct Shard {
    long runs = 0;
    double estimate = 0.0, measured = 0.0;
    std::set<std::string> algorithms, scenes;
    std::set<std::uint64_t> seeds;
  };
  std::vector<Shard> shards(static_cast<std::size_t>(count));
  for (std::size_t i = 0; i < runs.size(); ++i) {
    Shard& s = shards[static_cast<std::size_t>(owner[i])];
    ++s.runs;
    s.estimate +=
        static_cast<double>(experiments::studyRunCost(runs[i].algorithm, runs[i].scene)) / 1000.0;
    if (measured_dir) {
      const auto& m = measured.at({runs[i].algorithm, runs[i].scene});
      s.measured += m.first / m.second;
    }
    s.algorithms.insert(runs[i].algorithm);
    s.scenes.insert(runs[i].scene);
    s.seeds.insert(runs[i].seed);
  }
  nlohmann::json list = nlohmann::json::array();
  std::vector<double> estimates, measures;
  for (std::size_t i = 0; i < shards.size(); ++i) {
    const Shard& s = shards[i];
    nlohmann::json j = {{"shard", i},
                        {"runs", s.runs},
                        {"estimated_s", s.estimate},
                        {"algorithms", s.algorithms.size()},
                        {"scenes", s.scenes.size()},
                        {"seeds", s.seeds.size()}};
    if (measured_dir) j["measured_s"] = s.measured;
    list.push_back(j);
    estimates.push_back(s.estimate);
    measures.push_back(s.measured);
  }
  nlohmann::json doc = {
      {"runs", runs.size()}, {"shards", count}, {"estimated", balance(estimates)}, {"plan", list}};
  if (measured_dir) doc["measured"] = balance(measures);
  std::cout << doc.dump(2) << "\n";
  return 0;
}

}  // namespace tauex::cli
