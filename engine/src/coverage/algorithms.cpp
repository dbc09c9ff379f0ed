#include "tauex/coverage/algorithms.hpp"

#include <algorithm>
#include <cassert>
#include <string>

#include "tauex/cost/energy.hpp"
#include "tauex/coverage/explorable_region.hpp"

namespace tauex::coverage {
namespace {

// A parameter that Algorithms 1-2 and COV declare alike, by name.
ParamSpec sharedParam(const std::string& name) {
  static const std::vector<ParamSpec> specs = {
      ParamSpec::real("step", 0.5, 0.01, 3.0, "extension step of the trees (longest edge)", "rad"),
      ParamSpec::integer("K_prime", 200, 1, 100000,
                         "RRT* samples grown from each configuration of the cover"),
      ParamSpec::real("goal_radius", 0.2, 0.0, 3.0,
                      "an RRT* node this close to a cover configuration may join it", "rad"),
      ParamSpec::real("rewire_factor", 1.1, 0.1, 10.0,
                      "RRT* neighbourhood: gamma = rewire_factor * gamma*"),
      ParamSpec::integer("explorable_samples", kDefaultExplorableSamples, 0, 1000000,
                         "valid configurations sampled to estimate the explorable region (a "
                         "sampled under-approximation: the union of what they see)"),
  };
  const auto it = std::find_if(specs.begin(), specs.end(), [&](const ParamSpec& s) {
    return s.name == name;
  });
  assert(it != specs.end());
  return *it;
}

std::vector<ParamSpec> coverageParams(bool optimal) {
  std::vector<ParamSpec> p = {
      ParamSpec::integer("K", 300, 1, 100000, "RRT samples grown from q_init"),
      sharedParam("step"),
      ParamSpec::text("cost", "ed", {"ed", "ista"}, "edge cost c the paths are costed with"),
      ParamSpec::real("resolution", 0.04, 0.01, 0.5, "edge of the goal-region cells", "m"),
      ParamSpec::real("coverage_target", 1.0, 0.01, 1.0,
                      "required fraction of the coverable goal cells"),
      ParamSpec::text("coverage", "sensor", {"sensor", "tool"},
                      "F(q): what the wrist sensor sees, or the tool footprint"),
      ParamSpec::real("tool_radius", 0.1, 0.001, 1.0, "radius of the tool footprint", "m"),
      ParamSpec::real("speed", 0.5, 0.05, 3.0, "average joint speed of the execution", "rad/s"),
      ParamSpec::text("goal", "box", {"box", "explorable"},
                      "goal region: the scene's coverage_goal box, or the explorable region (the "
                      "workspace cells the sensor sees from some sampled valid configuration)"),
      sharedParam("explorable_samples"),
  };
  for (const char* name : {"K_prime", "goal_radius", "rewire_factor"}) {
    if (optimal) p.push_back(sharedParam(name));
  }
  return p;
}

// The coverage algorithms with their planners, in the order users see them.
struct CoverageAlgorithm {
  AlgorithmInfo info;
  CoveragePlan plan;
};

const std::vector<CoverageAlgorithm>& coverageAlgorithmEntries() {
  static const std::vector<CoverageAlgorithm> all = {
      {{"cover_rrt", "coverage", "Cover-RRT",
        "Algorithm 1: grow an RRT from q_init; if its nodes cover the goal region, walk the tree "
        "in preorder",
        coverageParams(false)},
       &coverRrt},
      {{"cover_optimal", "coverage", "Cover-optimal",
        "Algorithm 2: the RRT, greedy set cover of its nodes, RRT* paths between the chosen "
        "configurations and a TSP tour over them",
        coverageParams(true)},
       &coverOptimal},
  };
  return all;
}

}  // namespace

const std::vector<AlgorithmInfo>& coverageAlgorithms() {
  static const std::vector<AlgorithmInfo> all = infosOf(coverageAlgorithmEntries());
  return all;
}

CoveragePlan coveragePlan(const std::string& name) {
  return findEntry(coverageAlgorithmEntries(), coverageAlgorithms(), name, "coverage").plan;
}

const AlgorithmInfo& covAlgorithm() {
  static const AlgorithmInfo info = {
      "cov",
      "exploration",
      "COV",
      "Reference with full knowledge of the scene: Algorithm 2 covers the explorable region, "
      "then its whole path is executed, sensing into the map at every vertex",
      {
          ParamSpec::integer("K", 3000, 1, 100000,
                             "RRT samples grown from the start (the dissertation's K = 3000)"),
          ParamSpec::integer("K_prime", 3000, 1, 100000,
                             "RRT* samples grown from each configuration of the cover (the "
                             "dissertation's K' = K = 3000)"),
          sharedParam("step"),
          sharedParam("goal_radius"),
          sharedParam("rewire_factor"),
          ParamSpec::text("cost", "ista", {"ed", "ista"},
                          "edge cost c of the RRT* paths and the tour (Table 5.1: ISTA)"),
          ParamSpec::real("resolution", 0.04, 0.02, 0.2,
                          "octree cell size, also the edge of the explorable-region cells", "m"),
          sharedParam("explorable_samples"),
          ParamSpec::real("coverage_target", 1.0, 0.01, 1.0,
                          "required fraction of the explorable cells that the RRT's nodes see"),
          ParamSpec::real("speed", 0.5, 0.05, 3.0,
                          "average joint speed at which the path is executed", "rad/s"),
          ParamSpec::real("sense_step", 0.0, 0.0, 3.0,
                          "also sense every sense_step of joint-space travel along the path (0: "
                          "only at path vertices and at the end)",
                          "rad"),
          ParamSpec::boolean("whole_path", true,
                             "execute the whole coverage path, past the energy and time budgets "
                             "(the dissertation's COV; a study reads the explored volume at each "
                             "budget off the trace); false: a budget stops the path mid-way, as "
                             "for the other algorithms"),
          cost::dynamicsParam(),
      }};
  return info;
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
