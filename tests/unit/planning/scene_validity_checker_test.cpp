#include "tauex/planning/scene_validity_checker.hpp"

#include <gtest/gtest.h>

#include "tauex/core/random.hpp"
#include "tauex/io/robot_io.hpp"
#include "tauex/io/scene_io.hpp"
#include "testing/matchers.hpp"

namespace tauex::planning {
namespace {

class SceneValidityCheckerTest : public ::testing::Test {
 protected:
  std::shared_ptr<const robot::RobotModel> model_ = std::make_shared<robot::RobotModel>(
      io::loadRobot(testing::scenesDir() + "/robots/arm6.json"));
  std::shared_ptr<const geometry::Scene> scene_ =
      std::make_shared<geometry::Scene>(io::loadScene(testing::scenesDir() + "/four_spheres.json"));
};

TEST_F(SceneValidityCheckerTest, JointLimitsAndCollisionBothCount) {
  const SceneValidityChecker checker(model_, scene_);
  const VecX start = Eigen::Map<const VecX>(scene_->start.data(), 6);
  EXPECT_TRUE(checker.isValid(start));
  VecX beyond = start;
  beyond[3] = model_->upperLimits()[3] + 0.01;
  EXPECT_FALSE(checker.isValid(beyond));
  Rng rng(2);
  int blocked = 0;
  for (int i = 0; i < 500; ++i) {
    VecX q(6);
    for (int j = 0; j < 6; ++j)
      q[j] = rng.uniform(model_->lowerLimits()[j], model_->upperLimits()[j]);
    EXPECT_EQ(checker.isValid(q), !checker.collision().inCollision(q));
    blocked += checker.isValid(q) ? 0 : 1;
  }
  EXPECT_GT(blocked, 0);
  EXPECT_GT(checker.stateChecks(), 500u);
}

TEST_F(SceneValidityCheckerTest, MotionCheckEqualsDenseSweep) {
  const SceneValidityChecker checker(model_, scene_);
  Rng rng(4);
  const auto random = [&] {
    VecX q(6);
    for (int j = 0; j < 6; ++j)
      q[j] = rng.uniform(model_->lowerLimits()[j], model_->upperLimits()[j]);
    return q;
  };
  int valid = 0, invalid = 0;
  for (int i = 0; i < 200; ++i) {
    const VecX a = random();
    const VecX b = a + (random() - a) * 0.3;
    // The interface's default: every state from a to b at resolution().
    const double d = (b - a).norm();
    const int n = std::max(1, static_cast<int>(std::ceil(d / checker.resolution())));
    bool dense = true;
    for (int k = 0; k <= n && dense; ++k) dense = checker.isValid(a + (b - a) * (double(k) / n));
    EXPECT_EQ(checker.isMotionValid(a, b), dense);
    (dense ? valid : invalid)++;
  }
  EXPECT_GT(valid, 10);
  EXPECT_GT(invalid, 10);
}

}  // namespace
}  // namespace tauex::planning
