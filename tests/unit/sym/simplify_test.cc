// tests/unit/sym/simplify_test.cc: the simplification rules the expression builders apply on
// construction (folding, neutral and absorbing elements, sign rules, hash-consing).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "core/sym/expr.h"

namespace netdae::sym {
namespace {

class SymSimplify : public ::testing::Test {
 protected:
  Context ctx;
  Expr x = ctx.Variable("x");
  Expr y = ctx.Variable("y");
  Expr z = ctx.Variable("z");
  Expr p = ctx.Parameter("p");
};

TEST_F(SymSimplify, FoldsConstantArithmetic) {
  EXPECT_TRUE((Expr(2) + 3).IsConstant(5.0));
  EXPECT_TRUE((Expr(2) - 3).IsConstant(-1.0));
  EXPECT_TRUE((Expr(2) * 3).IsConstant(6.0));
  EXPECT_TRUE((Expr(3) / 2).IsConstant(1.5));
  EXPECT_TRUE(pow(Expr(2), Expr(10)).IsConstant(1024.0));
  EXPECT_TRUE((-Expr(4)).IsConstant(-4.0));
  EXPECT_TRUE(sin(Expr(0)).IsConstant(0.0));
  EXPECT_TRUE(exp(Expr(0)).IsConstant(1.0));
  EXPECT_TRUE(sqrt(Expr(9)).IsConstant(3.0));
  EXPECT_TRUE(abs(Expr(-2)).IsConstant(2.0));
  EXPECT_TRUE(atan2(Expr(1), Expr(1)).IsConstant(std::atan2(1.0, 1.0)));
  EXPECT_TRUE(min(Expr(1), Expr(2)).IsConstant(1.0));
  EXPECT_TRUE(max(Expr(1), Expr(2)).IsConstant(2.0));
  // Interned constants fold like bare ones.
  EXPECT_TRUE((ctx.Constant(2) * ctx.Constant(4)).IsConstant(8.0));
  // Folding happens as soon as the constant part is complete: (x*0) + 2*3 is 6.
  EXPECT_TRUE((x * 0 + Expr(2) * 3).IsConstant(6.0));
}

TEST_F(SymSimplify, FoldsConstantRelationsAndLogic) {
  EXPECT_TRUE((Expr(1) < 2).IsConstant(1.0));
  EXPECT_TRUE((Expr(2) <= 1).IsConstant(0.0));
  EXPECT_TRUE(Equal(Expr(2), Expr(2)).IsConstant(1.0));
  EXPECT_TRUE(NotEqual(Expr(2), Expr(2)).IsConstant(0.0));
  EXPECT_TRUE(And(Expr(1), Expr(0)).IsConstant(0.0));
  EXPECT_TRUE(Or(Expr(0), Expr(3)).IsConstant(1.0));  // a true constant normalizes to 1
  EXPECT_TRUE(Not(Expr(0)).IsConstant(1.0));
  EXPECT_EQ(And(Expr(1), x > 0).node(), (x > 0).node());
  EXPECT_TRUE(And(x > 0, Expr(0)).IsConstant(0.0));
  EXPECT_TRUE(Or(x > 0, Expr(1)).IsConstant(1.0));
  EXPECT_EQ(Or(Expr(0), x > 0).node(), (x > 0).node());
  EXPECT_EQ(And(x > 0, x > 0).node(), (x > 0).node());
  EXPECT_EQ(Not(Not(x > 0)).node(), (x > 0).node());
}

TEST_F(SymSimplify, NeutralElements) {
  EXPECT_EQ((x + 0).node(), x.node());
  EXPECT_EQ((0 + x).node(), x.node());
  EXPECT_EQ((x - 0).node(), x.node());
  EXPECT_EQ((x * 1).node(), x.node());
  EXPECT_EQ((1 * x).node(), x.node());
  EXPECT_EQ((x / 1).node(), x.node());
  EXPECT_EQ(pow(x, Expr(1)).node(), x.node());
  // An interned zero is as neutral as a bare one.
  EXPECT_EQ((x + ctx.Constant(0)).node(), x.node());
}

TEST_F(SymSimplify, AbsorbingElements) {
  EXPECT_TRUE((0 * x).IsConstant(0.0));
  EXPECT_TRUE((x * 0).IsConstant(0.0));
  EXPECT_TRUE((0 / x).IsConstant(0.0));
  EXPECT_TRUE(pow(x, Expr(0)).IsConstant(1.0));
  EXPECT_TRUE(pow(Expr(1), x).IsConstant(1.0));
}

TEST_F(SymSimplify, SelfCancellation) {
  EXPECT_TRUE((x - x).IsConstant(0.0));
  EXPECT_TRUE((x / x).IsConstant(1.0));
  EXPECT_TRUE((sin(x * y) - sin(y * x)).IsConstant(0.0));  // equal after canonical ordering
  EXPECT_EQ(min(x, x).node(), x.node());
  EXPECT_EQ(max(y, y).node(), y.node());
}

TEST_F(SymSimplify, SignRules) {
  EXPECT_EQ((-(-x)).node(), x.node());
  EXPECT_EQ((-(-(-x))).node(), (-x).node());
  EXPECT_EQ((-(x - y)).node(), (y - x).node());
  EXPECT_EQ((0 - x).node(), (-x).node());
  EXPECT_EQ((x + (-y)).node(), (x - y).node());
  EXPECT_EQ(((-y) + x).node(), (x - y).node());
  EXPECT_EQ((x - (-y)).node(), (x + y).node());
  EXPECT_EQ((x - (-2)).node(), (x + 2).node());
  EXPECT_EQ(((-x) * (-y)).node(), (x * y).node());
  EXPECT_EQ(((-x) * y).node(), (-(x * y)).node());
  EXPECT_EQ((x * (-y)).node(), (-(x * y)).node());
  EXPECT_EQ(((-x) / (-y)).node(), (x / y).node());
  EXPECT_EQ((x / (-y)).node(), (-(x / y)).node());
  EXPECT_EQ((x * -1).node(), (-x).node());
  EXPECT_EQ((x / -1).node(), (-x).node());
  EXPECT_EQ((3 * (-x)).node(), (-3 * x).node());
  EXPECT_EQ(abs(-x).node(), abs(x).node());
  EXPECT_EQ(abs(abs(x)).node(), abs(x).node());
}

TEST_F(SymSimplify, NestedConstantFactors) {
  EXPECT_EQ((2 * (3 * x)).node(), (6 * x).node());
  EXPECT_EQ(((x * 3) * 2).node(), (6 * x).node());
  EXPECT_EQ((2 * (3 * (4 * x))).node(), (24 * x).node());
  EXPECT_EQ((-2 * (3 * x)).node(), (-6 * x).node());
  EXPECT_EQ((0.5 * (2 * x)).node(), x.node());  // 1*x is x
  EXPECT_EQ(ToString(2 * (3 * x)), "6*x");
}

TEST_F(SymSimplify, IfWithConstantOrEqualBranches) {
  EXPECT_EQ(IfThenElse(Expr(1), x, y).node(), x.node());
  EXPECT_EQ(IfThenElse(Expr(0), x, y).node(), y.node());
  EXPECT_EQ(IfThenElse(Expr(2) > 1, x, y).node(), x.node());
  EXPECT_EQ(IfThenElse(z > 0, x + y, y + x).node(), (x + y).node());
  const Expr c = z > 0;
  EXPECT_TRUE(IfThenElse(c, x, y).Is(Op::kIf));
}

TEST_F(SymSimplify, CommutativeHashConsing) {
  EXPECT_EQ((x + y).node(), (y + x).node());
  EXPECT_EQ((x * y).node(), (y * x).node());
  EXPECT_EQ((2 + x).node(), (x + 2).node());
  EXPECT_EQ((x * 2).node(), (2 * x).node());
  EXPECT_EQ((sin(x) + cos(y)).node(), (cos(y) + sin(x)).node());
  // Non-commutative operators keep their order.
  EXPECT_NE((x - y).node(), (y - x).node());
  EXPECT_NE((x / y).node(), (y / x).node());
  EXPECT_NE(pow(x, y).node(), pow(y, x).node());
  // One node per structure: building twice allocates nothing new.
  const Expr e = sin(x * y + p) / (1 + z);
  const size_t before = ctx.NumNodes();
  const Expr again = sin(y * x + p) / (z + 1);
  EXPECT_EQ(again.node(), e.node());
  EXPECT_EQ(ctx.NumNodes(), before);
}

TEST_F(SymSimplify, MarkersVanishOnLeaves) {
  EXPECT_EQ(NoEvent(x).node(), x.node());
  EXPECT_EQ(NoEvent(NoEvent(x > y)).node(), NoEvent(x > y).node());
  EXPECT_EQ(Smooth(1, p).node(), p.node());
  EXPECT_TRUE(NoEvent(Expr(3)).IsConstant(3.0));
  EXPECT_EQ(pre(p).node(), p.node());  // a parameter is its own pre
}

TEST_F(SymSimplify, NonFiniteConstantsFoldByIeeeRules) {
  // 1/0 and 0/0 fold like the tape would compute them (they used to stay unfolded, which for two
  // bare numbers meant a node without a context, and 0/0 became 0 by the 0/x rule).
  const Expr inf = Expr(1) / 0;
  ASSERT_TRUE(inf.IsConstant());
  EXPECT_EQ(inf.ConstantValue(), std::numeric_limits<double>::infinity());
  EXPECT_EQ((Expr(-1) / 0).ConstantValue(), -std::numeric_limits<double>::infinity());
  const Expr nan = Expr(0) / 0;
  ASSERT_TRUE(nan.IsConstant());
  EXPECT_TRUE(std::isnan(nan.ConstantValue()));
  // Every NaN interns as one constant, whatever its sign and payload bits.
  EXPECT_EQ(ctx.Constant(std::nan("")).node(), ctx.Constant(-std::nan("")).node());
  EXPECT_EQ(ctx.Constant(std::nan("")).node(), ctx.Lift(sqrt(Expr(-1))));
  // -0 and 0 are one constant.
  EXPECT_EQ(ctx.Constant(-0.0).node(), ctx.Constant(0.0).node());
  // A variable divided by a constant zero is kept for the runtime to see.
  EXPECT_TRUE((x / 0).Is(Op::kDiv));
}

TEST_F(SymSimplify, DerBuildsTimeDerivativeOfNonVariables) {
  EXPECT_TRUE(der(x).Is(Op::kDer));
  EXPECT_TRUE(der(der(x)).Is(Op::kDer));
  EXPECT_EQ(der(2 * x).node(), (2 * der(x)).node());
  EXPECT_TRUE(der(p).IsConstant(0.0));
  EXPECT_TRUE(der(Expr(3)).IsConstant(0.0));
}

}  // namespace
}  // namespace netdae::sym
