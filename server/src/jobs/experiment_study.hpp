#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "tauex/experiments/exploration_study.hpp"

// The one reader and writer of exploration study directories (study.json, results.json and
// the tables and figures) for both `tauex experiment exploration|merge` and the server's
// experiments resource, so the two write the same files. It depends on the engine only (no
// server state), which is why the command line may use it.

namespace tauex::server {

/// The definition as study.json and results.json record it: {algorithms, scenes, seeds,
/// budgets [energy units], energy_unit [N²·m²·s], params {name: value}} (the format of
/// `tauex experiment exploration`, so a server experiment's directory is a CLI study directory).
nlohmann::json studyDefinitionJson(const experiments::ExplorationStudyDefinition& definition);

/// Reads a definition written by studyDefinitionJson.
/// \throws tauex::Error parse_error naming `where` if the document is not one.
experiments::ExplorationStudyDefinition studyDefinitionFromJson(const nlohmann::json& j,
                                                                const std::string& where);

/// The definition recorded in DIR/study.json.
/// \throws tauex::Error invalid_argument if DIR has no study.json; parse_error if it is not a
///         study manifest.
experiments::ExplorationStudyDefinition readStudyManifest(const std::string& dir);

/// Makes DIR a directory of this study: creates it and writes DIR/study.json, or checks that
/// the study.json already there records the same definition.
/// \throws tauex::Error invalid_argument if DIR holds another study; io_error.
void claimStudyDirectory(const std::string& dir,
                         const experiments::ExplorationStudyDefinition& definition);

/// results.json of a finished study, in the format `tauex experiment exploration` writes:
/// definition, energy unit and its basis, reference volumes, curves (mean, std, ci95, n of the
/// explored volume [m³] per algorithm, scene and budget), thresholds, figures, runs, timing.
nlohmann::json studyResultsJson(const experiments::StudyResults& results);

/// Writes the study's tables and figures (experiments::writeStudyTables) and results.json into
/// DIR, each file atomically.
/// \throws tauex::Error io_error.
void writeStudyResults(const std::string& dir, const experiments::StudyResults& results);

}  // namespace tauex::server
