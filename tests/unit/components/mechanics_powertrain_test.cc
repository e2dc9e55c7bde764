// tests/unit/components/mechanics_powertrain_test.cc: CVT efficiency in every quadrant, the torque
// converter against its maps, the engine's torque, fuel and BSFC, and the loader's converter stall
// speed from the engine, fan and converter together (MODELS.md B4/B5).
#include <cmath>

#include "core/base/error.h"
#include "tests/unit/components/mechanics_test_util.h"

namespace netdae::mechtest {
namespace {

TEST(MechanicsPowertrain, CvtPassesEtaOfThePowerInInAllFourQuadrants) {
  const double eta = 0.9, r = 2.0;
  for (const double w_a : {100.0, -100.0}) {
    for (const double tau_a : {50.0, -50.0}) {
      Bench b("powertrain.CVT", {{"eta", eta}});
      b.Set("r", r).Set("flange_a.phi", 0.0).Set("flange_b.phi", 0.0).SetDer("flange_a.phi", w_a);
      b.Set("flange_a.tau", tau_a);
      ASSERT_TRUE(b.Solve());
      EXPECT_TRUE(Near(b.Get("w_b"), r * w_a));
      const double p_a = b.PortPower("flange_a"), p_b = b.PortPower("flange_b");
      if (p_a > 0) {
        EXPECT_NEAR(-p_b, eta * p_a, 1e-9);
      } else {
        EXPECT_NEAR(-p_a, eta * p_b, 1e-9);
      }
      EXPECT_NEAR(b.Get("lossPower"), p_a + p_b, 1e-9);
      EXPECT_GT(b.Get("lossPower"), 0.0);
    }
  }
}

TEST(MechanicsPowertrain, CvtTorqueScalesWithTheInverseRatio) {
  Bench b("powertrain.CVT", {{"eta", 1.0}});
  b.Set("r", 0.5).Set("flange_a.phi", 0.0).Set("flange_b.phi", 0.0).SetDer("flange_a.phi", 300.0);
  b.Set("flange_a.tau", 40.0);
  ASSERT_TRUE(b.Solve());
  EXPECT_TRUE(Near(b.Get("flange_b.tau"), -80.0));
  EXPECT_TRUE(Near(b.Get("w_b"), 150.0));
}

struct ConverterPoint {
  double sr, tr, k;
};

TEST(MechanicsPowertrain, TorqueConverterReproducesItsMapsAtFixedSpeedRatios) {
  // MODELS.md B4 maps (the defaults), at table rows and between them.
  const ConverterPoint points[] = {{-0.2, 2.8, 1.05}, {0.0, 2.5, 1.0},   {0.3, 1.975, 0.975}, {0.4, 1.8, 0.96},
                                   {0.8, 1.08, 0.74}, {0.95, 1.0, 0.35}, {1.2, 1.0, -0.75}};
  const double lambda0 = 0.0225, w_p = 200.0;
  for (const ConverterPoint& pt : points) {
    Bench b("powertrain.TorqueConverter", {{"w_eps", 1e-6}});
    b.Set("lock", 0.0).Set("impeller.phi", 0.0).Set("turbine.phi", 0.0);
    b.SetDer("impeller.phi", w_p).SetDer("turbine.phi", pt.sr * w_p);
    ASSERT_TRUE(b.Solve());
    const double t_p = lambda0 * pt.k * w_p * w_p;
    EXPECT_NEAR(b.Get("SR"), pt.sr, 1e-12);
    EXPECT_NEAR(b.Get("impeller.tau"), t_p, 1e-9 * std::fabs(t_p) + 1e-9) << "SR " << pt.sr;
    EXPECT_NEAR(b.Get("turbine.tau"), -pt.tr * t_p, 1e-9 * std::fabs(t_p) + 1e-9) << "SR " << pt.sr;
    EXPECT_NEAR(b.Get("eta"), pt.sr * pt.tr, 1e-12);
    EXPECT_NEAR(b.Get("lossPower"), t_p * w_p * (1 - pt.sr * pt.tr), 1e-6);
  }
}

TEST(MechanicsPowertrain, TorqueConverterLockUpTransmitsItsCapacityWhenSlipping) {
  Bench b("powertrain.TorqueConverter", {{"tau_lock_max", 2500.0}, {"w_lock", 1.0}});
  b.Set("lock", 0.6).Set("impeller.phi", 0.0).Set("turbine.phi", 0.0);
  b.SetDer("impeller.phi", 200.0).SetDer("turbine.phi", 150.0);
  ASSERT_TRUE(b.Solve());
  EXPECT_NEAR(b.Get("tau_lock"), 0.6 * 2500.0, 1e-9);
  EXPECT_NEAR(b.Get("impeller.tau") - b.Get("tau_p"), 1500.0, 1e-9);
  EXPECT_NEAR(b.Get("turbine.tau") + b.Get("tau_t"), -1500.0, 1e-9);
}

TEST(MechanicsPowertrain, TorqueConverterWithoutLockUpHasNoLockInput) {
  Bench b("powertrain.TorqueConverter", {}, {{"useLockUp", false}});
  EXPECT_EQ(b.component().FindPort("lock"), nullptr);
  b.Set("impeller.phi", 0.0).Set("turbine.phi", 0.0).SetDer("impeller.phi", 100.0).SetDer("turbine.phi", 100.0);
  ASSERT_TRUE(b.Solve());
  EXPECT_TRUE(Near(b.Get("tau_lock"), 0.0));
}

// Full-load lug torque of the default curve (MODELS.md B4), rpm -> rad/s.
double Lug(double w) {
  const double rpm[] = {800, 1000, 1200, 1400, 1600, 1800, 1900, 2000, 2050};
  const double tau[] = {850, 1150, 1330, 1380, 1300, 1130, 1000, 450, 0};
  for (int i = 0; i + 1 < 9; ++i) {
    const double w0 = rpm[i] * M_PI / 30, w1 = rpm[i + 1] * M_PI / 30;
    if (w >= w0 && w <= w1) return tau[i] + (w - w0) / (w1 - w0) * (tau[i + 1] - tau[i]);
  }
  return w < 800 * M_PI / 30 ? 850 : 0;
}

TEST(MechanicsPowertrain, EngineTorqueResponseFrictionFuelAndBsfc) {
  const double w = 150.0, tau_comb = 400.0, u = 0.5;
  Bench b("powertrain.Engine");
  b.Set("throttle", u).Set("flange.phi", 0.0).SetDer("flange.phi", w).Set("tau_comb", tau_comb).Set("m_fuel", 0.1);
  ASSERT_TRUE(b.Solve());
  EXPECT_NEAR(b.Get("tau_max"), Lug(w), 1e-9);
  EXPECT_NEAR(b.GetDer("tau_comb"), (u * Lug(w) - tau_comb) / 0.05, 1e-6);
  const double tau = tau_comb - (1 - u) * (30.0 * std::tanh(w / 1.0) + 0.25 * w);
  EXPECT_NEAR(b.Get("tau"), tau, 1e-9);
  EXPECT_NEAR(b.Get("flange.tau"), -tau, 1e-9);
  const double fuel_rate = 2.0 * 0.84 / 3600 * std::pow(w / (800 * M_PI / 30), 1.5) + tau_comb * w / (0.46 * 42.8e6);
  EXPECT_NEAR(b.Get("fuel_rate"), fuel_rate, 1e-15);
  EXPECT_NEAR(b.GetDer("m_fuel"), fuel_rate, 1e-15);
  EXPECT_TRUE(Near(b.Get("fuel"), 0.1));
  EXPECT_NEAR(b.Get("bsfc"), fuel_rate / (tau * w), 1e-18);
}

TEST(MechanicsPowertrain, EngineBsfcAtRatedIsAbout209GramsPerKilowattHour) {
  // MODELS.md B4: 1,130 N*m at 1,800 rpm, Willans fuel data giving 209 g/kWh.
  const double w = 1800 * M_PI / 30;
  Bench b("powertrain.Engine");
  b.Set("throttle", 1.0).Set("flange.phi", 0.0).SetDer("flange.phi", w).SetDer("tau_comb", 0.0);
  ASSERT_TRUE(b.Solve());
  EXPECT_NEAR(b.Get("tau"), 1130.0, 1e-9);
  EXPECT_NEAR(b.Get("P"), 213e3, 0.5e3);
  EXPECT_NEAR(b.Get("bsfc") * 3.6e9, 209.0, 2.0);  // kg/J -> g/kWh
}

TEST(MechanicsPowertrain, EngineThrottleIsClampedAndAClosedThrottleMotors) {
  for (const double throttle : {1.7, -0.2}) {
    Bench b("powertrain.Engine");
    b.Set("throttle", throttle).Set("flange.phi", 0.0).SetDer("flange.phi", 100.0).Set("tau_comb", 0.0);
    ASSERT_TRUE(b.Solve());
    const double u = throttle > 1 ? 1.0 : 0.0;
    EXPECT_TRUE(Near(b.Get("u"), u));
    EXPECT_NEAR(b.Get("tau"), -(1 - u) * (30.0 * std::tanh(100.0) + 0.25 * 100.0), 1e-9);
  }
}

TEST(MechanicsPowertrain, EngineFuelMapIsInterpolatedBilinearly) {
  const model::Table map = {{0, 0, 1000}, {100, 0.001, 0.005}, {200, 0.002, 0.010}};
  Bench b("powertrain.Engine", {}, {{"fuel_map", map}});
  b.Set("throttle", 1.0).Set("flange.phi", 0.0).SetDer("flange.phi", 150.0).Set("tau_comb", 500.0);
  ASSERT_TRUE(b.Solve());
  EXPECT_NEAR(b.Get("fuel_rate"), 0.0045, 1e-15);
}

TEST(MechanicsPowertrain, BadTablesAreLoadErrorsNamingTheParameter) {
  sym::Context ctx;
  model::ComponentContext cc(ctx, "eng", "powertrain.Engine",
                             {{"tau_max_table", model::Table{{100, 500}, {90, 600}, {200, 0}}}});
  try {
    Library().Create("powertrain.Engine", cc);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(e.message().find("parameter 'tau_max_table' of 'eng' (powertrain.Engine)"), std::string::npos)
        << e.message();
    EXPECT_NE(e.message().find("strictly increasing"), std::string::npos) << e.message();
    EXPECT_EQ(e.where().pointer, "/params/tau_max_table");
  }
  model::ComponentContext tc(ctx, "tc", "powertrain.TorqueConverter", {{"k_table", model::Table{{0, 1, 2}}}});
  EXPECT_THROW(Library().Create("powertrain.TorqueConverter", tc), Error);
}

TEST(MechanicsPowertrain, LoaderConverterStallsNear1900Rpm) {
  // MODELS.md B5 component check: full throttle, turbine held, fan load on the crank.
  auto excess = [](double w) {
    Bench eng("powertrain.Engine");
    eng.Set("throttle", 1.0).Set("flange.phi", 0.0).SetDer("flange.phi", w).SetDer("tau_comb", 0.0);
    Bench fan("rotational.ParasiticLoad");
    fan.Set("flange.phi", 0.0).SetDer("flange.phi", w);
    Bench tc("powertrain.TorqueConverter");
    tc.Set("lock", 0.0).Set("impeller.phi", 0.0).Set("turbine.phi", 0.0).SetDer("impeller.phi", w);
    tc.SetDer("turbine.phi", 0.0);
    EXPECT_TRUE(eng.Solve() && fan.Solve() && tc.Solve());
    return eng.Get("tau") - fan.Get("flange.tau") - tc.Get("impeller.tau");
  };
  double lo = 1500 * M_PI / 30, hi = 2050 * M_PI / 30;
  ASSERT_GT(excess(lo), 0.0);
  ASSERT_LT(excess(hi), 0.0);
  for (int i = 0; i < 40; ++i) {
    const double mid = 0.5 * (lo + hi);
    (excess(mid) > 0 ? lo : hi) = mid;
  }
  EXPECT_NEAR(lo * 30 / M_PI, 1900.0, 60.0);
}

}  // namespace
}  // namespace netdae::mechtest
