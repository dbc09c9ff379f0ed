#include "tauex/io/path_io.hpp"

#include <gtest/gtest.h>

#include "testing/matchers.hpp"

namespace tauex::io {
namespace {

TEST(PathIoTest, ReadsBothJsonForms) {
  const auto a = pathFromJson(nlohmann::json::parse("[[0, 1.5], [2, -3]]"));
  const auto b = pathFromJson(nlohmann::json::parse(R"({"path": [[0, 1.5], [2, -3]]})"));
  ASSERT_EQ(a.size(), 2u);
  ASSERT_EQ(b.size(), 2u);
  EXPECT_EQ(a[1][1], -3.0);
  EXPECT_TRUE(testing::matricesNear(a[0], b[0], 0.0));
}

TEST(PathIoTest, JsonErrorsNameTheElement) {
  TAUEX_EXPECT_ERROR(pathFromJson(nlohmann::json::parse(R"([[0, 1], [0, "x"]])")),
                     ErrorCode::kInvalidPath, "path[1][1]");
  TAUEX_EXPECT_ERROR(pathFromJson(nlohmann::json::parse("[[0, 1], [0]]")), ErrorCode::kInvalidPath,
                     "path[1]");
  TAUEX_EXPECT_ERROR(pathFromJson(nlohmann::json::parse(R"({"pth": []})")), ErrorCode::kInvalidPath,
                     "path");
  TAUEX_EXPECT_ERROR(pathFromJson(nlohmann::json::parse(R"({"path": 3})")), ErrorCode::kInvalidPath,
                     "path.path");
}

TEST(PathIoTest, ReadsCsvWithOptionalHeader) {
  const auto p = pathFromCsv("q0,q1,q2\n0.1, 0.2 ,0.3\r\n\n1,2,3\n");
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0][1], 0.2);
  EXPECT_EQ(p[1][2], 3.0);
  EXPECT_EQ(pathFromCsv("1,2\n3,4").size(), 2u);
}

TEST(PathIoTest, CsvErrorsNameLineAndColumn) {
  TAUEX_EXPECT_ERROR(pathFromCsv("1,2\n3,x\n", "p.csv"), ErrorCode::kParseError, "p.csv:2:3");
  TAUEX_EXPECT_ERROR(pathFromCsv("1,2\n3,4,5\n", "p.csv"), ErrorCode::kParseError, "p.csv:2:1");
  TAUEX_EXPECT_ERROR(pathFromCsv("a,b\n1,nan\n", "p.csv"), ErrorCode::kParseError, "p.csv:2:3");
}

TEST(PathIoTest, LoadsFilesByExtension) {
  TAUEX_EXPECT_ERROR(loadPath("/nonexistent/path.json"), ErrorCode::kIoError, "path.json");
}

}  // namespace
}  // namespace tauex::io
