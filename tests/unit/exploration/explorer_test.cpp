#include "tauex/exploration/explorer.hpp"

#include <algorithm>
#include <utility>

#include <gtest/gtest.h>

#include "tauex/cost/energy.hpp"
#include "tauex/exploration/algorithms.hpp"
#include "tauex/exploration/view_planner.hpp"
#include "tauex/io/catalog.hpp"
#include "tauex/io/event_json.hpp"
#include "tauex/session/map_validity_checker.hpp"
#include "tauex/session/run_session.hpp"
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

  session::RunSetup setup(std::shared_ptr<const geometry::Scene> scene,
                          const std::string& algorithm = "exp_tau_rrt_star") const {
    session::RunSetup st = testing::explorationSetup(catalog_, std::move(scene), algorithm, 3);
    st.request.params.setNumber("K", 150);
    st.request.params.setNumber("max_iterations", 60);
    st.request.params.setNumber("min_gain", 0.02);
    return st;
  }
};

TEST_F(ExplorerTest, TinySceneExploresToCompletion) {
  Explorer explorer(setup(tinyScene()));
  Recorder rec;
  const Finished fin = explorer.run(rec);
  EXPECT_EQ(fin.reason, StopReason::kNoInformativeConfiguration);
  ASSERT_FALSE(rec.events.empty());
  EXPECT_TRUE(std::holds_alternative<Finished>(rec.events.back()));

  // Volumes add up after every scan; explored volume, energy and time never decrease.
  const double explored = testing::expectMonotoneScans(rec, explorer.map().workspaceVolume());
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
  testing::expectBudgetStop(setup(tinyScene()), testing::Budget::kEnergy, 100.0);
}

TEST_F(ExplorerTest, TimeBudgetStopsTheRun) {
  testing::expectBudgetStop(setup(tinyScene()), testing::Budget::kTime, 2.0);
}

TEST_F(ExplorerTest, SameSeedSameRunWithAnyThreadCount) {
  session::RunSetup a = setup(tinyScene());
  a.request.params.setNumber("max_iterations", 4);
  testing::expectSameRunWithThreads(a, 2);
}

TEST_F(ExplorerTest, VariantsRun) {
  for (const char* name : {"exp_tau_rrt", "exp_d_rrt_star", "exp_tau_rrt_star_v"}) {
    session::RunSetup st = setup(tinyScene(), name);
    st.request.params.setNumber("max_iterations", 3);
    Recorder rec;
    const Finished fin = Explorer(st).run(rec);
    EXPECT_TRUE(fin.reason == StopReason::kMaxIterations ||
                fin.reason == StopReason::kNoInformativeConfiguration)
        << name << ": " << fin.reason;
    EXPECT_GT(fin.volumes.explored, 0.0) << name;
  }
}

// The straddling cell: after a scan, an occupied cell overlaps the arm where it stands. The
// checker of Algorithm 5 (ViewPlanner) and of the baselines (session::RunSession::checker)
// self-filters it, so the current configuration stays a valid root.
TEST_F(ExplorerTest, AnOccupiedCellUnderTheArmLeavesTheRootValid) {
  session::RunSetup st = setup(tinyScene());
  session::RunSession run(st);
  std::vector<robot::WorldCapsule> caps;
  robot::worldCapsules(*st.robot, st.scene->X_WB, run.q(), caps);
  const robot::WorldCapsule& hand = caps.back();
  const Vec3 under_arm = 0.5 * (hand.p0 + hand.p1) + Vec3(0, 0, 0.99 * hand.radius);
  map::Scan scan;
  scan.origin = under_arm + Vec3(0, 0, 0.3);
  scan.endpoints = {under_arm};
  scan.outcomes = {map::RayOutcome::kHit};
  // The safe region's cells start clamped free: a few hits turn them occupied.
  for (int i = 0; i < 5; ++i) run.integrate(scan);
  ASSERT_EQ(run.map().grid().stateAt(under_arm), VoxelState::kOccupied);
  ASSERT_FALSE(
      session::MapValidityChecker(st.robot, st.scene->X_WB, run.map().grid()).isValid(run.q()));

  EXPECT_TRUE(run.checker()->isValid(run.q()));
  const ViewPlanner planner(st.robot, st.scene->X_WB, st.request.algorithm, st.request.params, 1);
  Rng rng(1);
  EXPECT_NE(planner.choose(run.map().grid(), run.q(), rng).status, ViewStatus::kInvalidStart);
}

// The study's failed run (EXP-d-RRT*, E3, seed 10, the study's parameters: the algorithm's
// defaults) stopped at step 24 with "the current configuration is in collision with the map";
// replayed to 10 energy units it goes on.
TEST_F(ExplorerTest, TheStraddlingCellRunOfTheStudyContinues) {
  session::RunSetup st =
      testing::explorationSetup(catalog_, catalog_.scene("E3").scene, "exp_d_rrt_star", 10);
  st.request.budget.energy_max = 10 * 320.0;
  Recorder rec;
  const Finished fin = Explorer(st).run(rec);
  EXPECT_NE(fin.reason, StopReason::kFailed) << fin.message;
  EXPECT_GT(fin.steps, 24);
}

// The torque admissibility of each stretch of motion is the largest |τ_i| / limit_i of the
// torques the executed trajectory needed (the simulation that computes the energy).
TEST_F(ExplorerTest, EachMotionRecordsItsTorqueRatio) {
  session::RunSetup st = setup(tinyScene());
  st.request.params.setNumber("sense_step", 0.2);  // several stretches on the path
  session::RunSession run(st);
  Recorder rec;
  run.bind(rec, nullptr);
  VecX b = run.q();
  b[1] -= 0.5;
  b[2] += 0.4;
  const std::vector<VecX> path = {run.q(), b};
  EXPECT_EQ(run.executeAndSense(path, 0.0), std::nullopt);
  const Finished fin = run.finish(StopReason::kCompleted);

  cost::ExecutionOptions o;
  o.speed = st.request.params.getDouble("speed");
  o.dynamics = cost::dynamicsByName(st.request.params.getString("dynamics"));
  o.record_every = 0;
  const VecX& limits = st.robot->torqueLimits();
  double expected = 0.0;
  o.on_torque = [&](double, const VecX& tau) {
    expected = std::max(expected, (tau.array().abs() / limits.array()).maxCoeff());
  };
  const cost::ExecutionResult r = cost::executePath(*st.robot, path, o);
  EXPECT_DOUBLE_EQ(expected, (r.max_torque.array() / limits.array()).maxCoeff());
  EXPECT_GT(expected, 0.0);

  const auto spent = rec.all<EnergySpent>();
  ASSERT_GE(spent.size(), 3U);
  double max_ratio = 0.0;
  for (const auto& e : spent) {
    EXPECT_GT(e.torque_ratio, 0.0);
    EXPECT_LE(e.torque_ratio, expected);
    max_ratio = std::max(max_ratio, e.torque_ratio);
  }
  EXPECT_EQ(max_ratio, expected);
  EXPECT_EQ(fin.max_torque_ratio, expected);
  EXPECT_EQ(fin.scans, static_cast<int>(rec.all<ScanApplied>().size()));
  EXPECT_EQ(fin.scans, static_cast<int>(spent.size()));
}

// A whole run: the summary's max_torque_ratio is the max over the trace, scans are counted,
// and the same seed gives the same values.
TEST_F(ExplorerTest, TheRunSummaryHoldsTheMaxTorqueRatioAndTheScans) {
  session::RunSetup st = setup(tinyScene());
  st.request.params.setNumber("max_iterations", 4);
  auto run = [&] {
    Recorder rec;
    const Finished fin = Explorer(st).run(rec);
    double max_ratio = 0.0;
    for (const auto& e : rec.all<EnergySpent>()) {
      EXPECT_GE(e.torque_ratio, 0.0);
      max_ratio = std::max(max_ratio, e.torque_ratio);
    }
    EXPECT_EQ(fin.max_torque_ratio, max_ratio);
    EXPECT_GT(fin.max_torque_ratio, 0.0);
    EXPECT_EQ(fin.scans, static_cast<int>(rec.all<ScanApplied>().size()));
    EXPECT_GE(fin.scans, fin.steps + 1);
    return std::make_pair(fin.max_torque_ratio, fin.scans);
  };
  EXPECT_EQ(run(), run());
}

// The controller can leave a joint a hair past a limit its path touched (the study's E3 seed
// 10 run: 2.4e-7 rad): the root is then the configuration projected onto the limits.
TEST_F(ExplorerTest, AStartAHairPastAJointLimitIsProjectedOntoTheLimits) {
  geometry::Scene s = *tinyScene();
  const auto robot = catalog_.robot("arm6");
  const VecX& lower = robot->lowerLimits();
  const int last = robot->dof() - 1;
  s.start.assign(robot->home().data(), robot->home().data() + robot->dof());
  s.start.back() = lower[last] - 2.4e-7;
  session::RunSetup st = setup(std::make_shared<const geometry::Scene>(s));
  st.request.params.setNumber("max_iterations", 1);
  Recorder rec;
  const Finished fin = Explorer(st).run(rec);
  EXPECT_EQ(fin.reason, StopReason::kMaxIterations) << fin.message;
  ASSERT_EQ(rec.all<PlanChosen>().size(), 1U);
  const VecX root = rec.all<PlanChosen>().front().path.front();
  EXPECT_TRUE(robot->withinLimits(root));
  EXPECT_NEAR(root[last], lower[last], 1e-12);
}

TEST_F(ExplorerTest, StartOutsideTheSafeRegionIsNoValidStart) {
  geometry::Scene s = *tinyScene();
  s.safe_region.radius = 0.1;  // the folded arm does not fit: it touches unknown space
  session::RunSetup st = setup(std::make_shared<const geometry::Scene>(s));
  Recorder rec;
  EXPECT_EQ(Explorer(st).run(rec).reason, StopReason::kNoValidStart);
}

TEST_F(ExplorerTest, CancelStopsAtTheNextStep) {
  CancelToken cancel;
  cancel.cancel();
  Recorder rec;
  EXPECT_EQ(Explorer(setup(tinyScene())).run(rec, &cancel).reason, StopReason::kCanceled);
}

}  // namespace
}  // namespace tauex::exploration
