// tests/unit/sym/parser_test.cc: the expression parser (syntax, precedence, built-ins, located error
// messages) and the print/parse round trip, which must give back the very same node.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "core/sym/expr.h"
#include "core/sym/parser.h"

namespace netdae::sym {
namespace {

// Resolves the names of the context's variables and parameters.
NameResolver ResolverFor(Context& ctx) {
  return [&ctx](std::string_view name) -> std::optional<Expr> {
    const std::string s(name);
    if (Expr v = ctx.FindVariable(s); !v.IsBare()) return v;
    if (Expr p = ctx.FindParameter(s); !p.IsBare()) return p;
    return std::nullopt;
  };
}

class SymParser : public ::testing::Test {
 protected:
  Context ctx;
  Expr x = ctx.Variable("x");
  Expr y = ctx.Variable("y");
  Expr z = ctx.Variable("z");
  Expr phi = ctx.Variable("flange.phi");
  Expr q = ctx.Variable("leg3.pump.q");
  Expr u1 = ctx.Variable("u_1");
  Expr J = ctx.Parameter("J");
  NameResolver resolve = ResolverFor(ctx);

  Expr P(std::string_view text) { return ParseExpression(ctx, text, resolve); }
  // Parsed and expected are the same node (both lifted into ctx).
  void ExpectSame(std::string_view text, const Expr& expected) {
    const Expr got = P(text);
    EXPECT_EQ(got.node(), ctx.Lift(expected)) << "'" << text << "' parsed as " << ToString(got)
                                              << ", expected " << ToString(expected);
  }
};

TEST_F(SymParser, Numbers) {
  ExpectSame("42", Expr(42));
  ExpectSame("3.25", Expr(3.25));
  ExpectSame("1e-3", Expr(1e-3));
  ExpectSame("2.5E+6", Expr(2.5e6));
  ExpectSame("7E2", Expr(700));
  ExpectSame("1.", Expr(1));
  ExpectSame(".5", Expr(0.5));
  ExpectSame("007", Expr(7));
  ExpectSame("0.1", Expr(0.1));
  ExpectSame("1.7976931348623157e308", Expr(std::numeric_limits<double>::max()));
  ExpectSame("-2", Expr(-2));
  // The result is always a node of the context, constants included.
  const Expr c = P("1 + 2");
  ASSERT_NE(c.node(), nullptr);
  EXPECT_EQ(c.ctx(), &ctx);
  EXPECT_TRUE(c.IsConstant(3.0));
}

TEST_F(SymParser, NamesAndBuiltInLeaves) {
  ExpectSame("x", x);
  ExpectSame("flange.phi", phi);
  ExpectSame("leg3.pump.q", q);
  ExpectSame("u_1", u1);
  ExpectSame("J", J);
  ExpectSame("time", ctx.Time());
  ExpectSame("pi", Expr(std::numbers::pi));
  ExpectSame("initial()", ctx.Initial());
  ExpectSame("true", Expr(1));
  ExpectSame("false", Expr(0));
  ExpectSame("  x\t+\n y ", x + y);
}

TEST_F(SymParser, Functions) {
  const std::pair<const char*, Op> unary[] = {
      {"sin", Op::kSin},   {"cos", Op::kCos},   {"tan", Op::kTan},     {"asin", Op::kAsin},
      {"acos", Op::kAcos}, {"atan", Op::kAtan}, {"sinh", Op::kSinh},   {"cosh", Op::kCosh},
      {"tanh", Op::kTanh}, {"exp", Op::kExp},   {"log", Op::kLog},     {"log10", Op::kLog10},
      {"sqrt", Op::kSqrt}, {"abs", Op::kAbs},   {"sign", Op::kSign},   {"floor", Op::kFloor},
  };
  for (const auto& [name, op] : unary) {
    const Expr e = P(std::string(name) + "(x + y)");
    EXPECT_EQ(e.node(), Make(op, {x + y}).node()) << name;
    EXPECT_TRUE(e.Is(op)) << name;
  }
  ExpectSame("atan2(y, x)", atan2(y, x));
  ExpectSame("min(x, 2)", min(x, Expr(2)));
  ExpectSame("max(x,y)", max(x, y));
  ExpectSame("sin(0)", Expr(0));  // folded like the builders fold
  ExpectSame("der(x)", der(x));
  ExpectSame("der(der(x))", der(der(x)));
  ExpectSame("der(x*y)", der(x) * y + x * der(y));
  ExpectSame("der(time)", Expr(1));
  ExpectSame("der(J)", Expr(0));  // a name, so not the der(2) mistake
  ExpectSame("pre(x)", pre(x));
  ExpectSame("noEvent(x < y)", NoEvent(x < y));
  ExpectSame("smooth(1, x*y)", Smooth(1, x * y));
  ExpectSame("smooth(0, abs(x))", Smooth(0, abs(x)));
}

TEST_F(SymParser, Precedence) {
  ExpectSame("-x^2", -pow(x, Expr(2)));
  ExpectSame("-2^2", Expr(-4));
  ExpectSame("(-2)^2", Expr(4));
  ExpectSame("2^3^2", Expr(512));
  ExpectSame("x^y^z", pow(x, pow(y, z)));
  ExpectSame("x^-2", pow(x, Expr(-2)));
  ExpectSame("x^(-2)", pow(x, Expr(-2)));
  ExpectSame("1 + 2*3", Expr(7));
  ExpectSame("x - y - z", (x - y) - z);
  ExpectSame("x / y / z", (x / y) / z);
  ExpectSame("x - (y - z)", x - (y - z));
  ExpectSame("x * y^2", x * pow(y, Expr(2)));
  ExpectSame("-x*y", -(x * y));
  ExpectSame("x * -y", -(x * y));
  ExpectSame("x - -y", x + y);
  ExpectSame("+x", x);
  ExpectSame("- - x", x);
  ExpectSame("x + 1 < y * 2", x + 1 < y * 2);
  ExpectSame("x <= y", x <= y);
  ExpectSame("x > y", x > y);
  ExpectSame("x >= y", x >= y);
  ExpectSame("x == y", Equal(x, y));
  ExpectSame("x <> y", NotEqual(x, y));
  ExpectSame("(x < y) < z", (x < y) < z);
  ExpectSame("not x < y and z > 0", And(Not(x < y), z > 0));
  ExpectSame("not (x < y and z > 0)", Not(And(x < y, z > 0)));
  ExpectSame("x < y or y < z and z < x", Or(x < y, And(y < z, z < x)));
  ExpectSame("x < y and not not z > 0", And(x < y, z > 0));
  // Keywords are whole words: `order` and `notch.x` are names.
  const Expr order = ctx.Variable("order"), notch = ctx.Variable("notch.x");
  ExpectSame("order > 0 and notch.x < 1", And(order > 0, notch < 1));
}

TEST_F(SymParser, IfExpressions) {
  ExpectSame("if x > 0 then x else -x", IfThenElse(x > 0, x, -x));
  ExpectSame("if x > 0 then 1 elseif x < -1 then 2 else 3",
             IfThenElse(x > 0, Expr(1), IfThenElse(x < -1, Expr(2), Expr(3))));
  ExpectSame("if x > 0 then 1 elseif x < -1 then 2 elseif y > 0 then 4 else 3",
             IfThenElse(x > 0, Expr(1), IfThenElse(x < -1, Expr(2), IfThenElse(y > 0, Expr(4), Expr(3)))));
  ExpectSame("1 + (if x > 0 then x else y) * 2", 1 + IfThenElse(x > 0, x, y) * 2);
  ExpectSame("if x > 0 then if y > 0 then 1 else 2 else 3",
             IfThenElse(x > 0, IfThenElse(y > 0, Expr(1), Expr(2)), Expr(3)));
  ExpectSame("if x > 0 then x else y + 1", IfThenElse(x > 0, x, y + 1));  // the else branch extends
  ExpectSame("if true then x else y", x);
  ExpectSame("max(if x > 0 then x else 0, y)", max(IfThenElse(x > 0, x, Expr(0)), y));
}

TEST_F(SymParser, Equations) {
  const Equation eq = ParseEquation(ctx, "J*der(x) = y + z", resolve);
  EXPECT_EQ(eq.lhs, (J * der(x)).node());
  EXPECT_EQ(eq.rhs, (y + z).node());
  const Equation rel = ParseEquation(ctx, "z = x == y", resolve);
  EXPECT_EQ(rel.rhs, Equal(x, y).node());
  const Equation consts = ParseEquation(ctx, "1 = 2", resolve);  // both sides constant: still nodes
  EXPECT_TRUE(Expr(consts.lhs).IsConstant(1.0));
  EXPECT_TRUE(Expr(consts.rhs).IsConstant(2.0));
  const Equation round = ParseEquation(ctx, ToString(eq), resolve);
  EXPECT_EQ(round.lhs, eq.lhs);
  EXPECT_EQ(round.rhs, eq.rhs);
}

TEST_F(SymParser, ResolverMayReturnAnyExpression) {
  // A connector alias that resolves to an expression; der() of it is its time derivative.
  NameResolver alias = [&](std::string_view name) -> std::optional<Expr> {
    if (name == "a.v") return 2 * x;
    if (name == "k") return Expr(3);  // a parameter already folded to its value
    return resolve(name);
  };
  EXPECT_EQ(ParseExpression(ctx, "der(a.v) + y", alias).node(), (2 * der(x) + y).node());
  EXPECT_TRUE(ParseExpression(ctx, "der(k)", alias).IsConstant(0.0));
  EXPECT_TRUE(ParseExpression(ctx, "k * 2", alias).IsConstant(6.0));
  // An empty resolver knows no names.
  EXPECT_THROW(ParseExpression(ctx, "x", NameResolver()), Error);
  // The resolver's own errors get the name's column.
  NameResolver picky = [](std::string_view name) -> std::optional<Expr> {
    throw Error("'" + std::string(name) + "' is ambiguous");
  };
  try {
    ParseExpression(ctx, "1 + foo.bar", picky);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.message(), "'foo.bar' is ambiguous");
    EXPECT_EQ(e.where().column, 5);
  }
}

TEST_F(SymParser, NonFiniteConstantsRoundTrip) {
  const double inf = std::numeric_limits<double>::infinity();
  for (const Expr c : {ctx.Constant(inf), ctx.Constant(-inf), ctx.Constant(std::nan(""))}) {
    const std::string text = ToString(c);
    EXPECT_EQ(P(text).node(), c.node()) << text;
    EXPECT_EQ(P("x + " + text).node(), (x + c).node()) << text;
  }
  EXPECT_TRUE(std::isinf(P("1/0").ConstantValue()));
}

TEST_F(SymParser, NestingIsBoundedInsteadOfOverflowing) {
  const std::string ok = std::string(400, '(') + "x" + std::string(400, ')');
  EXPECT_EQ(P(ok).node(), x.node());
  const std::string deep = std::string(100000, '(') + "x" + std::string(100000, ')');
  try {
    P(deep);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.message(), "expression nested too deeply (more than 1000 levels)");
  }
  EXPECT_THROW(P(std::string(100000, '-') + "x"), Error);
  EXPECT_THROW(P("x" + std::string(100000, '^') ), Error);
}

TEST_F(SymParser, LongFlatSumsDoNotNest) {
  std::string text = "x0";
  Expr expected = ctx.Variable("x0");
  for (int i = 1; i < 20000; ++i) {
    const std::string name = "x" + std::to_string(i);
    expected = expected + ctx.Variable(name);
    text += " + " + name;
  }
  EXPECT_EQ(P(text).node(), expected.node());
}

TEST_F(SymParser, RightNestedSumsRoundTrip) {
  // Adding variables created earlier makes the sum right-nested (canonical operand order puts the
  // older node first): it prints as a+(b+(c+...)) and parses back within the nesting limit.
  std::vector<Expr> vs;
  for (int i = 0; i < 300; ++i) vs.push_back(ctx.Variable("v" + std::to_string(i)));
  Expr sum = vs[0];
  for (int i = 1; i < 300; ++i) sum = sum + vs[i];
  const std::string text = ToString(sum);
  EXPECT_EQ(text.substr(0, 12), "v299+(v298+(");
  EXPECT_EQ(P(text).node(), sum.node());
}

// ---- errors ----------------------------------------------------------------------------------------

struct ErrorCase {
  const char* text;
  const char* message;
  int column;
  bool equation = false;
};

TEST_F(SymParser, ErrorMessagesAndColumns) {
  const ErrorCase cases[] = {
      {"x +", "expected an expression but found end of expression", 4},
      {"(x", "expected ')' but found end of expression", 3},
      {"x)", "unmatched ')'", 2},
      {"sin(x, y)", "'sin' takes 1 argument, got 2", 1},
      {"sine(x)", "unknown function 'sine' (did you mean 'sin'?)", 1},
      {"Sin(x)", "unknown function 'Sin' (did you mean 'sin'?)", 1},
      {"x + mx(x, y)", "unknown function 'mx' (did you mean 'max'?)", 5},
      {"foo(x)", "unknown function 'foo'", 1},
      {"2 ** x", "expected an expression but found '*' (use '^' for powers)", 4},
      {"2 * * x", "expected an expression but found '*'", 5},
      {"if x then y", "expected 'else' but found end of expression (an if-expression needs an else branch)", 12},
      {"if x y", "expected 'then' but found 'y'", 6},
      {"unknown_name + 1", "unknown name 'unknown_name'", 1},
      {"x + flange.ph", "unknown name 'flange.ph'", 5},
      {"1.2.3", "malformed number '1.2.3'", 1},
      {"x + 2x", "malformed number '2x' (missing '*'?)", 5},
      {"1e", "malformed number '1e'", 1},
      {"1e+", "malformed number '1e'", 1},
      {"1e999", "number '1e999' is out of range", 1},
      {"flange.", "malformed name 'flange.'", 1},
      {"x.1", "malformed name 'x.1'", 1},
      {"x = = y", "expected an expression but found '='", 5, true},
      {"", "empty expression", 1},
      {"   ", "empty expression", 1},
      {"", "empty equation", 1, true},
      {"der(2)", "der() takes a variable, not the constant '2'", 5},
      {"der(1 + pi)", "der() takes a variable, not the constant '4.141592653589793'", 5},
      {"pre(3)", "pre() takes a variable, not the constant '3'", 5},
      {"pre(x + y)", "pre() takes a variable, got 'x+y'", 5},
      {"der(x, y)", "'der' takes 1 argument, got 2", 1},
      {"max(x)", "'max' takes 2 arguments, got 1", 1},
      {"atan2()", "'atan2' takes 2 arguments, got 0", 1},
      {"initial(x)", "'initial' takes no arguments, got 1", 1},
      {"max(x y)", "expected ',' but found 'y'", 7},
      {"sin(x y)", "expected ')' but found 'y'", 7},
      {"sin(x", "expected ')' but found end of expression", 6},
      {"sin(x,)", "expected an expression but found ')'", 7},
      {"sin x", "expected '(' after 'sin' but found 'x'", 5},
      {"smooth(x, y)", "smooth() takes an integer literal order as its first argument, got 'x'", 8},
      {"smooth(1.5, y)", "smooth() takes an integer literal order as its first argument, got '1.5'", 8},
      {"x y", "unexpected 'y' after the end of the expression (missing an operator?)", 3},
      {"x then", "unexpected 'then' after the end of the expression", 3},
      {"x = y", "unexpected '=' in an expression (use '==' to compare)", 3},
      {"x < y < z", "comparisons do not chain (combine them with 'and', or add parentheses)", 7},
      {"x + if y > 0 then 1 else 2",
       "an if-expression used as an operand needs parentheses: (if ... then ... else ...)", 5},
      {"x + not y", "expected an expression but found 'not'", 5},
      {"then", "expected an expression but found 'then'", 1},
      {"x $ y", "unexpected character '$'", 3},
      {"x + \xC3\xA9", "unexpected character '\xC3\xA9'", 5},
      {"x != y", "unexpected '!=' (use '<>' for not-equal)", 3},
      {"!x", "unexpected character '!' (use 'not')", 1},
      {"x && y", "unexpected '&&' (use 'and')", 3},
      {"x || y", "unexpected '||' (use 'or')", 3},
      {"x\x01", "unexpected control character 0x01", 2},
      {"x ^", "expected an expression but found end of expression", 4},
      {"x + 1", "expected '=' in equation but found end of equation", 6, true},
      {"x == y", "expected '=' in equation but found end of equation ('==' compares; an equation is 'lhs = rhs')",
       7, true},
      {"x = y = z", "an equation has only one '='", 7, true},
      {"x = (y", "expected ')' but found end of equation", 7, true},
      {"x) = y", "unmatched ')'", 2, true},
      {"x = y z", "unexpected 'z' after the end of the equation (missing an operator?)", 7, true},
  };
  for (const ErrorCase& k : cases) {
    try {
      if (k.equation) ParseEquation(ctx, k.text, resolve);
      else ParseExpression(ctx, k.text, resolve);
      ADD_FAILURE() << "no error for '" << k.text << "'";
    } catch (const Error& e) {
      EXPECT_EQ(e.message(), k.message) << "for '" << k.text << "'";
      EXPECT_EQ(e.where().column, k.column) << "for '" << k.text << "': " << e.message();
    }
  }
}

// ---- round trip ------------------------------------------------------------------------------------

// Random expressions over every operator the syntax can spell, built with the simplifying builders.
class RandomExpr {
 public:
  RandomExpr(Context& ctx, uint64_t seed) : ctx_(ctx), rng_(seed) {
    for (const char* n : {"x", "y", "z", "flange.phi", "leg3.pump.q"}) vars_.push_back(ctx.Variable(n));
    for (const char* n : {"J", "k_2", "c.d"}) params_.push_back(ctx.Parameter(n));
  }

  Expr Build(int depth) {
    if (depth == 0 || Pick(6) == 0) return Leaf();
    const int d = depth - 1;
    auto B = [&] { return Build(d); };
    switch (Pick(20)) {
      case 0: return B() + B();
      case 1: return B() - B();
      case 2: return B() * B();
      case 3: return B() / B();
      case 4: return pow(B(), B());
      case 5: return -B();
      case 6:
      case 7: {
        static constexpr Op kUnary[] = {Op::kSin,  Op::kCos,  Op::kTan,  Op::kAsin,  Op::kAcos, Op::kAtan,
                                        Op::kSinh, Op::kCosh, Op::kTanh, Op::kExp,   Op::kLog,  Op::kLog10,
                                        Op::kSqrt, Op::kAbs,  Op::kSign, Op::kFloor};
        return Make(kUnary[Pick(16)], {B()});
      }
      case 8: {
        static constexpr Op kBinary[] = {Op::kAtan2, Op::kMin, Op::kMax};
        return Make(kBinary[Pick(3)], {B(), B()});
      }
      case 9:
      case 10: {
        static constexpr Op kRel[] = {Op::kLt, Op::kLe, Op::kGt, Op::kGe, Op::kEq, Op::kNe};
        return Make(kRel[Pick(6)], {B(), B()});
      }
      case 11: return Pick(2) ? And(B(), B()) : Or(B(), B());
      case 12: return Not(B());
      case 13:
      case 14: return IfThenElse(B(), B(), B());
      case 15: return NoEvent(B());
      case 16: return Smooth(Pick(3), B());
      case 17: return der(vars_[Pick(vars_.size())]);
      case 18: return B() * Constant();
      default: return Constant() - B();
    }
  }

 private:
  int Pick(size_t n) { return std::uniform_int_distribution<int>(0, static_cast<int>(n) - 1)(rng_); }

  Expr Constant() {
    switch (Pick(8)) {
      case 0: return Expr(Pick(11) - 5);
      case 1: return Expr(std::uniform_real_distribution<double>(-10, 10)(rng_));
      case 2: return Expr(std::pow(10.0, Pick(41) - 20) * (Pick(2) ? 1 : -1) * (1 + Pick(9)));
      case 3: return Expr(std::numbers::pi);
      case 4: return Expr(0.1 * (Pick(21) - 10));
      case 5: return Expr(std::ldexp(1.0, Pick(2000) - 1000));
      case 6: {
        static const double kSpecial[] = {std::numeric_limits<double>::infinity(),
                                          -std::numeric_limits<double>::infinity(), std::nan(""),
                                          std::numeric_limits<double>::max(), 1e-300, -2.5e-7};
        return Expr(kSpecial[Pick(6)]);
      }
      default: return Expr(Pick(100) * 0.25);
    }
  }

  Expr Leaf() {
    switch (Pick(12)) {
      case 0:
      case 1:
      case 2:
      case 3: return vars_[Pick(vars_.size())];
      case 4:
      case 5: return params_[Pick(params_.size())];
      case 6: return Constant();
      case 7: return ctx_.Time();
      case 8: return ctx_.Initial();
      case 9: return der(vars_[Pick(vars_.size())]);
      case 10: return der(der(vars_[Pick(vars_.size())]));
      default: return pre(vars_[Pick(vars_.size())]);
    }
  }

  Context& ctx_;
  std::mt19937_64 rng_;
  std::vector<Expr> vars_, params_;
};

TEST(SymRoundTrip, ParsingThePrintedFormGivesTheSameNode) {
  Context ctx;
  const NameResolver resolve = ResolverFor(ctx);
  RandomExpr gen(ctx, 20240611);
  std::set<Op> seen;
  int cases = 0;
  for (int i = 0; i < 3000; ++i) {
    const Expr e = gen.Build(1 + i % 7);
    const std::string text = ToString(e);
    const Node* want = ctx.Lift(e);
    Expr got;
    try {
      got = ParseExpression(ctx, text, resolve);
    } catch (const Error& err) {
      ADD_FAILURE() << "'" << text << "' does not parse: " << err.message() << " at column "
                    << err.where().column;
      continue;
    }
    ++cases;
    EXPECT_EQ(got.node(), want) << "printed '" << text << "', reparsed as '" << ToString(got) << "'";
    // Ops covered, for the coverage check below.
    std::vector<const Node*> stack{want};
    while (!stack.empty()) {
      const Node* n = stack.back();
      stack.pop_back();
      seen.insert(n->op);
      for (int a = 0; a < n->nargs; ++a) stack.push_back(n->args[a]);
    }
  }
  EXPECT_EQ(cases, 3000);
  // Every operator the syntax can spell occurred (tables have no syntax).
  for (int o = 0; o <= static_cast<int>(Op::kSmooth); ++o) {
    const Op op = static_cast<Op>(o);
    if (op == Op::kTable1D || op == Op::kTable1DSlope || op == Op::kTable2D || op == Op::kTable2DDu1 ||
        op == Op::kTable2DDu2)
      continue;
    EXPECT_TRUE(seen.count(op)) << "no '" << OpName(op) << "' in any round-trip case";
  }
}

TEST(SymRoundTrip, EquationsRoundTrip) {
  Context ctx;
  const NameResolver resolve = ResolverFor(ctx);
  RandomExpr gen(ctx, 99);
  for (int i = 0; i < 300; ++i) {
    const Expr l = gen.Build(4), r = gen.Build(4);
    const Equation eq{ctx.Lift(l), ctx.Lift(r)};
    const std::string text = ToString(eq);
    const Equation back = ParseEquation(ctx, text, resolve);
    EXPECT_EQ(back.lhs, eq.lhs) << text;
    EXPECT_EQ(back.rhs, eq.rhs) << text;
  }
}

TEST(SymRoundTrip, PrinterSpellings) {
  // Fixed cases where the parentheses matter; each also round-trips.
  Context ctx;
  const NameResolver resolve = ResolverFor(ctx);
  const Expr x = ctx.Variable("x"), y = ctx.Variable("y"), z = ctx.Variable("z");
  const std::pair<Expr, const char*> cases[] = {
      {-2 * x, "-2*x"},
      {y - (-2 * x), "y-(-2*x)"},
      {y + (-2 * x), "y+(-2*x)"},
      {x / -2, "x/(-2)"},
      {pow(x, Expr(-2)), "x^(-2)"},
      {pow(ctx.Constant(-2), x), "(-2)^x"},
      {-pow(x, Expr(2)), "-x^2"},
      {pow(-x, Expr(2)), "(-x)^2"},
      {-(x * y), "-(x*y)"},
      {pow(pow(x, y), z), "(x^y)^z"},
      {pow(x, pow(y, z)), "x^y^z"},
      {x - (y - z), "x-(y-z)"},
      {x / (y * z), "x/(y*z)"},
      {x * y / z, "x*y/z"},
      {Expr(-2) + x, "-2+x"},
      {x < -2, "x < -2"},
      {(x < y) < z, "(x < y) < z"},
      {And(x < y, Or(y < z, x > 0)), "x < y and (y < z or x > 0)"},
      {Or(And(x < y, y < z), x > 0), "x < y and y < z or x > 0"},
      {Not(And(x < y, y < z)), "not (x < y and y < z)"},
      {And(Not(x < y), y < z), "not x < y and y < z"},
      {(x > 0) + 1, "1+(x > 0)"},
      {IfThenElse(x > 0, Expr(1), IfThenElse(y > 0, Expr(2), Expr(3))),
       "if x > 0 then 1 elseif y > 0 then 2 else 3"},
      {IfThenElse(x > 0, IfThenElse(y > 0, Expr(1), Expr(2)), Expr(3)),
       "if x > 0 then (if y > 0 then 1 else 2) else 3"},
      {1 + IfThenElse(x > 0, x, y), "1+(if x > 0 then x else y)"},
      {Smooth(1, x * y), "smooth(1, x*y)"},
      {der(der(x)), "der(der(x))"},
      {ctx.Constant(1e-5) * x, "1e-05*x"},
  };
  for (const auto& [e, text] : cases) {
    EXPECT_EQ(ToString(e), text);
    EXPECT_EQ(ParseExpression(ctx, text, resolve).node(), ctx.Lift(e)) << text;
  }
}

}  // namespace
}  // namespace netdae::sym
