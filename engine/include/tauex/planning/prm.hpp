#pragma once

#include <string>
#include <vector>

#include "tauex/planning/planner.hpp"

namespace tauex::planning {

/// PRM (Kavraki et al.): a roadmap of valid samples, each connected to its settings().neighbors
/// nearest milestones by collision-free straight motions. Every connection becomes two directed
/// edges weighted c(a→b) and c(b→a), so asymmetric costs (ISTA) are searched correctly; the
/// query is Dijkstra from the start to the cheapest milestone in the goal region. The start and
/// the goal are milestones. Builds settings().iterations samples, or stops once start and goal
/// are connected when settings().stop_at_first.
class Prm final : public Planner {
 public:
  using Planner::Planner;
  std::string name() const override { return "prm"; }

  /// Milestones of the roadmap after solve [rad].
  const std::vector<VecX>& milestones() const { return milestones_; }

 protected:
  void doSolve(const VecX& start, const VecX& goal, Rng& rng, const CancelToken* cancel,
               PlanResult& result) override;

 private:
  struct Edge {
    int to;
    double cost;
  };
  std::vector<VecX> milestones_;
  std::vector<std::vector<Edge>> out_;
};

}  // namespace tauex::planning
