#include "tauex/robot/holding_torque.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

#include "tauex/core/error.hpp"
#include "tauex/core/random.hpp"
#include "tauex/robot/rnea.hpp"

namespace tauex::robot {
namespace {

constexpr int kGridPoints = 65;

// Coordinate ascent of `objective` from q over a grid of kGridPoints positions per joint: first
// over each joint's whole range until no coordinate improves, then over windows of two grid
// steps around the best, each window 1/32 of the last, so that the maximum is found to far
// below a grid step. q is updated.
double climb(const RobotModel& model, const std::function<double(const VecX&)>& objective,
             VecX& q) {
  double best = objective(q);
  const VecX range = model.upperLimits() - model.lowerLimits();
  VecX window = range;
  for (int round = 0; round < 4; ++round) {
    for (bool improved = true; improved;) {
      improved = false;
      for (int j = 0; j < model.dof(); ++j) {
        const double lo = std::max(model.lowerLimits()(j), q(j) - 0.5 * window(j));
        const double hi = std::min(model.upperLimits()(j), q(j) + 0.5 * window(j));
        VecX trial = q;
        for (int k = 0; k < kGridPoints; ++k) {
          trial(j) = round == 0 ? model.lowerLimits()(j) + range(j) * k / (kGridPoints - 1)
                                : lo + (hi - lo) * k / (kGridPoints - 1);
          const double value = objective(trial);
          if (value > best * (1 + 1e-12) + 1e-15) {
            best = value;
            q(j) = trial(j);
            improved = true;
          }
        }
      }
    }
    window = round == 0 ? VecX(range * (2.0 / (kGridPoints - 1))) : VecX(window / 32.0);
  }
  return best;
}

}  // namespace

HoldingTorques worstHoldingTorques(const RobotModel& model, int samples, std::uint64_t seed) {
  TAUEX_CHECK(samples >= 1, ErrorCode::kInvalidArgument, "samples", "must be at least 1");
  const Rnea rnea(model);
  const int n = model.dof();
  // Objectives 0..n-1: |g_i|; objective n: ‖g‖².
  const auto value = [n](const VecX& g, int objective) {
    return objective < n ? std::abs(g(objective)) : g.squaredNorm();
  };
  std::vector<double> best(n + 1, -1.0);
  std::vector<VecX> start(n + 1, model.home());
  Rng rng(seed);
  for (int s = 0; s < samples; ++s) {
    const VecX q = rng.uniform(model.lowerLimits(), model.upperLimits());
    const VecX g = rnea.gravity(q);
    for (int o = 0; o <= n; ++o) {
      if (value(g, o) > best[o]) {
        best[o] = value(g, o);
        start[o] = q;
      }
    }
  }
  HoldingTorques out;
  out.per_joint = VecX::Zero(n);
  for (int o = 0; o <= n; ++o) {
    const double found = climb(
        model,
        [&](const VecX& x) {
          return value(rnea.gravity(x), o);
        },
        start[o]);
    if (o < n) {
      out.per_joint(o) = found;
    } else {
      out.max_norm_sq = found;
      out.heaviest_pose = start[o];
    }
  }
  return out;
}

double holdingEnergyUnit(const RobotModel& model) {
  return worstHoldingTorques(model).max_norm_sq * 1.0;
}

}  // namespace tauex::robot
