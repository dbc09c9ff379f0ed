#pragma once

#include <nlohmann/json.hpp>

#include "library/scene_library.hpp"
#include "plan/motion_plan.hpp"

namespace tauex::server {

/// Reads and checks a POST /plans body:
/// {"scene": "four_spheres", "robot": "arm6", "start": [6 × rad], "goal": [6 × rad],
///  "planner": "rrt_star", "cost": "ista", "iterations": 3000, "step": 1.0,
///  "goal_radius": 0.2, "time_limit": 10, "params": {"rewire_factor": 1.1, ...}, "seed": 1,
///  "speed": 0.8}. Only `scene` is required; `robot` defaults to the scene's, start and goal
/// to a valid pair drawn from the seed, the rest to the defaults of `tauex plan`. The top-level
/// planner settings and `params` both set the planner's declared parameters (one place each).
/// \param max_iterations the server's cap on `iterations`.
/// \throws tauex::Error invalid_scenario naming the field (unknown keys, wrong types, start or
///         goal of the wrong size or outside the joint limits, speed ≤ 0), invalid_parameter
///         (a planner setting out of range or over the cap, "iterations"), unknown_algorithm
///         (planner, cost), unknown_scene, unknown_robot.
MotionPlanQuery planQueryFromJson(const nlohmann::json& body, const SceneLibrary& library,
                                  long long max_iterations);

}  // namespace tauex::server
