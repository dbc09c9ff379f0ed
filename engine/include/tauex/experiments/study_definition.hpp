#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "tauex/core/algorithm_info.hpp"
#include "tauex/core/run_request.hpp"
#include "tauex/experiments/explorable_volume.hpp"
#include "tauex/robot/robot_model.hpp"

// What a chapter-5 study is: its definition, its runs and shards, and the request of each run.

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

/// The number of seeds parseSeedList would give, counted without expanding the ranges (a
/// repeated seed counts each time). \throws tauex::Error as parseSeedList for a bad item.
std::uint64_t countSeedList(const std::string& text, const std::string& where);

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
RunRequest studyRequest(const ExplorationStudyDefinition& definition,
                        const std::vector<AlgorithmInfo>& available, const StudyRunKey& key,
                        const std::string& robot);

}  // namespace tauex::experiments
