#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "tauex/robot/robot_model.hpp"

namespace tauex::io {

/// Builds a validated robot from its JSON description (format: api/schemas/robot.schema.json).
/// \throws tauex::Error (invalid_robot) naming the JSON path of the bad field.
robot::RobotModel robotFromJson(const nlohmann::json& j);

/// Loads a robot file; errors are prefixed with the file name.
robot::RobotModel loadRobot(const std::string& path);

/// The robot as JSON in the same format it is read from.
nlohmann::json robotToJson(const robot::RobotModel& model);

}  // namespace tauex::io
