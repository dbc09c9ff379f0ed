#include "tauex/exploration/explorer.hpp"

#include <gtest/gtest.h>

#include "tauex/exploration/algorithms.hpp"
#include "tauex/io/catalog.hpp"
#include "tauex/io/event_json.hpp"
#include "testing/exploration_fixtures.hpp"
#include "testing/matchers.hpp"

namespace tauex::exploration {
namespace {

// Collects every event of a run.
using Recorder = testing::RecordingSink;

class ExplorerTest : public ::testing::Test {
 protected:
  io::Catalog catalog_ = io::Catalog::load(testing::scenesDir());

  // A small room in front of the arm (1.5 × 1.0 × 0.8 m) with a crate in it, so a run finishes
  // in a few iterations.
  std::shared_ptr<const geometry::Scene> tinyScene() const {
    return std::make_shared<const geometry::Scene>(testing::tinyRoomScene(catalog_));
  }

  ExplorationSetup setup(std::shared_ptr<const geometry::Scene> scene,
                         const std::string& algorithm = "exp_tau_rrt_star") const {
    ExplorationSetup st;
    st.robot = catalog_.robot("arm6");
    st.scene = std::move(scene);
    st.request.scene = st.scene->id;
    st.request.algorithm = algorithm;
    st.request.params =
        ParamSet(findAlgorithm(explorationAlgorithms(), algorithm, "exploration").params);
    st.request.params.setNumber("K", 150);
    st.request.params.setNumber("max_iterations", 60);
    st.request.params.setNumber("min_gain", 0.02);
    st.request.seed = 3;
    st.threads = 1;
    return st;
  }
};

TEST_F(ExplorerTest, TinySceneExploresToCompletion) {
  Explorer explorer(setup(tinyScene()));
  Recorder rec;
  const Finished fin = explorer.run(rec);
  EXPECT_EQ(fin.reason, "no_informative_configuration");
  ASSERT_FALSE(rec.events.empty());
  EXPECT_TRUE(std::holds_alternative<Finished>(rec.events.back()));

  // Volumes add up after every scan; explored volume, energy and time never decrease.
  const double workspace = explorer.map().workspaceVolume();
  double explored = 0, energy = 0, t = 0;
  for (const auto& s : rec.all<ScanApplied>()) {
    EXPECT_NEAR(s.volumes.unknown + s.volumes.free + s.volumes.occupied, workspace, 1e-9);
    EXPECT_GE(s.volumes.explored, explored - 1e-12);
    EXPECT_GE(s.energy, energy - 1e-12);
    EXPECT_GE(s.t, t - 1e-12);
    explored = s.volumes.explored;
    energy = s.energy;
    t = s.t;
  }
  EXPECT_GT(explored, 0.3);  // much of the 1.2 m³ room is visible from the arm
  EXPECT_GT(fin.energy, 0.0);
  EXPECT_GE(fin.steps, 2);
  EXPECT_EQ(rec.all<PlanChosen>().size(), static_cast<std::size_t>(fin.steps));
  for (const auto& p : rec.all<PlanChosen>()) {
    EXPECT_GT(p.predicted_gain, 0.02);
    EXPECT_GE(p.path.size(), 2U);
  }
  // Every executed path is sensed at its end: its last scan carries the prediction it was
  // chosen for.
  for (const auto& p : rec.all<PlanChosen>()) {
    int scans = 0;
    double predicted = 0;
    for (const auto& sc : rec.all<ScanApplied>()) {
      if (sc.step != p.step) continue;
      ++scans;
      predicted = sc.predicted_gain;
    }
    EXPECT_GE(scans, 1) << "step " << p.step;
    EXPECT_DOUBLE_EQ(predicted, p.predicted_gain) << "step " << p.step;
  }
}

TEST_F(ExplorerTest, EnergyBudgetStopsMidPathWithinOneControlStep) {
  ExplorationSetup st = setup(tinyScene());
  st.request.budget.energy_max = 100.0;
  Explorer explorer(st);
  Recorder rec;
  const Finished fin = explorer.run(rec);
  EXPECT_EQ(fin.reason, "energy_budget");
  EXPECT_GE(fin.energy, 100.0);
  // One control step (1 ms) of arm6 costs |τ|²·h: far below 0.1 for any motion it can make.
  EXPECT_LT(fin.energy - 100.0, 0.1);
  const auto spent = rec.all<EnergySpent>();
  ASSERT_FALSE(spent.empty());
  EXPECT_DOUBLE_EQ(spent.back().energy, fin.energy);
}

TEST_F(ExplorerTest, TimeBudgetStopsTheRun) {
  ExplorationSetup st = setup(tinyScene());
  st.request.budget.time_max = 2.0;
  Explorer explorer(st);
  Recorder rec;
  const Finished fin = explorer.run(rec);
  EXPECT_EQ(fin.reason, "time_budget");
  EXPECT_GE(fin.t, 2.0);
  EXPECT_LT(fin.t, 2.0 + 0.0011);
}

TEST_F(ExplorerTest, SameSeedSameRunWithAnyThreadCount) {
  ExplorationSetup a = setup(tinyScene());
  a.request.params.setNumber("max_iterations", 4);
  ExplorationSetup b = a;
  b.threads = 2;
  Recorder ra, rb;
  Explorer(a).run(ra);
  Explorer(b).run(rb);
  ASSERT_EQ(ra.events.size(), rb.events.size());
  for (std::size_t i = 0; i < ra.events.size(); ++i) {
    EXPECT_EQ(io::eventToJson(ra.events[i]).dump(), io::eventToJson(rb.events[i]).dump()) << i;
  }
}

TEST_F(ExplorerTest, VariantsRun) {
  for (const char* name : {"exp_tau_rrt", "exp_d_rrt_star", "exp_tau_rrt_star_v"}) {
    ExplorationSetup st = setup(tinyScene(), name);
    st.request.params.setNumber("max_iterations", 3);
    Recorder rec;
    const Finished fin = Explorer(st).run(rec);
    EXPECT_TRUE(fin.reason == "max_iterations" || fin.reason == "no_informative_configuration")
        << name << ": " << fin.reason;
    EXPECT_GT(fin.volumes.explored, 0.0) << name;
  }
}

TEST_F(ExplorerTest, StartOutsideTheSafeRegionIsNoValidStart) {
  geometry::Scene s = *tinyScene();
  s.safe_region.radius = 0.1;  // the folded arm does not fit: it touches unknown space
  ExplorationSetup st = setup(std::make_shared<const geometry::Scene>(s));
  Recorder rec;
  EXPECT_EQ(Explorer(st).run(rec).reason, "no_valid_start");
}

TEST_F(ExplorerTest, CancelStopsAtTheNextStep) {
  CancelToken cancel;
  cancel.cancel();
  Recorder rec;
  EXPECT_EQ(Explorer(setup(tinyScene())).run(rec, &cancel).reason, "canceled");
}

}  // namespace
}  // namespace tauex::exploration
