#include "tauex/coverage/explorable_region.hpp"

#include <algorithm>
#include <iterator>

#include <gtest/gtest.h>

#include "tauex/coverage/algorithms.hpp"
#include "tauex/coverage/coverage_run.hpp"
#include "tauex/geometry/volume.hpp"
#include "tauex/io/catalog.hpp"
#include "tauex/planning/scene_validity_checker.hpp"
#include "tauex/sensor/scene_ray_caster.hpp"
#include "testing/coverage_helpers.hpp"
#include "testing/exploration_fixtures.hpp"
#include "testing/matchers.hpp"

namespace tauex::coverage {
namespace {

// A small room in front of the arm (1.5 × 1.0 × 0.8 m) with a crate in it.
std::shared_ptr<const geometry::Scene> tinyScene() {
  static const io::Catalog cat = io::Catalog::load(testing::scenesDir());
  geometry::Scene s = testing::tinyRoomScene(cat);
  s.coverage_goal = geometry::Aabb{};
  return std::make_shared<const geometry::Scene>(s);
}

struct World {
  std::shared_ptr<const robot::RobotModel> robot =
      io::Catalog::load(testing::scenesDir()).robot("arm6");
  std::shared_ptr<const geometry::Scene> scene = tinyScene();
  std::shared_ptr<const GoalRegion> goal = std::make_shared<GoalRegion>(scene->workspace, 0.04);
  planning::SceneValidityChecker checker{robot, scene};
  SensorCoverage f{std::make_shared<sensor::RangeSensor>(
                       robot, std::make_shared<sensor::SceneRayCaster>(*scene), scene->X_WB),
                   goal};
  VecX q_init =
      Eigen::Map<const VecX>(scene->start.data(), static_cast<Eigen::Index>(scene->start.size()));

  ExplorableRegion region(long long samples, std::uint64_t seed, int threads = 1) const {
    Rng rng(seed);
    return explorableRegion(*goal, *scene, f, checker, robot->lowerLimits(), robot->upperLimits(),
                            q_init, samples, rng, threads);
  }
};

const World& world() {
  static const World s;
  return s;
}

bool isSubset(const std::vector<ElementId>& a, const std::vector<ElementId>& b) {
  return std::includes(b.begin(), b.end(), a.begin(), a.end());
}

TEST(ExplorableRegion, FreeCellsAreOutsideEveryObstacle) {
  const World& s = world();
  const std::vector<ElementId> free = freeCells(*s.goal, *s.scene);
  // The crate (0.2 m cube = 5³ cells of 0.04 m) is the only obstacle inside the room.
  EXPECT_EQ(s.goal->size() - free.size(), 125u);
  const geometry::SolidQuery solids(*s.scene);
  for (ElementId id : free) ASSERT_FALSE(solids.occupied(s.goal->cellCenter(id))) << id;
  EXPECT_TRUE(std::is_sorted(free.begin(), free.end()));
}

TEST(ExplorableRegion, IsTheUnionOfWhatValidSamplesSeeInFreeSpace) {
  const World& s = world();
  const ExplorableRegion r = s.region(40, 7);
  ASSERT_EQ(r.samples.size(), 41u);  // q_init and 40 valid draws
  EXPECT_TRUE(r.samples.front().isApprox(s.q_init, 0));
  EXPECT_GE(r.draws, 40);
  for (const VecX& q : r.samples) EXPECT_TRUE(s.checker.isValid(q));

  // Recomputed independently: the union of F over the samples, intersected with the free cells.
  const std::vector<ElementId> seen = testing::pathCoverage(s.f, r.samples);
  const std::vector<ElementId> free = freeCells(*s.goal, *s.scene);
  std::vector<ElementId> expected;
  std::set_intersection(seen.begin(), seen.end(), free.begin(), free.end(),
                        std::back_inserter(expected));
  EXPECT_EQ(r.cells, expected);
  EXPECT_EQ(r.free_cells, free.size());
  // Each cell is seen from at least one sample, and it is a proper part of the free space.
  EXPECT_GT(r.cells.size(), free.size() / 5);
  EXPECT_LT(r.cells.size(), free.size());
}

TEST(ExplorableRegion, MoreSamplesGiveASupersetAndThreadsDoNotMatter) {
  const World& s = world();
  const ExplorableRegion none = s.region(0, 3);
  const ExplorableRegion few = s.region(10, 3);
  const ExplorableRegion more = s.region(40, 3);
  ASSERT_EQ(none.samples.size(), 1u);  // only q_init
  EXPECT_FALSE(none.cells.empty());
  EXPECT_TRUE(isSubset(none.cells, few.cells));
  EXPECT_TRUE(isSubset(few.cells, more.cells));
  EXPECT_GT(more.cells.size(), few.cells.size());
  // The first draws are shared.
  for (std::size_t i = 0; i < few.samples.size(); ++i) {
    EXPECT_TRUE(few.samples[i].isApprox(more.samples[i], 0)) << i;
  }
  EXPECT_EQ(s.region(40, 3, 2).cells, more.cells);
}

TEST(ExplorableRegion, BadSampleCountNamesTheParameter) {
  const World& s = world();
  TAUEX_EXPECT_ERROR(s.region(-1, 1), ErrorCode::kInvalidParameter, "explorable_samples");
}

TEST(ExplorableRegion, CoverageRunsCoverTheExplorableGoal) {
  const World& s = world();
  const AlgorithmInfo& info = findAlgorithm(coverageAlgorithms(), "cover_optimal", "coverage");
  RunRequest req;
  req.kind = "coverage";
  req.scene = "tiny";
  req.algorithm = "cover_optimal";
  req.params = ParamSet(info.params);
  req.params.setString("goal", "explorable");
  req.params.setNumber("explorable_samples", 40);
  req.params.setNumber("K", 150);
  req.params.setNumber("K_prime", 50);
  req.params.setNumber("coverage_target", 0.6);
  req.seed = 4;
  struct Sink final : EventSink {
    void onEvent(const Event&) override {}
  } sink;
  // The scene declares no coverage_goal box: the box goal is an error, the explorable one works.
  TAUEX_EXPECT_ERROR(
      [&] {
        RunRequest box = req;
        box.params.setString("goal", "box");
        runCoverage(s.robot, s.scene, box, sink);
      }(),
      ErrorCode::kInvalidScenario, "scene.coverage_goal");
  const CoverageRunSummary r = runCoverage(s.robot, s.scene, req, sink);
  ASSERT_TRUE(r.result.success) << r.result.message;

  Rng sampler = Rng(req.seed).split(0x6578706cULL);
  const ExplorableRegion region =
      explorableRegion(*s.goal, *s.scene, s.f, s.checker, s.robot->lowerLimits(),
                       s.robot->upperLimits(), s.q_init, 40, sampler);
  EXPECT_EQ(r.result.goal_cells, region.cells.size());
  EXPECT_NEAR(r.goal_volume, static_cast<double>(region.cells.size()) * 0.04 * 0.04 * 0.04, 1e-9);
  EXPECT_GE(r.result.covered_fraction, 0.6 - 1e-12);
  // The path's configurations see that much of the explorable region, recomputed here.
  const std::vector<ElementId> seen = testing::pathCoverage(s.f, r.result.path);
  std::vector<ElementId> in;
  std::set_intersection(seen.begin(), seen.end(), region.cells.begin(), region.cells.end(),
                        std::back_inserter(in));
  EXPECT_GE(static_cast<double>(in.size()), 0.6 * static_cast<double>(region.cells.size()) - 1e-9);
}

}  // namespace
}  // namespace tauex::coverage
