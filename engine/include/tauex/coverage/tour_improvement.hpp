#pragma once

#include <cstddef>
#include <vector>

#include "tauex/core/types.hpp"
#include "tauex/coverage/tsp.hpp"

namespace tauex::coverage {

/// Building blocks of the TSP heuristics in tsp.hpp, public so that each can be tested on its
/// own. All take an n×n cost matrix already checked by validateCostMatrix() and a tour
/// `order` that starts at 0 and visits every node once; they keep order[0] == 0. An open tour
/// is handled as a cycle through a virtual end node that every node reaches at cost 0 and
/// that leads to node 0 at cost 0, kept fixed after the last position.

/// Nearest-neighbour tour from `start` (ties to the lowest index), rotated to begin at 0.
/// O(n²).
std::vector<std::size_t> nearestNeighbourTour(const MatX& w, std::size_t start);

/// Assignment-based construction for asymmetric w: the minimum-cost assignment (Hungarian
/// method, a cycle cover of the nodes) patched into one tour by Karp's rule (merge the largest
/// cycle with another through the cheapest exchange of two arcs), for an open tour over the
/// nodes plus the virtual end node. Often within a few per cent of the optimum on asymmetric
/// instances, where nearest neighbour is not. O(n³).
std::vector<std::size_t> patchedAssignmentTour(const MatX& w, TourKind kind);

/// 2-opt (segment reversal) to a local optimum, first improvement. Only for symmetric w: a
/// reversed segment is costed with the same arcs backwards. Never increases the cost.
/// \return the number of improving moves applied.
std::size_t improveTwoOpt(const MatX& w, std::vector<std::size_t>& order, TourKind kind);

/// Or-opt to a local optimum: a segment of 1–3 consecutive nodes is moved to another place in
/// the same orientation. Valid for asymmetric w. Never increases the cost.
/// \return the number of improving moves applied.
std::size_t improveOrOpt(const MatX& w, std::vector<std::size_t>& order, TourKind kind);

/// Or-3opt to a local optimum: two adjacent segments of any length swap places, orientation
/// kept (the 3-opt reconnection that reverses nothing; Or-opt is its special case). Valid for
/// asymmetric w. Never increases the cost. O(n³) per pass.
/// \return the number of improving moves applied.
std::size_t improveOrThreeOpt(const MatX& w, std::vector<std::size_t>& order, TourKind kind);

}  // namespace tauex::coverage
