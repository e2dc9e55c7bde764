// tests/unit/structure/graph_test.cc: the bipartite incidence graph: edge ids and transpose.
#include "solver/structure/graph.h"

#include <gtest/gtest.h>

namespace netdae::structure {
namespace {

TEST(StructureGraph, EdgeIdsAndTranspose) {
  BipartiteGraph g(3, {{0, 2}, {1}, {2, 1, 0}});
  EXPECT_EQ(g.NumEquations(), 3);
  EXPECT_EQ(g.NumVariables(), 3);
  EXPECT_EQ(g.NumEdges(), 6);
  EXPECT_EQ(g.EdgeBegin(2), 3);
  EXPECT_EQ(g.EdgeVar(4), 1);
  EXPECT_EQ(g.FindEdge(2, 0), 5);
  EXPECT_EQ(g.FindEdge(1, 0), kUnmatched);

  const VarIncidence t = g.Transpose();
  ASSERT_EQ(t.EqsOf(0).size(), 2u);
  EXPECT_EQ(t.EqsOf(0)[0], 0);
  EXPECT_EQ(t.EqsOf(0)[1], 2);
  EXPECT_EQ(t.EdgesOf(0)[1], 5);
  ASSERT_EQ(t.EqsOf(1).size(), 2u);
  EXPECT_EQ(t.EqsOf(1)[0], 1);
  EXPECT_EQ(t.EdgesOf(1)[1], 4);
}

TEST(StructureGraph, GrowsByAppending) {
  BipartiteGraph g(1);
  EXPECT_EQ(g.AddEquation({0}), 0);
  EXPECT_EQ(g.AddVariable(), 1);
  EXPECT_EQ(g.AddEquation({0, 1}), 1);
  EXPECT_EQ(g.VarsOf(1).size(), 2u);
  EXPECT_EQ(g.Transpose().EqsOf(1).size(), 1u);
}

TEST(StructureGraphDeathTest, RejectsRepeatedVariable) {
  BipartiteGraph g(2);
  EXPECT_DEATH(g.AddEquation({1, 0, 1}), "last_eq_of_var_");
}

}  // namespace
}  // namespace netdae::structure
