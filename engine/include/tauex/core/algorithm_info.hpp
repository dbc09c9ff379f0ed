#pragma once

#include <string>
#include <vector>

#include "tauex/core/params.hpp"

namespace tauex {

/// A run algorithm as users choose it: its name, what kind of run it is, one line of
/// documentation and its declared parameters (defaults and ranges). The API's
/// `GET /algorithms`, the web form and the CLI's validation are all generated from such lists.
struct AlgorithmInfo {
  std::string name;     ///< e.g. "exp_tau_rrt_star"
  std::string kind;     ///< "exploration" or "coverage"
  std::string title;    ///< e.g. "EXP-τ-RRT*"
  std::string summary;  ///< one sentence
  std::vector<ParamSpec> params;
};

/// The algorithm of that name and kind in `all`.
/// \throws tauex::Error unknown_algorithm listing the known names of that kind.
const AlgorithmInfo& findAlgorithm(const std::vector<AlgorithmInfo>& all, const std::string& name,
                                   const std::string& kind);

/// The `info` of each entry of a registry (a list of structs with an AlgorithmInfo `info`), in
/// order.
template <class Entry>
std::vector<AlgorithmInfo> infosOf(const std::vector<Entry>& entries) {
  std::vector<AlgorithmInfo> infos;
  infos.reserve(entries.size());
  for (const Entry& e : entries) infos.push_back(e.info);
  return infos;
}

/// The entry of that name and kind in a registry; `infos` is infosOf(entries).
/// \throws tauex::Error unknown_algorithm as findAlgorithm.
template <class Entry>
const Entry& findEntry(const std::vector<Entry>& entries, const std::vector<AlgorithmInfo>& infos,
                       const std::string& name, const std::string& kind) {
  const AlgorithmInfo& info = findAlgorithm(infos, name, kind);
  return entries[static_cast<std::size_t>(&info - infos.data())];
}

}  // namespace tauex
