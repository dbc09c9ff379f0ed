#pragma once

#include <map>
#include <string>
#include <vector>

#include "tauex/experiments/statistics.hpp"
#include "tauex/experiments/study_files.hpp"

// A study's results: curves, thresholds and figures from its run files, and their tables.

namespace tauex::experiments {

/// Explored volume statistics of one algorithm in one scene at one budget.
struct StudyCurvePoint {
  double budget = 0.0;  ///< [energy units]
  double energy = 0.0;  ///< [N²·m²·s]
  SampleStats volume;   ///< over seeds [m³]
};

struct StudyCurve {
  std::string algorithm;
  std::string scene;
  std::vector<StudyCurvePoint> points;      ///< one per budget of the grid
  std::map<std::string, int> stop_reasons;  ///< how the runs ended
};

/// The energy one algorithm's mean curve needs to reach a fraction of the reference volume.
struct StudyThreshold {
  std::string algorithm;
  std::string scene;
  double fraction = 0.0;  ///< 0.90, 0.95, 0.99
  bool reached = false;   ///< within the largest budget
  double energy = 0.0;  ///< smallest energy [N²·m²·s] where the mean volume ≥ fraction × ref
  double budget = 0.0;  ///< the same in energy units
};

struct StudyResults {
  ExplorationStudyDefinition definition;
  std::vector<StudyCurve> curves;  ///< algorithms × scenes in definition order (scene-major)
  /// Per scene: the reference of the thresholds [m³], the scene's explorable volume (fixed
  /// before any run, independent of the algorithms). Only when a scene has none (traces
  /// aggregated without their study directory), the largest mean explored volume any
  /// algorithm reached at the largest budget, and reference_basis says so.
  std::map<std::string, double> reference_volume;
  /// Per scene: "explorable" or "largest_mean".
  std::map<std::string, std::string> reference_basis;
  /// Per scene with one: its explorable volume as the study computed it.
  std::map<std::string, StudyExplorable> explorable;
  std::vector<StudyThreshold> thresholds;  ///< per scene, algorithm, fraction
  std::vector<StudyRunTrace> runs;         ///< in study order
  double run_wall_time_s = 0.0;            ///< sum of the runs' wall times (a timing field)
};

/// The runs of one algorithm in one scene, in study order.
std::vector<const StudyRunTrace*> runsOf(const StudyResults& results, const std::string& algorithm,
                                         const std::string& scene);

/// Aggregates the traces of every run of the study.
/// \throws tauex::Error (invalid_argument) if a run is missing or duplicated.
StudyResults aggregateStudy(const ExplorationStudyDefinition& definition,
                            const std::vector<StudyRunTrace>& traces,
                            const std::map<std::string, StudyExplorable>& explorable = {});

/// Reads every run of the study and the scenes' explorable volumes from DIR and aggregates
/// them.
/// \throws tauex::Error (invalid_argument) listing how many and which runs are missing.
StudyResults loadStudyResults(const ExplorationStudyDefinition& definition, const std::string& dir);

/// One figure of the study: the algorithms it compares, in one scene, up to a budget.
struct StudyFigure {
  std::string name;   ///< file stem, e.g. "fig5_5_variants_E1"
  std::string title;  ///< dissertation figure it reproduces, e.g. "Fig. 5.5"
  std::string scene;
  std::vector<std::string> algorithms;
  double max_budget = 0.0;  ///< [energy units]
};

/// The figures of a study: per scene the Algorithm 5 variants up to 10 units (Figs. 5.5, 5.6,
/// 5.7 for E1, E2, E3) and EXP-τ-RRT* against every other algorithm over the whole grid (Fig.
/// 5.8 for E1), each only if the study has at least one of its algorithms.
std::vector<StudyFigure> studyFigures(const ExplorationStudyDefinition& definition);

/// Writes curves.csv (every point), thresholds.csv, runs.csv (one row per run: algorithm,
/// scene, seed, stop_reason, steps, energy, time_s, explored, scans, max_torque_ratio,
/// torque_exceeded; the last three empty for runs that did not record them) and per figure
/// NAME.csv and
/// NAME.svg (mean explored volume with its 95 % confidence band against J_max) into `dir`.
/// Output depends only on the results without their timing fields.
/// \throws tauex::Error (io_error).
void writeStudyTables(const StudyResults& results, const std::string& dir);

}  // namespace tauex::experiments
