#pragma once

#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tauex/core/error.hpp"
#include "tauex/core/types.hpp"

namespace tauex::io {

/// Strict, path-aware reading of one JSON object: every getter names the field it reads in its
/// errors ("joints[2].limits.torque: must be a number"), and finish() rejects keys nobody read
/// (unknown keys are errors, so a typo never silently becomes a default).
class JsonReader {
 public:
  /// \param value the JSON value to read; must be an object.
  /// \param path its location, e.g. "joints[2]" ("" for the document root).
  /// \param code the error code thrown on bad input.
  JsonReader(const nlohmann::json& value, std::string path, ErrorCode code);

  bool has(const std::string& key) const;
  /// Marks an optional key as known (for keys the caller reads through raw() or a reader of
  /// its own) and tells whether it is present, as has() does.
  bool given(const std::string& key) {
    read_.insert(key);
    return has(key);
  }
  double number(const std::string& key);
  double number(const std::string& key, double fallback);
  long long integer(const std::string& key);
  long long integer(const std::string& key, long long fallback);
  bool boolean(const std::string& key, bool fallback);
  std::string string(const std::string& key);
  std::string string(const std::string& key, const std::string& fallback);
  Vec3 vec3(const std::string& key);
  Vec3 vec3(const std::string& key, const Vec3& fallback);
  std::vector<double> numbers(const std::string& key);
  /// An {"xyz": [..], "rpy": [..]} pose; both keys optional (zero).
  Pose pose(const std::string& key);
  /// The raw value of a key (marked as read). Throws if missing.
  const nlohmann::json& raw(const std::string& key);
  /// A nested object reader.
  JsonReader object(const std::string& key);
  /// The elements of an array, each with its path ("key[i]").
  std::vector<std::pair<const nlohmann::json*, std::string>> array(const std::string& key);

  /// Path of a key below this object.
  std::string pathOf(const std::string& key) const;
  const std::string& path() const { return path_; }
  /// Throws if any key was not read.
  void finish() const;

 private:
  const nlohmann::json& value_;
  std::string path_;
  ErrorCode code_;
  std::set<std::string> read_;
};

/// Parses JSON text; `where` names the source in errors (parse_error with line and column).
nlohmann::json parseJson(const std::string& text, const std::string& where);

/// Reads and parses a JSON file.
/// \throws tauex::Error io_error if unreadable, parse_error if not JSON.
nlohmann::json readJsonFile(const std::string& path);

/// Reads a whole text file.
/// \throws tauex::Error io_error if unreadable.
std::string readTextFile(const std::string& path);

/// Writes a whole text file atomically (temp file + rename).
/// \throws tauex::Error io_error on failure.
void writeTextFile(const std::string& path, const std::string& text);

}  // namespace tauex::io
