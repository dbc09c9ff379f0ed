#include "tauex/experiments/study_report.hpp"

#include <cmath>
#include <map>

#include <gtest/gtest.h>

#include "tauex/core/random.hpp"
#include "testing/matchers.hpp"

namespace tauex::experiments {
namespace {

const std::vector<std::string> kAll = {"exp_tau_rrt_star",
                                       "exp_tau_rrt",
                                       "exp_d_rrt_star",
                                       "exp_tau_rrt_star_v",
                                       "rf",
                                       "mer",
                                       "set",
                                       "cov"};

// Final volume [m³] of each algorithm in E1 (E2 the same, E3 half), reached with time constant
// tau [energy units]; every seed adds ±2 % noise.
struct Shape {
  double final_volume;
  double tau;
};

// A study of synthetic traces: volume(J) = final·(1 − exp(−J/τ))·(1 + noise), sensed every
// 0.5 units up to the largest budget. `scenes` are the ids of E1, E2 and E3 (the third scaled).
StudyResults syntheticStudy(const std::map<std::string, Shape>& shapes, double e3_factor,
                            double e1_scale, int seeds,
                            const std::vector<std::string>& scenes = {"E1", "E2", "E3"}) {
  ExplorationStudyDefinition d;
  for (const auto& a : kAll) {
    if (shapes.count(a)) d.algorithms.push_back(a);
  }
  d.scenes = scenes;
  for (int s = 1; s <= seeds; ++s) d.seeds.push_back(static_cast<std::uint64_t>(s));
  for (int b = 0; b <= 60; ++b) d.budgets.push_back(0.5 * b);
  d.energy_unit = 1.0;
  std::vector<StudyRunTrace> traces;
  Rng rng(7);
  for (const auto& key : studyRuns(d)) {
    const Shape& shape = shapes.at(key.algorithm);
    const double scale = (key.scene == scenes[2] ? e3_factor : 1.0) * e1_scale;
    const double noise = 1.0 + 0.02 * rng.uniform(-1.0, 1.0);
    StudyRunTrace t;
    t.key = key;
    t.stop_reason = "energy_budget";
    t.energy_max = 30.0;
    for (int i = 0; i <= 60; ++i) {
      const double j = 0.5 * i;
      t.points.push_back(
          {j, scale * shape.final_volume * (1 - std::exp(-j / shape.tau)) * noise, j, i});
    }
    t.energy = 30.0;
    t.explored = t.points.back().explored;
    traces.push_back(t);
  }
  return aggregateStudy(d, traces);
}

// The dissertation's picture: EXP-τ-RRT* ahead of everything, EXP-d-RRT* next, the greedy
// variant 30 % behind, EXP-τ-RRT last of the variants, every curve flat by 30 units.
std::map<std::string, Shape> dissertationShapes() {
  return {{"exp_tau_rrt_star", {1.00, 2.0}},
          {"exp_d_rrt_star", {0.92, 2.2}},
          {"exp_tau_rrt_star_v", {0.70, 2.5}},
          {"exp_tau_rrt", {0.60, 2.5}},
          {"rf", {0.80, 3.0}},
          {"mer", {0.75, 3.0}},
          {"set", {0.78, 3.0}},
          {"cov", {0.50, 4.0}}};
}

const ClaimResult& claim(const StudyReport& r, const std::string& id) {
  for (const auto& c : r.claims) {
    if (c.id == id) return c;
  }
  throw std::runtime_error("no claim " + id);
}

TEST(StudyReport, TheDissertationsPictureReproducesEveryClaim) {
  const StudyResults r = syntheticStudy(dissertationShapes(), 0.5, 0.55, 12);
  const StudyReport report = buildStudyReport({{"default", r}});
  ASSERT_EQ(report.claims.size(), 9u);
  for (const auto& c : report.claims) {
    ASSERT_EQ(c.outcomes.size(), 1u);
    EXPECT_EQ(c.verdict, Verdict::kReproduced) << c.id << ": " << c.outcomes[0].evidence;
  }
  // onsets against every other algorithm in every scene, all found early on the axis
  ASSERT_EQ(report.onsets[0].size(), 3u * 7u);
  for (const auto& o : report.onsets[0]) {
    EXPECT_TRUE(o.found) << o.scene << " " << o.algorithm;
    EXPECT_GT(o.budget, 0.0);
    EXPECT_LE(o.budget, 5.0) << o.scene << " " << o.algorithm;
    EXPECT_LT(o.p_holm_max, 0.05);
  }
  // one test per scene, budget and other algorithm, Holm never below the raw p
  ASSERT_EQ(report.budget_tests[0].size(), 3u * 61u * 7u);
  for (const auto& t : report.budget_tests[0]) EXPECT_GE(t.p_holm, t.test.p_value);
}

TEST(StudyReport, DeparturesFromThePictureAreNamed) {
  std::map<std::string, Shape> shapes = dissertationShapes();
  shapes["exp_tau_rrt_star_v"] = {0.90, 2.0};  // only ~11 % behind: C6 partly
  shapes["rf"] = {1.00, 2.0};                  // as good as EXP-τ-RRT*: C7 partly
  shapes["exp_d_rrt_star"] = {1.00, 2.0};      // ties EXP-τ-RRT*: C4 not reproduced
  const StudyResults r = syntheticStudy(shapes, 1.0, 20.0, 12);  // E3 as large; 20 m³ in E1
  const StudyReport report = buildStudyReport({{"default", r}});
  EXPECT_EQ(claim(report, "C2").verdict, Verdict::kNotReproduced);
  EXPECT_EQ(claim(report, "C4").verdict, Verdict::kNotReproduced);
  EXPECT_EQ(claim(report, "C6").verdict, Verdict::kPartly);
  EXPECT_EQ(claim(report, "C7").verdict, Verdict::kPartly);
  EXPECT_EQ(claim(report, "C9").verdict, Verdict::kNotReproduced);
  EXPECT_NE(claim(report, "C9").outcomes[0].evidence.find("m³"), std::string::npos);
}

TEST(StudyReport, SlowCurvesDoNotConverge) {
  std::map<std::string, Shape> shapes;
  for (const auto& [name, s] : dissertationShapes()) shapes[name] = {s.final_volume, 40.0};
  const StudyReport report = buildStudyReport({{"slow", syntheticStudy(shapes, 0.5, 0.55, 6)}});
  EXPECT_EQ(claim(report, "C8").verdict, Verdict::kNotReproduced);
}

// An algorithm that stops early is flat at a low volume; convergence is judged on the one that
// explores most, which here is still growing.
TEST(StudyReport, AnEarlyStopIsNoConvergenceOfTheLeader) {
  std::map<std::string, Shape> shapes;
  for (const auto& [name, s] : dissertationShapes()) shapes[name] = {s.final_volume, 40.0};
  shapes["rf"] = {0.30, 0.5};  // flat from a few units on, at a third of the leader's volume
  const StudyReport report = buildStudyReport({{"near", syntheticStudy(shapes, 0.5, 0.55, 6)}});
  const ClaimResult& c8 = claim(report, "C8");
  EXPECT_EQ(c8.verdict, Verdict::kNotReproduced) << c8.outcomes[0].evidence;
  EXPECT_NE(c8.outcomes[0].evidence.find("exp_tau_rrt_star +"), std::string::npos);
  EXPECT_NE(c8.outcomes[0].evidence.find("(flattest: rf +0.00 %"), std::string::npos)
      << c8.outcomes[0].evidence;
}

TEST(StudyReport, ClaimsWithoutTheirAlgorithmsAreNotApplicableAndVerdictsCombine) {
  std::map<std::string, Shape> two = {{"exp_tau_rrt_star", {1.0, 2.0}}, {"rf", {0.5, 2.0}}};
  const StudyResults small = syntheticStudy(two, 0.5, 0.55, 6);
  const StudyResults full = syntheticStudy(dissertationShapes(), 0.5, 0.55, 12);
  const StudyReport report = buildStudyReport({{"full", full}, {"two", small}});
  ASSERT_EQ(report.labels, (std::vector<std::string>{"full", "two"}));
  const ClaimResult& c3 = claim(report, "C3");
  EXPECT_EQ(c3.outcomes[1].verdict, Verdict::kNotApplicable);
  EXPECT_EQ(c3.verdict, Verdict::kReproduced);  // n/a studies do not count
  // C9 reproduced in both (0.55 m³ in E1)
  EXPECT_EQ(claim(report, "C9").verdict, Verdict::kReproduced);

  const StudyResults big = syntheticStudy(dissertationShapes(), 0.5, 20.0, 6);
  const StudyReport mixed = buildStudyReport({{"small", full}, {"big", big}});
  EXPECT_EQ(claim(mixed, "C9").verdict, Verdict::kPartly);

  const std::string md = reportMarkdown(report);
  EXPECT_NE(md.find("| claim | dissertation | full | two | verdict |"), std::string::npos);
  EXPECT_NE(md.find("**C9**"), std::string::npos);
  EXPECT_NE(md.find("n/a"), std::string::npos);
  const std::string csv = budgetTestsCsv(report);
  EXPECT_EQ(csv.rfind("study,scene,algorithm,budget,", 0), 0u);
  TAUEX_EXPECT_ERROR(buildStudyReport({}), ErrorCode::kInvalidArgument, "studies");
}

TEST(StudyReport, ScenesStandForTheDissertationsThroughSceneAs) {
  const std::vector<std::string> ids = {"arm_E1", "arm_E2", "arm_E3"};
  const StudyResults r = syntheticStudy(dissertationShapes(), 0.5, 0.55, 12, ids);
  const StudyReport bare = buildStudyReport({{"arm", r}});
  EXPECT_EQ(claim(bare, "C2").verdict, Verdict::kNotApplicable);
  EXPECT_EQ(claim(bare, "C9").verdict, Verdict::kNotApplicable);
  EXPECT_EQ(claim(bare, "C4").verdict, Verdict::kReproduced);  // claims over every scene

  ReportOptions options;
  options.scene_as = {{"arm_E1", "E1"}, {"arm_E2", "E2"}, {"arm_E3", "E3"}};
  const StudyReport mapped = buildStudyReport({{"arm", r}}, options);
  const ClaimResult& c2 = claim(mapped, "C2");
  EXPECT_EQ(c2.verdict, Verdict::kReproduced) << c2.outcomes[0].evidence;
  EXPECT_NE(c2.outcomes[0].evidence.find("arm_E3 against arm_E1 and arm_E2"), std::string::npos);
  const ClaimResult& c9 = claim(mapped, "C9");
  EXPECT_EQ(c9.verdict, Verdict::kReproduced) << c9.outcomes[0].evidence;
  EXPECT_NE(c9.outcomes[0].evidence.find("arm_E1"), std::string::npos);
  // the same numbers as the study with the dissertation's own scene ids
  const StudyReport plain =
      buildStudyReport({{"arm", syntheticStudy(dissertationShapes(), 0.5, 0.55, 12)}});
  EXPECT_EQ(claim(plain, "C2").verdict, c2.verdict);

  options.scene_as["arm_E2"] = "E1";
  TAUEX_EXPECT_ERROR(buildStudyReport({{"arm", r}}, options), ErrorCode::kInvalidArgument,
                     "scene_as");
}

}  // namespace
}  // namespace tauex::experiments
