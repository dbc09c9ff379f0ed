#pragma once

#include <map>
#include <string>
#include <vector>

#include "tauex/experiments/statistics.hpp"
#include "tauex/experiments/study_results.hpp"

namespace tauex::experiments {

/// One study of a report, with the label of the regime it was run in (e.g. "default regime").
struct ReportStudy {
  std::string label;
  StudyResults results;
};

/// The reference algorithm against one other algorithm at one budget of one scene.
struct BudgetTest {
  std::string scene;
  std::string algorithm;      ///< the other algorithm
  double budget = 0.0;        ///< [energy units of the study]
  double mean_reference = 0;  ///< mean explored volume of the reference algorithm [m³]
  double mean_other = 0;      ///< mean explored volume of `algorithm` [m³]
  TwoSampleTest test;         ///< reference volumes against the other's, one per seed
  double p_holm = 1.0;        ///< Holm-adjusted over every other algorithm at this scene and budget
};

/// From which budget on the reference algorithm stays significantly ahead of another one.
struct SignificanceOnset {
  std::string scene;
  std::string algorithm;  ///< the other algorithm
  /// Whether there is a budget b > 0 from which, at every budget ≥ b of the grid, the
  /// reference's mean volume is larger and p_holm < α.
  bool found = false;
  double budget = 0.0;      ///< that smallest b [energy units] (when found)
  double p_holm_max = 1.0;  ///< p_holm at the largest budget
};

/// How a claim of the dissertation fares in one study, or over all of them.
enum class Verdict { kReproduced, kPartly, kNotReproduced, kNotApplicable };

/// A claim's outcome in one study: a verdict with the numbers and tests behind it.
struct ClaimOutcome {
  Verdict verdict = Verdict::kNotApplicable;
  std::string evidence;  ///< the figures and p-values, one line of Markdown
};

/// One claim of the dissertation's chapter 5 and how each study answers it.
struct ClaimResult {
  std::string id;                      ///< "C1", "C2", …
  std::string claim;                   ///< the claim as tested, with its rule
  std::string dissertation;            ///< where and how the dissertation states it
  std::vector<ClaimOutcome> outcomes;  ///< one per study, in input order
  /// Over the studies where it applies: reproduced (partly / not) if every one reproduces
  /// it (none reproduces it at all), partly otherwise.
  Verdict verdict = Verdict::kNotApplicable;
};

struct ReportOptions {
  double alpha = 0.05;                         ///< family-wise significance level
  std::string reference = "exp_tau_rrt_star";  ///< the algorithm the claims are about
  /// The dissertation scene (E1, E2 or E3) a study's scene stands for, by scene id, for the
  /// claims that name a scene (C2, C9): e.g. {"ur5e_E1", "E1"}. A scene not listed stands for
  /// the scene of its own id. A study where two scenes stand for the same one is an error.
  std::map<std::string, std::string> scene_as;
};

/// The claims of chapter 5 tested on one or more studies.
struct StudyReport {
  ReportOptions options;
  std::vector<std::string> labels;                     ///< per study
  std::vector<ClaimResult> claims;                     ///< C1 … C9
  std::vector<std::vector<SignificanceOnset>> onsets;  ///< per study: scene × other algorithm
  std::vector<std::vector<BudgetTest>> budget_tests;   ///< per study: scene × budget × other
};

/// Tests the chapter-5 claims (section 5.6.2, Figs. 5.5–5.8) on each study. The rules are fixed
/// here, before any result is seen; every comparison is a two-sided Mann–Whitney U test over
/// seeds, Holm-corrected over the comparisons of its claim (or of its budget), at options.alpha.
/// A run's "volume over a range" is the mean of its explored volume over the budget grid points
/// in [0, range] (trapezoids), one number per seed. The ranges are those of the figures: 10
/// units for the Algorithm 5 variants, the study's largest budget (30 in the dissertation) for
/// the others, in the study's own energy units.
/// - C1 the relative efficiency is consistent among the scenes: the algorithms ranked by mean
///   volume over the whole range; reproduced if the ranking is the same in every scene, partly
///   if every pair of scenes has Spearman ρ ≥ 0.7.
/// - C2 the explored volume is smallest in E3: each algorithm's volume at the largest budget in
///   E3 against E1 and E2; reproduced if all are smaller and significant, partly if some are.
/// - C3 EXP-τ-RRT* and EXP-d-RRT* explore more than EXP-τ-RRT and EXP-τ-RRT*-v (0–10 units).
/// - C4 EXP-τ-RRT* explores more than EXP-d-RRT* (0–10 units).
/// - C5 EXP-τ-RRT explores less than each other variant (0–10 units).
/// - C6 EXP-τ-RRT* explores over 20 % more than EXP-τ-RRT*-v in every scene (mean volume over
///   0–10 units, difference significant); partly if more but not by 20 % everywhere.
/// - C7 EXP-τ-RRT* explores more than RF, MER and SET: in every scene its significance onset
///   against each of them exists and lies in the first half of the budget axis; partly if so
///   for some of them.
/// - C8 the explored volume converges: in every scene some algorithm's mean volume grows by at
///   most 1 % of its final value over the last sixth of the budget axis.
/// - C9 E1's explorable region is about 0.5 m³: the study's reference volume of E1 (its
///   explorable volume from sampled scans, or, for a study directory without it, the largest
///   mean volume reached; both lower bounds of the explorable volume) within a factor 2 of it.
/// For C3–C7 "A explores more than B" holds in a scene when A's mean is larger and the test is
/// significant after correction; a claim over several comparisons is reproduced if all hold,
/// partly if some hold, not reproduced if none does. A claim whose algorithms or scenes a study
/// lacks is n/a there.
/// \throws tauex::Error (invalid_argument) for no studies.
StudyReport buildStudyReport(const std::vector<ReportStudy>& studies,
                             const ReportOptions& options = {});

/// The report as Markdown: the claims table (claim | dissertation | one column per study |
/// verdict), then per study the significance onsets of the reference against every other
/// algorithm.
std::string reportMarkdown(const StudyReport& report);

/// Every per-budget test as CSV (study, scene, algorithm, budget, means, U, effect, p, p_holm).
std::string budgetTestsCsv(const StudyReport& report);

}  // namespace tauex::experiments
