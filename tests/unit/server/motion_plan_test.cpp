#include "plan/motion_plan.hpp"

#include <gtest/gtest.h>

#include "tauex/core/random.hpp"
#include "tauex/geometry/collision.hpp"
#include "tauex/io/catalog.hpp"
#include "tauex/planning/scene_validity_checker.hpp"
#include "testing/matchers.hpp"

namespace tauex::server {
namespace {

VecX fromJson(const nlohmann::json& j) {
  const std::vector<double> v = j.get<std::vector<double>>();
  return Eigen::Map<const VecX>(v.data(), static_cast<Eigen::Index>(v.size()));
}

class MotionPlanTest : public ::testing::Test {
 protected:
  io::Catalog catalog_ = io::Catalog::load(tauex::testing::scenesDir());
  std::shared_ptr<const robot::RobotModel> robot_ = catalog_.robot("arm6");
  std::shared_ptr<const geometry::Scene> scene_ = catalog_.scene("four_spheres").scene;

  MotionPlanQuery query(const std::string& cost = "ista") {
    MotionPlanQuery q = makeMotionPlanQuery(robot_, scene_, "rrt_star", cost);
    q.params.setNumber("iterations", 150);
    q.seed = 5;
    return q;
  }

  /// A configuration within the joint limits that collides with the scene, drawn from a seed.
  VecX collidingConfiguration() {
    const geometry::SceneCollision collision(robot_, scene_);
    Rng rng(11);
    for (int attempt = 0; attempt < 100000; ++attempt) {
      VecX q(robot_->dof());
      for (int i = 0; i < robot_->dof(); ++i) {
        q[i] = rng.uniform(robot_->lowerLimits()[i], robot_->upperLimits()[i]);
      }
      if (collision.inCollision(q)) return q;
    }
    ADD_FAILURE() << "no colliding configuration found";
    return VecX::Zero(robot_->dof());
  }
};

// The plan of `q` as the API answers it.
nlohmann::json planJson(const MotionPlanQuery& q, const CancelToken* cancel = nullptr) {
  return motionPlanJson(q, planMotion(q, cancel));
}

TEST_F(MotionPlanTest, AnswersWithTheKeysOfTauexPlanAndIsDeterministic) {
  const nlohmann::json a = planJson(query());
  const nlohmann::json b = planJson(query());
  for (const char* key :
       {"found", "status", "planner", "cost", "robot", "scene", "seed", "start", "goal",
        "iterations", "planning_time_s", "tree_size", "speed", "path", "ista", "ed", "energy"}) {
    EXPECT_TRUE(a.contains(key)) << key;
  }
  EXPECT_EQ(a.at("robot"), "arm6");
  EXPECT_EQ(a.at("scene"), "four_spheres");
  EXPECT_EQ(a.at("iterations"), b.at("iterations"));
  EXPECT_EQ(a.at("path"), b.at("path"));
  EXPECT_EQ(a.at("start"), b.at("start"));
  EXPECT_EQ(a.at("ista"), b.at("ista"));
}

TEST_F(MotionPlanTest, APathIsValidScoredTwiceAndExecuted) {
  MotionPlanQuery q = query();
  q.params.setNumber("iterations", 400);
  const nlohmann::json r = planJson(q);
  ASSERT_TRUE(r.at("found").get<bool>()) << r.dump();
  const nlohmann::json& path = r.at("path");
  ASSERT_GE(path.size(), 2u);
  EXPECT_EQ(path.front(), r.at("start"));
  const VecX goal = fromJson(r.at("goal"));
  EXPECT_LE((fromJson(path.back()) - goal).norm(), q.params.getDouble("goal_radius") + 1e-12);
  // ED is the joint-space length; the planner minimised ISTA, which it reports as its cost.
  const planning::SceneValidityChecker checker(robot_, scene_);
  double length = 0.0;
  for (std::size_t k = 0; k < path.size(); ++k) {
    EXPECT_TRUE(checker.isValid(fromJson(path[k]))) << k;
    if (k > 0) length += (fromJson(path[k]) - fromJson(path[k - 1])).norm();
  }
  EXPECT_NEAR(r.at("ed").get<double>(), length, 1e-9);
  EXPECT_DOUBLE_EQ(r.at("planner_cost").get<double>(), r.at("ista").get<double>());
  EXPECT_GT(r.at("energy").get<double>(), 0.0);
  EXPECT_GT(r.at("duration_s").get<double>(), 0.0);
}

TEST_F(MotionPlanTest, GivenStartAndGoalAreKeptAndChecked) {
  MotionPlanQuery q = query("ed");
  const nlohmann::json drawn = planJson(q);
  q.start = fromJson(drawn.at("start"));
  q.goal = fromJson(drawn.at("goal"));
  const nlohmann::json given = planJson(q);
  EXPECT_EQ(given.at("start"), drawn.at("start"));
  EXPECT_EQ(given.at("goal"), drawn.at("goal"));
  EXPECT_EQ(given.at("path"), drawn.at("path"));

  MotionPlanQuery colliding = query();
  colliding.start = collidingConfiguration();
  TAUEX_EXPECT_ERROR(planMotion(colliding), ErrorCode::kInvalidScenario, "start");
  try {
    planMotion(colliding);
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.detail()).find("in collision"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.detail()).find("link"), std::string::npos) << e.what();
  }
  MotionPlanQuery outside = query();
  outside.goal = robot_->upperLimits() + VecX::Constant(robot_->dof(), 0.1);
  TAUEX_EXPECT_ERROR(planMotion(outside), ErrorCode::kInvalidScenario, "goal");
}

TEST_F(MotionPlanTest, ACanceledQueryEndsWithoutAPath) {
  CancelToken cancel;
  cancel.cancel();
  const nlohmann::json r = planJson(query(), &cancel);
  EXPECT_FALSE(r.at("found").get<bool>());
  EXPECT_EQ(r.at("status"), "canceled");
  EXPECT_TRUE(r.at("path").empty());
  EXPECT_TRUE(r.at("energy").is_null());
}

}  // namespace
}  // namespace tauex::server
