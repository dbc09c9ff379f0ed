#pragma once

#include <memory>
#include <string>
#include <vector>

#include "tauex/core/params.hpp"
#include "tauex/cost/cost.hpp"
#include "tauex/robot/robot_model.hpp"

namespace tauex::cost {

/// Names of the registered edge costs, in the order the API lists them: "ed", "ista",
/// "energy".
std::vector<std::string> costNames();

/// The declared parameters of a cost, with defaults and ranges (empty for "ed").
/// \throws tauex::Error (unknown_algorithm) for an unknown name, listing the known ones.
std::vector<ParamSpec> costParams(const std::string& name);

/// A cost by name. `params` holds values for (some of) costParams(name); parameters it does not
/// declare take their defaults.
/// \throws tauex::Error (unknown_algorithm) for an unknown name; (invalid_parameter) for an
///         out-of-range value.
std::unique_ptr<EdgeCost> makeCost(const std::string& name,
                                   std::shared_ptr<const robot::RobotModel> model,
                                   const ParamSet& params = {});

/// Cost of a whole path, ĉ₀ + Σ_k edgeCost(path[k−1], path[k]) (eq. 3.10); ĉ₀ for a path of
/// fewer than two configurations.
/// \throws tauex::Error (invalid_path) naming the first configuration whose size is not the
///         size of path[0].
double pathCost(const EdgeCost& cost, const std::vector<VecX>& path);

}  // namespace tauex::cost
