// tests/unit/structure/tearing_test.cc: tearing of algebraic loops, checked by simulating the
// evaluation order the result prescribes.
#include "solver/structure/tearing.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

#include "solver/structure/blt.h"

namespace netdae::structure {
namespace {

// Runs the schedule: tear variables and non-block variables known, each assignment solvable and
// reading only known values, every block equation used once, residuals fully known at the end.
void ExpectValidTearing(const BipartiteGraph& g, std::span<const int> eqs,
                        std::span<const int> vars,
                        const std::vector<uint8_t>& solvable, const TearingResult& t) {
  const std::set<int> block_vars(vars.begin(), vars.end());
  const std::set<int> block_eqs(eqs.begin(), eqs.end());
  EXPECT_EQ(t.tear_variables.size(), t.residual_equations.size());
  EXPECT_EQ(t.assignments.size() + t.tear_variables.size(), vars.size());
  std::set<int> known(t.tear_variables.begin(), t.tear_variables.end());
  std::set<int> used_eqs;
  for (const auto& [e, v] : t.assignments) {
    EXPECT_TRUE(block_eqs.count(e));
    EXPECT_TRUE(block_vars.count(v));
    EXPECT_TRUE(used_eqs.insert(e).second) << "equation " << e << " used twice";
    const int k = g.FindEdge(e, v);
    ASSERT_NE(k, kUnmatched);
    EXPECT_TRUE(solvable[k]) << "equation " << e << " is not solvable for " << v;
    for (const int u : g.VarsOf(e)) {
      if (u != v && block_vars.count(u)) {
        EXPECT_TRUE(known.count(u)) << "eq " << e << " reads " << u;
      }
    }
    EXPECT_TRUE(known.insert(v).second) << "variable " << v << " assigned twice";
  }
  EXPECT_EQ(known.size(), vars.size());
  for (const int e : t.residual_equations) {
    EXPECT_TRUE(block_eqs.count(e));
    EXPECT_TRUE(used_eqs.insert(e).second) << "residual " << e << " also assigned";
  }
  EXPECT_EQ(used_eqs.size(), eqs.size());
}

TEST(StructureTearing, TwoByTwoLinearLoop) {
  // x + y = 1, x - y = 0: solvable for both everywhere; one tear and one residual.
  BipartiteGraph g(2, {{0, 1}, {0, 1}});
  const std::vector<uint8_t> solvable(g.NumEdges(), 1);
  const std::vector<int> eqs = {0, 1}, vars = {0, 1};
  const TearingResult t = TearBlock(g, eqs, vars, solvable);
  ExpectValidTearing(g, eqs, vars, solvable, t);
  EXPECT_EQ(t.tear_variables.size(), 1u);
  EXPECT_EQ(t.assignments.size(), 1u);
}

TEST(StructureTearing, ThreeEquationCycle) {
  // e0(x0, x1) solvable for x1, e1(x1, x2) for x2, e2(x2, x0) for x0: one tear closes the loop.
  BipartiteGraph g(3, {{0, 1}, {1, 2}, {2, 0}});
  const std::vector<uint8_t> solvable = {0, 1, 0, 1, 0, 1};
  const std::vector<int> eqs = {0, 1, 2}, vars = {0, 1, 2};
  const TearingResult t = TearBlock(g, eqs, vars, solvable);
  ExpectValidTearing(g, eqs, vars, solvable, t);
  EXPECT_EQ(t.tear_variables.size(), 1u);
  EXPECT_EQ(t.assignments.size(), 2u);
}

TEST(StructureTearing, UnsolvableScalarIsOneTearOneResidual) {
  // sin(x) + x = 0 appears once but cannot be solved explicitly.
  BipartiteGraph g(1, {{0}});
  const std::vector<uint8_t> solvable = {0};
  const std::vector<int> eqs = {0}, vars = {0};
  const TearingResult t = TearBlock(g, eqs, vars, solvable);
  EXPECT_EQ(t.tear_variables, (std::vector<int>{0}));
  EXPECT_EQ(t.residual_equations, (std::vector<int>{0}));
  EXPECT_TRUE(t.assignments.empty());
  const std::vector<uint8_t> yes = {1};
  const TearingResult s = TearBlock(g, eqs, vars, yes);
  EXPECT_TRUE(s.tear_variables.empty());
  ASSERT_EQ(s.assignments.size(), 1u);
  EXPECT_EQ(s.assignments[0], (std::pair<int, int>{0, 0}));
}

TEST(StructureTearing, NothingSolvableTearsEverything) {
  BipartiteGraph g(2, {{0, 1}, {0, 1}});
  const std::vector<uint8_t> solvable(g.NumEdges(), 0);
  const std::vector<int> eqs = {0, 1}, vars = {0, 1};
  const TearingResult t = TearBlock(g, eqs, vars, solvable);
  ExpectValidTearing(g, eqs, vars, solvable, t);
  EXPECT_EQ(t.tear_variables.size(), 2u);
}

TEST(StructureTearing, BlockInsideLargerSystemIgnoresKnownVariables) {
  // v0 is computed earlier; the loop is {e1, e2} x {v1, v2}; e2 also reads v0.
  BipartiteGraph g(3, {{0}, {1, 2, 0}, {0, 2, 1}});
  const Matching m = MaximumMatching(g);
  ASSERT_TRUE(m.IsPerfect());
  const BltResult blt = SortBlt(g, m);
  ASSERT_EQ(blt.NumBlocks(), 2);
  std::vector<uint8_t> solvable(g.NumEdges(), 1);
  const TearingResult t = TearBlock(g, blt.BlockEquations(1), blt.BlockVariables(1), solvable);
  ExpectValidTearing(g, blt.BlockEquations(1), blt.BlockVariables(1), solvable, t);
  EXPECT_EQ(t.tear_variables.size(), 1u);
}

TEST(StructureTearing, LoneVariableIsSolvedLast) {
  // v2 appears only in e0, which also reads v0 and v1: e0 is solved for v2 after the 2-loop
  // {e1, e2} x {v0, v1}, which needs one tear of its own.
  BipartiteGraph g(3, {{0, 1, 2}, {1, 0}, {0, 1}});
  // e0 solvable for v2 only, e1 for v1 only, e2 for v0 only.
  const std::vector<uint8_t> solvable = {0, 0, 1, 1, 0, 1, 0};
  const std::vector<int> eqs = {0, 1, 2}, vars = {0, 1, 2};
  const TearingResult t = TearBlock(g, eqs, vars, solvable);
  ExpectValidTearing(g, eqs, vars, solvable, t);
  EXPECT_EQ(t.tear_variables.size(), 1u);
  ASSERT_EQ(t.assignments.size(), 2u);
  EXPECT_EQ(t.assignments.back(), (std::pair<int, int>{0, 2}));
}

TEST(StructureTearing, RandomBlocksAreValid) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 1 + static_cast<int>(rng() % 30);
    // A perfect matching i -> perm[i] plus random extra incidences, so the block is square.
    std::vector<int> perm(n);
    for (int i = 0; i < n; ++i) perm[i] = i;
    std::shuffle(perm.begin(), perm.end(), rng);
    std::vector<std::vector<int>> rows(n);
    for (int i = 0; i < n; ++i) {
      std::set<int> row = {perm[i]};
      const int extra = static_cast<int>(rng() % 4);
      for (int k = 0; k < extra; ++k) row.insert(static_cast<int>(rng() % n));
      rows[i].assign(row.begin(), row.end());
      std::shuffle(rows[i].begin(), rows[i].end(), rng);
    }
    const BipartiteGraph g(n, rows);
    std::vector<uint8_t> solvable(g.NumEdges());
    for (auto& s : solvable) s = rng() % 3 != 0;
    std::vector<int> eqs(n), vars(n);
    for (int i = 0; i < n; ++i) eqs[i] = vars[i] = i;
    std::shuffle(vars.begin(), vars.end(), rng);
    const TearingResult t = TearBlock(g, eqs, vars, solvable);
    ExpectValidTearing(g, eqs, vars, solvable, t);
  }
}

}  // namespace
}  // namespace netdae::structure
