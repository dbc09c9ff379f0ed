#pragma once

#include <vector>

#include "tauex/core/algorithm_info.hpp"
#include "tauex/core/params.hpp"
#include "tauex/coverage/coverage_planner.hpp"

namespace tauex::coverage {

/// The coverage algorithms (kind "coverage"): "cover_rrt" (Algorithm 1) and "cover_optimal"
/// (Algorithm 2 = 1 + 3 + 4), each with its declared parameters: K, K_prime (cover_optimal),
/// step [rad], goal_radius [rad] and rewire_factor (cover_optimal), cost ("ed"/"ista"),
/// resolution [m], coverage_target, coverage ("sensor"/"tool"), tool_radius [m] and speed
/// [rad/s]. The seed is the run request's.
const std::vector<AlgorithmInfo>& coverageAlgorithms();

/// Settings from checked parameter values of a coverage algorithm.
CoverageSettings coverageSettings(const ParamSet& params);

}  // namespace tauex::coverage
