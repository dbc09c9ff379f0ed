#pragma once

#include <cstddef>
#include <vector>

#include "tauex/core/types.hpp"

namespace tauex::planning {

/// One node of a planner's search tree.
struct TreeNode {
  VecX q;                     ///< planning configuration [rad]
  int parent = -1;            ///< index of the parent node, -1 for the root
  double cost = 0.0;          ///< cumulative cost from the root (root: EdgeCost::initialCost())
  double edge_cost = 0.0;     ///< cost of the edge parent → this node (0 for the root)
  std::vector<int> children;  ///< indices of the child nodes
};

/// A tree of configurations rooted at node 0, as RRT and RRT* grow it: every node but the root
/// has one parent, and its cumulative cost is its parent's plus the cost of the joining edge.
class SearchTree {
 public:
  /// Clears the tree and adds the root q with cumulative cost `root_cost`; returns 0.
  int reset(const VecX& q, double root_cost);
  /// Adds a node under `parent` with the edge cost parent → node; returns its index.
  int add(const VecX& q, int parent, double edge_cost);
  /// Moves `node` under `new_parent` with a new edge cost, and updates the cumulative cost of
  /// node and of all its descendants.
  void reparent(int node, int new_parent, double edge_cost);

  std::size_t size() const { return nodes_.size(); }
  bool empty() const { return nodes_.empty(); }
  const TreeNode& node(int i) const { return nodes_[static_cast<std::size_t>(i)]; }
  const std::vector<TreeNode>& nodes() const { return nodes_; }

  /// Configurations from the root to node i, both included.
  std::vector<VecX> pathTo(int i) const;
  /// Node indices from the root to node i, both included.
  std::vector<int> nodePathTo(int i) const;

 private:
  std::vector<TreeNode> nodes_;
};

}  // namespace tauex::planning
