#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tauex/core/algorithm_info.hpp"
#include "tauex/experiments/study_definition.hpp"

namespace tauex::server {

/// A checked POST /api/v1/experiments body.
struct ExperimentRequest {
  experiments::ExplorationStudyDefinition definition;
  std::string label;
};

/// The energy unit of a study (its known scenes, and its robot if it names one) when the body
/// gives none [N²·m²·s].
using EnergyUnitOfScenes =
    std::function<double(const experiments::ExplorationStudyDefinition& definition)>;

/// Reads and checks an experiment body {algorithms?, scenes?, seeds?, budgets?, energy_unit?,
/// params?, robot?, label?} (robot: an id run in every scene instead of the scene's own; the
/// caller checks that it exists and fits): algorithms and scenes are arrays of names (default:
/// experiments::studyAlgorithms(available); E1, E2, E3), seeds an array of integers ≥ 0 or a
/// list string such as "1-10,12" (default "1-50"), budgets [energy units] an array of numbers or a
/// grid string "START:STOP:STEP" / "0,1,2" (default "0:30:0.5"), energy_unit [N²·m²·s] a positive
/// number (default: `default_energy_unit` of the scenes, the unit of their robot), params an object
/// of numeric overrides (sorted by name, as the CLI sorts them), label at most 200 characters. Then
/// the engine's own check (experiments::validateStudy), the scenes against `scenes`, and the number
/// of runs (algorithms × scenes × seeds) against `max_runs`. \throws tauex::Error invalid_argument
/// naming the field (wrong type, unknown key, bad list,
///         duplicate, empty), unknown_algorithm, invalid_parameter ("params.NAME"),
///         unknown_scene ("scenes[i]"); HttpError 422 too_many_experiment_runs.
ExperimentRequest experimentRequestFromJson(const nlohmann::json& body,
                                            const std::vector<AlgorithmInfo>& available,
                                            const std::vector<std::string>& scenes,
                                            std::size_t max_runs,
                                            const EnergyUnitOfScenes& default_energy_unit);

}  // namespace tauex::server
