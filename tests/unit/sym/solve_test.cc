// tests/unit/sym/solve_test.cc: SolveFor and LinearCoefficient, linear cases (checked symbolically
// and by substituting the solution back) and the refusals with their reasons.
#include <gtest/gtest.h>

#include <unordered_map>

#include "core/sym/expr.h"

namespace netdae::sym {
namespace {

class SymSolve : public ::testing::Test {
 protected:
  Context ctx;
  Expr x = ctx.Variable("x");
  Expr y = ctx.Variable("y");
  Expr z = ctx.Variable("z");
  Expr w = ctx.Variable("w");
  Expr tau1 = ctx.Variable("tau1");
  Expr tau2 = ctx.Variable("tau2");
  Expr a = ctx.Parameter("a");
  Expr b = ctx.Parameter("b");
  Expr c = ctx.Parameter("c");
  Expr J = ctx.Parameter("J");

  // Values for every leaf: distinct, nonzero, deterministic.
  EvalEnv Env() const {
    EvalEnv env;
    env.leaf = [](const Node* n) {
      const double base = n->op == Op::kParam ? 1.7 : (n->op == Op::kDer ? -0.6 : (n->op == Op::kPre ? 0.9 : 0.3));
      return base + 0.37 * n->index;
    };
    env.time = 0.25;
    return env;
  }

  // Solves eq for v and checks that the residual vanishes with the solution substituted.
  SolveResult SolveAndCheck(const Equation& eq, const Expr& v) {
    SolveResult r = SolveFor(eq, v);
    EXPECT_TRUE(r.ok) << ToString(eq) << ": " << r.reason;
    if (!r.ok) return r;
    EXPECT_FALSE(Depends(r.value, v)) << ToString(r.value);
    // Numerically, not by Substitute: substituting x inside der(x) would differentiate the solution.
    const double value = Evaluate(r.value, Env());
    EvalEnv env = Env();
    env.leaf = [&](const Node* n) { return n == v.node() ? value : Env().leaf(n); };
    EXPECT_NEAR(Evaluate(eq.Residual(), env), 0.0, 1e-12)
        << ToString(eq) << " with " << ToString(v) << " = " << ToString(r.value);
    return r;
  }
};

TEST_F(SymSolve, AffineWithParameters) {
  SolveResult r = SolveAndCheck(a * x + b == c, x);
  EXPECT_EQ(r.value.node(), ((c - b) / a).node()) << ToString(r.value);
  EXPECT_EQ(r.coefficient.node(), a.node());
}

TEST_F(SymSolve, DivisionByAParameter) {
  SolveResult r = SolveAndCheck(x / J == y, x);
  // The coefficient is 1/J; the division builder rewrites y/(1/J) into y*J.
  EXPECT_EQ(r.coefficient.node(), (1 / J).node());
  EXPECT_EQ(ToString(r.value), "y*J");
}

TEST_F(SymSolve, Negation) {
  SolveResult r = SolveAndCheck(-x == y, x);
  EXPECT_EQ(r.value.node(), (-y).node());
  EXPECT_TRUE(r.coefficient.IsConstant(-1.0));
}

TEST_F(SymSolve, UnknownOnBothSides) {
  SolveResult r = SolveAndCheck(2 * x + 3 == y - x, x);
  EXPECT_TRUE(r.coefficient.IsConstant(3.0));
}

TEST_F(SymSolve, RepeatedOccurrencesAddUp) {
  SolveResult r = SolveAndCheck(2 * x + 3 * x == y, x);
  EXPECT_TRUE(r.coefficient.IsConstant(5.0));
  EXPECT_EQ(r.value.node(), (y / 5).node());
}

TEST_F(SymSolve, DerivativeAsTheUnknown) {
  SolveResult r = SolveAndCheck(J * der(w) == tau1 + tau2, der(w));
  EXPECT_EQ(r.value.node(), ((tau1 + tau2) / J).node());
  EXPECT_EQ(ToString(r.value), "(tau1+tau2)/J");
}

TEST_F(SymSolve, VariableAndItsDerivativeAreDistinctUnknowns) {
  // der(x) + x = y: x occurs linearly; der(x) is another unknown and stays in the solution.
  SolveResult r = SolveAndCheck(der(x) + x == y, x);
  EXPECT_EQ(r.value.node(), (y - der(x)).node()) << ToString(r.value);
  SolveResult d = SolveAndCheck(der(x) + x * x == y, der(x));
  EXPECT_EQ(d.value.node(), (y - x * x).node()) << ToString(d.value);
}

TEST_F(SymSolve, PreIsNotAnOccurrence) {
  SolveResult r = SolveAndCheck(x == pre(x) + 1, x);
  EXPECT_EQ(r.value.node(), (pre(x) + 1).node()) << ToString(r.value);
}

TEST_F(SymSolve, BranchesOfAnIfWithAFreeCondition) {
  const Expr cond = z > 0;
  SolveResult r = SolveAndCheck(IfThenElse(cond, 2 * x, 3 * x) == y, x);
  EXPECT_EQ(r.coefficient.node(), IfThenElse(cond, Expr(2), Expr(3)).node());
  EXPECT_EQ(r.value.node(), (y / IfThenElse(cond, Expr(2), Expr(3))).node()) << ToString(r.value);
}

TEST_F(SymSolve, CoefficientMayDependOnOtherUnknowns) {
  SolveResult r = SolveAndCheck(y * x + sin(z) == 0, x);
  EXPECT_EQ(r.coefficient.node(), y.node());
}

TEST_F(SymSolve, ThroughMarkers) {
  SolveAndCheck(NoEvent(2 * x + y) == z, x);
  SolveAndCheck(Smooth(1, x - y * z) == 0, x);
}

TEST_F(SymSolve, NonlinearRefusals) {
  struct Case {
    Equation eq;
    std::string reason;
  };
  const Case cases[] = {
      {sin(x) == y, "'x' occurs nonlinearly"},
      {x * x == y, "'x' occurs nonlinearly"},
      {1 / x == y, "'x' occurs nonlinearly"},
      {y / (x + 1) == z, "'x' occurs nonlinearly"},
      {pow(x, Expr(2)) == y, "'x' occurs nonlinearly"},
      {abs(x) == y, "'x' occurs nonlinearly"},
      {IfThenElse(x > 0, Expr(1), Expr(2)) == y, "'x' occurs nonlinearly"},
      {IfThenElse(x > 0, x, -x) == y, "'x' occurs nonlinearly"},
      {min(x, y) == z, "'x' occurs nonlinearly"},
  };
  for (const Case& k : cases) {
    const SolveResult r = SolveFor(k.eq, x);
    EXPECT_FALSE(r.ok) << ToString(k.eq);
    EXPECT_EQ(r.reason, k.reason) << ToString(k.eq);
  }
}

TEST_F(SymSolve, AbsentAndZeroCoefficientRefusals) {
  SolveResult r = SolveFor(y == z, x);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.reason, "'x' does not occur in it");
  // Only pre(x) and der(x) mention x: neither is an occurrence of x.
  r = SolveFor(pre(x) + der(x) == y, x);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.reason, "'x' does not occur in it");
  // x occurs, but (x + y) - x does not depend on it.
  r = SolveFor((x + y) - x == z, x);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.reason, "the coefficient of 'x' is zero");
}

TEST_F(SymSolve, LinearCoefficientOfAResidual) {
  SolveResult r = LinearCoefficient(3 * x - y * x + z, x);
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.coefficient.node(), (3 - y).node()) << ToString(r.coefficient);
  r = LinearCoefficient(x * x, x);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.reason, "'x' occurs nonlinearly");
}

}  // namespace
}  // namespace netdae::sym
