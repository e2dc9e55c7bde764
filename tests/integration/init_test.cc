// tests/integration/init_test.cc: the initial system: steady-state initialization from an initial
// equation, the Dynasty passes, and the report of a failed initialization.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/flatten/parameters.h"
#include "solver/run/initializer.h"
#include "tests/integration/pipeline_util.h"
#include "tools/netdae/session.h"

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

// A netlist from tests/data/models/, loaded, sorted and compiled.
struct NetlistModel {
  cli::Session s;
  explicit NetlistModel(const std::string& name) {
    static const cli::Library lib = cli::Library::Load();
    s = cli::OpenSession(lib, std::string(NETDAE_SOURCE_DIR) + "/tests/data/models/" + name, {}, true);
  }
  int Row(const std::string& unknown) const {
    const auto& names = s.compiled->unknown_names();
    for (size_t i = 0; i < names.size(); ++i)
      if (names[i] == unknown) return static_cast<int>(i);
    ADD_FAILURE() << "no unknown " << unknown;
    return 0;
  }
  run::RunOptions Options() const { return cli::RunOptionsOf(s.loaded.experiment); }
  run::InitReport Init() const { return run::Initialize(s.compiled, s.loaded.parameter_values, Options()); }
  run::RunResult Run(run::MemorySink& sink) const {
    return run::Simulate(s.compiled, s.loaded.parameter_values, Options(), sink);
  }
};

// Engine -> crank -> engaged clutch -> gear (2) -> shaft -> load, crank.w = 800 and load.w = 400
// fixed: consistent with the gear, so the clutch starts stuck. Its discrete variables start at
// mode = 3 (unknown) and locked = false; initialized with those values the clutch equations are
// the sliding ones, in which the path variable sa appears nowhere the fixed starts leave free, and
// the Newton matrix was singular (KIN_LSETUP_FAIL). The discrete equations hold at initialization:
// evaluated first, they give locked = true.
TEST(Init, EngagedClutchWithConsistentFixedSpeedsStartsStuck) {
  NetlistModel m("engaged_clutch.json");
  const run::InitReport rep = run::Initialize(m.s.compiled, m.s.loaded.parameter_values, m.Options());
  ASSERT_TRUE(rep.ok) << rep.Format();
  ASSERT_FALSE(rep.passes.empty());
  EXPECT_EQ(rep.passes[0].name, "full");
  EXPECT_TRUE(rep.passes[0].converged) << rep.Format();
  EXPECT_NEAR(rep.y[m.Row("crank.w")], 800.0, 1e-9);
  EXPECT_NEAR(rep.y[m.Row("load.w")], 400.0, 1e-9);
  EXPECT_NEAR(rep.y[m.Row("clutch.w_rel")], 0.0, 1e-9);
  EXPECT_NEAR(rep.yp[m.Row("clutch.w_rel")], 0.0, 1e-9);  // stuck: a_rel = 0
  // The clutch torque (sa when stuck) is the shaft's, here 0 (no twist, no relative speed), so the
  // engine's 40 N*m all accelerate the crank: 40/0.02.
  EXPECT_NEAR(rep.y[m.Row("clutch.sa")], 0.0, 1e-6);
  EXPECT_NEAR(rep.yp[m.Row("crank.w")], 2000.0, 1e-6);
  EXPECT_NEAR(rep.yp[m.Row("load.w")], 0.0, 1e-6);

  // It stays stuck (the torque stays below its 200 N*m capacity): crank and load turn together.
  run::MemorySink sink;
  const run::RunResult r = run::Simulate(m.s.compiled, m.s.loaded.parameter_values, m.Options(), sink);
  ASSERT_TRUE(r.ok) << r.message;
  const auto w_rel = sink.Column("clutch.w_rel"), tau = sink.Column("clutch.tau"), shaft = sink.Column("shaft.tau");
  const auto mode = sink.Column("clutch.mode");
  for (size_t i = 0; i < w_rel.size(); ++i) {
    EXPECT_NEAR(w_rel[i], 0.0, 1e-9) << sink.times()[i];
    EXPECT_EQ(mode[i], 0.0) << sink.times()[i];
    EXPECT_LT(std::fabs(tau[i]), 200.0);
    // Through the massless gear (ratio 2) the shaft carries twice the clutch torque.
    EXPECT_NEAR(2.0 * tau[i], shaft[i], 1e-6 * (1 + std::fabs(shaft[i]))) << sink.times()[i];
  }
}

// The full KINSOL solve fails where Dynasty's passes succeed: der(x) is implicit
// (der(x) + der(x)^3 = 2) and the initial equation x*der(x) = 6 fixes x only once der(x) is
// known. From the guess der(x) = 0 the whole system's Newton matrix has a zero column for x; pass 1
// solves for der(x) = 1 alone, and pass 2 then finds x = 6.
TEST(Init, DynastyPassesSucceedWhereTheFullSolveFails) {
  NetlistModel m("implicit_derivative_init.json");
  const run::InitReport rep = run::Initialize(m.s.compiled, m.s.loaded.parameter_values, m.Options());
  ASSERT_TRUE(rep.ok) << rep.Format();
  ASSERT_EQ(rep.passes.size(), 5u) << rep.Format();
  EXPECT_EQ(rep.passes[0].name, "full");
  EXPECT_FALSE(rep.passes[0].converged);
  EXPECT_EQ(rep.passes[0].flag, "KIN_LSETUP_FAIL");
  EXPECT_EQ(rep.passes[1].name, "pass 1 (equations with only derivative unknowns)");
  EXPECT_TRUE(rep.passes[1].converged);
  EXPECT_EQ(rep.passes[1].unknowns, std::vector<std::string>{"der(e.x)"});
  EXPECT_EQ(rep.passes[2].name, "pass 2 (+ equations with derivative and integrated unknowns)");
  EXPECT_TRUE(rep.passes[2].converged);
  EXPECT_TRUE(rep.passes[4].converged);
  EXPECT_NEAR(rep.y[m.Row("e.x")], 6.0, 1e-9);
  EXPECT_NEAR(rep.yp[m.Row("e.x")], 1.0, 1e-9);
  // The --trace text says so, pass by pass.
  const std::string trace = rep.Format();
  EXPECT_NE(trace.find("initialization full: 2 equations, 2 unknowns"), std::string::npos) << trace;
  EXPECT_NE(trace.find("(not converged: KIN_LSETUP_FAIL)"), std::string::npos) << trace;
  EXPECT_NE(trace.find("initialization pass 1 (equations with only derivative unknowns): 1 equations, 1 unknowns"),
            std::string::npos)
      << trace;
  EXPECT_EQ(trace.find("homotopy"), std::string::npos) << trace;
  EXPECT_EQ(trace.find("initialization failed"), std::string::npos) << trace;
  // And the run goes on from there: x = 6 + t.
  run::MemorySink sink;
  const run::RunResult r = run::Simulate(m.s.compiled, m.s.loaded.parameter_values, m.Options(), sink);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_NEAR(sink.Column("e.x").back(), 7.0, 1e-6);
}

// A clutch released from the start (f_normalized = 0) between inertias at different fixed speeds:
// free mode, zero torque, both speeds constant.
TEST(Init, ReleasedClutchBetweenDifferentSpeedsStartsFree) {
  NetlistModel m("released_clutch.json");
  const run::InitReport rep = run::Initialize(m.s.compiled, m.s.loaded.parameter_values, m.Options());
  ASSERT_TRUE(rep.ok) << rep.Format();
  EXPECT_NEAR(rep.y[m.Row("J1.w")], 100.0, 1e-12);
  EXPECT_NEAR(rep.y[m.Row("J2.w")], 0.0, 1e-12);
  EXPECT_NEAR(rep.yp[m.Row("J1.w")], 0.0, 1e-12);
  EXPECT_NEAR(rep.yp[m.Row("J2.w")], 0.0, 1e-12);
  run::MemorySink sink;
  const run::RunResult r = run::Simulate(m.s.compiled, m.s.loaded.parameter_values, m.Options(), sink);
  ASSERT_TRUE(r.ok) << r.message;
  const auto w1 = sink.Column("J1.w"), w2 = sink.Column("J2.w"), tau = sink.Column("clutch.tau");
  const auto mode = sink.Column("clutch.mode");
  for (size_t i = 0; i < w1.size(); ++i) {
    EXPECT_NEAR(w1[i], 100.0, 1e-9) << sink.times()[i];
    EXPECT_NEAR(w2[i], 0.0, 1e-9) << sink.times()[i];
    EXPECT_EQ(tau[i], 0.0) << sink.times()[i];
    EXPECT_EQ(mode[i], 2.0) << sink.times()[i];  // free
  }
}

// The ASV Powerplant declutched (models/asv, `--set pp.engage=0`): free, the clutch's equations
// leave its driven side's acceleration to that side; with the gear input massless (a massless
// flange between the clutch and the coupling spring-damper) nothing gave it, and the Newton matrix
// was singular in every pass (KIN_LSETUP_FAIL). The Powerplant has the driven plate's inertia now.
// The governor sees w_fw = w_ref, so the engine gives T_0/i_ef = 10 N*m to J_e = 0.02 kg*m^2 alone.
TEST(Init, DeclutchedAsvPowerplantInitializesAndRunsTheCrankUpAlone) {
  NetlistModel m("released_powerplant.json");
  const run::InitReport rep = m.Init();
  ASSERT_TRUE(rep.ok) << rep.Format();
  ASSERT_FALSE(rep.passes.empty());
  EXPECT_TRUE(rep.passes[0].converged) << rep.Format();
  EXPECT_NEAR(rep.yp[m.Row("pp.crank.w")], 500.0, 1e-9);
  EXPECT_NEAR(rep.yp[m.Row("fw.w")], 0.0, 1e-9);
  run::MemorySink sink;
  const run::RunResult r = m.Run(sink);
  ASSERT_TRUE(r.ok) << r.message;
  const auto crank = sink.Column("pp.crank.w"), fw = sink.Column("fw.w"), tau = sink.Column("pp.clutch.tau");
  const auto mode = sink.Column("pp.clutch.mode");
  ASSERT_EQ(sink.times().size(), 9u);
  for (size_t i = 0; i < crank.size(); ++i) {
    const double t = sink.times()[i];
    EXPECT_NEAR(crank[i], 800.0 + 500.0 * t, 1e-6) << t;
    EXPECT_NEAR(fw[i], 400.0, 1e-9) << t;
    EXPECT_EQ(tau[i], 0.0) << t;
    EXPECT_EQ(mode[i], 2.0) << t;  // free
  }
}

// Rigidly joined inertias share one speed: two fixed starts on it over-determine the initial
// system by one row. Consistent, the run goes on and the report says which start follows from which
// (a warning that `netdae init` and `netdae run` can show); conflicting, initialization fails.
TEST(Init, ConsistentRedundantFixedStartsAreAcceptedWithAWarning) {
  NetlistModel m("redundant_starts.json");
  const run::InitReport rep = run::Initialize(m.s.compiled, m.s.loaded.parameter_values, m.Options());
  ASSERT_TRUE(rep.ok) << rep.Format();
  EXPECT_NEAR(rep.y[m.Row("J1.w")], 10.0, 1e-12);
  const std::string expected =
      "redundant initial conditions: 'J2.w = 10 (fixed start of J2.w)' (component 'J2') follows from "
      "'J1.w = 10 (fixed start of J1.w)' (component 'J1'); it is consistent and ignored";
  EXPECT_NE(std::find(rep.warnings.begin(), rep.warnings.end(), expected), rep.warnings.end()) << rep.Format();
  EXPECT_NE(rep.Format().find("warning: " + expected), std::string::npos) << rep.Format();
  run::MemorySink sink;
  const run::RunResult r = run::Simulate(m.s.compiled, m.s.loaded.parameter_values, m.Options(), sink);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_NE(std::find(r.init_warnings.begin(), r.init_warnings.end(), expected), r.init_warnings.end());
}

TEST(Init, ConflictingFixedStartsStillFail) {
  NetlistModel m("conflicting_starts.json");
  const run::InitReport rep = run::Initialize(m.s.compiled, m.s.loaded.parameter_values, m.Options());
  EXPECT_FALSE(rep.ok);
  EXPECT_NE(rep.failure.find("over-determined initial conditions: 'J2.w = 0 (fixed start of J2.w)' (component "
                             "'J2') contradicts 'J1.w = 10 (fixed start of J1.w)' (component 'J1')"),
            std::string::npos)
      << rep.Format();
}

}  // namespace
}  // namespace netdae::testing
