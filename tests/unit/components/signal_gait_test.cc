// tests/unit/components/signal_gait_test.cc: signal.LegGait against its closed-form references
// (support and transfer phases, the quintic and raised-cosine profiles, the tripod loads and the
// pressure references), and a Position source driven by it, which makes the sorter differentiate the
// gait's equations through its discrete cycle counter.
#include <cmath>

#include "tests/unit/components/hydraulic_test_util.h"

namespace netdae::hydtest {
namespace {

// Defaults of the block: v_M = 1.097 m/s, R_l = 1.646 m, beta_d = 0.5, gamma_x = 5, gamma_z = -4.
constexpr double kVM = 1.097, kRl = 1.646, kBeta = 0.5, kGx = 5.0, kGz = -4.0;
constexpr double kFc = kVM * kBeta / kRl;  // cycle frequency
constexpr double kS = kRl / kGx;           // drive stroke

struct Expected {
  double support, x, vx, z, vz, Fz, Fx, px, pz;
};

Expected Reference(double t, double phase, double F0, double F1, double grade) {
  const double x_front = 0.35, z_support = 0.15, h = 0.30, A_x = 2e-3, A_z = 3e-3, a6 = 1180;
  double u = kFc * t + phase;
  u -= std::floor(u);
  Expected e{};
  if (u < kBeta) {
    const double sigma = u / kBeta;
    e = {1, x_front - kS * sigma, -kS * kFc / kBeta, z_support, 0, F0 + F1 * sigma, 0, 0, 0};
  } else {
    const double tau = (u - kBeta) / (1 - kBeta), dtau = kFc / (1 - kBeta);
    const double q = tau * tau * tau * (10 - 15 * tau + 6 * tau * tau);
    const double dz = h / kGz;
    e = {0, x_front - kS + kS * q, kS * 30 * tau * tau * (1 - tau) * (1 - tau) * dtau,
         z_support + dz * (1 - std::cos(2 * M_PI * tau)) / 2, dz * M_PI * std::sin(2 * M_PI * tau) * dtau, 0, 0, 0, 0};
  }
  e.Fx = grade * e.Fz;
  e.px = -e.support * kGx * e.Fx / A_x;
  e.pz = e.support * (a6 - kGz * e.Fz) / A_z;
  return e;
}

TEST(SignalGait, FollowsTheSupportAndTransferReferencesOverThreeCycles) {
  Pipeline p;
  p.Add("gait", "signal.LegGait");
  p.Set("gait.phase", 0.3);
  p.Set("gait.F0", 16680);
  p.Set("gait.F1", -16680);
  p.Set("gait.grade", 0.6);
  // A mass dragged by a Position source on x_ref: the sorter differentiates x_ref = f(time, n).
  p.Add("body", "translational.Position", {{"exact", true}});
  p.Add("m", "translational.Mass");
  p.Connect({"gait.x_ref", "body.s_ref"});
  p.Connect({"body.flange", "m.flange_a"});
  p.Start("m.s", 0.0, false);  // guesses: the gait decides where the mass is
  p.Start("m.v", 0.0, false);
  // A state of its own: a model with no states takes the algebraic path, which fires no when-clauses
  // (a known limitation, see the engine issue).
  p.Add("one", "signal.Constant");
  p.Add("clock", "signal.Integrator");
  p.Connect({"one.y", "clock.u"});
  run::RunResult r;
  const auto sink = RunModel(p,
                             {"gait.support", "gait.x_ref", "gait.vx_ref", "gait.z_ref", "gait.vz_ref", "gait.F_z",
                              "gait.F_x", "gait.px_ref", "gait.pz_ref", "gait.cycles", "m.v"},
                             Options(3 / kFc, 0.01), &r);
  ASSERT_TRUE(r.ok) << r.message;
  const auto& t = sink.times();
  // Lift-offs and wraps: two events per cycle.
  EXPECT_EQ(r.events, 6);
  for (size_t i = 0; i < t.size(); ++i) {
    const double u = kFc * t[i] + 0.3;
    const double frac = u - std::floor(u);
    if (std::fabs(frac) < 1e-6 || std::fabs(frac - kBeta) < 1e-6 || std::fabs(frac - 1) < 1e-6) continue;
    const Expected e = Reference(t[i], 0.3, 16680, -16680, 0.6);
    EXPECT_EQ(sink.Column("gait.support")[i], e.support) << t[i];
    EXPECT_NEAR(sink.Column("gait.x_ref")[i], e.x, 1e-12) << t[i];
    EXPECT_NEAR(sink.Column("gait.vx_ref")[i], e.vx, 1e-12) << t[i];
    EXPECT_NEAR(sink.Column("gait.z_ref")[i], e.z, 1e-12) << t[i];
    EXPECT_NEAR(sink.Column("gait.vz_ref")[i], e.vz, 1e-12) << t[i];
    EXPECT_NEAR(sink.Column("gait.F_z")[i], e.Fz, 1e-8) << t[i];
    EXPECT_NEAR(sink.Column("gait.F_x")[i], e.Fx, 1e-8) << t[i];
    EXPECT_NEAR(sink.Column("gait.px_ref")[i], e.px, 1e-3) << t[i];
    EXPECT_NEAR(sink.Column("gait.pz_ref")[i], e.pz, 1e-3) << t[i];
    // The dragged mass moves at the reference velocity: der(x_ref) reached the mass.
    EXPECT_NEAR(sink.Column("m.v")[i], e.vx, 1e-9) << t[i];
    EXPECT_EQ(sink.Column("gait.cycles")[i], std::floor(u)) << t[i];
  }
  // The references are continuous across the phase boundaries (no jump in position).
  EXPECT_NEAR(Reference(kBeta / kFc - 0.3 / kFc - 1e-9, 0.3, 0, 0, 0).x,
              Reference(kBeta / kFc - 0.3 / kFc + 1e-9, 0.3, 0, 0, 0).x, 1e-6);
}

}  // namespace
}  // namespace netdae::hydtest
