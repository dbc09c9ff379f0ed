#include "tauex/io/run_request_io.hpp"

#include <gtest/gtest.h>

#include "testing/matchers.hpp"

namespace tauex::io {
namespace {

std::vector<AlgorithmInfo> algorithms() {
  return {{"explore_a",
           "exploration",
           "A",
           "first",
           {ParamSpec::integer("K", 3000, 10, 100000, "tree size"),
            ParamSpec::real("alpha", 0.5, 0.0, 1.0, "exponent"),
            ParamSpec::boolean("dense", false, "dense sensing")}},
          {"cover_a", "coverage", "C", "cover", {}}};
}

class RunRequestIoTest : public ::testing::Test {
 protected:
  Catalog catalog_ = Catalog::load(testing::scenesDir());
  RunRequest parse(const std::string& text) {
    return runRequestFromJson(nlohmann::json::parse(text), catalog_, algorithms());
  }
};

TEST_F(RunRequestIoTest, FillsDefaultsAndReadsEverything) {
  const auto r = parse(R"({"scene": "E1", "algorithm": "explore_a", "params": {"K": 50,
      "dense": true}, "budget": {"energy_max": 20}, "seed": 7, "label": "x"})");
  EXPECT_EQ(r.kind, "exploration");
  EXPECT_EQ(r.robot, "arm6");
  EXPECT_EQ(r.params.getInt("K"), 50);
  EXPECT_DOUBLE_EQ(r.params.getDouble("alpha"), 0.5);
  EXPECT_TRUE(r.params.getBool("dense"));
  EXPECT_DOUBLE_EQ(r.budget.energy_max, 20.0);
  EXPECT_TRUE(std::isinf(r.budget.time_max));
  EXPECT_EQ(r.seed, 7U);
  // Round trip through JSON gives the same request.
  const auto back = runRequestFromJson(runRequestToJson(r), catalog_, algorithms());
  EXPECT_EQ(runRequestToJson(back), runRequestToJson(r));
}

TEST_F(RunRequestIoTest, BadFieldsAreNamed) {
  TAUEX_EXPECT_ERROR(parse(R"({"scene": "E9", "algorithm": "explore_a"})"),
                     ErrorCode::kUnknownScene, "scene");
  TAUEX_EXPECT_ERROR(parse(R"({"scene": "E1", "algorithm": "explore_b"})"),
                     ErrorCode::kUnknownAlgorithm, "algorithm");
  TAUEX_EXPECT_ERROR(parse(R"({"scene": "E1", "algorithm": "cover_a"})"),
                     ErrorCode::kUnknownAlgorithm, "algorithm");
  TAUEX_EXPECT_ERROR(parse(R"({"scene": "E1", "algorithm": "explore_a", "params": {"K": 5}})"),
                     ErrorCode::kInvalidParameter, "params.K");
  TAUEX_EXPECT_ERROR(
      parse(R"({"scene": "E1", "algorithm": "explore_a", "params": {"alpha": "high"}})"),
      ErrorCode::kInvalidParameter, "params.alpha");
  TAUEX_EXPECT_ERROR(
      parse(R"({"scene": "E1", "algorithm": "explore_a", "budget": {"energy_max": -1}})"),
      ErrorCode::kInvalidScenario, "budget.energy_max");
  TAUEX_EXPECT_ERROR(parse(R"({"scene": "E1", "algorithm": "explore_a", "sede": 1})"),
                     ErrorCode::kInvalidScenario, "sede");
  TAUEX_EXPECT_ERROR(parse(R"({"scene": "E1", "kind": "survey"})"), ErrorCode::kInvalidScenario,
                     "kind");
}

}  // namespace
}  // namespace tauex::io
