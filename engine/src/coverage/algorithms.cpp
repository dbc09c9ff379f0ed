#include "tauex/coverage/algorithms.hpp"

namespace tauex::coverage {
namespace {

std::vector<ParamSpec> coverageParams(bool optimal) {
  std::vector<ParamSpec> p = {
      ParamSpec::integer("K", 300, 1, 100000, "RRT samples grown from q_init"),
      ParamSpec::real("step", 0.5, 0.01, 3.0, "extension step of the trees (longest edge)", "rad"),
      ParamSpec::text("cost", "ed", {"ed", "ista"}, "edge cost c the paths are costed with"),
      ParamSpec::real("resolution", 0.04, 0.01, 0.5, "edge of the goal-region cells", "m"),
      ParamSpec::real("coverage_target", 1.0, 0.01, 1.0,
                      "required fraction of the coverable goal cells"),
      ParamSpec::text("coverage", "sensor", {"sensor", "tool"},
                      "F(q): what the wrist sensor sees, or the tool footprint"),
      ParamSpec::real("tool_radius", 0.1, 0.001, 1.0, "radius of the tool footprint", "m"),
      ParamSpec::real("speed", 0.5, 0.05, 3.0, "average joint speed of the execution", "rad/s"),
  };
  if (optimal) {
    p.push_back(ParamSpec::integer("K_prime", 200, 1, 100000,
                                   "RRT* samples grown from each configuration of the cover"));
    p.push_back(ParamSpec::real("goal_radius", 0.2, 0.0, 3.0,
                                "an RRT* node this close to a cover configuration may join it",
                                "rad"));
    p.push_back(ParamSpec::real("rewire_factor", 1.1, 0.1, 10.0,
                                "RRT* neighbourhood: gamma = rewire_factor * gamma*"));
  }
  return p;
}

}  // namespace

const std::vector<AlgorithmInfo>& coverageAlgorithms() {
  static const std::vector<AlgorithmInfo> all = {
      {"cover_rrt", "coverage", "Cover-RRT",
       "Algorithm 1: grow an RRT from q_init; if its nodes cover the goal region, walk the tree "
       "in preorder",
       coverageParams(false)},
      {"cover_optimal", "coverage", "Cover-optimal",
       "Algorithm 2: the RRT, greedy set cover of its nodes, RRT* paths between the chosen "
       "configurations and a TSP tour over them",
       coverageParams(true)},
  };
  return all;
}

CoverageSettings coverageSettings(const ParamSet& params) {
  CoverageSettings s;
  s.K = params.getInt("K");
  s.step = params.getDouble("step");
  s.coverage_target = params.getDouble("coverage_target");
  if (params.has("K_prime")) s.K_prime = params.getInt("K_prime");
  if (params.has("goal_radius")) s.goal_radius = params.getDouble("goal_radius");
  if (params.has("rewire_factor")) s.rewire_factor = params.getDouble("rewire_factor");
  return s;
}

}  // namespace tauex::coverage
