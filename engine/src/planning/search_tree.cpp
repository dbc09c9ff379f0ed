#include "tauex/planning/search_tree.hpp"

#include <algorithm>
#include <cassert>

namespace tauex::planning {

int SearchTree::reset(const VecX& q, double root_cost) {
  nodes_.clear();
  nodes_.push_back({q, -1, root_cost, 0.0, {}});
  return 0;
}

int SearchTree::add(const VecX& q, int parent, double edge_cost) {
  assert(parent >= 0 && static_cast<std::size_t>(parent) < nodes_.size());
  const int i = static_cast<int>(nodes_.size());
  const double cost = nodes_[static_cast<std::size_t>(parent)].cost + edge_cost;
  nodes_.push_back({q, parent, cost, edge_cost, {}});
  nodes_[static_cast<std::size_t>(parent)].children.push_back(i);
  return i;
}

void SearchTree::reparent(int node, int new_parent, double edge_cost) {
  TreeNode& n = nodes_[static_cast<std::size_t>(node)];
  assert(n.parent >= 0 && node != new_parent);
  auto& siblings = nodes_[static_cast<std::size_t>(n.parent)].children;
  siblings.erase(std::find(siblings.begin(), siblings.end(), node));
  n.parent = new_parent;
  n.edge_cost = edge_cost;
  nodes_[static_cast<std::size_t>(new_parent)].children.push_back(node);
  // Carry the new cumulative cost down the subtree (iteratively: trees can be deep).
  std::vector<int> stack{node};
  while (!stack.empty()) {
    const int i = stack.back();
    stack.pop_back();
    TreeNode& t = nodes_[static_cast<std::size_t>(i)];
    t.cost = nodes_[static_cast<std::size_t>(t.parent)].cost + t.edge_cost;
    for (int c : t.children) stack.push_back(c);
  }
}

std::vector<int> SearchTree::nodePathTo(int i) const {
  std::vector<int> path;
  for (int n = i; n >= 0; n = nodes_[static_cast<std::size_t>(n)].parent) path.push_back(n);
  std::reverse(path.begin(), path.end());
  return path;
}

std::vector<VecX> SearchTree::pathTo(int i) const {
  std::vector<VecX> path;
  for (int n : nodePathTo(i)) path.push_back(nodes_[static_cast<std::size_t>(n)].q);
  return path;
}

}  // namespace tauex::planning
