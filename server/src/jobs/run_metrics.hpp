#pragma once

#include <nlohmann/json.hpp>

#include "tauex/runs/run.hpp"

namespace tauex::server {

/// The figures of a run's outcome, as GET /runs/{id} reports them under `metrics` and `tauex run`
/// writes them into summary.json. Exploration: explored_m3, unknown_m3, free_m3, occupied_m3,
/// energy, time_s, steps, scans, max_torque_ratio, torque_exceeded, wall_time_s and the
/// algorithm's own (Finished::metrics). Coverage: set_size, tree_size, goal_cells,
/// coverable_cells, covered_cells, covered_fraction, covered_fraction_coverable, covered_m3,
/// goal_m3, path_vertices, path_cost, ed_length, ista_cost, energy, time_s, admissible,
/// planning_time_s, wall_time_s, and for Algorithm 2 tsp_method and fallback_paths.
nlohmann::json outcomeMetrics(const runs::RunOutcome& outcome);

}  // namespace tauex::server
