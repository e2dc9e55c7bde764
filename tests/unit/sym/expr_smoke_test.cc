// tests/unit/sym/expr_smoke_test.cc: construction-time simplification and hash-consing basics.
#include <gtest/gtest.h>

#include "core/sym/expr.h"

namespace netdae::sym {
namespace {

TEST(SymExpr, HashConsingGivesOneNodePerStructure) {
  Context ctx;
  Expr x = ctx.Variable("x"), y = ctx.Variable("y");
  EXPECT_EQ((x + y).node(), (y + x).node());
  EXPECT_EQ((x * y).node(), (x * y).node());
  EXPECT_EQ(sin(x).node(), sin(x).node());
}

TEST(SymExpr, SimplifiesOnConstruction) {
  Context ctx;
  Expr x = ctx.Variable("x");
  EXPECT_TRUE((x - x).IsConstant(0.0));
  EXPECT_EQ((x + 0).node(), x.node());
  EXPECT_EQ((1 * x).node(), x.node());
  EXPECT_TRUE((0 * x).IsConstant(0.0));
  EXPECT_EQ((-(-x)).node(), x.node());
  EXPECT_TRUE((Expr(2) * 3 + 1).IsConstant(7.0));
  EXPECT_EQ(ToString(2 * (3 * x)), "6*x");
}

TEST(SymExpr, SolveForLinearUnknown) {
  Context ctx;
  Expr J = ctx.Parameter("J"), w = ctx.Variable("w"), a = ctx.Variable("a"), b = ctx.Variable("b");
  SolveResult r = SolveFor(J * der(w) == a + b, der(w));
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(ToString(r.value), "(a+b)/J");
  SolveResult n = SolveFor(sin(w) == a, w);
  EXPECT_FALSE(n.ok);
  EXPECT_EQ(n.reason, "'w' occurs nonlinearly");
}

}  // namespace
}  // namespace netdae::sym
