#include "tauex/planning/prm.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "tauex/core/random.hpp"

namespace tauex::planning {
namespace {

// [-1, 1]² with a wall at |x| < 0.05 leaving a gap |y| < 0.15.
class GapChecker final : public ValidityChecker {
 public:
  GapChecker() { setResolution(0.005); }
  bool isValid(const VecX& q) const override {
    if ((q.array().abs() > 1.0).any()) return false;
    return !(std::abs(q[0]) < 0.05 && std::abs(q[1]) >= 0.15);
  }
};

// Climbing in q[1] costs three times as much as descending.
class ClimbCost final : public cost::EdgeCost {
 public:
  std::string name() const override { return "climb"; }
  double edgeCost(const VecX& a, const VecX& b) const override {
    return (b - a).norm() + 2.0 * std::max(0.0, b[1] - a[1]);
  }
  bool symmetric() const override { return false; }
};

PlannerSettings prmSettings() {
  PlannerSettings s;
  s.iterations = 600;
  s.goal_radius = 0.0;
  s.neighbors = 10;
  s.stop_at_first = false;
  return s;
}

TEST(PrmTest, DirectedEdgesGiveDirectionDependentCosts) {
  auto checker = std::make_shared<GapChecker>();
  auto cost = std::make_shared<ClimbCost>();
  const Eigen::Vector2d low(-0.8, -0.8), high(0.8, 0.8);
  Prm up(checker, cost, VecX::Constant(2, -1), VecX::Constant(2, 1), prmSettings());
  Prm down(checker, cost, VecX::Constant(2, -1), VecX::Constant(2, 1), prmSettings());
  Rng rng_up(4), rng_down(4);
  const PlanResult a = up.solve(low, high, rng_up);
  const PlanResult b = down.solve(high, low, rng_down);
  ASSERT_EQ(a.status, PlanStatus::kSolved);
  ASSERT_EQ(b.status, PlanStatus::kSolved);
  for (const PlanResult* r : {&a, &b}) {
    double sum = cost->initialCost();
    for (std::size_t i = 1; i < r->path.size(); ++i) {
      EXPECT_TRUE(checker->isMotionValid(r->path[i - 1], r->path[i]));
      sum += cost->edgeCost(r->path[i - 1], r->path[i]);
    }
    EXPECT_NEAR(sum, r->cost, 1e-9);
  }
  // Climbing 1.6 costs at least 3.2 more than the length; descending does not.
  EXPECT_GT(a.cost, b.cost + 3.0);
}

TEST(PrmTest, StopsWhenConnected) {
  auto checker = std::make_shared<GapChecker>();
  auto cost = std::make_shared<cost::EuclideanCost>();
  PlannerSettings s = prmSettings();
  s.iterations = 5000;
  s.stop_at_first = true;
  Prm prm(checker, cost, VecX::Constant(2, -1), VecX::Constant(2, 1), s);
  Rng rng(9);
  const PlanResult r = prm.solve(Eigen::Vector2d(-0.5, 0.5), Eigen::Vector2d(0.5, 0.5), rng);
  ASSERT_EQ(r.status, PlanStatus::kSolved);
  EXPECT_LT(r.iterations, 5000);
  EXPECT_EQ(r.tree_size, prm.milestones().size());
}

// The gap checker plus a closed ring around (0.6, 0.6): the goal inside it is valid but cut off.
class RingChecker final : public ValidityChecker {
 public:
  RingChecker() { setResolution(0.005); }
  bool isValid(const VecX& q) const override {
    if (!gap_.isValid(q)) return false;
    const double r = (q - Eigen::Vector2d(0.6, 0.6)).norm();
    return !(r > 0.2 && r < 0.3);
  }

 private:
  GapChecker gap_;
};

TEST(PrmTest, EnclosedGoalHasNoPath) {
  PlannerSettings s = prmSettings();
  s.iterations = 300;
  Prm prm(std::make_shared<RingChecker>(), std::make_shared<cost::EuclideanCost>(),
          VecX::Constant(2, -1), VecX::Constant(2, 1), s);
  Rng rng(1);
  const PlanResult r = prm.solve(Eigen::Vector2d(-0.5, -0.5), Eigen::Vector2d(0.6, 0.6), rng);
  EXPECT_EQ(r.status, PlanStatus::kNoPath);
  EXPECT_EQ(r.iterations, 300);
  EXPECT_TRUE(r.path.empty());
}

}  // namespace
}  // namespace tauex::planning
