#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tauex/core/types.hpp"

namespace tauex::io {

/// A path (sequence of joint configurations [rad]) from JSON: either an array of arrays
/// `[[q0...], [q1...]]` or an object `{"path": [[...], ...]}`. Every configuration must have the
/// size of the first; sizes against a robot are the caller's check.
/// \throws tauex::Error (invalid_path) naming the element, e.g. "path[3][1]: must be a number".
std::vector<VecX> pathFromJson(const nlohmann::json& j, const std::string& where = "path");

/// A path from CSV text: one configuration per line, comma-separated numbers; an optional header
/// line (a first line that is not all numbers) and blank lines are skipped.
/// \throws tauex::Error (parse_error) at "WHERE:LINE:COLUMN" for a bad number or a row whose
///         length differs from the first row.
std::vector<VecX> pathFromCsv(const std::string& text, const std::string& where = "path.csv");

/// Reads a path file: CSV if the name ends in ".csv", JSON otherwise.
/// \throws tauex::Error io_error if unreadable; parse_error / invalid_path as above, prefixed
///         with the file name.
std::vector<VecX> loadPath(const std::string& file);

}  // namespace tauex::io
