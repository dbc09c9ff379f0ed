#include "tauex/coverage/cov_explorer.hpp"

#include <cmath>

#include "scene_problem.hpp"
#include "tauex/core/random.hpp"
#include "tauex/coverage/algorithms.hpp"

namespace tauex::coverage {

namespace {

// The setup checked; the dissertation's COV runs its whole path, the budgets only mark points
// on its trace.
session::RunSetup covSetup(session::RunSetup setup) {
  setup = session::checkedSetup(std::move(setup), "COV");
  if (setup.request.params.getBool("whole_path")) setup.request.budget = Budget{};
  return setup;
}

}  // namespace

CovExplorer::CovExplorer(session::RunSetup setup) : s_(covSetup(std::move(setup))) {}

Finished CovExplorer::run(EventSink& sink, const CancelToken* cancel) {
  s_.bind(sink, cancel);
  s_.beginSingleStep();
  if (s_.canceled()) return s_.finish(StopReason::kCanceled);
  const session::RunSetup& st = s_.setup();
  const CoverageProblem problem =
      sceneProblem(st.robot, st.scene, s_.p(), true, st.request.seed, s_.world());
  if (!problem.checker->isValid(s_.q())) {
    return s_.finish(StopReason::kNoValidStart,
                     "the start configuration is in collision with the scene");
  }
  Rng rng(st.request.seed);
  CoverageSettings settings = coverageSettings(s_.p());
  settings.target_of_tree = true;
  result_ = coverOptimal(problem, settings, rng, s_.cancel());
  const auto n = static_cast<double>(result_.set_size);
  s_.setMetrics({{"cover_size", n},
                 {"pairs", n * (n - 1)},
                 {"rrt_star_failures", static_cast<double>(result_.rrt_star_failures)},
                 {"fallback_legs", static_cast<double>(result_.fallback_paths)},
                 {"tree_size", static_cast<double>(result_.tree_size)}});
  if (!result_.success) {
    if (result_.message == "canceled") return s_.finish(StopReason::kCanceled);
    return s_.finish(StopReason::kFailed, result_.message);
  }
  PlanChosen plan;
  plan.path = result_.path;
  plan.predicted_gain =
      static_cast<double>(result_.covered_cells) * std::pow(problem.goal->resolution(), 3);
  plan.predicted_cost = result_.path_cost;
  plan.tree_size = static_cast<int>(result_.tree_size);
  return s_.finish(s_.execute(std::move(plan)).value_or(StopReason::kCompleted));
}

}  // namespace tauex::coverage
