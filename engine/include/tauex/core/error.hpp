#pragma once

#include <stdexcept>
#include <string>

namespace tauex {

/// Stable error codes. The server maps each to an HTTP status and puts the string in the
/// `code` field of its problem+json; scripts match on them, so they never change once shipped.
enum class ErrorCode {
  kInvalidArgument,   ///< a function argument has the wrong size or value
  kInvalidParameter,  ///< an algorithm parameter is unknown, of the wrong type or out of range
  kInvalidRobot,      ///< a robot description fails validation
  kInvalidScene,      ///< a scene description fails validation
  kInvalidScenario,   ///< a run/plan request fails validation
  kInvalidPath,       ///< a path (sequence of configurations) fails validation
  kUnknownRobot,      ///< no robot with that id
  kUnknownScene,      ///< no scene with that id
  kUnknownAlgorithm,  ///< no algorithm, planner or cost with that name
  kIoError,           ///< a file could not be read or written
  kParseError,        ///< a file is not valid JSON / CSV / mesh
};

/// The stable string of a code, e.g. "invalid_parameter".
const char* errorCodeName(ErrorCode code);

/// A caller error: bad input, named precisely. `where()` is the offending field as a JSON
/// pointer-like path (e.g. "joints[2].limits.position") or a file name, possibly both
/// ("scenes/E1.json: obstacles[3].radius").
class Error : public std::runtime_error {
 public:
  Error(ErrorCode code, std::string where, const std::string& message);

  ErrorCode code() const { return code_; }
  const char* codeName() const { return errorCodeName(code_); }
  const std::string& where() const { return where_; }
  /// The message without the location prefix.
  const std::string& detail() const { return detail_; }

 private:
  ErrorCode code_;
  std::string where_;
  std::string detail_;
};

}  // namespace tauex

/// Throws tauex::Error(code, where, message) unless `cond` holds. For caller errors only.
#define TAUEX_CHECK(cond, code, where, message)                    \
  do {                                                             \
    if (!(cond)) throw ::tauex::Error((code), (where), (message)); \
  } while (false)
