// tests/integration/engine_test.cc: end-to-end runs of small models against analytic solutions.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "tests/integration/pipeline_util.h"

namespace netdae::testing {
namespace {

// Zero crossings (rising) of a sampled signal, by linear interpolation.
std::vector<double> RisingZeros(const std::vector<double>& t, const std::vector<double>& x) {
  std::vector<double> z;
  for (size_t i = 1; i < x.size(); ++i)
    if (x[i - 1] < 0 && x[i] >= 0) z.push_back(t[i - 1] + (t[i] - t[i - 1]) * (-x[i - 1]) / (x[i] - x[i - 1]));
  return z;
}

TEST(Engine, TwoInertiasAndASpringOscillateAtTheAnalyticFrequency) {
  Pipeline p;
  p.Add("J1", "rotational.Inertia");
  p.Add("J2", "rotational.Inertia");
  p.Add("spring", "rotational.Spring");
  p.Connect({"J1.flange_b", "spring.flange_a"});
  p.Connect({"spring.flange_b", "J2.flange_a"});
  const double J1 = 1.0, J2 = 2.0, c = 100.0;
  p.Set("J1.J", J1);
  p.Set("J2.J", J2);
  p.Set("spring.c", c);
  p.Start("J1.w", 1.0);
  p.Start("J2.w", 0.0);
  p.Start("J1.phi", 0.0);
  p.Start("J2.phi", 0.0);
  p.Build({"spring.tau", "J1.w", "J2.w"});
  EXPECT_EQ(p.compiled->NumStates(), 4);
  EXPECT_EQ(p.compiled->Size(), 4);  // the sorter leaves no algebraic unknowns for IDA
  // The same with the angles' rows der(phi) = w eliminated before KLU (the default) and without.
  for (const bool reduce : {true, false}) {
    SCOPED_TRACE(reduce ? "derivative-chain rows eliminated" : "full iteration matrix");
    run::RunOptions o;
    o.stop = 10.0;
    o.interval = 1e-3;
    o.rtol = 1e-9;
    o.atol = 1e-11;
    o.reduce_linear_system = reduce;
    run::MemorySink sink;
    const run::RunResult r = p.Run(o, sink);
    ASSERT_TRUE(r.ok) << r.message;
    EXPECT_EQ(r.stats.linear_system_size, reduce ? 2 : 4);
    const std::vector<double> tau = sink.Column("spring.tau");
    const std::vector<double> zeros = RisingZeros(sink.times(), tau);
    ASSERT_GE(zeros.size(), 10u);
    const double period = (zeros.back() - zeros.front()) / static_cast<double>(zeros.size() - 1);
    const double omega = 2 * M_PI / period;
    const double expected = std::sqrt(c * (J1 + J2) / (J1 * J2));
    EXPECT_NEAR(omega / expected, 1.0, 1e-4);
    // Momentum is conserved: J1 w1 + J2 w2 = J1 * 1.
    const std::vector<double> w1 = sink.Column("J1.w"), w2 = sink.Column("J2.w");
    for (size_t i = 0; i < w1.size(); i += 500) EXPECT_NEAR(J1 * w1[i] + J2 * w2[i], J1, 1e-7);
  }
}

}  // namespace
}  // namespace netdae::testing

namespace netdae::testing {
namespace {

TEST(Engine, ExactSpeedSourceDrivingAnInertiaIsIndexReduced) {
  Pipeline p;
  p.Add("ref", "signal.Sine");
  p.Add("speed", "rotational.Speed", {{"exact", true}});
  p.Add("J", "rotational.Inertia");
  p.Connect({"ref.y", "speed.w_ref"});
  p.Connect({"speed.flange", "J.flange_a"});
  p.Set("ref.amplitude", 2.0);
  p.Set("ref.f", 0.5);
  p.Set("J.J", 3.0);
  p.Build({"J.w", "J.flange_b.tau", "speed.flange.tau", "J.phi"});
  EXPECT_GE(p.schedule.stats.differentiations, 1);
  EXPECT_EQ(p.compiled->NumStates(), 1);  // only the angle: the speed is prescribed
  run::RunOptions o;
  o.stop = 2.0;
  o.interval = 0.01;
  o.rtol = 1e-8;
  o.atol = 1e-10;
  run::MemorySink sink;
  const run::RunResult r = p.Run(o, sink);
  ASSERT_TRUE(r.ok) << r.message;
  const auto w = sink.Column("J.w");
  const auto tau = sink.Column("speed.flange.tau");
  const auto phi = sink.Column("J.phi");
  const double om = 2 * M_PI * 0.5;
  for (size_t i = 0; i < w.size(); i += 10) {
    const double t = sink.times()[i];
    EXPECT_NEAR(w[i], 2.0 * std::sin(om * t), 1e-8) << t;
    // The source's flange torque accelerates the inertia: tau_into_source = -J dw/dt.
    EXPECT_NEAR(tau[i], -3.0 * 2.0 * om * std::cos(om * t), 1e-6) << t;
    EXPECT_NEAR(phi[i], 2.0 / om * (1 - std::cos(om * t)), 1e-6) << t;
  }
}

// A filtered speed source (exact = false) on a body whose position is fixed at the start: index
// reduction keeps the position and its derivative as states (a derivative chain), whose link row
// y[der(x)] - y'[x] no equation computes. MSL: the speed follows w_ref with the first-order lag
// (settled at the start), the position integrates it from its start.
void CheckFilteredSpeedSource(const std::string& family, const std::string& body, const std::string& ref_port,
                              const std::string& pos, const std::string& vel, bool fix_body_start) {
  Pipeline p;
  p.Add("ref", "signal.Ramp");
  p.Add("speed", family + ".Speed");
  p.Add("body", body);
  p.Connect({"ref.y", "speed." + ref_port});
  p.Connect({"speed.flange", "body.flange_a"});
  p.Set("ref.offset", 5.0);
  p.Set("ref.height", 20.0);
  p.Set("ref.duration", 10.0);
  p.Set("speed.f_crit", 5.0);
  if (fix_body_start) p.Start("body." + pos, 0.0);
  p.Build({"body." + vel, "body." + pos});
  EXPECT_EQ(p.compiled->NumStates(), 2);
  run::RunOptions o;
  o.stop = 1.0;
  o.interval = 0.01;
  o.rtol = 1e-9;
  o.atol = 1e-11;
  run::MemorySink sink;
  const run::RunResult r = p.Run(o, sink);
  ASSERT_TRUE(r.ok) << r.message;
  const auto v = sink.Column("body." + vel);
  const auto x = sink.Column("body." + pos);
  // w' = wc (5 + 2 t - w), w(0) = 5: w = 5 + 2 t - (2/wc)(1 - exp(-wc t)).
  const double wc = 2 * M_PI * 5.0, k = 2.0 / wc;
  for (size_t i = 0; i < v.size(); i += 5) {
    const double t = sink.times()[i];
    EXPECT_NEAR(v[i], 5 + 2 * t - k * (1 - std::exp(-wc * t)), 1e-6) << family << " t = " << t;
    EXPECT_NEAR(x[i], 5 * t + t * t - k * t + k / wc * (1 - std::exp(-wc * t)), 1e-6) << family << " t = " << t;
  }
}

TEST(Engine, FilteredTranslationalSpeedSourceWithItsFixedPositionStartDrivesAMass) {
  CheckFilteredSpeedSource("translational", "translational.Mass", "v_ref", "s", "v", false);
}

TEST(Engine, FilteredRotationalSpeedSourceDrivesAnInertiaWithAFixedAngle) {
  CheckFilteredSpeedSource("rotational", "rotational.Inertia", "w_ref", "phi", "w", true);
}

// The Cartesian pendulum as user equations with a Lagrange multiplier (index 3).
class Pendulum final : public model::Component {
 public:
  explicit Pendulum(model::ComponentContext& ctx) : Component(ctx) {
    const sym::Expr L = DeclareParameter("L", 1.0, "m", "length");
    const sym::Expr g = DeclareParameter("g", 9.81, "m/s^2", "gravity");
    const sym::Expr x = DeclareVariable("x", "m", "x", {.start = 0.6, .fixed = true, .output = true});
    const sym::Expr y = DeclareVariable("y", "m", "y", {.start = -0.8, .output = true});
    const sym::Expr vx = DeclareVariable("vx", "m/s", "vx", {.start = 0.0, .fixed = true});
    const sym::Expr vy = DeclareVariable("vy", "m/s", "vy", {.start = 0.0});
    const sym::Expr lambda = DeclareVariable("lambda", "N/m", "multiplier");
    AddEquation(sym::der(x) == vx);
    AddEquation(sym::der(y) == vy);
    AddEquation(sym::der(vx) == -lambda * x);
    AddEquation(sym::der(vy) == -lambda * y - g);
    AddEquation(x * x + y * y == L * L);
  }
};

TEST(Engine, CartesianPendulumIndexThreeIsReducedAndKeepsItsLength) {
  Pipeline p;
  model::ComponentContext cc(*p.ctx, "pend", "Pendulum");
  p.root.AdoptChild(std::make_unique<Pendulum>(cc));
  p.Build({"pend.x", "pend.y"});
  // The constraint twice, der(x) = vx and der(y) = vy once each.
  EXPECT_EQ(p.schedule.stats.differentiations, 4);
  EXPECT_EQ(p.compiled->NumStates(), 2);
  run::RunOptions o;
  o.stop = 3.0;
  o.interval = 0.01;
  o.rtol = 1e-8;
  o.atol = 1e-10;
  run::MemorySink sink;
  const run::RunResult r = p.Run(o, sink);
  ASSERT_TRUE(r.ok) << r.message;
  const auto x = sink.Column("pend.x"), y = sink.Column("pend.y");
  for (size_t i = 0; i < x.size(); ++i) EXPECT_NEAR(x[i] * x[i] + y[i] * y[i], 1.0, 1e-6);
  // Released at rest at x = 0.6 (y = -0.8), it swings through the bottom (y = -L) to x = -0.6
  // and back: energy is conserved, so it never rises above its release height.
  EXPECT_LT(*std::min_element(y.begin(), y.end()), -0.9999);
  EXPECT_NEAR(*std::max_element(y.begin(), y.end()), -0.8, 1e-3);
  EXPECT_NEAR(*std::min_element(x.begin(), x.end()), -0.6, 1e-3);
}

}  // namespace
}  // namespace netdae::testing

namespace netdae::testing {
namespace {

// A ball dropped from h0 bounces with restitution e: when h <= 0, reinit(v, -e*pre(v)).
class BouncingBall final : public model::Component {
 public:
  explicit BouncingBall(model::ComponentContext& ctx) : Component(ctx) {
    const sym::Expr g = DeclareParameter("g", 9.81, "m/s^2", "gravity");
    const sym::Expr e = DeclareParameter("e", 0.8, "1", "coefficient of restitution");
    const sym::Expr h = DeclareVariable("h", "m", "height", {.start = 1.0, .fixed = true, .output = true});
    const sym::Expr v = DeclareVariable("v", "m/s", "velocity", {.start = 0.0, .fixed = true, .output = true});
    AddEquation(sym::der(h) == v);
    AddEquation(sym::der(v) == -g);
    AddWhen(h <= 0.0, {}, {{v, -e * sym::pre(v)}});
  }
};

TEST(Engine, BouncingBallHitsTheGroundAtTheAnalyticTimes) {
  Pipeline p;
  model::ComponentContext cc(*p.ctx, "ball", "BouncingBall");
  p.root.AdoptChild(std::make_unique<BouncingBall>(cc));
  p.Build({"ball.h", "ball.v"});
  run::RunOptions o;
  o.stop = 3.0;
  o.interval = 0.01;
  o.rtol = 1e-10;
  o.atol = 1e-12;
  run::MemorySink sink;
  const run::RunResult r = p.Run(o, sink);
  ASSERT_TRUE(r.ok) << r.message;
  // First impact at sqrt(2 h0 / g); each later flight lasts 2 e^k sqrt(2 h0 / g).
  const double g = 9.81, e = 0.8, t1 = std::sqrt(2.0 / g);
  std::vector<double> expected{t1};
  for (int k = 1; k < 5; ++k) expected.push_back(expected.back() + 2 * std::pow(e, k) * t1);
  // Each impact is followed at once by a second event: the relation h <= 0 turns false as the ball
  // leaves the ground. Keep the first of each cluster.
  std::vector<double> impacts;
  for (double t : r.event_times) {
    if (impacts.empty() || t - impacts.back() > 1e-6) impacts.push_back(t);
  }
  ASSERT_GE(impacts.size(), 5u);
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(impacts[k], expected[k], 1e-6) << "bounce " << k + 1;
  // The height never goes (noticeably) below the ground.
  for (double h : sink.Column("ball.h")) EXPECT_GT(h, -1e-6);
}

// A zero-order hold sampling sin(time) every 0.1 s: y holds the last sample.
class Holder final : public model::Component {
 public:
  explicit Holder(model::ComponentContext& ctx) : Component(ctx) {
    const sym::Expr y = DeclareVariable("y", "1", "held value", {.start = -1.0, .output = true, .discrete = true});
    const sym::Expr x = DeclareVariable("x", "1", "integral of y", {.start = 0.0, .fixed = true, .output = true});
    AddEquation(sym::der(x) == y);
    AddSampled(0.0, 0.1, {{y, sym::sin(time())}});
  }
};

TEST(Engine, SampledClauseHoldsItsValueBetweenTicks) {
  Pipeline p;
  model::ComponentContext cc(*p.ctx, "zoh", "Holder");
  p.root.AdoptChild(std::make_unique<Holder>(cc));
  p.Build({"zoh.y", "zoh.x"});
  run::RunOptions o;
  o.stop = 1.0;
  o.interval = 0.05;
  o.rtol = 1e-10;
  o.atol = 1e-12;
  run::MemorySink sink;
  const run::RunResult r = p.Run(o, sink);
  ASSERT_TRUE(r.ok) << r.message;
  const auto y = sink.Column("zoh.y");
  const auto x = sink.Column("zoh.x");
  const auto& t = sink.times();
  double integral = 0.0;
  for (size_t i = 0; i < t.size(); ++i) {
    // Between ticks (t = 0.05, 0.15, ...) y is sin of the last tick.
    const double last_tick = std::floor(t[i] / 0.1 + 1e-9) * 0.1;
    if (std::fabs(t[i] - std::round(t[i] / 0.1) * 0.1) > 1e-9) {
      EXPECT_NEAR(y[i], std::sin(last_tick), 1e-12) << t[i];
    }
  }
  // x integrates the staircase exactly: sum of 0.1 * sin(0.1 k) for k = 0..9 at t = 1.
  for (int k = 0; k < 10; ++k) integral += 0.1 * std::sin(0.1 * k);
  EXPECT_NEAR(x.back(), integral, 1e-8);
}

}  // namespace
}  // namespace netdae::testing

namespace netdae::testing {
namespace {

// Two inertias joined by an ideal gear (ratio 3) and driven by an exact speed source on the first:
// both speeds are prescribed, the gear's torque follows from the accelerations (index 2).
TEST(Engine, GearedInertiasDrivenByASpeedSourceAreIndexReduced) {
  Pipeline p;
  p.Add("ref", "signal.Sine");
  p.Add("speed", "rotational.Speed", {{"exact", true}});
  p.Add("J1", "rotational.Inertia");
  p.Add("gear", "rotational.IdealGear");
  p.Add("J2", "rotational.Inertia");
  p.Connect({"ref.y", "speed.w_ref"});
  p.Connect({"speed.flange", "J1.flange_a"});
  p.Connect({"J1.flange_b", "gear.flange_a"});
  p.Connect({"gear.flange_b", "J2.flange_a"});
  p.Set("gear.ratio", 3.0);
  p.Set("J1.J", 0.5);
  p.Set("J2.J", 4.5);
  p.Set("ref.f", 1.0);
  p.Build({"J1.w", "J2.w", "speed.flange.tau"});
  EXPECT_GE(p.schedule.stats.differentiations, 1);
  run::RunOptions o;
  o.stop = 1.0;
  o.interval = 0.01;
  o.rtol = 1e-8;
  o.atol = 1e-10;
  run::MemorySink sink;
  const run::RunResult r = p.Run(o, sink);
  ASSERT_TRUE(r.ok) << r.message;
  const auto w1 = sink.Column("J1.w"), w2 = sink.Column("J2.w"), tau = sink.Column("speed.flange.tau");
  const double om = 2 * M_PI;
  for (size_t i = 0; i < w1.size(); ++i) {
    const double t = sink.times()[i];
    EXPECT_NEAR(w1[i], std::sin(om * t), 1e-8);
    EXPECT_NEAR(w2[i], std::sin(om * t) / 3.0, 1e-8);
    // Reflected inertia J1 + J2/ratio^2 = 0.5 + 0.5 = 1: the source supplies 1 * dw1/dt.
    EXPECT_NEAR(tau[i], -om * std::cos(om * t), 1e-6) << t;
  }
}

// A prescribed position drives a mass through a rigid connection to a second mass (index 3).
TEST(Engine, PrescribedPositionDrivesRigidlyJoinedMasses) {
  Pipeline p;
  p.Add("ref", "signal.Sine");
  p.Add("pos", "translational.Position", {{"exact", true}});
  p.Add("m1", "translational.Mass");
  p.Add("m2", "translational.Mass");
  p.Connect({"ref.y", "pos.s_ref"});
  p.Connect({"pos.flange", "m1.flange_a"});
  p.Connect({"m1.flange_b", "m2.flange_a"});
  p.Set("m1.m", 2.0);
  p.Set("m2.m", 3.0);
  p.Set("ref.amplitude", 0.1);
  p.Set("ref.f", 0.5);
  p.Build({"m2.s", "m2.v", "pos.flange.f"});
  EXPECT_GE(p.schedule.stats.differentiations, 2);
  run::RunOptions o;
  o.stop = 2.0;
  o.interval = 0.01;
  o.rtol = 1e-8;
  o.atol = 1e-10;
  run::MemorySink sink;
  const run::RunResult r = p.Run(o, sink);
  ASSERT_TRUE(r.ok) << r.message;
  const auto s = sink.Column("m2.s"), v = sink.Column("m2.v"), f = sink.Column("pos.flange.f");
  const double om = M_PI;
  for (size_t i = 0; i < s.size(); ++i) {
    const double t = sink.times()[i];
    EXPECT_NEAR(s[i], 0.1 * std::sin(om * t), 1e-8);
    EXPECT_NEAR(v[i], 0.1 * om * std::cos(om * t), 1e-7);
    // The source accelerates 5 kg: force into the source = 5 * 0.1 om^2 sin(om t).
    EXPECT_NEAR(f[i], 5 * 0.1 * om * om * std::sin(om * t), 1e-5) << t;
  }
}

}  // namespace
}  // namespace netdae::testing

namespace netdae::testing {
namespace {

// Runs a model built by `build`, once as it is and once with an unrelated integrator state added
// (so that IDA integrates it), recording `outputs`.
struct WithAndWithoutState {
  run::MemorySink alone, with_state;
  run::RunResult r_alone, r_state;
  int states_alone = -1;
  WithAndWithoutState(const std::function<void(Pipeline&)>& build, const std::vector<std::string>& outputs,
                      const run::RunOptions& o) {
    Pipeline a;
    build(a);
    a.Build(outputs);
    states_alone = a.compiled->Size();
    r_alone = a.Run(o, alone);
    Pipeline b;
    build(b);
    b.Add("extra_one", "signal.Constant");
    b.Add("extra_state", "signal.Integrator");
    b.Connect({"extra_one.y", "extra_state.u"});
    b.Build(outputs);
    r_state = b.Run(o, with_state);
  }
  // Both runs gave the same rows.
  void ExpectSameRows(double tol) const {
    ASSERT_EQ(alone.times().size(), with_state.times().size());
    for (size_t i = 0; i < alone.times().size(); ++i) {
      EXPECT_NEAR(alone.times()[i], with_state.times()[i], 1e-12);
      for (size_t j = 0; j < alone.rows()[i].size(); ++j)
        EXPECT_NEAR(alone.rows()[i][j], with_state.rows()[i][j], tol)
            << alone.outputs()[j].name << " at t = " << alone.times()[i];
    }
  }
};

// signal.LegGait alone has no state: u = f_c*time + phase - n, and the when-clause
// f_c*time + phase - n >= 1 counts the cycles.
TEST(Engine, ModelWithoutStatesFiresWhenClausesWhereTheirConditionsCross) {
  run::RunOptions o;
  o.stop = 9.0;
  o.interval = 0.05;
  WithAndWithoutState runs(
      [](Pipeline& p) {
        p.Add("gait", "signal.LegGait");
        p.Set("gait.phase", 0.3);
      },
      {"gait.u", "gait.cycles"}, o);
  ASSERT_EQ(runs.states_alone, 0);
  ASSERT_TRUE(runs.r_alone.ok) << runs.r_alone.message;
  ASSERT_TRUE(runs.r_state.ok) << runs.r_state.message;
  const auto u = runs.alone.Column("gait.u"), cycles = runs.alone.Column("gait.cycles");
  const auto& t = runs.alone.times();
  const double f_c = 1.097 * 0.5 / 1.646;
  for (size_t i = 0; i < t.size(); ++i) {
    const double raw = f_c * t[i] + 0.3;
    EXPECT_GE(u[i], 0.0) << t[i];
    EXPECT_LT(u[i], 1.0) << t[i];
    EXPECT_EQ(cycles[i], std::floor(raw)) << t[i];
    EXPECT_NEAR(u[i], raw - std::floor(raw), 1e-12) << t[i];
  }
  EXPECT_EQ(cycles.back(), 3.0);
  // The wraps are events at (k - phase)/f_c.
  for (int k = 1; k <= 3; ++k) {
    const double expected = (k - 0.3) / f_c;
    double nearest = HUGE_VAL;
    for (double te : runs.r_alone.event_times)
      if (std::fabs(te - expected) < std::fabs(nearest - expected)) nearest = te;
    EXPECT_NEAR(nearest, expected, 1e-9) << "wrap " << k;
  }
  runs.ExpectSameRows(1e-9);
}

// A sampler on a sine has no state either; its clock ticks every 0.1 s.
TEST(Engine, ModelWithoutStatesFiresSampledClausesAtTheirTicks) {
  run::RunOptions o;
  o.stop = 1.0;
  o.interval = 0.025;
  WithAndWithoutState runs(
      [](Pipeline& p) {
        p.Add("sine", "signal.Sine");
        p.Add("sampler", "signal.Sampler");
        p.Connect({"sine.y", "sampler.u"});
      },
      {"sine.y", "sampler.y"}, o);
  ASSERT_EQ(runs.states_alone, 0);
  ASSERT_TRUE(runs.r_alone.ok) << runs.r_alone.message;
  ASSERT_TRUE(runs.r_state.ok) << runs.r_state.message;
  const auto y = runs.alone.Column("sampler.y");
  const auto& t = runs.alone.times();
  for (size_t i = 0; i < t.size(); ++i) {
    // Away from the ticks y holds sin(2 pi t_k) of the last tick t_k (at a tick the row is the
    // left limit).
    if (std::fabs(t[i] / 0.1 - std::round(t[i] / 0.1)) < 1e-6) continue;
    const double last_tick = std::floor(t[i] / 0.1) * 0.1;
    EXPECT_NEAR(y[i], std::sin(2 * M_PI * last_tick), 1e-12) << t[i];
  }
  EXPECT_EQ(runs.r_alone.events, runs.r_state.events);
  runs.ExpectSameRows(1e-12);
}

// An integrator starting at 0 drives u > 0: the operands are equal at the start, where IDA masks
// the root function; the output must become 1 just after t = 0 and still follow the later
// crossings. y = sin(2 pi t)/(2 pi): positive on (0, 0.5) and (1, 1.5), negative on (0.5, 1).
TEST(Engine, RelationWithEqualOperandsAtTheStartSwitchesJustAfterIt) {
  Pipeline p;
  p.Add("cos", "signal.Sine");
  p.Add("integral", "signal.Integrator");
  p.Add("positive", "signal.GreaterThreshold");
  p.Connect({"cos.y", "integral.u"});
  p.Connect({"integral.y", "positive.u"});
  p.Set("cos.phase", M_PI / 2);
  p.Build({"integral.y", "positive.y"});
  run::RunOptions o;
  o.stop = 1.5;
  o.interval = 0.05;
  o.rtol = 1e-9;
  o.atol = 1e-12;
  run::MemorySink sink;
  const run::RunResult r = p.Run(o, sink);
  ASSERT_TRUE(r.ok) << r.message;
  const auto y = sink.Column("positive.y");
  const auto& t = sink.times();
  EXPECT_EQ(y[0], 0.0);  // at t = 0 itself u > 0 is false
  for (size_t i = 1; i < t.size(); ++i) {
    const double phase = std::fmod(t[i], 1.0);
    if (std::fabs(phase - 0.5) < 1e-6 || phase < 1e-6 || phase > 1 - 1e-6) continue;
    EXPECT_EQ(y[i], phase < 0.5 ? 1.0 : 0.0) << t[i];
  }
  ASSERT_GE(r.event_times.size(), 3u);
  EXPECT_LT(r.event_times[0], 1e-6);
  EXPECT_NEAR(r.event_times[1], 0.5, 1e-6);
  EXPECT_NEAR(r.event_times[2], 1.0, 1e-6);
}

// The same with a ramp from 0 (no state of its own), with and without a state for IDA.
TEST(Engine, RelationOnARampFromItsThresholdSwitchesJustAfterTheStart) {
  run::RunOptions o;
  o.stop = 0.5;
  o.interval = 0.1;
  WithAndWithoutState runs(
      [](Pipeline& p) {
        p.Add("ramp", "signal.Ramp");
        p.Add("positive", "signal.GreaterThreshold");
        p.Connect({"ramp.y", "positive.u"});
      },
      {"ramp.y", "positive.y"}, o);
  ASSERT_TRUE(runs.r_alone.ok) << runs.r_alone.message;
  ASSERT_TRUE(runs.r_state.ok) << runs.r_state.message;
  for (const run::MemorySink* s : {&runs.alone, &runs.with_state}) {
    const auto y = s->Column("positive.y");
    EXPECT_EQ(y[0], 0.0);
    for (size_t i = 1; i < y.size(); ++i) EXPECT_EQ(y[i], 1.0) << s->times()[i];
  }
  ASSERT_EQ(runs.r_state.event_times.size(), 1u);
  EXPECT_LT(runs.r_state.event_times[0], 1e-6);
  runs.ExpectSameRows(1e-12);
}

}  // namespace
}  // namespace netdae::testing
