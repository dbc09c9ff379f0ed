#include "tauex/coverage/tsp.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "tauex/core/error.hpp"
#include "tauex/coverage/tour_improvement.hpp"

namespace tauex::coverage {

const char* tspMethodName(TspMethod method) {
  switch (method) {
    case TspMethod::kAuto: return "auto";
    case TspMethod::kHeldKarp: return "held_karp";
    case TspMethod::kChristofides: return "christofides";
    case TspMethod::kAsymmetric: return "asymmetric";
  }
  return "unknown";
}

void validateCostMatrix(const MatX& w, const std::string& where) {
  TAUEX_CHECK(w.rows() == w.cols(), ErrorCode::kInvalidArgument, where,
              "cost matrix must be square, got " + std::to_string(w.rows()) + "x" +
                  std::to_string(w.cols()));
  TAUEX_CHECK(w.rows() > 0, ErrorCode::kInvalidArgument, where,
              "cost matrix is empty: a tour needs at least the start node");
  for (Eigen::Index i = 0; i < w.rows(); ++i) {
    for (Eigen::Index j = 0; j < w.cols(); ++j) {
      if (i == j) continue;
      const double c = w(i, j);
      const std::string entry = where + "[" + std::to_string(i) + "][" + std::to_string(j) + "]";
      TAUEX_CHECK(std::isfinite(c), ErrorCode::kInvalidArgument, entry,
                  "cost must be finite, got " + std::to_string(c));
      TAUEX_CHECK(c >= 0.0, ErrorCode::kInvalidArgument, entry,
                  "cost must be non-negative, got " + std::to_string(c));
    }
  }
}

bool isSymmetric(const MatX& w, double tol) {
  if (w.rows() != w.cols()) return false;
  for (Eigen::Index i = 0; i < w.rows(); ++i) {
    for (Eigen::Index j = i + 1; j < w.cols(); ++j) {
      const double a = w(i, j);
      const double b = w(j, i);
      if (!(std::abs(a - b) <= tol * std::max({1.0, std::abs(a), std::abs(b)}))) return false;
    }
  }
  return true;
}

double tourCost(const MatX& w, const std::vector<std::size_t>& order, TourKind kind) {
  const auto n = static_cast<std::size_t>(w.rows());
  TAUEX_CHECK(
      order.size() == n, ErrorCode::kInvalidArgument, "order",
      "a tour must visit all " + std::to_string(n) + " nodes, got " + std::to_string(order.size()));
  TAUEX_CHECK(n == 0 || order[0] == 0, ErrorCode::kInvalidArgument, "order[0]",
              "a tour must start at node 0");
  std::vector<char> seen(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    TAUEX_CHECK(order[i] < n && !seen[order[i]], ErrorCode::kInvalidArgument,
                "order[" + std::to_string(i) + "]",
                "node " + std::to_string(order[i]) + " is out of range or repeated");
    seen[order[i]] = 1;
  }
  double cost = 0.0;
  const auto arc = [&](std::size_t a, std::size_t b) {
    return w(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b));
  };
  for (std::size_t i = 0; i + 1 < n; ++i) cost += arc(order[i], order[i + 1]);
  if (kind == TourKind::kClosed && n > 1) cost += arc(order[n - 1], order[0]);
  return cost;
}

Tour asymmetricTour(const MatX& w, TourKind kind) {
  validateCostMatrix(w);
  const auto n = static_cast<std::size_t>(w.rows());
  std::vector<std::size_t> nearest;
  double nearest_cost = std::numeric_limits<double>::infinity();
  for (std::size_t start = 0; start < n; ++start) {
    std::vector<std::size_t> candidate = nearestNeighbourTour(w, start);
    const double cost = tourCost(w, candidate, kind);
    if (cost < nearest_cost) {
      nearest_cost = cost;
      nearest = std::move(candidate);
    }
  }
  Tour tour;
  tour.method = TspMethod::kAsymmetric;
  tour.cost = std::numeric_limits<double>::infinity();
  tour.construction_cost = tour.cost;
  for (std::vector<std::size_t> order : {nearest, patchedAssignmentTour(w, kind)}) {
    tour.construction_cost = std::min(tour.construction_cost, tourCost(w, order, kind));
    // Or-3opt contains Or-opt; the cheap Or-opt pass leaves fewer moves to the O(n³) one.
    improveOrOpt(w, order, kind);
    improveOrThreeOpt(w, order, kind);
    const double cost = tourCost(w, order, kind);
    if (cost < tour.cost) {
      tour.cost = cost;
      tour.order = std::move(order);
    }
  }
  return tour;
}

Tour solveTsp(const MatX& w, const TspOptions& options) {
  validateCostMatrix(w);
  TAUEX_CHECK(options.exact_max_nodes <= kHeldKarpMaxNodes, ErrorCode::kInvalidParameter,
              "exact_max_nodes",
              "at most " + std::to_string(kHeldKarpMaxNodes) +
                  " nodes can be solved exactly, got " + std::to_string(options.exact_max_nodes));
  TAUEX_CHECK(options.symmetry_tolerance >= 0.0, ErrorCode::kInvalidParameter, "symmetry_tolerance",
              "must be a non-negative number, got " + std::to_string(options.symmetry_tolerance));
  const auto n = static_cast<std::size_t>(w.rows());
  TspMethod method = options.method;
  if (method == TspMethod::kAuto) {
    if (n <= options.exact_max_nodes) {
      method = TspMethod::kHeldKarp;
    } else if (isSymmetric(w, options.symmetry_tolerance)) {
      method = TspMethod::kChristofides;
    } else {
      method = TspMethod::kAsymmetric;
    }
  }
  switch (method) {
    case TspMethod::kHeldKarp:
      TAUEX_CHECK(n <= kHeldKarpMaxNodes, ErrorCode::kInvalidParameter, "method",
                  "held_karp solves at most " + std::to_string(kHeldKarpMaxNodes) + " nodes, got " +
                      std::to_string(n));
      return heldKarpTour(w, options.kind);
    case TspMethod::kChristofides:
      TAUEX_CHECK(isSymmetric(w, options.symmetry_tolerance), ErrorCode::kInvalidParameter,
                  "method", "christofides needs symmetric costs; use asymmetric or auto");
      return christofidesTour(w, options.kind, options.symmetry_tolerance);
    case TspMethod::kAsymmetric:
    case TspMethod::kAuto: break;
  }
  return asymmetricTour(w, options.kind);
}

}  // namespace tauex::coverage
