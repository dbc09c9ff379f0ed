#include "jobs/coverage_executor.hpp"

#include "tauex/coverage/algorithms.hpp"
#include "tauex/coverage/coverage_run.hpp"

namespace tauex::server {

RunSummary CoverageExecutor::run(const Scenario& scenario, EventSink& sink, CancelToken& cancel) {
  exploration::RunRequest request;
  request.kind = "coverage";
  request.robot = scenario.robot->id();
  request.scene = scenario.scene->id;
  request.algorithm = scenario.algorithm;
  request.params = scenario.params;
  request.seed = scenario.seed;
  const coverage::CoverageRunSummary s =
      coverage::runCoverage(scenario.robot, scenario.scene, request, sink, &cancel);

  RunSummary summary;
  summary.stop_reason = s.result.success ? "completed" : "failed";
  if (!s.result.success) {
    summary.status = "failed";
    summary.error = s.result.message;
  }
  summary.metrics = {{"set_size", s.result.set_size},
                     {"covered_fraction", s.result.covered_fraction},
                     {"covered_m3", s.covered_volume},
                     {"goal_m3", s.goal_volume},
                     {"ed_length", s.ed_length},
                     {"ista_cost", s.ista_cost},
                     {"energy", s.energy},
                     {"time_s", s.duration_s},
                     {"admissible", s.admissible},
                     {"wall_time_s", s.wall_time_s}};
  return summary;
}

void addCoverageAlgorithms(AlgorithmRegistry& registry) {
  for (const auto& a : coverage::coverageAlgorithms()) {
    registry.add({a.name, a.kind, a.summary, a.params, [] {
                    return std::make_unique<CoverageExecutor>();
                  }});
  }
}

}  // namespace tauex::server
