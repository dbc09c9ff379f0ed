#include "tauex/core/algorithm_info.hpp"

#include "tauex/core/error.hpp"

namespace tauex {

const AlgorithmInfo& findAlgorithm(const std::vector<AlgorithmInfo>& all, const std::string& name,
                                   const std::string& kind) {
  std::string known;
  for (const auto& a : all) {
    if (a.kind != kind) continue;
    if (a.name == name) return a;
    known += (known.empty() ? "" : ", ") + a.name;
  }
  throw Error(ErrorCode::kUnknownAlgorithm, "algorithm",
              "no " + kind + " algorithm '" + name +
                  "' (known: " + (known.empty() ? std::string("none") : known) + ")");
}

}  // namespace tauex
