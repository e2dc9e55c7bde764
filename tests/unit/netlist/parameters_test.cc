// tests/unit/netlist/parameters_test.cc: flatten::EvaluateParameters (dependency order, cycles,
// non-finite values) and CheckParameterRanges on hand-built flat systems.
#include "core/flatten/parameters.h"

#include <gtest/gtest.h>

namespace netdae::flatten {
namespace {

// A flat system whose parameters are p0..p(n-1) with the given bindings.
struct Params {
  FlatSystem flat;
  explicit Params(int n) {
    flat.ctx = std::make_shared<sym::Context>();
    for (int i = 0; i < n; ++i) {
      flat.ctx->Parameter("p" + std::to_string(i));
      flat.parameters.push_back({});
      flat.parameters.back().name = "p" + std::to_string(i);
    }
  }
  sym::Expr P(int i) const { return flat.ctx->ParameterExpr(i); }
  void Bind(int i, sym::Expr e) { flat.parameters[i].binding = e; }
};

TEST(NetlistParameters, EvaluatesInDependencyOrder) {
  Params s(4);
  s.Bind(0, s.P(1) * 2.0);             // p0 = 2*p1
  s.Bind(1, s.P(3) + s.P(2));          // p1 = p3 + p2
  s.Bind(2, sym::Expr(1.5));           // constant
  s.Bind(3, sym::sqrt(s.P(2) * 6.0));  // p3 = sqrt(9) = 3
  const std::vector<double> v = EvaluateParameters(s.flat);
  EXPECT_DOUBLE_EQ(v[2], 1.5);
  EXPECT_DOUBLE_EQ(v[3], 3.0);
  EXPECT_DOUBLE_EQ(v[1], 4.5);
  EXPECT_DOUBLE_EQ(v[0], 9.0);
}

TEST(NetlistParameters, LongChainsDoNotOverflowTheStack) {
  const int n = 100000;
  Params s(n);
  s.Bind(n - 1, sym::Expr(1.0));
  for (int i = 0; i + 1 < n; ++i) s.Bind(i, s.P(i + 1) + 1.0);
  const std::vector<double> v = EvaluateParameters(s.flat);
  EXPECT_DOUBLE_EQ(v[0], n);
}

TEST(NetlistParameters, ACycleNamesItsMembers) {
  Params s(4);
  s.Bind(0, s.P(1));
  s.Bind(1, s.P(2) * 2.0);
  s.Bind(2, s.P(3) + s.P(1));
  s.Bind(3, sym::Expr(1.0));
  s.flat.parameters[1].where = Location{"m.json", "/parameters/p1", 3, 9};
  try {
    EvaluateParameters(s.flat);
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "m.json:3:9: /parameters/p1: parameters depend on each other in a cycle: p1 -> p2 -> p1");
  }
}

TEST(NetlistParameters, NonFiniteValuesAreErrors) {
  Params s(2);
  s.Bind(0, sym::Expr(-1.0));
  s.Bind(1, sym::sqrt(s.P(0)));
  try {
    EvaluateParameters(s.flat);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.message(), "parameter 'p1' evaluates to nan, not a finite number");
  }
}

TEST(NetlistParameters, RangesNameTheParameterAndValue) {
  Params s(2);
  s.flat.parameters[1].name = "J1.J";
  s.flat.parameters[1].component = "J1";
  s.flat.parameters[1].range = model::Positive();
  s.flat.parameters[1].where = Location{"m.json", "/components/J1/params/J", 5, 30};
  s.flat.equations.push_back({sym::Equation{}, model::EquationOrigin{"J1", "rotational.Inertia", 0, ""}, false});
  s.flat.parameters[0].range = model::Between(0, 1);
  CheckParameterRanges(s.flat, {0.5, 2.0});
  try {
    CheckParameterRanges(s.flat, {0.5, -1.0});
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(
        e.what(),
        "m.json:5:30: /components/J1/params/J: parameter 'J' of 'J1' (rotational.Inertia) must be > 0, got -1");
  }
  try {
    CheckParameterRanges(s.flat, {1.5, 1.0});
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.message(), "parameter 'p0' must be in [0, 1], got 1.5");
  }
}

}  // namespace
}  // namespace netdae::flatten
