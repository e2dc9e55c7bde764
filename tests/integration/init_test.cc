// tests/integration/init_test.cc: the initial system: steady-state initialization from an initial
// equation, the Dynasty passes, and the report of a failed initialization.
#include <gtest/gtest.h>

#include <cmath>

#include "core/flatten/parameters.h"
#include "solver/run/initializer.h"
#include "tests/integration/pipeline_util.h"

namespace netdae::testing {
namespace {

// A torque T = 20 N*m drives an inertia against a viscous damper d = 4 N*m*s/rad to ground.
// "der(J.w) = 0" asks for the steady state: w = T/d = 5 rad/s.
struct SteadyModel {
  Pipeline p;
  explicit SteadyModel(bool steady) {
    p.Add("J", "rotational.Inertia");
    p.Add("d", "rotational.Damper");
    p.Add("ground", "rotational.Fixed");
    p.Add("T", "rotational.ConstantTorque");
    p.Connect({"T.flange", "J.flange_a"});
    p.Connect({"J.flange_b", "d.flange_a"});
    p.Connect({"d.flange_b", "ground.flange"});
    p.Set("T.tau_constant", 20.0);
    p.Set("d.d", 4.0);
    p.Start("J.phi", 0.0);
    if (!steady) p.Start("J.w", 1.0);
    p.flat = flatten::Flatten(p.ctx, p.root, p.overrides);
    if (steady) {
      const sym::Expr w = p.ctx->FindVariable("J.w");
      p.flat.initial_equations.push_back({sym::der(w) == sym::Expr(0.0), {"", "initial", 0, "der(J.w) = 0"}, false});
    }
    p.schedule = structure::Sort(p.flat);
    p.compiled = compile::CompiledModel::Compile(p.flat, p.schedule, {"J.w"});
  }
  int Row(const std::string& name) const {
    const auto& names = p.compiled->unknown_names();
    for (size_t i = 0; i < names.size(); ++i)
      if (names[i] == name) return static_cast<int>(i);
    return -1;
  }
};

TEST(Init, SteadyStateInitializationFindsTheOperatingPoint) {
  SteadyModel m(true);
  run::RunOptions o;
  const run::InitReport rep = run::Initialize(m.p.compiled, flatten::EvaluateParameters(m.p.flat), o);
  ASSERT_TRUE(rep.ok) << rep.Format();
  const int w = m.Row("J.w");
  ASSERT_GE(w, 0);
  EXPECT_NEAR(rep.y[w], 5.0, 1e-9);
  EXPECT_NEAR(rep.yp[w], 0.0, 1e-9);
}

TEST(Init, DynastyPassesReachTheSameSolution) {
  SteadyModel m(true);
  compile::Instance inst(m.p.compiled, flatten::EvaluateParameters(m.p.flat));
  inst.SetInitial(true);
  run::InitOptions io;
  io.force_passes = true;
  const run::InitReport rep = run::Initialize(inst, io);
  ASSERT_TRUE(rep.ok) << rep.Format();
  ASSERT_EQ(rep.passes.size(), 4u);
  EXPECT_EQ(rep.passes[0].name, "pass 1 (equations with only derivative unknowns)");
  EXPECT_EQ(rep.passes[3].name, "pass 4 (all equations)");
  EXPECT_TRUE(rep.passes[3].converged);
  EXPECT_NEAR(rep.y[m.Row("J.w")], 5.0, 1e-9);
  // The trace lists each pass's equations and unknowns.
  const std::string trace = rep.Format();
  EXPECT_NE(trace.find("der(J.w) = 0 (initial equation)"), std::string::npos) << trace;
}

TEST(Init, FixedStartGivesTheInitialAcceleration) {
  SteadyModel m(false);
  run::RunOptions o;
  const run::InitReport rep = run::Initialize(m.p.compiled, flatten::EvaluateParameters(m.p.flat), o);
  ASSERT_TRUE(rep.ok) << rep.Format();
  // J = 1: dw/dt = T - d*w = 20 - 4 = 16.
  EXPECT_NEAR(rep.yp[m.Row("J.w")], 16.0, 1e-9);
}

}  // namespace
}  // namespace netdae::testing
