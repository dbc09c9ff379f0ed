#pragma once

#include <string>
#include <vector>

#include "tauex/core/params.hpp"

namespace tauex {

/// A run algorithm as users choose it: its name, what kind of run it is, one line of
/// documentation and its declared parameters (defaults and ranges). The API's
/// `GET /algorithms`, the web form and the CLI's validation are all generated from such lists.
struct AlgorithmInfo {
  std::string name;     ///< e.g. "exp_tau_rrt_star"
  std::string kind;     ///< "exploration" or "coverage"
  std::string title;    ///< e.g. "EXP-τ-RRT*"
  std::string summary;  ///< one sentence
  std::vector<ParamSpec> params;
};

/// The algorithm of that name and kind in `all`.
/// \throws tauex::Error unknown_algorithm listing the known names of that kind.
const AlgorithmInfo& findAlgorithm(const std::vector<AlgorithmInfo>& all, const std::string& name,
                                   const std::string& kind);

}  // namespace tauex
