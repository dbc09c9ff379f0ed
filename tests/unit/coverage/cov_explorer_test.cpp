#include "tauex/coverage/cov_explorer.hpp"

#include <gtest/gtest.h>

#include "tauex/coverage/algorithms.hpp"
#include "tauex/coverage/goal_region.hpp"
#include "tauex/exploration/algorithms.hpp"
#include "tauex/io/catalog.hpp"
#include "tauex/io/event_json.hpp"
#include "tauex/runs/run.hpp"
#include "testing/exploration_fixtures.hpp"
#include "testing/matchers.hpp"

namespace tauex::coverage {
namespace {

using Recorder = testing::RecordingSink;

class CovExplorerTest : public ::testing::Test {
 protected:
  io::Catalog catalog_ = io::Catalog::load(testing::scenesDir());

  // A small room in front of the arm (1.5 × 1.0 × 0.8 m) with a crate in it.
  std::shared_ptr<const geometry::Scene> tinyScene() const {
    return std::make_shared<const geometry::Scene>(testing::tinyRoomScene(catalog_));
  }

  session::RunSetup setup(std::uint64_t seed = 5) const {
    session::RunSetup st;
    st.robot = catalog_.robot("arm6");
    st.scene = tinyScene();
    st.request.scene = st.scene->id;
    st.request.algorithm = "cov";
    st.request.params = ParamSet(covAlgorithm().params);
    st.request.params.setNumber("K", 120);
    st.request.params.setNumber("K_prime", 50);
    st.request.params.setNumber("explorable_samples", 40);
    st.request.params.setNumber("coverage_target", 0.8);
    st.request.seed = seed;
    st.threads = 1;
    return st;
  }
};

TEST_F(CovExplorerTest, ExecutesTheWholeCoveragePathAndExplores) {
  CovExplorer cov(setup());
  Recorder rec;
  const Finished fin = cov.run(rec);
  ASSERT_EQ(fin.reason, StopReason::kCompleted) << fin.message;
  EXPECT_EQ(fin.steps, 1);
  ASSERT_GE(rec.events.size(), 5u);
  // The start is sensed first, then the plan, then the motion; Finished comes last.
  const auto* first = std::get_if<ScanApplied>(&rec.events[0]);
  ASSERT_NE(first, nullptr);
  EXPECT_EQ(first->step, 0);
  const auto* plan = std::get_if<PlanChosen>(&rec.events[1]);
  ASSERT_NE(plan, nullptr);
  EXPECT_EQ(plan->step, 1);
  EXPECT_EQ(plan->path, cov.coverage().path);
  EXPECT_GT(plan->predicted_gain, 0.0);
  EXPECT_EQ(plan->tree_size, static_cast<int>(cov.coverage().tree_size));
  EXPECT_TRUE(std::holds_alternative<Finished>(rec.events.back()));
  // coverage_target 0.8 of the explorable cells the tree sees.
  const CoverageResult& r = cov.coverage();
  EXPECT_GE(static_cast<double>(r.covered_cells),
            0.8 * static_cast<double>(r.tree_covered_cells) - 1e-9);
  EXPECT_LE(r.tree_covered_cells, r.coverable_cells);

  // Volumes add up; explored volume, energy and time never decrease.
  const double explored = testing::expectMonotoneScans(rec, cov.map().workspaceVolume());
  const auto scans = rec.all<ScanApplied>();
  // One sensing at the start and one per path vertex after the first.
  EXPECT_EQ(scans.size(), plan->path.size());
  EXPECT_DOUBLE_EQ(scans.back().predicted_gain, plan->predicted_gain);
  EXPECT_GT(explored, first->volumes.explored);
  EXPECT_GT(explored, 0.3);
  EXPECT_DOUBLE_EQ(fin.volumes.explored, explored);
  EXPECT_GT(fin.energy, 0.0);
  EXPECT_DOUBLE_EQ(fin.energy, rec.all<EnergySpent>().back().energy);
  EXPECT_EQ(rec.all<RobotMoved>().size(), scans.size() - 1);
}

TEST_F(CovExplorerTest, EnergyBudgetStopsMidPathWithinOneControlStep) {
  session::RunSetup st = setup();
  st.request.params.setNumber("whole_path", 0);
  st.request.budget.energy_max = 20.0;
  CovExplorer cov(st);
  Recorder rec;
  const Finished fin = cov.run(rec);
  EXPECT_EQ(fin.reason, StopReason::kEnergyBudget);
  EXPECT_GE(fin.energy, 20.0);
  EXPECT_LT(fin.energy - 20.0, 0.1);  // one 1 ms control step of arm6 costs far less
  // The interrupted motion is sensed where it stopped.
  const auto scans = rec.all<ScanApplied>();
  ASSERT_GE(scans.size(), 2u);
  EXPECT_DOUBLE_EQ(scans.back().energy, fin.energy);
  EXPECT_LT(scans.size(), rec.all<PlanChosen>().front().path.size());
}

TEST_F(CovExplorerTest, TimeBudgetStopsTheRun) {
  session::RunSetup st = setup();
  st.request.params.setNumber("whole_path", 0);
  st.request.budget.time_max = 1.5;
  CovExplorer cov(st);
  Recorder rec;
  const Finished fin = cov.run(rec);
  EXPECT_EQ(fin.reason, StopReason::kTimeBudget);
  EXPECT_GE(fin.t, 1.5);
  EXPECT_LT(fin.t, 1.5 + 0.0011);
}

// The dissertation's COV (whole_path, the default): the budgets do not stop the path, which runs
// to its end exactly as without them.
TEST_F(CovExplorerTest, WholePathRunsPastTheBudgets) {
  CovExplorer free_run(setup());
  Recorder free_rec;
  const Finished unbounded = free_run.run(free_rec);
  ASSERT_EQ(unbounded.reason, StopReason::kCompleted) << unbounded.message;
  session::RunSetup st = setup();
  st.request.budget.energy_max = 20.0;
  st.request.budget.time_max = 1.5;
  CovExplorer cov(st);
  Recorder rec;
  const Finished fin = cov.run(rec);
  EXPECT_EQ(fin.reason, StopReason::kCompleted);
  EXPECT_GT(fin.energy, 20.0);
  EXPECT_GT(fin.t, 1.5);
  EXPECT_EQ(fin.energy, unbounded.energy);
  EXPECT_EQ(fin.volumes.explored, unbounded.volumes.explored);
  EXPECT_EQ(rec.all<ScanApplied>().size(), free_rec.all<ScanApplied>().size());
}

// The summary's cover figures are those of Algorithm 2's result and of the executed plan.
TEST_F(CovExplorerTest, FinishedCarriesTheCoverAndItsFallbacks) {
  CovExplorer cov(setup());
  Recorder rec;
  const Finished fin = cov.run(rec);
  ASSERT_EQ(fin.reason, StopReason::kCompleted) << fin.message;
  const CoverageResult& r = cov.coverage();
  const double n = static_cast<double>(r.set_size);
  ASSERT_GE(n, 2.0);
  EXPECT_EQ(fin.metrics.at("cover_size"), n);
  EXPECT_EQ(r.chosen_nodes.size(), r.set_size);
  EXPECT_EQ(fin.metrics.at("pairs"), n * (n - 1));
  EXPECT_EQ(fin.metrics.at("rrt_star_failures"), static_cast<double>(r.rrt_star_failures));
  EXPECT_LE(fin.metrics.at("rrt_star_failures"), n * (n - 1));
  EXPECT_EQ(fin.metrics.at("fallback_legs"), static_cast<double>(r.fallback_paths));
  EXPECT_LE(fin.metrics.at("fallback_legs"), n - 1);
  EXPECT_EQ(fin.metrics.at("tree_size"), rec.all<PlanChosen>().front().tree_size);
  // The Finished event on the stream is the one returned.
  const auto& last = std::get<Finished>(rec.events.back());
  EXPECT_EQ(last.metrics, fin.metrics);
}

// With K' = 1 and goal_radius 0 no RRT* reaches another configuration of the cover: every one
// of the |A|(|A| − 1) pairs falls back to the RRT path, and so does every leg of the tour.
TEST_F(CovExplorerTest, EveryPairFallsBackWhenRrtStarCannotReach) {
  session::RunSetup st = setup();
  st.request.params.setNumber("K_prime", 1);
  st.request.params.setNumber("goal_radius", 0.0);
  CovExplorer cov(st);
  Recorder rec;
  const Finished fin = cov.run(rec);
  ASSERT_EQ(fin.reason, StopReason::kCompleted) << fin.message;
  const double n = fin.metrics.at("cover_size");
  ASSERT_GE(n, 2.0);
  EXPECT_EQ(fin.metrics.at("rrt_star_failures"), n * (n - 1));
  EXPECT_EQ(fin.metrics.at("fallback_legs"), n - 1);
}

TEST_F(CovExplorerTest, SameSeedSameRunThroughTheFactory) {
  CovExplorer a(setup(9));
  Recorder ra;
  const Finished fa = a.run(ra);
  const auto run = runs::makeExplorationRun(setup(9));
  Recorder rb;
  const Finished fb = run->run(rb);
  ASSERT_EQ(fa.reason, StopReason::kCompleted) << fa.message;
  EXPECT_EQ(fb.reason, fa.reason);
  EXPECT_EQ(fb.energy, fa.energy);
  EXPECT_EQ(fb.t, fa.t);
  EXPECT_EQ(fb.volumes.explored, fa.volumes.explored);
  EXPECT_EQ(run->map().volumes().explored, a.map().volumes().explored);
  ASSERT_EQ(ra.events.size(), rb.events.size());
  EXPECT_EQ(rb.all<PlanChosen>().front().path, ra.all<PlanChosen>().front().path);
  EXPECT_EQ(fb.metrics, fa.metrics);
}

TEST_F(CovExplorerTest, MarkedCellsRunIsEventForEventTheSortedSamplesRun) {
  // SensorCoverage::setMarkedCells off and on: the same events, on E1.
  std::vector<std::string> dumped[2];
  for (const bool marked : {false, true}) {
    session::RunSetup st = setup(3);
    st.scene = catalog_.scene("E1").scene;
    st.request.scene = "E1";
    st.request.params.setNumber("K", 60);
    st.request.params.setNumber("K_prime", 25);
    st.request.params.setNumber("explorable_samples", 20);
    SensorCoverage::setMarkedCells(marked);
    Recorder rec;
    CovExplorer(st).run(rec);
    for (const auto& e : rec.events) dumped[marked].push_back(io::eventToJson(e).dump());
  }
  SensorCoverage::setMarkedCells(true);
  ASSERT_EQ(dumped[1].size(), dumped[0].size());
  ASSERT_GT(dumped[0].size(), 3u);
  for (std::size_t i = 0; i < dumped[0].size(); ++i) EXPECT_EQ(dumped[1][i], dumped[0][i]) << i;
}

TEST_F(CovExplorerTest, CanceledBeforePlanning) {
  CovExplorer cov(setup());
  CancelToken cancel;
  cancel.cancel();
  Recorder rec;
  EXPECT_EQ(cov.run(rec, &cancel).reason, StopReason::kCanceled);
  EXPECT_TRUE(rec.all<PlanChosen>().empty());
}

TEST_F(CovExplorerTest, ASmallTreeCoversAllItSeesOfTheExplorableRegion) {
  // Four RRT nodes see far less than 40 sampled configurations: Algorithm 2 alone would fail
  // (coverage_target 1 of the explorable cells); COV covers what its tree sees.
  session::RunSetup st = setup();
  st.request.params.setNumber("K", 3);
  st.request.params.setNumber("coverage_target", 1.0);
  CovExplorer cov(st);
  Recorder rec;
  const Finished fin = cov.run(rec);
  ASSERT_EQ(fin.reason, StopReason::kCompleted) << fin.message;
  const CoverageResult& r = cov.coverage();
  EXPECT_LE(r.tree_size, 4u);
  EXPECT_EQ(r.covered_cells, r.tree_covered_cells);
  EXPECT_LT(r.covered_fraction_coverable, 0.9);
  EXPECT_GT(r.covered_fraction_coverable, 0.0);
}

TEST_F(CovExplorerTest, RegisteredWithTheExplorationAlgorithms) {
  const std::vector<AlgorithmInfo> all = runs::explorationRunAlgorithms();
  ASSERT_EQ(all.size(), exploration::explorationAlgorithms().size() + 1);
  const AlgorithmInfo& cov = findAlgorithm(all, "cov", "exploration");
  const ParamSet defaults(cov.params);
  EXPECT_EQ(defaults.getString("cost"), "ista");
  EXPECT_EQ(defaults.getInt("explorable_samples"), 1000);
  // The dissertation's K = K' = 3000, and its whole path.
  EXPECT_EQ(defaults.getInt("K"), 3000);
  EXPECT_EQ(defaults.getInt("K_prime"), 3000);
  EXPECT_TRUE(defaults.getBool("whole_path"));
  for (const auto& a : exploration::explorationAlgorithms()) {
    EXPECT_EQ(findAlgorithm(all, a.name, "exploration").name, a.name);
  }
  // The registry picks the run by name; no run compares names itself.
  session::RunSetup st = setup();
  EXPECT_NE(dynamic_cast<CovExplorer*>(runs::makeExplorationRun(st).get()), nullptr);
  const session::RunSetup other =
      testing::explorationSetup(catalog_, st.scene, "exp_tau_rrt_star", 1);
  EXPECT_EQ(dynamic_cast<CovExplorer*>(runs::makeExplorationRun(other).get()), nullptr);
  st.request.algorithm = "no_such_algorithm";
  TAUEX_EXPECT_ERROR(runs::makeExplorationRun(st), ErrorCode::kUnknownAlgorithm, "algorithm");
  st.request.algorithm = "cov";
  st.request.kind = "coverage";
  TAUEX_EXPECT_ERROR(CovExplorer{st}, ErrorCode::kInvalidScenario, "kind");
}

}  // namespace
}  // namespace tauex::coverage
