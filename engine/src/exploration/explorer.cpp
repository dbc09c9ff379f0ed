#include "tauex/exploration/explorer.hpp"

#include <memory>
#include <utility>

#include "tauex/exploration/algorithms.hpp"
#include "tauex/exploration/view_planner.hpp"

namespace tauex::exploration {

Explorer::Explorer(session::RunSetup setup)
    : s_(session::checkedSetup(std::move(setup), "an Explorer")),
      algorithm_(explorationAlgorithm(s_.setup().request.algorithm)) {
  if (algorithm_.variant) {
    const session::RunSetup& st = s_.setup();
    auto p = std::make_unique<ViewPlanner>(st.robot, st.scene->X_WB, st.request.algorithm,
                                           st.request.params, st.threads);
    p->setOcclusionBound(st.occlusion_bound);
    planner_ = std::move(p);
  }
}

Explorer::~Explorer() = default;

Finished Explorer::run(EventSink& sink, const CancelToken* cancel) {
  s_.bind(sink, cancel);
  if (algorithm_.baseline != nullptr) return algorithm_.baseline(s_);
  return s_.runIterations([&](const std::shared_ptr<const session::MapValidityChecker>& checker,
                              const VecX& root) -> std::optional<Finished> {
    ViewChoice choice = planner_->choose(s_.map().grid(), root, s_.rng(), s_.cancel(), checker);
    switch (choice.status) {
      case ViewStatus::kInvalidStart:
        return s_.finish(s_.step() == 1 ? StopReason::kNoValidStart : StopReason::kFailed,
                         "the current configuration is in collision with the map");
      case ViewStatus::kCanceled: return s_.finish(StopReason::kCanceled);
      case ViewStatus::kNotInformative: return s_.finish(StopReason::kNoInformativeConfiguration);
      case ViewStatus::kChosen: break;
    }
    PlanChosen plan;
    plan.path = std::move(choice.path);
    plan.predicted_gain = choice.predicted_gain;
    plan.predicted_cost = choice.predicted_cost;
    plan.utility = choice.utility;
    plan.tree_size = choice.tree_size;
    if (const std::optional<StopReason> stop = s_.execute(std::move(plan))) return s_.finish(*stop);
    return std::nullopt;
  });
}

}  // namespace tauex::exploration
