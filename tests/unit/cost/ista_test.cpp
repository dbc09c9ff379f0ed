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

TEST_F(IstaTest, StaticPartIsTheGravityAtTheSamePoints) {
  Rng rng(4);
  for (int trial = 0; trial < 20; ++trial) {
    const VecX a = randomConfiguration(rng), b = randomConfiguration(rng);
    // Zero-length edge: nothing moves, so the static part is the whole cost.
    EXPECT_NEAR(ista_.staticEdgeCost(a, a), ista_.edgeCost(a, a), 1e-12 * ista_.edgeCost(a, a));
    const trajectory::QuinticTrajectory traj(a, b, 0.4);
    double expected = 0.0;
    for (int i = 0; i <= 3; ++i) {
      VecX q, qd, qdd;
      traj.evaluate(0.1 * i, q, qd, qdd);
      expected += rnea_.gravity(q).squaredNorm() * 0.1;
    }
    EXPECT_NEAR(ista_.staticEdgeCost(a, b), expected, 1e-10 * (1.0 + expected));
    // The static part is not symmetric either: the first sample sits on the edge's start.
    EXPECT_NEAR(ista_.staticEdgeCost(a, b) - ista_.staticEdgeCost(b, a),
                0.1 * (rnea_.gravity(a).squaredNorm() - rnea_.gravity(b).squaredNorm()),
                1e-9 * (1.0 + expected));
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

TEST_F(IstaTest, EndpointTermGivesTheReverseEdgeFromTheForwardOne) {
  ASSERT_TRUE(ista_.hasEndpointTerm());
  Rng rng(5);
  for (int trial = 0; trial < 200; ++trial) {
    const VecX a = randomConfiguration(rng), b = randomConfiguration(rng);
    const double h_a = ista_.endpointTerm(a), h_b = ista_.endpointTerm(b);
    EXPECT_NEAR(h_a, 0.1 * rnea_.gravity(a).squaredNorm(), 1e-12 * (1.0 + h_a));
    const double forward = ista_.edgeCost(a, b), reverse = ista_.edgeCost(b, a);
    // c(b→a) = c(a→b) + h(b) − h(a), against the direct evaluation.
    EXPECT_NEAR(forward + h_b - h_a, reverse, 1e-9 * reverse);
    // h(a) is a lower bound of every edge leaving a.
    EXPECT_LE(h_a, forward);
    // Supplying h(a) gives the same edge cost with one inverse-dynamics call fewer.
    EXPECT_NEAR(ista_.edgeCostFromTerm(a, h_a, b), forward, 1e-14 * forward);
    EXPECT_NEAR(ista_.edgeCostFromTerm(b, h_b, a), reverse, 1e-14 * reverse);
  }
  // Also for short edges and other sample counts, including m = 2 (the edge is h(a) alone).
  for (int m : {2, 3, 7}) {
    IstaOptions options;
    options.samples = m;
    options.dt = 0.05;
    const IstaCost c(model_, options);
    for (int trial = 0; trial < 20; ++trial) {
      const VecX a = randomConfiguration(rng);
      const VecX b = a + 0.01 * (randomConfiguration(rng) - a);
      const double h_a = c.endpointTerm(a), h_b = c.endpointTerm(b);
      EXPECT_NEAR(c.edgeCost(a, b) + h_b - h_a, c.edgeCost(b, a), 1e-9 * c.edgeCost(b, a));
      EXPECT_NEAR(c.edgeCostFromTerm(a, h_a, b), c.edgeCost(a, b), 1e-14 * c.edgeCost(a, b));
      if (m == 2) {
        EXPECT_NEAR(c.edgeCost(a, b), h_a, 1e-14 * h_a);
      }
    }
  }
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
