// tests/unit/sym/differentiate_test.cc: partial and time derivatives checked against finite
// differences on randomly built expressions, derivatives through der(), table look-up slopes, and a
// 10^5-term expression that must not overflow the stack.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "core/sym/expr.h"
#include "core/sym/table.h"

namespace netdae::sym {
namespace {

// Builds random smooth-where-evaluated expressions over x, y, z (and optionally time). Every kink
// or singularity it introduces (abs, min, max, if, a divisor, a negative power) adds a guard: an
// expression that must stay clear of zero across the finite-difference stencil.
class RandomSmoothExpr {
 public:
  RandomSmoothExpr(Context& ctx, uint64_t seed, bool with_time)
      : ctx_(ctx), rng_(seed), with_time_(with_time) {
    vars_ = {ctx.Variable("x"), ctx.Variable("y"), ctx.Variable("z")};
    param_ = ctx.Parameter("p");
  }

  Expr Build(int depth, std::vector<Expr>& guards) {
    if (depth == 0 || Uniform() < 0.15) return Leaf();
    const int d = depth - 1;
    switch (Pick(24)) {
      case 0: return Build(d, guards) + Build(d, guards);
      case 1: return Build(d, guards) - Build(d, guards);
      case 2:
      case 3: return Build(d, guards) * Build(d, guards);
      case 4: {
        const Expr den = Build(d, guards);
        guards.push_back(den);
        return Build(d, guards) / den;
      }
      case 5: {
        static constexpr int kPowers[] = {2, 3, -1, -2};
        const int k = kPowers[Pick(4)];
        const Expr base = Build(d, guards);
        if (k < 0) guards.push_back(base);
        return pow(base, Expr(k));
      }
      case 6: {  // non-constant exponent on a positive base
        const Expr u = Build(d, guards);
        return pow(u * u + 1, 0.5 * tanh(Build(d, guards)));
      }
      case 7: return -Build(d, guards);
      case 8: return sin(Build(d, guards));
      case 9: return cos(Build(d, guards));
      case 10: return exp(0.5 * tanh(Build(d, guards)) + Build(d, guards) * 0.1);
      case 11: {
        const Expr u = Build(d, guards);
        return log(u * u + 1);
      }
      case 12: {
        const Expr u = Build(d, guards);
        return sqrt(u * u + 1);
      }
      case 13: return tanh(Build(d, guards));
      case 14: return atan(Build(d, guards));
      case 15: {
        const Expr u = Build(d, guards);
        guards.push_back(u);
        return abs(u);
      }
      case 16:
      case 17: {
        const Expr u = Build(d, guards), v = Build(d, guards);
        guards.push_back(u - v);
        return Pick(2) ? min(u, v) : max(u, v);
      }
      case 18: {
        const Expr u = Build(d, guards), v = Build(d, guards);
        guards.push_back(u - v);
        return IfThenElse(u < v, Build(d, guards), Build(d, guards));
      }
      case 19: {
        const Expr u = Build(d, guards), v = Build(d, guards);
        guards.push_back(u * u + v * v);
        return atan2(u, v);
      }
      case 20: return asin(0.9 * tanh(Build(d, guards)));
      case 21: return acos(0.9 * tanh(Build(d, guards)));
      case 22: return Pick(2) ? sinh(0.5 * tanh(Build(d, guards))) : cosh(atan(Build(d, guards)));
      default: {
        const Expr u = Build(d, guards);
        return Pick(2) ? log10(u * u + 2) : tan(0.7 * tanh(u));
      }
    }
  }

  const std::vector<Expr>& vars() const { return vars_; }
  double Uniform() { return std::uniform_real_distribution<double>(0.0, 1.0)(rng_); }
  double Uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }

 private:
  int Pick(int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng_); }

  Expr Leaf() {
    const int k = Pick(with_time_ ? 10 : 9);
    if (k < 6) return vars_[k % 3];
    if (k == 6) return param_;
    if (k == 9) return ctx_.Time();
    return Expr(std::round(Uniform(-3, 3) * 4) / 4);  // quarter steps: exact, sometimes 0 or 1
  }

  Context& ctx_;
  std::mt19937_64 rng_;
  bool with_time_;
  std::vector<Expr> vars_;
  Expr param_;
};

// Leaf values of a point: x, y, z, their der() and the parameter p.
struct Point {
  double v[3];
  double dv[3];
  double p = 0.7;
  double time = 0.3;
  EvalEnv Env() const {
    EvalEnv env;
    env.leaf = [this](const Node* n) {
      if (n->op == Op::kVar) return v[n->index];
      if (n->op == Op::kParam) return p;
      if (n->op == Op::kDer && n->args[0]->op == Op::kVar) return dv[n->args[0]->index];
      ADD_FAILURE() << "no value for " << ToString(Expr(n));
      return 0.0;
    };
    env.time = time;
    return env;
  }
};

// Richardson-extrapolated central difference of g(s) at s = 0; NaN when two step sizes disagree (the
// numerics, not the symbolic derivative, are then in doubt).
template <class G>
double Fd(const G& g, double h) {
  auto central = [&](double hh) { return (g(hh) - g(-hh)) / (2 * hh); };
  const double d1 = central(h), d2 = central(h / 2), d4 = central(h / 4);
  const double r1 = (4 * d2 - d1) / 3, r2 = (4 * d4 - d2) / 3;
  if (!(std::abs(r1 - r2) <= 1e-7 * (1 + std::abs(r2)))) return NAN;
  return r2;
}

// True if every guard keeps its sign and stays clear of zero over g's stencil [-h, h].
template <class PointAt>
bool GuardsHold(const std::vector<Expr>& guards, const PointAt& at, double h) {
  for (const Expr& g : guards) {
    const double g0 = Evaluate(g, at(0.0).Env());
    if (!(std::abs(g0) > 1e-2)) return false;
    for (double s : {-h, h}) {
      const double gs = Evaluate(g, at(s).Env());
      if (!(gs * g0 > 0)) return false;
    }
  }
  return true;
}

constexpr double kStep = 1e-3;

TEST(SymDifferentiate, RandomExpressionsMatchFiniteDifferences) {
  int checked = 0, skipped = 0;
  for (uint64_t seed = 1; seed <= 400; ++seed) {
    Context ctx;
    RandomSmoothExpr gen(ctx, seed, /*with_time=*/false);
    std::vector<Expr> guards;
    const Expr e = gen.Build(5, guards);
    Expr grad[3];
    for (int i = 0; i < 3; ++i) grad[i] = Differentiate(e, gen.vars()[i]);
    for (int attempt = 0; attempt < 4; ++attempt) {
      Point pt;
      for (double& v : pt.v) v = gen.Uniform(-2, 2);
      for (int i = 0; i < 3; ++i) {
        auto at = [&](double s) {
          Point q = pt;
          q.v[i] += s;
          return q;
        };
        const double f0 = Evaluate(e, pt.Env());
        if (!std::isfinite(f0) || std::abs(f0) > 1e6 || !GuardsHold(guards, at, kStep)) {
          ++skipped;
          continue;
        }
        const double fd = Fd([&](double s) { return Evaluate(e, at(s).Env()); }, kStep);
        const double ad = Evaluate(grad[i], pt.Env());
        if (!std::isfinite(fd)) {
          ++skipped;
          continue;
        }
        ++checked;
        EXPECT_NEAR(ad, fd, 1e-6 * std::max(1.0, std::abs(fd)))
            << "seed " << seed << ", d/d" << ToString(gen.vars()[i]) << " of " << ToString(e) << "\n  at x="
            << pt.v[0] << " y=" << pt.v[1] << " z=" << pt.v[2] << "\n  derivative " << ToString(grad[i]);
      }
    }
  }
  // Most cases must be checkable, or the generator is testing nothing.
  RecordProperty("checked", checked);
  RecordProperty("skipped", skipped);
  EXPECT_GT(checked, 3000);
  EXPECT_LT(skipped, checked / 5) << checked << " checked";
}

TEST(SymDifferentiate, RandomTimeDerivativesMatchFiniteDifferencesAlongAPath) {
  // Along x_i(t) = x_i + dx_i (t - t0), d/dt e(x(t), t) must equal TimeDerivative(e) with der(x_i) = dx_i.
  int checked = 0, skipped = 0;
  for (uint64_t seed = 1000; seed < 1300; ++seed) {
    Context ctx;
    RandomSmoothExpr gen(ctx, seed, /*with_time=*/true);
    std::vector<Expr> guards;
    const Expr e = gen.Build(5, guards);
    const Expr de = TimeDerivative(e);
    Point pt;
    for (double& v : pt.v) v = gen.Uniform(-2, 2);
    for (double& v : pt.dv) v = gen.Uniform(-1, 1);
    auto at = [&](double s) {
      Point q = pt;
      for (int i = 0; i < 3; ++i) q.v[i] += pt.dv[i] * s;
      q.time += s;
      return q;
    };
    const double f0 = Evaluate(e, pt.Env());
    if (!std::isfinite(f0) || std::abs(f0) > 1e6 || !GuardsHold(guards, at, kStep)) {
      ++skipped;
      continue;
    }
    const double fd = Fd([&](double s) { return Evaluate(e, at(s).Env()); }, kStep);
    if (!std::isfinite(fd)) {
      ++skipped;
      continue;
    }
    ++checked;
    EXPECT_NEAR(Evaluate(de, pt.Env()), fd, 1e-6 * std::max(1.0, std::abs(fd)))
        << "seed " << seed << ": d/dt " << ToString(e) << "\n  = " << ToString(de);
  }
  RecordProperty("checked", checked);
  RecordProperty("skipped", skipped);
  EXPECT_GT(checked, 200);
  EXPECT_LT(skipped, checked / 5) << checked << " checked";
}

TEST(SymDifferentiate, TimeDerivativeRules) {
  Context ctx;
  const Expr x = ctx.Variable("x"), y = ctx.Variable("y"), p = ctx.Parameter("p");
  EXPECT_EQ(TimeDerivative(x * y).node(), (der(x) * y + x * der(y)).node());
  EXPECT_EQ(TimeDerivative(der(x)).node(), der(der(x)).node());
  EXPECT_EQ(TimeDerivative(der(der(x))).node(), der(der(der(x))).node());
  EXPECT_TRUE(TimeDerivative(p).IsConstant(0.0));
  EXPECT_TRUE(TimeDerivative(p * p + 3).IsConstant(0.0));
  EXPECT_TRUE(TimeDerivative(ctx.Time()).IsConstant(1.0));
  EXPECT_EQ(TimeDerivative(p * ctx.Time()).node(), p.node());
  EXPECT_EQ(TimeDerivative(p * x).node(), (p * der(x)).node());
  EXPECT_EQ(TimeDerivative(sin(x)).node(), (cos(x) * der(x)).node());
  // pre(), relations and the initial() flag are piecewise constant.
  EXPECT_TRUE(TimeDerivative(pre(x)).IsConstant(0.0));
  EXPECT_TRUE(TimeDerivative(x > y).IsConstant(0.0));
  EXPECT_TRUE(TimeDerivative(ctx.Initial()).IsConstant(0.0));
  EXPECT_EQ(TimeDerivative(IfThenElse(x > 0, x, y)).node(), IfThenElse(x > 0, der(x), der(y)).node());
  // der() of an expression is its time derivative.
  EXPECT_EQ(der(x * y).node(), TimeDerivative(x * y).node());
}

TEST(SymDifferentiate, PartialDerivativeTreatsDerAsItsOwnUnknown) {
  Context ctx;
  const Expr x = ctx.Variable("x"), y = ctx.Variable("y");
  const Expr e = x * der(x) + y;
  EXPECT_EQ(Differentiate(e, der(x)).node(), x.node());
  EXPECT_EQ(Differentiate(e, x).node(), der(x).node());
  EXPECT_TRUE(Differentiate(pre(x) * y, x).IsConstant(0.0));
  EXPECT_EQ(Differentiate(pre(x) * y, y).node(), pre(x).node());
  EXPECT_TRUE(Differentiate(ctx.Time() * 2, x).IsConstant(0.0));
  EXPECT_TRUE(Differentiate(Expr(3), x).IsConstant(0.0));
}

TEST(SymDifferentiate, MarkersAndPiecewiseConstantFunctions) {
  Context ctx;
  const Expr x = ctx.Variable("x");
  // d(x*x) = 1*x + x*1 = x + x (the builders do not collect like terms).
  EXPECT_EQ(Differentiate(NoEvent(x * x), x).node(), NoEvent(x + x).node());
  EXPECT_EQ(Differentiate(Smooth(2, x * x), x).node(), Smooth(1, x + x).node());
  EXPECT_TRUE(Differentiate(floor(x), x).IsConstant(0.0));
  EXPECT_TRUE(Differentiate(sign(x), x).IsConstant(0.0));
  EXPECT_EQ(Differentiate(abs(x), x).node(), sign(x).node());
}

// ---- tables -------------------------------------------------------------------------------------

class SymTableDerivative : public ::testing::Test {
 protected:
  Context ctx;
  Expr x = ctx.Variable("x");
  Expr y = ctx.Variable("y");
  EvalEnv At(double xv, double yv) {
    EvalEnv env;
    env.leaf = [xv, yv, this](const Node* n) {
      if (n == x.node()) return xv;
      if (n == y.node()) return yv;
      if (n->op == Op::kDer) return n->args[0] == x.node() ? 0.5 : -0.25;
      return 0.0;
    };
    return env;
  }
};

TEST_F(SymTableDerivative, OneDimensionalSlopes) {
  const int held = ctx.AddTable1D({{0, 1, 2.5, 4}, {1, 3, 2, 6}, false});
  const int extrap = ctx.AddTable1D({{0, 1, 2.5, 4}, {1, 3, 2, 6}, true});
  const Expr t = Table1DLookup(ctx, held, x);
  const Expr dt = Differentiate(t, x);
  EXPECT_DOUBLE_EQ(Evaluate(dt, At(0.5, 0)), 2.0);
  EXPECT_DOUBLE_EQ(Evaluate(dt, At(2.0, 0)), -2.0 / 3.0);
  EXPECT_DOUBLE_EQ(Evaluate(dt, At(3.0, 0)), 4.0 / 1.5);
  EXPECT_DOUBLE_EQ(Evaluate(dt, At(5.0, 0)), 0.0);   // held above the range
  EXPECT_DOUBLE_EQ(Evaluate(dt, At(-1.0, 0)), 0.0);  // held below
  const Expr de = Differentiate(Table1DLookup(ctx, extrap, x), x);
  EXPECT_DOUBLE_EQ(Evaluate(de, At(5.0, 0)), 4.0 / 1.5);
  EXPECT_DOUBLE_EQ(Evaluate(de, At(-1.0, 0)), 2.0);
  // The slope of a piecewise-linear table is piecewise constant.
  EXPECT_TRUE(Differentiate(dt, x).IsConstant(0.0));
  // Chain rule through time: d/dt T(x) = T'(x) der(x).
  EXPECT_DOUBLE_EQ(Evaluate(TimeDerivative(t), At(0.5, 0)), 2.0 * 0.5);
}

TEST_F(SymTableDerivative, OneDimensionalCompositionMatchesFiniteDifferences) {
  const int id = ctx.AddTable1D({{0, 1, 2.5, 4}, {1, 3, 2, 6}, false});
  const Expr u = 0.5 * x * x + y;
  const Expr e = Table1DLookup(ctx, id, u) * sin(x);
  const Expr dx = Differentiate(e, x), dy = Differentiate(e, y);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> dist(-1, 3);
  int checked = 0;
  for (int k = 0; k < 200; ++k) {
    const double xv = dist(rng), yv = dist(rng);
    const double uv = 0.5 * xv * xv + yv;
    bool near_break = false;
    for (double b : {0.0, 1.0, 2.5, 4.0}) near_break |= std::abs(uv - b) < 0.05;
    if (near_break) continue;
    const double h = 1e-5;
    const double fdx = (Evaluate(e, At(xv + h, yv)) - Evaluate(e, At(xv - h, yv))) / (2 * h);
    const double fdy = (Evaluate(e, At(xv, yv + h)) - Evaluate(e, At(xv, yv - h))) / (2 * h);
    EXPECT_NEAR(Evaluate(dx, At(xv, yv)), fdx, 1e-6 * std::max(1.0, std::abs(fdx))) << xv << " " << yv;
    EXPECT_NEAR(Evaluate(dy, At(xv, yv)), fdy, 1e-6 * std::max(1.0, std::abs(fdy))) << xv << " " << yv;
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

TEST_F(SymTableDerivative, TwoDimensionalPartialsMatchFiniteDifferences) {
  Context::Table2D t;
  t.u1 = {0, 1, 3};
  t.u2 = {0, 2, 3, 5};
  t.z = {0, 1, 4, 2, /**/ 3, -1, 2, 0, /**/ 1, 5, 2, 7};
  const int id = ctx.AddTable2D(t);
  const Expr e = Table2DLookup(ctx, id, x + y, x * y);
  const Expr dx = Differentiate(e, x), dy = Differentiate(e, y);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> dist(0.1, 2.2);
  int checked = 0;
  for (int k = 0; k < 300; ++k) {
    const double xv = dist(rng), yv = dist(rng);
    const double u1 = xv + yv, u2 = xv * yv;
    bool near_line = false;
    for (double b : t.u1) near_line |= std::abs(u1 - b) < 0.05;
    for (double b : t.u2) near_line |= std::abs(u2 - b) < 0.05;
    if (near_line) continue;
    const double h = 1e-5;
    const double fdx = (Evaluate(e, At(xv + h, yv)) - Evaluate(e, At(xv - h, yv))) / (2 * h);
    const double fdy = (Evaluate(e, At(xv, yv + h)) - Evaluate(e, At(xv, yv - h))) / (2 * h);
    EXPECT_NEAR(Evaluate(dx, At(xv, yv)), fdx, 1e-6 * std::max(1.0, std::abs(fdx))) << xv << " " << yv;
    EXPECT_NEAR(Evaluate(dy, At(xv, yv)), fdy, 1e-6 * std::max(1.0, std::abs(fdy))) << xv << " " << yv;
    ++checked;
  }
  EXPECT_GT(checked, 100);
  // Direct partials of the look-up in its own arguments.
  const Expr direct = Table2DLookup(ctx, id, x, y);
  EXPECT_DOUBLE_EQ(Evaluate(Differentiate(direct, x), At(0.5, 1.0)), Interp2Du1(t, 0.5, 1.0));
  EXPECT_DOUBLE_EQ(Evaluate(Differentiate(direct, y), At(0.5, 1.0)), Interp2Du2(t, 0.5, 1.0));
  EXPECT_DOUBLE_EQ(Interp2Du1(t, 0.5, 1.0), 0.5 * (3 - 0) + 0.5 * (-1 - 1));
}

// ---- scale -----------------------------------------------------------------------------------------

TEST(SymScale, HundredThousandTermSumDifferentiatesWithoutRecursion) {
  Context ctx;
  constexpr int kVars = 1000, kTerms = 100000;
  std::vector<Expr> xs;
  for (int i = 0; i < kVars; ++i) xs.push_back(ctx.Variable("x" + std::to_string(i)));
  Expr sum = 0;
  for (int i = 0; i < kTerms; ++i) sum = sum + Expr(i + 1) * xs[i % kVars];
  // d/dx0 = sum of the coefficients of x0's terms: 1 + 1001 + ... + 99001.
  const Expr d0 = Differentiate(sum, xs[0]);
  ASSERT_TRUE(d0.IsConstant());
  EXPECT_EQ(d0.ConstantValue(), 4950100.0);
  EvalEnv env;
  env.leaf = [](const Node* n) { return n->op == Op::kDer ? 2.0 : 1.0; };
  EXPECT_EQ(Evaluate(sum, env), 0.5 * kTerms * (kTerms + 1.0));
  const Expr dt = TimeDerivative(sum);
  EXPECT_EQ(Evaluate(dt, env), kTerms * (kTerms + 1.0));
  EXPECT_GT(ToString(sum).size(), static_cast<size_t>(kTerms));
}

TEST(SymScale, HundredThousandDeepChainDifferentiatesWithoutRecursion) {
  Context ctx;
  const Expr x = ctx.Variable("x");
  Expr e = x;
  for (int i = 0; i < 100000; ++i) e = sin(e) * 0.5 + x;
  const Expr d = Differentiate(e, x);
  EvalEnv env;
  env.leaf = [](const Node*) { return 0.3; };
  EXPECT_TRUE(std::isfinite(Evaluate(d, env)));
  // Printing is iterative too: 10^5 nested parentheses.
  EXPECT_GT(ToString(e).size(), 100000u);
}

}  // namespace
}  // namespace netdae::sym
