#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "tauex/experiments/study_definition.hpp"

// What a study keeps on disk: a file per run (its trace) and per scene (its explorable volume),
// and how shard directories merge.

namespace tauex::experiments {

/// One sensing of a run: cumulative true energy [N²·m²·s], explored volume [m³], simulated
/// time [s] and the iteration it belongs to.
struct TracePoint {
  double energy = 0.0;
  double explored = 0.0;
  double t = 0.0;
  int step = 0;
};

/// What a study keeps of one run (the file DIR/runs/<algorithm>/<scene>/<seed>.csv).
struct StudyRunTrace {
  StudyRunKey key;
  std::string config;  ///< the resolved request (budget, every parameter): a resume must match
  std::string stop_reason;
  int steps = 0;
  double energy = 0.0;      ///< at the end [N²·m²·s]
  double energy_max = 0.0;  ///< the run's budget [N²·m²·s]
  double time_s = 0.0;      ///< simulated [s]
  double explored = 0.0;    ///< at the end [m³]
  double wall_time_s = 0.0;
  /// Sensor scans the run integrated (Finished::scans) and its torque admissibility
  /// (Finished::max_torque_ratio: max over the run of |τ_i| / limit_i); absent in run files
  /// written before they were recorded.
  std::optional<int> scans;
  std::optional<double> max_torque_ratio;
  std::map<std::string, double> metrics;  ///< Finished::metrics (e.g. COV's cover_size)
  std::vector<TracePoint> points;         ///< every sensing, in order
};

/// Writes `text` to a temporary file beside `path` (creating the directories it lies in) and
/// renames it into place, so the file either exists complete or not at all.
/// \throws tauex::Error (io_error) if it cannot be written.
void writeFileAtomically(const std::string& path, const std::string& text);

/// DIR/runs/<algorithm>/<scene>/<seed>.csv
std::string runFilePath(const std::string& dir, const StudyRunKey& key);

/// Writes a trace as CSV (header lines "# key,value" — scans and max_torque_ratio only when
/// present —, then energy,explored,t,step rows with 17
/// significant digits, so reading it back gives the same doubles), to a temporary file renamed
/// into place, so the file either exists complete or not at all.
/// \throws tauex::Error (io_error) if it cannot be written.
void writeRunTrace(const std::string& path, const StudyRunTrace& trace);

/// Reads a file written by writeRunTrace. \throws tauex::Error (io_error / parse_error naming
/// the file) if it is missing or malformed.
StudyRunTrace readRunTrace(const std::string& path);

/// The explored volume [m³] of a run when its energy crossed `energy` [N²·m²·s]: that of the
/// last sensing whose energy is at most `energy`. The sensing where a run stopped at its own
/// energy budget (one control step past it) counts as taken at the budget, so at the run's
/// budget the value equals that of a run with exactly that budget. Non-decreasing in `energy`.
double exploredAt(const StudyRunTrace& trace, double energy);

/// A scene's explorable volume as a study keeps it (DIR/explorable/<scene>.csv): the reference
/// of the study's thresholds, fixed by the scene, its robot and the map resolution.
struct StudyExplorable {
  std::string scene;
  std::string robot;
  double resolution = 0.0;  ///< [m]
  long long samples = 0;    ///< asked for
  ExplorableVolume volume;
};

/// DIR/explorable/<scene>.csv.
std::string explorableFilePath(const std::string& dir, const std::string& scene);

/// Writes / reads a scene's explorable volume (lines "key,value", doubles with 17 significant
/// digits), atomically like run files.
/// \throws tauex::Error (io_error / parse_error naming the file).
void writeExplorable(const std::string& path, const StudyExplorable& explorable);
StudyExplorable readExplorable(const std::string& path);

/// The runs of the study not present in DIR (in study order).
std::vector<StudyRunKey> missingRuns(const ExplorationStudyDefinition& definition,
                                     const std::string& dir);

/// Copies the run files and explorable volumes of each of `shard_dirs` into `out_dir`
/// (atomically per file). The same
/// run in two shard directories must have identical traces apart from wall time.
/// \throws tauex::Error (invalid_argument) if two copies of a run differ; io_error.
/// \return the number of run files in out_dir afterwards that belong to the study.
long mergeRunFiles(const ExplorationStudyDefinition& definition,
                   const std::vector<std::string>& shard_dirs, const std::string& out_dir);

}  // namespace tauex::experiments
