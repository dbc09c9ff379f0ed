#include "cli/exploration_study_cli.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "cli/args.hpp"
#include "cli/output.hpp"

#include "tauex/core/error.hpp"
#include "tauex/coverage/cov_explorer.hpp"
#include "tauex/experiments/exploration_study.hpp"
#include "tauex/io/catalog.hpp"
#include "tauex/io/json_reader.hpp"

namespace tauex::cli {

const char* const kExplorationStudyUsage =
    R"(usage: tauex experiment exploration --out DIR [--algorithms a,b,...] [--scenes E1,E2,...]
                        [--seeds 1-50 | 1,2,3] [--budgets 0:30:0.5 | 0,5,10]
                        [--energy-unit J] [--params name=value,...] [--jobs N]
                        [--shard I/N] [--scenes-dir DIR] [--quiet]
       tauex experiment merge OUT DIR...

exploration: the chapter-5 study (Figs. 5.5-5.8). Every algorithm x scene x seed runs once, to
the largest budget; the explored volume at each J_max of the grid is that of the last sensing
whose energy was at most J_max, read off the run's trace. Each finished run is written at once
(atomically) to DIR/runs/<algorithm>/<scene>/<seed>.csv, so a study that was interrupted
resumes where it stopped (runs already in DIR are kept) and gives the same results. When DIR
holds every run: results.json (mean, std, 95 % CI and n of the explored volume per algorithm,
scene and budget; the energy each algorithm's mean curve needs to reach 90/95/99 % of the
largest mean volume any algorithm reached), curves.csv, thresholds.csv, runs.csv and per figure
a CSV and an SVG (fig5_5/5_6/5_7_variants_<scene>: the Algorithm 5 variants up to 10 units;
fig5_8_baselines_E1 and baselines_<scene>: EXP-tau-RRT* against the others, whole grid).

  --out DIR           study directory (created; resumed if it holds the same study)
  --algorithms LIST   exploration algorithms (default: every one tauex has)
  --scenes LIST       scenes (default: E1,E2,E3)
  --seeds LIST        seeds, ranges allowed (default: 1-50)
  --budgets GRID      J_max grid in energy units, START:STOP:STEP or a list (default 0:30:0.5:
                      the dissertation's 0-10 of Figs. 5.5-5.7 and 0-30 of Fig. 5.8)
  --energy-unit J     N²·m²·s per energy unit (default 320: our E1 natural stop, 9602 N²·m²·s
                      for EXP-tau-RRT* seed 1, at the 30 units where the dissertation's E1
                      volume has converged)
  --params LIST       parameter overrides applied to every algorithm that declares them, e.g.
                      K=1000,max_iterations=50 (tauex run --help-algorithms lists them)
  --jobs N            runs at a time (default: hardware threads; each run is single-threaded)
  --shard I/N         run only the runs whose index in the fixed study order is I mod N
  --quiet             no progress bar

merge: joins the run files of shard directories DIR... (each made with the same study flags and
a different --shard) into OUT and writes the same results as one unsharded study.
)";

namespace {

namespace fs = std::filesystem;

const char* kEnergyUnitBasis =
    "one energy unit = energy_unit N²·m²·s of true energy (∫τᵀτ dt of the simulated "
    "execution); the default 320 puts the dissertation's 30 units of Fig. 5.8, where its E1 "
    "volume has converged, at our measured E1 natural stop (EXP-τ-RRT*, seed 1, all defaults: "
    "9602 N²·m²·s ≈ 30 × 320)";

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

nlohmann::json definitionToJson(const experiments::ExplorationStudyDefinition& d) {
  nlohmann::json params = nlohmann::json::object();
  for (const auto& [name, value] : d.params) params[name] = value;
  return {{"algorithms", d.algorithms}, {"scenes", d.scenes},           {"seeds", d.seeds},
          {"budgets", d.budgets},       {"energy_unit", d.energy_unit}, {"params", params}};
}

experiments::ExplorationStudyDefinition definitionFromJson(const nlohmann::json& j,
                                                           const std::string& file) {
  experiments::ExplorationStudyDefinition d;
  try {
    d.algorithms = j.at("algorithms").get<std::vector<std::string>>();
    d.scenes = j.at("scenes").get<std::vector<std::string>>();
    d.seeds = j.at("seeds").get<std::vector<std::uint64_t>>();
    d.budgets = j.at("budgets").get<std::vector<double>>();
    d.energy_unit = j.at("energy_unit").get<double>();
    for (const auto& [name, value] : j.at("params").items()) {
      d.params.emplace_back(name, value.get<double>());
    }
  } catch (const nlohmann::json::exception& e) {
    throw Error(ErrorCode::kParseError, file, std::string("not a study definition: ") + e.what());
  }
  return d;
}

void writeTextAtomically(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    TAUEX_CHECK(static_cast<bool>(out), ErrorCode::kIoError, tmp.string(), "cannot write");
    out << text;
    out.flush();
    TAUEX_CHECK(static_cast<bool>(out), ErrorCode::kIoError, tmp.string(), "write failed");
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  TAUEX_CHECK(!ec, ErrorCode::kIoError, path.string(), "cannot rename into place: " + ec.message());
}

experiments::ExplorationStudyDefinition readManifest(const fs::path& dir) {
  const fs::path file = dir / "study.json";
  TAUEX_CHECK(fs::exists(file), ErrorCode::kInvalidArgument, dir.string(),
              "has no study.json: not a study directory");
  const nlohmann::json j = io::readJsonFile(file.string());
  TAUEX_CHECK(j.is_object() && j.contains("definition"), ErrorCode::kParseError, file.string(),
              "not a study manifest (no \"definition\")");
  return definitionFromJson(j.at("definition"), file.string());
}

// DIR/study.json records the study a directory belongs to; a directory of another study is
// refused rather than mixed.
void claimDirectory(const fs::path& dir, const experiments::ExplorationStudyDefinition& d) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  TAUEX_CHECK(!ec, ErrorCode::kIoError, dir.string(), "cannot create directory: " + ec.message());
  if (fs::exists(dir / "study.json")) {
    TAUEX_CHECK(readManifest(dir) == d, ErrorCode::kInvalidArgument, dir.string(),
                "holds a different study (see its study.json); use another directory");
    return;
  }
  writeTextAtomically(
      dir / "study.json",
      nlohmann::json({{"experiment", "exploration"}, {"definition", definitionToJson(d)}}).dump(2) +
          "\n");
}

nlohmann::json number(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

nlohmann::json resultsJson(const experiments::StudyResults& r) {
  const auto& d = r.definition;
  nlohmann::json curves = nlohmann::json::array();
  for (const auto& c : r.curves) {
    nlohmann::json points = nlohmann::json::array();
    for (const auto& p : c.points) {
      points.push_back({{"budget", p.budget},
                        {"energy", p.energy},
                        {"mean", number(p.volume.mean)},
                        {"std", number(p.volume.std)},
                        {"ci95", number(p.volume.ci95)},
                        {"n", p.volume.n}});
    }
    curves.push_back({{"algorithm", c.algorithm},
                      {"scene", c.scene},
                      {"stop_reasons", c.stop_reasons},
                      {"points", points}});
  }
  nlohmann::json thresholds = nlohmann::json::array();
  for (const auto& t : r.thresholds) {
    thresholds.push_back({{"algorithm", t.algorithm},
                          {"scene", t.scene},
                          {"fraction", t.fraction},
                          {"reached", t.reached},
                          {"energy", t.reached ? number(t.energy) : nlohmann::json(nullptr)},
                          {"budget", t.reached ? number(t.budget) : nlohmann::json(nullptr)}});
  }
  nlohmann::json figures = nlohmann::json::array();
  for (const auto& f : experiments::studyFigures(d)) {
    figures.push_back({{"name", f.name},
                       {"reproduces", f.title},
                       {"scene", f.scene},
                       {"algorithms", f.algorithms},
                       {"max_budget", f.max_budget},
                       {"files", {f.name + ".svg", f.name + ".csv"}}});
  }
  nlohmann::json runs = nlohmann::json::array();
  for (const auto& t : r.runs) {
    runs.push_back({{"algorithm", t.key.algorithm},
                    {"scene", t.key.scene},
                    {"seed", t.key.seed},
                    {"stop_reason", t.stop_reason},
                    {"steps", t.steps},
                    {"energy", t.energy},
                    {"time_s", t.time_s},
                    {"explored", t.explored}});
  }
  return {
      {"experiment", "exploration"},
      {"definition", definitionToJson(d)},
      {"energy_unit", {{"value", d.energy_unit}, {"unit", "N²·m²·s"}, {"basis", kEnergyUnitBasis}}},
      {"volume_at_budget",
       "explored volume [m³] of the last sensing whose true energy was at most J_max (the "
       "sensing where a run stopped at its own budget counts at that budget); each run goes "
       "once to the largest J_max"},
      {"confidence_interval", "95 % of the mean, Student t with n - 1 degrees of freedom"},
      {"threshold_reference",
       "per scene, the largest mean explored volume any algorithm reached at the largest "
       "J_max; energy = smallest energy at which an algorithm's mean volume reaches the "
       "fraction of it"},
      {"reference_volume", r.reference_volume},
      {"curves", curves},
      {"thresholds", thresholds},
      {"figures", figures},
      {"runs", runs},
      {"timing", {{"run_wall_time_s", r.run_wall_time_s}}}};
}

// The volume at the largest budget of the grid not above `units`.
double meanAt(const experiments::StudyCurve& c, double units) {
  double v = c.points.front().volume.mean;
  for (const auto& p : c.points) {
    if (p.budget > units) break;
    v = p.volume.mean;
  }
  return v;
}

void printResults(const experiments::StudyResults& r) {
  const auto& d = r.definition;
  // A middle column: the end of Figs. 5.5-5.7 (10 units) or half the grid if that is shorter.
  const double target = d.budgets.back() > 10.0 ? 10.0 : d.budgets.back() / 2;
  double mid = d.budgets.front();
  for (const double b : d.budgets) {
    if (b <= target) mid = b;
  }
  for (const auto& scene : d.scenes) {
    std::cout << scene << " (reference volume " << fixed(r.reference_volume.at(scene), 3)
              << " m³)\n";
    Table t({"algorithm", "n", "V(" + fixed(mid, 1) + ") [m³]",
             "V(" + fixed(d.budgets.back(), 1) + ") [m³]", "J 90 % [u]", "J 95 % [u]", "J 99 % [u]",
             "stop reasons"});
    for (const auto& c : r.curves) {
      if (c.scene != scene) continue;
      std::vector<std::string> row = {
          c.algorithm, std::to_string(c.points.back().volume.n), fixed(meanAt(c, mid), 3),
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
  experiments::writeStudyTables(r, dir.string());
  writeTextAtomically(dir / "results.json", resultsJson(r).dump(2) + "\n");
  printResults(r);
  std::cout << "wrote " << (dir / "results.json").string()
            << ", curves.csv, thresholds.csv, runs.csv and a CSV and SVG per figure\n";
}

}  // namespace

int runExplorationStudyCommand(const std::vector<std::string>& argv) {
  const Args args(argv,
                  {"out", "algorithms", "scenes", "seeds", "budgets", "energy-unit", "params",
                   "jobs", "shard", "scenes-dir"},
                  {"quiet", "help"});
  if (args.flag("help")) {
    std::cout << kExplorationStudyUsage;
    return 0;
  }
  TAUEX_CHECK(args.positionals().size() == 1, ErrorCode::kInvalidArgument, "experiment",
              "exploration takes no further arguments (see tauex experiment --help)");
  const auto out = args.option("out");
  TAUEX_CHECK(out.has_value(), ErrorCode::kInvalidArgument, "--out", "is required");

  // Algorithm 5, its variants, the baselines and COV (from the coverage module).
  const std::vector<AlgorithmInfo> available = coverage::explorationRunAlgorithms();
  experiments::ExplorationStudyDefinition d;
  if (auto a = args.option("algorithms")) {
    d.algorithms = splitNames(*a, "--algorithms");
  } else {
    for (const auto& info : available) {
      if (info.kind == "exploration") d.algorithms.push_back(info.name);
    }
  }
  d.scenes = splitNames(args.option("scenes", "E1,E2,E3"), "--scenes");
  d.seeds = experiments::parseSeedList(args.option("seeds", "1-50"), "--seeds");
  d.budgets = experiments::parseBudgetList(args.option("budgets", "0:30:0.5"), "--budgets");
  d.energy_unit = args.number("energy-unit").value_or(experiments::kDefaultEnergyUnit);
  TAUEX_CHECK(d.energy_unit > 0, ErrorCode::kInvalidArgument, "--energy-unit",
              "must be a positive number of N²·m²·s");
  if (auto p = args.option("params")) {
    d.params = experiments::parseParamOverrides(*p, "--params");
    std::sort(d.params.begin(), d.params.end());
  }
  const experiments::StudyShard shard =
      experiments::parseShard(args.option("shard", "0/1"), "--shard");
  int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (auto j = args.number("jobs")) {
    TAUEX_CHECK(*j >= 1 && *j <= 256 && *j == std::floor(*j), ErrorCode::kInvalidArgument, "--jobs",
                "must be an integer in [1, 256]");
    jobs = static_cast<int>(*j);
  }
  experiments::validateStudy(d, available);

  const io::Catalog catalog =
      io::Catalog::load(args.option("scenes-dir", io::Catalog::defaultDir()));
  experiments::StudyEnvironment env;
  env.algorithms = available;
  for (const auto& name : d.scenes) {
    const auto scene = catalog.scene(name).scene;
    env.scenes[name] = scene;
    env.robots[scene->robot] = catalog.robot(scene->robot);
  }
  env.runner = [](const exploration::ExplorationSetup& setup, EventSink& sink,
                  const CancelToken* cancel) {
    return coverage::makeExplorationRun(setup)->run(sink, cancel);
  };

  const fs::path dir(*out);
  claimDirectory(dir, d);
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
  const Args args(argv, {}, {"help", "quiet"});
  if (args.flag("help")) {
    std::cout << kExplorationStudyUsage;
    return 0;
  }
  const auto& pos = args.positionals();
  TAUEX_CHECK(pos.size() >= 3, ErrorCode::kInvalidArgument, "merge",
              "expected OUT and at least one shard directory: tauex experiment merge OUT DIR...");
  const fs::path out(pos[1]);
  std::vector<std::string> shards(pos.begin() + 2, pos.end());
  const experiments::ExplorationStudyDefinition d = readManifest(shards.front());
  for (const auto& s : shards) {
    TAUEX_CHECK(readManifest(s) == d, ErrorCode::kInvalidArgument, s,
                "holds a different study than " + shards.front() + " (compare their study.json)");
  }
  claimDirectory(out, d);
  const long present = experiments::mergeRunFiles(d, shards, out.string());
  std::cout << "merged " << shards.size() << " directories: " << present << " of "
            << experiments::studyRuns(d).size() << " runs in " << out.string() << "\n";
  writeOutputs(out, experiments::loadStudyResults(d, out.string()));
  return 0;
}

}  // namespace tauex::cli
