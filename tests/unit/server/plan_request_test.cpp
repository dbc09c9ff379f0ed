#include "api/plan_request.hpp"

#include <gtest/gtest.h>

#include "temp_dir.hpp"
#include "testing/matchers.hpp"

namespace tauex::server {
namespace {

class PlanRequestTest : public ::testing::Test {
 protected:
  tauex::testing::TempDir dir_;
  Store store_{dir_.str()};
  SceneLibrary library_{tauex::testing::scenesDir(), store_};

  MotionPlanQuery parse(const std::string& text, long long cap = 5000) {
    return planQueryFromJson(nlohmann::json::parse(text), library_, cap);
  }
};

TEST_F(PlanRequestTest, FillsTheDefaultsOfTauexPlan) {
  const MotionPlanQuery q = parse(R"({"scene": "four_spheres"})");
  EXPECT_EQ(q.robot->id(), "arm6");
  EXPECT_EQ(q.scene->id, "four_spheres");
  EXPECT_EQ(q.planner, "rrt_star");
  EXPECT_EQ(q.cost, "ista");
  EXPECT_EQ(q.params.getInt("iterations"), 3000);
  EXPECT_DOUBLE_EQ(q.params.getDouble("step"), 1.0);
  EXPECT_DOUBLE_EQ(q.params.getDouble("goal_radius"), 0.2);
  EXPECT_EQ(q.seed, 1u);
  EXPECT_DOUBLE_EQ(q.speed, 0.8);
  EXPECT_FALSE(q.start.has_value());
  EXPECT_FALSE(q.goal.has_value());
}

TEST_F(PlanRequestTest, ReadsEveryField) {
  const MotionPlanQuery q = parse(R"({"scene": "E1", "robot": "arm6", "planner": "prm",
      "cost": "ed", "start": [0, 0, 0, 0, 0, 0], "goal": [0.5, -0.2, 0.1, 0, 0.3, 0],
      "iterations": 200, "step": 0.5, "goal_radius": 0.1, "time_limit": 2,
      "params": {"neighbors": 7}, "seed": 9, "speed": 1.2})");
  EXPECT_EQ(q.planner, "prm");
  EXPECT_EQ(q.cost, "ed");
  EXPECT_EQ(q.params.getInt("iterations"), 200);
  EXPECT_DOUBLE_EQ(q.params.getDouble("step"), 0.5);
  EXPECT_DOUBLE_EQ(q.params.getDouble("goal_radius"), 0.1);
  EXPECT_DOUBLE_EQ(q.params.getDouble("time_limit"), 2.0);
  EXPECT_EQ(q.params.getInt("neighbors"), 7);
  EXPECT_EQ(q.seed, 9u);
  EXPECT_DOUBLE_EQ(q.speed, 1.2);
  ASSERT_TRUE(q.goal.has_value());
  EXPECT_DOUBLE_EQ((*q.goal)[1], -0.2);
}

TEST_F(PlanRequestTest, BadFieldsAreNamed) {
  TAUEX_EXPECT_ERROR(parse(R"({"planner": "rrt"})"), ErrorCode::kInvalidScenario, "scene");
  TAUEX_EXPECT_ERROR(parse(R"({"scene": "E9"})"), ErrorCode::kUnknownScene, "");
  TAUEX_EXPECT_ERROR(parse(R"({"scene": "E1", "robot": "r2d2"})"), ErrorCode::kUnknownRobot, "");
  TAUEX_EXPECT_ERROR(parse(R"({"scene": "E1", "iteration": 5})"), ErrorCode::kInvalidScenario,
                     "iteration");
  TAUEX_EXPECT_ERROR(parse(R"({"scene": "E1", "planner": "astar"})"), ErrorCode::kUnknownAlgorithm,
                     "planner");
  TAUEX_EXPECT_ERROR(parse(R"({"scene": "E1", "cost": "energy"})"), ErrorCode::kUnknownAlgorithm,
                     "cost");
  TAUEX_EXPECT_ERROR(parse(R"({"scene": "E1", "start": [0, 0, 0]})"), ErrorCode::kInvalidScenario,
                     "start");
  TAUEX_EXPECT_ERROR(parse(R"({"scene": "E1", "goal": [0, 0, 0, 0, 0, 99]})"),
                     ErrorCode::kInvalidScenario, "goal");
  TAUEX_EXPECT_ERROR(parse(R"({"scene": "E1", "start": "home"})"), ErrorCode::kInvalidScenario,
                     "start");
  TAUEX_EXPECT_ERROR(parse(R"({"scene": "E1", "iterations": 2.5})"), ErrorCode::kInvalidParameter,
                     "iterations");
  TAUEX_EXPECT_ERROR(parse(R"({"scene": "E1", "step": -1})"), ErrorCode::kInvalidParameter, "step");
  TAUEX_EXPECT_ERROR(parse(R"({"scene": "E1", "params": {"rewire": 2}})"),
                     ErrorCode::kInvalidParameter, "params.rewire");
  TAUEX_EXPECT_ERROR(parse(R"({"scene": "E1", "iterations": 10, "params": {"iterations": 20}})"),
                     ErrorCode::kInvalidScenario, "iterations");
  TAUEX_EXPECT_ERROR(parse(R"({"scene": "E1", "speed": 0})"), ErrorCode::kInvalidScenario, "speed");
  TAUEX_EXPECT_ERROR(parse(R"({"scene": "E1", "seed": -3})"), ErrorCode::kInvalidScenario, "seed");
  TAUEX_EXPECT_ERROR(parse(R"([1, 2])"), ErrorCode::kInvalidScenario, "");
}

TEST_F(PlanRequestTest, TheServerCapsIterations) {
  EXPECT_EQ(parse(R"({"scene": "E1", "iterations": 5000})", 5000).params.getInt("iterations"),
            5000);
  TAUEX_EXPECT_ERROR(parse(R"({"scene": "E1", "iterations": 5001})", 5000),
                     ErrorCode::kInvalidParameter, "iterations");
  // The default (3000) is over a smaller cap too: the cap is a limit, not a default.
  TAUEX_EXPECT_ERROR(parse(R"({"scene": "E1"})", 100), ErrorCode::kInvalidParameter, "iterations");
}

}  // namespace
}  // namespace tauex::server
