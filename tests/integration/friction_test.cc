// tests/integration/friction_test.cc: the MSL stick/slip clutch between two inertias: it locks at
// the analytic instant, and breaks away when the transmitted torque exceeds the static friction.
#include <gtest/gtest.h>

#include <cmath>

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
  run::RunOptions o;
  o.stop = 2.0;
  o.interval = 0.01;
  o.rtol = 1e-8;
  o.atol = 1e-10;
  run::MemorySink sink;
  const run::RunResult r = m.p.Run(o, sink);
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

}  // namespace
}  // namespace netdae::testing
