#include "tauex/core/params.hpp"

#include <gtest/gtest.h>

#include "testing/matchers.hpp"

namespace tauex {
namespace {

ParamSet makeSet() {
  return ParamSet({ParamSpec::integer("K", 3000, 1, 100000, "tree size"),
                   ParamSpec::real("alpha", 0.5, 0.0, 1.0, "utility exponent"),
                   ParamSpec::boolean("dense", false, "dense sensing"),
                   ParamSpec::text("cost", "ista", {"ista", "ed"}, "edge cost")});
}

TEST(ParamSetTest, DefaultsAreReadable) {
  const ParamSet p = makeSet();
  EXPECT_EQ(p.getInt("K"), 3000);
  EXPECT_DOUBLE_EQ(p.getDouble("alpha"), 0.5);
  EXPECT_DOUBLE_EQ(p.getDouble("K"), 3000.0);
  EXPECT_FALSE(p.getBool("dense"));
  EXPECT_EQ(p.getString("cost"), "ista");
}

TEST(ParamSetTest, SetWithinRange) {
  ParamSet p = makeSet();
  p.setNumber("K", 10);
  p.setNumber("alpha", 1.0);
  p.setString("cost", "ed");
  EXPECT_EQ(p.getInt("K"), 10);
  EXPECT_DOUBLE_EQ(p.getDouble("alpha"), 1.0);
  EXPECT_EQ(p.getString("cost"), "ed");
}

TEST(ParamSetTest, BadValuesNameTheParameter) {
  ParamSet p = makeSet();
  TAUEX_EXPECT_ERROR(p.setNumber("K", 0), ErrorCode::kInvalidParameter, "params.K");
  TAUEX_EXPECT_ERROR(p.setNumber("K", 2.5), ErrorCode::kInvalidParameter, "params.K");
  TAUEX_EXPECT_ERROR(p.setNumber("alpha", 1.5), ErrorCode::kInvalidParameter, "params.alpha");
  TAUEX_EXPECT_ERROR(p.setNumber("alpha", NAN), ErrorCode::kInvalidParameter, "params.alpha");
  TAUEX_EXPECT_ERROR(p.setNumber("beta", 1), ErrorCode::kInvalidParameter, "params.beta");
  TAUEX_EXPECT_ERROR(p.setString("cost", "manhattan"), ErrorCode::kInvalidParameter, "params.cost");
  TAUEX_EXPECT_ERROR(p.setString("K", "many"), ErrorCode::kInvalidParameter, "params.K");
  // Nothing was changed by the failed calls.
  EXPECT_EQ(p.getInt("K"), 3000);
  EXPECT_EQ(p.getString("cost"), "ista");
}

}  // namespace
}  // namespace tauex
