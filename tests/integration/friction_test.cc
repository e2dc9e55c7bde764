// tests/integration/friction_test.cc: the MSL stick/slip clutch between two inertias: it locks at
// the analytic instant, and breaks away when the transmitted torque exceeds the static friction;
// under a sinusoidal torque it locks and breaks away again and again, each time once.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "tests/integration/pipeline_util.h"

namespace netdae::testing {
namespace {

// J1 (spinning at 10 rad/s) drives J2 (at rest) through a clutch pressed with fn = 100 N, mu = 0.5,
// cgeo = 1 m: the sliding torque is 50 N*m, so w1 = 10 - 50 t and w2 = 50 t meet at t = 0.1 s
// (both at 5 rad/s). From t = 0.5 s a torque 100*(t - 0.5) N*m pushes J2; locked, the clutch carries
// half of it to J1, and it breaks away when that exceeds peak*50 = 60 N*m, at t = 0.5 + 1.2 = 1.7 s.
struct ClutchModel {
  Pipeline p;
  ClutchModel() {
    p.Add("J1", "rotational.Inertia");
    p.Add("J2", "rotational.Inertia");
    p.Add("clutch", "rotational.Clutch", {{"mu_pos", model::Table{{0.0, 0.5}}}});
    p.Add("press", "signal.Constant");
    p.Add("push", "signal.Ramp");
    p.Add("torque", "rotational.Torque");
    p.Connect({"J1.flange_b", "clutch.flange_a"});
    p.Connect({"clutch.flange_b", "J2.flange_a"});
    p.Connect({"press.y", "clutch.f_normalized"});
    p.Connect({"push.y", "torque.tau"});
    p.Connect({"torque.flange", "J2.flange_b"});
    p.Set("clutch.fn_max", 100.0);
    p.Set("clutch.peak", 1.2);
    p.Set("push.height", 1000.0);
    p.Set("push.duration", 10.0);
    p.Set("push.startTime", 0.5);
    p.Start("J1.w", 10.0);
    p.Start("J1.phi", 0.0);
    p.Start("J2.w", 0.0);
    p.Start("J2.phi", 0.0);
    p.Build({"J1.w", "J2.w", "clutch.tau", "clutch.mode"});
  }
};

TEST(Friction, ClutchLocksAtTheAnalyticTimeAndBreaksAwayAtTheStaticTorque) {
  ClutchModel m;
  run::MemorySink sink;
  const run::RunResult r = m.p.Run(Options(2.0, 0.01, 1e-8, 1e-10), sink);
  ASSERT_TRUE(r.ok) << r.message;
  const auto& t = sink.times();
  const auto w1 = sink.Column("J1.w"), w2 = sink.Column("J2.w"), mode = sink.Column("clutch.mode");
  // Sliding until 0.1 s: the analytic speeds.
  for (size_t i = 0; i < t.size() && t[i] < 0.099; ++i) {
    EXPECT_NEAR(w1[i], 10 - 50 * t[i], 1e-6) << t[i];
    EXPECT_NEAR(w2[i], 50 * t[i], 1e-6) << t[i];
  }
  // The lock-up event: the first event time.
  ASSERT_FALSE(r.event_times.empty());
  double t_lock = -1;
  for (double te : r.event_times)
    if (te > 0.05) {
      t_lock = te;
      break;
    }
  EXPECT_NEAR(t_lock, 0.1, 1e-4);
  // Locked between 0.1 and 1.7 s: equal speeds, mode Stuck (0).
  for (size_t i = 0; i < t.size(); ++i) {
    if (t[i] > 0.11 && t[i] < 1.69) {
      EXPECT_NEAR(w1[i], w2[i], 1e-6) << t[i];
      EXPECT_EQ(mode[i], 0.0) << t[i];
    }
  }
  // Break-away at 1.7 s (other events, such as sa crossing the sliding torque 50 N*m at 1.5 s, change
  // no mode), then J2 runs ahead (sliding forward, mode 1).
  double t_break = -1;
  for (double te : r.event_times)
    if (std::fabs(te - 1.7) < 1e-3) t_break = te;
  EXPECT_NEAR(t_break, 1.7, 1e-4);
  for (size_t i = 0; i < t.size(); ++i) {
    if (t[i] > 1.71) {
      EXPECT_EQ(mode[i], 1.0) << t[i];
    }
  }
  EXPECT_GT(w2.back(), w1.back() + 0.1);
  EXPECT_EQ(mode.back(), 1.0);
}

// A sinusoidal torque T = A sin(2 pi f t) drives J1; a clutch (mu = 0.3, fn = 100 N, cgeo = 1 m:
// sliding torque 30 N*m, peak 1.2: static torque 36 N*m) joins it to J2, which nothing else loads.
// Locked, both move as one body and the clutch carries tau = -J2/(J1 + J2) T (= sa); it breaks
// away when |tau| exceeds 36 N*m, backward (w_rel = w2 - w1 < 0) when T > 0. Sliding backward,
// J2 der(w2) = tau0 and J1 der(w1) = T - tau0; forward the signs of tau0 swap. It locks again when
// w_rel returns to 0. The instants come from these closed forms and bisection below.
struct SineClutch {
  static constexpr double kJ1 = 1.0, kJ2 = 0.5, kA = 150.0, kF = 1.0, kTau0 = 30.0, kTauMax = 36.0;
  Pipeline p;
  // w2: J2's start speed (J1 starts at rest), so a positive one starts sliding forward.
  explicit SineClutch(double w2 = 0.0) {
    p.Add("sine", "signal.Sine");
    p.Add("torque", "rotational.Torque");
    p.Add("power", "rotational.PowerSensor");
    p.Add("work", "signal.Integrator");
    p.Add("J1", "rotational.Inertia");
    p.Add("clutch", "rotational.Clutch", {{"mu_pos", model::Table{{0.0, 0.3}}}});
    p.Add("press", "signal.Constant");
    p.Add("J2", "rotational.Inertia");
    p.Connect({"sine.y", "torque.tau"});
    p.Connect({"torque.flange", "power.flange_a"});
    p.Connect({"power.flange_b", "J1.flange_a"});
    p.Connect({"power.power", "work.u"});
    p.Connect({"J1.flange_b", "clutch.flange_a"});
    p.Connect({"press.y", "clutch.f_normalized"});
    p.Connect({"clutch.flange_b", "J2.flange_a"});
    p.Set("sine.amplitude", kA);
    p.Set("sine.f", kF);
    p.Set("J1.J", kJ1);
    p.Set("J2.J", kJ2);
    p.Set("clutch.fn_max", 100.0);
    p.Set("clutch.peak", kTauMax / kTau0);
    for (const char* v : {"J1.w", "J1.phi", "J2.phi"}) p.Start(v, 0.0);
    p.Start("J2.w", w2);
    p.Build({"J1.w", "J2.w", "clutch.phi_rel", "work.y"});
  }
  // Index of discrete variable `name` in compiled->discrete().
  int Discrete(const std::string& name) const {
    const auto& d = p.compiled->discrete();
    for (size_t k = 0; k < d.size(); ++k)
      if (p.flat.variables[d[k].variable].name == name) return static_cast<int>(k);
    return -1;
  }
};

struct StickSlipEvent {
  double t;
  int mode;  // mode after it: -1 sliding backward, 0 stuck, 1 sliding forward
};

// Lock-ups and break-aways of SineClutch(w2) until `stop`, from the closed forms.
std::vector<StickSlipEvent> AnalyticStickSlip(double stop, double w2) {
  using C = SineClutch;
  const double w = 2 * std::numbers::pi * C::kF;
  auto torque = [&](double t) { return C::kA * std::sin(w * t); };
  auto bisect = [](const std::function<double(double)>& g, double a, double b) {
    for (int k = 0; k < 200; ++k) {
      const double m = 0.5 * (a + b);
      if ((g(a) > 0) == (g(m) > 0)) a = m;
      else b = m;
    }
    return 0.5 * (a + b);
  };
  std::vector<StickSlipEvent> out;
  double t = 0.0;
  const double dt = 1e-3;
  double w_rel0 = w2;
  for (int sliding = w2 > 0 ? 1 : (w2 < 0 ? -1 : 0);;) {
    std::function<double(double)> g;
    if (sliding == 0) {
      g = [&](double s) { return C::kTauMax - std::fabs(C::kJ2 / (C::kJ1 + C::kJ2) * torque(s)); };
    } else {
      // sliding * w_rel(s), from w_rel(t) = w_rel0: J2 w2' = -sliding tau0, J1 w1' = T + sliding tau0.
      const double tb = t, sg = sliding, w0 = w_rel0;
      g = [=](double s) {
        const double int_t = C::kA / w * (std::cos(w * tb) - std::cos(w * s));
        return sg * (w0 - sg * C::kTau0 / C::kJ2 * (s - tb) - (int_t + sg * C::kTau0 * (s - tb)) / C::kJ1);
      };
      w_rel0 = 0.0;
    }
    double s = t + 1e-6;
    while (s < stop && g(s) > 0) s += dt;
    if (s >= stop) return out;
    t = bisect(g, s - dt, s);
    sliding = sliding != 0 ? 0 : (torque(t) > 0 ? -1 : 1);
    out.push_back({t, sliding});
  }
}

// Runs SineClutch(w2) to `stop` and checks every change of mode and of locked against the analytic
// instants (one each, nothing else), and the energy balance.
void CheckStickSlip(double w2_start, double stop, size_t expected_changes) {
  SineClutch m(w2_start);
  const std::vector<StickSlipEvent> expected = AnalyticStickSlip(stop, w2_start);
  ASSERT_EQ(expected.size(), expected_changes);
  run::MemorySink sink;
  const run::RunResult r = m.p.Run(Options(stop, 0.005, 1e-8, 1e-10), sink);
  ASSERT_TRUE(r.ok) << r.message;
  ASSERT_EQ(r.event_changes.size(), r.event_times.size());
  // Every change of mode and of locked, with its time: one per analytic instant, nothing else.
  const int mode = m.Discrete("clutch.mode"), locked = m.Discrete("clutch.locked");
  ASSERT_GE(mode, 0);
  ASSERT_GE(locked, 0);
  std::vector<StickSlipEvent> mode_changes, lock_changes;
  for (size_t e = 0; e < r.event_times.size(); ++e)
    for (const run::DiscreteChange& c : r.event_changes[e]) {
      if (c.index == mode) mode_changes.push_back({r.event_times[e], static_cast<int>(c.after)});
      if (c.index == locked) lock_changes.push_back({r.event_times[e], c.after != 0 ? 0 : 9});
    }
  std::string log;
  for (size_t e = 0; e < r.event_times.size(); ++e) {
    log += "\n  t = " + std::to_string(r.event_times[e]) + ":";
    for (const run::DiscreteChange& c : r.event_changes[e])
      log += " " + m.p.flat.variables[m.p.compiled->discrete()[c.index].variable].name + " " +
             std::to_string(c.before) + " -> " + std::to_string(c.after);
  }
  ASSERT_EQ(mode_changes.size(), expected.size()) << log;
  ASSERT_EQ(lock_changes.size(), expected.size()) << log;
  for (size_t k = 0; k < expected.size(); ++k) {
    EXPECT_NEAR(mode_changes[k].t, expected[k].t, 1e-4) << k;
    EXPECT_EQ(mode_changes[k].mode, expected[k].mode) << k;
    EXPECT_NEAR(lock_changes[k].t, expected[k].t, 1e-4) << k;
    EXPECT_EQ(lock_changes[k].mode == 0, expected[k].mode == 0) << k;
  }
  // Energy: the input work is the kinetic energy plus the friction's dissipation, which is
  // tau0 times the total variation of phi_rel (it moves only while sliding, monotonically).
  const auto w1 = sink.Column("J1.w"), w2 = sink.Column("J2.w"), phi = sink.Column("clutch.phi_rel"),
             work = sink.Column("work.y");
  double variation = 0.0;
  for (size_t i = 1; i < phi.size(); ++i) variation += std::fabs(phi[i] - phi[i - 1]);
  const double kinetic = 0.5 * SineClutch::kJ1 * w1.back() * w1.back() +
                         0.5 * SineClutch::kJ2 * (w2.back() * w2.back() - w2_start * w2_start);
  const double dissipated = SineClutch::kTau0 * variation;
  EXPECT_GT(dissipated, 100.0);
  EXPECT_NEAR(work.back(), kinetic + dissipated, 1e-6 * work.back());
}

TEST(Friction, ClutchUnderASineTorqueLocksAndBreaksAwayOncePerAnalyticInstant) {
  // Starting locked: 0.128 s backward, 0.559 lock, 0.628 forward, 1.059 lock, 1.128 backward,
  // 1.559 lock, 1.628 forward. At each lock-up the sliding solution's sa, read as a torque, is
  // beyond the static torque: only a consistent restart with the new modes sees it lock.
  CheckStickSlip(0.0, 2.0, 7);
}

TEST(Friction, ClutchStartingToSlipLocksWhereSlidingEitherWayContradictsItself) {
  // J2 ahead at 1 rad/s: sliding forward, it locks at 0.0105 s. There, sliding forward gives sa
  // below -tau0_max (so backward) and sliding backward sa above tau0_max (so forward): the
  // fixed-point iteration cycles, and only the locked modes are consistent.
  CheckStickSlip(1.0, 1.2, 6);
}

// A locked clutch in a drive line like the ASV powerplant's: a crank at 800 rad/s and 17000 rad, the
// clutch, a light driven plate, a 2:1 gear and a stiff shaft (5e4 N*m/rad) to a load at 400 rad/s
// and 8500 rad, with a constant drive torque and a sinusoidal load torque, so the stuck torque sa
// passes through zero. The shaft torque is 5e4 times a difference of angles of 1e4 rad: its
// round-off is about 1e-7 N*m. At rtol 1e-8, atol 1e-9 a path variable scaled as 1 was asked for
// 1e-9 N*m where it is near zero, and IDA took 100,000 steps of about 1e-12 s in the first 2e-5 s
// (the same model from angles 0 ran in 3,720 steps); sa's nominal is the torque scale 100 N*m.
TEST(Friction, LockedClutchTorqueThroughZeroAtLargeAnglesPassesTheTightErrorTest) {
  Pipeline p;
  p.Add("drive", "rotational.ConstantTorque");
  p.Add("crank", "rotational.Inertia");
  p.Add("clutch", "rotational.Clutch", {{"mu_pos", model::Table{{0.0, 0.5}}}});
  p.Add("engaged", "signal.Constant");
  p.Add("plate", "rotational.Inertia");
  p.Add("gear", "rotational.IdealGear");
  p.Add("shaft", "rotational.SpringDamper");
  p.Add("load", "rotational.Inertia");
  p.Add("wave", "signal.Sine");
  p.Add("push", "rotational.Torque");
  p.Connect({"drive.flange", "crank.flange_a"});
  p.Connect({"crank.flange_b", "clutch.flange_a"});
  p.Connect({"engaged.y", "clutch.f_normalized"});
  p.Connect({"clutch.flange_b", "plate.flange_a"});
  p.Connect({"plate.flange_b", "gear.flange_a"});
  p.Connect({"gear.flange_b", "shaft.flange_a"});
  p.Connect({"shaft.flange_b", "load.flange_a"});
  p.Connect({"wave.y", "push.tau"});
  p.Connect({"push.flange", "load.flange_b"});
  p.Set("drive.tau_constant", 10.0);
  p.Set("crank.J", 0.02);
  p.Set("clutch.fn_max", 4000.0);
  p.Set("clutch.cgeo", 0.1);
  p.Set("engaged.k", 1.0);
  p.Set("plate.J", 0.0005);
  p.Set("gear.ratio", 2.0);
  p.Set("shaft.c", 5e4);
  p.Set("shaft.d", 3.8);
  p.Set("load.J", 0.37);
  p.Set("wave.amplitude", 150.0);
  p.Set("wave.f", 5.0);
  p.Start("crank.phi", 17000.0);
  p.Start("crank.w", 800.0);
  p.Start("load.phi", 8500.0);
  p.Start("load.w", 400.0);
  p.Build({"clutch.sa", "clutch.mode"});
  run::MemorySink sink;
  const run::RunResult r = p.Run(Options(0.5, 0.01, 1e-8, 1e-9), sink);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_LT(r.stats.steps, 20000);
  const auto sa = sink.Column("clutch.sa"), mode = sink.Column("clutch.mode");
  int crossings = 0;
  for (size_t i = 1; i < sa.size(); ++i) crossings += (sa[i] > 0) != (sa[i - 1] > 0);
  EXPECT_GE(crossings, 4);  // the stuck torque passes through zero, well inside the static 200 N*m
  for (size_t i = 0; i < sa.size(); ++i) {
    EXPECT_LT(std::fabs(sa[i]), 100.0);
    EXPECT_EQ(mode[i], 0.0);
  }
}

}  // namespace
}  // namespace netdae::testing
