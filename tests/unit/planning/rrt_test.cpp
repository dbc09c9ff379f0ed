#include "tauex/planning/rrt.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include "tauex/core/random.hpp"
#include "tauex/cost/factory.hpp"
#include "tauex/cost/ista.hpp"
#include "tauex/io/robot_io.hpp"
#include "tauex/io/scene_io.hpp"
#include "tauex/planning/scene_validity_checker.hpp"
#include "testing/matchers.hpp"

namespace tauex::planning {
namespace {

// A 2-D joint space [-1, 1]² with a wall at |x| < 0.05 that has a gap |y| < gap/2, and
// optionally a closed ring 0.2 < |q − c| < 0.3 around c = (0.6, 0.6).
class WallChecker final : public ValidityChecker {
 public:
  WallChecker(double gap, bool ring) : gap_(gap), ring_(ring) { setResolution(0.005); }
  bool isValid(const VecX& q) const override {
    if ((q.array().abs() > 1.0).any()) return false;
    if (std::abs(q[0]) < 0.05 && std::abs(q[1]) >= 0.5 * gap_) return false;
    if (ring_) {
      const double r = (q - Eigen::Vector2d(0.6, 0.6)).norm();
      if (r > 0.2 && r < 0.3) return false;
    }
    return true;
  }

 private:
  double gap_;
  bool ring_;
};

// An asymmetric cost: climbing in q[1] costs extra and every edge pays a fixed charge, as ISTA
// does for holding against gravity.
class ClimbCost final : public cost::EdgeCost {
 public:
  std::string name() const override { return "climb"; }
  double edgeCost(const VecX& a, const VecX& b) const override {
    return (b - a).norm() + 0.5 * std::max(0.0, b[1] - a[1]) + 0.01;
  }
  bool symmetric() const override { return false; }
};

// An asymmetric cost with an endpoint term h(a) = 0.05 (1.5 + a[1]): c(a→b) = |b − a| + h(a),
// so c(b→a) = c(a→b) + h(b) − h(a), as ISTA with h = Δt|g|². With `expose` false the planner
// is not told about h and evaluates every edge directly.
class HoldCost final : public cost::EdgeCost {
 public:
  explicit HoldCost(bool expose) : expose_(expose) {}
  std::string name() const override { return "hold"; }
  double edgeCost(const VecX& a, const VecX& b) const override {
    ++evaluations_;
    return (b - a).norm() + hold(a);
  }
  bool symmetric() const override { return false; }
  bool hasEndpointTerm() const override { return expose_; }
  double endpointTerm(const VecX& q) const override { return expose_ ? hold(q) : 0.0; }
  long evaluations() const { return evaluations_; }

 private:
  static double hold(const VecX& q) { return 0.05 * (1.5 + q[1]); }
  bool expose_;
  mutable long evaluations_ = 0;
};

// Same parents everywhere, cumulative costs equal up to rounding.
void expectSameTree(const SearchTree& a, const SearchTree& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    const TreeNode& x = a.node(static_cast<int>(i));
    const TreeNode& y = b.node(static_cast<int>(i));
    EXPECT_EQ(x.q, y.q) << "node " << i;
    EXPECT_EQ(x.parent, y.parent) << "node " << i;
    EXPECT_NEAR(x.cost, y.cost, 1e-9 * std::max(1.0, std::abs(y.cost))) << "node " << i;
  }
}

PlannerSettings settings2d(long long iterations) {
  PlannerSettings s;
  s.step = 0.1;
  s.goal_radius = 0.05;
  s.iterations = iterations;
  return s;
}

// Every node's cumulative cost is its parent's plus the recomputed edge cost parent → node, the
// child lists mirror the parent links, and every node reaches the root.
void expectConsistentTree(const SearchTree& t, const cost::EdgeCost& c, double step) {
  ASSERT_FALSE(t.empty());
  EXPECT_EQ(t.node(0).parent, -1);
  EXPECT_DOUBLE_EQ(t.node(0).cost, c.initialCost());
  std::size_t child_links = 0;
  for (std::size_t i = 1; i < t.size(); ++i) {
    const TreeNode& n = t.node(static_cast<int>(i));
    ASSERT_GE(n.parent, 0);
    const TreeNode& p = t.node(n.parent);
    EXPECT_NEAR(n.edge_cost, c.edgeCost(p.q, n.q), 1e-12);
    EXPECT_NEAR(n.cost, p.cost + n.edge_cost, 1e-9 * std::max(1.0, n.cost));
    EXPECT_LE((n.q - p.q).norm(), step + 1e-9);
    EXPECT_EQ(std::count(p.children.begin(), p.children.end(), static_cast<int>(i)), 1);
    const auto path = t.nodePathTo(static_cast<int>(i));
    EXPECT_EQ(path.front(), 0);
    EXPECT_LE(path.size(), t.size());
  }
  for (const auto& n : t.nodes()) child_links += n.children.size();
  EXPECT_EQ(child_links, t.size() - 1);
}

TEST(RrtStarTest, NarrowPassageIsSolved) {
  auto checker = std::make_shared<WallChecker>(0.06, false);
  auto cost = std::make_shared<cost::EuclideanCost>();
  RrtStar planner(checker, cost, VecX::Constant(2, -1), VecX::Constant(2, 1), settings2d(4000));
  Rng rng(1);
  const PlanResult r = planner.solve(Eigen::Vector2d(-0.8, 0.7), Eigen::Vector2d(0.8, -0.7), rng);
  ASSERT_EQ(r.status, PlanStatus::kSolved);
  // Through the gap: the path crosses x = 0 within it.
  bool crossed = false;
  for (std::size_t i = 1; i < r.path.size(); ++i) {
    if (r.path[i - 1][0] < 0 && r.path[i][0] >= 0) crossed = std::abs(r.path[i][1]) < 0.1;
  }
  EXPECT_TRUE(crossed);
  EXPECT_LE((r.path.back() - Eigen::Vector2d(0.8, -0.7)).norm(), 0.05);
  // Close to the shortest path through the gap (≈ 2.13).
  EXPECT_LT(r.cost, 2.6);
  EXPECT_GT(r.cost, 2.12);
}

TEST(RrtStarTest, AsymmetricCostKeepsTreeConsistentAfterRewiring) {
  auto checker = std::make_shared<WallChecker>(0.3, false);
  auto cost = std::make_shared<ClimbCost>();
  RrtStar planner(checker, cost, VecX::Constant(2, -1), VecX::Constant(2, 1), settings2d(2000));
  Rng rng(3);
  std::vector<double> best;
  planner.setProgressCallback([&](long long, double b) {
    best.push_back(b);
  });
  const PlanResult r = planner.solve(Eigen::Vector2d(-0.8, -0.8), Eigen::Vector2d(0.8, 0.8), rng);
  ASSERT_EQ(r.status, PlanStatus::kSolved);
  expectConsistentTree(planner.tree(), *cost, 0.1);
  double sum = cost->initialCost();
  for (std::size_t i = 1; i < r.path.size(); ++i) sum += cost->edgeCost(r.path[i - 1], r.path[i]);
  EXPECT_NEAR(sum, r.cost, 1e-9);
  for (std::size_t i = 1; i < best.size(); ++i) EXPECT_LE(best[i], best[i - 1]);
  // Rewiring happened: some node is no longer under the parent it first got, which shows as
  // a best cost that dropped after the first solution.
  const auto first = std::find_if(best.begin(), best.end(), [](double b) {
    return std::isfinite(b);
  });
  ASSERT_NE(first, best.end());
  EXPECT_LT(best.back(), *first);
}

TEST(RrtStarTest, EndpointTermShortcutsGrowTheSameTreeAsDirectEvaluation) {
  auto checker = std::make_shared<WallChecker>(0.3, false);
  auto direct = std::make_shared<HoldCost>(false);
  auto shortcut = std::make_shared<HoldCost>(true);
  const PlannerSettings s = settings2d(1500);
  RrtStar a(checker, direct, VecX::Constant(2, -1), VecX::Constant(2, 1), s);
  RrtStar b(checker, shortcut, VecX::Constant(2, -1), VecX::Constant(2, 1), s);
  Rng rng_a(11), rng_b(11);
  const Eigen::Vector2d start(-0.8, -0.8), goal(0.8, 0.8);
  const PlanResult ra = a.solve(start, goal, rng_a);
  const PlanResult rb = b.solve(start, goal, rng_b);
  ASSERT_EQ(ra.status, PlanStatus::kSolved);
  ASSERT_EQ(rb.status, PlanStatus::kSolved);
  expectSameTree(a.tree(), b.tree());
  EXPECT_NEAR(ra.cost, rb.cost, 1e-9 * ra.cost);
  expectConsistentTree(b.tree(), *direct, s.step);
  // Reverse edges come from the forward ones: fewer evaluations.
  EXPECT_LT(shortcut->evaluations(), direct->evaluations());
}

TEST(RrtStarTest, ImpossibleGoalReturnsNoPathAtTheIterationLimit) {
  auto checker = std::make_shared<WallChecker>(0.3, true);
  auto cost = std::make_shared<cost::EuclideanCost>();
  RrtStar planner(checker, cost, VecX::Constant(2, -1), VecX::Constant(2, 1), settings2d(1500));
  Rng rng(5);
  const PlanResult r = planner.solve(Eigen::Vector2d(-0.8, -0.8), Eigen::Vector2d(0.6, 0.6), rng);
  EXPECT_EQ(r.status, PlanStatus::kNoPath);
  EXPECT_EQ(r.iterations, 1500);
  EXPECT_TRUE(r.path.empty());
  EXPECT_FALSE(std::isfinite(r.cost));
}

TEST(RrtStarTest, InvalidEndsAndCancellation) {
  auto checker = std::make_shared<WallChecker>(0.3, false);
  auto cost = std::make_shared<cost::EuclideanCost>();
  RrtStar planner(checker, cost, VecX::Constant(2, -1), VecX::Constant(2, 1), settings2d(100));
  Rng rng(1);
  EXPECT_EQ(planner.solve(Eigen::Vector2d(0, 0.9), Eigen::Vector2d(0.5, 0), rng).status,
            PlanStatus::kInvalidStart);
  EXPECT_EQ(planner.solve(Eigen::Vector2d(0.5, 0), Eigen::Vector2d(0, 0.9), rng).status,
            PlanStatus::kInvalidGoal);
  CancelToken cancel;
  cancel.cancel();
  const PlanResult r =
      planner.solve(Eigen::Vector2d(-0.5, 0.5), Eigen::Vector2d(0.5, 0.5), rng, &cancel);
  EXPECT_EQ(r.status, PlanStatus::kCanceled);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_STREQ(planStatusName(r.status), "canceled");
  TAUEX_EXPECT_ERROR(planner.solve(VecX::Zero(3), VecX::Zero(2), rng), ErrorCode::kInvalidArgument,
                     "start");
}

TEST(RrtStarTest, GoallessGrowthExposesTheWholeTree) {
  auto checker = std::make_shared<WallChecker>(0.3, false);
  auto cost = std::make_shared<ClimbCost>();
  RrtStar planner(checker, cost, VecX::Constant(2, -1), VecX::Constant(2, 1), settings2d(800));
  Rng rng(8);
  EXPECT_EQ(planner.grow(Eigen::Vector2d(-0.5, 0.0), rng), GrowStatus::kGrown);
  EXPECT_GT(planner.tree().size(), 400u);
  expectConsistentTree(planner.tree(), *cost, 0.1);
  for (std::size_t i = 0; i < planner.tree().size(); i += 50) {
    const auto path = planner.tree().pathTo(static_cast<int>(i));
    for (std::size_t k = 1; k < path.size(); ++k) {
      EXPECT_TRUE(checker->isMotionValid(path[k - 1], path[k]));
    }
  }
  EXPECT_EQ(planner.grow(Eigen::Vector2d(0.0, 0.9), rng), GrowStatus::kInvalidRoot);
}

TEST(RrtTest, StopsAtTheFirstPathWithFixedSteps) {
  auto checker = std::make_shared<WallChecker>(0.2, false);
  auto cost = std::make_shared<cost::EuclideanCost>();
  Rrt planner(checker, cost, VecX::Constant(2, -1), VecX::Constant(2, 1), settings2d(20000));
  Rng rng(2);
  const PlanResult r = planner.solve(Eigen::Vector2d(-0.8, 0.0), Eigen::Vector2d(0.8, 0.0), rng);
  ASSERT_EQ(r.status, PlanStatus::kSolved);
  EXPECT_LT(r.iterations, 20000);
  expectConsistentTree(planner.tree(), *cost, 0.1);
  EXPECT_EQ(planner.name(), "rrt");
}

// The arm in the four-spheres scene: RRT* with ED (d-RRT*).
class ArmPlanningTest : public ::testing::Test {
 protected:
  void SetUp() override {
    model_ = std::make_shared<robot::RobotModel>(
        io::loadRobot(testing::scenesDir() + "/robots/arm6.json"));
    scene_ = std::make_shared<geometry::Scene>(
        io::loadScene(testing::scenesDir() + "/four_spheres.json"));
    checker_ = std::make_shared<SceneValidityChecker>(model_, scene_);
    start_ = Eigen::Map<const VecX>(scene_->start.data(), 6);
    goal_ = start_;
    goal_ << 1.2, 1.6, 0.5, 0.6, 0.4, 0.2;
  }

  PlanResult plan(std::uint64_t seed, long long iterations, std::vector<double>* best = nullptr) {
    PlannerSettings s;
    s.iterations = iterations;
    RrtStar planner(checker_, cost_, model_->lowerLimits(), model_->upperLimits(), s);
    if (best != nullptr)
      planner.setProgressCallback([best](long long, double b) {
        best->push_back(b);
      });
    Rng rng(seed);
    PlanResult r = planner.solve(start_, goal_, rng);
    if (r.found()) expectConsistentTree(planner.tree(), *cost_, s.step);
    return r;
  }

  std::shared_ptr<robot::RobotModel> model_;
  std::shared_ptr<geometry::Scene> scene_;
  std::shared_ptr<SceneValidityChecker> checker_;
  std::shared_ptr<cost::EuclideanCost> cost_ = std::make_shared<cost::EuclideanCost>();
  VecX start_, goal_;
};

TEST_F(ArmPlanningTest, BestCostNeverIncreasesAndPathIsFreeAtFinerResolution) {
  ASSERT_TRUE(checker_->isValid(start_));
  ASSERT_TRUE(checker_->isValid(goal_));
  std::vector<double> best;
  const PlanResult r = plan(1, 1500, &best);
  ASSERT_EQ(r.status, PlanStatus::kSolved);
  ASSERT_EQ(best.size(), 1500u);
  for (std::size_t i = 1; i < best.size(); ++i) EXPECT_LE(best[i], best[i - 1]);
  EXPECT_DOUBLE_EQ(best.back(), r.cost);
  EXPECT_GE(r.cost, (goal_ - start_).norm() - 0.2);

  SceneValidityChecker fine(model_, scene_);
  fine.setResolution(0.002);
  EXPECT_TRUE(testing::matricesNear(r.path.front(), start_, 0.0));
  EXPECT_LE((r.path.back() - goal_).norm(), 0.2);
  for (std::size_t i = 1; i < r.path.size(); ++i) {
    EXPECT_TRUE(fine.isMotionValid(r.path[i - 1], r.path[i])) << "edge " << i;
  }
}

// ISTA with its endpoint term hidden: the planner evaluates every edge directly, both ways.
class DirectIsta final : public cost::EdgeCost {
 public:
  explicit DirectIsta(std::shared_ptr<const cost::IstaCost> ista) : ista_(std::move(ista)) {}
  std::string name() const override { return "ista_direct"; }
  double edgeCost(const VecX& a, const VecX& b) const override { return ista_->edgeCost(a, b); }
  bool symmetric() const override { return false; }
  bool hasEndpointTerm() const override { return false; }

 private:
  std::shared_ptr<const cost::IstaCost> ista_;
};

TEST_F(ArmPlanningTest, TauRrtStarWithEndpointTermsMatchesDirectEvaluation) {
  auto ista = std::make_shared<const cost::IstaCost>(model_);
  auto direct = std::make_shared<const DirectIsta>(ista);
  PlannerSettings s;
  s.iterations = 800;
  for (std::uint64_t seed : {1u, 2u}) {
    RrtStar a(checker_, direct, model_->lowerLimits(), model_->upperLimits(), s);
    RrtStar b(checker_, ista, model_->lowerLimits(), model_->upperLimits(), s);
    Rng rng_a(seed), rng_b(seed);
    const PlanResult ra = a.solve(start_, goal_, rng_a);
    const PlanResult rb = b.solve(start_, goal_, rng_b);
    ASSERT_EQ(ra.status, rb.status);
    expectSameTree(a.tree(), b.tree());
    // Every edge cost stored in the shortcut tree is the direct evaluation of ISTA.
    for (std::size_t i = 1; i < b.tree().size(); ++i) {
      const TreeNode& n = b.tree().node(static_cast<int>(i));
      EXPECT_DOUBLE_EQ(n.edge_cost, ista->edgeCost(b.tree().node(n.parent).q, n.q)) << i;
    }
    // The planner's cost is the path's ISTA recomputed edge by edge.
    if (rb.found()) {
      EXPECT_DOUBLE_EQ(rb.cost, cost::pathCost(*ista, rb.path));
    }
  }
}

// grow() with look-ahead (extensions computed ahead on other threads, used when the nearest node
// is still the same) grows the serial tree: the same nodes, parents, costs and edge costs bit for
// bit, and the same random numbers drawn, on 1, 2 and 3 threads, for RRT* with ISTA (an
// asymmetric cost with an endpoint term: both edge directions and both motion checks are looked
// ahead) and for RRT, with the nearest node and the neighbours re-checked against the nodes
// added since the look-ahead (the default) and by new searches.
TEST_F(ArmPlanningTest, GrowthWithLookAheadIsTheSerialGrowth) {
  auto ista = std::make_shared<const cost::IstaCost>(model_);
  PlannerSettings s;
  s.iterations = 700;  // not a multiple of the look-ahead: the last batch is short
  for (const bool star : {true, false}) {
    std::vector<std::unique_ptr<TreePlanner>> planners;
    std::vector<double> next_draw;
    for (const int threads : {1, 2, 3, -2}) {
      TreePlanner::setRecheckNewNodesOnly(threads > 0);
      std::unique_ptr<TreePlanner> p;
      if (star) {
        p = std::make_unique<RrtStar>(checker_, ista, model_->lowerLimits(), model_->upperLimits(),
                                      s);
      } else {
        p = std::make_unique<Rrt>(checker_, ista, model_->lowerLimits(), model_->upperLimits(), s);
      }
      p->setThreads(std::abs(threads));
      Rng rng(3);
      ASSERT_EQ(p->grow(start_, rng), GrowStatus::kGrown);
      TreePlanner::setRecheckNewNodesOnly(true);
      next_draw.push_back(rng.uniform01());
      planners.push_back(std::move(p));
    }
    const SearchTree& a = planners[0]->tree();
    ASSERT_GT(a.size(), 50u) << planners[0]->name();
    for (std::size_t k = 1; k < planners.size(); ++k) {
      const SearchTree& b = planners[k]->tree();
      ASSERT_EQ(a.size(), b.size()) << b.size();
      for (std::size_t i = 0; i < a.size(); ++i) {
        const TreeNode& x = a.node(static_cast<int>(i));
        const TreeNode& y = b.node(static_cast<int>(i));
        EXPECT_EQ(x.q, y.q) << planners[k]->name() << " node " << i;
        EXPECT_EQ(x.parent, y.parent) << planners[k]->name() << " node " << i;
        EXPECT_EQ(x.cost, y.cost) << planners[k]->name() << " node " << i;
        EXPECT_EQ(x.edge_cost, y.edge_cost) << planners[k]->name() << " node " << i;
      }
      EXPECT_EQ(next_draw[k], next_draw[0]) << planners[k]->name();
    }
  }
}

TEST_F(ArmPlanningTest, SameSeedSamePath) {
  const PlanResult a = plan(7, 600);
  const PlanResult b = plan(7, 600);
  const PlanResult c = plan(8, 600);
  ASSERT_EQ(a.path.size(), b.path.size());
  for (std::size_t i = 0; i < a.path.size(); ++i) EXPECT_EQ(a.path[i], b.path[i]);
  EXPECT_EQ(a.tree_size, b.tree_size);
  EXPECT_NE(a.tree_size, c.tree_size);
}

}  // namespace
}  // namespace tauex::planning
