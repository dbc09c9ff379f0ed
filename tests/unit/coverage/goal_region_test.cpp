#include "tauex/coverage/goal_region.hpp"

#include <gtest/gtest.h>

#include "tauex/core/random.hpp"
#include "tauex/io/catalog.hpp"
#include "tauex/robot/kinematics.hpp"
#include "tauex/sensor/range_sensor.hpp"
#include "tauex/sensor/scene_ray_caster.hpp"
#include "testing/matchers.hpp"

namespace tauex::coverage {
namespace {

geometry::Aabb box(Vec3 lo, Vec3 hi) {
  geometry::Aabb b;
  b.min = lo;
  b.max = hi;
  return b;
}

TEST(GoalRegion, CellsIdsAndCentres) {
  const GoalRegion g(box(Vec3(0, 0, 0), Vec3(0.4, 0.2, 0.1)), 0.1);
  EXPECT_EQ(g.cells(0), 4);
  EXPECT_EQ(g.cells(1), 2);
  EXPECT_EQ(g.cells(2), 1);
  EXPECT_EQ(g.size(), 8u);
  for (ElementId id = 0; id < g.size(); ++id) {
    ElementId back = 99;
    ASSERT_TRUE(g.cellOf(g.cellCenter(id), back));
    EXPECT_EQ(back, id);
  }
  ElementId id = 0;
  EXPECT_FALSE(g.cellOf(Vec3(-0.01, 0.05, 0.05), id));
  EXPECT_FALSE(g.cellOf(Vec3(0.05, 0.25, 0.05), id));
}

TEST(GoalRegion, SegmentAlongARowCrossesEveryCell) {
  const GoalRegion g(box(Vec3(0, 0, 0), Vec3(0.4, 0.2, 0.1)), 0.1);
  std::vector<ElementId> out;
  g.segmentCells(Vec3(-1, 0.05, 0.05), Vec3(1, 0.05, 0.05), out);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  EXPECT_EQ(out, (std::vector<ElementId>{0, 1, 2, 3}));
  out.clear();
  g.segmentCells(Vec3(-1, 0.5, 0.05), Vec3(1, 0.5, 0.05), out);  // misses the box
  EXPECT_TRUE(out.empty());
}

TEST(GoalRegion, BadInputNamesTheField) {
  TAUEX_EXPECT_ERROR(GoalRegion(box(Vec3(0, 0, 0), Vec3(0, 1, 1)), 0.1),
                     ErrorCode::kInvalidParameter, "coverage_goal");
  TAUEX_EXPECT_ERROR(GoalRegion(box(Vec3(0, 0, 0), Vec3(1, 1, 1)), 0.0),
                     ErrorCode::kInvalidParameter, "resolution");
}

TEST(GoalRegion, CellsInsideObstaclesAreNotCoverable) {
  geometry::Scene scene;
  geometry::Obstacle ball;
  ball.type = geometry::ShapeType::kSphere;
  ball.radius = 0.25;
  scene.obstacles.push_back(ball);
  const GoalRegion g(box(Vec3(-0.1, -0.1, -0.1), Vec3(0.1, 0.1, 0.1)), 0.05);
  EXPECT_TRUE(g.coverableCells(scene).empty());
  const GoalRegion far(box(Vec3(1, 1, 1), Vec3(1.2, 1.2, 1.2)), 0.05);
  EXPECT_EQ(far.coverableCells(scene).size(), far.size());
}

TEST(ToolCoverage, CellsWithinTheRadiusOfTheToolAgainstBruteForce) {
  const io::Catalog cat = io::Catalog::load(testing::scenesDir());
  const auto model = cat.robot("arm6");
  const auto& scene = *cat.scene("four_spheres").scene;
  const VecX q = model->home();
  const Vec3 p = (scene.X_WB * robot::toolPose(*model, q)).translation();
  auto g =
      std::make_shared<GoalRegion>(box(p - Vec3(0.3, 0.3, 0.3), p + Vec3(0.3, 0.3, 0.3)), 0.04);
  const ToolCoverage f(model, scene.X_WB, g, 0.12);
  std::vector<ElementId> expected;
  for (ElementId id = 0; id < g->size(); ++id) {
    if ((g->cellCenter(id) - p).norm() <= 0.12) expected.push_back(id);
  }
  EXPECT_FALSE(expected.empty());
  EXPECT_EQ(f.covered(q), expected);
  TAUEX_EXPECT_ERROR(ToolCoverage(model, scene.X_WB, g, 0.0), ErrorCode::kInvalidParameter,
                     "tool_radius");
}

TEST(SensorCoverage, SeesCellsInFrontOfTheSensorAndNothingBehindAWall) {
  const io::Catalog cat = io::Catalog::load(testing::scenesDir());
  const auto model = cat.robot("arm6");
  const auto& four = *cat.scene("four_spheres").scene;
  const VecX q = model->home();
  geometry::Scene empty = four;
  empty.obstacles.clear();
  const Pose X_WS = four.X_WB * robot::sensorPose(*model, q);
  const Vec3 ahead =
      X_WS.translation() + 0.5 * model->sensor().max_range * (X_WS.linear() * Vec3::UnitZ());
  auto g = std::make_shared<GoalRegion>(
      box(ahead - Vec3(0.05, 0.05, 0.05), ahead + Vec3(0.05, 0.05, 0.05)), 0.04);
  auto caster = std::make_shared<sensor::SceneRayCaster>(empty);
  const SensorCoverage f(std::make_shared<sensor::RangeSensor>(model, caster, four.X_WB), g);
  const auto seen = f.covered(q);
  EXPECT_FALSE(seen.empty());
  EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end()));
  // A wall across the view halfway to the goal box hides it.
  geometry::Scene walled = empty;
  geometry::Obstacle wall;
  wall.type = geometry::ShapeType::kBox;
  wall.X_WO = Pose::Identity();
  wall.X_WO.linear() = X_WS.linear();
  // Centred off the line of sight, so that no ray meets the diagonal of the tessellated face.
  wall.X_WO.translation() = X_WS.translation() + 0.5 * (ahead - X_WS.translation()) +
                            X_WS.linear() * Vec3(0.137, 0.071, 0.0);
  wall.size = Vec3(2.0, 2.0, 0.02);
  walled.obstacles.push_back(wall);
  auto caster2 = std::make_shared<sensor::SceneRayCaster>(walled);
  const SensorCoverage f2(std::make_shared<sensor::RangeSensor>(model, caster2, four.X_WB), g);
  const auto seen2 = f2.covered(q);
  EXPECT_TRUE(seen2.empty()) << seen2.size() << " of " << seen.size() << " range "
                             << model->sensor().max_range << " first "
                             << (seen2.empty()
                                     ? 0.0
                                     : (g->cellCenter(seen2[0]) - X_WS.translation()).norm());
}

TEST(SensorCoverage, MarkedCellsAreTheSortedDistinctSamples) {
  // E1 at 4 cm, from random configurations: the same cells with and without marking.
  const io::Catalog cat = io::Catalog::load(testing::scenesDir());
  const auto model = cat.robot("arm6");
  const auto& e1 = *cat.scene("E1").scene;
  auto g = std::make_shared<GoalRegion>(e1.coverage_goal, 0.04);
  auto caster = std::make_shared<sensor::SceneRayCaster>(e1);
  const SensorCoverage f(std::make_shared<sensor::RangeSensor>(model, caster, e1.X_WB), g);
  Rng rng(2);
  std::size_t cells = 0;
  for (int i = 0; i < 40; ++i) {
    VecX q(model->dof());
    for (int j = 0; j < model->dof(); ++j) {
      q[j] = rng.uniform(model->lowerLimits()[j], model->upperLimits()[j]);
    }
    SensorCoverage::setMarkedCells(false);
    const auto reference = f.covered(q);
    SensorCoverage::setMarkedCells(true);
    EXPECT_EQ(f.covered(q), reference) << i;
    cells += reference.size();
  }
  EXPECT_GT(cells, 1000u);
}

}  // namespace
}  // namespace tauex::coverage
