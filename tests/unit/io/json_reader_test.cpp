#include "tauex/io/json_reader.hpp"

#include <gtest/gtest.h>

#include "testing/matchers.hpp"

namespace tauex::io {
namespace {

TEST(JsonReaderTest, ReadsAndRejectsUnknownKeys) {
  const auto j = nlohmann::json::parse(R"({"a": 1.5, "b": [1, 2, 3], "c": {"d": "x"}, "typo": 1})");
  JsonReader r(j, "root", ErrorCode::kInvalidScene);
  EXPECT_DOUBLE_EQ(r.number("a"), 1.5);
  EXPECT_TRUE(testing::matricesNear(r.vec3("b"), Vec3(1, 2, 3), 0));
  JsonReader c = r.object("c");
  EXPECT_EQ(c.string("d"), "x");
  c.finish();
  TAUEX_EXPECT_ERROR(r.finish(), ErrorCode::kInvalidScene, "root.typo");
}

TEST(JsonReaderTest, WrongTypesNameThePath) {
  const auto j = nlohmann::json::parse(R"({"a": "1", "b": [1, 2], "c": [1, "x", 3]})");
  JsonReader r(j, "scene", ErrorCode::kInvalidScene);
  TAUEX_EXPECT_ERROR(r.number("a"), ErrorCode::kInvalidScene, "scene.a");
  TAUEX_EXPECT_ERROR(r.vec3("b"), ErrorCode::kInvalidScene, "scene.b");
  TAUEX_EXPECT_ERROR(r.vec3("c"), ErrorCode::kInvalidScene, "scene.c[1]");
  TAUEX_EXPECT_ERROR(r.number("missing"), ErrorCode::kInvalidScene, "scene.missing");
}

TEST(JsonReaderTest, NumbersBeyondDoubleAreParseErrors) {
  // Found by tests/fuzz (fuzz_scenario): nlohmann's out_of_range escaped parseJson.
  TAUEX_EXPECT_ERROR(parseJson(R"({"seed": -1e803})", "body"), ErrorCode::kParseError, "body");
  TAUEX_EXPECT_ERROR(parseJson("[1e400]", "body"), ErrorCode::kParseError, "body");
}

TEST(JsonReaderTest, ParseErrorsGiveLineAndColumn) {
  try {
    parseJson("{\n  \"a\": 1,\n  oops\n}", "file.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kParseError);
    EXPECT_NE(std::string(e.what()).find("line 3"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tauex::io
