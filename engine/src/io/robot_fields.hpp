#pragma once

#include <functional>
#include <string>

#include "tauex/io/json_reader.hpp"
#include "tauex/robot/robot_model.hpp"

namespace tauex::io::detail {

/// Resolves a link name read at `where` to the tauex link and the named frame's pose in it.
using LinkResolver =
    std::function<robot::LinkFrame(const std::string& name, const std::string& where)>;

/// Reads a {"link", "origin"} frame.
robot::LinkFrame readLinkFrame(JsonReader r, const LinkResolver& link);

/// Reads the fields both robot formats share after the tool: "sensor", "home",
/// "safe_region_radius" and "self_collision_ignore" (pairs of link names) into `d`.
void readSharedFields(JsonReader& r, const LinkResolver& link, robot::RobotDescription& d);

/// Reads one {"type": "capsule", "from", "to", "radius"} object.
robot::Capsule readCapsule(JsonReader r);

}  // namespace tauex::io::detail
