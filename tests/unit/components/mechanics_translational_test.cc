// tests/unit/components/mechanics_translational_test.cc: translational mass, compliant elements,
// sources and sensors, checked at numeric points against their MSL equations and energy balances.
#include <cmath>

#include "tests/unit/components/mechanics_test_util.h"

namespace netdae::mechtest {
namespace {

TEST(MechanicsTranslational, MassAcceleratesWithTheNetForce) {
  Bench b("translational.Mass", {{"m", 2.0}, {"L", 0.4}});
  b.Set("s", 1.0).Set("v", 3.0).Set("flange_a.f", 5.0).Set("flange_b.f", -1.0);
  ASSERT_TRUE(b.Solve(true));
  EXPECT_TRUE(Near(b.Get("flange_a.s"), 0.8));
  EXPECT_TRUE(Near(b.Get("flange_b.s"), 1.2));
  EXPECT_TRUE(Near(b.Get("a"), 2.0));
  // Power in = rate of kinetic energy m*v*a.
  EXPECT_NEAR(b.PortPower("flange_a") + b.PortPower("flange_b"), 2.0 * 3.0 * 2.0, 1e-12);
}

TEST(MechanicsTranslational, SpringDamperStoresAndDissipates) {
  const double c = 1e4, d = 50.0, s_rel0 = 0.1;
  Bench b("translational.SpringDamper", {{"c", c}, {"d", d}, {"s_rel0", s_rel0}});
  b.Set("flange_a.s", 0.0).Set("flange_b.s", 0.15).SetDer("flange_a.s", 1.0).SetDer("flange_b.s", 3.0);
  ASSERT_TRUE(b.Solve(true));
  const double f = c * (0.15 - s_rel0) + d * 2.0;
  EXPECT_NEAR(b.Get("f"), f, 1e-9);
  EXPECT_NEAR(b.Get("flange_b.f"), f, 1e-9);
  EXPECT_NEAR(b.Get("flange_a.f"), -f, 1e-9);
  EXPECT_NEAR(b.PortPower("flange_a") + b.PortPower("flange_b"), c * 0.05 * 2.0 + d * 4.0, 1e-9);
}

TEST(MechanicsTranslational, SpringAndDamperAlone) {
  Bench spring("translational.Spring", {{"c", 200.0}});
  spring.Set("flange_a.s", 1.0).Set("flange_b.s", 0.5);
  ASSERT_TRUE(spring.Solve());
  EXPECT_TRUE(Near(spring.Get("f"), -100.0));

  Bench damper("translational.Damper", {{"d", 30.0}});
  damper.Set("flange_a.s", 1.0).Set("flange_b.s", 0.5).SetDer("flange_a.s", 0.0).SetDer("flange_b.s", -2.0);
  ASSERT_TRUE(damper.Solve(true));
  EXPECT_TRUE(Near(damper.Get("f"), -60.0));
  EXPECT_NEAR(damper.PortPower("flange_a") + damper.PortPower("flange_b"), 30.0 * 4.0, 1e-12);
}

TEST(MechanicsTranslational, SwitchedSpringDamperActsOnlyWhenOn) {
  for (const double on : {0.0, 1.0}) {
    Bench b("translational.SwitchedSpringDamper", {{"c", 5e6}, {"d", 2e4}});
    b.Set("on", on).Set("flange_a.s", 0.0).Set("flange_b.s", 1e-3).SetDer("flange_a.s", 0.0).SetDer("flange_b.s", 0.1);
    ASSERT_TRUE(b.Solve(true));
    EXPECT_NEAR(b.Get("f"), on * (5e6 * 1e-3 + 2e4 * 0.1), 1e-6);
  }
}

TEST(MechanicsTranslational, ForceSourcesPushTheFlange) {
  Bench f("translational.Force");
  f.Set("f", 250.0);
  ASSERT_TRUE(f.Solve());
  EXPECT_TRUE(Near(f.Get("flange.f"), -250.0));

  Bench k("translational.ConstantForce", {{"f_constant", -40.0}});
  ASSERT_TRUE(k.Solve());
  EXPECT_TRUE(Near(k.Get("flange.f"), 40.0));

  Bench fixed("translational.Fixed", {{"s0", 0.3}});
  ASSERT_TRUE(fixed.Solve());
  EXPECT_TRUE(Near(fixed.Get("flange.s"), 0.3));
}

TEST(MechanicsTranslational, PositionSourceFiltersLikeMsl) {
  Bench exact("translational.Position", {}, {{"exact", true}});
  exact.Set("s_ref", 0.7);
  ASSERT_TRUE(exact.Solve());
  EXPECT_TRUE(Near(exact.Get("flange.s"), 0.7));
  EXPECT_TRUE(exact.component().initial_equations().empty());

  const double f_crit = 10.0, w_crit = 2 * M_PI * f_crit;
  Bench filt("translational.Position", {{"f_crit", f_crit}});
  filt.Set("s_ref", 0.7).Set("s", 0.5).Set("v", 0.2);
  ASSERT_TRUE(filt.Solve());
  EXPECT_NEAR(filt.Get("a"), ((0.7 - 0.5) * w_crit - 1.3617 * 0.2) * (w_crit / 0.6180), 1e-9);
  EXPECT_EQ(filt.component().initial_equations().size(), 1u);  // s = s_ref at the start
}

TEST(MechanicsTranslational, SpeedSourceFiltersLikeMsl) {
  Bench exact("translational.Speed", {}, {{"exact", true}});
  exact.Set("v_ref", 1.5).Set("s", 0.0);
  ASSERT_TRUE(exact.Solve());
  EXPECT_TRUE(Near(exact.Get("v"), 1.5));
  EXPECT_TRUE(Near(exact.Get("flange.s"), 0.0));

  const double f_crit = 5.0;
  Bench filt("translational.Speed", {{"f_crit", f_crit}});
  filt.Set("v_ref", 1.5).Set("v", 1.0).Set("s", 0.0);
  ASSERT_TRUE(filt.Solve());
  EXPECT_NEAR(filt.Get("a"), 0.5 * 2 * M_PI * f_crit, 1e-12);
  EXPECT_EQ(filt.component().initial_equations().size(), 1u);  // v = v_ref at the start
}

TEST(MechanicsTranslational, ForceAndPowerSensorsReadWhatFlowsThrough) {
  Bench f("translational.ForceSensor");
  f.Set("flange_a.s", 2.0).SetDer("flange_a.s", -0.5).Set("flange_a.f", 900.0);
  ASSERT_TRUE(f.Solve(true));
  EXPECT_TRUE(Near(f.Get("f"), 900.0));
  EXPECT_TRUE(Near(f.Get("flange_b.f"), -900.0));
  EXPECT_TRUE(Near(f.Get("flange_b.s"), 2.0));

  Bench p("translational.PowerSensor");
  p.Set("flange_a.s", 2.0).SetDer("flange_a.s", -0.5).Set("flange_a.f", 900.0);
  ASSERT_TRUE(p.Solve(true));
  EXPECT_TRUE(Near(p.Get("power"), -450.0));
}

TEST(MechanicsTranslational, AbsoluteAndRelativeSensorsTakeNoForce) {
  Bench pos("translational.PositionSensor");
  pos.Set("flange.s", 0.25);
  ASSERT_TRUE(pos.Solve());
  EXPECT_TRUE(Near(pos.Get("s"), 0.25));
  EXPECT_TRUE(Near(pos.Get("flange.f"), 0.0));

  Bench speed("translational.SpeedSensor");
  speed.Set("flange.s", 0.0).SetDer("flange.s", 1.1);
  ASSERT_TRUE(speed.Solve());
  EXPECT_TRUE(Near(speed.Get("v"), 1.1));

  Bench acc("translational.AccSensor");
  acc.Set("flange.s", 0.0).SetDer("flange.s", 1.1).SetDer("v", -9.81);
  ASSERT_TRUE(acc.Solve());
  EXPECT_TRUE(Near(acc.Get("a"), -9.81));

  Bench rel("translational.RelPositionSensor");
  rel.Set("flange_a.s", 0.2).Set("flange_b.s", 0.5);
  ASSERT_TRUE(rel.Solve());
  EXPECT_TRUE(Near(rel.Get("s_rel"), 0.3));
  EXPECT_TRUE(Near(rel.Get("flange_b.f"), 0.0));

  Bench rel_v("translational.RelSpeedSensor");
  rel_v.Set("flange_a.s", 0.2).Set("flange_b.s", 0.5).SetDer("flange_a.s", 1.0).SetDer("flange_b.s", 0.25);
  ASSERT_TRUE(rel_v.Solve(true));
  EXPECT_TRUE(Near(rel_v.Get("v_rel"), -0.75));
}

}  // namespace
}  // namespace netdae::mechtest
