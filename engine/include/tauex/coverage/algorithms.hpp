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

/// How a coverage algorithm plans: coverRrt (Algorithm 1) or coverOptimal (Algorithm 2).
using CoveragePlan = CoverageResult (*)(const CoverageProblem& problem,
                                        const CoverageSettings& settings, Rng& rng,
                                        const CancelToken* cancel);

/// The planner of the coverage algorithm of that name.
/// \throws tauex::Error (unknown_algorithm) listing the known names.
CoveragePlan coveragePlan(const std::string& name);

/// The COV exploration baseline (kind "exploration", chapter 5's reference): Algorithm 2 with
/// full knowledge of the scene on the explorable region, its path executed to the end (see
/// CovExplorer). Parameters: K, K_prime, step [rad], goal_radius [rad], rewire_factor, cost
/// ("ista" by default, Table 5.1), resolution [m] (map and explorable cells),
/// explorable_samples, coverage_target (of the explorable cells the RRT sees), speed [rad/s],
/// sense_step [rad].
const AlgorithmInfo& covAlgorithm();

/// Settings from checked parameter values of a coverage algorithm.
CoverageSettings coverageSettings(const ParamSet& params);

}  // namespace tauex::coverage
