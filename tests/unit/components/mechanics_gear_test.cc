// tests/unit/components/mechanics_gear_test.cc: the MSL rotational.LossyGear (lossTable, four
// quadrants of the power flow, stuck/rolling modes) simulated against MSL's formulas and analytic
// break-away torques, and the filtered Position sources starting on their reference (MSL's initial
// equation phi = phi_ref, s = s_ref).
#include <algorithm>
#include <cmath>

#include "tests/integration/pipeline_util.h"
#include "tests/unit/components/mechanics_test_util.h"

namespace netdae::mechtest {
namespace {

using netdae::testing::At;
using netdae::testing::EventNear;
using netdae::testing::Options;
using netdae::testing::Pipeline;

// ---------------------------------------------------------------------------------------------
// Library checks

TEST(MechanicsGear, LossyGearIsTheMslElementByDefaultAndTheRegularizedOneByName) {
  const model::ComponentType* t = Library().Find("rotational.LossyGear");
  ASSERT_NE(t, nullptr);
  EXPECT_NE(t->source.find("Modelica.Mechanics.Rotational.Components.LossyGear"), std::string::npos);
  EXPECT_NE(t->equations.find("startForward"), std::string::npos);
  EXPECT_NE(t->equations.find("tanh"), std::string::npos);
  sym::Context ctx;
  for (const bool regularized : {false, true}) {
    model::ComponentContext cc(ctx, regularized ? "r" : "m", "rotational.LossyGear",
                               {{"regularized", regularized},
                                {"lossTable", model::Table{{0, 0.9, 0.8, 0.1, 0.2}, {10, 0.8, 0.7, 0.2, 0.3}}}});
    const auto comp = Library().Create("rotational.LossyGear", cc);
    const Balance b = Count(*comp);
    EXPECT_EQ(b.equations + static_cast<int>(comp->discrete_equations().size()), b.variables - b.flows - b.inputs)
        << "regularized " << regularized;
    bool has_eta_parameter = false;
    for (const auto& p : comp->parameter_specs()) has_eta_parameter = has_eta_parameter || p.name == "eta_mf1";
    EXPECT_EQ(has_eta_parameter, regularized);
    EXPECT_EQ(comp->discrete_equations().empty(), regularized);
    EXPECT_EQ(comp->VariableExpr("mode").has_value(), !regularized);
    for (const auto& v : comp->variable_specs()) EXPECT_FALSE(v.description.empty()) << v.name;
  }
}

TEST(MechanicsGear, LossTableIsCheckedWhereTheNetlistGaveIt) {
  sym::Context ctx;
  for (const model::Table& bad : {model::Table{}, model::Table{{0, 0.9, 0.8, 0.1}},
                                  model::Table{{0, 0.9, 0.8, 0, 0}, {0, 0.8, 0.7, 0, 0}},
                                  model::Table{{0, 0.9, 0.0, 0, 0}}}) {
    model::ComponentContext cc(ctx, "g", "rotational.LossyGear", {{"lossTable", bad}});
    try {
      Library().Create("rotational.LossyGear", cc);
      ADD_FAILURE() << "lossTable with " << bad.size() << " rows accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("lossTable"), std::string::npos) << e.what();
      EXPECT_NE(e.where().pointer.find("/params/lossTable"), std::string::npos);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Rolling in the four quadrants: flange_a turned at a constant speed w_a, a constant torque tau_b
// into the gear at flange_b (ConstantTorque: gear.flange_b.tau = tau_constant).

struct RollingPoint {
  double tau_a, tau_b, w_a, loss_power, tau_loss, mode, locked;
};

RollingPoint Rolling(const model::Table& loss_table, double ratio, double w_a, double tau_b) {
  Pipeline p;
  p.Add("drive", "rotational.ConstantSpeed");
  p.Add("gear", "rotational.LossyGear", {{"lossTable", loss_table}});
  p.Add("load", "rotational.ConstantTorque");
  p.Connect({"drive.flange", "gear.flange_a"});
  p.Connect({"gear.flange_b", "load.flange"});
  p.Set("drive.w_fixed", w_a);
  p.Set("gear.ratio", ratio);
  p.Set("load.tau_constant", tau_b);
  p.Start("drive.phi", 0.0);
  p.Build({"gear.flange_a.tau", "gear.flange_b.tau", "gear.w_a", "gear.lossPower", "gear.tauLoss", "gear.mode",
           "gear.locked"});
  run::MemorySink sink;
  const run::RunResult r = p.Run(Options(0.5, 0.1), sink);
  EXPECT_TRUE(r.ok) << r.message;
  if (!r.ok) return {NAN, NAN, NAN, NAN, NAN, NAN, NAN};
  const double t = 0.3;
  return {At(sink, "gear.flange_a.tau", t), At(sink, "gear.flange_b.tau", t), At(sink, "gear.w_a", t),
          At(sink, "gear.lossPower", t),    At(sink, "gear.tauLoss", t),      At(sink, "gear.mode", t),
          At(sink, "gear.locked", t)};
}

TEST(MechanicsGear, RollingLossIsOneMinusEtaOfThePowerInAtTheDrivingSideInAllFourQuadrants) {
  // Efficiencies depend on |w_a|: at 10 rad/s the table gives eta_mf1 = 0.8, eta_mf2 = 0.7.
  const model::Table table{{0, 0.9, 0.8, 0, 0}, {20, 0.7, 0.6, 0, 0}};
  const double ratio = 2.0, eta1 = 0.8, eta2 = 0.7;
  for (const double w_a : {10.0, -10.0}) {
    for (const double tau_b : {20.0, -20.0}) {
      const RollingPoint g = Rolling(table, ratio, w_a, tau_b);
      const double p_a = g.tau_a * w_a, p_b = g.tau_b * w_a / ratio;
      const std::string where = "w_a " + std::to_string(w_a) + " tau_b " + std::to_string(tau_b);
      EXPECT_EQ(g.mode, w_a > 0 ? 1.0 : -1.0) << where;
      EXPECT_EQ(g.locked, 0.0) << where;
      EXPECT_NEAR(g.w_a, w_a, 1e-9) << where;
      if (p_b < 0) {  // flange_a drives (quadrants 1 and 3): -flange_b.tau = ratio*eta_mf1*flange_a.tau
        EXPECT_GT(p_a, 0.0) << where;
        EXPECT_NEAR(g.tau_a, -tau_b / (ratio * eta1), 1e-9) << where;
        EXPECT_NEAR(p_a + p_b, (1 - eta1) * p_a, 1e-8) << where;
      } else {  // flange_b drives (quadrants 2 and 4): -flange_b.tau = ratio*flange_a.tau/eta_mf2
        EXPECT_GT(p_b, 0.0) << where;
        EXPECT_NEAR(g.tau_a, -eta2 * tau_b / ratio, 1e-9) << where;
        EXPECT_NEAR(p_a + p_b, (1 - eta2) * p_b, 1e-8) << where;
      }
      EXPECT_NEAR(g.loss_power, p_a + p_b, 1e-8) << where;
      EXPECT_GT(g.loss_power, 0.0) << where;
    }
  }
}

TEST(MechanicsGear, RollingTorqueLossIsMslsQuadrantWithBearingFriction) {
  // At |w_a| = 10: eta_mf1 = 0.8, eta_mf2 = 0.7, tau_bf1 = 0.6, tau_bf2 = 0.9.
  const model::Table table{{0, 0.9, 0.8, 0.4, 0.7}, {20, 0.7, 0.6, 0.8, 1.1}};
  const double ratio = 2.0, eta1 = 0.8, eta2 = 0.7, bf1 = 0.6, bf2 = 0.9;
  for (const double w_a : {10.0, -10.0}) {
    for (const double tau_b : {20.0, -20.0}) {
      const RollingPoint g = Rolling(table, ratio, w_a, tau_b);
      const std::string where = "w_a " + std::to_string(w_a) + " tau_b " + std::to_string(tau_b);
      // |tau_b|/ratio = 10 >> bearing friction, so tau_eta has the sign of tau_a = sign(-tau_b).
      double c, d;  // tauLoss = c*tau_a + d in the selected quadrant
      if (w_a > 0 && tau_b < 0) c = 1 - eta1, d = bf1;             // quadrant 1
      else if (w_a > 0) c = 1 - 1 / eta2, d = bf2;                 // quadrant 2
      else if (tau_b > 0) c = 1 - eta1, d = -bf1;                  // quadrant 3
      else c = 1 - 1 / eta2, d = -bf2;                             // quadrant 4
      // 0 = tau_b + ratio*(tau_a - tauLoss)
      const double tau_a = (d - tau_b / ratio) / (1 - c);
      EXPECT_NEAR(g.tau_a, tau_a, 1e-9) << where;
      EXPECT_NEAR(g.tau_loss, c * tau_a + d, 1e-9) << where;
      EXPECT_NEAR(g.loss_power, (c * tau_a + d) * w_a, 1e-8) << where;
      EXPECT_NEAR(g.loss_power, g.tau_a * w_a + g.tau_b * w_a / ratio, 1e-8) << where;
      EXPECT_GT(g.loss_power, 0.0) << where;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Stuck and break-away. lossTable [0, 0.8, 0.5, 0.4, 0.7] (speed-independent), ratio 2, J1 = J2 = 1;
// tau_bf_a = (0.4 - 0.7)/(0.8 - 1/0.5) = 0.25. While stuck, sa = tauLoss = tau_a + tau_b/ratio.

const model::Table kStickTable{{0, 0.8, 0.5, 0.4, 0.7}};

// J1 on flange_a driven by tau_a (a ramp), J2 on flange_b with tau_b (a ramp); both at rest.
struct StickModel {
  Pipeline p;
  StickModel(double a_offset, double a_height, double b_offset, double b_height, double duration) {
    p.Add("gear", "rotational.LossyGear", {{"lossTable", kStickTable}});
    p.Add("J1", "rotational.Inertia");
    p.Add("J2", "rotational.Inertia");
    p.Add("refA", "signal.Ramp");
    p.Add("refB", "signal.Ramp");
    p.Add("torqueA", "rotational.Torque");
    p.Add("torqueB", "rotational.Torque");
    p.Connect({"refA.y", "torqueA.tau"});
    p.Connect({"refB.y", "torqueB.tau"});
    p.Connect({"torqueA.flange", "J1.flange_a"});
    p.Connect({"J1.flange_b", "gear.flange_a"});
    p.Connect({"gear.flange_b", "J2.flange_a"});
    p.Connect({"J2.flange_b", "torqueB.flange"});
    p.Set("refA.offset", a_offset);
    p.Set("refA.height", a_height);
    p.Set("refA.duration", duration);
    p.Set("refB.offset", b_offset);
    p.Set("refB.height", b_height);
    p.Set("refB.duration", duration);
    p.Set("J1.J", 1.0);
    p.Set("J2.J", 1.0);
    p.Set("gear.ratio", 2.0);
    p.Start("J1.phi", 0.0);
    p.Start("J1.w", 0.0);
    p.Build({"J1.w", "J2.w", "gear.flange_a.tau", "gear.flange_b.tau", "gear.tauLoss", "gear.mode", "gear.locked",
             "gear.sa"});
  }
};

TEST(MechanicsGear, FlangeADrivenGearBreaksAwayWhenEtaTimesTorqueExceedsTheBearingFriction) {
  // tau_a = t: stuck (sa = tau_a) until sa > (1 - eta_mf1_0)*tau_a + tau_bf1_0, i.e. t* = 0.4/0.8 = 0.5 s.
  StickModel m(0.0, 2.0, 0.0, 0.0, 2.0);
  run::MemorySink sink;
  const run::RunResult r = m.p.Run(Options(1.5, 0.01), sink);
  ASSERT_TRUE(r.ok) << r.message;
  for (const double t : {0.0, 0.2, 0.45, 0.49}) {
    EXPECT_EQ(At(sink, "J1.w", t), 0.0) << t;
    EXPECT_EQ(At(sink, "gear.locked", t), 1.0) << t;
    EXPECT_EQ(At(sink, "gear.mode", t), 0.0) << t;
    EXPECT_NEAR(At(sink, "gear.flange_a.tau", t), t, 1e-9) << t;
    EXPECT_NEAR(At(sink, "gear.tauLoss", t), t, 1e-9) << t;  // the whole torque is held
  }
  EXPECT_NEAR(EventNear(r, 0.5), 0.5, 1e-6);
  // Rolling forward in quadrant 1: tau_b = -ratio*(eta1*tau_a - tau_bf1), J1 der(w) = t - tau_a,
  // J2 der(w)/ratio = -tau_b, so der(w_a) = (ratio^2 eta1/(1 + ratio^2 eta1)) (t - t*).
  const double k = 3.2 / 4.2;
  for (const double t : {0.6, 1.0, 1.5}) {
    EXPECT_NEAR(At(sink, "J1.w", t), k * (t - 0.5) * (t - 0.5) / 2, 1e-7) << t;
    EXPECT_NEAR(At(sink, "J2.w", t), At(sink, "J1.w", t) / 2, 1e-9) << t;
    EXPECT_EQ(At(sink, "gear.mode", t), 1.0) << t;
    EXPECT_EQ(At(sink, "gear.locked", t), 0.0) << t;
  }
}

TEST(MechanicsGear, LoadHeldBelowTheBreakAwayTorqueStaysStuck) {
  // flange_a holds -1 N*m; the load on flange_b rises from 2 to 5 N*m in 1.5 s and stays: the ideal
  // gear would turn above tau_b = 2, this one holds while tau_b/ratio < -tau_a/eta_mf2_0 + tau_bf2_0,
  // i.e. tau_b < 5.4 N*m (flange_b driving, tau_eta_p = tau_a - tau_bf_a_0 < 0: quadrant 2).
  StickModel m(-1.0, 0.0, 2.0, 3.0, 1.5);
  run::MemorySink sink;
  const run::RunResult r = m.p.Run(Options(3.0, 0.01), sink);
  ASSERT_TRUE(r.ok) << r.message;
  for (const double t : {0.0, 0.5, 1.0, 2.0, 3.0}) {
    EXPECT_EQ(At(sink, "J1.w", t), 0.0) << t;
    EXPECT_EQ(At(sink, "J2.w", t), 0.0) << t;
    EXPECT_EQ(At(sink, "gear.mode", t), 0.0) << t;
    const double tau_b = 2.0 + 3.0 * std::min(t / 1.5, 1.0);
    EXPECT_NEAR(At(sink, "gear.flange_b.tau", t), tau_b, 1e-9) << t;
    EXPECT_NEAR(At(sink, "gear.sa", t), -1.0 + tau_b / 2, 1e-9) << t;
  }
}

TEST(MechanicsGear, LoadDrivenGearBreaksAwayAtTheAnalyticTorque) {
  // The same hold, the load rising as tau_b = 2 + 2 t: sa = -1 + tau_b/2 = t exceeds
  // tauLossMax_p = (1 - 1/eta_mf2_0)*tau_a + tau_bf2_0 = 1 + 0.7 at t* = 1.7 s (tau_b = 5.4 N*m).
  StickModel m(-1.0, 0.0, 2.0, 8.0, 4.0);
  run::MemorySink sink;
  const run::RunResult r = m.p.Run(Options(2.5, 0.01), sink);
  ASSERT_TRUE(r.ok) << r.message;
  for (const double t : {0.5, 1.5, 1.69}) {
    EXPECT_EQ(At(sink, "J1.w", t), 0.0) << t;
    EXPECT_EQ(At(sink, "gear.locked", t), 1.0) << t;
    EXPECT_NEAR(At(sink, "gear.sa", t), t, 1e-9) << t;
  }
  EXPECT_NEAR(EventNear(r, 1.7), 1.7, 1e-6);
  for (const double t : {1.8, 2.5}) {
    EXPECT_GT(At(sink, "J1.w", t), 0.0) << t;
    EXPECT_EQ(At(sink, "gear.mode", t), 1.0) << t;
  }
  // Rolling forward with flange_b driving (quadrant 2): tauLoss = (1 - 1/eta2)*tau_a + tau_bf2.
  for (const double t : {2.0, 2.5}) {
    const double tau_a = At(sink, "gear.flange_a.tau", t);
    EXPECT_LT(tau_a, 0.0) << t;
    EXPECT_NEAR(At(sink, "gear.tauLoss", t), (1 - 1 / 0.5) * tau_a + 0.7, 1e-9) << t;
  }
}

TEST(MechanicsGear, IdealLossTableIsTheIdealGear) {
  // Default lossTable [0, 1, 1, 0, 0]: mode Free, no loss, the torque passes through.
  Pipeline p;
  p.Add("gear", "rotational.LossyGear");
  p.Add("J1", "rotational.Inertia");
  p.Add("J2", "rotational.Inertia");
  p.Add("drive", "rotational.ConstantTorque");
  p.Connect({"drive.flange", "J1.flange_a"});
  p.Connect({"J1.flange_b", "gear.flange_a"});
  p.Connect({"gear.flange_b", "J2.flange_a"});
  p.Set("drive.tau_constant", 1.0);
  p.Set("gear.ratio", 2.0);
  p.Start("J1.phi", 0.0);
  p.Start("J1.w", 0.0);
  p.Build({"J1.w", "gear.mode", "gear.tauLoss"});
  run::MemorySink sink;
  const run::RunResult r = p.Run(Options(1.0, 0.1), sink);
  ASSERT_TRUE(r.ok) << r.message;
  // J_eff = J1 + J2/ratio^2 = 1.25 at flange_a.
  EXPECT_NEAR(At(sink, "J1.w", 1.0), 1.0 / 1.25, 1e-7);
  EXPECT_EQ(At(sink, "gear.mode", 0.5), 2.0);
  EXPECT_EQ(At(sink, "gear.tauLoss", 0.5), 0.0);
}

// ---------------------------------------------------------------------------------------------
// Filtered Position sources start on their reference (MSL: initial equation phi = phi_ref).

TEST(MechanicsGear, FilteredRotationalPositionSourceStartsAtItsReference) {
  {
    sym::Context ctx;
    model::ComponentContext filtered(ctx, "p", "rotational.Position");
    EXPECT_EQ(Library().Create("rotational.Position", filtered)->initial_equations().size(), 1u);
    model::ComponentContext exact(ctx, "e", "rotational.Position", {{"exact", true}});
    EXPECT_TRUE(Library().Create("rotational.Position", exact)->initial_equations().empty());
  }
  Pipeline p;
  p.Add("ref", "signal.Constant");
  p.Add("pos", "rotational.Position");
  p.Add("J", "rotational.Inertia");
  p.Connect({"ref.y", "pos.phi_ref"});
  p.Connect({"pos.flange", "J.flange_a"});
  p.Set("ref.k", 0.7);
  p.Build({"pos.phi", "J.w"});
  run::MemorySink sink;
  const run::RunResult r = p.Run(Options(0.5, 0.05), sink);
  ASSERT_TRUE(r.ok) << r.message;
  for (const double t : {0.0, 0.1, 0.5}) {
    EXPECT_NEAR(At(sink, "pos.phi", t), 0.7, 1e-9) << t;  // settled: the filter never moves
    EXPECT_NEAR(At(sink, "J.w", t), 0.0, 1e-9) << t;
  }
}

TEST(MechanicsGear, FilteredTranslationalPositionSourceStartsAtItsReference) {
  Pipeline p;
  p.Add("ref", "signal.Constant");
  p.Add("pos", "translational.Position");
  p.Add("m", "translational.Mass");
  p.Connect({"ref.y", "pos.s_ref"});
  p.Connect({"pos.flange", "m.flange_a"});
  p.Set("ref.k", -0.3);
  p.Build({"pos.s", "m.v"});
  run::MemorySink sink;
  const run::RunResult r = p.Run(Options(0.5, 0.05), sink);
  ASSERT_TRUE(r.ok) << r.message;
  for (const double t : {0.0, 0.1, 0.5}) {
    EXPECT_NEAR(At(sink, "pos.s", t), -0.3, 1e-9) << t;
    EXPECT_NEAR(At(sink, "m.v", t), 0.0, 1e-9) << t;
  }
}

}  // namespace
}  // namespace netdae::mechtest
