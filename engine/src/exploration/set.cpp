// set: see tauex/exploration/baselines.hpp.

#include <algorithm>
#include <cmath>

#include "exploration/execution.hpp"
#include "tauex/planning/nearest_neighbors.hpp"

namespace tauex::exploration {
namespace {

struct EstNode {
  VecX q;
  int parent = -1;
  std::vector<VecX> path;  // the planned path parent → this node
};

// Whether some free cell with an unknown face neighbour lies within `radius` of p.
bool frontierWithin(const map::DenseGrid& grid, const Vec3& p, double radius) {
  const double res = grid.resolution();
  const Vec3 a = (p - Vec3::Constant(radius) - grid.origin()) / res;
  const Vec3 b = (p + Vec3::Constant(radius) - grid.origin()) / res;
  const map::CellIndex lo{std::max(0, static_cast<int>(std::floor(a.x()))),
                          std::max(0, static_cast<int>(std::floor(a.y()))),
                          std::max(0, static_cast<int>(std::floor(a.z())))};
  const map::CellIndex hi{std::min(grid.size(0) - 1, static_cast<int>(std::floor(b.x()))),
                          std::min(grid.size(1) - 1, static_cast<int>(std::floor(b.y()))),
                          std::min(grid.size(2) - 1, static_cast<int>(std::floor(b.z())))};
  const double r2 = radius * radius;
  static const int kNbr[6][3] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                 {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
  for (int z = lo.z; z <= hi.z; ++z) {
    for (int y = lo.y; y <= hi.y; ++y) {
      for (int x = lo.x; x <= hi.x; ++x) {
        if (grid.state(x, y, z) != VoxelState::kFree) continue;
        if ((grid.cellCenter({x, y, z}) - p).squaredNorm() > r2) continue;
        for (const auto& d : kNbr) {
          const int nx = x + d[0], ny = y + d[1], nz = z + d[2];
          if (grid.contains(nx, ny, nz) && grid.state(nx, ny, nz) == VoxelState::kUnknown) {
            return true;
          }
        }
      }
    }
  }
  return false;
}

// Whether the segment a–b [m] crosses no occupied cell of the map.
bool clearLine(const map::DenseGrid& grid, const Vec3& a, const Vec3& b) {
  return grid.traverse(a, b - a, 0.0, 1.0, [&](int li, double, double) {
    return grid.state(li) != VoxelState::kOccupied;
  });
}

// A uniform sample of the n-ball of radius delta around c.
VecX sampleBall(Rng& rng, const VecX& c, double delta) {
  VecX d(c.size());
  for (Eigen::Index j = 0; j < d.size(); ++j) d[j] = rng.normal();
  const double norm = d.norm();
  if (!(norm > 0.0)) return c;
  const double r = delta * std::pow(rng.uniform01(), 1.0 / static_cast<double>(c.size()));
  return c + (r / norm) * d;
}

struct LocalTree {
  std::vector<VecX> q;
  std::vector<int> parent;
};

}  // namespace

Finished runSensorExplorationTree(session::RunSession& s) {
  const ParamSet& p = s.p();
  const double delta = p.getDouble("delta");
  const double rho = p.getDouble("rho");
  const long long k_samples = p.getInt("K");
  const double local_step = p.getDouble("local_step");
  const double min_gain = p.getDouble("min_gain");
  const auto& model = s.robot();
  const double lfb_radius = rho + model.sensor().max_range;

  std::vector<EstNode> est;
  est.push_back({s.q(), -1, {}});
  int cur = 0;

  const session::RunSession::Iteration iteration =
      [&](const std::shared_ptr<const session::MapValidityChecker>& checker,
          const VecX& q0) -> std::optional<Finished> {
    const auto& grid = s.map().grid();
    const Vec3 s0 = s.sensor().sensorPose(q0).translation();
    auto admissible = [&](const VecX& x) {
      const Vec3 sx = s.sensor().sensorPose(x).translation();
      return (sx - s0).norm() <= rho && clearLine(grid, s0, sx);
    };
    // Grows a tree in the ball D around q0; `lazy`: no collision checks, admissible nodes only.
    auto grow = [&](bool lazy) {
      LocalTree tree;
      tree.q.push_back(q0);
      tree.parent.push_back(-1);
      planning::NearestNeighbors nn(model.dof());
      nn.add(q0);
      for (long long i = 0; i < k_samples; ++i) {
        const VecX x = sampleBall(s.rng(), q0, delta);
        if (!model.withinLimits(x)) continue;
        const auto near = static_cast<int>(nn.nearest(x));
        const VecX& from = tree.q[static_cast<std::size_t>(near)];
        const VecX d = x - from;
        const double len = d.norm();
        if (!(len > 1e-12)) continue;
        const VecX y = len > local_step ? VecX(from + (local_step / len) * d) : x;
        if (lazy ? !admissible(y) : !checker->isMotionValid(from, y)) continue;
        tree.q.push_back(y);
        tree.parent.push_back(near);
        nn.add(y);
      }
      return tree;
    };

    std::vector<VecX> path;
    double gain = 0.0, utility = 0.0;
    int tree_size = 0;
    if (frontierWithin(grid, s0, lfb_radius)) {
      // The RRT in D: the admissible node of largest gain.
      const LocalTree tree = grow(false);
      tree_size = static_cast<int>(tree.q.size());
      std::vector<VecX> adm;
      std::vector<int> adm_index;
      for (std::size_t i = 1; i < tree.q.size(); ++i) {
        if (admissible(tree.q[i])) {
          adm.push_back(tree.q[i]);
          adm_index.push_back(static_cast<int>(i));
        }
      }
      const std::vector<double> v = s.predictGains(adm);
      const auto best = std::max_element(v.begin(), v.end());  // the first of equal gains
      if (best != v.end() && *best > min_gain) {
        path = baseline::pathTo(tree.q, tree.parent,
                                adm_index[static_cast<std::size_t>(best - v.begin())]);
        gain = utility = *best;
      } else {
        // The lazy tree: its valid nodes by decreasing gain, reached through the planner.
        const LocalTree lazy = grow(true);
        tree_size = static_cast<int>(lazy.q.size());
        std::vector<VecX> cand;
        for (std::size_t i = 1; i < lazy.q.size(); ++i) {
          if (checker->isValid(lazy.q[i])) cand.push_back(lazy.q[i]);
        }
        const std::vector<double> vl = s.predictGains(cand);
        int tries = 0;
        for (const std::size_t i : baseline::byDecreasing(vl)) {
          if (!(vl[i] > min_gain) || tries >= 3) break;
          ++tries;
          path = baseline::connect(s, checker, q0, cand[i]);
          if (s.canceled()) return s.finish(StopReason::kCanceled);
          if (!path.empty()) {
            gain = utility = vl[i];
            break;
          }
        }
      }
    }

    if (!path.empty()) {
      std::optional<Finished> end = baseline::move(s, path, gain, utility, tree_size);
      est.push_back({path.back(), cur, path});
      cur = static_cast<int>(est.size()) - 1;
      return end;
    }

    // Nothing informative here: backtrack to the parent in the exploration tree.
    const int parent = est[static_cast<std::size_t>(cur)].parent;
    if (parent < 0) return s.finish(StopReason::kNoInformativeConfiguration);
    const VecX target = est[static_cast<std::size_t>(parent)].q;
    std::vector<VecX> back;
    // The way it came, reversed (it ran through free cells), from where the robot stands.
    std::vector<VecX> reversed = est[static_cast<std::size_t>(cur)].path;
    std::reverse(reversed.begin(), reversed.end());
    if (reversed.size() >= 2) {
      reversed.front() = q0;
      reversed.back() = target;
      if (baseline::pathValid(*checker, reversed)) back = reversed;
    }
    if (back.empty()) back = baseline::connect(s, checker, q0, target);
    if (s.canceled()) return s.finish(StopReason::kCanceled);
    if (back.empty()) {
      return s.finish(StopReason::kNoInformativeConfiguration,
                      "cannot backtrack to the previous node of the exploration tree");
    }
    cur = parent;
    return baseline::move(s, back, 0.0, 0.0, 0);
  };
  return s.runIterations(iteration);
}

}  // namespace tauex::exploration
