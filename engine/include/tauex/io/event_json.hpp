#pragma once

#include <nlohmann/json.hpp>

#include "tauex/core/events.hpp"

namespace tauex::io {

/// The event as one JSON object: {"type": "scan_applied" | "robot_moved" | "energy_spent" |
/// "plan_chosen" | "finished", "step": .., ...}. Voxel changes are listed as
/// [k0, k1, k2, state] when `include_voxels`, otherwise only counted ("changed").
/// energy_spent carries "torque_ratio", finished "max_torque_ratio" and "scans".
nlohmann::json eventToJson(const Event& event, bool include_voxels = true);

/// {"unknown": .., "free": .., "occupied": .., "explored": ..} [m³]
nlohmann::json toJson(const MapVolumes& v);

}  // namespace tauex::io
