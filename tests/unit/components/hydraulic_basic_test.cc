// tests/unit/components/hydraulic_basic_test.cc: boundaries, control volume, accumulator, lumped line
// and sensors, simulated end to end and compared with analytic answers.
#include <cmath>

#include "components/hydraulic/line.h"
#include "tests/unit/components/hydraulic_test_util.h"

namespace netdae::hydtest {
namespace {

TEST(HydraulicBasic, ControlVolumeFedByAFlowSourceRisesAtQBetaOverV) {
  Pipeline p;
  p.Add("src", "hydraulic.FlowSource");
  p.Add("cv", "hydraulic.ControlVolume");
  p.Connect({"src.port", "cv.port"});
  const double q = 2e-4, V = 1e-3, beta = 1.5e9;
  p.Set("src.q", q);
  p.Set("cv.V", V);
  p.Set("cv.beta", beta);
  p.Start("cv.p", 1e5);
  const auto sink = RunModel(p, {"cv.p"}, Options(0.05, 1e-3));
  ASSERT_FALSE(sink.times().empty());
  for (double t : {0.0, 0.01, 0.025, 0.05}) EXPECT_NEAR(At(sink, "cv.p", t), 1e5 + q * beta / V * t, 1e-3) << t;
}

TEST(HydraulicBasic, SeveralLinesOnOneVolumeAddTheirFlows) {
  Pipeline p;
  p.Add("in1", "hydraulic.FlowSource");
  p.Add("in2", "hydraulic.FlowSource");
  p.Add("out", "hydraulic.FlowSource");
  p.Add("cv", "hydraulic.ControlVolume");
  p.Connect({"in1.port", "in2.port", "out.port", "cv.port"});
  p.Set("in1.q", 1e-4);
  p.Set("in2.q", 3e-4);
  p.Set("out.q", -1.5e-4);
  p.Set("cv.V", 2e-3);
  p.Set("cv.beta", 1e9);
  p.Start("cv.p", 0.0);
  const auto sink = RunModel(p, {"cv.p"}, Options(0.02, 1e-3));
  ASSERT_FALSE(sink.times().empty());
  EXPECT_NEAR(At(sink, "cv.p", 0.02), 2.5e-4 * 1e9 / 2e-3 * 0.02, 1e-3);
}

TEST(HydraulicBasic, PressureSourceFromAnInputAndTankHoldTheirPressures) {
  Pipeline p;
  p.Add("ramp", "signal.Ramp");
  p.Add("src", "hydraulic.PressureSource", {{"use_p_in", true}});
  p.Add("orifice", "hydraulic.Orifice");
  p.Add("tank", "hydraulic.Tank");
  p.Add("sensor", "hydraulic.PressureSensor");
  p.Add("flow", "hydraulic.FlowSensor");
  p.Add("dp", "hydraulic.RelativePressureSensor");
  p.Add("volume", "signal.Integrator");
  p.Connect({"flow.q", "volume.u"});
  p.Connect({"ramp.y", "src.p_in"});
  p.Connect({"src.port", "sensor.port", "flow.port_a", "dp.port_a"});
  p.Connect({"flow.port_b", "orifice.port_a"});
  p.Connect({"orifice.port_b", "tank.port", "dp.port_b"});
  p.Set("ramp.height", 10e6);
  p.Set("tank.p", 2e5);
  const auto sink = RunModel(p, {"sensor.p", "flow.q", "orifice.q", "dp.p_rel", "tank.port.p"}, Options(1.0, 0.1));
  ASSERT_FALSE(sink.times().empty());
  for (double t : {0.3, 0.7, 1.0}) {
    EXPECT_NEAR(At(sink, "sensor.p", t), 10e6 * t, 1e-6);
    EXPECT_NEAR(At(sink, "dp.p_rel", t), 10e6 * t - 2e5, 1e-6);
    EXPECT_NEAR(At(sink, "flow.q", t), At(sink, "orifice.q", t), 1e-15);
  }
  EXPECT_NEAR(At(sink, "tank.port.p", 0.5), 2e5, 1e-9);
}

TEST(HydraulicBasic, AccumulatorFollowsThePolytropicGasLaw) {
  Pipeline p;
  p.Add("src", "hydraulic.FlowSource");
  p.Add("acc", "hydraulic.Accumulator");
  p.Connect({"src.port", "acc.port"});
  const double q = 1e-4, V0 = 2e-3, p_pre = 5e6, kappa = 1.4, p_atm = 101325.0;
  p.Set("src.q", q);
  p.Set("acc.V0", V0);
  p.Set("acc.p_pre", p_pre);
  p.Set("acc.kappa", kappa);
  p.Start("acc.V", 0.0);
  const auto sink = RunModel(p, {"acc.p", "acc.V"}, Options(10.0, 0.1));
  ASSERT_FALSE(sink.times().empty());
  for (double t : {0.0, 2.0, 5.0, 10.0}) {
    const double V = q * t;
    EXPECT_NEAR(At(sink, "acc.V", t), V, 1e-12) << t;
    EXPECT_NEAR(At(sink, "acc.p", t) / ((p_pre + p_atm) * std::pow(V0 / (V0 - V), kappa) - p_atm), 1.0, 1e-8) << t;
  }
}

TEST(HydraulicBasic, AccumulatorBelowItsPrechargeHoldsNoOil) {
  // Drawn below empty, only the stiff dead volume answers: p = p_pre + beta/V_dead*V.
  Pipeline p;
  p.Add("src", "hydraulic.FlowSource");
  p.Add("acc", "hydraulic.Accumulator");
  p.Connect({"src.port", "acc.port"});
  p.Set("src.q", -1e-7);
  p.Set("acc.p_pre", 3e6);
  p.Set("acc.V_dead", 1e-4);
  p.Set("acc.beta", 1e9);
  p.Start("acc.V", 0.0);
  const auto sink = RunModel(p, {"acc.p"}, Options(0.02, 1e-3));
  ASSERT_FALSE(sink.times().empty());
  EXPECT_NEAR(At(sink, "acc.p", 0.02), 3e6 - 1e9 / 1e-4 * 1e-7 * 0.02, 1e-2);
}

TEST(HydraulicBasic, LumpSizeRuleOfTheAsvPaper) {
  // MODELS.md A2: l <= sqrt(beta/rho)/(10 f_max) = 1.27 m at 100 Hz for oil.
  EXPECT_NEAR(components::hydraulic::MaxLumpLength(1.4e9, 870.0, 100.0), 1.2685, 1e-3);
  EXPECT_EQ(components::hydraulic::LumpCount(4.5, 1.4e9, 870.0, 100.0), 4);
  EXPECT_EQ(components::hydraulic::LumpCount(1.2, 1.4e9, 870.0, 100.0), 1);
  EXPECT_EQ(components::hydraulic::LumpCount(2.537, 1.4e9, 870.0, 100.0), 2);
}

TEST(HydraulicBasic, LineSteadyFlowIsHagenPoiseuille) {
  for (const double n : {1.0, 4.0}) {
    Pipeline p;
    p.Add("src", "hydraulic.PressureSource");
    p.Add("line", "hydraulic.Line", {{"n", n}});
    p.Add("tank", "hydraulic.Tank");
    p.Connect({"src.port", "line.port_a"});
    p.Connect({"line.port_b", "tank.port"});
    const double L = 2.0, d = 0.004, nu = 1e-4, rho = 870.0, dp = 1e5;
    p.Set("src.p", dp);
    p.Set("line.L", L);
    p.Set("line.d", d);
    p.Set("line.nu", nu);
    p.Set("line.rho", rho);
    const auto sink = RunModel(p, {"line.q0"}, Options(2.0, 0.01, 1e-8, 1e-14));
    ASSERT_FALSE(sink.times().empty());
    const double R = 128 * nu * rho * L / (M_PI * std::pow(d, 4));
    EXPECT_NEAR(At(sink, "line.q0", 2.0) / (dp / R), 1.0, 1e-6) << "n = " << n;
  }
}

TEST(HydraulicBasic, ClosedLineRingsAtItsQuarterWaveFrequency) {
  // Inviscid line, port_b blocked, the pressure at port_a ramped up over L/c (a sharp step would
  // excite the lumps' own ringing): the standing wave of a closed-open pipe has period 4 L / c with
  // c = sqrt(beta/rho); 40 lumps resolve it to a fraction of a percent.
  Pipeline p;
  p.Add("ramp", "signal.Ramp");
  p.Add("src", "hydraulic.PressureSource", {{"use_p_in", true}});
  p.Add("line", "hydraulic.Line", {{"n", 40.0}});
  p.Connect({"ramp.y", "src.p_in"});
  p.Connect({"src.port", "line.port_a"});
  const double L = 5.0, beta = 1.5e9, rho = 870.0;
  const double c = std::sqrt(beta / rho), T = 4 * L / c;
  p.Set("ramp.height", 1e6);
  p.Set("ramp.duration", L / c);
  p.Set("line.L", L);
  p.Set("line.nu", 0.0);
  p.Set("line.beta", beta);
  p.Set("line.rho", rho);
  const auto sink = RunModel(p, {"line.p40"}, Options(20 * T, T / 400, 1e-8, 1e-10));
  ASSERT_FALSE(sink.times().empty());
  const auto crossings = RisingCrossings(sink.times(), sink.Column("line.p40"), 1e6);
  ASSERT_EQ(crossings.size(), 20u);
  EXPECT_NEAR((crossings.back() - crossings.front()) / 19 / T, 1.0, 3e-3);
}

}  // namespace
}  // namespace netdae::hydtest
