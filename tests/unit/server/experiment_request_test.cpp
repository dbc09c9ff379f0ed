#include "jobs/experiment_request.hpp"

#include <gtest/gtest.h>

#include "http/problem.hpp"
#include "tauex/io/catalog.hpp"
#include "tauex/robot/holding_torque.hpp"
#include "tauex/runs/run.hpp"
#include "testing/matchers.hpp"

namespace tauex::server {
namespace {

const std::vector<std::string> kScenes = {"E1", "E2", "E3", "four_spheres"};

const io::Catalog& catalog() {
  static const io::Catalog c = io::Catalog::load(io::Catalog::defaultDir());
  return c;
}

// The server's rule: the unit of the scenes' robot.
double unitOf(const experiments::ExplorationStudyDefinition& d) {
  std::vector<std::shared_ptr<const robot::RobotModel>> robots;
  for (const auto& s : d.scenes) {
    robots.push_back(catalog().robot(d.robot.empty() ? catalog().scene(s).scene->robot : d.robot));
  }
  return experiments::studyEnergyUnit(robots, "energy_unit");
}

ExperimentRequest parse(const nlohmann::json& body, std::size_t max_runs = 2000) {
  return experimentRequestFromJson(body, runs::explorationRunAlgorithms(), kScenes, max_runs,
                                   unitOf);
}

TEST(ExperimentRequest, DefaultsAreThoseOfTheCli) {
  const ExperimentRequest r = parse(nlohmann::json::object());
  // Table 5.1's algorithms, MER as the dissertation's C-space variant.
  EXPECT_EQ(r.definition.algorithms,
            (std::vector<std::string>{"exp_tau_rrt_star", "exp_tau_rrt", "exp_d_rrt_star",
                                      "exp_tau_rrt_star_v", "rf", "mer_cspace", "set", "cov"}));
  EXPECT_EQ(r.definition.algorithms,
            experiments::studyAlgorithms(runs::explorationRunAlgorithms()));
  EXPECT_EQ(r.definition.scenes, (std::vector<std::string>{"E1", "E2", "E3"}));
  EXPECT_EQ(r.definition.seeds, experiments::parseSeedList("1-50", "seeds"));
  EXPECT_EQ(r.definition.budgets, experiments::parseBudgetList("0:30:0.5", "budgets"));
  EXPECT_EQ(r.definition.budgets.size(), 61u);
  // The unit of the scenes' robot, fixed by the robot alone.
  EXPECT_EQ(r.definition.energy_unit, robot::holdingEnergyUnit(*catalog().robot("arm6")));
  EXPECT_TRUE(r.definition.params.empty());
  EXPECT_EQ(r.label, "");
}

TEST(ExperimentRequest, ArraysAndCliStringsGiveTheSameDefinition) {
  const ExperimentRequest arrays = parse({{"algorithms", {"rf", "exp_tau_rrt_star"}},
                                          {"scenes", {"E1"}},
                                          {"seeds", {1, 2, 3, 7}},
                                          {"budgets", {0, 0.5, 1, 1.5}},
                                          {"energy_unit", 100},
                                          {"params", {{"max_iterations", 3}, {"K", 20}}},
                                          {"label", "tiny"}});
  const ExperimentRequest strings = parse({{"algorithms", {"rf", "exp_tau_rrt_star"}},
                                           {"scenes", {"E1"}},
                                           {"seeds", "1-3,7"},
                                           {"budgets", "0:1.5:0.5"},
                                           {"energy_unit", 100},
                                           {"params", {{"K", 20}, {"max_iterations", 3}}},
                                           {"label", "tiny"}});
  EXPECT_EQ(arrays.definition, strings.definition);
  EXPECT_EQ(arrays.definition.algorithms, (std::vector<std::string>{"rf", "exp_tau_rrt_star"}));
  EXPECT_EQ(arrays.definition.seeds, (std::vector<std::uint64_t>{1, 2, 3, 7}));
  // Overrides sorted by name, as `tauex experiment exploration --params` sorts them.
  ASSERT_EQ(arrays.definition.params.size(), 2u);
  EXPECT_EQ(arrays.definition.params[0].first, "K");
  EXPECT_EQ(arrays.definition.params[1].first, "max_iterations");
  EXPECT_EQ(arrays.label, "tiny");
}

TEST(ExperimentRequest, BadFieldsAreNamed) {
  using E = ErrorCode;
  TAUEX_EXPECT_ERROR(parse(nlohmann::json::array()), E::kInvalidArgument, "body");
  TAUEX_EXPECT_ERROR(parse({{"sed", 1}}), E::kInvalidArgument, "sed");
  TAUEX_EXPECT_ERROR(parse({{"algorithms", "rf"}}), E::kInvalidArgument, "algorithms");
  TAUEX_EXPECT_ERROR(parse({{"algorithms", nlohmann::json::array()}}), E::kInvalidArgument,
                     "algorithms");
  TAUEX_EXPECT_ERROR(parse({{"algorithms", {"rf", 3}}}), E::kInvalidArgument, "algorithms[1]");
  TAUEX_EXPECT_ERROR(parse({{"algorithms", {"rf", "nope"}}}), E::kUnknownAlgorithm,
                     "algorithms[1]");
  // A coverage algorithm is not an exploration algorithm of the study.
  TAUEX_EXPECT_ERROR(parse({{"algorithms", {"cover_rrt"}}}), E::kUnknownAlgorithm, "algorithms[0]");
  TAUEX_EXPECT_ERROR(parse({{"algorithms", {"rf", "rf"}}}), E::kInvalidArgument, "algorithms");
  TAUEX_EXPECT_ERROR(parse({{"scenes", {"E1", "E9"}}}), E::kUnknownScene, "scenes[1]");
  TAUEX_EXPECT_ERROR(parse({{"scenes", {"E1", "E1"}}}), E::kInvalidArgument, "scenes");
  TAUEX_EXPECT_ERROR(parse({{"seeds", {1, -2}}}), E::kInvalidArgument, "seeds[1]");
  TAUEX_EXPECT_ERROR(parse({{"seeds", {1, 1.5}}}), E::kInvalidArgument, "seeds[1]");
  TAUEX_EXPECT_ERROR(parse({{"seeds", {1, 1}}}), E::kInvalidArgument, "seeds");
  TAUEX_EXPECT_ERROR(parse({{"seeds", "5-1"}}), E::kInvalidArgument, "seeds");
  TAUEX_EXPECT_ERROR(parse({{"seeds", 3}}), E::kInvalidArgument, "seeds");
  TAUEX_EXPECT_ERROR(parse({{"budgets", {0, 2, 1}}}), E::kInvalidArgument, "budgets[2]");
  TAUEX_EXPECT_ERROR(parse({{"budgets", {-1}}}), E::kInvalidArgument, "budgets[0]");
  TAUEX_EXPECT_ERROR(parse({{"budgets", "0:1:0"}}), E::kInvalidArgument, "budgets");
  TAUEX_EXPECT_ERROR(parse({{"budgets", nlohmann::json::array()}}), E::kInvalidArgument, "budgets");
  TAUEX_EXPECT_ERROR(parse({{"energy_unit", 0}}), E::kInvalidArgument, "energy_unit");
  TAUEX_EXPECT_ERROR(parse({{"energy_unit", "320"}}), E::kInvalidArgument, "energy_unit");
  TAUEX_EXPECT_ERROR(parse({{"params", {{"K", 1}}}}), E::kInvalidParameter, "params.K");
  TAUEX_EXPECT_ERROR(parse({{"params", {{"K", "many"}}}}), E::kInvalidParameter, "params.K");
  TAUEX_EXPECT_ERROR(parse({{"params", {{"no_such_param", 1}}}}), E::kInvalidParameter,
                     "params.no_such_param");
  TAUEX_EXPECT_ERROR(parse({{"params", 3}}), E::kInvalidParameter, "params");
  TAUEX_EXPECT_ERROR(parse({{"label", std::string(201, 'x')}}), E::kInvalidArgument, "label");
}

TEST(ExperimentRequest, TheRunCapIsAProblemOfItsOwn) {
  const nlohmann::json body = {
      {"algorithms", {"rf", "mer"}}, {"scenes", {"E1", "E2"}}, {"seeds", "1-5"}};
  EXPECT_NO_THROW(parse(body, 20));  // 2 x 2 x 5 = 20
  try {
    parse(body, 19);
    ADD_FAILURE() << "accepted 20 runs with a cap of 19";
  } catch (const HttpError& e) {
    EXPECT_EQ(e.problem().status, 422);
    EXPECT_EQ(e.problem().code, "too_many_experiment_runs");
    EXPECT_NE(e.problem().detail.find("20 runs"), std::string::npos) << e.problem().detail;
  }
}

TEST(ExperimentRequest, SeedsAreCountedBeforeTheListIsExpanded) {
  // 300 ranges of 100000 seeds: 3e7 seeds, refused from the count (expanding them took GBs).
  std::string ranges;
  for (int i = 0; i < 300; ++i) {
    ranges +=
        (i ? "," : "") + std::to_string(i * 100000) + "-" + std::to_string(i * 100000 + 99999);
  }
  try {
    parse({{"algorithms", {"rf"}}, {"scenes", {"E1"}}, {"seeds", ranges}});
    ADD_FAILURE() << "accepted 3e7 seeds";
  } catch (const HttpError& e) {
    EXPECT_EQ(e.problem().code, "too_many_experiment_runs");
    EXPECT_NE(e.problem().detail.find("30000000 seeds"), std::string::npos) << e.problem().detail;
    ASSERT_EQ(e.problem().errors.size(), 1u);
    EXPECT_EQ(e.problem().errors[0].path, "seeds");
  }
  // At the cap exactly it is accepted; the count matches the expanded list.
  EXPECT_EQ(parse({{"algorithms", {"rf"}}, {"scenes", {"E1"}}, {"seeds", "1-1000,2001-3000"}})
                .definition.seeds.size(),
            2000u);
  EXPECT_THROW(parse({{"algorithms", {"rf"}}, {"scenes", {"E1"}}, {"seeds", "1-1000,2001-3001"}}),
               HttpError);
  // A range the parser refuses is still its error, not the cap's.
  TAUEX_EXPECT_ERROR(parse({{"algorithms", {"rf"}}, {"scenes", {"E1"}}, {"seeds", "5-1"}}),
                     ErrorCode::kInvalidArgument, "seeds");
}

}  // namespace
}  // namespace tauex::server
