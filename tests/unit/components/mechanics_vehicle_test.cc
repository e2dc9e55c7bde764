// tests/unit/components/mechanics_vehicle_test.cc: rimpull and kinematics of the wheel, the tyre's
// traction law, the vehicle body's road loads, and the power balance of the differential and final drive.
#include <cmath>

#include "tests/unit/components/mechanics_test_util.h"

namespace netdae::mechtest {
namespace {

TEST(MechanicsVehicle, WheelRimpullIsTorqueOverRadius) {
  const double radius = 0.8;
  Bench b("vehicle.Wheel", {{"radius", radius}});
  b.Set("flangeR.phi", 2.0).SetDer("flangeR.phi", 5.0).Set("flangeR.tau", 1000.0);
  ASSERT_TRUE(b.Solve(true));
  EXPECT_TRUE(Near(b.Get("F"), 1000.0 / radius));
  EXPECT_TRUE(Near(b.Get("flangeT.s"), 1.6));
  EXPECT_TRUE(Near(b.GetDer("flangeT.s"), radius * 5.0));  // MODELS.md (2.2): V = R*N, N in rad/s
  EXPECT_NEAR(b.PortPower("flangeR") + b.PortPower("flangeT"), 0.0, 1e-12);
}

TEST(MechanicsVehicle, TireTractionSaturatesAndDissipatesSlipPower) {
  const double radius = 0.8, mu = 0.65, kappa_s = 0.1, f_z = 6e4;
  for (const double w : {5.5, 4.5, 12.0}) {
    Bench b("vehicle.Tire", {{"radius", radius}, {"mu_pk", mu}, {"kappa_s", kappa_s}});
    b.Set("F_z", f_z).Set("flangeR.phi", 0.0).Set("flangeT.s", 0.0).SetDer("flangeR.phi", w).SetDer("flangeT.s", 4.0);
    ASSERT_TRUE(b.Solve());
    const double kappa = (w * radius - 4.0) / 4.0;
    EXPECT_NEAR(b.Get("kappa"), kappa, 1e-12);
    EXPECT_NEAR(b.Get("F"), mu * f_z * std::tanh(kappa / kappa_s), 1e-6);
    EXPECT_LE(std::fabs(b.Get("F")), mu * f_z);
    EXPECT_GE(b.PortPower("flangeR") + b.PortPower("flangeT"), 0.0);
  }
}

TEST(MechanicsVehicle, VehicleLongitudinalRoadLoads) {
  const double m = 20000.0, payload = 5000.0, f_rr = 0.03, g = 9.80665, grade = 0.1, v = 2.0, f = 40000.0;
  Bench b("vehicle.VehicleLongitudinal", {{"m", m}, {"f_rr", f_rr}});
  b.Set("grade", grade).Set("payload", payload).Set("flange.f", f).Set("s", 0.0).Set("v", v);
  ASSERT_TRUE(b.Solve());
  const double M = m + payload, theta = std::atan(grade);
  const double res = M * g * (f_rr * std::cos(theta) * std::tanh(v / 0.1) + std::sin(theta));
  EXPECT_NEAR(b.Get("F_res"), res, 1e-6);
  EXPECT_NEAR(b.Get("a"), (f - res) / M, 1e-12);
  EXPECT_TRUE(Near(b.Get("flange.s"), 0.0));
}

TEST(MechanicsVehicle, VehicleLongitudinalDrawbarResists) {
  Bench b("vehicle.VehicleLongitudinal", {{"m", 1000.0}, {"f_rr", 0.0}}, {{"useDrawbar", true}});
  b.Set("grade", 0.0).Set("payload", 0.0).Set("F_drawbar", 3000.0).Set("flange.f", 5000.0).Set("s", 0.0).Set("v", 1.0);
  ASSERT_TRUE(b.Solve());
  EXPECT_NEAR(b.Get("a"), 2.0, 1e-12);
}

TEST(MechanicsVehicle, OpenDifferentialSplitsTorqueEquallyAndPassesPower) {
  const double ratio = 3.6;
  Bench b("vehicle.OpenDifferential", {{"ratio", ratio}});
  b.Set("flange_left.phi", 1.0).Set("flange_right.phi", 1.5).SetDer("flange_left.phi", 9.0);
  b.SetDer("flange_right.phi", 11.0).Set("flange_in.tau", 200.0);
  ASSERT_TRUE(b.Solve(true));
  EXPECT_TRUE(Near(b.GetDer("flange_in.phi"), ratio * 10.0));
  EXPECT_TRUE(Near(b.Get("flange_left.tau"), -ratio * 100.0));
  EXPECT_TRUE(Near(b.Get("flange_right.tau"), -ratio * 100.0));
  EXPECT_NEAR(b.PortPower("flange_in") + b.PortPower("flange_left") + b.PortPower("flange_right"), 0.0, 1e-9);
}

TEST(MechanicsVehicle, FinalDriveMultipliesTorqueWithItsEfficiency) {
  const double ratio = 6.4, eta = 0.95;
  for (const double tau_a : {300.0, -300.0}) {
    Bench b("vehicle.FinalDrive", {{"ratio", ratio}, {"eta", eta}});
    b.Set("flange_a.phi", 0.0).Set("w_a", 120.0).Set("flange_a.tau", tau_a);
    ASSERT_TRUE(b.Solve(true));
    const double p_a = b.PortPower("flange_a"), p_b = b.PortPower("flange_b");
    if (tau_a > 0) {
      EXPECT_NEAR(b.Get("flange_b.tau"), -ratio * eta * tau_a, 1e-9);
      EXPECT_NEAR(-p_b, eta * p_a, 1e-9);
    } else {
      EXPECT_NEAR(-p_a, eta * p_b, 1e-9);  // driven from the wheel (engine braking)
    }
    EXPECT_TRUE(Near(b.GetDer("flange_b.phi"), 120.0 / ratio));
  }
}

}  // namespace
}  // namespace netdae::mechtest
