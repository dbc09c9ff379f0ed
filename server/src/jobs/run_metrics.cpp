#include "jobs/run_metrics.hpp"

#include "stream/stream_encoder.hpp"
#include "tauex/coverage/tsp.hpp"

namespace tauex::server {

nlohmann::json outcomeMetrics(const runs::RunOutcome& outcome) {
  if (outcome.coverage) {
    const coverage::CoverageRunSummary& s = *outcome.coverage;
    const coverage::CoverageResult& r = s.result;
    nlohmann::json m = {{"set_size", r.set_size},
                        {"tree_size", r.tree_size},
                        {"goal_cells", r.goal_cells},
                        {"coverable_cells", r.coverable_cells},
                        {"covered_cells", r.covered_cells},
                        {"covered_fraction", r.covered_fraction},
                        {"covered_fraction_coverable", r.covered_fraction_coverable},
                        {"covered_m3", s.covered_volume},
                        {"goal_m3", s.goal_volume},
                        {"path_vertices", r.path.size()},
                        {"path_cost", r.path_cost},
                        {"ed_length", s.ed_length},
                        {"ista_cost", s.ista_cost},
                        {"energy", s.energy},
                        {"time_s", s.duration_s},
                        {"admissible", s.admissible},
                        {"planning_time_s", r.time_s},
                        {"wall_time_s", s.wall_time_s}};
    if (r.success && r.tsp_method) {
      m["tsp_method"] = coverage::tspMethodName(*r.tsp_method);
      m["fallback_paths"] = r.fallback_paths;
    }
    return m;
  }
  const Finished& fin = outcome.finished;
  nlohmann::json m = volumesJson(fin.volumes);
  m.update({{"energy", fin.energy},
            {"time_s", fin.t},
            {"steps", fin.steps},
            {"scans", fin.scans},
            {"max_torque_ratio", fin.max_torque_ratio},
            {"torque_exceeded", fin.max_torque_ratio > 1.0},
            {"wall_time_s", outcome.wall_time_s}});
  for (const auto& [name, value] : fin.metrics) m[name] = value;
  return m;
}

}  // namespace tauex::server
