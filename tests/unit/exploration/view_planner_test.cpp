#include "tauex/exploration/view_planner.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "tauex/exploration/algorithms.hpp"
#include "tauex/exploration/explorer.hpp"
#include "tauex/io/catalog.hpp"
#include "tauex/io/event_json.hpp"
#include "tauex/sensor/range_sensor.hpp"
#include "tauex/sensor/scene_ray_caster.hpp"
#include "testing/exploration_fixtures.hpp"
#include "testing/matchers.hpp"

namespace tauex::exploration {
namespace {

// Collects every event of a run.
using Recorder = testing::RecordingSink;

ParamSet defaults(const std::string& algorithm) {
  return ParamSet(findAlgorithm(explorationAlgorithms(), algorithm, "exploration").params);
}

class ViewPlannerTest : public ::testing::Test {
 protected:
  io::Catalog catalog_ = io::Catalog::load(testing::scenesDir());
  std::shared_ptr<const robot::RobotModel> robot_ = catalog_.robot("arm6");

  // A small room in front of the arm with a crate in it (as in explorer_test.cpp).
  std::shared_ptr<const geometry::Scene> tinyScene() const {
    return std::make_shared<const geometry::Scene>(testing::tinyRoomScene(catalog_));
  }

  session::RunSetup setup(int threads, const std::string& algorithm = "exp_tau_rrt_star") const {
    session::RunSetup st = testing::explorationSetup(catalog_, tinyScene(), algorithm, 11);
    st.request.params.setNumber("K", 200);
    st.request.params.setNumber("max_iterations", 3);
    st.request.params.setNumber("min_gain", 0.02);
    st.threads = threads;
    return st;
  }

  // The map of a run after its first scan (at the start configuration).
  map::OccupancyMap firstScanMap(const geometry::Scene& scene, const ParamSet& params) const {
    map::OccupancyMap m(sensor::mapConfigFor(scene, params.getDouble("resolution")));
    const sensor::RangeSensor sensor(robot_, std::make_shared<sensor::SceneRayCaster>(scene),
                                     scene.X_WB);
    m.integrateScan(sensor.scan(robot_->home()));
    return m;
  }
};

TEST_F(ViewPlannerTest, GainsAndChoiceDoNotDependOnTheThreadCount) {
  session::RunSetup st = setup(1);
  st.request.params.setNumber("K", 1000);
  const map::OccupancyMap m = firstScanMap(*st.scene, st.request.params);
  std::vector<ViewChoice> choices;
  for (int threads : {1, 2, 3, 7}) {
    const ViewPlanner planner(robot_, st.scene->X_WB, st.request.algorithm, st.request.params,
                              threads);
    EXPECT_EQ(planner.threads(), threads);
    Rng rng(5);
    choices.push_back(planner.choose(m.grid(), robot_->home(), rng));
  }
  ASSERT_EQ(choices[0].status, ViewStatus::kChosen);
  EXPECT_GT(choices[0].tree_size, 4 * 32);  // more blocks of nodes than threads
  for (const ViewChoice& c : choices) {
    EXPECT_EQ(c.status, choices[0].status);
    EXPECT_EQ(c.best, choices[0].best);
    EXPECT_EQ(c.tree_size, choices[0].tree_size);
    // Bitwise equal, not merely close.
    EXPECT_EQ(c.predicted_gain, choices[0].predicted_gain);
    EXPECT_EQ(c.predicted_cost, choices[0].predicted_cost);
    EXPECT_EQ(c.utility, choices[0].utility);
    ASSERT_EQ(c.path.size(), choices[0].path.size());
    for (std::size_t i = 0; i < c.path.size(); ++i) EXPECT_EQ(c.path[i], choices[0].path[i]);
  }
}

TEST_F(ViewPlannerTest, ChoiceIsTheNodeOfLargestUtility) {
  // Cross-check choose() against the utility recomputed from its parts: every node's gain from
  // predictGains on a tree grown the same way, and U = v^α c^(α−1) of the chosen path.
  const session::RunSetup st = setup(2);
  const map::OccupancyMap m = firstScanMap(*st.scene, st.request.params);
  const ViewPlanner planner(robot_, st.scene->X_WB, st.request.algorithm, st.request.params, 2);
  Rng rng(5);
  const ViewChoice c = planner.choose(m.grid(), robot_->home(), rng);
  ASSERT_EQ(c.status, ViewStatus::kChosen);
  EXPECT_TRUE(testing::matricesNear(c.path.front(), robot_->home(), 0.0));
  EXPECT_NEAR(planner.predictor().predict(m.grid(), c.path.back()), c.predicted_gain, 1e-12);
  EXPECT_GT(c.predicted_gain, 0.02);
  const double alpha = st.request.params.getDouble("alpha");
  EXPECT_NEAR(c.utility, std::pow(c.predicted_gain, alpha) * std::pow(c.predicted_cost, alpha - 1),
              1e-12 * c.utility);
  // The path's cost is ε plus the ISTA cost of its edges.
  double cost = st.request.params.getDouble("epsilon");
  for (std::size_t i = 1; i < c.path.size(); ++i) {
    cost += planner.edgeCost()->edgeCost(c.path[i - 1], c.path[i]);
  }
  EXPECT_NEAR(c.predicted_cost, cost, 1e-9 * cost);
  // No gain in the tree beats an unobstructed view of unknown space.
  EXPECT_LE(c.predicted_gain, planner.predictor().patternBound() + 1e-9);
}

TEST_F(ViewPlannerTest, FirstPlanOfARunIsTheViewPlannersChoice) {
  session::RunSetup st = setup(2);
  st.request.params.setNumber("max_iterations", 1);
  Recorder rec;
  Explorer(st).run(rec);
  const PlanChosen* plan = nullptr;
  for (const auto& e : rec.events) {
    if ((plan = std::get_if<PlanChosen>(&e)) != nullptr) break;
  }
  ASSERT_NE(plan, nullptr);
  const map::OccupancyMap m = firstScanMap(*st.scene, st.request.params);
  const ViewPlanner planner(robot_, st.scene->X_WB, st.request.algorithm, st.request.params, 1);
  Rng rng(st.request.seed);
  const ViewChoice c = planner.choose(m.grid(), robot_->home(), rng);
  ASSERT_EQ(c.status, ViewStatus::kChosen);
  EXPECT_EQ(plan->predicted_gain, c.predicted_gain);
  EXPECT_EQ(plan->predicted_cost, c.predicted_cost);
  EXPECT_EQ(plan->utility, c.utility);
  EXPECT_EQ(plan->tree_size, c.tree_size);
  ASSERT_EQ(plan->path.size(), c.path.size());
  for (std::size_t i = 0; i < c.path.size(); ++i) EXPECT_EQ(plan->path[i], c.path[i]);
}

TEST_F(ViewPlannerTest, RunsAreEventForEventEqualForOneThreeAndAllThreads) {
  std::vector<std::string> reference;
  for (int threads : {1, 3, 0}) {
    Recorder rec;
    const Finished fin = Explorer(setup(threads)).run(rec);
    EXPECT_GE(fin.steps, 1);
    std::vector<std::string> dumped;
    for (const auto& e : rec.events) dumped.push_back(io::eventToJson(e).dump());
    if (reference.empty()) {
      reference = dumped;
      continue;
    }
    ASSERT_EQ(dumped.size(), reference.size()) << threads << " threads";
    for (std::size_t i = 0; i < dumped.size(); ++i) {
      EXPECT_EQ(dumped[i], reference[i]) << threads << " threads, event " << i;
    }
  }
}

TEST_F(ViewPlannerTest, PrunedChoiceIsTheFullSearchsChoice) {
  // On the first-scan maps of E1-E3, for every variant: the same node, path, gain, cost and
  // utility with and without pruning (by the coarse bound, or by it and the occlusion-aware
  // one), and fewer nodes ray cast.
  int predicted = 0, nodes = 0;
  for (const std::string scene_id : {"E1", "E2", "E3"}) {
    const auto scene = catalog_.scene(scene_id).scene;
    for (const std::string algorithm :
         {"exp_tau_rrt_star", "exp_tau_rrt", "exp_d_rrt_star", "exp_tau_rrt_star_v"}) {
      ParamSet params = defaults(algorithm);
      params.setNumber("K", 400);
      const map::OccupancyMap m = firstScanMap(*scene, params);
      const VecX start = robot_->home();
      // Unpruned; pruned by the coarse bound alone; pruned by both bounds.
      std::vector<ViewChoice> choices;
      for (const int mode : {0, 1, 2}) {
        params.setNumber("prune_gain", mode > 0 ? 1 : 0);
        ViewPlanner planner(robot_, scene->X_WB, algorithm, params, 2);
        planner.setOcclusionBound(mode == 2);
        EXPECT_EQ(planner.prunes(), mode > 0);
        Rng rng(4);
        choices.push_back(planner.choose(m.grid(), start, rng));
      }
      const ViewChoice& full = choices[0];
      const std::string where = scene_id + " " + algorithm;
      ASSERT_EQ(full.status, ViewStatus::kChosen) << where;
      EXPECT_EQ(full.gains_predicted, full.tree_size - 1) << where;
      for (const ViewChoice& pruned : {choices[1], choices[2]}) {
        EXPECT_EQ(pruned.status, full.status) << where;
        EXPECT_EQ(pruned.best, full.best) << where;
        EXPECT_EQ(pruned.predicted_gain, full.predicted_gain) << where;
        EXPECT_EQ(pruned.predicted_cost, full.predicted_cost) << where;
        EXPECT_EQ(pruned.utility, full.utility) << where;
        EXPECT_EQ(pruned.path, full.path) << where;
        EXPECT_LE(pruned.gains_predicted, pruned.tree_size - 1) << where;
        EXPECT_LE(pruned.gains_bounded, pruned.tree_size - 1) << where;
      }
      EXPECT_LE(choices[2].gains_predicted, choices[1].gains_predicted) << where;
      predicted += choices[2].gains_predicted;
      nodes += choices[2].tree_size - 1;
    }
  }
  EXPECT_LT(predicted, nodes);
}

TEST_F(ViewPlannerTest, PrunedRunsAreEventForEventEqualOnTheThreeScenes) {
  for (const std::string scene_id : {"E1", "E2", "E3"}) {
    std::vector<std::string> reference;
    // Unpruned; pruned with the coarse bound always first; pruned (the default order).
    for (const int prune : {0, 1, 2}) {
      session::RunSetup st = testing::explorationSetup(catalog_, catalog_.scene(scene_id).scene,
                                                       "exp_tau_rrt_star", 2);
      st.request.params.setNumber("K", 300);
      st.request.params.setNumber("max_iterations", 5);
      st.request.params.setNumber("prune_gain", prune > 0 ? 1 : 0);
      st.threads = 2;
      ViewPlanner::setAdaptiveBoundOrder(prune == 2);
      Recorder rec;
      const Finished fin = Explorer(st).run(rec);
      ViewPlanner::setAdaptiveBoundOrder(true);
      EXPECT_GE(fin.steps, 1) << scene_id;
      std::vector<std::string> dumped;
      for (const auto& e : rec.events) dumped.push_back(io::eventToJson(e).dump());
      if (!prune) {
        reference = dumped;
        continue;
      }
      ASSERT_EQ(dumped.size(), reference.size()) << scene_id;
      for (std::size_t i = 0; i < dumped.size(); ++i) {
        EXPECT_EQ(dumped[i], reference[i]) << scene_id << ", event " << i;
      }
    }
  }
}

TEST_F(ViewPlannerTest, CertifiedMotionRunsAreEventForEventEqualOnTheThreeScenes) {
  // Algorithm 5 and a baseline that plans RRT connections (set), with motion certificates off
  // and on: the same events.
  for (const std::string algorithm : {"exp_tau_rrt_star", "set"}) {
    for (const std::string scene_id : {"E1", "E2", "E3"}) {
      std::vector<std::string> reference;
      for (const bool certify : {false, true}) {
        session::RunSetup st =
            testing::explorationSetup(catalog_, catalog_.scene(scene_id).scene, algorithm, 2);
        st.request.params.setNumber(algorithm == "set" ? "plan_iterations" : "K", 300);
        st.request.params.setNumber("max_iterations", algorithm == "set" ? 3 : 5);
        st.threads = 2;
        st.motion_certificates = certify;
        Recorder rec;
        const Finished fin = Explorer(st).run(rec);
        EXPECT_GE(fin.steps, 1) << algorithm << " " << scene_id;
        std::vector<std::string> dumped;
        for (const auto& e : rec.events) dumped.push_back(io::eventToJson(e).dump());
        if (!certify) {
          reference = dumped;
          continue;
        }
        ASSERT_EQ(dumped.size(), reference.size()) << algorithm << " " << scene_id;
        for (std::size_t i = 0; i < dumped.size(); ++i) {
          EXPECT_EQ(dumped[i], reference[i]) << algorithm << " " << scene_id << ", event " << i;
        }
      }
    }
  }
}

TEST_F(ViewPlannerTest, ViewPlannerRejectsOtherAlgorithms) {
  TAUEX_EXPECT_ERROR(ViewPlanner(robot_, Pose::Identity(), "rf", defaults("exp_tau_rrt_star")),
                     ErrorCode::kUnknownAlgorithm, "algorithm");
  TAUEX_EXPECT_ERROR(
      ViewPlanner(nullptr, Pose::Identity(), "exp_tau_rrt_star", defaults("exp_tau_rrt_star")),
      ErrorCode::kInvalidArgument, "robot");
}

}  // namespace
}  // namespace tauex::exploration
