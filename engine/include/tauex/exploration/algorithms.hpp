#pragma once

#include <vector>

#include "tauex/core/algorithm_info.hpp"

namespace tauex::exploration {

/// Every exploration algorithm tauex implements, in the order users see them, with their
/// declared parameters.
const std::vector<AlgorithmInfo>& explorationAlgorithms();

}  // namespace tauex::exploration
