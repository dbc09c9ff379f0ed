#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tauex/core/error.hpp"
#include "tauex/core/types.hpp"

namespace tauex::io {

nlohmann::json toJson(const Vec3& v);
nlohmann::json toJson(const VecX& v);
/// {"xyz": [..], "rpy": [..]}
nlohmann::json toJson(const Pose& X);

/// An array of the items' JSON, e.g. a path of configurations or a mesh's vertices.
template <typename T>
nlohmann::json toJson(const std::vector<T>& items) {
  nlohmann::json a = nlohmann::json::array();
  for (const T& item : items) a.push_back(toJson(item));
  return a;
}

/// Runs `load`, prefixing the location of any tauex::Error it throws with `file`, so every
/// error of a file loader reads "scenes/E1.json: obstacles[3].radius: must be positive".
template <typename F>
auto withFileContext(const std::string& file, F&& load) -> decltype(load()) {
  try {
    return load();
  } catch (const Error& e) {
    if (e.where().rfind(file, 0) == 0) throw;
    throw Error(e.code(), e.where().empty() ? file : file + ": " + e.where(), e.detail());
  }
}

}  // namespace tauex::io
