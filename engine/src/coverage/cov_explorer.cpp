#include "tauex/coverage/cov_explorer.hpp"

#include <cmath>

#include "scene_problem.hpp"
#include "tauex/core/error.hpp"
#include "tauex/core/random.hpp"
#include "tauex/coverage/algorithms.hpp"
#include "tauex/session/run_session.hpp"

namespace tauex::coverage {

namespace {

// The dissertation's COV runs its whole path; the budgets only mark points on its trace.
session::RunSetup withoutBudgets(session::RunSetup setup) {
  if (setup.request.params.getBool("whole_path")) setup.request.budget = Budget{};
  return setup;
}

}  // namespace

struct CovExplorer::Impl {
  session::RunSession s;
  CoverageResult result;

  explicit Impl(session::RunSetup setup) : s(withoutBudgets(std::move(setup))) {}

  Finished run() {
    s.beginSingleStep();
    if (s.canceled()) return s.finish(StopReason::kCanceled);
    const session::RunSetup& st = s.setup();
    const CoverageProblem problem =
        sceneProblem(st.robot, st.scene, s.p(), true, st.request.seed, s.world());
    if (!problem.checker->isValid(s.q())) {
      return s.finish(StopReason::kNoValidStart,
                      "the start configuration is in collision with the scene");
    }
    Rng rng(st.request.seed);
    CoverageSettings settings = coverageSettings(s.p());
    settings.target_of_tree = true;
    result = coverOptimal(problem, settings, rng, s.cancel());
    const auto n = static_cast<double>(result.set_size);
    s.setMetrics({{"cover_size", n},
                  {"pairs", n * (n - 1)},
                  {"rrt_star_failures", static_cast<double>(result.rrt_star_failures)},
                  {"fallback_legs", static_cast<double>(result.fallback_paths)},
                  {"tree_size", static_cast<double>(result.tree_size)}});
    if (!result.success) {
      if (result.message == "canceled") return s.finish(StopReason::kCanceled);
      return s.finish(StopReason::kFailed, result.message);
    }
    PlanChosen plan;
    plan.path = result.path;
    plan.predicted_gain =
        static_cast<double>(result.covered_cells) * std::pow(problem.goal->resolution(), 3);
    plan.predicted_cost = result.path_cost;
    plan.tree_size = static_cast<int>(result.tree_size);
    return s.finish(s.execute(std::move(plan)).value_or(StopReason::kCompleted));
  }
};

CovExplorer::CovExplorer(session::RunSetup setup) {
  TAUEX_CHECK(setup.robot != nullptr && setup.scene != nullptr, ErrorCode::kInvalidArgument,
              "setup", "robot and scene are required");
  TAUEX_CHECK(setup.request.kind == "exploration", ErrorCode::kInvalidScenario, "kind",
              "COV runs exploration requests");
  TAUEX_CHECK(setup.scene->robot == setup.robot->id(), ErrorCode::kInvalidScenario, "robot",
              "scene '" + setup.scene->id + "' is made for robot '" + setup.scene->robot + "'");
  impl_ = std::make_unique<Impl>(std::move(setup));
}

CovExplorer::~CovExplorer() = default;

Finished CovExplorer::run(EventSink& sink, const CancelToken* cancel) {
  impl_->s.bind(sink, cancel);
  return impl_->run();
}

const map::OccupancyMap& CovExplorer::map() const {
  return impl_->s.map();
}

const CoverageResult& CovExplorer::coverage() const {
  return impl_->result;
}

}  // namespace tauex::coverage
