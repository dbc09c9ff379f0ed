#include "tauex/planning/search_tree.hpp"

#include <gtest/gtest.h>

namespace tauex::planning {
namespace {

VecX q1(double x) {
  return VecX::Constant(1, x);
}

TEST(SearchTreeTest, ReparentCarriesCostToDescendants) {
  SearchTree t;
  t.reset(q1(0), 0.5);
  const int a = t.add(q1(1), 0, 1.0);   // 1.5
  const int b = t.add(q1(2), a, 1.0);   // 2.5
  const int c = t.add(q1(3), b, 2.0);   // 4.5
  const int d = t.add(q1(-1), 0, 0.2);  // 0.7
  EXPECT_DOUBLE_EQ(t.node(c).cost, 4.5);
  t.reparent(b, d, 0.1);
  EXPECT_DOUBLE_EQ(t.node(b).cost, 0.8);
  EXPECT_DOUBLE_EQ(t.node(c).cost, 2.8);
  EXPECT_EQ(t.node(b).parent, d);
  EXPECT_TRUE(t.node(a).children.empty());
  ASSERT_EQ(t.node(d).children.size(), 1u);
  EXPECT_EQ(t.node(d).children[0], b);
  EXPECT_EQ(t.nodePathTo(c), (std::vector<int>{0, d, b, c}));
  const auto path = t.pathTo(c);
  ASSERT_EQ(path.size(), 4u);
  EXPECT_EQ(path[1][0], -1.0);
}

}  // namespace
}  // namespace tauex::planning
