// tests/unit/structure/blt_test.cc: BLT ordering by iterative Tarjan on a hand-built system.
#include "solver/structure/blt.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

namespace netdae::structure {
namespace {

// Every block must come after the blocks whose variables it reads.
void ExpectTopological(const BipartiteGraph& g, const Matching& m, const BltResult& blt) {
  ASSERT_EQ(blt.equations.size(), static_cast<size_t>(g.NumEquations()));
  for (int b = 0; b < blt.NumBlocks(); ++b) {
    for (size_t i = 0; i < blt.BlockEquations(b).size(); ++i) {
      const int e = blt.BlockEquations(b)[i];
      EXPECT_EQ(blt.block_of_equation[e], b);
      EXPECT_EQ(blt.BlockVariables(b)[i], m.var_of_eq[e]);
      for (const int v : g.VarsOf(e)) {
        const int f = m.eq_of_var[v];
        if (f == kUnmatched) continue;
        EXPECT_LE(blt.block_of_equation[f], b) << "equation " << e << " reads a later block";
      }
    }
  }
}

std::set<int> Set(std::span<const int> s) { return {s.begin(), s.end()}; }

TEST(StructureBlt, HandGraphBlocksInEvaluationOrder) {
  // v6 is a known input (unmatched). Loops: {eq4, eq5} for {v1, v2}, {eq0, eq3} for {v4, v5}.
  BipartiteGraph g(7, {{5, 4}, {0}, {3, 2, 6}, {4, 5, 3}, {2, 1}, {1, 0, 2}});
  Matching m(6, 7);
  const int pairs[][2] = {{0, 5}, {1, 0}, {2, 3}, {3, 4}, {4, 2}, {5, 1}};
  for (const auto& p : pairs) {
    m.var_of_eq[p[0]] = p[1];
    m.eq_of_var[p[1]] = p[0];
  }
  m.size = 6;
  const BltResult blt = SortBlt(g, m);
  ExpectTopological(g, m, blt);
  ASSERT_EQ(blt.NumBlocks(), 4);
  EXPECT_EQ(Set(blt.BlockEquations(0)), (std::set<int>{1}));
  EXPECT_EQ(Set(blt.BlockEquations(1)), (std::set<int>{4, 5}));
  EXPECT_EQ(Set(blt.BlockVariables(1)), (std::set<int>{1, 2}));
  EXPECT_EQ(Set(blt.BlockEquations(2)), (std::set<int>{2}));
  EXPECT_EQ(Set(blt.BlockEquations(3)), (std::set<int>{0, 3}));
  EXPECT_EQ(Set(blt.BlockVariables(3)), (std::set<int>{4, 5}));
  EXPECT_EQ(blt.BlockSize(3), 2);
}

TEST(StructureBlt, IndependentAndNestedComponents) {
  // Two independent loops and an equation that reads both; the matching comes from Hopcroft-Karp.
  BipartiteGraph g(5, {{0, 1}, {1, 0}, {2, 3}, {3, 2}, {4, 0, 3}});
  const Matching m = MaximumMatching(g);
  ASSERT_TRUE(m.IsPerfect());
  const BltResult blt = SortBlt(g, m);
  ExpectTopological(g, m, blt);
  ASSERT_EQ(blt.NumBlocks(), 3);
  EXPECT_EQ(Set(blt.BlockEquations(2)), (std::set<int>{4}));
  std::set<std::set<int>> loops = {Set(blt.BlockEquations(0)), Set(blt.BlockEquations(1))};
  EXPECT_EQ(loops, (std::set<std::set<int>>{{0, 1}, {2, 3}}));
}

TEST(StructureBlt, RandomSystemsBlocksAreStronglyConnectedComponents) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 1 + static_cast<int>(rng() % 20);
    std::vector<int> perm(n);
    for (int i = 0; i < n; ++i) perm[i] = i;
    std::shuffle(perm.begin(), perm.end(), rng);
    std::vector<std::vector<int>> rows(n);
    for (int i = 0; i < n; ++i) {
      std::set<int> row = {perm[i]};
      const int extra = static_cast<int>(rng() % 3);
      for (int k = 0; k < extra; ++k) row.insert(static_cast<int>(rng() % n));
      rows[i].assign(row.begin(), row.end());
    }
    const BipartiteGraph g(n, rows);
    const Matching m = MaximumMatching(g);
    ASSERT_TRUE(m.IsPerfect());
    const BltResult blt = SortBlt(g, m);
    ExpectTopological(g, m, blt);
    // Reachability by Floyd-Warshall: same block iff mutually reachable.
    std::vector<std::vector<char>> reach(n, std::vector<char>(n, 0));
    for (int e = 0; e < n; ++e) {
      reach[e][e] = 1;
      for (const int v : g.VarsOf(e)) reach[e][m.eq_of_var[v]] = 1;
    }
    for (int k = 0; k < n; ++k) {
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) reach[i][j] = reach[i][j] || (reach[i][k] && reach[k][j]);
      }
    }
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        EXPECT_EQ(blt.block_of_equation[i] == blt.block_of_equation[j], reach[i][j] && reach[j][i]);
      }
    }
  }
}

}  // namespace
}  // namespace netdae::structure
