#pragma once

#include <nlohmann/json.hpp>

#include "tauex/core/algorithm_info.hpp"
#include "tauex/core/run_request.hpp"
#include "tauex/io/catalog.hpp"

namespace tauex::io {

/// Reads and checks a run request (the scenario JSON of `tauex run` and `POST /runs`):
/// {"kind": "exploration", "robot": "arm6", "scene": "E1", "algorithm": "exp_tau_rrt_star",
///  "params": {"K": 3000, ...}, "budget": {"energy_max": .., "time_max": ..}, "seed": 1,
///  "label": ".."}. `kind` defaults to exploration, `robot` to the scene's robot; unknown keys,
/// unknown robots, scenes or algorithms and parameters outside their ranges are errors naming
/// the field.
/// \throws tauex::Error (invalid_scenario, unknown_robot, unknown_scene, unknown_algorithm,
///         invalid_parameter).
/// `algorithms` are the algorithms a caller offers (e.g. exploration::explorationAlgorithms()).
RunRequest runRequestFromJson(const nlohmann::json& j, const Catalog& catalog,
                              const std::vector<AlgorithmInfo>& algorithms);

/// The request as JSON, parameters with their values (defaults included).
nlohmann::json runRequestToJson(const RunRequest& request);

/// A ParamSet's values as a JSON object.
nlohmann::json paramsToJson(const ParamSet& params);

/// Sets parameters from a JSON object, each checked against its declaration.
/// \throws tauex::Error (invalid_parameter) naming "<where>.<name>".
void paramsFromJson(const nlohmann::json& j, ParamSet& params, const std::string& where);

/// A parameter declaration as JSON: {name, type, doc, unit, default, and min/max (numbers) or
/// choices (strings; empty: any value)}.
nlohmann::json toJson(const ParamSpec& spec);

}  // namespace tauex::io
