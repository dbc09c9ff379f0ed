#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "tauex/core/algorithm_info.hpp"
#include "tauex/core/cancel.hpp"
#include "tauex/core/events.hpp"
#include "tauex/experiments/explorable_volume.hpp"
#include "tauex/exploration/explorer.hpp"
#include "tauex/geometry/scene.hpp"
#include "tauex/robot/robot_model.hpp"

namespace tauex::experiments {

/// The chapter-5 study (Figs. 5.5–5.8): algorithms × scenes × seeds, each run once to the
/// largest energy budget; the explored volume at every smaller budget is read off the run's
/// trace (the volume of the last sensing whose energy is at most that budget), so the budget
/// grid costs no extra runs.
///
/// Energies are stated in "energy units" like the dissertation's axes. The unit is fixed before
/// any run, from the robot alone: by default the energy of holding the study's robot still for
/// one second in its heaviest pose (robot::holdingEnergyUnit; 0 in a definition means "not
/// resolved yet", see studyEnergyUnit), or a number given by the user.
///
/// The protocol every algorithm shares (studyRequest): each senses every kStudySenseStep of
/// joint travel along every executed path, and stops naturally when no configuration has a
/// predicted gain of a whole octree cell (min_gain = half a cell's volume), unless the
/// definition's params say otherwise.
struct ExplorationStudyDefinition {
  std::vector<std::string> algorithms;  ///< in plot and output order
  std::vector<std::string> scenes;      ///< scene names
  std::vector<std::uint64_t> seeds;
  std::vector<double> budgets;  ///< J_max grid [energy units], ≥ 0, strictly increasing
  double energy_unit = 0.0;     ///< N²·m²·s per energy unit (> 0 once resolved)
  /// Empty: each scene runs with its own robot. Otherwise every scene runs with this robot,
  /// placed at the scene's base (the caller builds the StudyEnvironment's scenes with
  /// io::placeRobot), e.g. the same arm with another sensor.
  std::string robot;
  /// Configurations scanned for each scene's explorable volume, the thresholds' reference.
  long long explorable_samples = kDefaultExplorableSamples;
  /// Numeric parameter overrides (name, value), applied to every algorithm that declares the
  /// name; each name must be declared by at least one of the algorithms.
  std::vector<std::pair<std::string, double>> params;

  bool operator==(const ExplorationStudyDefinition& other) const;
  bool operator!=(const ExplorationStudyDefinition& other) const { return !(*this == other); }
};

/// Joint-space travel between two scans along every executed path of a study run [rad] unless
/// the definition sets sense_step: one scan per 0.2 rad, a quarter of arm6's 0.8 rad field of
/// view, so that the scans an algorithm gets for its energy depend on how far it moves, not on
/// how many vertices its paths have. sense_step = 0 restores sensing at path vertices only.
constexpr double kStudySenseStep = 0.2;

/// The default energy unit of a study whose scenes use `robots` (one entry per scene, the
/// scene's robot): robot::holdingEnergyUnit of that robot.
/// \throws tauex::Error (invalid_argument) at `where` when the scenes use different robots
///         (their units would differ: give the unit explicitly) or `robots` is empty.
double studyEnergyUnit(const std::vector<std::shared_ptr<const robot::RobotModel>>& robots,
                       const std::string& where);

/// The study's default algorithms: Table 5.1's, in this order — exp_tau_rrt_star, exp_tau_rrt,
/// exp_d_rrt_star, exp_tau_rrt_star_v, rf, mer_cspace (MER with Wang & Gupta's configuration-
/// space entropy, as the dissertation cites it), set, cov — those of them that `available` has
/// (kind "exploration").
std::vector<std::string> studyAlgorithms(const std::vector<AlgorithmInfo>& available);

/// One run of a study.
struct StudyRunKey {
  std::string algorithm;
  std::string scene;
  std::uint64_t seed = 0;
  bool operator==(const StudyRunKey& o) const {
    return algorithm == o.algorithm && scene == o.scene && seed == o.seed;
  }
};

/// A deterministic slice of a study: shard `index` of `count` (see shardAssignment).
struct StudyShard {
  int index = 0;
  int count = 1;
};

/// The estimated cost of one study run of `algorithm` in `scene`, in cost units (milliseconds of
/// one run to 30 energy units under the study's protocol, measured per algorithm and scene on
/// E1-E3 on the reference machine; see docs/cluster.md). Only the ratios matter. Another scene
/// costs the algorithm's mean over E1-E3; an algorithm without a measurement the mean of the
/// measured ones. Integer, so that the shard assignment is the same on every machine and
/// compiler.
std::int64_t studyRunCost(const std::string& algorithm, const std::string& scene);

/// The shard of every run of studyRuns(definition) for `count` shards, a pure function of the
/// definition and `count` (the same on every machine, so shards started separately partition
/// the study): the runs are taken longest first by studyRunCost, runs of equal cost in a fixed
/// pseudo-random permutation of the study order (so that the runs of one algorithm spread over
/// scenes and seeds), and each goes to the shard with the least estimated cost so far (the
/// lowest index among equals). Every shard thus gets a mix of algorithms, scenes and seeds,
/// and the estimated costs of the shards differ by at most one run's.
/// \throws tauex::Error (invalid_argument) for count < 1.
std::vector<int> shardAssignment(const ExplorationStudyDefinition& definition, int count);

/// Parses "1-10", "1,2,3" or a mix ("1-5,8,10-12") into seeds in the given order.
/// \throws tauex::Error (invalid_argument, naming `where`) for a malformed item, a reversed
///         range, a duplicate seed or an empty list.
std::vector<std::uint64_t> parseSeedList(const std::string& text, const std::string& where);

/// Parses "START:STOP:STEP" (inclusive grid, e.g. "0:10:0.5") or a comma list ("0,1,2,5").
/// \throws tauex::Error (invalid_argument, naming `where`) for a malformed item, a negative
///         value, STEP ≤ 0, STOP < START, more than 10000 points or a list not strictly
///         increasing.
std::vector<double> parseBudgetList(const std::string& text, const std::string& where);

/// Parses "I/N" with 0 ≤ I < N. \throws tauex::Error (invalid_argument) otherwise.
StudyShard parseShard(const std::string& text, const std::string& where);

/// Parses "name=value,name=value" into numeric parameter overrides.
/// \throws tauex::Error (invalid_argument) for an item without '=' or a value that is not a
///         finite number, or a name given twice.
std::vector<std::pair<std::string, double>> parseParamOverrides(const std::string& text,
                                                                const std::string& where);

/// Checks a definition against the available algorithms: names known (kind "exploration")
/// and distinct, scenes and seeds non-empty and distinct, budgets valid, energy_unit > 0,
/// explorable_samples in [1, 1000000], each
/// override declared by some algorithm and within its range.
/// \throws tauex::Error (unknown_algorithm / invalid_argument / invalid_parameter).
void validateStudy(const ExplorationStudyDefinition& definition,
                   const std::vector<AlgorithmInfo>& available);

/// Every run of the study in its fixed order: seed-major (for each seed, each scene, each
/// algorithm), so that any prefix of the order — what an interrupted study has finished — holds
/// about as many seeds of every algorithm and scene.
std::vector<StudyRunKey> studyRuns(const ExplorationStudyDefinition& definition);

/// The runs of one shard (shardAssignment), in study order.
std::vector<StudyRunKey> shardRuns(const ExplorationStudyDefinition& definition,
                                   const StudyShard& shard);

/// The request of one run: the algorithm's declared defaults, then the study protocol
/// (sense_step = kStudySenseStep), then the definition's overrides, then min_gain = half the
/// volume of a cell of the run's resolution unless the definition sets min_gain (gains are
/// counted in whole cells, so this is the dissertation's U > 0: at least one cell); energy
/// budget = largest budget × energy_unit, no time budget, the run's seed.
exploration::RunRequest studyRequest(const ExplorationStudyDefinition& definition,
                                     const std::vector<AlgorithmInfo>& available,
                                     const StudyRunKey& key, const std::string& robot);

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

/// The canonical text of a request (robot, scene, algorithm, seed, budgets, every parameter
/// with 17 significant digits) that a run file records.
std::string requestFingerprint(const exploration::RunRequest& request);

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

/// Runs one request and sends its events to `sink` (must be callable from several threads at
/// once, one run each).
using StudyRunner = std::function<Finished(const exploration::ExplorationSetup& setup,
                                           EventSink& sink, const CancelToken* cancel)>;

/// The runner of the exploration module's Explorer.
StudyRunner explorerRunner();

/// What runStudy needs besides the definition.
struct StudyEnvironment {
  std::vector<AlgorithmInfo> algorithms;  ///< available algorithms (parameters, defaults)
  std::map<std::string, std::shared_ptr<const geometry::Scene>> scenes;    ///< by name
  std::map<std::string, std::shared_ptr<const robot::RobotModel>> robots;  ///< by id
  StudyRunner runner;  ///< empty: explorerRunner()
};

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

/// Progress of runStudy: runs finished (including those found finished on disk) of the
/// shard's total, and the run that just finished. Called under a lock from worker threads.
using StudyProgress = std::function<void(long done, long total, const StudyRunKey& key)>;

/// What runStudy did.
struct StudyRunSummary {
  long runs = 0;     ///< runs of the shard
  long skipped = 0;  ///< found finished in DIR (resumed)
  long ran = 0;      ///< run now
};

/// Before its runs, runStudy writes each scene's explorable volume to explorableFilePath (the
/// same in every shard; a file already there must have been made with the same robot,
/// resolution and samples). Then it runs the shard's runs that DIR does not already hold, `jobs` at
/// a time (≤ 0: hardware threads; each run single-threaded), writing each trace to runFilePath(dir,
/// key) as soon as it finishes. A run file already present is kept if it was made with the same
/// request and is an error otherwise, so a resumed study gives the same traces as an uninterrupted
/// one. \throws tauex::Error (invalid_argument naming the run file) for a run file made with a
///         different request; unknown_scene / unknown_robot; errors of the runs.
StudyRunSummary runStudy(const ExplorationStudyDefinition& definition, const StudyShard& shard,
                         const StudyEnvironment& environment, const std::string& dir, int jobs,
                         const StudyProgress& progress = {}, const CancelToken* cancel = nullptr);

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

/// Mean, sample standard deviation and the half-width of the 95 % confidence interval of the
/// mean (Student t, n − 1 degrees of freedom) of one sample; std and ci95 are 0 for n = 1.
struct SampleStats {
  double mean = 0.0;
  double std = 0.0;
  double ci95 = 0.0;
  int n = 0;
};

/// \throws tauex::Error (invalid_argument) for an empty sample.
SampleStats sampleStats(const std::vector<double>& values);

/// Two-sided 97.5 % quantile of Student's t with `dof` ≥ 1 degrees of freedom (exact table to
/// 30, Cornish–Fisher expansion beyond: error < 1e-4).
double studentT975(int dof);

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
