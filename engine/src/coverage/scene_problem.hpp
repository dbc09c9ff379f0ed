#pragma once

#include <cstdint>
#include <memory>

#include "tauex/core/params.hpp"
#include "tauex/coverage/coverage_planner.hpp"
#include "tauex/geometry/scene.hpp"
#include "tauex/robot/robot_model.hpp"
#include "tauex/sensor/scene_ray_caster.hpp"

namespace tauex::coverage {

/// Stream of the run's seed that samples the explorable region (independent of the planner's).
constexpr std::uint64_t kExplorableStream = 0x6578706cULL;

/// The coverage problem of a run in the known scene from checked parameter values: validity
/// against the scene, cost `cost`, F(q) from `coverage` ("sensor": what the wrist sensor sees
/// through `caster`; "tool": the tool footprint of `tool_radius`), q_init = scene.start (or the
/// robot's home). With `explorable`, the goal region is the workspace box at `resolution` and
/// the coverable cells are the explorable region (`explorable_samples` configurations drawn
/// from Rng(seed).split(kExplorableStream)); otherwise the scene's coverage_goal box and its
/// cells outside every primitive obstacle.
CoverageProblem sceneProblem(const std::shared_ptr<const robot::RobotModel>& robot,
                             const std::shared_ptr<const geometry::Scene>& scene,
                             const ParamSet& params, bool explorable, std::uint64_t seed,
                             const std::shared_ptr<const sensor::SceneRayCaster>& caster);

}  // namespace tauex::coverage
