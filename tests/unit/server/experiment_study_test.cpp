#include "jobs/experiment_study.hpp"

#include <filesystem>

#include <gtest/gtest.h>

#include "tauex/io/json_reader.hpp"
#include "temp_dir.hpp"
#include "testing/matchers.hpp"

namespace tauex::server {
namespace {

experiments::ExplorationStudyDefinition definition() {
  experiments::ExplorationStudyDefinition d;
  d.algorithms = {"exp_tau_rrt_star", "rf"};
  d.scenes = {"E1"};
  d.seeds = {1, 2, 18446744073709551615ull};
  d.budgets = {0, 0.1, 1.0 / 3.0};
  d.energy_unit = 123.456;
  d.params = {{"K", 20}, {"resolution", 0.08}};
  return d;
}

TEST(ExperimentStudy, DefinitionsRoundTripExactly) {
  const auto d = definition();
  const nlohmann::json j = studyDefinitionJson(d);
  EXPECT_EQ(j.at("params").at("K"), 20.0);
  EXPECT_EQ(studyDefinitionFromJson(j, "x"), d);
  // Through text too (what the store and study.json keep).
  EXPECT_EQ(studyDefinitionFromJson(nlohmann::json::parse(j.dump()), "x"), d);
  TAUEX_EXPECT_ERROR(studyDefinitionFromJson({{"algorithms", {"rf"}}}, "definition"),
                     ErrorCode::kParseError, "definition");
  TAUEX_EXPECT_ERROR(studyDefinitionFromJson(nlohmann::json::parse(R"({"algorithms": "rf",
      "scenes": [], "seeds": [], "budgets": [], "energy_unit": 1, "params": {}})"),
                                             "definition"),
                     ErrorCode::kParseError, "definition");
}

TEST(ExperimentStudy, ADirectoryBelongsToOneStudy) {
  testing::TempDir tmp;
  const std::string dir = (tmp.path() / "study").string();
  const auto d = definition();
  claimStudyDirectory(dir, d);
  const nlohmann::json manifest = io::readJsonFile(dir + "/study.json");
  EXPECT_EQ(manifest.at("experiment"), "exploration");
  EXPECT_EQ(studyDefinitionFromJson(manifest.at("definition"), "study.json"), d);
  EXPECT_EQ(readStudyManifest(dir), d);
  EXPECT_NO_THROW(claimStudyDirectory(dir, d));  // the same study resumes
  auto other = d;
  other.budgets.push_back(2.0);
  TAUEX_EXPECT_ERROR(claimStudyDirectory(dir, other), ErrorCode::kInvalidArgument, dir);
  // A directory without a manifest is not a study directory; a manifest without a definition
  // is not a manifest.
  TAUEX_EXPECT_ERROR(readStudyManifest(tmp.path().string()), ErrorCode::kInvalidArgument,
                     tmp.path().string());
  const std::string bad = (tmp.path() / "bad").string();
  std::filesystem::create_directories(bad);
  io::writeTextFile(bad + "/study.json", R"({"experiment": "exploration"})");
  TAUEX_EXPECT_ERROR(readStudyManifest(bad), ErrorCode::kParseError, "study.json");
  TAUEX_EXPECT_ERROR(claimStudyDirectory(bad, d), ErrorCode::kParseError, "study.json");
}

}  // namespace
}  // namespace tauex::server
