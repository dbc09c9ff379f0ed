#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "tauex/core/types.hpp"

namespace tauex::coverage {

/// Whether a tour returns to its start.
enum class TourKind {
  kClosed,  ///< a cycle 0 → … → 0: the cost includes the arc from the last node back to 0
  kOpen,    ///< a Hamiltonian path from node 0 that ends anywhere (what coverage uses)
};

/// How a tour was (or is to be) computed.
enum class TspMethod {
  kAuto,          ///< exact when n ≤ TspOptions::exact_max_nodes, else by symmetry of the costs
  kHeldKarp,      ///< exact dynamic programme, n ≤ kHeldKarpMaxNodes
  kChristofides,  ///< LEMON's Christofides (symmetric costs) followed by 2-opt and Or-opt
  kAsymmetric,    ///< repeated nearest neighbour improved by direction-preserving moves
};

/// The stable name of a method, e.g. "held_karp".
const char* tspMethodName(TspMethod method);

/// Largest n that heldKarpTour() accepts (O(2ⁿ·n²) time, O(2ⁿ·n) memory: 16 nodes ≈ 4.5 MB and
/// ~15 ms CPU in a Release build).
constexpr std::size_t kHeldKarpMaxNodes = 16;

/// A tour over the nodes 0 … n−1 of a cost matrix, starting at node 0.
struct Tour {
  /// The nodes in visiting order; order[0] == 0 and every node appears exactly once.
  std::vector<std::size_t> order;
  /// Its cost Σ w(order[i], order[i+1]), plus w(order[n−1], 0) when closed [unit of w].
  double cost = 0.0;
  /// The method that produced it (never kAuto).
  TspMethod method = TspMethod::kHeldKarp;
  /// Whether `cost` is the proven optimum (only Held–Karp proves it).
  bool optimal = false;
  /// Cost of the construction before local improvement [unit of w]; equals `cost` for exact.
  double construction_cost = 0.0;
};

/// Options of solveTsp().
struct TspOptions {
  TourKind kind = TourKind::kOpen;
  TspMethod method = TspMethod::kAuto;
  /// kAuto solves exactly up to this many nodes (at most kHeldKarpMaxNodes).
  std::size_t exact_max_nodes = 12;
  /// kAuto treats w as symmetric when |w_ij − w_ji| ≤ tol·max(1, |w_ij|, |w_ji|) for all i, j.
  double symmetry_tolerance = 1e-9;
};

/// Checks a cost matrix: square, n ≥ 1, every off-diagonal entry finite and ≥ 0 (the diagonal
/// is never read). `where` names the argument in the error.
/// \throws tauex::Error (invalid_argument) naming `where` and, for a bad entry, `where[i][j]`.
void validateCostMatrix(const MatX& w, const std::string& where = "w");

/// Whether w_ij and w_ji agree within the relative tolerance `tol` (see TspOptions).
bool isSymmetric(const MatX& w, double tol = 1e-9);

/// Cost of visiting `order` (must start at 0 and be a permutation of 0 … n−1) under w.
/// \throws tauex::Error (invalid_argument) naming "order" when it is not such a permutation.
double tourCost(const MatX& w, const std::vector<std::size_t>& order, TourKind kind);

/// Solves the (asymmetric) TSP from node 0 over the n×n cost matrix w (w_ij = cost of going
/// from i to j, n up to a few hundred). kAuto picks Held–Karp when n ≤ exact_max_nodes,
/// Christofides + 2-opt when w is symmetric, the asymmetric heuristic otherwise. Coverage
/// (Algorithm 4) uses TourKind::kOpen: the path starts at q_init and need not come back.
/// \throws tauex::Error (invalid_argument) for a bad matrix (validateCostMatrix), or
///         (invalid_parameter) "method" for Christofides on asymmetric costs or Held–Karp with
///         n > kHeldKarpMaxNodes, "exact_max_nodes" when above kHeldKarpMaxNodes,
///         "symmetry_tolerance" when negative or NaN.
Tour solveTsp(const MatX& w, const TspOptions& options = {});

/// Exact Held–Karp dynamic programme, symmetric or asymmetric w, n ≤ kHeldKarpMaxNodes.
/// Ties between equal-cost tours go to the lexicographically first predecessor choice.
/// \throws tauex::Error (invalid_argument) for a bad matrix or n > kHeldKarpMaxNodes.
Tour heldKarpTour(const MatX& w, TourKind kind);

/// Christofides' tour (LEMON 1.3.1 ChristofidesTsp: Kruskal MST, minimum-weight perfect
/// matching of the odd-degree nodes, Euler tour, shortcuts), then 2-opt and Or-opt until
/// neither improves. For a closed tour with metric w the result is ≤ 1.5 × optimum. For an
/// open path the closed tour is cut at the dearer of node 0's two edges before improving (no
/// 1.5 guarantee for paths). `construction_cost` is the cost right after LEMON / the cut.
/// LEMON sees the symmetrised cost (w_ij + w_ji)/2; the tour is costed with w itself.
/// \param symmetry_tolerance relative tolerance of the symmetry check (see TspOptions).
/// \throws tauex::Error (invalid_argument) for a bad or asymmetric matrix.
Tour christofidesTour(const MatX& w, TourKind kind, double symmetry_tolerance = 1e-9);

/// Asymmetric TSP heuristic that never reverses a segment, so it is valid for any w. Two
/// constructions: the best nearest-neighbour tour over every start node (rotated to start at
/// 0), and the minimum assignment patched into one tour (patchedAssignmentTour); each is
/// improved by Or-opt (segments of 1–3 nodes moved forward or backward, orientation kept) and
/// or-3opt (two adjacent segments of any length swapped) to a local optimum, and the cheaper
/// result is returned. `construction_cost` is the cheaper construction; the result is never
/// dearer. O(n³) per construction and per or-3opt pass.
/// \throws tauex::Error (invalid_argument) for a bad matrix.
Tour asymmetricTour(const MatX& w, TourKind kind);

}  // namespace tauex::coverage
