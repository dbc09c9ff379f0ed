#include "http/problem.hpp"

#include <gtest/gtest.h>

namespace tauex::server {
namespace {

TEST(Problem, EngineCodesMapToStatuses) {
  EXPECT_EQ(statusForErrorCode(ErrorCode::kInvalidArgument), 400);
  EXPECT_EQ(statusForErrorCode(ErrorCode::kParseError), 400);
  EXPECT_EQ(statusForErrorCode(ErrorCode::kUnknownAlgorithm), 400);
  EXPECT_EQ(statusForErrorCode(ErrorCode::kInvalidParameter), 422);
  EXPECT_EQ(statusForErrorCode(ErrorCode::kInvalidRobot), 422);
  EXPECT_EQ(statusForErrorCode(ErrorCode::kInvalidScene), 422);
  EXPECT_EQ(statusForErrorCode(ErrorCode::kInvalidScenario), 422);
  EXPECT_EQ(statusForErrorCode(ErrorCode::kInvalidPath), 422);
  EXPECT_EQ(statusForErrorCode(ErrorCode::kUnknownRobot), 404);
  EXPECT_EQ(statusForErrorCode(ErrorCode::kUnknownScene), 404);
  EXPECT_EQ(statusForErrorCode(ErrorCode::kIoError), 500);
}

TEST(Problem, EngineErrorKeepsCodeAndFieldPath) {
  const Problem p =
      problemFromError(Error(ErrorCode::kInvalidScene, "obstacles[2].radius", "must be positive"));
  EXPECT_EQ(p.status, 422);
  EXPECT_EQ(p.code, "invalid_scene");
  EXPECT_EQ(p.title, "Unprocessable Content");
  ASSERT_EQ(p.errors.size(), 1u);
  EXPECT_EQ(p.errors[0].path, "obstacles[2].radius");
  EXPECT_EQ(p.errors[0].message, "must be positive");
  EXPECT_NE(p.detail.find("obstacles[2].radius"), std::string::npos);
}

TEST(Problem, IoErrorsDoNotLeakInternals) {
  const Problem p =
      problemFromError(Error(ErrorCode::kIoError, "/srv/secret/tauex.db", "disk I/O error"));
  EXPECT_EQ(p.status, 500);
  EXPECT_EQ(p.code, "internal_error");
  EXPECT_EQ(p.detail.find("secret"), std::string::npos);
  EXPECT_TRUE(p.errors.empty());
}

TEST(Problem, JsonHasTheRfc9457Members) {
  HttpError e(429, "too_many_runs", "2 runs are active", {{"runs", "at most 2"}});
  e.withHeader("Retry-After", "5");
  const nlohmann::json j = problemToJson(e.problem());
  EXPECT_EQ(j.at("status"), 429);
  EXPECT_EQ(j.at("code"), "too_many_runs");
  EXPECT_EQ(j.at("title"), "Too Many Requests");
  EXPECT_EQ(j.at("detail"), "2 runs are active");
  EXPECT_EQ(j.at("type"), "urn:tauex:problem:too_many_runs");
  ASSERT_EQ(j.at("errors").size(), 1u);
  EXPECT_EQ(j.at("errors")[0].at("path"), "runs");
  EXPECT_EQ(e.problem().headers.at(0).first, "Retry-After");
}

}  // namespace
}  // namespace tauex::server
