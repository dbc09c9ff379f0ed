#pragma once

#include <cstdint>
#include <limits>
#include <string>

#include "tauex/core/params.hpp"

namespace tauex {

/// Limits of one run (eqs. 5.8–5.10). A run stops when either is reached, keeping what it
/// measured up to that instant.
struct Budget {
  /// J_max: energy the motors may dissipate, ∫τᵀτ dt [N²·m²·s]; infinity = unlimited.
  double energy_max = std::numeric_limits<double>::infinity();
  /// T_max: simulated execution time [s]; infinity = unlimited.
  double time_max = std::numeric_limits<double>::infinity();
};

/// What a user asks to run: the same JSON through `tauex run SCENARIO.json` and
/// `POST /api/v1/runs`. Parameters are checked against the algorithm's declarations.
struct RunRequest {
  std::string kind = "exploration";  ///< "exploration" or "coverage"
  std::string robot = "arm6";
  std::string scene;
  std::string algorithm = "exp_tau_rrt_star";
  ParamSet params;  ///< the algorithm's parameters, defaults filled in
  Budget budget;
  std::uint64_t seed = 1;
  std::string label;
};

}  // namespace tauex
