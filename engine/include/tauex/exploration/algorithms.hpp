#pragma once

#include <optional>
#include <string>
#include <vector>

#include "tauex/core/algorithm_info.hpp"
#include "tauex/core/events.hpp"

namespace tauex::session {
class RunSession;
}  // namespace tauex::session

namespace tauex::exploration {

/// A baseline exploration algorithm running on a session: plan-move-sense until it stops;
/// returns the Finished event (also emitted).
using BaselineRun = Finished (*)(session::RunSession& session);

/// Which of Table 5.1's components a variant of Algorithm 5 keeps.
struct Algorithm5Variant {
  std::string planner;  ///< the tree: "rrt_star" or "rrt" (planning::makePlanner)
  std::string cost;     ///< the edge cost: "ista" or "ed" (cost::makeCost)
  bool utility = true;  ///< choose by U = v^α c^(α−1); false: by the predicted gain v alone
};

/// One exploration algorithm of the engine: what users see and choose (name, title, declared
/// parameters) and how it runs, as a variant of Algorithm 5 or as a baseline's own loop
/// (exactly one of the two is set). The one place an algorithm's name is tied to its code.
struct ExplorationAlgorithm {
  AlgorithmInfo info;
  std::optional<Algorithm5Variant> variant;
  BaselineRun baseline = nullptr;
};

/// Every exploration algorithm tauex implements in this module (Algorithm 5's four variants and
/// the baselines rf, mer, mer_cspace, set), in the order users see them.
const std::vector<ExplorationAlgorithm>& explorationAlgorithmEntries();

/// The entry of that name.
/// \throws tauex::Error (unknown_algorithm) listing the known names.
const ExplorationAlgorithm& explorationAlgorithm(const std::string& name);

/// The AlgorithmInfo of every entry, in the same order.
const std::vector<AlgorithmInfo>& explorationAlgorithms();

}  // namespace tauex::exploration
