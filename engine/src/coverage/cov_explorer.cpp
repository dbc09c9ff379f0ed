#include "tauex/coverage/cov_explorer.hpp"

#include <cmath>

#include "scene_problem.hpp"
#include "tauex/core/error.hpp"
#include "tauex/core/random.hpp"
#include "tauex/coverage/algorithms.hpp"
#include "tauex/exploration/algorithms.hpp"
#include "tauex/exploration/run_session.hpp"

namespace tauex::coverage {

struct CovExplorer::Impl {
  exploration::RunSession session;
  CoverageResult result;

  explicit Impl(exploration::ExplorationSetup s) : session(std::move(s)) {
    // The dissertation's COV runs its whole path; the budgets only mark points on its trace.
    if (session.p().getBool("whole_path")) session.setup.request.budget = Budget{};
  }

  Finished run() {
    exploration::RunSession& s = session;
    s.step = 0;
    s.sense(0.0);
    s.step = 1;
    if (s.canceled()) return s.finish(StopReason::kCanceled);
    const ParamSet& params = s.p();
    const CoverageProblem problem =
        sceneProblem(s.setup.robot, s.setup.scene, params, true, s.setup.request.seed, s.world);
    if (!problem.checker->isValid(s.q)) {
      return s.finish(StopReason::kNoValidStart,
                      "the start configuration is in collision with the scene");
    }
    Rng rng(s.setup.request.seed);
    CoverageSettings settings = coverageSettings(params);
    settings.target_of_tree = true;
    result = coverOptimal(problem, settings, rng, s.cancel);
    const auto n = static_cast<double>(result.set_size);
    s.metrics = {{"cover_size", n},
                 {"pairs", n * (n - 1)},
                 {"rrt_star_failures", static_cast<double>(result.rrt_star_failures)},
                 {"fallback_legs", static_cast<double>(result.fallback_paths)},
                 {"tree_size", static_cast<double>(result.tree_size)}};
    if (!result.success) {
      if (result.message == "canceled") return s.finish(StopReason::kCanceled);
      return s.finish(StopReason::kFailed, result.message);
    }
    PlanChosen plan;
    plan.step = s.step;
    plan.path = result.path;
    plan.predicted_gain =
        static_cast<double>(result.covered_cells) * std::pow(problem.goal->resolution(), 3);
    plan.predicted_cost = result.path_cost;
    plan.tree_size = static_cast<int>(result.tree_size);
    s.emit(plan);
    const std::optional<StopReason> stop = s.executeAndSense(plan.path, plan.predicted_gain);
    s.completed_steps = 1;
    return s.finish(stop.value_or(StopReason::kCompleted));
  }
};

CovExplorer::CovExplorer(exploration::ExplorationSetup setup) {
  TAUEX_CHECK(setup.robot != nullptr && setup.scene != nullptr, ErrorCode::kInvalidArgument,
              "setup", "robot and scene are required");
  TAUEX_CHECK(setup.request.kind == "exploration", ErrorCode::kInvalidScenario, "kind",
              "COV runs exploration requests");
  TAUEX_CHECK(setup.request.algorithm == covAlgorithm().name, ErrorCode::kUnknownAlgorithm,
              "algorithm", "'" + setup.request.algorithm + "' is not cov");
  TAUEX_CHECK(setup.scene->robot == setup.robot->id(), ErrorCode::kInvalidScenario, "robot",
              "scene '" + setup.scene->id + "' is made for robot '" + setup.scene->robot + "'");
  impl_ = std::make_unique<Impl>(std::move(setup));
}

CovExplorer::~CovExplorer() = default;

Finished CovExplorer::run(EventSink& sink, const CancelToken* cancel) {
  impl_->session.sink = &sink;
  impl_->session.cancel = cancel;
  return impl_->run();
}

const map::OccupancyMap& CovExplorer::map() const {
  return impl_->session.map;
}

const CoverageResult& CovExplorer::coverage() const {
  return impl_->result;
}

}  // namespace tauex::coverage
