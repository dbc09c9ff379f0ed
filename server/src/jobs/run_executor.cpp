#include "jobs/run_executor.hpp"

#include <cassert>

#include "jobs/exploration_executor.hpp"

namespace tauex::server {

void AlgorithmRegistry::add(AlgorithmEntry entry) {
  assert(find(entry.name) == nullptr);
  entries_.push_back(std::move(entry));
}

const AlgorithmEntry* AlgorithmRegistry::find(const std::string& name) const {
  for (const auto& e : entries_) {
    if (e.name == name) return &e;
  }
  return nullptr;
}

std::string AlgorithmRegistry::namesList() const {
  std::string out;
  for (const auto& e : entries_) out += (out.empty() ? "" : ", ") + e.name;
  return out.empty() ? "none" : out;
}

AlgorithmRegistry defaultAlgorithms() {
  AlgorithmRegistry registry;
  // Each exploration or coverage algorithm of the engine is registered here with one add() of
  // its AlgorithmEntry, built from the module's own parameter declarations.
  addExplorationAlgorithms(registry);
  return registry;
}

nlohmann::json paramSpecJson(const ParamSpec& spec) {
  nlohmann::json j = {{"name", spec.name},
                      {"type", paramTypeName(spec.type)},
                      {"doc", spec.doc},
                      {"unit", spec.unit}};
  switch (spec.type) {
    case ParamType::kInt:
      j["default"] = static_cast<long long>(spec.default_number);
      j["min"] = static_cast<long long>(spec.min);
      j["max"] = static_cast<long long>(spec.max);
      break;
    case ParamType::kDouble:
      j["default"] = spec.default_number;
      j["min"] = spec.min;
      j["max"] = spec.max;
      break;
    case ParamType::kBool: j["default"] = spec.default_number != 0.0; break;
    case ParamType::kString:
      j["default"] = spec.default_string;
      j["choices"] = spec.choices;
      break;
  }
  return j;
}

}  // namespace tauex::server
