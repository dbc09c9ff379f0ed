#include <cstdint>
#include <limits>

#include "tauex/core/error.hpp"
#include "tauex/coverage/tsp.hpp"

namespace tauex::coverage {

Tour heldKarpTour(const MatX& w, TourKind kind) {
  validateCostMatrix(w);
  const auto n = static_cast<std::size_t>(w.rows());
  TAUEX_CHECK(n <= kHeldKarpMaxNodes, ErrorCode::kInvalidArgument, "w",
              "Held-Karp solves at most " + std::to_string(kHeldKarpMaxNodes) + " nodes, got " +
                  std::to_string(n));
  Tour tour;
  tour.method = TspMethod::kHeldKarp;
  tour.optimal = true;
  if (n == 1) {
    tour.order = {0};
    return tour;
  }
  const auto arc = [&](std::size_t a, std::size_t b) {
    return w(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b));
  };
  // Nodes 1 … n−1 are bits 0 … m−1. cost[mask·m + j]: cheapest path from node 0 through
  // exactly the nodes of `mask`, ending at node j+1 (bit j of mask set).
  const std::size_t m = n - 1;
  const std::size_t full = (std::size_t{1} << m) - 1;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> cost((full + 1) * m, kInf);
  std::vector<std::uint8_t> parent((full + 1) * m, 0);
  for (std::size_t j = 0; j < m; ++j) cost[(std::size_t{1} << j) * m + j] = arc(0, j + 1);
  for (std::size_t mask = 1; mask <= full; ++mask) {
    for (std::size_t j = 0; j < m; ++j) {
      const std::size_t bit = std::size_t{1} << j;
      if (!(mask & bit) || mask == bit) continue;
      const std::size_t rest = mask ^ bit;
      double best = kInf;
      std::size_t best_i = 0;
      for (std::size_t i = 0; i < m; ++i) {
        if (!(rest & (std::size_t{1} << i))) continue;
        const double c = cost[rest * m + i] + arc(i + 1, j + 1);
        if (c < best) {
          best = c;
          best_i = i;
        }
      }
      cost[mask * m + j] = best;
      parent[mask * m + j] = static_cast<std::uint8_t>(best_i);
    }
  }
  double best = kInf;
  std::size_t last = 0;
  for (std::size_t j = 0; j < m; ++j) {
    const double c = cost[full * m + j] + (kind == TourKind::kClosed ? arc(j + 1, 0) : 0.0);
    if (c < best) {
      best = c;
      last = j;
    }
  }
  tour.order.assign(n, 0);
  std::size_t mask = full;
  for (std::size_t pos = n - 1; pos >= 1; --pos) {
    tour.order[pos] = last + 1;
    const std::size_t previous = parent[mask * m + last];
    mask ^= std::size_t{1} << last;
    last = previous;
  }
  tour.cost = tourCost(w, tour.order, kind);
  tour.construction_cost = tour.cost;
  return tour;
}

}  // namespace tauex::coverage
