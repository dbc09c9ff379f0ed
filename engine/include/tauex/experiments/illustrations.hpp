#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "tauex/core/types.hpp"
#include "tauex/geometry/scene.hpp"
#include "tauex/robot/robot_model.hpp"

namespace tauex::experiments {

/// The chapter-3 illustrations (Figs. 3.7–3.9): τ-RRT* and d-RRT* in a 2-D joint subspace.
struct IllustrationOptions {
  std::vector<long long> iterations = {1000, 5000};  ///< RRT* iteration limits
  double step = 0.3;                                 ///< extension step [rad]
  double speed = 0.8;      ///< average joint speed of the executed paths [rad/s]
  std::uint64_t seed = 1;  ///< every run of a scenario plans from Rng(seed).split(scenario)
  int threads = 0;         ///< worker threads (≤ 0: all cores)
  int obstacle_grid = 60;  ///< cells per axis of the sampled joint-space obstacle picture
};

/// One planning run of an illustration.
struct IllustrationRun {
  std::string scenario;  ///< "shoulder" (around a sphere) or "lowering" (empty scene)
  std::string planner;   ///< "tau-RRT*" or "d-RRT*"
  long long iterations = 0;
  bool found = false;
  std::vector<std::array<double, 2>> path;        ///< subspace configurations [rad]
  std::vector<std::array<double, 4>> tree_edges;  ///< parent (x, y) → child (x, y) [rad]
  double energy = 0;        ///< true energy at options.speed [N²·m²·s] (NaN without a path)
  bool admissible = false;  ///< the execution stayed within the torque limits
  double ista = 0;          ///< ISTA of the path [N²·m²·s]
  double ed = 0;            ///< ED of the path [rad]
};

/// A 2-D planning problem: which joints move, where from and to, the fixed rest.
struct IllustrationScenario {
  std::string name;
  std::array<int, 2> joints{};  ///< planning-joint indices of the two moving joints
  std::array<std::string, 2> joint_names;
  std::array<double, 2> start{}, goal{};       ///< [rad]
  std::array<double, 2> lower{}, upper{};      ///< [rad]
  VecX fixed;                                  ///< full configuration the other joints keep [rad]
  std::vector<std::array<double, 2>> blocked;  ///< centres of invalid cells of the grid [rad]
};

struct IllustrationResult {
  std::vector<IllustrationScenario> scenarios;
  std::vector<IllustrationRun> runs;  ///< per scenario, per iteration limit: τ-RRT*, d-RRT*
};

/// "shoulder": shoulder abduction and flexion, the other joints at 0, in `scene` (four_spheres),
/// between a seeded valid start and goal whose straight motion collides; "lowering": shoulder
/// and elbow flexion in an empty copy of `scene`, from the arm raised forward (1.6, 0.1) to
/// hanging (0, 0.1). The planners work in the 2-D box of the two joints' limits; configurations
/// are embedded into the full one for validity, cost (ED, ISTA) and execution.
/// \throws tauex::Error (invalid_argument) for empty iterations or a bad step.
IllustrationResult runIllustrations(std::shared_ptr<const robot::RobotModel> model,
                                    std::shared_ptr<const geometry::Scene> scene,
                                    const IllustrationOptions& options);

}  // namespace tauex::experiments
