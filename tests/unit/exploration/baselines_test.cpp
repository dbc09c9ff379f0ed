// The exploration baselines rf, mer, mer_cspace and set, run through the Explorer like Algorithm 5.
#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "tauex/exploration/algorithms.hpp"
#include "tauex/exploration/explorer.hpp"
#include "tauex/io/catalog.hpp"
#include "tauex/io/event_json.hpp"
#include "tauex/robot/collision_geometry.hpp"
#include "tauex/sensor/range_sensor.hpp"
#include "tauex/session/map_validity_checker.hpp"
#include "testing/exploration_fixtures.hpp"
#include "testing/matchers.hpp"

namespace tauex::exploration {
namespace {

using Recorder = testing::RecordingSink;

// Whether the capsule meets a grid cell that is unknown (closed boxes; outside the grid: no).
bool meetsUnknown(const map::DenseGrid& grid, const robot::WorldCapsule& c) {
  const double res = grid.resolution();
  const Vec3 lo = (c.p0.cwiseMin(c.p1) - Vec3::Constant(c.radius) - grid.origin()) / res;
  const Vec3 hi = (c.p0.cwiseMax(c.p1) + Vec3::Constant(c.radius) - grid.origin()) / res;
  for (int z = std::max(0, static_cast<int>(std::floor(lo.z())));
       z <= std::min(grid.size(2) - 1, static_cast<int>(std::floor(hi.z()))); ++z) {
    for (int y = std::max(0, static_cast<int>(std::floor(lo.y())));
         y <= std::min(grid.size(1) - 1, static_cast<int>(std::floor(hi.y()))); ++y) {
      for (int x = std::max(0, static_cast<int>(std::floor(lo.x())));
           x <= std::min(grid.size(0) - 1, static_cast<int>(std::floor(hi.x()))); ++x) {
        if (grid.state(x, y, z) != VoxelState::kUnknown) continue;
        const Vec3 cmin = grid.origin() + res * Vec3(x, y, z);
        if (session::segmentBoxDistanceSquared(c.p0, c.p1, cmin, cmin + Vec3::Constant(res)) <=
            c.radius * c.radius) {
          return true;
        }
      }
    }
  }
  return false;
}

class BaselineTest : public ::testing::TestWithParam<std::string> {
 protected:
  io::Catalog catalog_ = io::Catalog::load(testing::scenesDir());

  // The small room of explorer_test: 1.5 × 1.0 × 0.8 m in front of the arm, with a crate.
  std::shared_ptr<const geometry::Scene> tinyScene() const {
    return std::make_shared<const geometry::Scene>(testing::tinyRoomScene(catalog_));
  }

  // Small sample counts so that each run ends in seconds.
  session::RunSetup setup(const std::string& algorithm) const {
    session::RunSetup st = testing::explorationSetup(catalog_, tinyScene(), algorithm, 5);
    st.request.params.setNumber("max_iterations", 60);
    st.request.params.setNumber("min_gain", 0.02);
    st.request.params.setNumber("plan_iterations", 600);
    if (algorithm == "rf") st.request.params.setNumber("samples", 200);
    if (algorithm == "mer") {
      st.request.params.setNumber("samples_per_iteration", 80);
      st.request.params.setNumber("max_nodes", 500);
      st.request.params.setNumber("min_entropy", 0.02);
    }
    if (algorithm == "mer_cspace") {
      st.request.params.setNumber("samples_per_iteration", 80);
      st.request.params.setNumber("max_nodes", 500);
      st.request.params.setNumber("entropy_samples", 300);
    }
    if (algorithm == "set") st.request.params.setNumber("K", 150);
    return st;
  }
};

std::string baselineName(const ::testing::TestParamInfo<std::string>& param) {
  return param.param;
}

INSTANTIATE_TEST_SUITE_P(Baselines, BaselineTest,
                         ::testing::Values("rf", "mer", "mer_cspace", "set"), baselineName);

TEST_P(BaselineTest, IsRegisteredWithItsParameters) {
  const AlgorithmInfo& a = findAlgorithm(explorationAlgorithms(), GetParam(), "exploration");
  EXPECT_EQ(a.kind, "exploration");
  const ParamSet p(a.params);
  for (const char* name : {"speed", "resolution", "gain_stride", "min_gain", "max_iterations"}) {
    EXPECT_TRUE(p.has(name)) << name;
  }
}

// The registry ties each name to exactly one way of running: a variant of Algorithm 5 or a
// baseline's own loop; names are unique and an unknown one names the known ones.
TEST(ExplorationAlgorithms, EachEntryRunsOneWay) {
  std::set<std::string> names;
  int variants = 0, baselines = 0;
  for (const ExplorationAlgorithm& a : explorationAlgorithmEntries()) {
    EXPECT_TRUE(names.insert(a.info.name).second) << a.info.name;
    EXPECT_NE(a.variant.has_value(), a.baseline != nullptr) << a.info.name;
    EXPECT_EQ(&explorationAlgorithm(a.info.name), &a);
    variants += a.variant.has_value();
    baselines += a.baseline != nullptr;
  }
  EXPECT_EQ(variants, 4);
  EXPECT_EQ(baselines, 4);
  EXPECT_FALSE(explorationAlgorithm("exp_tau_rrt_star_v").variant->utility);
  EXPECT_EQ(explorationAlgorithm("exp_d_rrt_star").variant->cost, "ed");
  EXPECT_EQ(explorationAlgorithm("exp_tau_rrt").variant->planner, "rrt");
  TAUEX_EXPECT_ERROR(explorationAlgorithm("cov"), ErrorCode::kUnknownAlgorithm, "algorithm");
  try {
    explorationAlgorithm("nope");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("mer_cspace"), std::string::npos) << e.what();
  }
}

// The whole run on the tiny room: it ends by itself, its events come in Algorithm 5's order,
// volumes, energy and time never decrease, and no chosen path enters space that was unknown (or
// occupied) in the map at the moment it was chosen — the map rebuilt from the change sets
// emitted before the PlanChosen event. Nothing the robot executed meets space still unknown
// at the end (capsules shrunk by 2 cm: the cubic spline the controller tracks passes through the
// path's vertices but bulges off its straight segments).
TEST_P(BaselineTest, TinySceneExploresToCompletionThroughKnownFreeSpaceOnly) {
  const session::RunSetup st = setup(GetParam());
  Explorer explorer(st);
  Recorder rec;
  const Finished fin = explorer.run(rec);
  EXPECT_EQ(fin.reason, StopReason::kNoInformativeConfiguration) << fin.message;
  ASSERT_FALSE(rec.events.empty());
  ASSERT_TRUE(std::holds_alternative<ScanApplied>(rec.events.front()));
  EXPECT_TRUE(std::holds_alternative<Finished>(rec.events.back()));
  EXPECT_GE(fin.steps, 2);
  EXPECT_EQ(rec.all<PlanChosen>().size(), static_cast<std::size_t>(fin.steps));

  const double explored = testing::expectMonotoneScans(rec, explorer.map().workspaceVolume());
  for (const auto& e : rec.all<EnergySpent>()) EXPECT_LE(e.energy, fin.energy + 1e-9);
  EXPECT_GT(explored, 0.3);
  EXPECT_DOUBLE_EQ(fin.volumes.explored, explored);
  EXPECT_GT(fin.energy, 0.0);

  map::OccupancyMap replay(explorer.map().config());
  int plans = 0;
  for (const auto& e : rec.events) {
    if (const auto* s = std::get_if<ScanApplied>(&e)) replay.applyChanges(s->changes);
    const auto* plan = std::get_if<PlanChosen>(&e);
    if (plan == nullptr) continue;
    ++plans;
    const session::MapValidityChecker checker(st.robot, st.scene->X_WB, replay.grid());
    ASSERT_GE(plan->path.size(), 2U);
    for (std::size_t k = 1; k < plan->path.size(); ++k) {
      EXPECT_TRUE(checker.isMotionValid(plan->path[k - 1], plan->path[k]))
          << "step " << plan->step << " segment " << k;
    }
  }
  EXPECT_EQ(plans, fin.steps);

  std::vector<robot::WorldCapsule> caps;
  int samples = 0;
  for (const auto& m : rec.all<RobotMoved>()) {
    for (const VecX& q : m.q) {
      robot::worldCapsules(*st.robot, st.scene->X_WB, q, caps);
      for (auto c : caps) {
        c.radius = std::max(0.0, c.radius - 0.02);
        EXPECT_FALSE(meetsUnknown(explorer.map().grid(), c)) << "step " << m.step;
      }
      ++samples;
    }
  }
  EXPECT_GT(samples, 10);
}

TEST_P(BaselineTest, EnergyBudgetStopsMidPathWithinOneControlStep) {
  const Recorder rec = testing::expectBudgetStop(setup(GetParam()), testing::Budget::kEnergy, 40.0);
  const auto fin = rec.all<Finished>();
  ASSERT_EQ(fin.size(), 1U);
  EXPECT_DOUBLE_EQ(rec.all<ScanApplied>().back().energy, fin[0].energy);  // sensed where it stopped
}

TEST_P(BaselineTest, TimeBudgetStopsTheRun) {
  testing::expectBudgetStop(setup(GetParam()), testing::Budget::kTime, 2.0);
}

TEST_P(BaselineTest, SameSeedSameRunWithAnyThreadCount) {
  session::RunSetup a = setup(GetParam());
  a.request.params.setNumber("max_iterations", 4);
  const Recorder ra = testing::expectSameRunWithThreads(a, 3);
  // Another seed is another run.
  session::RunSetup c = a;
  c.request.seed = 6;
  Recorder rc;
  Explorer(c).run(rc);
  EXPECT_NE(io::eventToJson(ra.events.back()).dump(), io::eventToJson(rc.events.back()).dump());
}

// The controller can leave a joint a hair past a limit its path touched (EXP-d-RRT*, E3, seed
// 10 of the study: 2.4e-7 rad): the root is then the configuration projected onto the limits.
TEST_P(BaselineTest, AStartAHairPastAJointLimitIsProjectedOntoTheLimits) {
  session::RunSetup st = setup(GetParam());
  st.request.params.setNumber("max_iterations", 1);
  geometry::Scene s = *st.scene;
  const VecX& lower = st.robot->lowerLimits();
  s.start.assign(st.robot->home().data(), st.robot->home().data() + st.robot->dof());
  s.start.back() = lower[st.robot->dof() - 1] - 2.4e-7;
  st.scene = std::make_shared<const geometry::Scene>(s);
  Recorder rec;
  const Finished fin = Explorer(st).run(rec);
  EXPECT_NE(fin.reason, StopReason::kNoValidStart) << fin.message;
  EXPECT_NE(fin.reason, StopReason::kFailed) << fin.message;
  ASSERT_FALSE(rec.all<PlanChosen>().empty());
  const VecX root = rec.all<PlanChosen>().front().path.front();
  EXPECT_TRUE(st.robot->withinLimits(root));
  EXPECT_NEAR(root[st.robot->dof() - 1], lower[st.robot->dof() - 1], 1e-12);
}

TEST_P(BaselineTest, StartOutsideTheSafeRegionIsNoValidStart) {
  session::RunSetup st = setup(GetParam());
  geometry::Scene s = *st.scene;
  s.safe_region.radius = 0.1;
  st.scene = std::make_shared<const geometry::Scene>(s);
  Recorder rec;
  EXPECT_EQ(Explorer(st).run(rec).reason, StopReason::kNoValidStart);
}

TEST_P(BaselineTest, CancelStopsTheRun) {
  CancelToken cancel;
  cancel.cancel();
  Recorder rec;
  const Finished fin = Explorer(setup(GetParam())).run(rec, &cancel);
  EXPECT_EQ(fin.reason, StopReason::kCanceled);
  EXPECT_EQ(fin.steps, 0);
}

// MER with the C-space entropy on E1, a few iterations with a small roadmap: it moves where its
// roadmap leads, explores, and its utility (the expected entropy reduction of the chosen
// milestone [bit]) is positive and at most the C-space entropy of its samples (each ≤ 1 bit).
// mer_cspace in a scene of the catalog, seed 1, for three iterations with a small roadmap.
session::RunSetup smallMerCSpace(const io::Catalog& catalog, const std::string& scene) {
  session::RunSetup st = testing::explorationSetup(
      catalog, std::make_shared<const geometry::Scene>(*catalog.scene(scene).scene), "mer_cspace",
      1);
  st.request.params.setNumber("max_iterations", 3);
  st.request.params.setNumber("samples_per_iteration", 100);
  st.request.params.setNumber("max_nodes", 300);
  st.request.params.setNumber("entropy_samples", 400);
  st.request.params.setNumber("plan_iterations", 600);
  return st;
}

TEST(MerCSpace, ExploresE1UnderASmallIterationLimit) {
  const io::Catalog catalog = io::Catalog::load(testing::scenesDir());
  const session::RunSetup st = smallMerCSpace(catalog, "E1");
  Explorer explorer(st);
  Recorder rec;
  const Finished fin = explorer.run(rec);
  EXPECT_EQ(fin.reason, StopReason::kMaxIterations) << fin.message;
  EXPECT_EQ(fin.steps, 3);
  const auto scans = rec.all<ScanApplied>();
  ASSERT_GE(scans.size(), 2u);
  EXPECT_GT(fin.volumes.explored, scans.front().volumes.explored);
  for (const auto& plan : rec.all<PlanChosen>()) {
    EXPECT_GT(plan.utility, st.request.params.getDouble("min_entropy_reduction"));
    EXPECT_LE(plan.utility, 400.0);
  }
}

// The UR5e stands on a pedestal whose top its base link's capsule reaches into: once the first
// scan sees those cells occupied, they lie in the body of every sampled configuration. They are
// the robot's own volume (the planner's checker self-filters them), so they must not block the
// samples: MER keeps exploring instead of finding no informative milestone after one step.
TEST(MerCSpace, TheRobotsOwnCellsBlockNoSampleOnAPedestal) {
  const io::Catalog catalog = io::Catalog::load(testing::scenesDir());
  session::RunSetup st = smallMerCSpace(catalog, "ur5e_E1");
  st.robot = catalog.robot("ur5e");
  st.request.params.setNumber("sense_step", 0.2);  // the study's protocol
  Explorer explorer(st);
  Recorder rec;
  const Finished fin = explorer.run(rec);
  EXPECT_EQ(fin.reason, StopReason::kMaxIterations) << fin.message;
  EXPECT_EQ(fin.steps, 3);
}

}  // namespace
}  // namespace tauex::exploration
