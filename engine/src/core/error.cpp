#include "tauex/core/error.hpp"

namespace tauex {

const char* errorCodeName(ErrorCode code) {
  switch (code) {
    case ErrorCode::kInvalidArgument: return "invalid_argument";
    case ErrorCode::kInvalidParameter: return "invalid_parameter";
    case ErrorCode::kInvalidRobot: return "invalid_robot";
    case ErrorCode::kInvalidScene: return "invalid_scene";
    case ErrorCode::kInvalidScenario: return "invalid_scenario";
    case ErrorCode::kInvalidPath: return "invalid_path";
    case ErrorCode::kUnknownRobot: return "unknown_robot";
    case ErrorCode::kUnknownScene: return "unknown_scene";
    case ErrorCode::kUnknownAlgorithm: return "unknown_algorithm";
    case ErrorCode::kIoError: return "io_error";
    case ErrorCode::kParseError: return "parse_error";
  }
  return "error";
}

Error::Error(ErrorCode code, std::string where, const std::string& message)
    : std::runtime_error(where.empty() ? message : where + ": " + message),
      code_(code),
      where_(std::move(where)),
      detail_(message) {}

}  // namespace tauex
