#include "tauex/experiments/study_report.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <numeric>
#include <sstream>

#include "tauex/core/error.hpp"

namespace tauex::experiments {
namespace {

constexpr const char* kTauRrtStar = "exp_tau_rrt_star";
constexpr const char* kDRrtStar = "exp_d_rrt_star";
constexpr const char* kTauRrt = "exp_tau_rrt";
constexpr const char* kTauRrtStarV = "exp_tau_rrt_star_v";
constexpr double kVariantRange = 10.0;  // Figs. 5.5–5.7 [energy units]

std::string fixed(double v, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

std::string pText(double p) {
  std::ostringstream s;
  if (p < 1e-4) {
    s << std::scientific << std::setprecision(1) << p;
  } else {
    s << std::setprecision(2) << p;
  }
  return s.str();
}

// The study as the claims see it: per-seed volumes of each algorithm and scene.
class StudyView {
 public:
  StudyView(const StudyResults& r, const std::map<std::string, std::string>& scene_as)
      : r_(r), scene_as_(scene_as) {}

  const ExplorationStudyDefinition& definition() const { return r_.definition; }
  double maxBudget() const { return r_.definition.budgets.back(); }

  bool has(const std::vector<std::string>& algorithms) const {
    const auto& a = r_.definition.algorithms;
    return std::all_of(algorithms.begin(), algorithms.end(), [&](const std::string& n) {
      return std::find(a.begin(), a.end(), n) != a.end();
    });
  }
  // The id of the study's scene that stands for the dissertation's scene `name` (E1, E2, E3),
  // or "" when none does.
  std::string sceneFor(const std::string& name) const {
    std::string found;
    for (const auto& s : r_.definition.scenes) {
      const auto as = scene_as_.find(s);
      if ((as == scene_as_.end() ? s : as->second) != name) continue;
      TAUEX_CHECK(found.empty(), ErrorCode::kInvalidArgument, "scene_as",
                  "scenes '" + found + "' and '" + s + "' of one study both stand for " + name);
      found = s;
    }
    return found;
  }

  // Explored volume [m³] of every seed's run at a budget [energy units].
  std::vector<double> volumesAt(const std::string& algorithm, const std::string& scene,
                                double budget) const {
    std::vector<double> v;
    for (const auto* t : runsOf(r_, algorithm, scene)) {
      v.push_back(exploredAt(*t, budget * r_.definition.energy_unit));
    }
    return v;
  }

  // Every seed's mean explored volume over the grid points in [0, range] (trapezoids) [m³].
  std::vector<double> rangeMeans(const std::string& algorithm, const std::string& scene,
                                 double range) const {
    const double unit = r_.definition.energy_unit;
    std::vector<double> grid;
    for (const double b : r_.definition.budgets) {
      if (b <= range + 1e-12) grid.push_back(b);
    }
    std::vector<double> v;
    for (const auto* t : runsOf(r_, algorithm, scene)) {
      if (grid.size() < 2) {
        v.push_back(grid.empty() ? 0.0 : exploredAt(*t, grid.front() * unit));
        continue;
      }
      double area = 0;
      for (std::size_t i = 1; i < grid.size(); ++i) {
        area += 0.5 * (grid[i] - grid[i - 1]) *
                (exploredAt(*t, grid[i - 1] * unit) + exploredAt(*t, grid[i] * unit));
      }
      v.push_back(area / (grid.back() - grid.front()));
    }
    return v;
  }

 private:
  const StudyResults& r_;
  const std::map<std::string, std::string>& scene_as_;
};

// "A explores more than B in a scene" comparisons of one claim, Holm-corrected together.
struct Comparison {
  std::string scene, better, worse;
  double mean_better = 0, mean_worse = 0;
  TwoSampleTest test;
  double p_holm = 1;
  bool holds(double alpha) const { return mean_better > mean_worse && p_holm < alpha; }
};

// Reproduced when all `n` hold, partly when some do.
Verdict verdictOf(int held, int n) {
  return held == n ? Verdict::kReproduced : held > 0 ? Verdict::kPartly : Verdict::kNotReproduced;
}

// Holm-corrects the tests of a family (Comparison or BudgetTest) together.
template <class Test>
void correct(std::vector<Test>& family) {
  std::vector<double> p;
  for (const auto& c : family) p.push_back(c.test.p_value);
  const std::vector<double> adjusted = holmAdjust(p);
  for (std::size_t i = 0; i < family.size(); ++i) family[i].p_holm = adjusted[i];
}

// "better explores more than worse in scene", from their samples of volumes.
Comparison compare(const std::string& scene, const std::string& better, const std::string& worse,
                   const std::vector<double>& a, const std::vector<double>& b) {
  return {scene, better, worse, mean(a), mean(b), mannWhitneyU(a, b), 1.0};
}

// Verdict and evidence of a family of comparisons: reproduced if all hold, partly if some do.
ClaimOutcome familyOutcome(std::vector<Comparison> family, double alpha) {
  ClaimOutcome o;
  if (family.empty()) return o;
  correct(family);
  int held = 0;
  std::ostringstream e;
  for (std::size_t i = 0; i < family.size(); ++i) {
    const Comparison& c = family[i];
    held += c.holds(alpha);
    if (i) e << "; ";
    e << c.scene << " " << c.better << " " << fixed(c.mean_better, 3) << " vs " << c.worse << " "
      << fixed(c.mean_worse, 3) << " m³ (p_holm " << pText(c.p_holm) << ")";
  }
  o.verdict = verdictOf(held, static_cast<int>(family.size()));
  o.evidence = std::to_string(held) + "/" + std::to_string(family.size()) + " hold: " + e.str();
  return o;
}

double variantRange(const StudyView& v) {
  return std::min(kVariantRange, v.maxBudget());
}

// "better explores more than worse" over 0–variantRange units, for each pair in every scene.
std::vector<Comparison> pairsInEveryScene(
    const StudyView& v, const std::vector<std::pair<std::string, std::string>>& pairs) {
  const double range = variantRange(v);
  std::vector<Comparison> family;
  for (const auto& scene : v.definition().scenes) {
    for (const auto& [better, worse] : pairs) {
      family.push_back(compare(scene, better, worse, v.rangeMeans(better, scene, range),
                               v.rangeMeans(worse, scene, range)));
    }
  }
  return family;
}

// C1: the ranking by mean volume over the whole range, per scene.
ClaimOutcome consistentRanking(const StudyView& v) {
  ClaimOutcome o;
  const auto& d = v.definition();
  if (d.scenes.size() < 2 || d.algorithms.size() < 2) return o;
  std::vector<std::vector<double>> scores;  // per scene, per algorithm
  std::ostringstream e;
  for (const auto& scene : d.scenes) {
    std::vector<double> s;
    for (const auto& a : d.algorithms) s.push_back(mean(v.rangeMeans(a, scene, v.maxBudget())));
    std::vector<std::size_t> order(s.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) {
      return s[a] > s[b];
    });
    e << scene << ":";
    for (std::size_t i = 0; i < order.size(); ++i) e << (i ? " > " : " ") << d.algorithms[order[i]];
    e << ". ";
    scores.push_back(std::move(s));
  }
  bool identical = true;
  double rho_min = 1.0;
  for (std::size_t i = 0; i < scores.size(); ++i) {
    for (std::size_t j = i + 1; j < scores.size(); ++j) {
      identical = identical && averageRanks(scores[i]) == averageRanks(scores[j]);
      const double rho = spearmanRho(scores[i], scores[j]);
      rho_min = std::min(rho_min, std::isnan(rho) ? 0.0 : rho);
    }
  }
  e << "Smallest Spearman ρ between two scenes: " << fixed(rho_min, 2) << ".";
  o.verdict = identical        ? Verdict::kReproduced
              : rho_min >= 0.7 ? Verdict::kPartly
                               : Verdict::kNotReproduced;
  o.evidence = e.str();
  return o;
}

// C2: every algorithm explores less in E3 than in E1 and E2 at the largest budget.
ClaimOutcome smallestInE3(const StudyView& v, double alpha) {
  ClaimOutcome o;
  const std::string e1 = v.sceneFor("E1"), e2 = v.sceneFor("E2"), e3 = v.sceneFor("E3");
  if (e1.empty() || e2.empty() || e3.empty()) return o;
  std::vector<Comparison> family;
  for (const auto& a : v.definition().algorithms) {
    for (const std::string& other : {e1, e2}) {
      family.push_back(compare(other, a + " in " + other, a + " in " + e3,
                               v.volumesAt(a, other, v.maxBudget()),
                               v.volumesAt(a, e3, v.maxBudget())));
    }
  }
  correct(family);
  int held = 0;
  double worst_ratio = 0;
  for (const auto& c : family) {
    held += c.holds(alpha);
    worst_ratio = std::max(worst_ratio, c.mean_worse / c.mean_better);
  }
  o.verdict = verdictOf(held, static_cast<int>(family.size()));
  o.evidence = std::to_string(held) + "/" + std::to_string(family.size()) +
               " comparisons (each algorithm, " + e3 + " against " + e1 + " and " + e2 + ", at " +
               fixed(v.maxBudget(), 1) + " units) smaller and significant; largest " + e3 + "/" +
               e1 + "-or-" + e2 + " ratio of means " + fixed(worst_ratio, 2);
  return o;
}

// C6: the margin of EXP-τ-RRT* over EXP-τ-RRT*-v over 0–10 units.
ClaimOutcome marginOverGreedy(const StudyView& v, double alpha) {
  ClaimOutcome o;
  if (!v.has({kTauRrtStar, kTauRrtStarV})) return o;
  std::vector<Comparison> family = pairsInEveryScene(v, {{kTauRrtStar, kTauRrtStarV}});
  correct(family);
  // The margin at one budget: the ratio of the mean volumes, less 1.
  const auto margin_at = [&](const std::string& scene, double budget) {
    return mean(v.volumesAt(kTauRrtStar, scene, budget)) /
               mean(v.volumesAt(kTauRrtStarV, scene, budget)) -
           1;
  };
  int over_20 = 0, ahead = 0;
  std::ostringstream e;
  for (std::size_t i = 0; i < family.size(); ++i) {
    const Comparison& c = family[i];
    const double margin = c.mean_better / c.mean_worse - 1;
    const bool significant = c.holds(alpha);
    ahead += significant;
    over_20 += significant && margin > 0.20;
    if (i) e << "; ";
    e << c.scene << " " << fixed(100 * margin, 1) << " % over 0–" << fixed(variantRange(v), 0)
      << " units (p_holm " << pText(c.p_holm) << "; " << fixed(100 * margin_at(c.scene, 5), 1)
      << " % at 5, " << fixed(100 * margin_at(c.scene, variantRange(v)), 1) << " % at "
      << fixed(variantRange(v), 0) << ")";
  }
  const int n = static_cast<int>(family.size());
  o.verdict = over_20 == n ? Verdict::kReproduced
              : ahead > 0  ? Verdict::kPartly
                           : Verdict::kNotReproduced;
  o.evidence = std::to_string(over_20) + "/" + std::to_string(n) + " scenes over 20 %: " + e.str();
  return o;
}

// C8: |W_T^u| converges. The hypothesis is about the volume the best exploration reaches, so
// the algorithm with the largest mean volume at the end of the axis must grow by at most 1 %
// over its last sixth in every scene. The flattest curve is named too: an algorithm that stops
// early (no informative configuration left) is flat at any volume and says nothing of |W_T^u|.
ClaimOutcome convergence(const StudyView& v) {
  ClaimOutcome o;
  const auto& d = v.definition();
  const double end = v.maxBudget(), start = end * 5.0 / 6.0;
  if (end <= 0 || d.algorithms.empty()) return o;
  int converged = 0;
  std::ostringstream e;
  for (std::size_t s = 0; s < d.scenes.size(); ++s) {
    struct Curve {
      std::string algorithm;
      double last = 0, growth = std::numeric_limits<double>::infinity();
    };
    Curve leader, flattest;
    for (const auto& a : d.algorithms) {
      Curve c{a, mean(v.volumesAt(a, d.scenes[s], end))};
      const double before = mean(v.volumesAt(a, d.scenes[s], start));
      if (c.last > 0) c.growth = (c.last - before) / c.last;
      if (leader.algorithm.empty() || c.last > leader.last) leader = c;
      if (flattest.algorithm.empty() || c.growth < flattest.growth) flattest = c;
    }
    converged += leader.growth <= 0.01;
    if (s) e << "; ";
    e << d.scenes[s] << " " << leader.algorithm << " +" << fixed(100 * leader.growth, 2)
      << " % from " << fixed(start, 1) << " to " << fixed(end, 1) << " units";
    if (flattest.algorithm != leader.algorithm) {
      e << " (flattest: " << flattest.algorithm << " +" << fixed(100 * flattest.growth, 2)
        << " % at " << fixed(flattest.last, 3) << " m³)";
    }
  }
  o.verdict = verdictOf(converged, static_cast<int>(d.scenes.size()));
  o.evidence = e.str();
  return o;
}

// C9: E1's reference (explorable) volume against 0.5 m³.
ClaimOutcome explorableE1(const StudyView& v, const StudyResults& r) {
  ClaimOutcome o;
  const std::string e1 = v.sceneFor("E1");
  if (e1.empty()) return o;
  const double volume = r.reference_volume.at(e1);
  const double ratio = volume / 0.5;
  const auto basis = r.reference_basis.find(e1);
  const bool explorable = basis != r.reference_basis.end() && basis->second == "explorable";
  o.verdict = ratio >= 0.5 && ratio <= 2.0 ? Verdict::kReproduced : Verdict::kNotReproduced;
  o.evidence = std::string(explorable ? "explorable volume of " : "largest mean volume in ") + e1 +
               " " + fixed(volume, 3) + " m³ (" + fixed(ratio, 1) + "× 0.5 m³)";
  return o;
}

// Per-budget tests of the reference against every other algorithm, Holm over the others.
std::vector<BudgetTest> budgetTests(const StudyView& v, const std::string& reference) {
  std::vector<BudgetTest> tests;
  const auto& d = v.definition();
  if (!v.has({reference})) return tests;
  for (const auto& scene : d.scenes) {
    for (const double b : d.budgets) {
      std::vector<BudgetTest> at;
      const std::vector<double> ref = v.volumesAt(reference, scene, b);
      for (const auto& a : d.algorithms) {
        if (a == reference) continue;
        const std::vector<double> other = v.volumesAt(a, scene, b);
        at.push_back({scene, a, b, mean(ref), mean(other), mannWhitneyU(ref, other), 1.0});
      }
      correct(at);
      tests.insert(tests.end(), at.begin(), at.end());
    }
  }
  return tests;
}

std::vector<SignificanceOnset> onsets(const StudyView& v, const std::vector<BudgetTest>& tests,
                                      const std::string& reference, double alpha) {
  std::vector<SignificanceOnset> out;
  const auto& d = v.definition();
  for (const auto& scene : d.scenes) {
    for (const auto& a : d.algorithms) {
      if (a == reference) continue;
      SignificanceOnset s;
      s.scene = scene;
      s.algorithm = a;
      // walk the grid from the largest budget down while the reference stays ahead
      std::vector<const BudgetTest*> series;
      for (const auto& t : tests) {
        if (t.scene == scene && t.algorithm == a) series.push_back(&t);
      }
      if (series.empty()) continue;
      s.p_holm_max = series.back()->p_holm;
      for (auto it = series.rbegin(); it != series.rend(); ++it) {
        const BudgetTest& t = **it;
        if (t.budget <= 0 || !(t.mean_reference > t.mean_other && t.p_holm < alpha)) break;
        s.found = true;
        s.budget = t.budget;
      }
      out.push_back(s);
    }
  }
  return out;
}

// C7: the onsets against RF, MER and SET lie in the first half of the axis.
ClaimOutcome aheadOfBaselines(const StudyView& v, const std::vector<SignificanceOnset>& on,
                              const std::string& reference) {
  ClaimOutcome o;
  // MER is the dissertation's C-space variant when the study has it, else the workspace one.
  const std::vector<std::string> baselines = {"rf", v.has({"mer_cspace"}) ? "mer_cspace" : "mer",
                                              "set"};
  if (!v.has({reference}) || !v.has(baselines)) return o;
  int held = 0, total = 0;
  std::ostringstream e;
  for (const auto& s : on) {
    if (std::find(baselines.begin(), baselines.end(), s.algorithm) == baselines.end()) continue;
    const bool holds = s.found && s.budget <= v.maxBudget() / 2;
    held += holds;
    if (total++) e << "; ";
    e << s.scene << " " << s.algorithm << " "
      << (s.found ? "from " + fixed(s.budget, 1) + " units" : std::string("never"));
  }
  o.verdict = verdictOf(held, total);
  o.evidence = std::to_string(held) + "/" + std::to_string(total) +
               " significantly behind EXP-τ-RRT* from the first half of the axis on: " + e.str();
  return o;
}

Verdict combine(const std::vector<ClaimOutcome>& outcomes) {
  int applicable = 0, reproduced = 0, not_reproduced = 0;
  for (const auto& o : outcomes) {
    if (o.verdict == Verdict::kNotApplicable) continue;
    ++applicable;
    reproduced += o.verdict == Verdict::kReproduced;
    not_reproduced += o.verdict == Verdict::kNotReproduced;
  }
  if (applicable == 0) return Verdict::kNotApplicable;
  if (reproduced == applicable) return Verdict::kReproduced;
  if (not_reproduced == applicable) return Verdict::kNotReproduced;
  return Verdict::kPartly;
}

std::string cell(std::string text) {
  std::replace(text.begin(), text.end(), '|', '/');
  return text;
}

std::string verdictName(Verdict verdict) {
  switch (verdict) {
    case Verdict::kReproduced: return "reproduced";
    case Verdict::kPartly: return "partly";
    case Verdict::kNotReproduced: return "not reproduced";
    case Verdict::kNotApplicable: break;
  }
  return "n/a";
}

}  // namespace

StudyReport buildStudyReport(const std::vector<ReportStudy>& studies,
                             const ReportOptions& options) {
  TAUEX_CHECK(!studies.empty(), ErrorCode::kInvalidArgument, "studies",
              "the report needs at least one study");
  StudyReport report;
  report.options = options;
  const double alpha = options.alpha;
  const std::string& ref = options.reference;
  const char* const claims[][3] = {
      {"C1", "the algorithms rank the same in every scene (mean volume over the whole axis)",
       "5.6.2: \"the relative efficiency of the algorithms is consistent among the three "
       "environments\""},
      {"C2", "every algorithm explores less in E3 than in E1 and E2 (largest budget)",
       "5.6.2: \"the total volume explored is smaller in environment E3\""},
      {"C3", "EXP-τ-RRT* and EXP-d-RRT* explore more than EXP-τ-RRT and EXP-τ-RRT*-v (0–10 units)",
       "5.6.2, Figs. 5.5–5.7: both \"perform better than the other two methods\""},
      {"C4", "EXP-τ-RRT* explores more than EXP-d-RRT* (0–10 units)",
       "5.6.2: \"the energy-based cost function offers an advantage over the Euclidean "
       "distance\""},
      {"C5", "EXP-τ-RRT explores less than each other variant (0–10 units)",
       "5.6.2: \"EXP-τ-RRT is consistently less efficient than the other three algorithms\""},
      {"C6", "EXP-τ-RRT* explores over 20 % more than EXP-τ-RRT*-v in every scene (0–10 units)",
       "5.6.2: \"an improvement of over 20% in all environments\""},
      {"C7", "EXP-τ-RRT* explores more than RF, MER and SET from the first half of the axis on",
       "5.6.2, Fig. 5.8 (E1, 0–30 units; \"similar results for E2 and E3\")"},
      {"C8",
       "the explored volume converges (the largest mean volume grows ≤ 1 % over the last sixth of "
       "the axis)",
       "5.6.2, Fig. 5.8: \"|W_T^u| converges to a single value for a large J_max\""},
      {"C9", "E1's explorable volume is about 0.5 m³ (within a factor 2)",
       "5.6.2: \"approximately equal 0.5 cubic meter\""},
  };
  for (const auto& c : claims)
    report.claims.push_back({c[0], c[1], c[2], {}, Verdict::kNotApplicable});

  for (const auto& study : studies) {
    const StudyView v(study.results, options.scene_as);
    report.labels.push_back(study.label);
    std::vector<BudgetTest> tests = budgetTests(v, ref);
    std::vector<SignificanceOnset> on = onsets(v, tests, ref, alpha);
    std::vector<ClaimOutcome> o(report.claims.size());
    o[0] = consistentRanking(v);
    o[1] = smallestInE3(v, alpha);
    if (v.has({kTauRrtStar, kDRrtStar, kTauRrt, kTauRrtStarV})) {
      o[2] = familyOutcome(pairsInEveryScene(v, {{kTauRrtStar, kTauRrt},
                                                 {kTauRrtStar, kTauRrtStarV},
                                                 {kDRrtStar, kTauRrt},
                                                 {kDRrtStar, kTauRrtStarV}}),
                           alpha);
      o[4] = familyOutcome(
          pairsInEveryScene(
              v, {{kTauRrtStar, kTauRrt}, {kDRrtStar, kTauRrt}, {kTauRrtStarV, kTauRrt}}),
          alpha);
    }
    if (v.has({kTauRrtStar, kDRrtStar})) {
      o[3] = familyOutcome(pairsInEveryScene(v, {{kTauRrtStar, kDRrtStar}}), alpha);
    }
    o[5] = marginOverGreedy(v, alpha);
    o[6] = aheadOfBaselines(v, on, ref);
    o[7] = convergence(v);
    o[8] = explorableE1(v, study.results);
    for (std::size_t i = 0; i < o.size(); ++i) report.claims[i].outcomes.push_back(o[i]);
    report.onsets.push_back(std::move(on));
    report.budget_tests.push_back(std::move(tests));
  }
  for (auto& c : report.claims) c.verdict = combine(c.outcomes);
  return report;
}

std::string reportMarkdown(const StudyReport& report) {
  std::ostringstream md;
  md << "| claim | dissertation |";
  for (const auto& l : report.labels) md << " " << cell(l) << " |";
  md << " verdict |\n|---|---|";
  for (std::size_t i = 0; i < report.labels.size(); ++i) md << "---|";
  md << "---|\n";
  for (const auto& c : report.claims) {
    md << "| **" << c.id << "** " << cell(c.claim) << " | " << cell(c.dissertation) << " |";
    for (const auto& o : c.outcomes) {
      md << " " << verdictName(o.verdict) << (o.evidence.empty() ? "" : ": " + cell(o.evidence))
         << " |";
    }
    md << " **" << verdictName(c.verdict) << "** |\n";
  }
  md << "\nTwo-sided Mann–Whitney U tests over seeds, Holm-corrected within each claim, α = "
     << report.options.alpha << ".\n";
  for (std::size_t s = 0; s < report.labels.size(); ++s) {
    md << "\n### " << report.labels[s] << ": from which budget " << report.options.reference
       << " stays significantly ahead\n\n"
       << "| scene | algorithm | from [units] | p_holm at the largest budget |\n"
       << "|---|---|---|---|\n";
    for (const auto& o : report.onsets[s]) {
      md << "| " << o.scene << " | " << o.algorithm << " | "
         << (o.found ? fixed(o.budget, 1) : std::string("never")) << " | " << pText(o.p_holm_max)
         << " |\n";
    }
  }
  return md.str();
}

std::string budgetTestsCsv(const StudyReport& report) {
  std::ostringstream csv;
  csv << "study,scene,algorithm,budget,mean_reference,mean_other,u,effect,p,p_holm\n";
  csv << std::setprecision(10);
  for (std::size_t s = 0; s < report.labels.size(); ++s) {
    for (const auto& t : report.budget_tests[s]) {
      csv << '"' << report.labels[s] << "\"," << t.scene << ',' << t.algorithm << ',' << t.budget
          << ',' << t.mean_reference << ',' << t.mean_other << ',' << t.test.statistic << ','
          << t.test.effect << ',' << t.test.p_value << ',' << t.p_holm << '\n';
    }
  }
  return csv.str();
}

}  // namespace tauex::experiments
