#include <algorithm>
#include <cassert>
#include <limits>

#include "tauex/coverage/tour_improvement.hpp"

namespace tauex::coverage {

namespace {

// Minimum-cost assignment (Hungarian method with potentials, O(n³)) of the square matrix c:
// returns succ with succ[i] = the column assigned to row i.
std::vector<std::size_t> minimumAssignment(const MatX& c) {
  const auto n = static_cast<std::size_t>(c.rows());
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // 1-based rows and columns; column 0 is the virtual start of each augmenting search.
  std::vector<double> u(n + 1, 0.0);
  std::vector<double> v(n + 1, 0.0);
  std::vector<std::size_t> row_of(n + 1, 0);
  std::vector<std::size_t> way(n + 1, 0);
  for (std::size_t row = 1; row <= n; ++row) {
    row_of[0] = row;
    std::size_t col0 = 0;
    std::vector<double> min_reduced(n + 1, kInf);
    std::vector<char> used(n + 1, 0);
    do {
      used[col0] = 1;
      const std::size_t i0 = row_of[col0];
      double delta = kInf;
      std::size_t col1 = 0;
      for (std::size_t col = 1; col <= n; ++col) {
        if (used[col]) continue;
        const double reduced =
            c(static_cast<Eigen::Index>(i0 - 1), static_cast<Eigen::Index>(col - 1)) - u[i0] -
            v[col];
        if (reduced < min_reduced[col]) {
          min_reduced[col] = reduced;
          way[col] = col0;
        }
        if (min_reduced[col] < delta) {
          delta = min_reduced[col];
          col1 = col;
        }
      }
      for (std::size_t col = 0; col <= n; ++col) {
        if (used[col]) {
          u[row_of[col]] += delta;
          v[col] -= delta;
        } else {
          min_reduced[col] -= delta;
        }
      }
      col0 = col1;
    } while (row_of[col0] != 0);
    do {
      const std::size_t col1 = way[col0];
      row_of[col0] = row_of[col1];
      col0 = col1;
    } while (col0 != 0);
  }
  std::vector<std::size_t> succ(n, 0);
  for (std::size_t col = 1; col <= n; ++col) succ[row_of[col] - 1] = col - 1;
  return succ;
}

}  // namespace

std::vector<std::size_t> patchedAssignmentTour(const MatX& w, TourKind kind) {
  const auto n = static_cast<std::size_t>(w.rows());
  if (n <= 2) {
    std::vector<std::size_t> order(n);
    for (std::size_t i = 0; i < n; ++i) order[i] = i;
    return order;
  }
  // An open path is a cycle through an extra end node m = n: every node reaches it at cost 0
  // and it leads only to node 0. Forbidden arcs (the diagonal, end → j ≠ 0) cost more than
  // any whole tour, so no optimal assignment uses one while another exists.
  const std::size_t m = kind == TourKind::kOpen ? n + 1 : n;
  MatX arcs = w;
  arcs.diagonal().setZero();  // never read
  const double forbidden = 2.0 * static_cast<double>(m) * arcs.maxCoeff() + 1.0;
  MatX c = MatX::Constant(static_cast<Eigen::Index>(m), static_cast<Eigen::Index>(m), forbidden);
  c.topLeftCorner(w.rows(), w.cols()) = w;
  c.diagonal().setConstant(forbidden);
  if (kind == TourKind::kOpen) {
    c.col(static_cast<Eigen::Index>(n)).head(w.rows()).setZero();
    c(static_cast<Eigen::Index>(n), 0) = 0.0;
  }
  const auto arc = [&](std::size_t a, std::size_t b) {
    return c(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b));
  };

  std::vector<std::size_t> succ = minimumAssignment(c);
  // Karp's patching: merge the largest cycle with another one through the cheapest exchange
  // of two arcs a → a', b → b' for a → b', b → a', until one cycle is left.
  std::vector<std::size_t> cycle_of(m, 0);
  while (true) {
    std::fill(cycle_of.begin(), cycle_of.end(), m);
    std::vector<std::size_t> sizes;
    for (std::size_t start = 0; start < m; ++start) {
      if (cycle_of[start] != m) continue;
      std::size_t size = 0;
      for (std::size_t node = start; cycle_of[node] == m; node = succ[node]) {
        cycle_of[node] = sizes.size();
        ++size;
      }
      sizes.push_back(size);
    }
    if (sizes.size() == 1) break;
    const auto largest_cycle =
        static_cast<std::size_t>(std::max_element(sizes.begin(), sizes.end()) - sizes.begin());
    double best = std::numeric_limits<double>::infinity();
    std::size_t best_a = m;
    std::size_t best_b = m;
    for (std::size_t a = 0; a < m; ++a) {
      if (cycle_of[a] != largest_cycle) continue;
      for (std::size_t b = 0; b < m; ++b) {
        if (cycle_of[b] == largest_cycle) continue;
        const double delta = arc(a, succ[b]) + arc(b, succ[a]) - arc(a, succ[a]) - arc(b, succ[b]);
        if (delta < best) {
          best = delta;
          best_a = a;
          best_b = b;
        }
      }
    }
    assert(best_a < m && best_b < m);
    std::swap(succ[best_a], succ[best_b]);
  }

  std::vector<std::size_t> order;
  order.reserve(n);
  for (std::size_t node = 0; order.size() < n; node = succ[node]) {
    assert(node < n);
    order.push_back(node);
  }
  return order;
}

}  // namespace tauex::coverage
