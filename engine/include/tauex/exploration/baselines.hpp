#pragma once

#include "tauex/core/events.hpp"
#include "tauex/session/run_session.hpp"

// The baselines of chapter 5 (Table 5.1): each runs on a session::RunSession, plan-move-sense until
// it stops, sensing and moving as Algorithm 5 does (session::RunSession::executeAndSense), and
// returns the Finished event (also emitted). exploration::explorationAlgorithm(name).baseline is
// the one of each name; the Explorer runs them.

namespace tauex::exploration {

/// rf: exploration with rating functions (Kruse, Gutsche & Wahl 1996; dissertation sec. 5.4.1).
///
/// The rating of a configuration q seen from the current configuration q0 is the weighted sum
///   r(q) = w_gain · v(q) − w_dist · |q − q0|
/// of the predicted new information v(q) [m³] (the same gain prediction as Algorithm 5) and the
/// joint-space Euclidean distance [rad]. Each iteration climbs the rating from q0: the gradient
/// by central finite differences in joint space, then the configurations along it, each reached
/// from the previous one by a valid straight motion, the best of them taken, until no step
/// along the gradient improves the rating. The robot follows the climb (a chain of valid
/// segments) when it ends at an informative configuration with positive rating. At a local
/// maximum it jumps instead: of `samples` random valid configurations, the best-rated one with
/// positive rating and gain above min_gain, reached by a straight segment if valid, else by RRT
/// under ED. No such sample (or none reachable): the run stops.
Finished runRatingFunctions(session::RunSession& session);

/// mer and mer_cspace: maximal expected entropy reduction (Wang & Gupta 2007, after Yu & Gupta
/// 2004; dissertation sec. 5.4.2). mer_cspace uses Wang & Gupta's configuration-space entropy, as
/// the dissertation cites it; mer the entropy of the workspace cells in view (ours).
///
/// mer: a sensor-based incremental PRM over C_free of the current map (unknown blocks): each
/// iteration adds the current configuration and up to samples_per_iteration valid samples (until
/// the roadmap holds max_nodes), each joined to its `neighbors` nearest valid milestones by valid
/// straight motions; milestones no longer valid in the map are dropped. The expected entropy
/// reduction ER(s) of a milestone's sensor pose is approximated by the sum of the marginal
/// entropies of the cells the sensor would observe, each weighted by the volume of the view that
/// lies in it (the rays of the gain prediction pattern, stopped at the first occupied cell, by the
/// robot's own links and at max range; the occupied cell that stops a ray is observed). A cell's
/// occupancy probability p comes from the octree (unknown cells: p = 0.5); its entropy counts above
/// the floor the map can reach: OctoMap clamps the log-odds, so a cell at its clamping bound cannot
/// become more certain and contributes nothing — H(p) − H(bound of p's side), bits, and for
/// p = 0.5 the lower floor of the two sides (our choice: the plain marginal entropy never reaches
/// zero and MER would never stop). ER is in bit·m³. The robot moves along the roadmap's shortest
/// path (ED edge weights, Dijkstra) to the reachable milestone of largest ER, at least 0.05 rad
/// away (our choice: a noise-free sensor at the same pose sees nothing new, whatever the log-odds
/// say); the run stops when none exceeds min_entropy.
///
/// mer_cspace: the same roadmap and motion, with the expected entropy reduction of Wang & Gupta
/// (2007) as the dissertation describes it: "a summation of marginal entropies over a large
/// enough number of samples in C" — the configuration-space entropy of Yu & Gupta (2004) over
/// entropy_samples configurations drawn once, uniformly in the joint limits, from the run's RNG
/// (CSpaceEntropy: each unknown cell occupied with probability occupancy_prior; a configuration
/// is blocked when its body meets an occupied cell). A milestone's view observes the cells the
/// rays of the gain prediction pattern cross (stopped as above; unknown cells do not stop a
/// ray, as in the gain prediction); its ER is the expected fall of the samples' entropy [bit]
/// when those cells become known. The run stops when no milestone's ER exceeds
/// min_entropy_reduction.
Finished runMaxEntropyReduction(session::RunSession& session);

/// mer_cspace: see runMaxEntropyReduction.
Finished runCSpaceEntropyReduction(session::RunSession& session);

/// set: sensor-based exploration tree with local growth (Freda, Oriolo & Vecchioli 2008;
/// dissertation sec. 5.4.3).
///
/// The exploration tree (EST) holds the configurations the robot sensed from, each under the one
/// it came from. At the current node q0:
///  1. Local free boundary (LFB): free map cells next to unknown space that a sensor at an
///     admissible configuration could see — approximated by the frontier cells within
///     rho + max_range of the sensor position s(q0). Empty LFB: backtrack.
///  2. An RRT rooted at q0 grown inside the n-ball D of radius delta around q0 (uniform samples
///     in D within the joint limits, extension step local_step, valid motions in the map). A
///     configuration q is admissible when |s(q) − s(q0)| ≤ rho and the segment s(q0)–s(q)
///     crosses no known occupied cell. The robot moves along the tree to the admissible node of
///     largest predicted gain (above min_gain).
///  3. Otherwise a lazy tree in D without collision checks, holding admissible configurations
///     only; the robot goes to its valid node of largest gain (above min_gain) along a path
///     from the planner (a straight segment or RRT under ED).
///  4. Both fail: the node is exhausted and the robot backtracks to its parent in the EST. The
///     run stops when the root is exhausted.
Finished runSensorExplorationTree(session::RunSession& session);

}  // namespace tauex::exploration
