#include <algorithm>
#include <filesystem>
#include <iostream>
#include <map>

#include "cli/args.hpp"

#include "jobs/experiment_study.hpp"
#include "tauex/core/error.hpp"
#include "tauex/experiments/study_report.hpp"
#include "tauex/io/json_reader.hpp"

namespace tauex::cli {
namespace {

constexpr const char* kUsage =
    R"(usage: tauex experiment report DIR[=LABEL]... [--out FILE] [--csv FILE] [--alpha A]
                               [--scene-as SCENE=E1,...]

Tests the claims of the dissertation's chapter 5 (section 5.6.2, Figs. 5.5-5.8) on finished
study directories of `tauex experiment exploration` (one column per directory, labelled by
LABEL or by the directory's name) and prints a Markdown table: claim | dissertation | each
study | verdict (reproduced, partly, not reproduced, n/a). Every comparison is a two-sided
Mann-Whitney U test over seeds, Holm-corrected within its claim; the rule of each claim is
in engine/include/tauex/experiments/study_report.hpp. A second table per study gives the
budget from which exp_tau_rrt_star stays significantly ahead of every other algorithm.

  --out FILE    write the Markdown there instead of standard output
  --csv FILE    also write every per-budget test (means, U, effect size, p, Holm p) as CSV
  --alpha A     family-wise significance level (default 0.05)
  --scene-as L  which of the dissertation's scenes a study's scene stands for, for the claims
                that name one (C2: E3 against E1 and E2; C9: E1), e.g.
                ur5e_E1=E1,ur5e_E2=E2,ur5e_E3=E3. Scenes not listed stand for their own id.
)";

// "ur5e_E1=E1,ur5e_E2=E2" → {ur5e_E1: E1, ur5e_E2: E2}.
std::map<std::string, std::string> parseSceneAs(const std::string& list) {
  std::map<std::string, std::string> as;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = std::min(list.find(',', start), list.size());
    const std::string item = list.substr(start, comma - start);
    const std::size_t eq = item.find('=');
    TAUEX_CHECK(eq != std::string::npos && eq > 0, ErrorCode::kInvalidArgument, "--scene-as",
                "expected SCENE=E1|E2|E3, got '" + item + "'");
    const std::string scene = item.substr(0, eq), role = item.substr(eq + 1);
    TAUEX_CHECK(role == "E1" || role == "E2" || role == "E3", ErrorCode::kInvalidArgument,
                "--scene-as", "'" + scene + "' must stand for E1, E2 or E3, not '" + role + "'");
    TAUEX_CHECK(as.emplace(scene, role).second, ErrorCode::kInvalidArgument, "--scene-as",
                "scene '" + scene + "' is listed twice");
    start = comma + 1;
  }
  return as;
}

}  // namespace

int runStudyReportCommand(const std::vector<std::string>& argv) {
  const Args args(argv, usageValueOptions(kUsage), {});
  if (args.help(kUsage)) return 0;
  const auto& pos = args.positionals();
  TAUEX_CHECK(pos.size() >= 2, ErrorCode::kInvalidArgument, "report",
              "expected at least one study directory: tauex experiment report DIR[=LABEL]...");
  experiments::ReportOptions options;
  options.alpha = args.number("alpha").value_or(options.alpha);
  TAUEX_CHECK(options.alpha > 0 && options.alpha < 1, ErrorCode::kInvalidArgument, "--alpha",
              "must lie strictly between 0 and 1");
  if (const auto as = args.option("scene-as")) options.scene_as = parseSceneAs(*as);
  std::vector<experiments::ReportStudy> studies;
  for (std::size_t i = 1; i < pos.size(); ++i) {
    const std::size_t eq = pos[i].find('=');
    const std::string dir = pos[i].substr(0, eq);
    std::string label = eq == std::string::npos ? std::string() : pos[i].substr(eq + 1);
    if (label.empty()) label = std::filesystem::path(dir).lexically_normal().filename().string();
    const experiments::ExplorationStudyDefinition d = server::readStudyManifest(dir);
    studies.push_back({label, experiments::loadStudyResults(d, dir)});
  }
  const experiments::StudyReport report = experiments::buildStudyReport(studies, options);
  const std::string md = experiments::reportMarkdown(report);
  if (const auto out = args.option("out")) {
    io::writeTextFile(*out, md);
    std::cerr << "wrote " << *out << "\n";
  } else {
    std::cout << md;
  }
  if (const auto csv = args.option("csv")) {
    io::writeTextFile(*csv, experiments::budgetTestsCsv(report));
    std::cerr << "wrote " << *csv << "\n";
  }
  return 0;
}

}  // namespace tauex::cli
