// tests/unit/components/hydraulic_actuators_test.cc: the double-acting cylinder (hydraulic spring
// frequency, static force, end stops, a pump-driven ASV circuit per eqs 3 to 6).
#include <cmath>

#include "tests/unit/components/hydraulic_test_util.h"

namespace netdae::hydtest {
namespace {

TEST(HydraulicActuators, CylinderWithCompressibleOilAndAMassOscillatesAtTheHydraulicFrequency) {
  // Both chambers blocked: the oil columns are springs beta*A^2/V in parallel.
  Pipeline p;
  p.Add("cyl", "hydraulic.DoubleActingCylinder");
  p.Add("ground", "translational.Fixed");
  p.Add("mass", "translational.Mass");
  p.Connect({"ground.flange", "cyl.flange_a"});
  p.Connect({"cyl.flange_b", "mass.flange_a"});
  const double A_A = 2e-3, A_B = 1.2e-3, V0 = 5e-4, stroke = 0.33, beta = 1.5e9, m = 400.0, x0 = 0.165, p0 = 5e6;
  p.Set("cyl.A_A", A_A);
  p.Set("cyl.A_B", A_B);
  p.Set("cyl.V0_A", V0);
  p.Set("cyl.V0_B", V0);
  p.Set("cyl.stroke", stroke);
  p.Set("cyl.beta", beta);
  p.Set("mass.m", m);
  p.Start("cyl.x", x0);
  p.Start("cyl.p_A", p0);
  p.Start("cyl.p_B", p0 * A_A / A_B);  // force balance: no net force at rest
  p.Start("mass.v", 1e-3);
  const double V_A = V0 + A_A * x0, V_B = V0 + A_B * (stroke - x0);
  const double omega = std::sqrt(beta * (A_A * A_A / V_A + A_B * A_B / V_B) / m);
  const double period = 2 * M_PI / omega;
  const auto sink = RunModel(p, {"cyl.v", "cyl.x", "cyl.p_A"}, Options(20 * period, period / 200));
  ASSERT_FALSE(sink.times().empty());
  EXPECT_NEAR(Period(sink.times(), sink.Column("cyl.v")) / period, 1.0, 1e-3);
  // A symmetric cylinder reduces to the paper's sqrt(beta*A^2*(1/V1 + 1/V2)/m).
}

TEST(HydraulicActuators, SymmetricCylinderMatchesTheIssueFormula) {
  Pipeline p;
  p.Add("cyl", "hydraulic.DoubleActingCylinder");
  p.Add("ground", "translational.Fixed");
  p.Add("mass", "translational.Mass");
  p.Connect({"ground.flange", "cyl.flange_a"});
  p.Connect({"cyl.flange_b", "mass.flange_a"});
  const double A = 3e-3, V0 = 5e-4, stroke = 0.3, beta = 1e9, m = 250.0, x0 = 0.1;
  p.Set("cyl.A_A", A);
  p.Set("cyl.A_B", A);
  p.Set("cyl.V0_A", V0);
  p.Set("cyl.V0_B", V0);
  p.Set("cyl.stroke", stroke);
  p.Set("cyl.beta", beta);
  p.Set("mass.m", m);
  p.Start("cyl.x", x0);
  p.Start("cyl.p_A", 2e6);
  p.Start("cyl.p_B", 2e6);
  p.Start("mass.v", 1e-3);
  const double V1 = V0 + A * x0, V2 = V0 + A * (stroke - x0);
  const double omega = std::sqrt(beta * A * A * (1 / V1 + 1 / V2) / m);
  const double period = 2 * M_PI / omega;
  const auto sink = RunModel(p, {"cyl.v"}, Options(20 * period, period / 200));
  ASSERT_FALSE(sink.times().empty());
  EXPECT_NEAR(Period(sink.times(), sink.Column("cyl.v")) / period, 1.0, 1e-3);
}

TEST(HydraulicActuators, CylinderForceIsPressureTimesAreaLessFriction) {
  // Rod moved at constant speed against fixed chamber pressures.
  Pipeline p;
  p.Add("cyl", "hydraulic.DoubleActingCylinder");
  p.Add("ground", "translational.Fixed");
  p.Add("v", "signal.Constant");
  p.Add("drive", "translational.Speed", {{"exact", true}});
  p.Add("pa", "hydraulic.PressureSource");
  p.Add("pb", "hydraulic.PressureSource");
  p.Connect({"ground.flange", "cyl.flange_a"});
  p.Connect({"cyl.flange_b", "drive.flange"});
  p.Connect({"v.y", "drive.v_ref"});
  p.Connect({"pa.port", "cyl.port_A"});
  p.Connect({"pb.port", "cyl.port_B"});
  const double A_A = 2e-3, A_B = 1e-3, b = 2000.0, F_c = 500.0, v_eps = 1e-3, v = 0.05, pA = 10e6, pB = 3e6;
  p.Set("cyl.A_A", A_A);
  p.Set("cyl.A_B", A_B);
  p.Set("cyl.b", b);
  p.Set("cyl.F_c", F_c);
  p.Set("cyl.v_eps", v_eps);
  p.Set("v.k", v);
  p.Set("pa.p", pA);
  p.Set("pb.p", pB);
  p.Start("drive.s", 0.1);
  const auto sink = RunModel(p, {"cyl.F", "cyl.flange_b.f", "cyl.port_A.q", "cyl.port_B.q", "cyl.x"},
                             Options(1.0, 0.01));
  ASSERT_FALSE(sink.times().empty());
  const double F = pA * A_A - pB * A_B - b * v - F_c * std::tanh(v / v_eps);  // eq 6, sgn by tanh
  EXPECT_NEAR(At(sink, "cyl.F", 0.5), F, 1e-6);
  EXPECT_NEAR(At(sink, "cyl.flange_b.f", 0.5), -F, 1e-6);
  // Rigid chambers at constant pressure: the ports carry the swept flows A*v.
  EXPECT_NEAR(At(sink, "cyl.port_A.q", 0.5), A_A * v, 1e-12);
  EXPECT_NEAR(At(sink, "cyl.port_B.q", 0.5), -A_B * v, 1e-12);
  EXPECT_NEAR(At(sink, "cyl.x", 0.5), 0.1 + v * 0.5, 1e-9);
}

TEST(HydraulicActuators, EndStopHoldsTheRodAgainstAForce) {
  // Chamber A pressurized, the rod pushes out against its end stop: the stop spring carries the force.
  Pipeline p;
  p.Add("cyl", "hydraulic.DoubleActingCylinder");
  p.Add("ground", "translational.Fixed");
  p.Add("mass", "translational.Mass");
  p.Add("pa", "hydraulic.PressureSource");
  p.Add("tank", "hydraulic.Tank");
  p.Connect({"ground.flange", "cyl.flange_a"});
  p.Connect({"cyl.flange_b", "mass.flange_a"});
  p.Connect({"pa.port", "cyl.port_A"});
  p.Connect({"tank.port", "cyl.port_B"});
  const double A_A = 2e-3, stroke = 0.3, k = 1e9, s_tr = 1e-4, pA = 10e6;
  p.Set("cyl.A_A", A_A);
  p.Set("cyl.stroke", stroke);
  p.Set("cyl.k_stop", k);
  p.Set("cyl.s_tr", s_tr);
  p.Set("cyl.b", 1e4);
  p.Set("pa.p", pA);
  p.Set("mass.m", 50.0);
  p.Start("cyl.x", 0.28);
  p.Start("mass.v", 0.0);
  const auto sink = RunModel(p, {"cyl.x", "cyl.F_stop", "cyl.v"}, Options(1.0, 0.01, 1e-8, 1e-12));
  ASSERT_FALSE(sink.times().empty());
  const double F = pA * A_A;
  // k*e^2/(e + s_tr) = F  =>  e = (F + sqrt(F^2 + 4 k F s_tr)) / (2 k).
  const double e = (F + std::sqrt(F * F + 4 * k * F * s_tr)) / (2 * k);
  EXPECT_NEAR(At(sink, "cyl.F_stop", 1.0), -F, 1.0);
  EXPECT_NEAR(At(sink, "cyl.x", 1.0), stroke + e, 1e-8);
}

TEST(HydraulicActuators, PumpDrivenCylinderFollowsAsvEquationFive) {
  // ASV eqs 3 to 5: a variable pump at constant speed into chamber A, chamber B and the suction at the
  // charge pressure. With the rod held, A_x*x' = 0 and eq 5 reads dp_L/dt = beta/V*(K_pm*w*phi - C_l*p_L).
  Pipeline p;
  p.Add("pump", "hydraulic.VariableDisplacementPump");
  p.Add("speed", "rotational.ConstantSpeed");
  p.Add("swash", "signal.Constant");
  p.Add("charge", "hydraulic.PressureSource");
  p.Add("cyl", "hydraulic.DoubleActingCylinder");
  p.Add("ground", "translational.Fixed");
  p.Add("rod", "translational.Fixed");
  p.Connect({"speed.flange", "pump.flange"});
  p.Connect({"swash.y", "pump.phi"});
  p.Connect({"charge.port", "pump.port_a", "cyl.port_B"});
  p.Connect({"pump.port_b", "cyl.port_A"});
  p.Connect({"ground.flange", "cyl.flange_a"});
  p.Connect({"rod.flange", "cyl.flange_b"});
  const double K_pm = 1.06e-5, w = 400.0, phi = 0.3, C_l = 1e-9, p_c = 1.5e6, beta = 1e9, V0 = 5e-4, A = 2e-3,
               x = 0.1;
  p.Set("pump.K_pm", K_pm);
  p.Set("pump.C_l", C_l);
  p.Set("speed.w_fixed", w);
  p.Set("swash.k", phi);
  p.Set("charge.p", p_c);
  p.Set("cyl.beta", beta);
  p.Set("cyl.V0_A", V0);
  p.Set("cyl.A_A", A);
  p.Set("rod.s0", x);
  p.Start("cyl.p_A", p_c);
  const double V = V0 + A * x, q = K_pm * w * phi;
  const auto sink = RunModel(p, {"cyl.p_A"}, Options(1.0, 1e-2));
  ASSERT_FALSE(sink.times().empty());
  // p_L = p_A - p_c: first order toward q/C_l with time constant V/(beta*C_l).
  const double tau = V / (beta * C_l), pL_inf = q / C_l;
  for (double t : {0.1, 0.5, 1.0})
    EXPECT_NEAR((At(sink, "cyl.p_A", t) - p_c) / (pL_inf * (1 - std::exp(-t / tau))), 1.0, 1e-6) << t;
}

}  // namespace
}  // namespace netdae::hydtest
