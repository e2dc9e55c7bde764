// tests/unit/components/mechanics_rotational_test.cc: gears, planetary, belt, flywheel, loads and
// sensors of the rotational family, checked at numeric points: power conservation of the ideal
// elements, the loss of the lossy ones in every quadrant, and analytic values.
#include <cmath>

#include "tests/unit/components/mechanics_test_util.h"

namespace netdae::mechtest {
namespace {

TEST(MechanicsRotational, IdealGearPassesPowerExactly) {
  for (const double ratio : {3.5, -1.0, 0.25}) {
    Bench b("rotational.IdealGear", {{"ratio", ratio}});
    b.Set("flange_b.phi", 0.3).SetDer("flange_b.phi", 2.0).Set("flange_a.tau", 5.0);
    ASSERT_TRUE(b.Solve(/*kinematics=*/true));
    EXPECT_TRUE(Near(b.Get("flange_a.phi"), ratio * 0.3));
    EXPECT_TRUE(Near(b.GetDer("flange_a.phi"), ratio * 2.0));
    EXPECT_TRUE(Near(b.Get("flange_b.tau"), -ratio * 5.0));
    EXPECT_NEAR(b.PortPower("flange_a") + b.PortPower("flange_b"), 0.0, 1e-12) << "ratio " << ratio;
  }
}

// Power into the gear at flange_a and at flange_b for flange_a speed w_a and torque tau_a.
struct GearPoint {
  double p_a, p_b, loss_power;
};
// rotational.LossyGear here is the regularized element (regularized = true); the MSL element with
// its stuck mode is tested by simulation in mechanics_gear_test.cc.
GearPoint LossyPoint(const std::string& type, std::map<std::string, double> params, double w_a, double tau_a) {
  Bench b(type, std::move(params), {{"regularized", true}});
  b.Set("flange_a.phi", 0.0).Set("w_a", w_a).Set("flange_a.tau", tau_a);
  EXPECT_TRUE(b.Solve(true));
  return {b.PortPower("flange_a"), b.PortPower("flange_b"), b.Get("lossPower")};
}

TEST(MechanicsRotational, LossyGearLossIsOneMinusEfficiencyOfPowerInInAllFourQuadrants) {
  const double eta1 = 0.9, eta2 = 0.8;
  for (const double w_a : {100.0, -100.0}) {
    for (const double tau_a : {50.0, -50.0}) {
      const GearPoint g = LossyPoint("rotational.LossyGear", {{"ratio", 2.0}, {"eta_mf1", eta1}, {"eta_mf2", eta2}},
                                     w_a, tau_a);
      const double loss = g.p_a + g.p_b;
      if (tau_a * w_a > 0) {  // flange_a drives
        EXPECT_NEAR(loss, (1 - eta1) * g.p_a, 1e-9) << "w_a " << w_a << " tau_a " << tau_a;
        EXPECT_NEAR(-g.p_b, eta1 * g.p_a, 1e-9);
      } else {  // flange_b drives
        EXPECT_GT(g.p_b, 0.0);
        EXPECT_NEAR(loss, (1 - eta2) * g.p_b, 1e-9) << "w_a " << w_a << " tau_a " << tau_a;
        EXPECT_NEAR(-g.p_a, eta2 * g.p_b, 1e-9);
      }
      EXPECT_NEAR(g.loss_power, loss, 1e-9);
    }
  }
}

TEST(MechanicsRotational, LossyGearNeverGeneratesPowerInsideTheRegularization) {
  // Near p_a = 0 the two quadrants blend; the loss must stay >= 0 there too.
  for (const double p : {-5.0, -1.0, -0.3, -1e-3, 0.0, 1e-3, 0.3, 1.0, 5.0}) {
    const GearPoint g = LossyPoint("rotational.LossyGear", {{"ratio", 3.0}, {"eta_mf1", 0.7}, {"eta_mf2", 0.6}},
                                   2.0, p / 2.0);
    EXPECT_GE(g.loss_power, -1e-12) << "p_a " << p;
    EXPECT_NEAR(g.loss_power, g.p_a + g.p_b, 1e-12);
  }
}

TEST(MechanicsRotational, LossyGearBearingFrictionOpposesTheRotation) {
  for (const double w_a : {40.0, -40.0}) {
    const GearPoint g = LossyPoint("rotational.LossyGear", {{"ratio", 2.0}, {"tau_bf1", 2.0}, {"tau_bf2", 2.0}}, w_a,
                                   100.0);
    EXPECT_NEAR(g.loss_power, 2.0 * std::fabs(w_a), 1e-9);
  }
}

TEST(MechanicsRotational, IdealPlanetaryPassesPowerAndSplitsTorqueByTeeth) {
  const double ratio = 1.5;  // SimpleGearShift: 75 ring / 50 sun teeth
  Bench b("rotational.IdealPlanetary", {{"ratio", ratio}});
  b.Set("sun.phi", 0.7).Set("ring.phi", -0.2).SetDer("sun.phi", 12.0).SetDer("ring.phi", -3.0).Set("sun.tau", 4.0);
  ASSERT_TRUE(b.Solve(true));
  EXPECT_NEAR(b.GetDer("carrier.phi"), (12.0 + ratio * -3.0) / (1 + ratio), 1e-12);
  EXPECT_NEAR(b.Get("ring.tau"), ratio * 4.0, 1e-12);
  EXPECT_NEAR(b.Get("carrier.tau"), -(1 + ratio) * 4.0, 1e-12);
  EXPECT_NEAR(b.PortPower("sun") + b.PortPower("ring") + b.PortPower("carrier"), 0.0, 1e-12);
}

TEST(MechanicsRotational, IdealPlanetaryWithRingHeldReducesByOnePlusRatio) {
  // MODELS.md B2 case C and SimpleGearShift phase 1: ring fixed, sun in, carrier out.
  Bench b("rotational.IdealPlanetary", {{"ratio", 81.0 / 15.0}});
  b.Set("ring.phi", 0.0).SetDer("ring.phi", 0.0).Set("sun.phi", 0.0).SetDer("sun.phi", 6.4);
  b.Set("sun.tau", 10.0);
  ASSERT_TRUE(b.Solve(true));
  EXPECT_NEAR(b.GetDer("carrier.phi"), 6.4 / (1 + 81.0 / 15.0), 1e-12);
  EXPECT_NEAR(-b.Get("carrier.tau") / b.Get("sun.tau"), 1 + 81.0 / 15.0, 1e-12);
}

TEST(MechanicsRotational, BeltPulleyCarriesNoTorqueAtZeroStretch) {
  const double r_a = 0.1, r_b = 0.05;
  Bench b("rotational.BeltPulley", {{"r_a", r_a}, {"r_b", r_b}});
  // Angles and speeds in the belt ratio: no stretch, no stretch rate.
  b.Set("flange_a.phi", 1.0).Set("flange_b.phi", 2.0).SetDer("flange_a.phi", 10.0).SetDer("flange_b.phi", 20.0);
  ASSERT_TRUE(b.Solve(true));
  EXPECT_TRUE(Near(b.Get("e"), 0.0));
  EXPECT_TRUE(Near(b.Get("F"), 0.0));
  EXPECT_TRUE(Near(b.Get("flange_a.tau"), 0.0));
  EXPECT_TRUE(Near(b.Get("flange_b.tau"), 0.0));
}

TEST(MechanicsRotational, BeltPulleyStretchHoldsTheDriverBackAndDragsTheDriven) {
  const double r_a = 0.1, r_b = 0.05, c = 5e6, d = 500.0;
  Bench b("rotational.BeltPulley", {{"r_a", r_a}, {"r_b", r_b}, {"c", c}, {"d", d}});
  const double phi_b = 2.0 - 1e-4, w_b = 19.9;  // flange_a ahead: the belt is stretched and stretching
  b.Set("flange_a.phi", 1.0).Set("flange_b.phi", phi_b).SetDer("flange_a.phi", 10.0).SetDer("flange_b.phi", w_b);
  ASSERT_TRUE(b.Solve(true));
  const double e = r_a * 1.0 - r_b * phi_b, e_dot = r_a * 10.0 - r_b * w_b, f = c * e + d * e_dot;
  EXPECT_NEAR(b.Get("F"), f, 1e-9 * f);
  // Torque on the shafts is minus the flange torque: the belt retards shaft a and drives shaft b.
  EXPECT_NEAR(b.Get("flange_a.tau"), r_a * f, 1e-9 * f);
  EXPECT_NEAR(b.Get("flange_b.tau"), -r_b * f, 1e-9 * f);
  EXPECT_GT(b.Get("flange_a.tau"), 0.0);
  // Power in = rate of stored energy c*e*e_dot + dissipation d*e_dot^2 (ASV eq 9 belt terms).
  EXPECT_NEAR(b.PortPower("flange_a") + b.PortPower("flange_b"), c * e * e_dot + d * e_dot * e_dot, 1e-9 * f);
}

TEST(MechanicsRotational, FlywheelReportsEnergyAndStateOfCharge) {
  const double J = 0.37, w = 400.0, w_rated = 800.0;
  Bench b("rotational.Flywheel", {{"J", J}, {"c0", 0.5}, {"c1", 1e-3}, {"w_rated", w_rated}});
  b.Set("w", w).Set("flange_a.tau", 3.0).Set("flange_b.tau", -1.0).Set("flange_a.phi", 0.0);
  ASSERT_TRUE(b.Solve(true));
  EXPECT_TRUE(Near(b.Get("E"), J * w * w / 2));  // 29.6 kJ, MODELS.md A4
  EXPECT_TRUE(Near(b.Get("SOC"), w / w_rated));
  const double drag = 0.5 * std::tanh(w / 0.1) + 1e-3 * w;
  EXPECT_NEAR(b.Get("tau_drag"), drag, 1e-12);
  EXPECT_NEAR(b.Get("a"), (3.0 - 1.0 - drag) / J, 1e-12);
  // dE/dt = power in - drag loss.
  EXPECT_NEAR(J * w * b.Get("a"), b.PortPower("flange_a") + b.PortPower("flange_b") - b.Get("lossPower"), 1e-9);
}

TEST(MechanicsRotational, FlywheelDragOpposesRotationInBothDirections) {
  for (const double w : {50.0, -50.0}) {
    Bench b("rotational.Flywheel", {{"c0", 0.2}, {"c1", 1e-2}});
    b.Set("w", w).Set("flange_a.tau", 0.0).Set("flange_b.tau", 0.0).Set("flange_a.phi", 0.0);
    ASSERT_TRUE(b.Solve());
    EXPECT_LT(b.Get("a") * w, 0.0);
    EXPECT_GT(b.Get("lossPower"), 0.0);
  }
}

TEST(MechanicsRotational, QuadraticSpeedDependentTorqueFollowsMsl) {
  const double tau_nominal = -20.0, w_nominal = 10.471975511966;  // SimpleGearShift load
  for (const bool direction : {true, false}) {
    for (const double w : {5.0, -5.0}) {
      Bench b("rotational.QuadraticSpeedDependentTorque", {{"tau_nominal", tau_nominal}, {"w_nominal", w_nominal}},
              {{"TorqueDirection", direction}});
      b.Set("phi", 0.0).Set("w", w);
      ASSERT_TRUE(b.Solve());
      const double x = w / w_nominal;
      const double tau = direction ? tau_nominal * x * x : tau_nominal * x * std::fabs(x);
      EXPECT_NEAR(b.Get("flange.tau"), -tau, 1e-12) << "direction " << direction << " w " << w;
    }
  }
}

TEST(MechanicsRotational, ParasiticLoadAbsorbsCubicPowerInBothDirections) {
  const double c = 2.69e-3;
  for (const double w : {188.5, -188.5}) {
    Bench b("rotational.ParasiticLoad", {{"c", c}});
    b.Set("flange.phi", 0.0).SetDer("flange.phi", w);
    ASSERT_TRUE(b.Solve());
    EXPECT_NEAR(b.Get("tau"), -c * w * std::fabs(w), 1e-12);
    EXPECT_NEAR(std::fabs(b.Get("tau")), 95.5, 0.2);  // MODELS.md B4: 95.5 N*m at rated speed
    EXPECT_NEAR(b.PortPower("flange"), c * std::pow(std::fabs(w), 3), 1e-9);
    EXPECT_NEAR(b.Get("lossPower"), b.PortPower("flange"), 1e-9);
  }
}

TEST(MechanicsRotational, TorqueAndPowerSensorsReadWhatFlowsThrough) {
  Bench t("rotational.TorqueSensor");
  t.Set("flange_a.phi", 0.4).SetDer("flange_a.phi", 7.0).Set("flange_a.tau", 12.0);
  ASSERT_TRUE(t.Solve(true));
  EXPECT_TRUE(Near(t.Get("tau"), 12.0));
  EXPECT_TRUE(Near(t.Get("flange_b.tau"), -12.0));
  EXPECT_TRUE(Near(t.GetDer("flange_b.phi"), 7.0));
  EXPECT_NEAR(t.PortPower("flange_a") + t.PortPower("flange_b"), 0.0, 1e-12);

  Bench p("rotational.PowerSensor");
  p.Set("flange_a.phi", 0.4).SetDer("flange_a.phi", 7.0).Set("flange_a.tau", 12.0);
  ASSERT_TRUE(p.Solve(true));
  EXPECT_TRUE(Near(p.Get("power"), 84.0));
  EXPECT_TRUE(Near(p.Get("flange_b.tau"), -12.0));
}

TEST(MechanicsRotational, AbsoluteAndRelativeSensorsTakeNoTorque) {
  Bench angle("rotational.AngleSensor");
  angle.Set("flange.phi", 1.25);
  ASSERT_TRUE(angle.Solve());
  EXPECT_TRUE(Near(angle.Get("phi"), 1.25));
  EXPECT_TRUE(Near(angle.Get("flange.tau"), 0.0));

  Bench speed("rotational.SpeedSensor");
  speed.Set("flange.phi", 0.0).SetDer("flange.phi", -3.0);
  ASSERT_TRUE(speed.Solve());
  EXPECT_TRUE(Near(speed.Get("w"), -3.0));
  EXPECT_TRUE(Near(speed.Get("flange.tau"), 0.0));

  Bench acc("rotational.AccSensor");
  acc.Set("flange.phi", 0.0).SetDer("flange.phi", 2.0).SetDer("w", 4.5);
  ASSERT_TRUE(acc.Solve());
  EXPECT_TRUE(Near(acc.Get("a"), 4.5));
  EXPECT_TRUE(Near(acc.Get("w"), 2.0));

  Bench rel("rotational.RelSpeedSensor");
  rel.Set("flange_a.phi", 1.0).Set("flange_b.phi", 3.0).SetDer("flange_a.phi", 5.0).SetDer("flange_b.phi", 2.0);
  ASSERT_TRUE(rel.Solve(true));
  EXPECT_TRUE(Near(rel.Get("w_rel"), -3.0));
  EXPECT_TRUE(Near(rel.Get("flange_a.tau"), 0.0));
  EXPECT_TRUE(Near(rel.Get("flange_b.tau"), 0.0));

  Bench rel_angle("rotational.RelAngleSensor");
  rel_angle.Set("flange_a.phi", 1.0).Set("flange_b.phi", 3.0);
  ASSERT_TRUE(rel_angle.Solve());
  EXPECT_TRUE(Near(rel_angle.Get("phi_rel"), 2.0));
}

}  // namespace
}  // namespace netdae::mechtest
