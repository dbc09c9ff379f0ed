#include "jobs/run_executor.hpp"

#include <cassert>

#include "jobs/engine_executor.hpp"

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

std::vector<AlgorithmInfo> AlgorithmRegistry::infos() const {
  std::vector<AlgorithmInfo> out;
  out.reserve(entries_.size());
  for (const auto& e : entries_) out.push_back({e.name, e.kind, e.name, e.summary, e.params});
  return out;
}

AlgorithmRegistry defaultAlgorithms() {
  AlgorithmRegistry registry;
  // Every exploration and coverage algorithm of the engine, with the declarations of its
  // module; other executors (e.g. for tests) add their own entries.
  addEngineAlgorithms(registry);
  return registry;
}

}  // namespace tauex::server
