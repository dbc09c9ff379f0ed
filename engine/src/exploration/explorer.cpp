#include "tauex/exploration/explorer.hpp"

#include <memory>
#include <utility>

#include "tauex/core/error.hpp"
#include "tauex/exploration/algorithms.hpp"
#include "tauex/exploration/view_planner.hpp"
#include "tauex/session/run_session.hpp"

namespace tauex::exploration {

struct Explorer::Impl {
  session::RunSession s;
  // How the requested algorithm runs (the registry's entry).
  const ExplorationAlgorithm& algorithm;
  // Algorithm 5's choice of each iteration (null for the baselines rf, mer, set, which plan on
  // their own).
  std::unique_ptr<const ViewPlanner> planner;

  explicit Impl(session::RunSetup setup)
      : s(std::move(setup)), algorithm(explorationAlgorithm(s.setup().request.algorithm)) {
    if (algorithm.variant) {
      const session::RunSetup& st = s.setup();
      auto p = std::make_unique<ViewPlanner>(st.robot, st.scene->X_WB, st.request.algorithm,
                                             st.request.params, st.threads);
      p->setOcclusionBound(st.occlusion_bound);
      planner = std::move(p);
    }
  }

  Finished run() {
    if (algorithm.baseline != nullptr) return algorithm.baseline(s);
    return s.runIterations([&](const std::shared_ptr<const session::MapValidityChecker>& checker,
                               const VecX& root) -> std::optional<Finished> {
      ViewChoice choice = planner->choose(s.map().grid(), root, s.rng(), s.cancel(), checker);
      switch (choice.status) {
        case ViewStatus::kInvalidStart:
          return s.finish(s.step() == 1 ? StopReason::kNoValidStart : StopReason::kFailed,
                          "the current configuration is in collision with the map");
        case ViewStatus::kCanceled: return s.finish(StopReason::kCanceled);
        case ViewStatus::kNotInformative: return s.finish(StopReason::kNoInformativeConfiguration);
        case ViewStatus::kChosen: break;
      }
      PlanChosen plan;
      plan.path = std::move(choice.path);
      plan.predicted_gain = choice.predicted_gain;
      plan.predicted_cost = choice.predicted_cost;
      plan.utility = choice.utility;
      plan.tree_size = choice.tree_size;
      if (const std::optional<StopReason> stop = s.execute(std::move(plan))) return s.finish(*stop);
      return std::nullopt;
    });
  }
};

Explorer::Explorer(session::RunSetup setup) {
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
  impl_->s.bind(sink, cancel);
  return impl_->run();
}

const map::OccupancyMap& Explorer::map() const {
  return impl_->s.map();
}

}  // namespace tauex::exploration
