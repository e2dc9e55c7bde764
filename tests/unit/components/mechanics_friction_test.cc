// tests/unit/components/mechanics_friction_test.cc: the event-based mechanical elements against
// closed forms and conservation laws: ElastoBacklash (free play, spring law, no pulling, dissipation
// and a collision of two inertias), OneWayClutch (drives one way, freewheels the other),
// translational SupportFriction and Brake (stick, slide, stick again at the analytic times), and the
// filtered rotational Speed source starting settled on its reference.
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

TEST(MechanicsFriction, NewElementsAreRegisteredDocumentedAndBalanced) {
  for (const std::string type : {"rotational.ElastoBacklash", "rotational.OneWayClutch", "rotational.Clutch",
                                 "rotational.Brake", "translational.SupportFriction", "translational.Brake"}) {
    const model::ComponentType* t = Library().Find(type);
    ASSERT_NE(t, nullptr) << type;
    EXPECT_FALSE(t->doc.empty()) << type;
    EXPECT_FALSE(t->equations.empty()) << type;
    EXPECT_NE(t->source.find("Modelica.Mechanics."), std::string::npos) << type;
    sym::Context ctx;
    model::ComponentContext cc(ctx, "c", type);
    const auto comp = t->factory(cc);
    // Balance with the discrete equations of the mode machines counted as equations.
    const Balance b = Count(*comp);
    const int equations = b.equations + static_cast<int>(comp->discrete_equations().size());
    EXPECT_EQ(equations, b.variables - b.flows - b.inputs) << type;
    for (const auto& p : comp->parameter_specs()) {
      EXPECT_FALSE(p.unit.empty()) << type << "." << p.name;
      EXPECT_FALSE(p.description.empty()) << type << "." << p.name;
      EXPECT_TRUE(p.range.Contains(p.default_value)) << type << "." << p.name;
    }
    for (const auto& v : comp->variable_specs()) EXPECT_FALSE(v.description.empty()) << type << "." << v.name;
  }
}

TEST(MechanicsFriction, FrictionTablesAreCheckedWhereTheNetlistGaveThem) {
  sym::Context ctx;
  model::ComponentContext bad_row(ctx, "f", "translational.SupportFriction", {{"f_pos", model::Table{{0.0, 1.0, 2.0}}}});
  EXPECT_THROW(Library().Create("translational.SupportFriction", bad_row), Error);
  model::ComponentContext bad_order(ctx, "g", "rotational.OneWayClutch",
                                    {{"mu_pos", model::Table{{0.0, 0.5}, {0.0, 0.4}}}});
  EXPECT_THROW(Library().Create("rotational.OneWayClutch", bad_order), Error);
}

// ---------------------------------------------------------------------------------------------
// ElastoBacklash at numeric points

// One point of an ElastoBacklash: relative angle phi_rel (flange_a at 0) and relative speed w_rel.
struct BacklashPoint {
  double tau, tau_c, lossPower, tau_a, tau_b;
};
BacklashPoint Backlash(const std::map<std::string, double>& params, double phi_rel, double w_rel) {
  Bench b("rotational.ElastoBacklash", params);
  b.Set("flange_a.phi", 0.0).Set("flange_b.phi", phi_rel).SetDer("phi_rel", w_rel);
  // Start Gauss-Newton in the right branch of the piecewise law (its kinks stall the line search).
  const double phi_diff = phi_rel - b.ParamValue("phi_rel0"), bMax = b.ParamValue("b") / 2;
  const double tau_c = b.ParamValue("c") * (phi_diff > bMax ? phi_diff - bMax : phi_diff < -bMax ? phi_diff + bMax : 0.0);
  b.Guess("phi_rel", phi_rel).Guess("w_rel", w_rel).Guess("phi_diff", phi_diff);
  b.Guess("tau_c", tau_c).Guess("tau_d", b.ParamValue("d") * w_rel);
  EXPECT_TRUE(b.Solve()) << "phi_rel " << phi_rel << " w_rel " << w_rel;
  return {b.Get("tau"), b.Get("tau_c"), b.Get("lossPower"), b.Get("flange_a.tau"), b.Get("flange_b.tau")};
}

const std::map<std::string, double> kBacklash = {{"c", 2e4}, {"d", 300.0}, {"b", 0.1}, {"phi_rel0", 0.02}};

TEST(MechanicsFriction, ElastoBacklashTransmitsNoTorqueInsideTheGap) {
  // Gap: -b/2 <= phi_rel - phi_rel0 <= b/2, i.e. -0.03 <= phi_rel <= 0.07, whatever the speed.
  for (const double phi_rel : {-0.0299, -0.01, 0.02, 0.05, 0.0699}) {
    for (const double w_rel : {-3.0, 0.0, 2.0}) {
      const BacklashPoint p = Backlash(kBacklash, phi_rel, w_rel);
      EXPECT_NEAR(p.tau, 0.0, 1e-12) << phi_rel << " " << w_rel;
      EXPECT_NEAR(p.tau_a, 0.0, 1e-12);
      EXPECT_NEAR(p.tau_b, 0.0, 1e-12);
      EXPECT_NEAR(p.lossPower, 0.0, 1e-12);
    }
  }
}

TEST(MechanicsFriction, ElastoBacklashIsTheSpringOutsideTheGap) {
  const double c = 2e4, bMax = 0.05, phi_rel0 = 0.02;
  for (const double phi_rel : {0.08, 0.2, -0.04, -0.3}) {
    const double phi_diff = phi_rel - phi_rel0;
    const double expected = phi_diff > 0 ? c * (phi_diff - bMax) : c * (phi_diff + bMax);
    const BacklashPoint p = Backlash(kBacklash, phi_rel, 0.0);
    EXPECT_TRUE(Near(p.tau, expected)) << phi_rel;
    EXPECT_TRUE(Near(p.tau_b, expected));
    EXPECT_TRUE(Near(p.tau_a, -expected));
  }
  // b = 0 (below bEps): a plain spring and damper, pulling included.
  const BacklashPoint p = Backlash({{"c", 2e4}, {"d", 300.0}, {"b", 0.0}}, 0.01, -5.0);
  EXPECT_TRUE(Near(p.tau, 2e4 * 0.01 - 300.0 * 5.0));
}

TEST(MechanicsFriction, ElastoBacklashLimitsDampingSoTheContactNeverPulls) {
  const double c = 2e4, d = 300.0;
  // In positive contact, phi_diff - bMax = 0.01: tau_c = 200.
  const double phi_rel = 0.02 + 0.05 + 0.01, tau_c = c * 0.01;
  // Pushing and closing fast: the damping torque counts at most as tau_c.
  EXPECT_TRUE(Near(Backlash(kBacklash, phi_rel, 2.0).tau, 2 * tau_c));
  // Closing slowly: spring plus damper.
  EXPECT_TRUE(Near(Backlash(kBacklash, phi_rel, 0.5).tau, tau_c + d * 0.5));
  // Opening: the damper reduces the torque...
  EXPECT_TRUE(Near(Backlash(kBacklash, phi_rel, -0.5).tau, tau_c - d * 0.5));
  // ...but never below zero (tau_c + tau_d <= 0: no sticking torque).
  EXPECT_NEAR(Backlash(kBacklash, phi_rel, -1.0).tau, 0.0, 1e-12);
  // Negative contact mirrors it.
  const double phi_neg = 0.02 - 0.05 - 0.01;
  EXPECT_TRUE(Near(Backlash(kBacklash, phi_neg, -2.0).tau, -2 * tau_c));
  EXPECT_TRUE(Near(Backlash(kBacklash, phi_neg, 0.5).tau, -tau_c + d * 0.5));
  EXPECT_NEAR(Backlash(kBacklash, phi_neg, 1.0).tau, 0.0, 1e-12);
}

TEST(MechanicsFriction, ElastoBacklashNeverGeneratesEnergy) {
  // Power in at the flanges = tau*w_rel; the spring stores dE/dt = tau_c*w_rel. What remains is
  // dissipated and never negative; it is the reported lossPower unless the pulling torque is cut
  // off (then the released spring energy is lost as well).
  for (double phi_rel = -0.2; phi_rel <= 0.2; phi_rel += 0.0125) {
    for (const double w_rel : {-4.0, -1.0, -0.3, 0.0, 0.3, 1.0, 4.0}) {
      const BacklashPoint p = Backlash(kBacklash, phi_rel, w_rel);
      const double power_in = p.tau_a * 0.0 + p.tau_b * w_rel;  // flange_a at rest, flange_b at w_rel
      const double dissipated = power_in - p.tau_c * w_rel;
      EXPECT_GE(p.lossPower, -1e-12) << phi_rel << " " << w_rel;
      EXPECT_GE(dissipated, -1e-9) << phi_rel << " " << w_rel;
      if (std::fabs(p.tau) > 1e-9 || std::fabs(p.tau_c) < 1e-9) {
        EXPECT_NEAR(dissipated, p.lossPower, 1e-9) << phi_rel << " " << w_rel;
      }
      // A contact torque pushes the flanges apart: the sign of phi_diff, or zero.
      EXPECT_GE(p.tau * (phi_rel - 0.02), -1e-12);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Simulations

// J1 (flange_a side, spinning at 1 rad/s) runs into J2 (at rest) through the backlash: phi_rel falls
// from 0 and the gap closes at phi_diff = -b/2, at t = 0.1 s. With d = 0 the contact is a linear
// spring: an elastic collision lasting half a period of w_n = sqrt(c*(1/J1 + 1/J2)).
struct BacklashCollision {
  Pipeline p;
  explicit BacklashCollision(double d) {
    p.Add("J1", "rotational.Inertia");
    p.Add("J2", "rotational.Inertia");
    p.Add("eb", "rotational.ElastoBacklash");
    p.Connect({"J1.flange_b", "eb.flange_a"});
    p.Connect({"eb.flange_b", "J2.flange_a"});
    p.Set("J1.J", 1.0);
    p.Set("J2.J", 2.0);
    p.Set("eb.c", 1e4);
    p.Set("eb.d", d);
    p.Set("eb.b", 0.2);
    p.Start("J1.phi", 0.0);
    p.Start("J2.phi", 0.0);
    p.Start("J1.w", 1.0);
    p.Start("J2.w", 0.0);
    p.Build({"J1.w", "J2.w", "eb.tau", "eb.phi_diff", "eb.lossPower"});
  }
};

TEST(MechanicsFriction, ElastoBacklashCollisionIsElasticWithoutDamping) {
  BacklashCollision m(0.0);
  run::MemorySink sink;
  const run::RunResult r = m.p.Run(Options(0.25, 1e-4), sink);
  ASSERT_TRUE(r.ok) << r.message;
  const double J1 = 1.0, J2 = 2.0, c = 1e4, wn = std::sqrt(c * (1 / J1 + 1 / J2));
  const double t_contact = 0.1, t_release = t_contact + M_PI / wn;
  EXPECT_NEAR(EventNear(r, t_contact), t_contact, 1e-6);
  EXPECT_NEAR(EventNear(r, t_release), t_release, 1e-5);
  const auto& t = sink.times();
  const auto w1 = sink.Column("J1.w"), w2 = sink.Column("J2.w"), tau = sink.Column("eb.tau"),
             phi = sink.Column("eb.phi_diff");
  for (size_t i = 0; i < t.size(); ++i) {
    // Momentum: no external torque.
    EXPECT_NEAR(J1 * w1[i] + J2 * w2[i], 1.0, 1e-8) << t[i];
    // Energy: kinetic plus the spring's in contact.
    const double x = std::max(std::fabs(phi[i]) - 0.1, 0.0);
    EXPECT_NEAR(0.5 * J1 * w1[i] * w1[i] + 0.5 * J2 * w2[i] * w2[i] + 0.5 * c * x * x, 0.5, 1e-7) << t[i];
    if (t[i] < t_contact - 1e-9) {
      // Free play: no torque, speeds untouched, phi_diff = -t.
      EXPECT_EQ(tau[i], 0.0) << t[i];
      EXPECT_NEAR(w1[i], 1.0, 1e-12) << t[i];
      EXPECT_NEAR(w2[i], 0.0, 1e-12) << t[i];
      EXPECT_NEAR(phi[i], -t[i], 1e-10) << t[i];
    } else if (t[i] < t_release) {
      // Contact: a half sine of the spring torque (negative: J1 pushes J2 forward).
      const double w_rel0 = -1.0;
      EXPECT_NEAR(tau[i], c * w_rel0 / wn * std::sin(wn * (t[i] - t_contact)), 1e-4 * c / wn) << t[i];
    } else if (t[i] > t_release + 1e-9) {
      // Released: the speeds of an elastic collision.
      EXPECT_EQ(tau[i], 0.0) << t[i];
      EXPECT_NEAR(w1[i], (J1 - J2) / (J1 + J2), 1e-6) << t[i];
      EXPECT_NEAR(w2[i], 2 * J1 / (J1 + J2), 1e-6) << t[i];
    }
  }
}

TEST(MechanicsFriction, ElastoBacklashCollisionWithDampingOnlyLosesEnergy) {
  BacklashCollision m(20.0);
  run::MemorySink sink;
  const run::RunResult r = m.p.Run(Options(0.25, 1e-5), sink);
  ASSERT_TRUE(r.ok) << r.message;
  const double J1 = 1.0, J2 = 2.0, c = 1e4;
  const auto& t = sink.times();
  const auto w1 = sink.Column("J1.w"), w2 = sink.Column("J2.w"), tau = sink.Column("eb.tau"),
             phi = sink.Column("eb.phi_diff"), loss = sink.Column("eb.lossPower");
  auto energy = [&](size_t i) {
    const double x = std::max(std::fabs(phi[i]) - 0.1, 0.0);
    return 0.5 * J1 * w1[i] * w1[i] + 0.5 * J2 * w2[i] * w2[i] + 0.5 * c * x * x;
  };
  double dissipated = 0.0;  // trapezoidal integral of lossPower
  for (size_t i = 0; i < t.size(); ++i) {
    EXPECT_NEAR(J1 * w1[i] + J2 * w2[i], 1.0, 1e-8) << t[i];
    EXPECT_GE(loss[i], 0.0) << t[i];
    EXPECT_LE(tau[i], 0.0) << t[i];  // the contact only pushes J2 forward
    if (i > 0) {
      EXPECT_LE(energy(i), energy(i - 1) + 1e-8) << t[i];
      dissipated += 0.5 * (loss[i] + loss[i - 1]) * (t[i] - t[i - 1]);
    }
  }
  const double lost = energy(0) - energy(t.size() - 1);
  EXPECT_GT(dissipated, 1e-3);
  // Everything lossPower reports is lost; the spring energy left when a pulling torque is cut off
  // is lost on top.
  EXPECT_GE(lost, dissipated - 1e-6);
  EXPECT_LT(w2.back() - w1.back(), 1.0);  // restitution below 1
  EXPECT_GT(w2.back() - w1.back(), 0.0);  // and they separated
}

// A torque source on J1 drives J2 through a one-way clutch (flange_a at J1): +6 N*m until 1 s,
// -3 N*m until 2 s, +6 N*m after. Locked, both accelerate at 6/(J1 + J2) = 2; when the torque
// reverses the freewheel lets J2 overrun; J1 catches up again later.
struct OneWayModel {
  Pipeline p;
  explicit OneWayModel(double f_normalized) {
    p.Add("torqueTable", "signal.TimeTable",
          {{"table", model::Table{{0, 6}, {1, 6}, {1, -3}, {2, -3}, {2, 6}, {4, 6}}}});
    p.Add("torque", "rotational.Torque");
    p.Add("J1", "rotational.Inertia");
    p.Add("J2", "rotational.Inertia");
    p.Add("owc", "rotational.OneWayClutch", {{"mu_pos", model::Table{{0.0, 0.5}}}});
    p.Add("press", "signal.Constant");
    p.Connect({"torqueTable.y", "torque.tau"});
    p.Connect({"torque.flange", "J1.flange_a"});
    p.Connect({"J1.flange_b", "owc.flange_a"});
    p.Connect({"owc.flange_b", "J2.flange_a"});
    p.Connect({"press.y", "owc.f_normalized"});
    p.Set("press.k", f_normalized);
    p.Set("owc.fn_max", 2.0);  // with mu = 0.5, cgeo = 1: tau0 = f_normalized N*m
    p.Set("J1.J", 1.0);
    p.Set("J2.J", 2.0);
    p.Start("J1.phi", 0.0);
    p.Start("J2.phi", 0.0);
    p.Start("J1.w", 0.0);
    p.Start("J2.w", 0.0);
    p.Build({"J1.w", "J2.w", "owc.tau", "owc.w_rel", "owc.locked", "owc.lossPower"});
  }
};

TEST(MechanicsFriction, OneWayClutchDrivesOneWayAndFreewheelsTheOther) {
  OneWayModel m(0.0);  // clutch released: a pure freewheel
  run::MemorySink sink;
  const run::RunResult r = m.p.Run(Options(3.0, 0.01), sink);
  ASSERT_TRUE(r.ok) << r.message;
  // Driving: locked, w1 = w2 = 2 t, the clutch carries tau = -J2*2 (flange_b.tau into the clutch).
  for (const double t : {0.25, 0.5, 0.99}) {
    EXPECT_NEAR(At(sink, "J1.w", t), 2 * t, 1e-7) << t;
    EXPECT_NEAR(At(sink, "J2.w", t), 2 * t, 1e-7) << t;
    EXPECT_NEAR(At(sink, "owc.tau", t), -4.0, 1e-6) << t;
    EXPECT_EQ(At(sink, "owc.locked", t), 1.0) << t;
  }
  // Freewheeling from 1 s: J2 coasts at 2 rad/s, J1 decelerates at 3 rad/s^2, no torque.
  for (const double t : {1.01, 1.5, 2.0, 2.25, 2.49}) {
    const double w1 = t <= 2.0 ? 2 - 3 * (t - 1) : -1 + 6 * (t - 2);
    EXPECT_NEAR(At(sink, "J2.w", t), 2.0, 1e-7) << t;
    EXPECT_NEAR(At(sink, "J1.w", t), w1, 1e-7) << t;
    EXPECT_NEAR(At(sink, "owc.tau", t), 0.0, 1e-9) << t;
    EXPECT_EQ(At(sink, "owc.locked", t), 0.0) << t;
    EXPECT_EQ(At(sink, "owc.lossPower", t), 0.0) << t;
  }
  // J1 catches J2 at 2.5 s (w1 = -1 + 6 (t - 2) = 2); locked again, both at 2 + 2 (t - 2.5).
  EXPECT_NEAR(EventNear(r, 2.5), 2.5, 1e-6);
  for (const double t : {2.6, 3.0}) {
    EXPECT_NEAR(At(sink, "J1.w", t), 2 + 2 * (t - 2.5), 1e-6) << t;
    EXPECT_NEAR(At(sink, "J2.w", t), 2 + 2 * (t - 2.5), 1e-6) << t;
    EXPECT_EQ(At(sink, "owc.locked", t), 1.0) << t;
  }
}

TEST(MechanicsFriction, OneWayClutchOverrunsAgainstItsFrictionWhenPressed) {
  OneWayModel m(1.0);  // tau0 = 1 N*m, break-away at peak2*tau0 = 1.0001 N*m
  run::MemorySink sink;
  const run::RunResult r = m.p.Run(Options(3.0, 0.01), sink);
  ASSERT_TRUE(r.ok) << r.message;
  for (const double t : {0.5, 0.99}) EXPECT_NEAR(At(sink, "J2.w", t), 2 * t, 1e-7) << t;
  // Overrunning from 1 s with the friction torque 1 N*m between them: J2 decelerates at 1/J2 = 0.5,
  // J1 at (3 - 1)/J1 = 2; from 2 s J1 accelerates at 6 + 1 = 7 until w_rel = 1.5 - 7.5 (t - 2) = 0.
  for (const double t : {1.5, 2.0, 2.1}) {
    const double w2 = 2 - 0.5 * (t - 1);
    const double w1 = t <= 2.0 ? 2 - 2 * (t - 1) : 0 + 7 * (t - 2);
    EXPECT_NEAR(At(sink, "J2.w", t), w2, 1e-7) << t;
    EXPECT_NEAR(At(sink, "J1.w", t), w1, 1e-7) << t;
    EXPECT_NEAR(At(sink, "owc.tau", t), 1.0, 1e-9) << t;
    EXPECT_NEAR(At(sink, "owc.lossPower", t), 1.0 * (w2 - w1), 1e-6) << t;
  }
  EXPECT_NEAR(EventNear(r, 2.2), 2.2, 1e-6);
  for (const double t : {2.5, 3.0}) {
    EXPECT_NEAR(At(sink, "J1.w", t), 1.4 + 2 * (t - 2.2), 1e-6) << t;
    EXPECT_NEAR(At(sink, "J2.w", t), 1.4 + 2 * (t - 2.2), 1e-6) << t;
  }
}

// A 2 kg mass on SupportFriction with f_pos = 3 + 2 v N (Coulomb plus viscous, the table
// extrapolated) and peak 1.5 (static friction 4.5 N), pushed by 4 N until 1 s, 7 N until 2 s, then
// released: stuck, sliding with m*a = F - 3 - 2 v, stuck again when v reaches 0.
TEST(MechanicsFriction, SupportFrictionSticksSlidesAndSticksAgainAtTheAnalyticTimes) {
  Pipeline p;
  p.Add("forceTable", "signal.TimeTable", {{"table", model::Table{{0, 4}, {1, 4}, {1, 7}, {2, 7}, {2, 0}, {5, 0}}}});
  p.Add("force", "translational.Force");
  p.Add("mass", "translational.Mass");
  p.Add("friction", "translational.SupportFriction", {{"f_pos", model::Table{{0.0, 3.0}, {1.0, 5.0}}}});
  p.Connect({"forceTable.y", "force.f"});
  p.Connect({"force.flange", "mass.flange_a"});
  p.Connect({"mass.flange_b", "friction.flange_a"});
  p.Set("mass.m", 2.0);
  p.Set("friction.peak", 1.5);
  p.Start("mass.s", 0.0);
  p.Start("mass.v", 0.0);
  p.Build({"mass.s", "mass.v", "mass.a", "friction.f", "friction.mode", "friction.lossPower"});
  run::MemorySink sink;
  const run::RunResult r = p.Run(Options(4.0, 0.01), sink);
  ASSERT_TRUE(r.ok) << r.message;
  // Stuck below the static friction: the friction force balances the push.
  for (const double t : {0.0, 0.5, 0.99}) {
    EXPECT_EQ(At(sink, "mass.v", t), 0.0) << t;
    EXPECT_EQ(At(sink, "mass.s", t), 0.0) << t;
    EXPECT_NEAR(At(sink, "friction.f", t), 4.0, 1e-9) << t;
    EXPECT_EQ(At(sink, "friction.mode", t), 0.0) << t;
  }
  // Sliding forward from 1 s: v = 2 (1 - exp(-(t - 1))), a = 2 exp(-(t - 1)).
  for (const double t : {1.01, 1.5, 2.0}) {
    const double e = std::exp(-(t - 1));
    EXPECT_NEAR(At(sink, "mass.v", t), 2 * (1 - e), 1e-7) << t;
    EXPECT_NEAR(At(sink, "mass.s", t), 2 * (t - 1) - 2 * (1 - e), 1e-7) << t;
    if (t < 2.0) {
      EXPECT_NEAR(At(sink, "mass.a", t), 2 * e, 1e-6) << t;
    }
    EXPECT_EQ(At(sink, "friction.mode", t), 1.0) << t;
  }
  // Released at 2 s: a = -1.5 - v, v = (v2 + 1.5) exp(-(t - 2)) - 1.5, zero at t_stick.
  const double v2 = 2 * (1 - std::exp(-1.0)), s2 = 2 * std::exp(-1.0);
  const double t_stick = 2 + std::log((v2 + 1.5) / 1.5);
  EXPECT_NEAR(EventNear(r, t_stick), t_stick, 1e-6);
  auto s3 = [&](double t) { return s2 + (v2 + 1.5) * (1 - std::exp(-(t - 2))) - 1.5 * (t - 2); };
  for (const double t : {2.1, 2.4, 2.6}) {
    EXPECT_NEAR(At(sink, "mass.v", t), (v2 + 1.5) * std::exp(-(t - 2)) - 1.5, 1e-7) << t;
    EXPECT_NEAR(At(sink, "mass.s", t), s3(t), 1e-7) << t;
    EXPECT_GT(At(sink, "friction.lossPower", t), 0.0) << t;
  }
  // Stuck again, at rest where it stopped, with no force left.
  for (const double t : {2.7, 3.0, 4.0}) {
    EXPECT_NEAR(At(sink, "mass.v", t), 0.0, 1e-9) << t;
    EXPECT_NEAR(At(sink, "mass.s", t), s3(t_stick), 1e-7) << t;
    EXPECT_NEAR(At(sink, "friction.f", t), 0.0, 1e-9) << t;
    EXPECT_EQ(At(sink, "friction.mode", t), 0.0) << t;
  }
}

TEST(MechanicsFriction, SupportFrictionSlidingBackwardMirrorsTheTable) {
  // Launched backwards at 1 m/s, unpushed: m*a = 3 + 2|v|, so v = 2.5 exp(-t) - 1.5 ... mirrored:
  // v = -(2.5 exp(-t) - 1.5), at rest at ln(2.5/1.5).
  Pipeline p;
  p.Add("mass", "translational.Mass");
  p.Add("friction", "translational.SupportFriction", {{"f_pos", model::Table{{0.0, 3.0}, {1.0, 5.0}}}});
  p.Connect({"mass.flange_b", "friction.flange_a"});
  p.Set("mass.m", 2.0);
  p.Start("mass.s", 0.0);
  p.Start("mass.v", -1.0);
  p.Build({"mass.v", "friction.f", "friction.mode"});
  run::MemorySink sink;
  const run::RunResult r = p.Run(Options(1.0, 0.01), sink);
  ASSERT_TRUE(r.ok) << r.message;
  for (const double t : {0.1, 0.3, 0.5}) {
    const double v = -(2.5 * std::exp(-t) - 1.5);
    EXPECT_NEAR(At(sink, "mass.v", t), v, 1e-7) << t;
    EXPECT_NEAR(At(sink, "friction.f", t), -(3 - 2 * v), 1e-6) << t;
    EXPECT_EQ(At(sink, "friction.mode", t), -1.0) << t;
  }
  EXPECT_NEAR(EventNear(r, std::log(2.5 / 1.5)), std::log(2.5 / 1.5), 1e-6);
  EXPECT_NEAR(At(sink, "mass.v", 0.8), 0.0, 1e-9);
  EXPECT_EQ(At(sink, "friction.mode", 0.8), 0.0);
}

TEST(MechanicsFriction, TranslationalBrakeStopsTheMassAtTheAnalyticTimeAndPlace) {
  // fn = 10 N, mu = 0.5: 5 N on 2 kg, so 3 m/s runs out after 1.2 s and 1.8 m; then it holds.
  Pipeline p;
  p.Add("mass", "translational.Mass");
  p.Add("brake", "translational.Brake", {{"mu_pos", model::Table{{0.0, 0.5}}}});
  p.Add("press", "signal.Constant");
  p.Connect({"mass.flange_b", "brake.flange_a"});
  p.Connect({"press.y", "brake.f_normalized"});
  p.Set("press.k", 1.0);
  p.Set("brake.fn_max", 10.0);
  p.Set("mass.m", 2.0);
  p.Start("mass.s", 0.0);
  p.Start("mass.v", 3.0);
  p.Build({"mass.s", "mass.v", "brake.f", "brake.mode"});
  run::MemorySink sink;
  const run::RunResult r = p.Run(Options(2.0, 0.01), sink);
  ASSERT_TRUE(r.ok) << r.message;
  for (const double t : {0.2, 0.6, 1.1}) {
    EXPECT_NEAR(At(sink, "mass.v", t), 3 - 2.5 * t, 1e-7) << t;
    EXPECT_NEAR(At(sink, "mass.s", t), 3 * t - 1.25 * t * t, 1e-7) << t;
    EXPECT_NEAR(At(sink, "brake.f", t), 5.0, 1e-9) << t;
  }
  EXPECT_NEAR(EventNear(r, 1.2), 1.2, 1e-6);
  for (const double t : {1.3, 2.0}) {
    EXPECT_NEAR(At(sink, "mass.v", t), 0.0, 1e-9) << t;
    EXPECT_NEAR(At(sink, "mass.s", t), 1.8, 1e-7) << t;
    EXPECT_EQ(At(sink, "brake.mode", t), 0.0) << t;
  }
}

// ---------------------------------------------------------------------------------------------
// rotational.Speed (exact = false) starts on its reference: MSL's initial equation w = w_ref.

TEST(MechanicsFriction, FilteredSpeedSourceStartsAtItsReference) {
  {
    sym::Context ctx;
    model::ComponentContext filtered(ctx, "s", "rotational.Speed");
    EXPECT_EQ(Library().Create("rotational.Speed", filtered)->initial_equations().size(), 1u);
    model::ComponentContext exact(ctx, "e", "rotational.Speed", {{"exact", true}});
    EXPECT_TRUE(Library().Create("rotational.Speed", exact)->initial_equations().empty());
  }
  // w_ref = 5 + 2 t; the first-order filter from w(0) = 5 lags by e = (2/w_c)(1 - exp(-w_c t)).
  Pipeline p;
  p.Add("ref", "signal.Ramp");
  p.Add("speed", "rotational.Speed");
  p.Add("J", "rotational.Inertia");
  p.Connect({"ref.y", "speed.w_ref"});
  p.Connect({"speed.flange", "J.flange_a"});
  p.Set("ref.offset", 5.0);
  p.Set("ref.height", 20.0);
  p.Set("ref.duration", 10.0);
  p.Set("speed.f_crit", 5.0);
  // No fixed start on J.phi: a fixed angle (or, in translational.Speed, its built-in fixed s) on a
  // filtered speed source's flange trips the compiler's residual-row invariant (engine issue,
  // reported); the angle starts at its default guess 0.
  p.Build({"J.w"});
  run::MemorySink sink;
  const run::RunResult r = p.Run(Options(1.0, 0.01), sink);
  ASSERT_TRUE(r.ok) << r.message;
  const double wc = 2 * M_PI * 5.0;
  EXPECT_NEAR(At(sink, "J.w", 0.0), 5.0, 1e-9);
  for (const double t : {0.02, 0.1, 0.5, 1.0})
    EXPECT_NEAR(At(sink, "J.w", t), 5 + 2 * t - (2 / wc) * (1 - std::exp(-wc * t)), 1e-7) << t;
}

}  // namespace
}  // namespace netdae::mechtest
