// rf: see tauex/exploration/baselines.hpp.

#include <algorithm>

#include "exploration/execution.hpp"

namespace tauex::exploration {

Finished runRatingFunctions(session::RunSession& s) {
  const ParamSet& p = s.p();
  const double w_gain = p.getDouble("w_gain");
  const double w_dist = p.getDouble("w_dist");
  const double h = p.getDouble("fd_step");
  const double line_step = p.getDouble("line_step");
  const int line_points = static_cast<int>(p.getInt("line_points"));
  const int climb_steps = static_cast<int>(p.getInt("climb_steps"));
  const auto samples = static_cast<std::size_t>(p.getInt("samples"));
  const double min_gain = p.getDouble("min_gain");
  const int n = s.robot().dof();

  const session::RunSession::Iteration iteration =
      [&](const std::shared_ptr<const session::MapValidityChecker>& checker,
          const VecX& q0) -> std::optional<Finished> {
    auto ratings = [&](const std::vector<VecX>& qs, std::vector<double>* gains) {
      std::vector<double> v = s.predictGains(qs);
      std::vector<double> r(qs.size());
      for (std::size_t i = 0; i < qs.size(); ++i)
        r[i] = w_gain * v[i] - w_dist * (qs[i] - q0).norm();
      if (gains != nullptr) *gains = std::move(v);
      return r;
    };

    // Climb the rating from q0 along its gradient through safe configurations.
    std::vector<VecX> climb = {q0};
    VecX x = q0;
    std::vector<double> gx;
    double rx = ratings({x}, &gx)[0];
    double vx = gx[0];
    for (int c = 0; c < climb_steps; ++c) {
      std::vector<VecX> probes;
      for (int j = 0; j < n; ++j) {
        VecX a = x, b = x;
        a[j] += h;
        b[j] -= h;
        probes.push_back(a);
        probes.push_back(b);
      }
      const std::vector<double> rp = ratings(probes, nullptr);
      VecX grad(n);
      for (int j = 0; j < n; ++j) {
        grad[j] = (rp[static_cast<std::size_t>(2 * j)] - rp[static_cast<std::size_t>(2 * j + 1)]) /
                  (2.0 * h);
      }
      if (!(grad.norm() > 1e-12)) break;
      const VecX dir = grad.normalized();
      std::vector<VecX> line;
      VecX prev = x;
      for (int k = 1; k <= line_points; ++k) {
        const VecX y = x + (k * line_step) * dir;
        if (!checker->isMotionValid(prev, y)) break;
        line.push_back(y);
        prev = y;
      }
      if (line.empty()) break;
      std::vector<double> gl;
      const std::vector<double> rl = ratings(line, &gl);
      const auto best =
          static_cast<std::size_t>(std::max_element(rl.begin(), rl.end()) - rl.begin());
      if (!(rl[best] > rx + 1e-12)) break;  // a local maximum of the rating
      // The chosen configuration is reached along the gradient line through all before it.
      for (std::size_t k = 0; k <= best; ++k) climb.push_back(line[k]);
      x = line[best];
      rx = rl[best];
      vx = gl[best];
    }
    if (climb.size() > 1 && rx > 0.0 && vx > min_gain) {
      return baseline::move(s, climb, vx, rx, static_cast<int>(climb.size()));
    }

    // Local maximum: jump to the best random configuration with positive rating.
    const std::vector<VecX> cands = baseline::sampleValid(s, *checker, samples, 100 * samples);
    std::vector<double> gc;
    const std::vector<double> rc = ratings(cands, &gc);
    int tries = 0;
    for (const std::size_t i : baseline::byDecreasing(rc)) {
      if (!(rc[i] > 0.0) || !(gc[i] > min_gain) || tries >= 5) break;
      ++tries;
      const std::vector<VecX> path = baseline::connect(s, checker, q0, cands[i]);
      if (s.canceled()) return s.finish(StopReason::kCanceled);
      if (!path.empty())
        return baseline::move(s, path, gc[i], rc[i], static_cast<int>(cands.size()));
    }
    return s.finish(StopReason::kNoInformativeConfiguration);
  };
  return s.runIterations(iteration);
}

}  // namespace tauex::exploration
