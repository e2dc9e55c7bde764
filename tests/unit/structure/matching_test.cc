// tests/unit/structure/matching_test.cc: Hopcroft-Karp against known graphs and against a plain
// augmenting-path matching on random graphs, with and without restrictions.
#include "solver/structure/matching.h"

#include <gtest/gtest.h>

#include <functional>
#include <random>

namespace netdae::structure {
namespace {

// Checks the invariants every matching must satisfy and returns its size.
int CheckMatching(const BipartiteGraph& g, const Matching& m, const MatchingOptions& o = {}) {
  EXPECT_EQ(m.var_of_eq.size(), static_cast<size_t>(g.NumEquations()));
  EXPECT_EQ(m.eq_of_var.size(), static_cast<size_t>(g.NumVariables()));
  int size = 0;
  for (int e = 0; e < g.NumEquations(); ++e) {
    const int v = m.var_of_eq[e];
    if (v == kUnmatched) continue;
    ++size;
    EXPECT_EQ(m.eq_of_var[v], e);
    const int k = g.FindEdge(e, v);
    EXPECT_NE(k, kUnmatched) << "matched pair is not an edge";
    if (k == kUnmatched) continue;
    if (!o.allowed_equations.empty()) { EXPECT_TRUE(o.allowed_equations[e]); }
    if (!o.allowed_variables.empty()) { EXPECT_TRUE(o.allowed_variables[v]); }
    if (!o.allowed_edges.empty()) { EXPECT_TRUE(o.allowed_edges[k]); }
  }
  for (int v = 0; v < g.NumVariables(); ++v) {
    if (m.eq_of_var[v] != kUnmatched) { EXPECT_EQ(m.var_of_eq[m.eq_of_var[v]], v); }
  }
  EXPECT_EQ(m.size, size);
  return size;
}

// Kuhn's simple augmenting-path algorithm (recursive, fine for small graphs): the reference size.
int SimpleMatchingSize(const BipartiteGraph& g, const MatchingOptions& o) {
  std::vector<int> eq_of_var(g.NumVariables(), kUnmatched);
  std::vector<char> seen;
  auto allowed = [&](int e, int k) {
    return (o.allowed_equations.empty() || o.allowed_equations[e]) &&
           (o.allowed_variables.empty() || o.allowed_variables[g.EdgeVar(k)]) &&
           (o.allowed_edges.empty() || o.allowed_edges[k]);
  };
  std::function<bool(int)> try_eq = [&](int e) {
    for (int k = g.EdgeBegin(e); k < g.EdgeEnd(e); ++k) {
      const int v = g.EdgeVar(k);
      if (!allowed(e, k) || seen[v]) continue;
      seen[v] = 1;
      if (eq_of_var[v] == kUnmatched || try_eq(eq_of_var[v])) {
        eq_of_var[v] = e;
        return true;
      }
    }
    return false;
  };
  int size = 0;
  for (int e = 0; e < g.NumEquations(); ++e) {
    seen.assign(g.NumVariables(), 0);
    size += try_eq(e);
  }
  return size;
}

TEST(StructureMatching, PerfectOnSmallSquare) {
  // A greedy first pass pairs e0-v0 and then e1 has nothing left: an augmentation must fix it.
  BipartiteGraph g(3, {{0, 1}, {0}, {1, 2}});
  const Matching m = MaximumMatching(g);
  EXPECT_EQ(CheckMatching(g, m), 3);
  EXPECT_TRUE(m.IsPerfect());
  EXPECT_EQ(m.var_of_eq[1], 0);
  EXPECT_EQ(m.var_of_eq[0], 1);
  EXPECT_EQ(m.var_of_eq[2], 2);
}

TEST(StructureMatching, DeficientGraph) {
  // e0 and e1 both only see v0.
  BipartiteGraph g(2, {{0}, {0}, {0, 1}});
  const Matching m = MaximumMatching(g);
  EXPECT_EQ(CheckMatching(g, m), 2);
  EXPECT_FALSE(m.IsPerfect());
  EXPECT_FALSE(m.CoversEquations());
}

TEST(StructureMatching, EmptyAndEdgeless) {
  EXPECT_EQ(MaximumMatching(BipartiteGraph()).size, 0);
  BipartiteGraph g(2, {{}, {}});
  EXPECT_EQ(CheckMatching(g, MaximumMatching(g)), 0);
}

TEST(StructureMatching, VariableMaskRestricts) {
  BipartiteGraph g(3, {{0, 1}, {1, 2}});
  const std::vector<uint8_t> allowed = {1, 0, 1};
  MatchingOptions o;
  o.allowed_variables = allowed;
  const Matching m = MaximumMatching(g, o);
  EXPECT_EQ(CheckMatching(g, m, o), 2);
  EXPECT_EQ(m.var_of_eq[0], 0);
  EXPECT_EQ(m.var_of_eq[1], 2);
  EXPECT_EQ(m.eq_of_var[1], kUnmatched);
}

TEST(StructureMatching, EdgeAndEquationMasksRestrict) {
  BipartiteGraph g(2, {{0, 1}, {0, 1}});
  const std::vector<uint8_t> edges = {0, 1, 1, 0};  // e0 may take v1 only, e1 v0 only
  MatchingOptions o;
  o.allowed_edges = edges;
  Matching m = MaximumMatching(g, o);
  EXPECT_EQ(CheckMatching(g, m, o), 2);
  EXPECT_EQ(m.var_of_eq[0], 1);
  const std::vector<uint8_t> eqs = {0, 1};
  o.allowed_equations = eqs;
  m = MaximumMatching(g, o);
  EXPECT_EQ(CheckMatching(g, m, o), 1);
  EXPECT_EQ(m.var_of_eq[0], kUnmatched);
}

TEST(StructureMatching, WarmStartIsExtended) {
  BipartiteGraph g(3, {{0, 1}, {0}, {1, 2}});
  Matching init(3, 3);
  init.var_of_eq[0] = 0;
  init.eq_of_var[0] = 0;
  init.size = 1;
  MatchingOptions o;
  o.initial = &init;
  o.greedy_start = false;
  const Matching m = MaximumMatching(g, o);
  EXPECT_EQ(CheckMatching(g, m), 3);
}

TEST(StructureMatching, RandomGraphsMatchSimpleAugmentingPaths) {
  std::mt19937 rng(12345);
  for (int trial = 0; trial < 300; ++trial) {
    const int n_eq = 1 + static_cast<int>(rng() % 40);
    const int n_var = 1 + static_cast<int>(rng() % 40);
    const int max_degree = 1 + static_cast<int>(rng() % 5);
    std::vector<std::vector<int>> rows(n_eq);
    for (auto& row : rows) {
      std::vector<char> used(n_var, 0);
      const int degree = static_cast<int>(rng() % (max_degree + 1));
      for (int d = 0; d < degree; ++d) {
        const int v = static_cast<int>(rng() % n_var);
        if (!used[v]) {
          used[v] = 1;
          row.push_back(v);
        }
      }
    }
    const BipartiteGraph g(n_var, rows);
    std::vector<uint8_t> var_mask(n_var), edge_mask(g.NumEdges());
    for (auto& b : var_mask) b = rng() % 4 != 0;
    for (auto& b : edge_mask) b = rng() % 5 != 0;
    MatchingOptions plain;
    plain.greedy_start = trial % 2 == 0;
    EXPECT_EQ(CheckMatching(g, MaximumMatching(g, plain)), SimpleMatchingSize(g, plain))
        << "trial " << trial;
    MatchingOptions masked;
    masked.allowed_variables = var_mask;
    masked.allowed_edges = edge_mask;
    masked.greedy_start = trial % 3 != 0;
    EXPECT_EQ(CheckMatching(g, MaximumMatching(g, masked), masked), SimpleMatchingSize(g, masked))
        << "trial " << trial;
  }
}

}  // namespace
}  // namespace netdae::structure
