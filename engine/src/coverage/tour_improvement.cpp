#include "tauex/coverage/tour_improvement.hpp"

#include <algorithm>
#include <cassert>
#include <limits>

namespace tauex::coverage {

namespace {

// The virtual end node of an open tour: reached from every node at cost 0, leads to node 0.
constexpr std::size_t kEnd = std::numeric_limits<std::size_t>::max();

// A tour seen as a cycle of n + 1 positions: 0 … n−1 hold `order`, position n is the node
// after the last one (node 0 again for a closed tour, the virtual end for an open one). Moves
// touch positions 1 … n−1 only, so node 0 and the virtual end stay where they are.
class CyclicView {
 public:
  CyclicView(const MatX& w, const std::vector<std::size_t>& order, TourKind kind)
      : w_(w), order_(order), kind_(kind), n_(order.size()) {
    MatX arcs = w;
    arcs.diagonal().setZero();  // never read
    // A move must gain more than rounding noise, so that the searches terminate.
    min_gain_ = 1e-12 * std::max(arcs.maxCoeff(), 1e-300);
  }

  std::size_t size() const { return n_; }
  // The node at position p ∈ [0, n].
  std::size_t at(std::size_t p) const {
    if (p < n_) return order_[p];
    return kind_ == TourKind::kClosed ? order_[0] : kEnd;
  }
  // Cost of the arc a → b; a is never the virtual end (it only ever precedes node 0).
  double arc(std::size_t a, std::size_t b) const {
    assert(a != kEnd);
    if (b == kEnd) return 0.0;
    return w_(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b));
  }
  double arcAt(std::size_t p, std::size_t q) const { return arc(at(p), at(q)); }
  bool improves(double delta) const { return delta < -min_gain_; }

 private:
  const MatX& w_;
  const std::vector<std::size_t>& order_;
  TourKind kind_;
  std::size_t n_;
  double min_gain_ = 0.0;
};

// Runs pass(view, n) over the tour's n positions until it moves nothing; it returns its moves.
template <typename Pass>
std::size_t untilNoMove(const MatX& w, const std::vector<std::size_t>& order, TourKind kind,
                        Pass pass) {
  const CyclicView view(w, order, kind);
  std::size_t moves = 0;
  while (const std::size_t made = pass(view, view.size())) moves += made;
  return moves;
}

}  // namespace

std::vector<std::size_t> nearestNeighbourTour(const MatX& w, std::size_t start) {
  const auto n = static_cast<std::size_t>(w.rows());
  assert(start < n);
  std::vector<std::size_t> tour;
  tour.reserve(n);
  std::vector<char> visited(n, 0);
  std::size_t current = start;
  visited[current] = 1;
  tour.push_back(current);
  for (std::size_t step = 1; step < n; ++step) {
    std::size_t best = n;
    double best_cost = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < n; ++j) {
      if (visited[j]) continue;
      const double c = w(static_cast<Eigen::Index>(current), static_cast<Eigen::Index>(j));
      if (best == n || c < best_cost) {
        best = j;
        best_cost = c;
      }
    }
    visited[best] = 1;
    tour.push_back(best);
    current = best;
  }
  std::rotate(tour.begin(), std::find(tour.begin(), tour.end(), std::size_t{0}), tour.end());
  return tour;
}

std::size_t improveTwoOpt(const MatX& w, std::vector<std::size_t>& order, TourKind kind) {
  return untilNoMove(w, order, kind, [&](const CyclicView& view, std::size_t n) {
    std::size_t moves = 0;
    for (std::size_t i = 1; i + 1 < n; ++i) {
      for (std::size_t j = i + 1; j < n; ++j) {
        // Reverse positions i … j: arcs (i−1, i) and (j, j+1) become (i−1, j) and (i, j+1).
        const double delta = view.arcAt(i - 1, j) + view.arcAt(i, j + 1) - view.arcAt(i - 1, i) -
                             view.arcAt(j, j + 1);
        if (view.improves(delta)) {
          std::reverse(order.begin() + static_cast<std::ptrdiff_t>(i),
                       order.begin() + static_cast<std::ptrdiff_t>(j + 1));
          ++moves;
        }
      }
    }
    return moves;
  });
}

std::size_t improveOrOpt(const MatX& w, std::vector<std::size_t>& order, TourKind kind) {
  return untilNoMove(w, order, kind, [&](const CyclicView& view, std::size_t n) {
    std::size_t moves = 0;
    for (std::size_t length = 1; length <= 3; ++length) {
      for (std::size_t i = 1; i + length <= n; ++i) {
        // The segment occupies positions i … e; it leaves the gap between i−1 and e+1.
        const std::size_t e = i + length - 1;
        const std::size_t first = view.at(i);
        const std::size_t last = view.at(e);
        const double removal =
            view.arcAt(i - 1, e + 1) - view.arcAt(i - 1, i) - view.arcAt(e, e + 1);
        for (std::size_t p = 0; p < n; ++p) {
          if (p + 1 >= i && p <= e) continue;  // p ∈ [i−1, e]: the segment's own place
          // Insert between positions p and p+1.
          const std::size_t a = view.at(p);
          const std::size_t b = view.at(p + 1);
          const double delta = removal + view.arc(a, first) + view.arc(last, b) - view.arc(a, b);
          if (!view.improves(delta)) continue;
          const auto it = [&](std::size_t q) {
            return order.begin() + static_cast<std::ptrdiff_t>(q);
          };
          if (p < i) {
            std::rotate(it(p + 1), it(i), it(e + 1));
          } else {
            std::rotate(it(i), it(e + 1), it(p + 1));
          }
          ++moves;
          break;
        }
      }
    }
    return moves;
  });
}

std::size_t improveOrThreeOpt(const MatX& w, std::vector<std::size_t>& order, TourKind kind) {
  return untilNoMove(w, order, kind, [&](const CyclicView& view, std::size_t n) {
    std::size_t moves = 0;
    // Segments S2 = positions [i, j) and S3 = [j, k) swap: prev S2 S3 next → prev S3 S2 next.
    for (std::size_t i = 1; i + 1 < n; ++i) {
      std::size_t j = i + 1;
      while (j < n) {
        const double cut_prev = view.arcAt(i - 1, i);
        const double cut_mid = view.arcAt(j - 1, j);
        bool applied = false;
        for (std::size_t k = j + 1; k <= n && !applied; ++k) {
          const double delta = view.arcAt(i - 1, j) + view.arcAt(k - 1, i) + view.arcAt(j - 1, k) -
                               cut_prev - cut_mid - view.arcAt(k - 1, k);
          if (!view.improves(delta)) continue;
          std::rotate(order.begin() + static_cast<std::ptrdiff_t>(i),
                      order.begin() + static_cast<std::ptrdiff_t>(j),
                      order.begin() + static_cast<std::ptrdiff_t>(k));
          applied = true;
        }
        // After a move the positions from i on hold other nodes: scan the same (i, j) again.
        if (applied) {
          ++moves;
        } else {
          ++j;
        }
      }
    }
    return moves;
  });
}

}  // namespace tauex::coverage
