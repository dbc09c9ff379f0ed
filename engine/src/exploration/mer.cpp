// mer and mer_cspace: see tauex/exploration/baselines.hpp.

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>

#include <octomap/OcTree.h>

#include "exploration/execution.hpp"
#include "tauex/exploration/cspace_entropy.hpp"
#include "tauex/planning/nearest_neighbors.hpp"
#include "tauex/robot/collision_geometry.hpp"
#include "tauex/robot/kinematics.hpp"

namespace tauex::exploration {
namespace {

// Reducible entropy [bit] of every grid cell (see the file comment).
std::vector<float> cellEntropies(const map::OccupancyMap& m) {
  const auto& grid = m.grid();
  const auto& cfg = m.config();
  const double h_lo = binaryEntropy(cfg.clamping_min), h_hi = binaryEntropy(cfg.clamping_max);
  const auto unknown = static_cast<float>(1.0 - std::min(h_lo, h_hi));
  std::vector<float> w(static_cast<std::size_t>(grid.numCells()), unknown);
  const octomap::OcTree& tree = m.octree();
  for (int i = 0; i < grid.numCells(); ++i) {
    if (grid.state(i) == VoxelState::kUnknown) continue;
    const auto k = grid.key(grid.unravel(i));
    const octomap::OcTreeNode* node = tree.search(octomap::OcTreeKey(k[0], k[1], k[2]));
    double h = 0.0;
    if (node != nullptr) {
      const double pr = node->getOccupancy();
      h = std::max(0.0, binaryEntropy(pr) - (pr > 0.5 ? h_hi : h_lo));
    }
    w[static_cast<std::size_t>(i)] = static_cast<float>(h);
  }
  return w;
}

// Calls f(linear, z_in, z_out) for every cell each ray of the gain prediction pattern crosses
// from the sensor at q: stopped by the robot's own links, at max range and after the first
// occupied cell (which is observed).
template <typename F>
void forEachViewedCell(const session::RunSession& s, const VecX& q, F&& f) {
  const auto& model = s.robot();
  const auto& grid = s.map().grid();
  thread_local std::vector<robot::WorldCapsule> capsules, occluders;
  robot::worldCapsules(model, s.setup().scene->X_WB, q, capsules);
  const Pose X_WS = s.sensor().sensorPose(q);
  const Vec3 o = X_WS.translation();
  sensor::occludingCapsules(capsules, o, occluders);
  const double max_range = model.sensor().max_range;
  for (const Vec3& dir_S : s.predictor().pattern().directions) {
    const Vec3 d = X_WS.linear() * dir_S;
    double z_end = max_range;
    for (const auto& c : occluders) {
      z_end = std::min(z_end, sensor::rayCapsuleEntry(o, d, c.p0, c.p1, c.radius));
    }
    grid.traverse(o, d, 0.0, z_end, [&](int li, double z_in, double z_out) {
      f(li, z_in, z_out);
      return grid.state(li) != VoxelState::kOccupied;
    });
  }
}

// ER [bit·m³] of the sensor at q: Σ over the prediction pattern's sectors of the cells' entropy
// times the sector volume inside each cell.
double expectedEntropyReduction(const session::RunSession& s, const std::vector<float>& w,
                                const VecX& q) {
  double sum = 0.0;
  forEachViewedCell(s, q, [&](int li, double z_in, double z_out) {
    sum += static_cast<double>(w[static_cast<std::size_t>(li)]) *
           (z_out * z_out * z_out - z_in * z_in * z_in);
  });
  return s.predictor().pattern().pixel_area * sum / 3.0;
}

// ER [bit] of the sensor at q for the configuration-space entropy: the cells its view crosses,
// each once.
double cspaceEntropyReduction(const session::RunSession& s, const CSpaceEntropy& h, const VecX& q) {
  thread_local std::vector<int> cells;
  thread_local std::vector<std::uint32_t> stamp;
  thread_local std::uint32_t mark = 0;
  const auto n = static_cast<std::size_t>(s.map().grid().numCells());
  if (stamp.size() != n) {
    stamp.assign(n, 0);
    mark = 0;
  }
  if (++mark == 0) {
    std::fill(stamp.begin(), stamp.end(), 0);
    mark = 1;
  }
  cells.clear();
  forEachViewedCell(s, q, [&](int li, double, double) {
    if (stamp[static_cast<std::size_t>(li)] == mark) return;
    stamp[static_cast<std::size_t>(li)] = mark;
    cells.push_back(li);
  });
  return h.expectedReduction(cells);
}

struct Roadmap {
  std::vector<VecX> q;
  std::vector<char> alive;
  std::vector<std::vector<int>> adj;
};

// The ER of each candidate configuration in the current map, in order; `checker` is the
// iteration's (self-filtered where the robot stands).
using ErScores = std::function<std::vector<double>(const session::MapValidityChecker& checker,
                                                   const std::vector<VecX>& candidates)>;

// The roadmap loop both variants share (see the file comment): the run stops when no reachable
// milestone's ER exceeds min_entropy.
Finished runRoadmapExploration(session::RunSession& s, double min_entropy, const ErScores& scores) {
  const ParamSet& p = s.p();
  const auto per_iteration = static_cast<std::size_t>(p.getInt("samples_per_iteration"));
  const auto max_nodes = static_cast<std::size_t>(p.getInt("max_nodes"));
  const auto neighbors = static_cast<std::size_t>(p.getInt("neighbors"));
  const auto& model = s.robot();

  Roadmap rm;
  planning::NearestNeighbors nn(model.dof());
  std::vector<std::pair<std::size_t, double>> near;

  const session::RunSession::Iteration iteration =
      [&](const std::shared_ptr<const session::MapValidityChecker>& checker,
          const VecX& q0) -> std::optional<Finished> {
    // Milestones that the map now blocks leave the roadmap.
    for (std::size_t i = 0; i < rm.q.size(); ++i) {
      if (rm.alive[i] && !checker->isValid(rm.q[i])) rm.alive[i] = 0;
    }
    auto addMilestone = [&](const VecX& x) {
      const int id = static_cast<int>(rm.q.size());
      nn.nearestK(x, neighbors, near);
      rm.q.push_back(x);
      rm.alive.push_back(1);
      rm.adj.emplace_back();
      for (const auto& [j, dist] : near) {
        if (!rm.alive[j] || !(dist > 0.0) || !checker->isMotionValid(rm.q[j], x)) continue;
        rm.adj[static_cast<std::size_t>(id)].push_back(static_cast<int>(j));
        rm.adj[j].push_back(id);
      }
      nn.add(x);
      return id;
    };
    const int start = addMilestone(q0);
    if (rm.q.size() < max_nodes) {
      const std::size_t want = std::min(per_iteration, max_nodes - rm.q.size());
      for (const VecX& x : baseline::sampleValid(s, *checker, want, 100 * want)) addMilestone(x);
    }

    // Shortest paths (ED) from the current configuration; edges checked again on the way.
    const std::size_t n = rm.q.size();
    std::vector<double> dist(n, std::numeric_limits<double>::infinity());
    std::vector<int> prev(n, -1);
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
    dist[static_cast<std::size_t>(start)] = 0.0;
    open.push({0.0, start});
    while (!open.empty()) {
      const auto [d, u] = open.top();
      open.pop();
      const auto uu = static_cast<std::size_t>(u);
      if (d > dist[uu]) continue;
      for (const int v : rm.adj[uu]) {
        const auto vv = static_cast<std::size_t>(v);
        if (!rm.alive[vv]) continue;
        const double nd = d + (rm.q[vv] - rm.q[uu]).norm();
        if (nd < dist[vv]) {
          dist[vv] = nd;
          prev[vv] = u;
          open.push({nd, v});
        }
      }
    }
    std::vector<int> reachable;
    std::vector<VecX> candidates;
    // Milestones where the robot already stands (within 0.05 rad) see what it has just seen.
    for (std::size_t i = 0; i < n; ++i) {
      if (static_cast<int>(i) != start && std::isfinite(dist[i]) && (rm.q[i] - q0).norm() >= 0.05) {
        reachable.push_back(static_cast<int>(i));
        candidates.push_back(rm.q[i]);
      }
    }
    const std::vector<double> er = scores(*checker, candidates);
    // Milestones by decreasing ER; the first whose roadmap path is still valid.
    int tries = 0;
    for (const std::size_t i : baseline::byDecreasing(er)) {
      if (!(er[i] > min_entropy) || tries >= 5) break;
      ++tries;
      std::vector<VecX> path = baseline::pathTo(rm.q, prev, reachable[i]);
      if (!baseline::pathValid(*checker, path)) continue;
      const double gain = s.predictor().predict(s.map().grid(), path.back());
      return baseline::move(s, path, gain, er[i], static_cast<int>(n));
    }
    return s.finish(StopReason::kNoInformativeConfiguration);
  };
  return s.runIterations(iteration);
}

}  // namespace

Finished runMaxEntropyReduction(session::RunSession& s) {
  return runRoadmapExploration(
      s, s.p().getDouble("min_entropy"),
      [&](const session::MapValidityChecker&, const std::vector<VecX>& qs) {
        const std::vector<float> w = cellEntropies(s.map());
        std::vector<double> er(qs.size(), 0.0);
        s.parallelFor(qs.size(), [&](std::size_t i) {
          er[i] = expectedEntropyReduction(s, w, qs[i]);
        });
        return er;
      });
}

Finished runCSpaceEntropyReduction(session::RunSession& s) {
  const ParamSet& p = s.p();
  std::vector<VecX> samples(static_cast<std::size_t>(p.getInt("entropy_samples")));
  for (VecX& x : samples) x = s.rng().uniform(s.robot().lowerLimits(), s.robot().upperLimits());
  CSpaceEntropy h(s.setup().robot, s.setup().scene->X_WB, s.map().grid(), std::move(samples),
                  p.getDouble("occupancy_prior"));
  return runRoadmapExploration(
      s, p.getDouble("min_entropy_reduction"),
      [&](const session::MapValidityChecker& checker, const std::vector<VecX>& qs) {
        h.update(s.map().grid(), &checker);
        std::vector<double> er(qs.size(), 0.0);
        s.parallelFor(qs.size(), [&](std::size_t i) {
          er[i] = cspaceEntropyReduction(s, h, qs[i]);
        });
        return er;
      });
}

}  // namespace tauex::exploration
