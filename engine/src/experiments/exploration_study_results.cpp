// Aggregation and output of the exploration study: statistics per budget, thresholds, the
// CSV tables and the SVG figures.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <sstream>

#include "tauex/core/error.hpp"
#include "tauex/experiments/study_results.hpp"
#include "tauex/experiments/svg_plot.hpp"

namespace tauex::experiments {
namespace {

namespace fs = std::filesystem;

constexpr std::array<double, 3> kFractions = {0.90, 0.95, 0.99};

std::string num(double v) {
  if (!std::isfinite(v)) return "";
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.10g", v);
  return buf;
}

const StudyCurve& curveOf(const StudyResults& r, const std::string& algorithm,
                          const std::string& scene) {
  for (const auto& c : r.curves) {
    if (c.algorithm == algorithm && c.scene == scene) return c;
  }
  throw Error(ErrorCode::kInvalidArgument, "results", "no curve of " + algorithm + " in " + scene);
}

constexpr const char* kCurveHeader = "algorithm,scene,budget_units,energy,mean,std,ci95,n\n";

void curveRows(std::ostringstream& os, const StudyCurve& c, double max_budget) {
  for (const auto& p : c.points) {
    if (p.budget > max_budget) break;
    os << c.algorithm << ',' << c.scene << ',' << num(p.budget) << ',' << num(p.energy) << ','
       << num(p.volume.mean) << ',' << num(p.volume.std) << ',' << num(p.volume.ci95) << ','
       << p.volume.n << '\n';
  }
}

// A colour per algorithm of the study, the same in every figure.
std::string colorOf(const ExplorationStudyDefinition& d, const std::string& algorithm) {
  static const std::vector<std::string> palette = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                                                   "#9467bd", "#8c564b", "#e377c2", "#17becf",
                                                   "#7f7f7f", "#bcbd22"};
  const auto it = std::find(d.algorithms.begin(), d.algorithms.end(), algorithm);
  const auto i = static_cast<std::size_t>(it - d.algorithms.begin());
  return palette[i % palette.size()];
}

std::string figureSvg(const StudyResults& r, const StudyFigure& f) {
  const ExplorationStudyDefinition& d = r.definition;
  std::vector<PlotSeries> bands, lines;
  int n_min = 1 << 30, n_max = 0;
  for (const auto& a : f.algorithms) {
    const StudyCurve& c = curveOf(r, a, f.scene);
    PlotSeries mean{a};
    PlotSeries lo, hi;
    mean.color = lo.color = hi.color = colorOf(d, a);
    lo.width = hi.width = 0.8;
    lo.marker_radius = hi.marker_radius = 0.0;
    mean.marker_radius = 2.0;
    for (const auto& p : c.points) {
      if (p.budget > f.max_budget) break;
      mean.add(p.budget, p.volume.mean);
      lo.add(p.budget, p.volume.mean - p.volume.ci95);
      hi.add(p.budget, p.volume.mean + p.volume.ci95);
      n_min = std::min(n_min, p.volume.n);
      n_max = std::max(n_max, p.volume.n);
    }
    bands.push_back(lo);
    bands.push_back(hi);
    lines.push_back(mean);
  }
  bands.insert(bands.end(), lines.begin(), lines.end());
  PlotOptions o;
  o.title =
      (f.title.empty() ? std::string() : f.title + ": ") + "mean explored volume in " + f.scene;
  o.x_label = "J_max [energy units of " + num(d.energy_unit) + " N²·m²·s]";
  o.y_label = "explored volume [m³]";
  o.x_min = d.budgets.front();
  o.x_max = f.max_budget;
  o.y_min = 0.0;
  o.width = 720;
  o.height = 480;
  o.notes = {"n = " +
                 (n_min == n_max ? std::to_string(n_min)
                                 : std::to_string(n_min) + "-" + std::to_string(n_max)) +
                 " seeds per curve; thin lines: 95 % confidence interval of the mean",
             "one run per seed to J_max = " + num(d.budgets.back()) +
                 " units; volume when the energy crossed each J_max"};
  return svgPlot(bands, o);
}

}  // namespace

std::vector<const StudyRunTrace*> runsOf(const StudyResults& results, const std::string& algorithm,
                                         const std::string& scene) {
  std::vector<const StudyRunTrace*> cell;
  for (const auto& t : results.runs) {
    if (t.key.algorithm == algorithm && t.key.scene == scene) cell.push_back(&t);
  }
  return cell;
}

StudyResults aggregateStudy(const ExplorationStudyDefinition& d,
                            const std::vector<StudyRunTrace>& traces,
                            const std::map<std::string, StudyExplorable>& explorable) {
  StudyResults r;
  r.definition = d;
  const std::vector<StudyRunKey> keys = studyRuns(d);
  for (const auto& key : keys) {
    const StudyRunTrace* found = nullptr;
    for (const auto& t : traces) {
      if (!(t.key == key)) continue;
      TAUEX_CHECK(found == nullptr, ErrorCode::kInvalidArgument, "runs",
                  "run " + key.algorithm + "/" + key.scene + "/" + std::to_string(key.seed) +
                      " is given twice");
      found = &t;
    }
    TAUEX_CHECK(
        found != nullptr, ErrorCode::kInvalidArgument, "runs",
        "run " + key.algorithm + "/" + key.scene + "/" + std::to_string(key.seed) + " is missing");
    r.runs.push_back(*found);
    r.run_wall_time_s += found->wall_time_s;
  }
  const double e_max = d.budgets.back() * d.energy_unit;
  for (const auto& scene : d.scenes) {
    double reference = 0.0;
    for (const auto& algorithm : d.algorithms) {
      const std::vector<const StudyRunTrace*> cell = runsOf(r, algorithm, scene);
      StudyCurve c{algorithm, scene, {}, {}};
      for (const auto* t : cell) ++c.stop_reasons[t->stop_reason];
      for (const double b : d.budgets) {
        std::vector<double> volumes;
        for (const auto* t : cell) volumes.push_back(exploredAt(*t, b * d.energy_unit));
        c.points.push_back({b, b * d.energy_unit, sampleStats(volumes)});
      }
      reference = std::max(reference, c.points.back().volume.mean);
      r.curves.push_back(std::move(c));
    }
    const auto known = explorable.find(scene);
    if (known != explorable.end()) {
      r.explorable[scene] = known->second;
      reference = known->second.volume.explored_m3;
    }
    r.reference_volume[scene] = reference;
    r.reference_basis[scene] = known != explorable.end() ? "explorable" : "largest_mean";
    // Thresholds, after every algorithm of the scene is known.
    for (const auto& algorithm : d.algorithms) {
      const std::vector<const StudyRunTrace*> cell = runsOf(r, algorithm, scene);
      std::set<double> breaks = {0.0};
      for (const auto* t : cell) {
        for (std::size_t i = 0; i < t->points.size(); ++i) {
          double e = t->points[i].energy;
          if (i + 1 == t->points.size() && t->stop_reason == "energy_budget") {
            e = std::min(e, t->energy_max);
          }
          if (e <= e_max) breaks.insert(e);
        }
      }
      std::vector<std::pair<double, double>> mean_curve;  // (energy, mean volume)
      for (const double e : breaks) {
        double sum = 0.0;
        for (const auto* t : cell) sum += exploredAt(*t, e);
        mean_curve.emplace_back(e, sum / static_cast<double>(cell.size()));
      }
      for (const double f : kFractions) {
        StudyThreshold th{algorithm, scene, f};
        const auto at = std::find_if(mean_curve.begin(), mean_curve.end(), [&](const auto& point) {
          return reference > 0 && point.second >= f * reference;
        });
        th.reached = at != mean_curve.end();
        if (th.reached) {
          th.energy = at->first;
          th.budget = at->first / d.energy_unit;
        }
        r.thresholds.push_back(th);
      }
    }
  }
  return r;
}

StudyResults loadStudyResults(const ExplorationStudyDefinition& d, const std::string& dir) {
  const std::vector<StudyRunKey> missing = missingRuns(d, dir);
  if (!missing.empty()) {
    std::string list;
    for (std::size_t i = 0; i < missing.size() && i < 5; ++i) {
      list += (i ? ", " : "") + missing[i].algorithm + "/" + missing[i].scene + "/" +
              std::to_string(missing[i].seed);
    }
    if (missing.size() > 5) list += ", ...";
    throw Error(ErrorCode::kInvalidArgument, dir,
                std::to_string(missing.size()) + " of " + std::to_string(studyRuns(d).size()) +
                    " runs are missing (" + list + ")");
  }
  std::vector<StudyRunTrace> traces;
  for (const auto& key : studyRuns(d)) traces.push_back(readRunTrace(runFilePath(dir, key)));
  std::map<std::string, StudyExplorable> explorable;
  for (const auto& scene : d.scenes) {
    const std::string path = explorableFilePath(dir, scene);
    if (fs::exists(path)) explorable[scene] = readExplorable(path);
  }
  return aggregateStudy(d, traces, explorable);
}

std::vector<StudyFigure> studyFigures(const ExplorationStudyDefinition& d) {
  // Table 5.1's variants of Algorithm 5, in the dissertation's legend order.
  const std::vector<std::string> algorithm5 = {"exp_tau_rrt_star", "exp_d_rrt_star",
                                               "exp_tau_rrt_star_v", "exp_tau_rrt"};
  const auto in = [](const std::vector<std::string>& list, const std::string& a) {
    return std::find(list.begin(), list.end(), a) != list.end();
  };
  std::vector<std::string> variants, others;
  for (const auto& v : algorithm5) {
    if (in(d.algorithms, v)) variants.push_back(v);
  }
  for (const auto& a : d.algorithms) {
    if (!in(algorithm5, a)) others.push_back(a);
  }
  const bool has_reference = in(d.algorithms, "exp_tau_rrt_star");
  std::vector<StudyFigure> figures;
  for (const auto& scene : d.scenes) {
    if (!variants.empty()) {
      StudyFigure f;
      const std::string number = scene == "E1"   ? "5_5"
                                 : scene == "E2" ? "5_6"
                                 : scene == "E3" ? "5_7"
                                                 : "";
      f.name = (number.empty() ? "" : "fig" + number + "_") + "variants_" + scene;
      f.title = number.empty() ? "" : "Fig. " + std::string(1, number[0]) + "." + number.substr(2);
      f.scene = scene;
      f.algorithms = variants;
      // The dissertation's variant figures show J_max up to 10 units.
      f.max_budget = d.budgets.back();
      for (const double b : d.budgets) {
        if (b >= 10.0) {
          f.max_budget = b;
          break;
        }
      }
      figures.push_back(f);
    }
    if (!others.empty()) {
      StudyFigure f;
      f.name = (scene == "E1" ? "fig5_8_" : "") + std::string("baselines_") + scene;
      f.title = scene == "E1" ? "Fig. 5.8" : "";
      f.scene = scene;
      if (has_reference) f.algorithms.push_back("exp_tau_rrt_star");
      f.algorithms.insert(f.algorithms.end(), others.begin(), others.end());
      f.max_budget = d.budgets.back();
      figures.push_back(f);
    }
  }
  return figures;
}

void writeStudyTables(const StudyResults& r, const std::string& dir) {
  const fs::path out(dir);
  const ExplorationStudyDefinition& d = r.definition;

  std::ostringstream curves;
  curves << kCurveHeader;
  for (const auto& c : r.curves) curveRows(curves, c, d.budgets.back());
  writeFileAtomically(out / "curves.csv", curves.str());

  std::ostringstream th;
  th << "scene,algorithm,fraction,reference_volume,reached,energy,budget_units\n";
  for (const auto& t : r.thresholds) {
    th << t.scene << ',' << t.algorithm << ',' << num(t.fraction) << ','
       << num(r.reference_volume.at(t.scene)) << ',' << (t.reached ? 1 : 0) << ','
       << (t.reached ? num(t.energy) : "") << ',' << (t.reached ? num(t.budget) : "") << '\n';
  }
  writeFileAtomically(out / "thresholds.csv", th.str());

  std::ostringstream runs;
  runs << "algorithm,scene,seed,stop_reason,steps,energy,time_s,explored,scans,max_torque_ratio,"
          "torque_exceeded,cover_size,rrt_star_failures\n";
  for (const auto& t : r.runs) {
    runs << t.key.algorithm << ',' << t.key.scene << ',' << t.key.seed << ',' << t.stop_reason
         << ',' << t.steps << ',' << num(t.energy) << ',' << num(t.time_s) << ',' << num(t.explored)
         << ',' << (t.scans ? std::to_string(*t.scans) : "") << ','
         << (t.max_torque_ratio ? num(*t.max_torque_ratio) : "") << ','
         << (t.max_torque_ratio ? (*t.max_torque_ratio > 1.0 ? "1" : "0") : "");
    // COV's cover and the pairs whose RRT* failed (empty for the other algorithms).
    for (const char* m : {"cover_size", "rrt_star_failures"}) {
      const auto it = t.metrics.find(m);
      runs << ',' << (it == t.metrics.end() ? "" : num(it->second));
    }
    runs << '\n';
  }
  writeFileAtomically(out / "runs.csv", runs.str());

  for (const auto& f : studyFigures(d)) {
    std::ostringstream csv;
    csv << kCurveHeader;
    for (const auto& a : f.algorithms) curveRows(csv, curveOf(r, a, f.scene), f.max_budget);
    writeFileAtomically(out / (f.name + ".csv"), csv.str());
    writeFileAtomically(out / (f.name + ".svg"), figureSvg(r, f));
  }
}

}  // namespace tauex::experiments
