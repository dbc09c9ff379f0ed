#include "tauex/experiments/illustrations.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "tauex/io/catalog.hpp"
#include "testing/matchers.hpp"

namespace tauex::experiments {
namespace {

TEST(Illustrations, TwoDimensionalRunsAreDeterministicAndStartAtTheStart) {
  const io::Catalog catalog = io::Catalog::load(testing::scenesDir());
  const io::SceneEntry& entry = catalog.scene("four_spheres");
  const auto model = catalog.robot(entry.scene->robot);
  geometry::Scene scene = *entry.scene;
  io::checkSceneForRobot(scene, *model);
  const auto scene_ptr = std::make_shared<const geometry::Scene>(std::move(scene));
  IllustrationOptions o;
  o.iterations = {200};
  o.obstacle_grid = 12;
  o.threads = 1;
  const IllustrationResult a = runIllustrations(model, scene_ptr, o);
  o.threads = 2;
  const IllustrationResult b = runIllustrations(model, scene_ptr, o);
  ASSERT_EQ(a.scenarios.size(), 2u);
  EXPECT_EQ(a.scenarios[0].joint_names[0], "shoulder_abduction");
  EXPECT_EQ(a.scenarios[0].joint_names[1], "shoulder_flexion");
  EXPECT_EQ(a.scenarios[1].joint_names[1], "elbow_flexion");
  // the shoulder plane of four_spheres has obstacles, the lowering scene none
  EXPECT_FALSE(a.scenarios[0].blocked.empty());
  ASSERT_EQ(a.runs.size(), 4u);
  for (std::size_t i = 0; i < a.runs.size(); ++i) {
    const IllustrationRun& r = a.runs[i];
    EXPECT_EQ(r.found, b.runs[i].found);
    EXPECT_EQ(r.tree_edges.size(), b.runs[i].tree_edges.size());
    EXPECT_FALSE(r.tree_edges.empty());
    if (!r.found) continue;
    const IllustrationScenario& sc = r.scenario == "shoulder" ? a.scenarios[0] : a.scenarios[1];
    EXPECT_EQ(r.path.front(), sc.start);
    EXPECT_LE(std::hypot(r.path.back()[0] - sc.goal[0], r.path.back()[1] - sc.goal[1]), 0.2 + 1e-9);
    EXPECT_EQ(r.ista, b.runs[i].ista);
    EXPECT_EQ(r.ed, b.runs[i].ed);
    EXPECT_EQ(r.energy, b.runs[i].energy);
    EXPECT_EQ(r.admissible, b.runs[i].admissible);
    EXPECT_GT(r.energy, 0);
    // ED of a path is at least the straight-line distance to its end
    EXPECT_GE(r.ed + 1e-12,
              std::hypot(r.path.back()[0] - sc.start[0], r.path.back()[1] - sc.start[1]));
  }
  IllustrationOptions bad;
  bad.iterations.clear();
  TAUEX_EXPECT_ERROR(runIllustrations(model, scene_ptr, bad), ErrorCode::kInvalidArgument,
                     "iterations");
}

}  // namespace
}  // namespace tauex::experiments
