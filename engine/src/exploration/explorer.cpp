#include "tauex/exploration/explorer.hpp"

#include <memory>
#include <utility>

#include "exploration/execution.hpp"
#include "tauex/core/error.hpp"
#include "tauex/exploration/view_planner.hpp"

namespace tauex::exploration {

struct Explorer::Impl : RunSession {
  // Algorithm 5's choice of each iteration (null for the baselines rf, mer, set, which plan on
  // their own).
  std::unique_ptr<const ViewPlanner> planner;

  // How the requested algorithm runs (the registry's entry).
  const ExplorationAlgorithm& algorithm;

  explicit Impl(ExplorationSetup s)
      : RunSession(std::move(s)), algorithm(explorationAlgorithm(setup.request.algorithm)) {
    if (algorithm.variant) {
      planner = std::make_unique<const ViewPlanner>(setup.robot, setup.scene->X_WB,
                                                    setup.request.algorithm, setup.request.params,
                                                    setup.threads);
    }
  }

  Finished run() {
    sense(0.0);
    const long long max_iterations = p().getInt("max_iterations");
    for (step = 1; step <= max_iterations; ++step) {
      if (canceled()) return finish(StopReason::kCanceled);
      const std::shared_ptr<const MapValidityChecker> root_checker = checker();
      VecX root;
      if (!baseline::planningRoot(*this, *root_checker, root)) {
        return finish(step == 1 ? StopReason::kNoValidStart : StopReason::kFailed,
                      "the current configuration is in collision with the map");
      }
      ViewChoice choice = planner->choose(map.grid(), root, rng, cancel, root_checker);
      switch (choice.status) {
        case ViewStatus::kInvalidStart:
          return finish(step == 1 ? StopReason::kNoValidStart : StopReason::kFailed,
                        "the current configuration is in collision with the map");
        case ViewStatus::kCanceled: return finish(StopReason::kCanceled);
        case ViewStatus::kNotInformative: return finish(StopReason::kNoInformativeConfiguration);
        case ViewStatus::kChosen: break;
      }
      PlanChosen plan;
      plan.step = step;
      plan.path = std::move(choice.path);
      plan.predicted_gain = choice.predicted_gain;
      plan.predicted_cost = choice.predicted_cost;
      plan.utility = choice.utility;
      plan.tree_size = choice.tree_size;
      emit(plan);
      const std::optional<StopReason> stop = executeAndSense(plan.path, plan.predicted_gain);
      ++completed_steps;
      if (stop) return finish(*stop);
    }
    return finish(StopReason::kMaxIterations);
  }
};

Explorer::Explorer(ExplorationSetup setup) {
  TAUEX_CHECK(setup.robot != nullptr && setup.scene != nullptr, ErrorCode::kInvalidArgument,
              "setup", "robot and scene are required");
  TAUEX_CHECK(setup.request.kind == "exploration", ErrorCode::kInvalidScenario, "kind",
              "an Explorer runs exploration requests");
  TAUEX_CHECK(setup.scene->robot == setup.robot->id(), ErrorCode::kInvalidScenario, "robot",
              "scene '" + setup.scene->id + "' is made for robot '" + setup.scene->robot + "'");
  impl_ = std::make_unique<Impl>(std::move(setup));
}

Explorer::~Explorer() = default;

Finished Explorer::run(EventSink& sink, const CancelToken* cancel) {
  impl_->sink = &sink;
  impl_->cancel = cancel;
  if (impl_->algorithm.baseline != nullptr) return impl_->algorithm.baseline(*impl_);
  return impl_->run();
}

const map::OccupancyMap& Explorer::map() const {
  return impl_->map;
}

}  // namespace tauex::exploration
