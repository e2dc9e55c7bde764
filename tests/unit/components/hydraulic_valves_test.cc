// tests/unit/components/hydraulic_valves_test.cc: orifice, variable orifice, check and relief valves
// and the servovalve, simulated end to end against the orifice equation and ASV eq 2.
#include <cmath>

#include "tests/unit/components/hydraulic_test_util.h"

namespace netdae::hydtest {
namespace {

double Root(double dp, double dp_tr) { return dp / std::pow(dp * dp + dp_tr * dp_tr, 0.25); }

TEST(HydraulicValves, OrificeGivesTheTextbookFlowAtFixedPressures) {
  // A pressure sweep from -10 to +10 MPa across the orifice.
  Pipeline p;
  p.Add("ramp", "signal.Ramp");
  p.Add("src", "hydraulic.PressureSource", {{"use_p_in", true}});
  p.Add("orifice", "hydraulic.Orifice");
  p.Add("tank", "hydraulic.Tank");
  p.Add("meter", "hydraulic.FlowSensor");
  p.Add("volume", "signal.Integrator");
  p.Connect({"ramp.y", "src.p_in"});
  p.Connect({"src.port", "meter.port_a"});
  p.Connect({"meter.port_b", "orifice.port_a"});
  p.Connect({"orifice.port_b", "tank.port"});
  p.Connect({"meter.q", "volume.u"});
  const double Cd = 0.62, A = 2e-5, rho = 870.0, dp_tr = 1e4;
  p.Set("ramp.offset", -10e6);
  p.Set("ramp.height", 20e6);
  p.Set("orifice.Cd", Cd);
  p.Set("orifice.A", A);
  p.Set("orifice.rho", rho);
  const auto sink = RunModel(p, {"orifice.q", "orifice.dp", "volume.y"}, Options(1.0, 0.05));
  ASSERT_FALSE(sink.times().empty());
  const auto q = sink.Column("orifice.q"), dp = sink.Column("orifice.dp");
  for (size_t i = 0; i < q.size(); ++i) {
    // The component's law exactly, and the turbulent textbook law where |dp| >> dp_tr.
    EXPECT_NEAR(q[i], Cd * A * std::sqrt(2 / rho) * Root(dp[i], dp_tr), 1e-15) << dp[i];
    if (std::fabs(dp[i]) > 1e6) {
      const double textbook = Cd * A * std::sqrt(2 * std::fabs(dp[i]) / rho) * (dp[i] > 0 ? 1 : -1);
      EXPECT_NEAR(q[i] / textbook, 1.0, 1e-4) << dp[i];
    }
  }
  EXPECT_NEAR(At(sink, "orifice.q", 0.5), 0.0, 1e-15);  // no flow without a pressure drop
  // The sweep is antisymmetric about t = 0.5, so the delivered volume returns to zero.
  EXPECT_NEAR(At(sink, "volume.y", 1.0), 0.0, 1e-9);
}

TEST(HydraulicValves, VolumeDrainsThroughAnOrificeAsTheSquareRootLaw) {
  // V/beta dp/dt = -Cd A sqrt(2 p/rho): sqrt(p) falls linearly while p >> dp_tr.
  Pipeline p;
  p.Add("cv", "hydraulic.ControlVolume");
  p.Add("orifice", "hydraulic.Orifice");
  p.Add("tank", "hydraulic.Tank");
  p.Connect({"cv.port", "orifice.port_a"});
  p.Connect({"orifice.port_b", "tank.port"});
  const double V = 1e-3, beta = 1.5e9, Cd = 0.7, A = 1e-6, rho = 870.0, p0 = 20e6;
  p.Set("cv.V", V);
  p.Set("cv.beta", beta);
  p.Set("orifice.Cd", Cd);
  p.Set("orifice.A", A);
  p.Set("orifice.dp_tr", 100.0);
  p.Start("cv.p", p0);
  const double rate = beta * Cd * A * std::sqrt(2 / rho) / (2 * V);  // d sqrt(p)/dt
  const double t_end = 0.8 * std::sqrt(p0) / rate;
  const auto sink = RunModel(p, {"cv.p"}, Options(t_end, t_end / 50));
  ASSERT_FALSE(sink.times().empty());
  for (double t : {0.2 * t_end, 0.5 * t_end, t_end}) {
    const double s = std::sqrt(p0) - rate * t;
    EXPECT_NEAR(At(sink, "cv.p", t) / (s * s), 1.0, 1e-5) << t;
  }
}

TEST(HydraulicValves, VariableOrificeAreaComesFromItsInput) {
  Pipeline p;
  p.Add("area", "signal.Ramp");
  p.Add("src", "hydraulic.PressureSource");
  p.Add("valve", "hydraulic.VariableOrifice");
  p.Add("tank", "hydraulic.Tank");
  p.Add("meter", "hydraulic.FlowSensor");
  p.Add("volume", "signal.Integrator");
  p.Connect({"area.y", "valve.A"});
  p.Connect({"src.port", "meter.port_a"});
  p.Connect({"meter.port_b", "valve.port_a"});
  p.Connect({"meter.q", "volume.u"});
  p.Connect({"valve.port_b", "tank.port"});
  p.Set("area.offset", -1e-5);  // closed (negative area) for the first half
  p.Set("area.height", 2e-5);
  p.Set("src.p", 5e6);
  const auto sink = RunModel(p, {"valve.q", "volume.y"}, Options(1.0, 0.05));
  ASSERT_FALSE(sink.times().empty());
  EXPECT_EQ(At(sink, "valve.q", 0.25), 0.0);
  EXPECT_NEAR(At(sink, "volume.y", 0.5), 0.0, 1e-15);
  const double A = -1e-5 + 2e-5 * 0.75;
  EXPECT_NEAR(At(sink, "valve.q", 0.75), 0.7 * A * std::sqrt(2 / 870.0) * Root(5e6, 1e4), 1e-15);
}

TEST(HydraulicValves, CheckValveOpensAtItsCrackingPressure) {
  Pipeline p;
  p.Add("ramp", "signal.Ramp");
  p.Add("src", "hydraulic.PressureSource", {{"use_p_in", true}});
  p.Add("check", "hydraulic.CheckValve");
  p.Add("tank", "hydraulic.Tank");
  p.Add("meter", "hydraulic.FlowSensor");
  p.Add("volume", "signal.Integrator");
  p.Connect({"ramp.y", "src.p_in"});
  p.Connect({"src.port", "meter.port_a"});
  p.Connect({"meter.port_b", "check.port_a"});
  p.Connect({"meter.q", "volume.u"});
  p.Connect({"check.port_b", "tank.port"});
  const double p_crack = 3e5, p_band = 2e5, A_max = 1e-4, G_leak = 1e-13;
  p.Set("ramp.offset", -1e6);
  p.Set("ramp.height", 2e6);  // dp from -1 MPa to +1 MPa over 1 s
  p.Set("check.p_crack", p_crack);
  p.Set("check.p_band", p_band);
  p.Set("check.A_max", A_max);
  const auto sink = RunModel(p, {"check.q", "check.dp", "check.opening"}, Options(1.0, 0.005));
  ASSERT_FALSE(sink.times().empty());
  const auto q = sink.Column("check.q"), dp = sink.Column("check.dp"), opening = sink.Column("check.opening");
  for (size_t i = 0; i < q.size(); ++i) {
    if (dp[i] <= p_crack) {
      EXPECT_EQ(opening[i], 0.0) << dp[i];
      EXPECT_NEAR(q[i], G_leak * dp[i], 1e-15) << dp[i];  // closed: leakage only, also in reverse
    } else if (dp[i] >= p_crack + p_band) {
      EXPECT_EQ(opening[i], 1.0) << dp[i];
      EXPECT_NEAR(q[i], 0.7 * A_max * std::sqrt(2 / 870.0) * Root(dp[i], 1e4) + G_leak * dp[i], 1e-15);
    } else {
      EXPECT_GT(opening[i], 0.0);
      EXPECT_LT(opening[i], 1.0);
    }
  }
  // Half open half-way through the band (the smoothstep is symmetric).
  const double t_mid = (p_crack + p_band / 2 + 1e6) / 2e6;
  EXPECT_NEAR(At(sink, "check.opening", t_mid), 0.5, 1e-9);
}

TEST(HydraulicValves, ReliefValveHoldsThePumpPressureInItsBand) {
  // A constant flow into a volume protected by a relief valve: the pressure settles where the relief
  // flow equals the source flow, between p_crack and p_crack + p_band.
  Pipeline p;
  p.Add("pump", "hydraulic.FlowSource");
  p.Add("cv", "hydraulic.ControlVolume");
  p.Add("relief", "hydraulic.ReliefValve");
  p.Add("tank", "hydraulic.Tank");
  p.Connect({"pump.port", "cv.port", "relief.port_a"});
  p.Connect({"relief.port_b", "tank.port"});
  const double q = 1e-3, p_crack = 20e6, p_band = 1e6;
  p.Set("pump.q", q);
  p.Set("cv.V", 1e-3);
  p.Set("relief.p_crack", p_crack);
  p.Set("relief.p_band", p_band);
  p.Set("relief.A_max", 1e-5);
  p.Start("cv.p", 0.0);
  const auto sink = RunModel(p, {"cv.p", "relief.q"}, Options(1.0, 0.01, 1e-8, 1e-12));
  ASSERT_FALSE(sink.times().empty());
  EXPECT_GT(At(sink, "cv.p", 1.0), p_crack);
  EXPECT_LT(At(sink, "cv.p", 1.0), p_crack + p_band);
  EXPECT_NEAR(At(sink, "relief.q", 1.0) / q, 1.0, 1e-6);
  // Closed below p_crack: only the leak G_leak*p, so p = (q/G)(1 - exp(-G*beta*t/V)).
  const double G = 1e-13, rate = G * 1.5e9 / 1e-3;
  EXPECT_NEAR(At(sink, "cv.p", 0.01), q / G * (1 - std::exp(-rate * 0.01)), 1.0);
}

TEST(HydraulicValves, ServovalveSpoolIsSecondOrderAndFlowFollowsEquationTwo) {
  // Signal-only form (the ASV swashplate stage): a current step, then q_L = K_sl * i * sqrt(p_s).
  Pipeline p;
  p.Add("i", "signal.Step");
  p.Add("valve", "hydraulic.Servovalve", {{"signal_only", true}});
  p.Connect({"i.y", "valve.i"});
  const double K_sl = 6.3e-6, p_s = 14e6, i0 = 0.005, w = 2 * M_PI * 120, zeta = 0.7;
  p.Set("i.height", i0);
  p.Set("valve.K_sl", K_sl);
  p.Set("valve.p_s", p_s);
  p.Start("valve.y", 0.0);
  p.Start("valve.yd", 0.0);
  const auto sink = RunModel(p, {"valve.y", "valve.q_L"}, Options(0.1, 1e-5));
  ASSERT_FALSE(sink.times().empty());
  // Step response of a second-order system with zeta < 1.
  const double wd = w * std::sqrt(1 - zeta * zeta), phi = std::acos(zeta);
  for (double t : {0.001, 0.003, 0.01}) {
    const double y = i0 * (1 - std::exp(-zeta * w * t) * std::sin(wd * t + phi) / std::sqrt(1 - zeta * zeta));
    EXPECT_NEAR(At(sink, "valve.y", t), y, 1e-9) << t;
  }
  const auto y = sink.Column("valve.y");
  EXPECT_NEAR(*std::max_element(y.begin(), y.end()) / i0, 1 + std::exp(-zeta * M_PI / std::sqrt(1 - zeta * zeta)),
              1e-4);
  EXPECT_NEAR(At(sink, "valve.q_L", 0.1), K_sl * i0 * Root(p_s, 1e4), 1e-12);
}

TEST(HydraulicValves, ServovalveFourWayPortsCarryTheLoadFlow) {
  Pipeline p;
  p.Add("i", "signal.Constant");
  p.Add("valve", "hydraulic.Servovalve");
  p.Add("supply", "hydraulic.PressureSource");
  p.Add("tank", "hydraulic.Tank");
  p.Add("load_a", "hydraulic.PressureSource");
  p.Add("load_b", "hydraulic.PressureSource");
  p.Connect({"i.y", "valve.i"});
  p.Connect({"supply.port", "valve.port_P"});
  p.Connect({"tank.port", "valve.port_T"});
  p.Connect({"load_a.port", "valve.port_A"});
  p.Connect({"load_b.port", "valve.port_B"});
  const double K_sl = 6.3e-6, p_s = 14e6, pa = 9e6, pb = 3e6;
  p.Set("supply.p", p_s);
  p.Set("load_a.p", pa);
  p.Set("load_b.p", pb);
  p.Set("i.k", -0.006);
  p.Start("valve.y", -0.006);
  p.Start("valve.yd", 0.0);
  const auto sink = RunModel(p, {"valve.q_L", "valve.port_A.q", "valve.port_B.q", "valve.port_P.q",
                                 "valve.port_T.q"},
                             Options(0.05, 1e-3));
  ASSERT_FALSE(sink.times().empty());
  // y < 0: P to B and A to T, q_L = K_sl*y*sqrt(p_s + p_L) with p_L = pa - pb.
  const double qL = K_sl * -0.006 * Root(p_s + (pa - pb), 1e4);
  EXPECT_NEAR(At(sink, "valve.q_L", 0.05), qL, 1e-12);
  EXPECT_NEAR(At(sink, "valve.port_A.q", 0.05), -qL, 1e-12);
  EXPECT_NEAR(At(sink, "valve.port_B.q", 0.05), qL, 1e-12);
  EXPECT_NEAR(At(sink, "valve.port_P.q", 0.05), std::fabs(qL), 1e-12);
  EXPECT_NEAR(At(sink, "valve.port_T.q", 0.05), -std::fabs(qL), 1e-12);
}

TEST(HydraulicValves, ServovalveCurrentIsLimitedToIMax) {
  Pipeline p;
  p.Add("i", "signal.Constant");
  p.Add("valve", "hydraulic.Servovalve", {{"signal_only", true}});
  p.Connect({"i.y", "valve.i"});
  p.Set("i.k", 0.05);  // five times i_max
  p.Start("valve.y", 0.0);
  p.Start("valve.yd", 0.0);
  const auto sink = RunModel(p, {"valve.y"}, Options(0.1, 1e-3));
  ASSERT_FALSE(sink.times().empty());
  EXPECT_NEAR(At(sink, "valve.y", 0.1), 0.01, 1e-9);
}

}  // namespace
}  // namespace netdae::hydtest
