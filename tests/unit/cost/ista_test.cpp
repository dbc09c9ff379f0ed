#include "tauex/cost/ista.hpp"

#include <gtest/gtest.h>

#include "tauex/core/random.hpp"
#include "tauex/cost/factory.hpp"
#include "tauex/io/robot_io.hpp"
#include "tauex/trajectory/quintic.hpp"
#include "testing/matchers.hpp"

namespace tauex::cost {
namespace {

class IstaTest : public ::testing::Test {
 protected:
  std::shared_ptr<const robot::RobotModel> model_ = std::make_shared<const robot::RobotModel>(
      io::loadRobot(testing::scenesDir() + "/robots/arm6.json"));
  robot::Rnea rnea_{*model_};
  IstaCost ista_{model_};

  VecX randomConfiguration(Rng& rng) const {
    VecX q(model_->dof());
    for (int i = 0; i < model_->dof(); ++i) {
      q[i] = rng.uniform(model_->lowerLimits()[i], model_->upperLimits()[i]);
    }
    return q;
  }
};

TEST_F(IstaTest, ZeroLengthEdgeCostsTheGravityHold) {
  Rng rng(1);
  for (int trial = 0; trial < 20; ++trial) {
    const VecX q = randomConfiguration(rng);
    const double g2 = rnea_.gravity(q).squaredNorm();
    EXPECT_NEAR(ista_.edgeCost(q, q), 0.4 * g2, 1e-12 * (1.0 + g2));
  }
}

TEST_F(IstaTest, AsymmetryIsTheGravityDifference) {
  Rng rng(2);
  for (int trial = 0; trial < 50; ++trial) {
    const VecX a = randomConfiguration(rng), b = randomConfiguration(rng);
    const double diff = ista_.edgeCost(a, b) - ista_.edgeCost(b, a);
    const double expected = 0.1 * (rnea_.gravity(a).squaredNorm() - rnea_.gravity(b).squaredNorm());
    EXPECT_NEAR(diff, expected, 1e-9 * (1.0 + std::abs(expected)));
  }
  EXPECT_FALSE(ista_.symmetric());
}

TEST_F(IstaTest, MatchesTheDefinitionThroughTheQuinticTrajectory) {
  Rng rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    const VecX a = randomConfiguration(rng), b = randomConfiguration(rng);
    const trajectory::QuinticTrajectory traj(a, b, 0.4);
    double expected = 0.0;
    for (int i = 0; i <= 3; ++i) {
      VecX q, qd, qdd;
      traj.evaluate(0.1 * i, q, qd, qdd);
      expected += rnea_.inverseDynamics(q, qd, qdd).squaredNorm() * 0.1;
    }
    EXPECT_NEAR(ista_.edgeCost(a, b), expected, 1e-10 * expected);
  }
}

TEST_F(IstaTest, PathCostIsAdditive) {
  Rng rng(4);
  std::vector<VecX> path;
  for (int k = 0; k < 5; ++k) path.push_back(randomConfiguration(rng));
  IstaOptions options;
  options.epsilon = 0.25;
  const IstaCost with_eps(model_, options);
  double sum = 0.0;
  for (std::size_t k = 1; k < path.size(); ++k) sum += ista_.edgeCost(path[k - 1], path[k]);
  EXPECT_NEAR(pathCost(ista_, path), sum, 1e-12 * sum);
  EXPECT_NEAR(pathCost(with_eps, path), sum + 0.25, 1e-12 * sum);
  EXPECT_DOUBLE_EQ(pathCost(with_eps, {path[0]}), 0.25);
  // Splitting the path at an intermediate vertex adds its two parts.
  const std::vector<VecX> head(path.begin(), path.begin() + 3), tail(path.begin() + 2, path.end());
  EXPECT_NEAR(pathCost(ista_, head) + pathCost(ista_, tail), pathCost(ista_, path), 1e-12 * sum);
}

TEST_F(IstaTest, BadOptionsAreRejected) {
  IstaOptions options;
  options.samples = 1;
  TAUEX_EXPECT_ERROR(IstaCost(model_, options), ErrorCode::kInvalidParameter, "m");
  options = IstaOptions{};
  options.dt = 0.0;
  TAUEX_EXPECT_ERROR(IstaCost(model_, options), ErrorCode::kInvalidParameter, "dt");
}

}  // namespace
}  // namespace tauex::cost
