#include "tauex/exploration/algorithms.hpp"

namespace tauex::exploration {
namespace {

// Parameters every variant of Algorithm 5 shares. Names follow the dissertation where it has
// one (K, alpha, m, dt, epsilon); the rest are documented choices of ours.
std::vector<ParamSpec> algorithm5Params(bool ista, bool utility) {
  std::vector<ParamSpec> p = {
      ParamSpec::integer("K", 3000, 10, 100000,
                         "tree samples grown from the current configuration each iteration"),
      ParamSpec::real(
          "step", 1.0, 0.01, 3.0,
          "extension step of the tree (longest edge; also caps the RRT* rewiring radius)", "rad"),
      ParamSpec::real("rewire_factor", 1.1, 0.1, 10.0,
                      "RRT* neighbourhood: gamma = rewire_factor * gamma* (Karaman-Frazzoli)"),
      ParamSpec::real("speed", 0.5, 0.05, 3.0,
                      "average joint speed at which chosen paths are executed", "rad/s"),
      ParamSpec::real("resolution", 0.04, 0.02, 0.2, "octree cell size", "m"),
      ParamSpec::integer("gain_stride", 3, 1, 25,
                         "gain prediction casts every gain_stride-th sensor ray in each "
                         "direction of the image"),
      ParamSpec::real("min_gain", 0.01, 0.0, 1.0,
                      "a configuration is informative when its predicted gain exceeds this", "m^3"),
      ParamSpec::real("sense_step", 0.0, 0.0, 3.0,
                      "also sense every sense_step of joint-space travel along a path (0: only at "
                      "path vertices and at the end)",
                      "rad"),
      ParamSpec::integer("max_iterations", 500, 1, 100000,
                         "stop after this many plan-move-sense iterations"),
      ParamSpec::real("epsilon", 0.01, 0.0, 100.0,
                      "cost of the empty path, c_0 = epsilon > 0 (eq. 5.14)"),
  };
  if (utility) {
    p.push_back(
        ParamSpec::real("alpha", 0.5, 0.0, 1.0, "utility U = v^alpha * c^(alpha-1) (eq. 5.17)"));
  }
  if (ista) {
    p.push_back(ParamSpec::integer("m", 5, 2, 50, "ISTA samples per edge (eq. 3.17)"));
    p.push_back(ParamSpec::real("dt", 0.1, 0.001, 1.0, "ISTA sample interval (eq. 3.17)", "s"));
  }
  return p;
}

std::vector<AlgorithmInfo> makeAll() {
  return {
      {"exp_tau_rrt_star", "exploration", "EXP-τ-RRT*",
       "Algorithm 5: grow τ-RRT* (ISTA cost) from the current configuration, go where the utility "
       "v^α·c^(α−1) of predicted gain and energy is largest",
       algorithm5Params(true, true)},
      {"exp_tau_rrt", "exploration", "EXP-τ-RRT",
       "Algorithm 5 with RRT instead of RRT* (no rewiring)", algorithm5Params(true, true)},
      {"exp_d_rrt_star", "exploration", "EXP-d-RRT*",
       "Algorithm 5 with the Euclidean joint-space distance as cost instead of ISTA",
       algorithm5Params(false, true)},
      {"exp_tau_rrt_star_v", "exploration", "EXP-τ-RRT*-v",
       "Algorithm 5 without the utility: go where the predicted gain v is largest",
       algorithm5Params(true, false)},
  };
}

}  // namespace

const std::vector<AlgorithmInfo>& explorationAlgorithms() {
  static const std::vector<AlgorithmInfo> all = makeAll();
  return all;
}

}  // namespace tauex::exploration
