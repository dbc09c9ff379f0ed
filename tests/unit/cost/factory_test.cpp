#include "tauex/cost/factory.hpp"

#include <gtest/gtest.h>

#include "tauex/io/robot_io.hpp"
#include "tauex/robot/rnea.hpp"
#include "testing/matchers.hpp"

namespace tauex::cost {
namespace {

class FactoryTest : public ::testing::Test {
 protected:
  std::shared_ptr<const robot::RobotModel> model_ = std::make_shared<const robot::RobotModel>(
      io::loadRobot(testing::scenesDir() + "/robots/arm6.json"));
};

TEST_F(FactoryTest, BuildsEveryCostByName) {
  for (const std::string& name : costNames()) {
    const auto cost = makeCost(name, model_);
    ASSERT_NE(cost, nullptr);
    EXPECT_EQ(cost->name(), name);
  }
  EXPECT_TRUE(makeCost("ed", model_)->symmetric());
  EXPECT_FALSE(makeCost("ista", model_)->symmetric());
  const VecX a = model_->home();
  VecX b = a;
  b[1] += 0.3;
  b[3] -= 0.4;
  EXPECT_NEAR(makeCost("ed", model_)->edgeCost(a, b), 0.5, 1e-15);
}

TEST_F(FactoryTest, ParametersReachTheCost) {
  ParamSet params(costParams("ista"));
  params.setNumber("m", 3);
  params.setNumber("dt", 0.2);
  params.setNumber("epsilon", 0.5);
  const auto cost = makeCost("ista", model_, params);
  const VecX q = model_->home();
  const double g2 = robot::Rnea(*model_).gravity(q).squaredNorm();
  // Two samples of 0.2 s each.
  EXPECT_NEAR(cost->edgeCost(q, q), 0.4 * g2, 1e-12 * g2);
  EXPECT_DOUBLE_EQ(cost->initialCost(), 0.5);
}

TEST_F(FactoryTest, DeclaresParametersWithDefaults) {
  const auto specs = costParams("ista");
  ASSERT_EQ(specs.size(), 3u);
  EXPECT_EQ(specs[0].name, "m");
  EXPECT_EQ(specs[0].default_number, 5);
  EXPECT_EQ(specs[1].name, "dt");
  EXPECT_EQ(specs[1].default_number, 0.1);
  EXPECT_TRUE(costParams("ed").empty());
}

TEST_F(FactoryTest, UnknownNamesAndBadValuesAreRejected) {
  TAUEX_EXPECT_ERROR(makeCost("nope", model_), ErrorCode::kUnknownAlgorithm, "cost");
  TAUEX_EXPECT_ERROR(costParams("nope"), ErrorCode::kUnknownAlgorithm, "cost");
  ParamSet params(costParams("ista"));
  TAUEX_EXPECT_ERROR(params.setNumber("dt", -1.0), ErrorCode::kInvalidParameter, "dt");
  // A ParamSet declared elsewhere is re-checked against the cost's own ranges.
  ParamSet foreign({ParamSpec::real("dt", 0.1, -10, 10, "")});
  foreign.setNumber("dt", -1.0);
  TAUEX_EXPECT_ERROR(makeCost("ista", model_, foreign), ErrorCode::kInvalidParameter, "dt");
  std::vector<VecX> ragged = {VecX::Zero(6), VecX::Zero(5)};
  TAUEX_EXPECT_ERROR(pathCost(*makeCost("ed", model_), ragged), ErrorCode::kInvalidPath, "path[1]");
}

}  // namespace
}  // namespace tauex::cost
