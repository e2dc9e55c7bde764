// tests/unit/structure/scale_test.cc: the structural pipeline on systems of 1e5 equations. These
// assert results only (no timing); a quadratic scan or a recursion of depth N would show up as a
// test that never finishes or a stack overflow.
#include <gtest/gtest.h>

#include "solver/structure/blt.h"
#include "solver/structure/dummy_derivatives.h"
#include "solver/structure/matching.h"
#include "solver/structure/pantelides.h"
#include "solver/structure/tearing.h"
#include "tests/unit/structure/structure_models.h"

namespace netdae::structure {
namespace {

constexpr int kN = 100000;

TEST(StructureScale, ChainMatchingAndBlt) {
  // e0: v0 = f(t); e_i: v_i = f(v_{i-1}). The previous variable is listed first so the greedy
  // start makes the wrong choice everywhere and Hopcroft-Karp has to repair it.
  std::vector<std::vector<int>> rows(kN);
  rows[0] = {0};
  for (int i = 1; i < kN; ++i) rows[i] = {i - 1, i};
  const BipartiteGraph g(kN, rows);
  for (const bool greedy : {true, false}) {
    MatchingOptions o;
    o.greedy_start = greedy;
    const Matching m = MaximumMatching(g, o);
    ASSERT_TRUE(m.IsPerfect());
    for (int i = 0; i < kN; ++i) ASSERT_EQ(m.var_of_eq[i], i);
    const BltResult blt = SortBlt(g, m);
    ASSERT_EQ(blt.NumBlocks(), kN);
    for (int b = 0; b < kN; ++b) ASSERT_EQ(blt.BlockEquations(b)[0], b);
  }
}

TEST(StructureScale, RingIsOneDeepComponent) {
  // e_i contains v_i and v_{i+1}: one strongly connected component of size N, which a recursive
  // Tarjan would visit at recursion depth N.
  std::vector<std::vector<int>> rows(kN);
  for (int i = 0; i < kN; ++i) rows[i] = {i, (i + 1) % kN};
  const BipartiteGraph g(kN, rows);
  const Matching m = MaximumMatching(g);
  ASSERT_TRUE(m.IsPerfect());
  const BltResult blt = SortBlt(g, m);
  ASSERT_EQ(blt.NumBlocks(), 1);
  EXPECT_EQ(blt.BlockSize(0), kN);
  // All solvable: a single tear opens the ring.
  const std::vector<uint8_t> solvable(g.NumEdges(), 1);
  const TearingResult t = TearBlock(g, blt.BlockEquations(0), blt.BlockVariables(0), solvable);
  EXPECT_EQ(t.tear_variables.size(), 1u);
  EXPECT_EQ(t.assignments.size(), static_cast<size_t>(kN - 1));
}

TEST(StructureScale, ManyPendulums) {
  // kN / 5 independent pendulums, variables and equations interleaved across them.
  const int count = kN / 5;
  const testing::Model one = testing::pendulum::Make();
  const int nv = one.graph.NumVariables();
  BipartiteGraph g(nv * count);
  std::vector<int> der(nv * count, kUnmatched);
  std::vector<int> row;
  for (int e = 0; e < one.graph.NumEquations(); ++e) {
    for (int c = 0; c < count; ++c) {
      row.clear();
      for (const int v : one.graph.VarsOf(e)) row.push_back(v * count + c);
      g.AddEquation(row);
    }
  }
  for (int v = 0; v < nv; ++v) {
    if (one.var_derivative[v] == kUnmatched) continue;
    for (int c = 0; c < count; ++c) der[v * count + c] = one.var_derivative[v] * count + c;
  }
  const PantelidesResult p = Pantelides(g, der);
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(p.num_differentiations, 4 * count);
  EXPECT_EQ(p.structural_index, 3);
  const DummyDerivativeResult d = SelectDummyDerivatives(p);
  ASSERT_TRUE(d.ok);
  EXPECT_EQ(d.states.size(), static_cast<size_t>(2 * count));
  const BltResult blt = SortBlt(p.graph, d.matching);
  EXPECT_EQ(blt.equations.size(), static_cast<size_t>(p.graph.NumEquations()));
}

}  // namespace
}  // namespace netdae::structure
