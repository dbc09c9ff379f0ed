#pragma once

#include <memory>
#include <string>

#include "tauex/core/types.hpp"

namespace tauex::cost {

/// The cost of moving along a straight joint-space edge, the objective every planner, coverage
/// and exploration algorithm minimises. Costs are additive along a path: c(σ) = c₀ + Σ c(e).
/// Implementations are immutable after construction and `edgeCost` is thread-safe (callers on
/// different threads share one instance).
class EdgeCost {
 public:
  virtual ~EdgeCost() = default;

  /// Registered name: "ed", "ista", ...
  virtual std::string name() const = 0;

  /// Cost of the straight edge from `from` to `to` (planning configurations [rad]).
  virtual double edgeCost(const VecX& from, const VecX& to) const = 0;

  /// Whether edgeCost(a, b) == edgeCost(b, a) for all a, b (ED yes; ISTA no: gravity).
  virtual bool symmetric() const = 0;

  /// The cost of the empty path, ĉ₀ (0 by default; eq. 5.14 uses a small ε > 0).
  virtual double initialCost() const { return 0.0; }

  /// Whether the cost has an endpoint term h (see endpointTerm) with
  ///   c(b → a) = c(a → b) + h(b) − h(a)   and   0 ≤ h(a) ≤ c(a → b)   for all a, b,
  /// so that a planner caching h per node obtains reverse edge costs from forward ones and a
  /// lower bound on every edge leaving a node. Symmetric costs have one (h = 0); ISTA has
  /// h(q) = Δt·|g(q)|² (its first torque sample is the gravity hold at the start).
  virtual bool hasEndpointTerm() const { return symmetric(); }

  /// h(q) of hasEndpointTerm() in the cost's units (0 by default; meaningful only when
  /// hasEndpointTerm()). \param q planning configuration [rad].
  virtual double endpointTerm(const VecX& q) const {
    (void)q;
    return 0.0;
  }

  /// edgeCost(from, to) when h(from) = endpointTerm(from) is already known; implementations may
  /// use it to save work and return the same value up to rounding. Default: edgeCost(from, to).
  virtual double edgeCostFromTerm(const VecX& from, double from_term, const VecX& to) const {
    (void)from_term;
    return edgeCost(from, to);
  }
};

/// Euclidean distance in joint space, |to − from| [rad]: the "d" of d-RRT*.
class EuclideanCost final : public EdgeCost {
 public:
  std::string name() const override { return "ed"; }
  double edgeCost(const VecX& from, const VecX& to) const override { return (to - from).norm(); }
  bool symmetric() const override { return true; }
};

}  // namespace tauex::cost
