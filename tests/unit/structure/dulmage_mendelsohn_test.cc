// tests/unit/structure/dulmage_mendelsohn_test.cc: over-, under- and well-determined parts.
#include "solver/structure/dulmage_mendelsohn.h"

#include <gtest/gtest.h>

#include <random>

namespace netdae::structure {
namespace {

using Ints = std::vector<int>;

TEST(StructureDulmageMendelsohn, OverDeterminedPart) {
  // x is fixed by two equations; {y, z} is a fine 2x2 part.
  BipartiteGraph g(3, {{0}, {0}, {1, 2}, {2}});
  const DmDecomposition dm = DulmageMendelsohn(g);
  EXPECT_FALSE(dm.IsWellDetermined());
  EXPECT_EQ(dm.over_equations, (Ints{0, 1}));
  EXPECT_EQ(dm.over_variables, (Ints{0}));
  EXPECT_EQ(dm.well_equations, (Ints{2, 3}));
  EXPECT_EQ(dm.well_variables, (Ints{1, 2}));
  EXPECT_TRUE(dm.under_equations.empty());
  EXPECT_TRUE(dm.under_variables.empty());
  EXPECT_EQ(dm.unmatched_equations.size(), 1u);
}

TEST(StructureDulmageMendelsohn, UnderDeterminedPart) {
  // One equation for x and y; z is fine.
  BipartiteGraph g(3, {{0, 1}, {2}});
  const DmDecomposition dm = DulmageMendelsohn(g);
  EXPECT_FALSE(dm.IsWellDetermined());
  EXPECT_EQ(dm.under_equations, (Ints{0}));
  EXPECT_EQ(dm.under_variables, (Ints{0, 1}));
  EXPECT_EQ(dm.well_equations, (Ints{1}));
  EXPECT_EQ(dm.well_variables, (Ints{2}));
  EXPECT_TRUE(dm.over_equations.empty());
  EXPECT_EQ(dm.unmatched_variables.size(), 1u);
}

TEST(StructureDulmageMendelsohn, SquareButSingularHasBothParts) {
  // e0, e1 only see v0 while v1, v2 share e2: square, yet both over- and under-determined.
  BipartiteGraph g(3, {{0}, {0}, {1, 2}});
  const DmDecomposition dm = DulmageMendelsohn(g);
  EXPECT_EQ(dm.over_equations, (Ints{0, 1}));
  EXPECT_EQ(dm.over_variables, (Ints{0}));
  EXPECT_EQ(dm.under_equations, (Ints{2}));
  EXPECT_EQ(dm.under_variables, (Ints{1, 2}));
  EXPECT_TRUE(dm.well_equations.empty());
}

TEST(StructureDulmageMendelsohn, KnownVariablesAreLeftOut) {
  // With v2 known the system {e0, e1} x {v0, v1} is square and well-determined.
  BipartiteGraph g(3, {{0, 2}, {0, 1, 2}});
  const std::vector<uint8_t> unknown = {1, 1, 0};
  const DmDecomposition dm = DulmageMendelsohn(g, unknown);
  EXPECT_TRUE(dm.IsWellDetermined());
  EXPECT_EQ(dm.well_variables, (Ints{0, 1}));
  EXPECT_TRUE(dm.matching.CoversEquations());
}

TEST(StructureDulmageMendelsohn, RandomSystemsSatisfyTheDecompositionLaws) {
  std::mt19937 rng(99);
  for (int trial = 0; trial < 300; ++trial) {
    const int n_eq = static_cast<int>(rng() % 25);
    const int n_var = 1 + static_cast<int>(rng() % 25);
    std::vector<std::vector<int>> rows(n_eq);
    for (auto& row : rows) {
      std::vector<char> used(n_var, 0);
      const int degree = static_cast<int>(rng() % 4);
      for (int k = 0; k < degree; ++k) {
        const int v = static_cast<int>(rng() % n_var);
        if (!used[v]) {
          used[v] = 1;
          row.push_back(v);
        }
      }
    }
    const BipartiteGraph g(n_var, rows);
    const DmDecomposition dm = DulmageMendelsohn(g);
    const int size = dm.matching.size;
    EXPECT_EQ(dm.over_equations.size() + dm.under_equations.size() + dm.well_equations.size(),
              static_cast<size_t>(n_eq));
    EXPECT_EQ(dm.over_variables.size() + dm.under_variables.size() + dm.well_variables.size(),
              static_cast<size_t>(n_var));
    // The surplus of each part is exactly its unmatched vertices; the well part is square.
    EXPECT_EQ(dm.over_equations.size() - dm.over_variables.size(), static_cast<size_t>(n_eq - size));
    EXPECT_EQ(dm.under_variables.size() - dm.under_equations.size(),
              static_cast<size_t>(n_var - size));
    EXPECT_EQ(dm.well_equations.size(), dm.well_variables.size());
    // Over-determined equations only contain over-determined variables, and under-determined
    // variables only appear in under-determined equations.
    std::vector<int> part_of_var(n_var, 0), part_of_eq(n_eq, 0);
    for (const int v : dm.over_variables) part_of_var[v] = 1;
    for (const int v : dm.under_variables) part_of_var[v] = 2;
    for (const int e : dm.over_equations) part_of_eq[e] = 1;
    for (const int e : dm.under_equations) part_of_eq[e] = 2;
    for (int e = 0; e < n_eq; ++e) {
      for (const int v : g.VarsOf(e)) {
        if (part_of_eq[e] == 1) { EXPECT_EQ(part_of_var[v], 1); }
        if (part_of_var[v] == 2) { EXPECT_EQ(part_of_eq[e], 2); }
      }
    }
  }
}

}  // namespace
}  // namespace netdae::structure
