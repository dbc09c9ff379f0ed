#include "tauex/planning/planner.hpp"

#include <gtest/gtest.h>

#include "testing/matchers.hpp"

namespace tauex::planning {
namespace {

class FreeChecker final : public ValidityChecker {
 public:
  bool isValid(const VecX&) const override { return true; }
};

TEST(PlannerTest, ParamSpecsDeclareDefaultsAndRanges) {
  for (const std::string name : {"rrt", "rrt_star", "prm"}) {
    const auto specs = plannerParamSpecs(name);
    ParamSet params(specs);
    const PlannerSettings s = plannerSettings(name, params);
    EXPECT_DOUBLE_EQ(s.step, PlannerSettings().step);
    EXPECT_EQ(s.iterations, PlannerSettings().iterations);
    TAUEX_EXPECT_ERROR(params.setNumber("step", -1.0), ErrorCode::kInvalidParameter, "step");
    auto planner =
        makePlanner(name, std::make_shared<FreeChecker>(), std::make_shared<cost::EuclideanCost>(),
                    VecX::Zero(2), VecX::Ones(2), s);
    EXPECT_EQ(planner->name(), name);
  }
  ParamSet star(plannerParamSpecs("rrt_star"));
  EXPECT_TRUE(star.has("rewire_factor"));
  EXPECT_TRUE(ParamSet(plannerParamSpecs("prm")).has("neighbors"));
  TAUEX_EXPECT_ERROR(plannerParamSpecs("bogus"), ErrorCode::kUnknownAlgorithm, "planner");
}

TEST(PlannerTest, BadConstructionIsAnError) {
  auto checker = std::make_shared<FreeChecker>();
  auto cost = std::make_shared<cost::EuclideanCost>();
  TAUEX_EXPECT_ERROR(makePlanner("rrt", checker, cost, VecX::Zero(2), VecX::Ones(3), {}),
                     ErrorCode::kInvalidArgument, "bounds");
  PlannerSettings s;
  s.step = 0;
  TAUEX_EXPECT_ERROR(makePlanner("rrt_star", checker, cost, VecX::Zero(2), VecX::Ones(2), s),
                     ErrorCode::kInvalidParameter, "step");
  TAUEX_EXPECT_ERROR(makePlanner("nope", checker, cost, VecX::Zero(2), VecX::Ones(2), {}),
                     ErrorCode::kUnknownAlgorithm, "planner");
}

TEST(PlannerTest, StartInsideGoalRegionIsSolvedAtOnce) {
  auto planner =
      makePlanner("rrt_star", std::make_shared<FreeChecker>(),
                  std::make_shared<cost::EuclideanCost>(), VecX::Zero(2), VecX::Ones(2), {});
  Rng rng(1);
  const PlanResult r = planner->solve(VecX::Constant(2, 0.5), VecX::Constant(2, 0.55), rng);
  EXPECT_EQ(r.status, PlanStatus::kSolved);
  EXPECT_EQ(r.path.size(), 1u);
}

}  // namespace
}  // namespace tauex::planning
