#include "tauex/exploration/algorithms.hpp"

#include <initializer_list>

#include "tauex/cost/energy.hpp"
#include "tauex/exploration/baselines.hpp"
#include "tauex/sensor/gain_predictor.hpp"

namespace tauex::exploration {
namespace {

// How a run moves, senses and predicts gains, and when it stops: declared alike by Algorithm 5
// and the baselines (rf, mer, set), so that every algorithm senses and moves alike.
std::vector<ParamSpec> executionParams() {
  return {
      ParamSpec::real("speed", 0.5, 0.05, 3.0,
                      "average joint speed at which chosen paths are executed", "rad/s"),
      ParamSpec::real("resolution", 0.04, 0.02, 0.2, "octree cell size", "m"),
      ParamSpec::integer("gain_stride", sensor::kDefaultGainStride, 1, 25,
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
      cost::dynamicsParam(),
  };
}

// The lists one after the other.
std::vector<ParamSpec> joined(std::initializer_list<std::vector<ParamSpec>> lists) {
  std::vector<ParamSpec> p;
  for (const auto& l : lists) p.insert(p.end(), l.begin(), l.end());
  return p;
}

// Parameters every variant of Algorithm 5 shares. Names follow the dissertation where it has
// one (K, alpha, m, dt, epsilon); the rest are documented choices of ours.
std::vector<ParamSpec> algorithm5Params(bool ista, bool utility) {
  std::vector<ParamSpec> p = joined(
      {{ParamSpec::integer("K", 3000, 10, 100000,
                           "tree samples grown from the current configuration each iteration"),
        ParamSpec::real(
            "step", 1.0, 0.01, 3.0,
            "extension step of the tree (longest edge; also caps the RRT* rewiring radius)", "rad"),
        ParamSpec::real("rewire_factor", 1.1, 0.1, 10.0,
                        "RRT* neighbourhood: gamma = rewire_factor * gamma* (Karaman-Frazzoli)")},
       executionParams(),
       {ParamSpec::real("epsilon", 0.01, 0.0, 100.0,
                        "cost of the empty path, c_0 = epsilon > 0 (eq. 5.14)"),
        ParamSpec::boolean("prune_gain", true,
                           "skip the ray casting of tree nodes whose utility cannot beat the best "
                           "found (exact: the same choice as the full search)")}});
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

// Parameters of the baselines (rf, mer, set) that the shared execution reads: the execution
// parameters with Algorithm 5's defaults, and the RRT that connects targets.
std::vector<ParamSpec> baselineParams() {
  return joined(
      {executionParams(),
       {ParamSpec::real("step", 1.0, 0.01, 3.0,
                        "extension step of the RRT (ED) that reaches targets no straight segment "
                        "reaches",
                        "rad"),
        ParamSpec::integer("plan_iterations", 3000, 10, 100000,
                           "sample limit of that RRT (Algorithm 5's K)")}});
}

std::vector<ParamSpec> withBaseline(const std::vector<ParamSpec>& own) {
  return joined({baselineParams(), own});
}

// Kruse et al. (1996) give no values that carry over to this robot; the weights, step sizes and
// sample count are ours.
std::vector<ParamSpec> rfParams() {
  return withBaseline({
      ParamSpec::real("w_gain", 1.0, 0.0, 1000.0,
                      "rating weight of the predicted new information (ours)", "1/m^3"),
      ParamSpec::real("w_dist", 0.05, 0.0, 1000.0,
                      "rating weight of the ED distance from the current configuration (ours)",
                      "1/rad"),
      ParamSpec::real("fd_step", 0.05, 0.001, 1.0,
                      "finite-difference step of the rating gradient (ours)", "rad"),
      ParamSpec::real("line_step", 0.1, 0.005, 1.0,
                      "spacing of the configurations examined along the gradient (ours)", "rad"),
      ParamSpec::integer("line_points", 8, 1, 100,
                         "configurations examined along the gradient per climb step (ours)"),
      ParamSpec::integer("climb_steps", 10, 1, 1000,
                         "gradient steps per iteration before the robot moves (ours)"),
      ParamSpec::integer("samples", 500, 1, 100000,
                         "random valid configurations rated at a local maximum; none with "
                         "positive rating ends the run (ours)"),
  });
}

// Wang & Gupta (2007) state no sample counts for this setting; ours, with Algorithm 5's K as the
// roadmap's size.
std::vector<ParamSpec> roadmapParams() {
  return {
      ParamSpec::integer("samples_per_iteration", 200, 1, 100000,
                         "valid samples added to the roadmap each iteration (ours)"),
      ParamSpec::integer("max_nodes", 3000, 10, 100000,
                         "largest roadmap (milestones, ours: Algorithm 5's K)"),
      ParamSpec::integer("neighbors", 10, 1, 100,
                         "nearest milestones each new one is joined to (PRM's k)"),
  };
}

std::vector<ParamSpec> merParams() {
  return withBaseline(joined({roadmapParams(),
                              {ParamSpec::real("min_entropy", 0.01, 0.0, 1000.0,
                                               "a milestone is informative when its expected "
                                               "entropy reduction exceeds this (ours)",
                                               "bit*m^3")}}));
}

// The configuration-space entropy (Yu & Gupta 2004) over sampled configurations, as Wang &
// Gupta (2007) approximate it; the sample count, the prior and the threshold are ours.
std::vector<ParamSpec> merCSpaceParams() {
  return withBaseline(joined(
      {roadmapParams(),
       {ParamSpec::integer("entropy_samples", 1000, 1, 100000,
                           "configurations drawn once, uniformly in the joint limits, whose "
                           "marginal entropies sum to the C-space entropy (ours)"),
        ParamSpec::real("occupancy_prior", 0.5, 0.001, 0.999,
                        "probability that an unknown cell is occupied (0.5: the map's own prior "
                        "for unknown cells)"),
        ParamSpec::real("min_entropy_reduction", 0.01, 0.0, 100000.0,
                        "a milestone is informative when its expected C-space entropy "
                        "reduction exceeds this (ours)",
                        "bit")}}));
}

// Freda et al. (2008) tune delta and rho to their robot; the values here are ours.
std::vector<ParamSpec> setParams() {
  return withBaseline({
      ParamSpec::integer("K", 300, 10, 100000,
                         "samples of the local RRT (and of the lazy tree) each iteration (ours)"),
      ParamSpec::real("delta", 1.0, 0.05, 10.0,
                      "radius of the joint-space n-ball the local trees grow in (ours)", "rad"),
      ParamSpec::real("rho", 0.5, 0.01, 5.0,
                      "admissible configurations keep the sensor within rho of its current "
                      "position (ours)",
                      "m"),
      ParamSpec::real("local_step", 0.25, 0.01, 3.0, "extension step of the local trees (ours)",
                      "rad"),
  });
}

std::vector<ExplorationAlgorithm> makeAll() {
  return {
      {{"exp_tau_rrt_star", "exploration", "EXP-τ-RRT*",
        "Algorithm 5: grow τ-RRT* (ISTA cost) from the current configuration, go where "
        "the utility v^α·c^(α−1) of predicted gain and energy is largest",
        algorithm5Params(true, true)},
       Algorithm5Variant{"rrt_star", "ista", true}},
      {{"exp_tau_rrt", "exploration", "EXP-τ-RRT",
        "Algorithm 5 with RRT instead of RRT* (no rewiring)", algorithm5Params(true, true)},
       Algorithm5Variant{"rrt", "ista", true}},
      {{"exp_d_rrt_star", "exploration", "EXP-d-RRT*",
        "Algorithm 5 with the Euclidean joint-space distance as cost instead of ISTA",
        algorithm5Params(false, true)},
       Algorithm5Variant{"rrt_star", "ed", true}},
      {{"exp_tau_rrt_star_v", "exploration", "EXP-τ-RRT*-v",
        "Algorithm 5 without the utility: go where the predicted gain v is largest",
        algorithm5Params(true, false)},
       Algorithm5Variant{"rrt_star", "ista", false}},
      {{"rf", "exploration", "RF",
        "Rating functions (Kruse et al. 1996): climb the rating w_gain·v − w_dist·ED "
        "through safe configurations; at a local maximum jump to a random configuration "
        "of positive rating (straight segment or RRT)",
        rfParams()},
       std::nullopt,
       &runRatingFunctions},
      {{"mer", "exploration", "MER (workspace)",
        "Maximal expected entropy reduction (after Wang & Gupta 2007) with the entropy of "
        "the workspace cells in view: incremental PRM over the free space, go along the "
        "roadmap to the milestone whose view removes the most entropy",
        merParams()},
       std::nullopt,
       &runMaxEntropyReduction},
      {{"mer_cspace", "exploration", "MER (C-space)",
        "Maximal expected entropy reduction with Wang & Gupta's (2007) configuration-space "
        "entropy: the same roadmap, go to the milestone whose view most reduces the summed "
        "marginal entropies of configurations sampled in C",
        merCSpaceParams()},
       std::nullopt,
       &runCSpaceEntropyReduction},
      {{"set", "exploration", "SET",
        "Sensor-based exploration tree with local growth (Freda et al. 2008): local RRT in "
        "an n-ball, move to the most informative admissible configuration, lazy tree as "
        "fallback, backtrack along the exploration tree",
        setParams()},
       std::nullopt,
       &runSensorExplorationTree},
  };
}

}  // namespace

const std::vector<ExplorationAlgorithm>& explorationAlgorithmEntries() {
  static const std::vector<ExplorationAlgorithm> all = makeAll();
  return all;
}

const ExplorationAlgorithm& explorationAlgorithm(const std::string& name) {
  return findEntry(explorationAlgorithmEntries(), explorationAlgorithms(), name, "exploration");
}

const std::vector<AlgorithmInfo>& explorationAlgorithms() {
  static const std::vector<AlgorithmInfo> all = infosOf(explorationAlgorithmEntries());
  return all;
}

}  // namespace tauex::exploration
