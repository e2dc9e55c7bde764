// tests/integration/index_reduction_test.cc: models whose index exceeds one because of where their
// boundary conditions sit, simulated without help from the user: a slider crank written as netlist
// equations with a Lagrange multiplier (index 3), and a hydraulic cylinder whose rod position is
// prescribed (its chamber flows need the derivative of the position signal).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/netlist/loader.h"
#include "solver/compile/compiled_model.h"
#include "solver/run/simulator.h"
#include "solver/structure/sorter.h"
#include "tests/integration/pipeline_util.h"
#include "tests/unit/netlist/netlist_test_util.h"

namespace netdae::testing {
namespace {

// Crank (inertia J, angle th) of radius r, connecting rod of length l, slider (mass m, position x)
// on the x axis; the rod is the constraint g = (x - r cos th)^2 + (r sin th)^2 - l^2 = 0 with
// multiplier lam. A constant torque T drives the crank from rest, nothing dissipates, so
// J w^2/2 + m v^2/2 = T (th - th0) exactly.
constexpr const char* kSliderCrank = R"json({
  "netdae": 1,
  "name": "slider crank, index 3",
  "parameters": {"J": "0.02 kg*m^2", "m": "1.5 kg", "r": "0.1 m", "l": "0.3 m", "T": "2 N*m"},
  "components": {
    "sc": {
      "type": "Equations",
      "variables": {
        "th": {"unit": "rad", "start": 0.3}, "w": {"unit": "rad/s", "start": 0},
        "x": {"unit": "m", "start": 0.39, "fixed": false}, "v": {"unit": "m/s", "start": 0, "fixed": false},
        "lam": {"unit": "N/m"}
      },
      "equations": [
        "der(th) = w",
        "der(x) = v",
        "J*der(w) = T - lam*2*r*x*sin(th)",
        "m*der(v) = -lam*2*(x - r*cos(th))",
        "(x - r*cos(th))^2 + (r*sin(th))^2 = l^2"
      ]
    }
  },
  "experiment": {"stop": 1.0, "interval": 0.005, "rtol": 1e-9, "atol": 1e-11},
  "outputs": ["sc.th", "sc.w", "sc.x", "sc.v", "sc.lam"]
})json";

TEST(IndexReduction, SliderCrankWithALagrangeMultiplierKeepsItsRodLengthAndItsEnergy) {
  netlist::LoadedModel m = netlist::LoadModelFromString(kSliderCrank, "slider_crank.json", netlist::testing::Library(),
                                                        netlist::testing::Units());
  const structure::Schedule s = structure::Sort(m.flat);
  // The constraint is differentiated twice and the two kinematic equations once each; two states
  // remain (one degree of freedom: an angle and its speed).
  EXPECT_EQ(s.stats.differentiations, 4);
  EXPECT_EQ(s.num_states, 2);
  const auto compiled = compile::CompiledModel::Compile(m.flat, s, m.outputs);
  run::RunOptions o;
  o.stop = 1.0;
  o.interval = 0.005;
  o.rtol = 1e-9;
  o.atol = 1e-11;
  run::MemorySink sink;
  const run::RunResult r = run::Simulate(compiled, m.parameter_values, o, sink);
  ASSERT_TRUE(r.ok) << r.message;
  const double J = 0.02, mass = 1.5, rc = 0.1, l = 0.3, T = 2.0, th0 = 0.3;
  const auto th = sink.Column("sc.th"), w = sink.Column("sc.w"), x = sink.Column("sc.x"), v = sink.Column("sc.v");
  // Initialization put the slider on the rod's circle, on the far side.
  EXPECT_NEAR(x[0], rc * std::cos(th0) + std::sqrt(l * l - std::pow(rc * std::sin(th0), 2)), 1e-9);
  for (size_t i = 0; i < th.size(); ++i) {
    EXPECT_NEAR(std::pow(x[i] - rc * std::cos(th[i]), 2) + std::pow(rc * std::sin(th[i]), 2), l * l, 1e-8) << i;
    const double energy = 0.5 * J * w[i] * w[i] + 0.5 * mass * v[i] * v[i];
    EXPECT_NEAR(energy, T * (th[i] - th0), 1e-6 * std::max(1.0, T * (th[i] - th0))) << i;
  }
  // It turned through more than a revolution: the dead centres did not stop it.
  EXPECT_GT(th.back() - th0, 2 * M_PI);
}

// A symmetric cylinder with both ports closed, its rod moved by x(t) = x0 + a sin(2 pi f t): each
// chamber's oil is compressed by the rod alone, V dp/dt = -beta A dx/dt for chamber A, so
// p_A = p0 - beta ln((V0 + A x)/(V0 + A x0)) and p_B = p0 - beta ln((V0 + A (s - x))/(V0 + A (s - x0))).
TEST(IndexReduction, CylinderWithPrescribedRodPositionCompressesItsChambersExactly) {
  Pipeline p;
  p.Add("cyl", "hydraulic.DoubleActingCylinder");
  p.Add("case", "translational.Fixed");
  p.Add("rod", "translational.Position", {{"exact", true}});
  p.Add("x0", "signal.Constant");
  p.Add("wave", "signal.Sine");
  p.Add("sum", "signal.Add");
  p.Set("x0.k", 0.15);
  p.Set("wave.amplitude", 0.05);
  p.Set("wave.f", 2.0);
  p.Connect({"x0.y", "sum.u1"});
  p.Connect({"wave.y", "sum.u2"});
  p.Connect({"sum.y", "rod.s_ref"});
  p.Connect({"rod.flange", "cyl.flange_b"});
  p.Connect({"case.flange", "cyl.flange_a"});
  p.Start("cyl.p_A", 5e6);
  p.Start("cyl.p_B", 5e6);
  p.Build({"cyl.x", "cyl.p_A", "cyl.p_B", "cyl.v"});
  EXPECT_GE(p.schedule.stats.differentiations, 1);
  EXPECT_EQ(p.compiled->NumStates(), 2);  // the two chamber pressures; the rod is prescribed
  run::RunOptions o;
  o.stop = 1.0;
  o.interval = 0.01;
  o.rtol = 1e-10;
  o.atol = 1e-6;
  run::MemorySink sink;
  const run::RunResult r = p.Run(o, sink);
  ASSERT_TRUE(r.ok) << r.message;
  const double A = 2e-3, V0 = 5e-4, beta = 1.5e9, stroke = 0.33, xs = 0.15;
  const auto t = sink.times();
  const auto x = sink.Column("cyl.x"), pa = sink.Column("cyl.p_A"), pb = sink.Column("cyl.p_B"), v = sink.Column("cyl.v");
  for (size_t i = 0; i < t.size(); ++i) {
    EXPECT_NEAR(x[i], xs + 0.05 * std::sin(2 * M_PI * 2.0 * t[i]), 1e-12) << t[i];
    EXPECT_NEAR(v[i], 0.05 * 2 * M_PI * 2.0 * std::cos(2 * M_PI * 2.0 * t[i]), 1e-9) << t[i];
    const double pa_exact = 5e6 - beta * std::log((V0 + A * x[i]) / (V0 + A * xs));
    const double pb_exact = 5e6 - beta * std::log((V0 + A * (stroke - x[i])) / (V0 + A * (stroke - xs)));
    EXPECT_NEAR(pa[i], pa_exact, 1e-5 * (std::fabs(pa_exact) + 5e6)) << t[i];
    EXPECT_NEAR(pb[i], pb_exact, 1e-5 * (std::fabs(pb_exact) + 5e6)) << t[i];
  }
}

}  // namespace
}  // namespace netdae::testing
