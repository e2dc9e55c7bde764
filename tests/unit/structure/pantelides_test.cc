// tests/unit/structure/pantelides_test.cc: structural index reduction on textbook DAEs and on
// structurally singular systems.
#include "solver/structure/pantelides.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "solver/structure/dummy_derivatives.h"
#include "tests/unit/structure/structure_models.h"

namespace netdae::structure {
namespace {

using testing::Model;

// The invariants of any successful result: links are mutual inverses, derivative equations have
// the structural incidence {v, der(v)}, and the matching pairs exactly the highest-order
// equations with highest-derivative variables.
void ExpectConsistent(const PantelidesResult& r) {
  const int n_eq = r.graph.NumEquations();
  const int n_var = r.graph.NumVariables();
  ASSERT_EQ(r.equation_derivative.size(), static_cast<size_t>(n_eq));
  ASSERT_EQ(r.derived_from.size(), static_cast<size_t>(n_eq));
  ASSERT_EQ(r.var_derivative.size(), static_cast<size_t>(n_var));
  ASSERT_EQ(r.derivative_of.size(), static_cast<size_t>(n_var));
  EXPECT_EQ(n_eq, r.num_original_equations + r.num_differentiations);
  for (int v = 0; v < n_var; ++v) {
    if (r.var_derivative[v] != kUnmatched) { EXPECT_EQ(r.derivative_of[r.var_derivative[v]], v); }
    if (v >= r.num_original_variables) { EXPECT_NE(r.derivative_of[v], kUnmatched); }
  }
  for (int e = 0; e < n_eq; ++e) {
    const int f = r.derived_from[e];
    if (e >= r.num_original_equations) {
      ASSERT_NE(f, kUnmatched);
      EXPECT_EQ(r.equation_derivative[f], e);
      EXPECT_EQ(r.equation_order[e], r.equation_order[f] + 1);
      std::vector<int> expect;
      for (const int v : r.graph.VarsOf(f)) {
        expect.push_back(v);
        if (r.var_derivative[v] != kUnmatched) expect.push_back(r.var_derivative[v]);
      }
      std::vector<int> got(r.graph.VarsOf(e).begin(), r.graph.VarsOf(e).end());
      std::sort(expect.begin(), expect.end());
      expect.erase(std::unique(expect.begin(), expect.end()), expect.end());
      std::sort(got.begin(), got.end());
      EXPECT_EQ(got, expect) << "incidence of d/dt equation " << f;
    } else {
      EXPECT_EQ(f, kUnmatched);
    }
    const int v = r.matching.var_of_eq[e];
    if (r.equation_derivative[e] == kUnmatched) {
      ASSERT_NE(v, kUnmatched) << "highest-order equation " << e << " unmatched";
      EXPECT_EQ(r.var_derivative[v], kUnmatched);
      EXPECT_EQ(r.matching.eq_of_var[v], e);
      EXPECT_NE(r.graph.FindEdge(e, v), kUnmatched);
    } else {
      EXPECT_EQ(v, kUnmatched);
    }
  }
}

// The highest derivative of equation e and how many times it was differentiated.
int TopOrder(const PantelidesResult& r, int e) {
  while (r.equation_derivative[e] != kUnmatched) e = r.equation_derivative[e];
  return r.equation_order[e];
}

TEST(StructurePantelides, CartesianPendulumIsIndexThree) {
  namespace p = testing::pendulum;
  const Model m = p::Make();
  const PantelidesResult r = Pantelides(m.graph, m.var_derivative);
  ASSERT_TRUE(r.ok());
  ExpectConsistent(r);
  EXPECT_EQ(TopOrder(r, p::kConstraint), 2);  // the constraint, differentiated twice
  EXPECT_EQ(TopOrder(r, 0), 1);               // der(x) = vx and der(y) = vy once
  EXPECT_EQ(TopOrder(r, 1), 1);
  EXPECT_EQ(TopOrder(r, 2), 0);
  EXPECT_EQ(TopOrder(r, 3), 0);
  EXPECT_EQ(r.num_differentiations, 4);
  EXPECT_EQ(r.graph.NumEquations(), 9);
  EXPECT_EQ(r.graph.NumVariables(), 11);  // der(der(x)) and der(der(y)) created
  EXPECT_NE(r.var_derivative[p::kDx], kUnmatched);
  EXPECT_NE(r.var_derivative[p::kDy], kUnmatched);
  EXPECT_EQ(r.variable_order[r.var_derivative[p::kDx]], 2);
  EXPECT_EQ(r.max_equation_order, 2);
  EXPECT_EQ(r.structural_index, 3);
  EXPECT_EQ(r.matching.size, 5);
  EXPECT_EQ(r.matching.eq_of_var[p::kLambda] != kUnmatched, true);
}

TEST(StructurePantelides, PrescribedSpeedDifferentiatesOnce) {
  namespace in = testing::inertia;
  const Model m = in::Make(/*prescribe_angle=*/false);
  const PantelidesResult r = Pantelides(m.graph, m.var_derivative);
  ASSERT_TRUE(r.ok());
  ExpectConsistent(r);
  EXPECT_EQ(TopOrder(r, in::kConstraint), 1);
  EXPECT_EQ(r.num_differentiations, 1);
  EXPECT_EQ(r.graph.NumVariables(), 5);
  EXPECT_EQ(r.structural_index, 2);
  const int dc = r.equation_derivative[in::kConstraint];
  EXPECT_EQ(r.derived_from[dc], in::kConstraint);
  EXPECT_EQ(r.matching.var_of_eq[dc], in::kDw);  // d/dt(w = w_ref) fixes der(w) ...
  EXPECT_EQ(r.matching.var_of_eq[1], in::kTau);  // ... so J der(w) = tau gives tau
}

TEST(StructurePantelides, PrescribedAngleDifferentiatesTwice) {
  namespace in = testing::inertia;
  const Model m = in::Make(/*prescribe_angle=*/true);
  const PantelidesResult r = Pantelides(m.graph, m.var_derivative);
  ASSERT_TRUE(r.ok());
  ExpectConsistent(r);
  EXPECT_EQ(TopOrder(r, in::kConstraint), 2);
  EXPECT_EQ(TopOrder(r, 0), 1);
  EXPECT_EQ(r.num_differentiations, 3);
  EXPECT_EQ(r.graph.NumVariables(), 6);  // der(der(phi))
  EXPECT_EQ(r.structural_index, 3);
}

TEST(StructurePantelides, IndexOneAndOdeAreLeftAlone) {
  // RC circuit: C der(v) = i, v = R i.
  BipartiteGraph rc(3, {{1, 2}, {2, 0}});
  const std::vector<int> rc_der = {1, kUnmatched, kUnmatched};
  PantelidesResult r = Pantelides(rc, rc_der);
  ASSERT_TRUE(r.ok());
  ExpectConsistent(r);
  EXPECT_EQ(r.num_differentiations, 0);
  EXPECT_EQ(r.structural_index, 1);
  // der(x) = -x.
  BipartiteGraph ode(2, {{1, 0}});
  const std::vector<int> ode_der = {1, kUnmatched};
  r = Pantelides(ode, ode_der);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.structural_index, 0);
}

TEST(StructurePantelides, NonDifferentiableVariableGetsNoDerivative) {
  namespace in = testing::inertia;
  // w = k * w_ref(t) with k fixed by its own equation and declared non-differentiable.
  BipartiteGraph g(6, {{in::kDphi, in::kW}, {in::kDw, in::kTau}, {in::kW, 5}, {5}});
  const std::vector<int> der = {in::kDphi, in::kDw, kUnmatched, kUnmatched, kUnmatched, kUnmatched};
  const std::vector<uint8_t> differentiable = {1, 1, 1, 1, 1, 0};
  PantelidesOptions o;
  o.differentiable = differentiable;
  const PantelidesResult r = Pantelides(g, der, o);
  ASSERT_TRUE(r.ok());
  ExpectConsistent(r);
  const int dc = r.equation_derivative[2];
  ASSERT_NE(dc, kUnmatched);
  EXPECT_EQ(r.var_derivative[5], kUnmatched);
  std::vector<int> vars(r.graph.VarsOf(dc).begin(), r.graph.VarsOf(dc).end());
  std::sort(vars.begin(), vars.end());
  EXPECT_EQ(vars, (std::vector<int>{in::kW, in::kDw, 5}));
}

TEST(StructurePantelides, ReportsConflictingEquations) {
  // y = 1 and y = 2: no number of differentiations helps (Pantelides alone would loop forever).
  BipartiteGraph g(1, {{0}, {0}});
  const std::vector<int> der = {kUnmatched};
  const PantelidesResult r = Pantelides(g, der);
  EXPECT_EQ(r.status, PantelidesStatus::kStructurallySingular);
  EXPECT_EQ(r.singular_equations, (std::vector<int>{0, 1}));
  EXPECT_TRUE(r.singular_variables.empty());
}

TEST(StructurePantelides, ReportsConflictAcrossDerivatives) {
  // x = sin(t) and der(x) = cos(t): x's chain is fixed twice over.
  BipartiteGraph g(2, {{0}, {1}});
  const std::vector<int> der = {1, kUnmatched};
  const PantelidesResult r = Pantelides(g, der);
  EXPECT_EQ(r.status, PantelidesStatus::kStructurallySingular);
  EXPECT_EQ(r.singular_equations, (std::vector<int>{0, 1}));
}

TEST(StructurePantelides, ReportsUndeterminedVariables) {
  // der(x) = y with nothing for y.
  BipartiteGraph g(3, {{1, 2}});
  const std::vector<int> der = {1, kUnmatched, kUnmatched};
  const PantelidesResult r = Pantelides(g, der);
  EXPECT_EQ(r.status, PantelidesStatus::kStructurallySingular);
  EXPECT_EQ(r.singular_variables, (std::vector<int>{0, 2}));  // base variables x and y
}

TEST(StructurePantelides, ReportsEmptyEquation) {
  BipartiteGraph g(1, {{0}, {}});
  const std::vector<int> der = {kUnmatched};
  const PantelidesResult r = Pantelides(g, der);
  EXPECT_EQ(r.status, PantelidesStatus::kStructurallySingular);
  EXPECT_EQ(r.singular_equations, (std::vector<int>{1}));
}

TEST(StructurePantelides, StopsAtMaxOrder) {
  const testing::Model m = testing::pendulum::Make();
  PantelidesOptions o;
  o.max_order = 1;
  const PantelidesResult r = Pantelides(m.graph, m.var_derivative, o);
  EXPECT_EQ(r.status, PantelidesStatus::kIndexTooHigh);
  EXPECT_FALSE(r.singular_equations.empty());
}

// Pryce's Sigma method on a tiny system, by brute force over transversals: sigma[i][j] is the
// highest order of family j in equation i (-1 when absent). Returns the canonical offsets
// (c per equation, d per family), which structural index reduction must reproduce.
void SigmaOffsets(const std::vector<std::vector<int>>& sigma, std::vector<int>& c,
                  std::vector<int>& d) {
  const int n = static_cast<int>(sigma.size());
  std::vector<int> perm(n), best;
  std::iota(perm.begin(), perm.end(), 0);
  int best_value = -1;
  do {
    int value = 0;
    for (int i = 0; i < n && value >= 0; ++i) {
      value = sigma[i][perm[i]] < 0 ? -1 : value + sigma[i][perm[i]];
    }
    if (value > best_value) {
      best_value = value;
      best = perm;
    }
  } while (std::next_permutation(perm.begin(), perm.end()));
  ASSERT_GE(best_value, 0);
  c.assign(n, 0);
  d.assign(n, 0);
  for (bool changed = true; changed;) {
    changed = false;
    for (int j = 0; j < n; ++j) {
      d[j] = 0;
      for (int i = 0; i < n; ++i) {
        if (sigma[i][j] >= 0) d[j] = std::max(d[j], sigma[i][j] + c[i]);
      }
    }
    for (int i = 0; i < n; ++i) {
      const int ci = d[best[i]] - sigma[i][best[i]];
      if (ci != c[i]) {
        c[i] = ci;
        changed = true;
      }
    }
  }
}

TEST(StructurePantelides, RandomSystemsMatchSigmaMethod) {
  std::mt19937 rng(2024);
  for (int trial = 0; trial < 2000; ++trial) {
    const int n = 1 + static_cast<int>(rng() % 7);
    // Family f has members f_0 .. f_order, variable ids assigned family by family.
    std::vector<int> first(n), order(n);
    std::vector<int> der, family_of, order_of;
    for (int f = 0; f < n; ++f) {
      order[f] = static_cast<int>(rng() % 3);
      first[f] = static_cast<int>(der.size());
      for (int k = 0; k <= order[f]; ++k) {
        der.push_back(k < order[f] ? first[f] + k + 1 : kUnmatched);
        family_of.push_back(f);
        order_of.push_back(k);
      }
    }
    const int n_var = static_cast<int>(der.size());
    // A planted transversal keeps the family system nonsingular; extra incidences make it coupled.
    std::vector<int> perm(n);
    std::iota(perm.begin(), perm.end(), 0);
    std::shuffle(perm.begin(), perm.end(), rng);
    std::vector<std::vector<int>> rows(n);
    for (int i = 0; i < n; ++i) {
      std::vector<char> used(n_var, 0);
      auto add = [&](int v) {
        if (!used[v]) {
          used[v] = 1;
          rows[i].push_back(v);
        }
      };
      add(first[perm[i]] + static_cast<int>(rng() % (order[perm[i]] + 1)));
      const int extra = static_cast<int>(rng() % 4);
      for (int k = 0; k < extra; ++k) add(static_cast<int>(rng() % n_var));
    }
    // A model lists der(x) only when some equation uses it: every family's top member appears.
    for (int f = 0; f < n; ++f) {
      const int top = first[f] + order[f];
      bool present = false;
      for (const auto& row : rows) present = present || std::count(row.begin(), row.end(), top);
      if (!present) rows[rng() % n].push_back(top);
    }
    for (auto& row : rows) {
      std::sort(row.begin(), row.end());
      row.erase(std::unique(row.begin(), row.end()), row.end());
    }
    const BipartiteGraph g(n_var, rows);
    const PantelidesResult r = Pantelides(g, der);
    ASSERT_TRUE(r.ok()) << "trial " << trial;
    ExpectConsistent(r);

    std::vector<std::vector<int>> sigma(n, std::vector<int>(n, -1));
    for (int i = 0; i < n; ++i) {
      for (const int v : rows[i]) {
        sigma[i][family_of[v]] = std::max(sigma[i][family_of[v]], order_of[v]);
      }
    }
    std::vector<int> c, d;
    SigmaOffsets(sigma, c, d);
    for (int i = 0; i < n; ++i) EXPECT_EQ(TopOrder(r, i), c[i]) << "trial " << trial << " eq " << i;
    for (int f = 0; f < n; ++f) {
      int top = first[f];
      while (r.var_derivative[top] != kUnmatched) top = r.var_derivative[top];
      EXPECT_EQ(r.variable_order[top], d[f]) << "trial " << trial << " family " << f;
    }

    const DummyDerivativeResult dd = SelectDummyDerivatives(r);
    EXPECT_TRUE(dd.ok) << "trial " << trial;
    // One dummy per differentiated equation, and the dummies are closed under der().
    EXPECT_EQ(static_cast<int>(dd.dummy_derivatives.size()), r.num_differentiations);
    for (const int v : dd.dummy_derivatives) {
      EXPECT_NE(r.derivative_of[v], kUnmatched);
      if (r.var_derivative[v] != kUnmatched) { EXPECT_TRUE(dd.is_dummy[r.var_derivative[v]]); }
    }
    EXPECT_EQ(r.graph.NumEquations(), r.graph.NumVariables() - static_cast<int>(dd.states.size()));
  }
}

}  // namespace
}  // namespace netdae::structure
