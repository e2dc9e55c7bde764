// tests/unit/components/mechanics_simulation_test.cc: mechanical components run through the whole
// pipeline against published references and closed forms: the MSL First example, SimpleGearShift's
// first phase (ring held), a belt drive's natural frequency, a flywheel spin-down and engine fuel.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "tests/integration/pipeline_util.h"

namespace netdae::testing {
namespace {

TEST(MechanicsSimulation, MslFirstMatchesTheReference) {
  // Modelica.Mechanics.Rotational.Examples.First (reference/First.md).
  Pipeline p;
  p.Add("sine", "signal.Sine");
  p.Add("torque", "rotational.Torque");
  p.Add("inertia1", "rotational.Inertia");
  p.Add("idealGear", "rotational.IdealGear");
  p.Add("inertia2", "rotational.Inertia");
  p.Add("spring", "rotational.Spring");
  p.Add("inertia3", "rotational.Inertia");
  p.Add("damper", "rotational.Damper");
  p.Add("fixed", "rotational.Fixed");
  p.Connect({"sine.y", "torque.tau"});
  p.Connect({"torque.flange", "inertia1.flange_a"});
  p.Connect({"inertia1.flange_b", "idealGear.flange_a"});
  p.Connect({"idealGear.flange_b", "inertia2.flange_a"});
  p.Connect({"inertia2.flange_b", "spring.flange_a", "damper.flange_a"});
  p.Connect({"spring.flange_b", "inertia3.flange_a"});
  p.Connect({"damper.flange_b", "fixed.flange"});
  p.Set("sine.amplitude", 10.0);
  p.Set("sine.f", 5.0);
  p.Set("inertia1.J", 0.1);
  p.Set("idealGear.ratio", 10.0);
  p.Set("inertia2.J", 2.0);
  p.Set("spring.c", 1e4);
  p.Set("inertia3.J", 2.0);
  p.Set("damper.d", 10.0);
  p.Start("inertia2.phi", 0.0);
  p.Start("inertia2.w", 0.0);
  p.Start("spring.phi_rel", 0.0);
  p.Start("inertia3.w", 0.0);
  p.Build({"inertia3.phi", "inertia3.w", "damper.phi_rel", "damper.w_rel", "inertia1.w"});
  run::MemorySink sink;
  // rtol 1e-8 and tighter fail at t = 0 with the gear-coupled inertias driven by the sine (engine
  // issue, reported); 1e-7 is as tight as the engine takes this model today.
  run::RunOptions o = Options(1.0, 0.01);
  o.rtol = 1e-7;
  o.atol = 1e-9;
  const run::RunResult r = p.Run(o, sink);
  ASSERT_TRUE(r.ok) << r.message;
  // Independent RK4 recomputation in First.md (good to ~1e-9 here; the Dymola file to ~2e-4 in speeds).
  struct Row {
    double t, phi3, w3, phi_rel, w_rel;
  };
  const Row rk4[] = {{0.1, 0.02289901653, 0.4946853571, -0.02214325456, -0.4296162053},
                     {0.3, 0.06126335878, 0.4296834896, -0.0617559377, -0.4074392806},
                     {0.5, 0.09620025998, 0.4720638575, -0.09581294218, -0.3719950489},
                     {0.7, 0.1255157252, 0.3670319569, -0.1255012538, -0.364760106},
                     {1.0, 0.1628616429, -0.1381452799, -0.162328227, 0.1122493092}};
  for (const Row& row : rk4) {
    EXPECT_NEAR(At(sink, "inertia3.phi", row.t), row.phi3, 1e-7) << "t " << row.t;
    EXPECT_NEAR(At(sink, "inertia3.w", row.t), row.w3, 1e-5) << "t " << row.t;
    EXPECT_NEAR(At(sink, "damper.phi_rel", row.t), row.phi_rel, 1e-7) << "t " << row.t;
    EXPECT_NEAR(At(sink, "damper.w_rel", row.t), row.w_rel, 1e-5) << "t " << row.t;
    EXPECT_NEAR(At(sink, "inertia1.w", row.t), -10 * row.w_rel, 1e-4) << "t " << row.t;
  }
  // The MAP-LIB trajectory (Dymola), every 0.01 s, inside its own 2e-3 comparison tube.
  std::ifstream csv(std::string(NETDAE_SHARED_DIR) + "/reference/data/First_MAPLIB_dt0.01.csv");
  ASSERT_TRUE(csv.good());
  std::string line;
  std::getline(csv, line);
  int rows = 0;
  while (std::getline(csv, line)) {
    std::vector<double> v;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) v.push_back(std::stod(cell));
    if (v.size() < 5) continue;
    EXPECT_NEAR(At(sink, "damper.phi_rel", v[0]), v[1], 2e-5) << "t " << v[0];
    EXPECT_NEAR(At(sink, "damper.w_rel", v[0]), v[2], 2e-3) << "t " << v[0];
    EXPECT_NEAR(At(sink, "inertia3.phi", v[0]), v[3], 2e-5) << "t " << v[0];
    EXPECT_NEAR(At(sink, "inertia3.w", v[0]), v[4], 2e-3) << "t " << v[0];
    ++rows;
  }
  EXPECT_GE(rows, 100);
}

TEST(MechanicsSimulation, PlanetaryWithRingHeldFollowsSimpleGearShiftPhaseOne) {
  // SimpleGearShift.md phase 1 (0.5 <= t < 2): the brake holds the ring, so the sun drives the
  // carrier through 1 + ratio = 2.5; w_c(t) = a*tanh(k*(t - 0.5)/a).
  Pipeline p;
  p.Add("step", "signal.Step");
  p.Add("torque", "rotational.Torque");
  p.Add("engine", "rotational.Inertia");
  p.Add("planetary", "rotational.IdealPlanetary");
  p.Add("ringFixed", "rotational.Fixed");
  p.Add("load", "rotational.Inertia");
  p.Add("drag", "rotational.QuadraticSpeedDependentTorque");
  p.Connect({"step.y", "torque.tau"});
  p.Connect({"torque.flange", "engine.flange_a"});
  p.Connect({"engine.flange_b", "planetary.sun"});
  p.Connect({"planetary.ring", "ringFixed.flange"});
  p.Connect({"planetary.carrier", "load.flange_a"});
  p.Connect({"load.flange_b", "drag.flange"});
  p.Set("step.height", 20.0);
  p.Set("step.startTime", 0.5);
  p.Set("engine.J", 1.0);
  p.Set("planetary.ratio", 1.5);
  p.Set("load.J", 10.0);
  p.Set("drag.tau_nominal", -20.0);
  p.Set("drag.w_nominal", 10.471975511966);
  p.Start("load.phi", 0.0);
  p.Start("load.w", 0.0);
  p.Build({"engine.w", "load.w"});
  run::MemorySink sink;
  const run::RunResult r = p.Run(Options(2.0, 0.05), sink);
  ASSERT_TRUE(r.ok) << r.message;
  const double a = 10.471975511966 * std::sqrt(2.5), k = 50.0 / 16.25;
  for (const double t : {0.75, 1.0, 1.5, 2.0}) {
    const double w_c = a * std::tanh(k * (t - 0.5) / a);
    EXPECT_NEAR(At(sink, "load.w", t), w_c, 1e-6) << "t " << t;
    EXPECT_NEAR(At(sink, "engine.w", t), 2.5 * w_c, 1e-6) << "t " << t;
  }
  EXPECT_NEAR(At(sink, "load.w", 1.0), 1.534048947, 1e-5);  // MAP-LIB reference value
  EXPECT_NEAR(At(sink, "load.w", 0.5), 0.0, 1e-9);
}

TEST(MechanicsSimulation, BeltDriveOscillatesAtItsNaturalFrequency) {
  // Two pulley inertias joined by an elastic belt: w_n^2 = c*(r_a^2/J_a + r_b^2/J_b). A wrong sign in
  // the belt torques would make this grow instead of oscillate.
  const double J_a = 0.004, J_b = 0.006, r_a = 0.08, r_b = 0.05, c = 5e5;
  Pipeline p;
  p.Add("Ja", "rotational.Inertia");
  p.Add("Jb", "rotational.Inertia");
  p.Add("belt", "rotational.BeltPulley");
  p.Connect({"Ja.flange_b", "belt.flange_a"});
  p.Connect({"belt.flange_b", "Jb.flange_a"});
  p.Set("Ja.J", J_a);
  p.Set("Jb.J", J_b);
  p.Set("belt.r_a", r_a);
  p.Set("belt.r_b", r_b);
  p.Set("belt.c", c);
  p.Set("belt.d", 0.0);
  p.Start("Ja.phi", 0.0);
  p.Start("Jb.phi", 0.0);
  p.Start("Ja.w", 10.0);
  p.Start("Jb.w", 0.0);
  p.Build({"belt.F", "Ja.w", "Jb.w"});
  run::MemorySink sink;
  const run::RunResult r = p.Run(Options(0.2, 1e-5), sink);
  ASSERT_TRUE(r.ok) << r.message;
  const std::vector<double> f = sink.Column("belt.F"), wa = sink.Column("Ja.w"), wb = sink.Column("Jb.w");
  std::vector<double> zeros;
  for (size_t i = 1; i < f.size(); ++i)
    if (f[i - 1] < 0 && f[i] >= 0)
      zeros.push_back(sink.times()[i - 1] + 1e-5 * (-f[i - 1]) / (f[i] - f[i - 1]));
  ASSERT_GE(zeros.size(), 5u);
  const double omega = 2 * M_PI * (zeros.size() - 1) / (zeros.back() - zeros.front());
  EXPECT_NEAR(omega / std::sqrt(c * (r_a * r_a / J_a + r_b * r_b / J_b)), 1.0, 1e-4);
  // The belt passes momentum in the ratio of the radii: J_a*w_a/r_a + J_b*w_b/r_b is conserved.
  for (size_t i = 0; i < wa.size(); i += 1000)
    EXPECT_NEAR(J_a * wa[i] / r_a + J_b * wb[i] / r_b, J_a * 10.0 / r_a, 1e-6);
}

TEST(MechanicsSimulation, FlywheelSpinsDownExponentiallyAndReportsItsEnergy) {
  const double J = 0.37, c1 = 0.01, w0 = 400.0;
  Pipeline p;
  p.Add("fw", "rotational.Flywheel");
  p.Set("fw.J", J);
  p.Set("fw.c0", 0.0);
  p.Set("fw.c1", c1);
  p.Set("fw.w_rated", 800.0);
  p.Start("fw.phi", 0.0);
  p.Start("fw.w", w0);
  p.Build({"fw.w", "fw.E", "fw.SOC"});
  run::MemorySink sink;
  const run::RunResult r = p.Run(Options(20.0, 0.5), sink);
  ASSERT_TRUE(r.ok) << r.message;
  for (const double t : {5.0, 20.0}) {
    const double w = w0 * std::exp(-c1 * t / J);
    EXPECT_NEAR(At(sink, "fw.w", t), w, 1e-6 * w0);
    EXPECT_NEAR(At(sink, "fw.E", t), J * w * w / 2, 1e-5 * J * w0 * w0);
    EXPECT_NEAR(At(sink, "fw.SOC", t), w / 800.0, 1e-8);
  }
}

TEST(MechanicsSimulation, EngineCumulativeFuelIsTheIntegralOfItsFuelRate) {
  // Held at constant speed, the combustion torque rises as u*T*(1 - exp(-t/tau_e)), so the Willans
  // fuel rate integrates in closed form.
  const double w = 150.0, u = 0.5, tau_e = 0.05;
  Pipeline p;
  p.Add("throttle", "signal.Constant");
  p.Add("engine", "powertrain.Engine");
  p.Add("speed", "rotational.ConstantSpeed");
  p.Connect({"throttle.y", "engine.throttle"});
  p.Connect({"engine.flange", "speed.flange"});
  p.Set("throttle.k", u);
  p.Set("speed.w_fixed", w);
  p.Set("engine.tau_e", tau_e);
  p.Start("engine.tau_comb", 0.0);
  p.Start("speed.phi", 0.0);
  p.Build({"engine.fuel", "engine.tau_comb", "engine.fuel_rate"});
  run::MemorySink sink;
  const run::RunResult r = p.Run(Options(1.0, 0.01), sink);
  ASSERT_TRUE(r.ok) << r.message;
  // Lug torque at 150 rad/s: between 1400 rpm (1380 N*m) and 1600 rpm (1300 N*m).
  const double w0 = 1400 * M_PI / 30, w1 = 1600 * M_PI / 30;
  const double lug = 1380 + (w - w0) / (w1 - w0) * (1300 - 1380);
  const double idle = 2.0 * 0.84 / 3600 * std::pow(w / (800 * M_PI / 30), 1.5), per_nm = w / (0.46 * 42.8e6);
  for (const double t : {0.1, 0.5, 1.0}) {
    const double fuel = idle * t + per_nm * u * lug * (t - tau_e * (1 - std::exp(-t / tau_e)));
    EXPECT_NEAR(At(sink, "engine.fuel", t), fuel, 1e-7 * fuel) << "t " << t;
  }
}

}  // namespace
}  // namespace netdae::testing
