#pragma once

#include <memory>
#include <string>
#include <vector>

#include "tauex/cost/cost.hpp"
#include "tauex/robot/rnea.hpp"
#include "tauex/robot/robot_model.hpp"
#include "tauex/trajectory/quintic.hpp"

namespace tauex::cost {

/// Parameters of the integral-squared torque approximation (dissertation sec. 3.4).
struct IstaOptions {
  int samples = 5;       ///< m: the quintic is sampled at t_i = iΔt, i = 0 … m−2 (m ≥ 2)
  double dt = 0.1;       ///< Δt [s]; the edge lasts t_f = (m−1)Δt
  double epsilon = 0.0;  ///< ĉ₀, the cost of the empty path (eq. 5.14) [N²·m²·s]
};

/// ISTA, the cost of τ-RRT*: the edge q_a → q_b is executed as the rest-to-rest quintic of
/// eqs. 3.11–3.16 over t_f = (m−1)Δt, and Ĵ = Σ_{i=0}^{m−2} τ(t_i)ᵀτ(t_i) Δt (eq. 3.17) with τ
/// from the fast inverse dynamics [N²·m²·s]. Asymmetric: Ĵ(a→b) − Ĵ(b→a) = Δt(|g(a)|² −
/// |g(b)|²); a zero-length edge costs (m−1)Δt |g(q)|². Immutable and thread-safe.
class IstaCost final : public EdgeCost {
 public:
  /// \throws tauex::Error (invalid_parameter) for samples < 2 or dt ≤ 0; (invalid_robot) if
  ///         the robot has too many joints for the fast kernel.
  IstaCost(std::shared_ptr<const robot::RobotModel> model, IstaOptions options = {});

  std::string name() const override { return "ista"; }
  /// \param from, to planning configurations, size dof() [rad] (sizes are asserted).
  double edgeCost(const VecX& from, const VecX& to) const override;
  bool symmetric() const override { return false; }
  double initialCost() const override { return options_.epsilon; }
  bool hasEndpointTerm() const override { return true; }
  /// h(q) = Δt·|g(q)|² [N²·m²·s]: Ĵ(b→a) = Ĵ(a→b) + h(b) − h(a) exactly (the reverse quintic
  /// visits the same states with q̇ negated, which leaves τ unchanged, one sample later), and
  /// Ĵ(a→b) ≥ h(a) (the i = 0 term). \param q size dof() [rad] (asserted).
  double endpointTerm(const VecX& q) const override;
  /// Ĵ(from→to) = from_term + the samples i = 1 … m−2 (one inverse-dynamics call fewer).
  double edgeCostFromTerm(const VecX& from, double from_term, const VecX& to) const override;

  /// ISTA's static part of the edge: the same samples with q̇ = q̈ = 0, Σ_{i=0}^{m−2}
  /// |g(q(t_i))|² Δt [N²·m²·s]; edgeCost minus this is what the accelerations of an edge
  /// lasting (m−1)Δt add. Equal to edgeCost for a zero-length edge.
  double staticEdgeCost(const VecX& from, const VecX& to) const;
  const IstaOptions& options() const { return options_; }
  const robot::RobotModel& model() const { return *model_; }

 private:
  std::shared_ptr<const robot::RobotModel> model_;
  // Σ_{i=first}^{m−2} τ(t_i)ᵀτ(t_i) Δt along the quintic from → to.
  double sampleSum(const VecX& from, const VecX& to, int first, double initial) const;

  robot::Rnea rnea_;
  IstaOptions options_;
  // Per sample i: q = from + p·Δq, q̇ = dp·Δq, q̈ = ddp·Δq (dp, ddp already divided by t_f, t_f²).
  std::vector<trajectory::QuinticBlend> blends_;
};

}  // namespace tauex::cost
