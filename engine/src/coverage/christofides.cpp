// LEMON 1.3.1 lives in this translation unit only (its headers need -Wno-register).
#include <algorithm>

#include <lemon/christofides_tsp.h>
#include <lemon/full_graph.h>

#include "tauex/core/error.hpp"
#include "tauex/coverage/tour_improvement.hpp"
#include "tauex/coverage/tsp.hpp"

namespace tauex::coverage {

Tour christofidesTour(const MatX& w, TourKind kind, double symmetry_tolerance) {
  validateCostMatrix(w);
  TAUEX_CHECK(isSymmetric(w, symmetry_tolerance), ErrorCode::kInvalidArgument, "w",
              "Christofides needs a symmetric cost matrix (w_ij == w_ji)");
  const auto n = static_cast<std::size_t>(w.rows());
  Tour tour;
  tour.method = TspMethod::kChristofides;

  lemon::FullGraph graph(static_cast<int>(n));
  lemon::FullGraph::EdgeMap<double> cost(graph);
  for (lemon::FullGraph::EdgeIt e(graph); e != lemon::INVALID; ++e) {
    const int u = graph.id(graph.u(e));
    const int v = graph.id(graph.v(e));
    cost[e] = 0.5 * (w(u, v) + w(v, u));
  }
  lemon::ChristofidesTsp<lemon::FullGraph::EdgeMap<double>> christofides(graph, cost);
  christofides.run();
  for (const lemon::FullGraph::Node node : christofides.tourNodes()) {
    tour.order.push_back(static_cast<std::size_t>(graph.id(node)));
  }
  std::rotate(tour.order.begin(), std::find(tour.order.begin(), tour.order.end(), std::size_t{0}),
              tour.order.end());
  if (kind == TourKind::kOpen && n > 2) {
    // Open the cycle at the dearer of node 0's two edges: walking it backwards drops 0 → t1.
    std::vector<std::size_t> backwards(tour.order);
    std::reverse(backwards.begin() + 1, backwards.end());
    if (tourCost(w, backwards, kind) < tourCost(w, tour.order, kind)) tour.order = backwards;
  }
  tour.construction_cost = tourCost(w, tour.order, kind);
  while (improveTwoOpt(w, tour.order, kind) + improveOrOpt(w, tour.order, kind) > 0) {
  }
  tour.cost = tourCost(w, tour.order, kind);
  return tour;
}

}  // namespace tauex::coverage
