#include "jobs/run_executor.hpp"

#include <cassert>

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

std::vector<AlgorithmInfo> AlgorithmRegistry::infos() const {
  std::vector<AlgorithmInfo> out;
  out.reserve(entries_.size());
  for (const auto& e : entries_) out.push_back({e.name, e.kind, e.name, e.summary, e.params});
  return out;
}

}  // namespace tauex::server
