// tests/unit/components/hydraulic_machines_test.cc: pumps and motors at prescribed shaft speed and
// port pressures (flow, torque and the power balance with leakage and friction), and the
// load-sensing pump's margin, max-select and cut-off.
#include <cmath>

#include "tests/unit/components/hydraulic_test_util.h"

namespace netdae::hydtest {
namespace {

// A machine between two pressure sources, its shaft at constant speed w.
void Bench(Pipeline& p, const std::string& type, double w, double pa, double pb) {
  p.Add("m", type);
  p.Add("speed", "rotational.ConstantSpeed");
  p.Add("a", "hydraulic.PressureSource");
  p.Add("b", "hydraulic.PressureSource");
  p.Connect({"speed.flange", "m.flange"});
  p.Connect({"a.port", "m.port_a"});
  p.Connect({"b.port", "m.port_b"});
  p.Set("speed.w_fixed", w);
  p.Set("a.p", pa);
  p.Set("b.p", pb);
}

TEST(HydraulicMachines, PumpShaftPowerIsHydraulicPowerOverEfficiency) {
  const double D = 3.18e-6, C_l = 2e-12, T_f = 0.5, w_eps = 1.0, b = 1e-4, w = 400.0, p_in = 2e5, p_out = 20e6;
  Pipeline p;
  Bench(p, "hydraulic.FixedDisplacementPump", w, p_in, p_out);
  p.Set("m.D", D);
  p.Set("m.C_l", C_l);
  p.Set("m.T_f", T_f);
  p.Set("m.w_eps", w_eps);
  p.Set("m.b", b);
  const auto sink = RunModel(p, {"m.q", "m.tau", "m.w", "m.dp"}, Options(0.1, 0.01));
  ASSERT_FALSE(sink.times().empty());
  const double dp = p_out - p_in, q = D * w - C_l * dp, tau = D * dp + T_f * std::tanh(w / w_eps) + b * w;
  EXPECT_NEAR(At(sink, "m.q", 0.1), q, 1e-15);
  EXPECT_NEAR(At(sink, "m.tau", 0.1), tau, 1e-9);
  const double P_shaft = At(sink, "m.tau", 0.1) * At(sink, "m.w", 0.1);
  const double P_hyd = At(sink, "m.q", 0.1) * At(sink, "m.dp", 0.1);
  // Overall efficiency = volumetric * mechanical, from the loss model.
  const double eta = (q / (D * w)) * (D * dp / tau);
  EXPECT_NEAR(P_shaft, P_hyd / eta, 1e-6);
  // The losses are exactly leakage and friction.
  EXPECT_NEAR(P_shaft - P_hyd, C_l * dp * dp + (T_f * std::tanh(w / w_eps) + b * w) * w, 1e-6);
}

TEST(HydraulicMachines, MotorTurnsPressureIntoShaftPowerLessLosses) {
  const double D = 5e-6, C_l = 1e-12, T_f = 2.0, w = 150.0, pa = 15e6, pb = 1e6;
  Pipeline p;
  Bench(p, "hydraulic.HydraulicMotor", w, pa, pb);
  p.Set("m.D", D);
  p.Set("m.C_l", C_l);
  p.Set("m.T_f", T_f);
  const auto sink = RunModel(p, {"m.q", "m.tau", "m.dp", "m.flange.tau"}, Options(0.1, 0.01));
  ASSERT_FALSE(sink.times().empty());
  const double dp = pa - pb;
  EXPECT_NEAR(At(sink, "m.dp", 0.1), dp, 1e-6);
  EXPECT_NEAR(At(sink, "m.q", 0.1), D * w + C_l * dp, 1e-15);  // swept volume plus leakage
  const double delivered = -At(sink, "m.tau", 0.1) * w;       // shaft power out
  EXPECT_NEAR(delivered, D * dp * w - T_f * std::tanh(w) * w, 1e-6);
  EXPECT_NEAR(At(sink, "m.q", 0.1) * dp - delivered, C_l * dp * dp + T_f * std::tanh(w) * w, 1e-6);
}

TEST(HydraulicMachines, VariablePumpFollowsAsvEquationsThreeAndEight) {
  for (const double phi : {0.2, -0.1, 0.5}) {
    const double K_pm = 1.06e-5, phi_max = 0.3, C_l = 2e-12, T_f = 0.5, w = 400.0, pa = 1.5e6, pb = 9e6;
    Pipeline p;
    Bench(p, "hydraulic.VariableDisplacementPump", w, pa, pb);
    p.Add("swash", "signal.Constant");
    p.Connect({"swash.y", "m.phi"});
    p.Set("swash.k", phi);
    p.Set("m.K_pm", K_pm);
    p.Set("m.phi_max", phi_max);
    p.Set("m.C_l", C_l);
    p.Set("m.T_f", T_f);
    const auto sink = RunModel(p, {"m.q", "m.tau", "m.D"}, Options(0.1, 0.01));
    ASSERT_FALSE(sink.times().empty());
    const double phi_s = std::clamp(phi, -phi_max, phi_max), dp = pb - pa;
    EXPECT_NEAR(At(sink, "m.D", 0.1), K_pm * phi_s, 1e-18) << phi;
    EXPECT_NEAR(At(sink, "m.q", 0.1), K_pm * w * phi_s - C_l * dp, 1e-15) << phi;                 // eq 3
    EXPECT_NEAR(At(sink, "m.tau", 0.1), K_pm * phi_s * dp + T_f * std::tanh(w / 1.0), 1e-9) << phi;  // eq 8
  }
}

TEST(HydraulicMachines, VariablePumpReturnsEnergyWhenThePressureDrivesIt) {
  // The ASV paper: T < 0 means the pump returns energy to the transmission (negative swash angle
  // with the high pressure on port_b makes the pump motor).
  Pipeline p;
  Bench(p, "hydraulic.VariableDisplacementPump", 400.0, 0.0, 10e6);
  p.Add("swash", "signal.Constant");
  p.Connect({"swash.y", "m.phi"});
  p.Set("swash.k", -0.2);
  const auto sink = RunModel(p, {"m.tau", "m.q"}, Options(0.1, 0.01));
  ASSERT_FALSE(sink.times().empty());
  EXPECT_LT(At(sink, "m.tau", 0.1), 0.0);
  EXPECT_LT(At(sink, "m.q", 0.1), 0.0);
}

// A load-sensing pump at constant speed feeding a metering orifice into a load pressure; the LS ports
// sense the load pressures.
TEST(HydraulicMachines, LoadSensingPumpHoldsItsMarginOverTheHighestLoad) {
  Pipeline p;
  p.Add("pump", "hydraulic.LoadSensingPump", {{"nLS", 2.0}});
  p.Add("speed", "rotational.ConstantSpeed");
  p.Add("tank", "hydraulic.Tank");
  p.Add("cv", "hydraulic.ControlVolume");
  p.Add("valve", "hydraulic.Orifice");
  p.Add("load", "hydraulic.PressureSource");
  p.Add("other", "hydraulic.PressureSource");
  p.Connect({"speed.flange", "pump.flange"});
  p.Connect({"tank.port", "pump.port_T"});
  p.Connect({"pump.port_P", "cv.port", "valve.port_a"});
  p.Connect({"valve.port_b", "load.port", "pump.port_LS1"});
  p.Connect({"other.port", "pump.port_LS2"});
  p.Set("speed.w_fixed", 188.5);
  p.Set("load.p", 12e6);
  p.Set("other.p", 5e6);
  p.Set("valve.A", 2e-5);
  p.Set("cv.V", 1e-3);
  p.Start("cv.p", 0.0);
  p.Start("pump.eps", 0.0);
  const auto sink = RunModel(p, {"cv.p", "pump.p_LS", "pump.eps", "pump.q", "valve.q"}, Options(2.0, 0.01, 1e-8, 1e-12));
  ASSERT_FALSE(sink.times().empty());
  EXPECT_NEAR(At(sink, "pump.p_LS", 2.0), 12e6, 1e-3);  // the max-select picks the higher load
  EXPECT_NEAR(At(sink, "cv.p", 2.0) - 12e6, 2e6, 1e3);   // margin 2 MPa
  EXPECT_GT(At(sink, "pump.eps", 2.0), 0.0);
  EXPECT_LT(At(sink, "pump.eps", 2.0), 1.0);
  EXPECT_NEAR(At(sink, "pump.q", 2.0) / At(sink, "valve.q", 2.0), 1.0, 1e-5);
}

TEST(HydraulicMachines, LoadSensingPumpDeStrokesAtItsCutOff) {
  Pipeline p;
  p.Add("pump", "hydraulic.LoadSensingPump");
  p.Add("speed", "rotational.ConstantSpeed");
  p.Add("tank", "hydraulic.Tank");
  p.Add("cv", "hydraulic.ControlVolume");
  p.Add("valve", "hydraulic.Orifice");
  p.Add("load", "hydraulic.PressureSource");
  p.Connect({"speed.flange", "pump.flange"});
  p.Connect({"tank.port", "pump.port_T"});
  p.Connect({"pump.port_P", "cv.port", "valve.port_a"});
  p.Connect({"valve.port_b", "load.port", "pump.port_LS1"});
  p.Set("speed.w_fixed", 188.5);
  p.Set("load.p", 27e6);  // + 2 MPa margin would be 29 MPa, above the 27.5 MPa cut-off
  p.Set("valve.A", 1e-5);
  p.Set("cv.V", 1e-3);
  p.Start("cv.p", 0.0);
  p.Start("pump.eps", 0.0);
  const auto sink = RunModel(p, {"cv.p", "pump.eps"}, Options(2.0, 0.01, 1e-8, 1e-12));
  ASSERT_FALSE(sink.times().empty());
  EXPECT_NEAR(At(sink, "cv.p", 2.0), 27.5e6, 1e3);
}

}  // namespace
}  // namespace netdae::hydtest
