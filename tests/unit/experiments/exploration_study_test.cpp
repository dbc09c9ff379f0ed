#include "tauex/experiments/exploration_study.hpp"

#include <filesystem>
#include <fstream>
#include <numeric>
#include <random>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "tauex/exploration/algorithms.hpp"
#include "tauex/io/catalog.hpp"
#include "tauex/map/occupancy_map.hpp"
#include "tauex/robot/holding_torque.hpp"
#include "tauex/runs/run.hpp"
#include "tauex/sensor/range_sensor.hpp"
#include "testing/exploration_fixtures.hpp"
#include "testing/matchers.hpp"

namespace tauex::experiments {
namespace {

namespace fs = std::filesystem;

// A fresh directory below the system temp dir, removed with its contents at the end.
class ScratchDir {
 public:
  ScratchDir() {
    std::random_device rd;
    path_ = fs::temp_directory_path() /
            ("tauex-study-test-" + std::to_string(rd()) + std::to_string(rd()));
    fs::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  std::string sub(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

// The text of a run file without its wall-time line.
std::string withoutTiming(const std::string& text) {
  std::istringstream in(text);
  std::string line, out;
  while (std::getline(in, line)) {
    if (line.rfind("# wall_time_s,", 0) != 0) out += line + "\n";
  }
  return out;
}

// Every output table of a study (they exclude timing fields by contract).
std::map<std::string, std::string> tables(const StudyResults& r, const std::string& dir) {
  writeStudyTables(r, dir);
  std::map<std::string, std::string> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.is_regular_file()) files[e.path().filename().string()] = readFile(e.path().string());
  }
  return files;
}

// Two cheap algorithms, one tiny scene (a small room with a crate in front of the arm), two
// seeds, small trees and few iterations, budgets 0..3 units of 100 N²·m²·s.
class ExplorationStudyTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const io::Catalog catalog = io::Catalog::load(testing::scenesDir());
    geometry::Scene s = testing::tinyRoomScene(catalog);
    env_ = new StudyEnvironment();
    env_->algorithms = exploration::explorationAlgorithms();
    env_->scenes["tiny"] = std::make_shared<const geometry::Scene>(s);
    env_->robots["arm6"] = catalog.robot("arm6");
    env_->runner = [](const session::RunSetup& setup, EventSink& sink, const CancelToken* cancel) {
      return runs::execute(setup, sink, cancel).finished;
    };
    scratch_ = new ScratchDir();
    full_dir_ = scratch_->sub("full");
    const StudyRunSummary sum = runStudy(definition(), {}, *env_, full_dir_, 2);
    ASSERT_EQ(sum.runs, 4);
    ASSERT_EQ(sum.ran, 4);
    ASSERT_EQ(sum.skipped, 0);
  }
  static void TearDownTestSuite() {
    delete scratch_;
    delete env_;
  }

  static ExplorationStudyDefinition definition() {
    ExplorationStudyDefinition d;
    d.algorithms = {"exp_d_rrt_star", "exp_tau_rrt_star_v"};
    d.scenes = {"tiny"};
    d.seeds = {1, 2};
    d.budgets = {0, 0.5, 1, 1.5, 2, 2.5, 3};
    d.energy_unit = 100.0;
    d.params = {{"K", 100}, {"max_iterations", 6}, {"min_gain", 0.02}};
    d.explorable_samples = 40;
    return d;
  }

  static StudyEnvironment* env_;
  static ScratchDir* scratch_;
  static std::string full_dir_;
};

StudyEnvironment* ExplorationStudyTest::env_ = nullptr;
ScratchDir* ExplorationStudyTest::scratch_ = nullptr;
std::string ExplorationStudyTest::full_dir_;

TEST(StudyParsing, SeedsRangesAndLists) {
  EXPECT_EQ(parseSeedList("1-4", "--seeds"), (std::vector<std::uint64_t>{1, 2, 3, 4}));
  EXPECT_EQ(parseSeedList("7,3,10-11", "--seeds"), (std::vector<std::uint64_t>{7, 3, 10, 11}));
  EXPECT_EQ(parseSeedList("0", "--seeds"), (std::vector<std::uint64_t>{0}));
  TAUEX_EXPECT_ERROR(parseSeedList("4-1", "--seeds"), ErrorCode::kInvalidArgument, "--seeds");
  TAUEX_EXPECT_ERROR(parseSeedList("1,x", "--seeds"), ErrorCode::kInvalidArgument, "--seeds");
  TAUEX_EXPECT_ERROR(parseSeedList("-3", "--seeds"), ErrorCode::kInvalidArgument, "--seeds");
  TAUEX_EXPECT_ERROR(parseSeedList("1-3,2", "--seeds"), ErrorCode::kInvalidArgument, "--seeds");
  TAUEX_EXPECT_ERROR(parseSeedList("", "--seeds"), ErrorCode::kInvalidArgument, "--seeds");
  TAUEX_EXPECT_ERROR(parseSeedList("1,", "--seeds"), ErrorCode::kInvalidArgument, "--seeds");
}

TEST(StudyParsing, BudgetGridsAndLists) {
  const std::vector<double> grid = parseBudgetList("0:10:0.1", "--budgets");
  ASSERT_EQ(grid.size(), 101U);
  EXPECT_EQ(grid.front(), 0.0);
  EXPECT_EQ(grid.back(), 10.0);
  EXPECT_DOUBLE_EQ(grid[37], 3.7);
  EXPECT_EQ(parseBudgetList("0:30:1", "b").size(), 31U);
  EXPECT_EQ(parseBudgetList("0, 2.5,10", "b"), (std::vector<double>{0, 2.5, 10}));
  TAUEX_EXPECT_ERROR(parseBudgetList("0:10", "--budgets"), ErrorCode::kInvalidArgument,
                     "--budgets");
  TAUEX_EXPECT_ERROR(parseBudgetList("0:10:0", "--budgets"), ErrorCode::kInvalidArgument,
                     "--budgets");
  TAUEX_EXPECT_ERROR(parseBudgetList("5:1:1", "--budgets"), ErrorCode::kInvalidArgument,
                     "--budgets");
  TAUEX_EXPECT_ERROR(parseBudgetList("-1:1:1", "--budgets"), ErrorCode::kInvalidArgument,
                     "--budgets");
  TAUEX_EXPECT_ERROR(parseBudgetList("0:1e9:1e-3", "--budgets"), ErrorCode::kInvalidArgument,
                     "--budgets");
  TAUEX_EXPECT_ERROR(parseBudgetList("1,1", "--budgets"), ErrorCode::kInvalidArgument, "--budgets");
  TAUEX_EXPECT_ERROR(parseBudgetList("2,1", "--budgets"), ErrorCode::kInvalidArgument, "--budgets");
  TAUEX_EXPECT_ERROR(parseBudgetList("1,nan", "--budgets"), ErrorCode::kInvalidArgument,
                     "--budgets");
}

TEST(StudyParsing, ShardsAndParams) {
  const StudyShard s = parseShard("2/5", "--shard");
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 5);
  TAUEX_EXPECT_ERROR(parseShard("5/5", "--shard"), ErrorCode::kInvalidArgument, "--shard");
  TAUEX_EXPECT_ERROR(parseShard("1/0", "--shard"), ErrorCode::kInvalidArgument, "--shard");
  TAUEX_EXPECT_ERROR(parseShard("1", "--shard"), ErrorCode::kInvalidArgument, "--shard");
  TAUEX_EXPECT_ERROR(parseShard("-1/3", "--shard"), ErrorCode::kInvalidArgument, "--shard");
  const auto p = parseParamOverrides("K=300,max_iterations=5", "--params");
  ASSERT_EQ(p.size(), 2U);
  EXPECT_EQ(p[0], (std::pair<std::string, double>("K", 300)));
  EXPECT_EQ(p[1], (std::pair<std::string, double>("max_iterations", 5)));
  TAUEX_EXPECT_ERROR(parseParamOverrides("K", "--params"), ErrorCode::kInvalidArgument, "--params");
  TAUEX_EXPECT_ERROR(parseParamOverrides("K=x", "--params"), ErrorCode::kInvalidArgument,
                     "--params");
  TAUEX_EXPECT_ERROR(parseParamOverrides("K=1,K=2", "--params"), ErrorCode::kInvalidArgument,
                     "--params");
}

TEST(StudyParsing, ValidationNamesTheBadField) {
  const auto& all = exploration::explorationAlgorithms();
  ExplorationStudyDefinition d;
  d.algorithms = {"exp_tau_rrt_star"};
  d.scenes = {"E1"};
  d.seeds = {1};
  d.budgets = {0, 1};
  // A definition's unit is resolved (from the robot, or given) before it is valid.
  TAUEX_EXPECT_ERROR(validateStudy(d, all), ErrorCode::kInvalidArgument, "energy_unit");
  d.energy_unit = 207.5;
  EXPECT_NO_THROW(validateStudy(d, all));
  ExplorationStudyDefinition bad = d;
  bad.algorithms = {"no_such_algorithm"};
  TAUEX_EXPECT_ERROR(validateStudy(bad, all), ErrorCode::kUnknownAlgorithm, "");
  bad = d;
  bad.algorithms = {"exp_tau_rrt_star", "exp_tau_rrt_star"};
  TAUEX_EXPECT_ERROR(validateStudy(bad, all), ErrorCode::kInvalidArgument, "algorithms");
  bad = d;
  bad.params = {{"no_such_param", 1}};
  TAUEX_EXPECT_ERROR(validateStudy(bad, all), ErrorCode::kInvalidParameter, "no_such_param");
  bad = d;
  bad.params = {{"K", 1}};  // below the declared range
  TAUEX_EXPECT_ERROR(validateStudy(bad, all), ErrorCode::kInvalidParameter, "K");
  bad = d;
  bad.energy_unit = 0;
  TAUEX_EXPECT_ERROR(validateStudy(bad, all), ErrorCode::kInvalidArgument, "energy_unit");
  bad = d;
  bad.budgets = {1, 0.5};
  TAUEX_EXPECT_ERROR(validateStudy(bad, all), ErrorCode::kInvalidArgument, "budgets");
  bad = d;
  bad.scenes = {"../E1"};
  TAUEX_EXPECT_ERROR(validateStudy(bad, all), ErrorCode::kInvalidArgument, "scenes");
  bad = d;
  bad.seeds = {};
  TAUEX_EXPECT_ERROR(validateStudy(bad, all), ErrorCode::kInvalidArgument, "seeds");
}

TEST(StudyParsing, ShardsPartitionTheRunsInStudyOrder) {
  ExplorationStudyDefinition d;
  d.algorithms = {"a", "b", "c"};
  d.scenes = {"E1", "E2"};
  d.seeds = {1, 2, 3, 4, 5};
  const auto all = studyRuns(d);
  ASSERT_EQ(all.size(), 30U);
  EXPECT_EQ(all[0], (StudyRunKey{"a", "E1", 1}));
  EXPECT_EQ(all[1], (StudyRunKey{"b", "E1", 1}));
  EXPECT_EQ(all[3], (StudyRunKey{"a", "E2", 1}));
  EXPECT_EQ(all[6], (StudyRunKey{"a", "E1", 2}));
  EXPECT_EQ(all[29], (StudyRunKey{"c", "E2", 5}));
  for (const int n : {1, 4, 7, 30, 41}) {
    const std::vector<int> assigned = shardAssignment(d, n);
    ASSERT_EQ(assigned.size(), all.size());
    EXPECT_EQ(assigned, shardAssignment(d, n));  // a pure function of the definition and N
    std::vector<int> owner(all.size(), -1);
    for (int i = 0; i < n; ++i) {
      const auto mine = shardRuns(d, {i, n});
      for (std::size_t j = 1; j < mine.size(); ++j) {  // in study order
        const auto prev = std::find(all.begin(), all.end(), mine[j - 1]);
        EXPECT_LT(prev, std::find(all.begin(), all.end(), mine[j]));
      }
      for (const auto& k : mine) {
        const auto at =
            static_cast<std::size_t>(std::find(all.begin(), all.end(), k) - all.begin());
        EXPECT_EQ(owner[at], -1) << "run in two shards";
        owner[at] = i;
        EXPECT_EQ(assigned[at], i);
      }
    }
    for (int o : owner) EXPECT_GE(o, 0) << "run in no shard";
  }
  TAUEX_EXPECT_ERROR(shardAssignment(d, 0), ErrorCode::kInvalidArgument, "shard");
}

// The 1200-run chapter-5 study in 48 shards (the example of docs/cluster.md): by the cost
// estimate the slowest shard is within 1.5x of the mean (in fact within one run's cost), and
// every shard mixes algorithms, scenes and seeds instead of repeating one algorithm and scene —
// as long as the costliest run (COV's) is at most a fifth of a shard's mean load; with more
// shards some of them hold only COV runs, which cost more than the rest of their share.
TEST(StudyParsing, ShardsOfTheFullStudyAreBalancedAndMixed) {
  ExplorationStudyDefinition d;
  // The study's algorithms (Table 5.1), COV included although it lives in the coverage module.
  std::vector<AlgorithmInfo> available = exploration::explorationAlgorithms();
  available.push_back({"cov", "exploration", "COV", "", {}});
  d.algorithms = studyAlgorithms(available);
  ASSERT_EQ(d.algorithms.size(), 8U);
  d.scenes = {"E1", "E2", "E3"};
  d.seeds = parseSeedList("1-50", "seeds");
  const auto all = studyRuns(d);
  ASSERT_EQ(all.size(), 1200U);
  for (const int n : {3, 8, 24, 48, 100}) {
    const std::vector<int> owner = shardAssignment(d, n);
    std::vector<double> load(static_cast<std::size_t>(n), 0.0);
    std::vector<std::set<std::string>> algorithms(load.size()), scenes(load.size());
    std::vector<std::set<std::uint64_t>> seeds(load.size());
    std::int64_t max_cost = 0;
    for (std::size_t i = 0; i < all.size(); ++i) {
      const auto s = static_cast<std::size_t>(owner[i]);
      const std::int64_t cost = studyRunCost(all[i].algorithm, all[i].scene);
      EXPECT_GT(cost, 0);
      max_cost = std::max(max_cost, cost);
      load[s] += static_cast<double>(cost);
      algorithms[s].insert(all[i].algorithm);
      scenes[s].insert(all[i].scene);
      seeds[s].insert(all[i].seed);
    }
    const double mean = std::accumulate(load.begin(), load.end(), 0.0) / n;
    const double slowest = *std::max_element(load.begin(), load.end());
    const double fastest = *std::min_element(load.begin(), load.end());
    EXPECT_LE(slowest, 1.5 * mean) << n << " shards";
    EXPECT_LE(slowest - fastest, static_cast<double>(max_cost)) << n << " shards";
    if (static_cast<double>(max_cost) > mean / 5) continue;
    for (std::size_t s = 0; s < load.size(); ++s) {
      const std::size_t runs_here = 1200 / static_cast<std::size_t>(n);
      // Index mod 48 gave each shard one algorithm in one scene; now most of them in most.
      EXPECT_GE(algorithms[s].size(), std::min<std::size_t>(6, runs_here / 4)) << n << "/" << s;
      EXPECT_GE(scenes[s].size(), runs_here >= 24 ? 3U : 2U) << n << "/" << s;
      EXPECT_GE(seeds[s].size(), std::min<std::size_t>(40, runs_here / 2)) << n << "/" << s;
    }
  }
}

// A run's estimate depends on its scene where one was measured (COV covers E1's larger region
// far longer than E3's); another scene gets the algorithm's mean, another algorithm the mean of
// the measured ones.
TEST(StudyParsing, RunCostsArePerAlgorithmAndScene) {
  EXPECT_GT(studyRunCost("cov", "E1"), 10 * studyRunCost("cov", "E3"));
  EXPECT_GT(studyRunCost("cov", "E3"), studyRunCost("rf", "E3"));
  const std::int64_t mean =
      (studyRunCost("cov", "E1") + studyRunCost("cov", "E2") + studyRunCost("cov", "E3")) / 3;
  EXPECT_EQ(studyRunCost("cov", "a_scene_of_my_own"), mean);
  const std::int64_t unknown = studyRunCost("my_algorithm", "E1");
  EXPECT_GT(unknown, studyRunCost("rf", "E1"));
  EXPECT_LT(unknown, studyRunCost("cov", "E1"));
  EXPECT_EQ(studyRunCost("my_algorithm", "E2"), unknown);
}

TEST(StudyStatistics, MeanStdAndStudentInterval) {
  const SampleStats s = sampleStats({1, 2, 3, 4});
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(5.0 / 3.0));
  EXPECT_NEAR(s.ci95, 3.182446305284263 * std::sqrt(5.0 / 3.0) / 2.0, 1e-9);
  EXPECT_EQ(s.n, 4);
  const SampleStats one = sampleStats({7});
  EXPECT_EQ(one.mean, 7);
  EXPECT_EQ(one.std, 0);
  EXPECT_EQ(one.ci95, 0);
  // Student t quantiles (R: qt(0.975, df)).
  EXPECT_NEAR(studentT975(1), 12.7062, 1e-4);
  EXPECT_NEAR(studentT975(9), 2.262157, 1e-6);
  EXPECT_NEAR(studentT975(31), 2.039513, 1e-6);
  EXPECT_NEAR(studentT975(49), 2.009575, 1e-6);
  EXPECT_NEAR(studentT975(100), 1.983972, 1e-6);
  EXPECT_NEAR(studentT975(100000), 1.959985, 1e-5);
  TAUEX_EXPECT_ERROR(sampleStats({}), ErrorCode::kInvalidArgument, "values");
}

StudyRunTrace syntheticTrace(const std::string& algorithm, std::uint64_t seed,
                             std::vector<TracePoint> points, const std::string& stop,
                             double energy_max) {
  StudyRunTrace t;
  t.key = {algorithm, "S", seed};
  t.points = std::move(points);
  t.stop_reason = stop;
  t.energy_max = energy_max;
  t.energy = t.points.back().energy;
  t.explored = t.points.back().explored;
  return t;
}

TEST(StudyStatistics, ExploredAtIsTheLastSensingWithinTheBudget) {
  const StudyRunTrace t =
      syntheticTrace("a", 1, {{0, 0.1, 0, 0}, {10, 0.5, 1, 1}, {25, 0.9, 2, 2}, {40.01, 1.2, 3, 3}},
                     "energy_budget", 40);
  EXPECT_DOUBLE_EQ(exploredAt(t, 0), 0.1);
  EXPECT_DOUBLE_EQ(exploredAt(t, 9.99), 0.1);
  EXPECT_DOUBLE_EQ(exploredAt(t, 10), 0.5);
  EXPECT_DOUBLE_EQ(exploredAt(t, 39.9), 0.9);
  // The sensing where the run stopped at its budget (one control step past it) counts at it.
  EXPECT_DOUBLE_EQ(exploredAt(t, 40), 1.2);
  StudyRunTrace natural = t;
  natural.stop_reason = "no_informative_configuration";
  EXPECT_DOUBLE_EQ(exploredAt(natural, 40), 0.9);
  EXPECT_DOUBLE_EQ(exploredAt(natural, 1000), 1.2);
}

TEST(StudyStatistics, ThresholdsOnTheMeanCurveAgainstTheBestAlgorithm) {
  ExplorationStudyDefinition d;
  d.algorithms = {"a", "b"};
  d.scenes = {"S"};
  d.seeds = {1, 2};
  d.budgets = {0, 1, 2};
  d.energy_unit = 10;
  const std::vector<StudyRunTrace> traces = {
      syntheticTrace("a", 1, {{0, 0, 0, 0}, {5, 1.0, 1, 1}, {12, 2.0, 2, 2}}, "max_iterations", 20),
      syntheticTrace("a", 2, {{0, 0, 0, 0}, {8, 1.0, 1, 1}, {15, 1.8, 2, 2}}, "max_iterations", 20),
      syntheticTrace("b", 1, {{0, 0, 0, 0}, {3, 0.5, 1, 1}, {20.5, 1.0, 2, 2}}, "energy_budget",
                     20),
      syntheticTrace("b", 2, {{0, 0, 0, 0}, {19, 1.2, 1, 1}}, "no_informative_configuration", 20),
  };
  const StudyResults r = aggregateStudy(d, traces);
  ASSERT_EQ(r.curves.size(), 2U);
  // a at 10: (1.0 + 1.0)/2; at 20: (2.0 + 1.8)/2.  b at 20: (1.0 + 1.2)/2.
  EXPECT_DOUBLE_EQ(r.curves[0].points[1].volume.mean, 1.0);
  EXPECT_DOUBLE_EQ(r.curves[0].points[2].volume.mean, 1.9);
  EXPECT_DOUBLE_EQ(r.curves[1].points[2].volume.mean, 1.1);
  EXPECT_EQ(r.curves[1].stop_reasons.at("energy_budget"), 1);
  EXPECT_DOUBLE_EQ(r.reference_volume.at("S"), 1.9);
  ASSERT_EQ(r.thresholds.size(), 6U);
  // a's mean curve: 0 → 0.5 at 5 → 1.0 at 8 → 1.5 at 12 → 1.9 at 15. 0.9 × 1.9 = 1.71.
  EXPECT_TRUE(r.thresholds[0].reached);
  EXPECT_DOUBLE_EQ(r.thresholds[0].energy, 15);
  EXPECT_DOUBLE_EQ(r.thresholds[0].budget, 1.5);
  EXPECT_TRUE(r.thresholds[2].reached);   // 99 %: reached where the reference is
  EXPECT_FALSE(r.thresholds[3].reached);  // b never reaches 90 % of 1.9
  TAUEX_EXPECT_ERROR(aggregateStudy(d, {traces[0], traces[1], traces[2]}),
                     ErrorCode::kInvalidArgument, "runs");
  const auto figures = studyFigures(d);
  ASSERT_EQ(figures.size(), 1U);  // no Algorithm 5 variant: only the comparison figure
  EXPECT_EQ(figures[0].name, "baselines_S");
}

TEST_F(ExplorationStudyTest, RunFilesRoundTripExactly) {
  for (const auto& key : studyRuns(definition())) {
    const std::string path = runFilePath(full_dir_, key);
    const StudyRunTrace t = readRunTrace(path);
    EXPECT_EQ(t.key, key);
    ASSERT_FALSE(t.points.empty());
    const std::string copy = full_dir_ + "/copy.csv";
    writeRunTrace(copy, t);
    EXPECT_EQ(readFile(copy), readFile(path));
    for (const auto& entry : fs::directory_iterator(full_dir_)) {
      EXPECT_EQ(entry.path().filename().string().find("copy.csv.tmp"), std::string::npos);
    }
  }
  TAUEX_EXPECT_ERROR(readRunTrace(full_dir_ + "/none.csv"), ErrorCode::kIoError, "none.csv");
  // A run file written before scans and torque admissibility were recorded reads without them.
  StudyRunTrace old = readRunTrace(runFilePath(full_dir_, studyRuns(definition()).front()));
  old.scans.reset();
  old.max_torque_ratio.reset();
  writeRunTrace(full_dir_ + "/old.csv", old);
  EXPECT_EQ(readFile(full_dir_ + "/old.csv").find("# scans,"), std::string::npos);
  const StudyRunTrace back = readRunTrace(full_dir_ + "/old.csv");
  EXPECT_FALSE(back.scans.has_value());
  EXPECT_FALSE(back.max_torque_ratio.has_value());
  std::ofstream(full_dir_ + "/bad.csv") << "# algorithm,a\nnot a header\n";
  TAUEX_EXPECT_ERROR(readRunTrace(full_dir_ + "/bad.csv"), ErrorCode::kParseError, "bad.csv");
}

// Every run records its scans and torque admissibility, and the runs table lists them.
TEST_F(ExplorationStudyTest, RunsRecordScansAndTorqueAdmissibility) {
  const StudyResults r = loadStudyResults(definition(), full_dir_);
  for (const auto& t : r.runs) {
    ASSERT_TRUE(t.scans.has_value() && t.max_torque_ratio.has_value());
    // One scan where the arm starts and at least one per sensing of the trace after it.
    EXPECT_EQ(*t.scans, static_cast<int>(t.points.size()));
    EXPECT_GT(*t.max_torque_ratio, 0.0);  // the arm holds itself against gravity
  }
  const std::string dir = scratch_->sub("tables_torque");
  const std::string runs_csv = tables(r, dir).at("runs.csv");
  std::istringstream in(runs_csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line,
            "algorithm,scene,seed,stop_reason,steps,energy,time_s,explored,scans,max_torque_ratio,"
            "torque_exceeded,cover_size,rrt_star_failures");
  for (const auto& t : r.runs) {
    ASSERT_TRUE(std::getline(in, line));
    std::vector<std::string> f;
    std::istringstream cells(line);
    for (std::string c; std::getline(cells, c, ',');) f.push_back(c);
    // No cover figures for Algorithm 5 (getline drops the last empty field).
    ASSERT_EQ(f.size(), 12U) << line;
    EXPECT_EQ(line.substr(line.size() - 2), ",,");
    EXPECT_EQ(f[8], std::to_string(*t.scans));
    EXPECT_NEAR(std::stod(f[9]), *t.max_torque_ratio, 1e-9);  // 10 significant digits
    EXPECT_EQ(f[10], *t.max_torque_ratio > 1.0 ? "1" : "0");
  }
}

TEST_F(ExplorationStudyTest, CurvesAreMonotoneAndEndAtTheRunsVolumes) {
  const StudyResults r = loadStudyResults(definition(), full_dir_);
  ASSERT_EQ(r.curves.size(), 2U);
  for (const auto& c : r.curves) {
    ASSERT_EQ(c.points.size(), definition().budgets.size());
    EXPECT_EQ(c.points.front().volume.n, 2);
    EXPECT_GT(c.points.back().volume.mean, c.points.front().volume.mean);
    for (std::size_t i = 1; i < c.points.size(); ++i) {
      EXPECT_GE(c.points[i].volume.mean, c.points[i - 1].volume.mean);
      EXPECT_DOUBLE_EQ(c.points[i].energy, c.points[i].budget * 100.0);
    }
  }
  for (const auto& t : r.runs) {
    EXPECT_EQ(t.energy_max, 300.0);
    // The trace is the run's sensings: non-decreasing energy and volume, ending at the summary.
    for (std::size_t i = 1; i < t.points.size(); ++i) {
      EXPECT_GE(t.points[i].energy, t.points[i - 1].energy);
      EXPECT_GE(t.points[i].explored, t.points[i - 1].explored);
    }
    EXPECT_DOUBLE_EQ(t.points.back().explored, t.explored);
    EXPECT_DOUBLE_EQ(t.points.front().energy, 0.0);
    EXPECT_DOUBLE_EQ(exploredAt(t, 0.0), t.points.front().explored);
    if (t.stop_reason == "energy_budget") {
      EXPECT_GE(t.energy, 300.0);
      EXPECT_LT(t.energy, 300.1);
      EXPECT_DOUBLE_EQ(exploredAt(t, 300.0), t.explored);
    }
    double last = 0;
    for (double e = 0; e <= 300.0; e += 1.0) {
      EXPECT_GE(exploredAt(t, e), last);
      last = exploredAt(t, e);
    }
  }
  // The grid covers runs that stopped at the budget and runs that stopped by themselves.
  int at_budget = 0;
  for (const auto& c : r.curves) {
    at_budget += c.stop_reasons.count("energy_budget") ? c.stop_reasons.at("energy_budget") : 0;
  }
  EXPECT_GE(at_budget, 1);
  EXPECT_LT(at_budget, 4);
  const auto figures = studyFigures(definition());
  ASSERT_EQ(figures.size(), 1U);
  EXPECT_EQ(figures[0].name, "variants_tiny");
  EXPECT_EQ(figures[0].algorithms,
            (std::vector<std::string>{"exp_d_rrt_star", "exp_tau_rrt_star_v"}));
  const auto files = tables(r, full_dir_ + "/out");
  EXPECT_EQ(files.count("variants_tiny.svg"), 1U);
  EXPECT_NE(files.at("variants_tiny.svg").find("exp_tau_rrt_star_v"), std::string::npos);
  EXPECT_EQ(files.count("curves.csv"), 1U);
  EXPECT_EQ(files.count("thresholds.csv"), 1U);
}

TEST_F(ExplorationStudyTest, TwoShardsMergedEqualTheUnshardedStudy) {
  const std::string a = scratch_->sub("shard0"), b = scratch_->sub("shard1"),
                    merged = scratch_->sub("merged");
  EXPECT_EQ(runStudy(definition(), {0, 2}, *env_, a, 1).ran, 2);
  EXPECT_EQ(runStudy(definition(), {1, 2}, *env_, b, 1).ran, 2);
  EXPECT_EQ(missingRuns(definition(), a).size(), 2U);
  TAUEX_EXPECT_ERROR(loadStudyResults(definition(), a), ErrorCode::kInvalidArgument, "shard0");
  EXPECT_EQ(mergeRunFiles(definition(), {a, b}, merged), 4);
  EXPECT_EQ(readFile(explorableFilePath(merged, "tiny")),
            readFile(explorableFilePath(full_dir_, "tiny")));
  for (const auto& key : studyRuns(definition())) {
    EXPECT_EQ(withoutTiming(readFile(runFilePath(merged, key))),
              withoutTiming(readFile(runFilePath(full_dir_, key))))
        << key.algorithm << " seed " << key.seed;
  }
  const StudyResults full = loadStudyResults(definition(), full_dir_);
  const StudyResults joined = loadStudyResults(definition(), merged);
  EXPECT_EQ(tables(full, scratch_->sub("full_tables")), tables(joined, scratch_->sub("m_tables")));
  // Merging a shard of another study is refused.
  ExplorationStudyDefinition other = definition();
  other.params[0].second = 120;
  const std::string c = scratch_->sub("other");
  runStudy(other, {0, 4}, *env_, c, 1);
  TAUEX_EXPECT_ERROR(mergeRunFiles(definition(), {c}, merged), ErrorCode::kInvalidArgument,
                     "other");
}

TEST_F(ExplorationStudyTest, TheExplorableVolumeIsTheReferenceOfTheThresholds) {
  const StudyExplorable ex = readExplorable(explorableFilePath(full_dir_, "tiny"));
  EXPECT_EQ(ex.scene, "tiny");
  EXPECT_EQ(ex.robot, "arm6");
  EXPECT_EQ(ex.samples, 40);
  EXPECT_EQ(ex.volume.scans, 40);
  EXPECT_DOUBLE_EQ(ex.resolution, 0.04);
  // The same as computing it directly, at the study's resolution.
  const ExplorableVolume direct =
      explorableVolume(env_->scenes.at("tiny"), env_->robots.at("arm6"), 0.04, 40);
  EXPECT_EQ(ex.volume.explored_m3, direct.explored_m3);
  EXPECT_EQ(ex.volume.draws, direct.draws);
  const StudyResults r = loadStudyResults(definition(), full_dir_);
  EXPECT_EQ(r.reference_basis.at("tiny"), "explorable");
  EXPECT_EQ(r.reference_volume.at("tiny"), ex.volume.explored_m3);
  for (const auto& t : r.thresholds) {
    if (!t.reached) continue;
    // The mean curve at the threshold's energy reaches the fraction of the explorable volume.
    std::vector<double> v;
    for (const auto& run : r.runs) {
      if (run.key.algorithm == t.algorithm) v.push_back(exploredAt(run, t.energy));
    }
    EXPECT_GE(std::accumulate(v.begin(), v.end(), 0.0) / v.size(),
              t.fraction * ex.volume.explored_m3 - 1e-12);
  }
  // Aggregated without the directory, the reference falls back to the largest mean, and says so.
  const StudyResults bare = aggregateStudy(definition(), r.runs);
  EXPECT_EQ(bare.reference_basis.at("tiny"), "largest_mean");
  // Another study's explorable file in the directory is refused, as its run files are.
  const std::string dir = scratch_->sub("explorable_mismatch");
  StudyExplorable wrong = ex;
  wrong.samples = 41;
  writeExplorable(explorableFilePath(dir, "tiny"), wrong);
  TAUEX_EXPECT_ERROR(runStudy(definition(), {}, *env_, dir, 1), ErrorCode::kInvalidArgument,
                     "explorable");
  EXPECT_EQ(readExplorable(explorableFilePath(dir, "tiny")).samples, 41);
}

TEST_F(ExplorationStudyTest, ExplorableVolumeGrowsWithSamplesAndIsDeterministic) {
  const auto& scene = env_->scenes.at("tiny");
  const auto& arm = env_->robots.at("arm6");
  const ExplorableVolume few = explorableVolume(scene, arm, 0.08, 10, 3);
  const ExplorableVolume more = explorableVolume(scene, arm, 0.08, 30, 3);
  const ExplorableVolume again = explorableVolume(scene, arm, 0.08, 30, 3);
  EXPECT_EQ(more.explored_m3, again.explored_m3);
  EXPECT_GT(few.explored_m3, 0.0);
  EXPECT_GE(more.explored_m3, few.explored_m3);  // the draws of 10 are a prefix of those of 30
  EXPECT_EQ(more.scans, 30);
  EXPECT_GE(more.draws, 29);
  map::OccupancyMap empty(sensor::mapConfigFor(*scene, 0.08));
  EXPECT_LE(more.explored_m3, empty.initialUnknownVolume() + 1e-9);
  TAUEX_EXPECT_ERROR(explorableVolume(scene, arm, 0.08, 0), ErrorCode::kInvalidArgument, "samples");
}

TEST(StudyProtocol, EveryAlgorithmSensesAlikeAndStopsBelowOneWholeCell) {
  const std::vector<AlgorithmInfo> all = exploration::explorationAlgorithms();
  ExplorationStudyDefinition d;
  for (const auto& a : all) d.algorithms.push_back(a.name);
  d.scenes = {"S"};
  d.seeds = {1};
  d.budgets = {0, 1};
  d.energy_unit = 1;
  d.params = {{"resolution", 0.05}};
  for (const auto& a : d.algorithms) {
    const RunRequest r = studyRequest(d, all, {a, "S", 1}, "arm6");
    if (r.params.has("sense_step")) {
      EXPECT_EQ(r.params.getDouble("sense_step"), kStudySenseStep) << a;
    }
    if (r.params.has("min_gain")) {
      EXPECT_DOUBLE_EQ(r.params.getDouble("min_gain"), 0.5 * 0.05 * 0.05 * 0.05) << a;
    }
  }
  // What the definition sets wins: sensing at vertices only, a threshold of the user's.
  d.params = {{"min_gain", 0.02}, {"sense_step", 0.0}};
  for (const auto& a : d.algorithms) {
    const RunRequest r = studyRequest(d, all, {a, "S", 1}, "arm6");
    if (r.params.has("sense_step")) {
      EXPECT_EQ(r.params.getDouble("sense_step"), 0.0) << a;
    }
    if (r.params.has("min_gain")) {
      EXPECT_EQ(r.params.getDouble("min_gain"), 0.02) << a;
    }
  }
}

TEST(StudyProtocol, TheEnergyUnitIsTheRobotsHoldingEnergy) {
  const io::Catalog catalog = io::Catalog::load(testing::scenesDir());
  const auto arm6 = catalog.robot("arm6");
  EXPECT_EQ(studyEnergyUnit({arm6, arm6}, "--energy-unit"), robot::holdingEnergyUnit(*arm6));
  EXPECT_GT(studyEnergyUnit({arm6}, "--energy-unit"), 0.0);
  TAUEX_EXPECT_ERROR(studyEnergyUnit({arm6, catalog.robot("ur5e")}, "--energy-unit"),
                     ErrorCode::kInvalidArgument, "--energy-unit");
  TAUEX_EXPECT_ERROR(studyEnergyUnit({}, "--energy-unit"), ErrorCode::kInvalidArgument,
                     "--energy-unit");
}

TEST_F(ExplorationStudyTest, ResumingAfterAnInterruptionGivesTheSameResults) {
  const std::string dir = scratch_->sub("resumed");
  fs::create_directories(dir);
  fs::copy(full_dir_ + "/runs", dir + "/runs", fs::copy_options::recursive);
  // Interrupted: one run never finished, another left only its temporary file.
  const auto keys = studyRuns(definition());
  fs::remove(runFilePath(dir, keys[1]));
  fs::rename(runFilePath(dir, keys[2]), runFilePath(dir, keys[2]) + ".tmp");
  long reported = 0;
  const StudyRunSummary s =
      runStudy(definition(), {}, *env_, dir, 2, [&](long done, long total, const StudyRunKey&) {
        EXPECT_EQ(total, 4);
        reported = done;
      });
  EXPECT_EQ(s.skipped, 2);
  EXPECT_EQ(s.ran, 2);
  EXPECT_EQ(reported, 4);
  for (const auto& key : keys) {
    EXPECT_EQ(withoutTiming(readFile(runFilePath(dir, key))),
              withoutTiming(readFile(runFilePath(full_dir_, key))));
  }
  EXPECT_EQ(tables(loadStudyResults(definition(), dir), scratch_->sub("r_tables")),
            tables(loadStudyResults(definition(), full_dir_), scratch_->sub("f_tables")));
  // Nothing left to do: a second resume runs nothing.
  EXPECT_EQ(runStudy(definition(), {}, *env_, dir, 2).ran, 0);
  // A run file of a different study in the directory is an error naming it.
  ExplorationStudyDefinition other = definition();
  other.budgets.push_back(4);
  TAUEX_EXPECT_ERROR(runStudy(other, {}, *env_, dir, 1), ErrorCode::kInvalidArgument, "runs");
}

// COV in a study runs its whole path past the largest budget; the volume at each budget is read
// off that one trace like everyone else's, and its cover figures reach the run file and the runs
// table.
TEST_F(ExplorationStudyTest, CovRunsItsWholePathAndReportsItsCover) {
  StudyEnvironment env = *env_;
  env.algorithms = runs::explorationRunAlgorithms();
  env.runner = [](const session::RunSetup& setup, EventSink& sink, const CancelToken* cancel) {
    return runs::makeExplorationRun(setup)->run(sink, cancel);
  };
  ExplorationStudyDefinition d;
  d.algorithms = {"cov", "exp_d_rrt_star"};
  d.scenes = {"tiny"};
  d.seeds = {3};
  d.budgets = {0, 0.1, 0.2};
  d.energy_unit = 100.0;
  d.params = {{"K", 60},
              {"K_prime", 30},
              {"explorable_samples", 30},
              {"coverage_target", 0.8},
              {"max_iterations", 2}};
  const std::string dir = scratch_->sub("cov");
  ASSERT_EQ(runStudy(d, {}, env, dir, 1).ran, 2);
  const StudyRunTrace t = readRunTrace(runFilePath(dir, {"cov", "tiny", 3}));
  EXPECT_EQ(t.stop_reason, "completed");
  EXPECT_GT(t.energy, t.energy_max);  // past the 20 N²·m²·s of the largest budget
  EXPECT_EQ(t.energy, t.points.back().energy);
  ASSERT_GE(t.metrics.count("cover_size"), 1u);
  const double n = t.metrics.at("cover_size");
  EXPECT_GE(n, 2.0);
  EXPECT_EQ(t.metrics.at("pairs"), n * (n - 1));
  EXPECT_LE(t.metrics.at("rrt_star_failures"), n * (n - 1));
  // At the largest budget: the last sensing at or below it (no sensing where a budget stopped).
  double expected = 0.0;
  for (const auto& p : t.points) {
    if (p.energy <= t.energy_max) expected = p.explored;
  }
  EXPECT_EQ(exploredAt(t, t.energy_max), expected);
  EXPECT_LT(exploredAt(t, t.energy_max), t.explored);
  // Algorithm 5's run has no cover figures.
  EXPECT_TRUE(readRunTrace(runFilePath(dir, {"exp_d_rrt_star", "tiny", 3})).metrics.empty());

  const StudyResults r = loadStudyResults(d, dir);
  writeStudyTables(r, dir);
  std::istringstream runs(readFile(dir + "/runs.csv"));
  std::string header, row;
  std::getline(runs, header);
  EXPECT_EQ(header,
            "algorithm,scene,seed,stop_reason,steps,energy,time_s,explored,scans,max_torque_ratio,"
            "torque_exceeded,cover_size,rrt_star_failures");
  std::map<std::string, std::string> rows;
  while (std::getline(runs, row)) rows[row.substr(0, row.find(','))] = row;
  const auto tail = [](const std::string& line, int fields) {
    std::string::size_type at = line.size();
    for (int i = 0; i < fields; ++i) at = line.rfind(',', at - 1);
    return line.substr(at + 1);
  };
  char expected_tail[64];
  std::snprintf(expected_tail, sizeof(expected_tail), "%.10g,%.10g", n,
                t.metrics.at("rrt_star_failures"));
  EXPECT_EQ(tail(rows.at("cov"), 2), expected_tail);
  EXPECT_EQ(tail(rows.at("exp_d_rrt_star"), 2), ",");
}

TEST_F(ExplorationStudyTest, UnknownSceneIsAClearError) {
  ExplorationStudyDefinition d = definition();
  d.scenes = {"nowhere"};
  TAUEX_EXPECT_ERROR(runStudy(d, {}, *env_, scratch_->sub("x"), 1), ErrorCode::kUnknownScene,
                     "scenes");
}

}  // namespace
}  // namespace tauex::experiments
