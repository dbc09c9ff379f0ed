#include "tauex/coverage/coverage_planner.hpp"

#include <algorithm>
#include <iostream>
#include <iterator>

#include <gtest/gtest.h>

#include "tauex/cost/factory.hpp"
#include "tauex/coverage/algorithms.hpp"
#include "tauex/coverage/coverage_run.hpp"
#include "tauex/io/catalog.hpp"
#include "tauex/planning/scene_validity_checker.hpp"
#include "testing/coverage_helpers.hpp"
#include "testing/matchers.hpp"

namespace tauex::coverage {
namespace {

struct Fixture {
  CoverageProblem problem;
  std::shared_ptr<const planning::SceneValidityChecker> checker;
  std::shared_ptr<planning::SceneValidityChecker> fine;  // resolution 0.005 rad
};

Fixture makeProblem(const std::string& scene_id, const std::string& cost_name,
                    const geometry::Aabb* goal_box = nullptr) {
  static const io::Catalog cat = io::Catalog::load(testing::scenesDir());
  const auto model = cat.robot("arm6");
  const auto scene = cat.scene(scene_id).scene;
  Fixture fx;
  fx.checker = std::make_shared<planning::SceneValidityChecker>(model, scene);
  fx.fine = std::make_shared<planning::SceneValidityChecker>(model, scene);
  fx.fine->setResolution(0.005);
  CoverageProblem& p = fx.problem;
  p.checker = fx.checker;
  p.cost = cost::makeCost(cost_name, model);
  p.goal = std::make_shared<GoalRegion>(goal_box ? *goal_box : scene->coverage_goal, 0.04);
  auto caster = std::make_shared<sensor::SceneRayCaster>(*scene);
  p.coverage = std::make_shared<SensorCoverage>(
      std::make_shared<sensor::RangeSensor>(model, caster, scene->X_WB), p.goal);
  p.coverable = p.goal->coverableCells(*scene);
  p.lower = model->lowerLimits();
  p.upper = model->upperLimits();
  p.q_init =
      Eigen::Map<const VecX>(scene->start.data(), static_cast<Eigen::Index>(scene->start.size()));
  return fx;
}

CoverageSettings smallSettings() {
  CoverageSettings s;
  s.K = 250;
  s.K_prime = 150;
  s.step = 0.5;
  s.coverage_target = 0.5;
  return s;
}

// Continuous (consecutive configurations at most one step apart), collision-free when
// re-checked at a finer resolution, starting at q_init, and covering the target when F is
// recomputed from the path's configurations.
void expectValidCoveragePath(const Fixture& fx, const CoverageSettings& s,
                             const CoverageResult& r) {
  ASSERT_TRUE(r.success) << r.message;
  ASSERT_FALSE(r.path.empty());
  EXPECT_TRUE(r.path.front().isApprox(fx.problem.q_init, 0));
  for (std::size_t k = 1; k < r.path.size(); ++k) {
    EXPECT_LE((r.path[k] - r.path[k - 1]).norm(), s.step + 1e-9) << "edge " << k;
    EXPECT_TRUE(fx.fine->isMotionValid(r.path[k - 1], r.path[k])) << "edge " << k;
  }
  const auto covered = testing::pathCoverage(*fx.problem.coverage, r.path);
  std::vector<ElementId> in;
  std::set_intersection(covered.begin(), covered.end(), fx.problem.coverable.begin(),
                        fx.problem.coverable.end(), std::back_inserter(in));
  EXPECT_GE(static_cast<double>(in.size()),
            s.coverage_target * static_cast<double>(fx.problem.coverable.size()) - 1e-9);
  EXPECT_GE(in.size(), r.covered_cells);
}

TEST(CoverageRuns, BothAlgorithmsGiveValidPathsAndAlgorithm2IsCheaper) {
  for (const char* c : {"ed", "ista"}) {
    const Fixture fx = makeProblem("four_spheres", c);
    const CoverageSettings s = smallSettings();
    Rng rng1(7), rng2(7);
    const CoverageResult r1 = coverRrt(fx.problem, s, rng1);
    const CoverageResult r2 = coverOptimal(fx.problem, s, rng2);
    expectValidCoveragePath(fx, s, r1);
    expectValidCoveragePath(fx, s, r2);
    EXPECT_EQ(r1.tree_size, r2.tree_size);  // the same tree
    EXPECT_LT(r2.set_size, r1.set_size);
    EXPECT_LT(r2.path_cost, r1.path_cost) << c;
    EXPECT_NEAR(r2.path_cost, r2.tsp_cost + fx.problem.cost->initialCost(),
                1e-6 * (1 + r2.tsp_cost));
    std::cout << "[ cost " << c << " ] Algorithm 2 / Algorithm 1 = " << r2.path_cost / r1.path_cost
              << " (|A| = " << r2.set_size << ", tree " << r1.tree_size << ", "
              << tspMethodName(r2.tsp_method.value()) << ")\n";
  }
}

TEST(CoverageRuns, SameSeedSamePath) {
  const Fixture fx = makeProblem("four_spheres", "ed");
  CoverageSettings s = smallSettings();
  s.K = 120;
  s.K_prime = 60;
  s.coverage_target = 0.2;
  Rng a(3), b(3);
  const CoverageResult r1 = coverOptimal(fx.problem, s, a);
  const CoverageResult r2 = coverOptimal(fx.problem, s, b);
  ASSERT_TRUE(r1.success) << r1.message;
  ASSERT_EQ(r1.path.size(), r2.path.size());
  for (std::size_t k = 0; k < r1.path.size(); ++k) EXPECT_EQ(r1.path[k], r2.path[k]);
}

TEST(CoverageRuns, UncoverableGoalReportsWhatWasLeft) {
  // Out of reach: a box in the far corner of the workspace, behind the robot's range.
  geometry::Aabb far;
  far.min = Vec3(-1.2, -1.2, 0.0);
  far.max = Vec3(-1.0, -1.0, 0.2);
  const Fixture fx = makeProblem("four_spheres", "ed", &far);
  CoverageSettings s = smallSettings();
  s.K = 60;
  s.coverage_target = 1.0;
  Rng rng(1);
  const CoverageResult r = coverOptimal(fx.problem, s, rng);
  EXPECT_FALSE(r.success);
  EXPECT_TRUE(r.path.empty());
  EXPECT_NE(r.message.find("stayed uncovered"), std::string::npos) << r.message;
  EXPECT_LT(r.tree_covered_cells, r.coverable_cells);

  // Inside an obstacle: nothing coverable.
  const auto& ob = io::Catalog::load(testing::scenesDir()).scene("four_spheres").scene->obstacles;
  ASSERT_FALSE(ob.empty());
  const Vec3 c = ob.front().X_WO.translation();
  geometry::Aabb inside;
  inside.min = c - Vec3(0.02, 0.02, 0.02);
  inside.max = c + Vec3(0.02, 0.02, 0.02);
  const Fixture fx2 = makeProblem("four_spheres", "ed", &inside);
  Rng rng2(1);
  const CoverageResult r2 = coverRrt(fx2.problem, s, rng2);
  EXPECT_FALSE(r2.success);
  EXPECT_NE(r2.message.find("no coverable goal cell"), std::string::npos) << r2.message;
}

TEST(CoverageAlgorithms, RegistryDeclaresBothWithDefaults) {
  const auto& all = coverageAlgorithms();
  const AlgorithmInfo& opt = findAlgorithm(all, "cover_optimal", "coverage");
  EXPECT_EQ(findAlgorithm(all, "cover_rrt", "coverage").kind, "coverage");
  const CoverageSettings s = coverageSettings(ParamSet(opt.params));
  EXPECT_EQ(s.K, 300);
  EXPECT_EQ(s.K_prime, 200);
  EXPECT_DOUBLE_EQ(s.coverage_target, 1.0);
}

TEST(CoverageRuns, BadSettingsNameTheParameter) {
  const Fixture fx = makeProblem("four_spheres", "ed");
  CoverageSettings s = smallSettings();
  s.coverage_target = 1.5;
  Rng rng(1);
  TAUEX_EXPECT_ERROR(coverRrt(fx.problem, s, rng), ErrorCode::kInvalidParameter, "coverage_target");
}

struct VectorSink final : EventSink {
  std::vector<Event> events;
  void onEvent(const Event& e) override { events.push_back(e); }
};

TEST(CoverageRun, EventsFollowTheExplorerOrderAndMatchTheSummary) {
  static const io::Catalog cat = io::Catalog::load(testing::scenesDir());
  const AlgorithmInfo& info = findAlgorithm(coverageAlgorithms(), "cover_optimal", "coverage");
  RunRequest req;
  req.kind = "coverage";
  req.scene = "four_spheres";
  req.algorithm = "cover_optimal";
  req.params = ParamSet(info.params);
  req.params.setNumber("K", 120);
  req.params.setNumber("K_prime", 60);
  req.params.setNumber("coverage_target", 0.2);
  req.seed = 2;
  VectorSink sink;
  const CoverageRunSummary s =
      runCoverage(cat.robot("arm6"), cat.scene("four_spheres").scene, req, sink);
  ASSERT_TRUE(s.result.success) << s.result.message;
  ASSERT_GE(sink.events.size(), 3u);
  const auto* plan = std::get_if<PlanChosen>(&sink.events.front());
  ASSERT_NE(plan, nullptr);
  EXPECT_EQ(plan->path.size(), s.result.path.size());
  const auto* fin = std::get_if<Finished>(&sink.events.back());
  ASSERT_NE(fin, nullptr);
  EXPECT_EQ(fin->reason, StopReason::kCompleted);
  EXPECT_DOUBLE_EQ(fin->energy, s.energy);
  EXPECT_GT(s.energy, 0.0);
  // Covered volume never shrinks; at the end it is close to what the cover counted (sensing
  // happens at the executed configurations, which differ from the planned ones by the tracking
  // error, so a view can lose a few cells at its edge).
  double last = -1;
  for (const Event& e : sink.events) {
    if (const auto* scan = std::get_if<ScanApplied>(&e)) {
      EXPECT_GE(scan->volumes.explored, last);
      last = scan->volumes.explored;
    }
  }
  EXPECT_GE(last, 0.95 * s.covered_volume);
  EXPECT_NEAR(s.ed_length, cost::pathCost(cost::EuclideanCost(), s.result.path), 1e-12);
}

}  // namespace
}  // namespace tauex::coverage
