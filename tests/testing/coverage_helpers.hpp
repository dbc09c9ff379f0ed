#pragma once

#include <algorithm>
#include <vector>

#include "tauex/coverage/goal_region.hpp"

namespace tauex::testing {

/// Goal cells covered by the configurations of `path`: the union of F(q) over them, ascending.
inline std::vector<coverage::ElementId> pathCoverage(const coverage::CoverageFunction& f,
                                                     const std::vector<VecX>& path) {
  std::vector<coverage::ElementId> all;
  for (const VecX& q : path) {
    const auto c = f.covered(q);
    all.insert(all.end(), c.begin(), c.end());
  }
  std::sort(all.begin(), all.end());
  all.erase(std::unique(all.begin(), all.end()), all.end());
  return all;
}

}  // namespace tauex::testing
