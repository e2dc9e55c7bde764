// tests/unit/components/signal_events_test.cc: blocks that switch at events: comparators and logic,
// Hysteresis, Timer, the sampled blocks (Sampler, ZeroOrderHold, UnitDelay) and the Sequencer,
// simulated end to end with the event engine.
#include <cmath>

#include "tests/unit/components/hydraulic_test_util.h"

namespace netdae::hydtest {
namespace {

void AddClock(Pipeline& p) {
  p.Add("one", "signal.Constant");
  p.Add("clock", "signal.Integrator");
  p.Connect({"one.y", "clock.u"});
}

// Value of a piecewise-constant column away from its switching instants.
bool NearSwitch(double t, const std::vector<double>& switches, double tol = 1e-6) {
  for (double s : switches)
    if (std::fabs(t - s) < tol) return true;
  return false;
}

// sin(2*pi/12) rounds to exactly 0.5, so the first crossing of gt is an exact one (see
// LimIntegratorStopsAtItsLimits).
TEST(SignalEvents, ComparatorsAndLogicSwitchAtTheCrossings) {
  Pipeline p;
  AddClock(p);
  p.Add("sine", "signal.Sine");
  p.Add("gt", "signal.GreaterThreshold");
  p.Add("le", "signal.LessEqualThreshold");
  p.Add("ge", "signal.GreaterEqualThreshold");
  p.Add("lt", "signal.LessThreshold");
  p.Add("greater", "signal.Greater");
  p.Add("less", "signal.Less");
  p.Add("and", "signal.And");
  p.Add("or", "signal.Or");
  p.Add("not", "signal.Not");
  p.Connect({"sine.y", "gt.u", "le.u", "ge.u", "lt.u", "greater.u1", "less.u1"});
  // u2 = time - 0.25, so u1 and u2 are not equal at the start (see the engine report).
  p.Add("shift", "signal.Add");
  p.Add("quarter", "signal.Constant");
  p.Set("quarter.k", -0.25);
  p.Connect({"clock.y", "shift.u1"});
  p.Connect({"quarter.y", "shift.u2"});
  p.Connect({"shift.y", "greater.u2", "less.u2"});
  p.Connect({"gt.y", "and.u1", "or.u1", "not.u"});
  p.Connect({"lt.y", "and.u2"});
  p.Connect({"ge.y", "or.u2"});
  p.Set("gt.threshold", 0.5);
  p.Set("le.threshold", 0.5);
  p.Set("ge.threshold", -0.5);
  p.Set("lt.threshold", 0.9);
  run::RunResult r;
  const auto sink = RunModel(p, {"sine.y", "shift.y", "gt.y", "le.y", "ge.y", "lt.y", "greater.y", "less.y", "and.y",
                                 "or.y", "not.y"},
                             Options(2.0, 0.005), &r);
  ASSERT_FALSE(sink.times().empty());
  const auto& t = sink.times();
  const auto u = sink.Column("sine.y"), c = sink.Column("shift.y");
  std::vector<double> switches;
  for (double s : {0.5, 0.9, -0.5})
    for (int k = 0; k < 2; ++k) {
      const double a = std::asin(s) / (2 * M_PI);
      for (double base : {a, 0.5 - a}) switches.push_back(base + k + (base < 0 ? 1 : 0));
    }
  for (size_t i = 0; i < t.size(); ++i) {
    if (NearSwitch(t[i], switches, 1e-4)) continue;
    EXPECT_EQ(sink.Column("gt.y")[i], u[i] > 0.5 ? 1.0 : 0.0) << t[i];
    EXPECT_EQ(sink.Column("le.y")[i], u[i] <= 0.5 ? 1.0 : 0.0) << t[i];
    EXPECT_EQ(sink.Column("ge.y")[i], u[i] >= -0.5 ? 1.0 : 0.0) << t[i];
    EXPECT_EQ(sink.Column("lt.y")[i], u[i] < 0.9 ? 1.0 : 0.0) << t[i];
    EXPECT_EQ(sink.Column("and.y")[i], (u[i] > 0.5 && u[i] < 0.9) ? 1.0 : 0.0) << t[i];
    EXPECT_EQ(sink.Column("or.y")[i], (u[i] > 0.5 || u[i] >= -0.5) ? 1.0 : 0.0) << t[i];
    EXPECT_EQ(sink.Column("not.y")[i], u[i] > 0.5 ? 0.0 : 1.0) << t[i];
    if (std::fabs(u[i] - c[i]) > 1e-4) {
      EXPECT_EQ(sink.Column("greater.y")[i], u[i] > c[i] ? 1.0 : 0.0) << t[i];
      EXPECT_EQ(sink.Column("less.y")[i], u[i] < c[i] ? 1.0 : 0.0) << t[i];
    }
  }
  // The first crossing of 0.5 is an event at asin(0.5)/(2 pi) = 1/12 s.
  bool found = false;
  for (double te : r.event_times) found = found || std::fabs(te - 1.0 / 12) < 1e-8;
  EXPECT_TRUE(found);
}

TEST(SignalEvents, HysteresisSwitchesAtItsTwoThresholds) {
  Pipeline p;
  p.Add("sine", "signal.Sine");
  p.Add("h", "signal.Hysteresis");
  p.Add("count", "signal.Integrator");  // time spent switched on
  p.Connect({"sine.y", "h.u"});
  p.Connect({"h.y", "count.u"});
  p.Set("h.uLow", -0.5);
  p.Set("h.uHigh", 0.5);
  const auto sink = RunModel(p, {"sine.y", "h.y", "count.y"}, Options(2.0, 0.005));
  ASSERT_FALSE(sink.times().empty());
  // On from asin(0.5) (t = 1/12) until the sine falls below -0.5 (t = 7/12), every period.
  const auto& t = sink.times();
  const auto y = sink.Column("h.y");
  for (size_t i = 0; i < t.size(); ++i) {
    const double ph = std::fmod(t[i], 1.0);
    if (std::fabs(ph - 1.0 / 12) < 1e-4 || std::fabs(ph - 7.0 / 12) < 1e-4) continue;
    EXPECT_EQ(y[i], (ph > 1.0 / 12 && ph < 7.0 / 12) ? 1.0 : 0.0) << t[i];
  }
  EXPECT_NEAR(At(sink, "count.y", 2.0), 2 * 0.5, 1e-6);
}

TEST(SignalEvents, HysteresisStartsRightWhateverPreYStart) {
  // u starts above uHigh with pre_y_start = false, then falls into the band: y stays 1.
  Pipeline p;
  AddClock(p);
  p.Add("ramp", "signal.Ramp");
  p.Add("h", "signal.Hysteresis", {{"pre_y_start", false}});
  p.Connect({"ramp.y", "h.u"});
  p.Set("ramp.offset", 2.0);
  p.Set("ramp.height", -4.0);  // 2 -> -2 over 1 s
  p.Set("h.uLow", -1.0);
  p.Set("h.uHigh", 1.0);
  const auto sink = RunModel(p, {"h.y"}, Options(1.0, 0.01));
  ASSERT_FALSE(sink.times().empty());
  EXPECT_EQ(At(sink, "h.y", 0.0), 1.0);
  EXPECT_EQ(At(sink, "h.y", 0.5), 1.0);  // u = 0, in the band, after coming from above
  EXPECT_EQ(At(sink, "h.y", 0.9), 0.0);  // u = -1.6 < uLow
}

TEST(SignalEvents, TimerCountsWhileItsInputIsTrue) {
  Pipeline p;
  p.Add("pulse", "signal.Pulse");
  p.Add("timer", "signal.Timer");
  p.Add("area", "signal.Integrator");
  p.Connect({"pulse.y", "timer.u"});
  p.Connect({"timer.y", "area.u"});
  p.Set("pulse.period", 1.0);
  p.Set("pulse.width", 40.0);
  p.Set("pulse.startTime", 0.3);
  const auto sink = RunModel(p, {"timer.y", "area.y"}, Options(2.5, 0.01));
  ASSERT_FALSE(sink.times().empty());
  EXPECT_NEAR(At(sink, "timer.y", 0.2), 0.0, 1e-12);
  EXPECT_NEAR(At(sink, "timer.y", 0.55), 0.25, 1e-9);
  EXPECT_NEAR(At(sink, "timer.y", 0.9), 0.0, 1e-12);
  EXPECT_NEAR(At(sink, "timer.y", 1.6), 0.3, 1e-9);  // restarted at 1.3
  // Each on-phase adds the area of a ramp: 0.4^2/2; the third has lasted 0.2 s at 2.5.
  EXPECT_NEAR(At(sink, "area.y", 2.5), 2 * 0.08 + 0.02, 1e-6);
}

TEST(SignalEvents, SamplerAndZeroOrderHoldHoldTheLastSample) {
  Pipeline p;
  AddClock(p);
  p.Add("s", "signal.Sampler");
  p.Add("zoh", "signal.ZeroOrderHold");
  p.Add("delay", "signal.UnitDelay", {{"y_start", -1.0}});
  p.Connect({"clock.y", "s.u", "zoh.u", "delay.u"});
  p.Set("s.samplePeriod", 0.1);
  p.Set("zoh.samplePeriod", 0.25);
  p.Set("zoh.startTime", 0.05);
  p.Set("delay.samplePeriod", 0.2);
  run::RunResult r;
  const auto sink = RunModel(p, {"s.y", "zoh.y", "delay.y"}, Options(1.0, 0.01), &r);
  ASSERT_FALSE(sink.times().empty());
  const auto& t = sink.times();
  const auto s = sink.Column("s.y"), zoh = sink.Column("zoh.y"), delay = sink.Column("delay.y");
  for (size_t i = 0; i < t.size(); ++i) {
    const double k = std::floor(t[i] / 0.1 + 1e-9);
    if (std::fabs(t[i] - 0.1 * std::round(t[i] / 0.1)) > 1e-9) {
      EXPECT_NEAR(s[i], 0.1 * k, 1e-9) << t[i];
    }
    const double kz = std::floor((t[i] - 0.05) / 0.25 + 1e-9);
    if (std::fabs((t[i] - 0.05) / 0.25 - std::round((t[i] - 0.05) / 0.25)) > 1e-6) {
      EXPECT_NEAR(zoh[i], t[i] < 0.05 ? 0.0 : 0.05 + 0.25 * kz, 1e-9) << t[i];
    }
    const double kd = std::floor(t[i] / 0.2 + 1e-9);
    if (std::fabs(t[i] / 0.2 - std::round(t[i] / 0.2)) > 1e-6) {
      // y(k) = u(k - 1): at tick k (t = 0.2 k) it takes the clock value of tick k - 1.
      EXPECT_NEAR(delay[i], kd < 1 ? -1.0 : 0.2 * (kd - 1), 1e-9) << t[i];
    }
  }
}

// A digital controller's sample and hold driving a lightly damped plant (the ASV's servovalves
// behind their 10 ms zero-order holds): every tick steps the plant's input, so IDA restarts at each.
// The answer is exact tick by tick (the input is constant between ticks), and the restarts after
// the first try their first step at the size the tick before accepted rather than at IDA's
// estimate 0.5/||y'||, which took a step and a Jacobian per doubling of h.
TEST(SignalEvents, ZeroOrderHoldIntoASecondOrderPlantRestartsCheaplyAtEachTick) {
  const double T = 0.01, w = 2 * M_PI * 60, D = 0.1, f = 3.0;
  Pipeline p;
  p.Add("sine", "signal.Sine");
  p.Add("zoh", "signal.ZeroOrderHold");
  p.Add("plant", "signal.SecondOrder");
  p.Set("sine.f", f);
  p.Set("zoh.samplePeriod", T);
  p.Set("plant.w", w);
  p.Set("plant.D", D);
  p.Start("plant.y", 0.0);
  p.Start("plant.yd", 0.0);
  p.Connect({"sine.y", "zoh.u"});
  p.Connect({"zoh.y", "plant.u"});
  run::RunResult r;
  const double stop = 0.5;
  const auto sink = RunModel(p, {"zoh.y", "plant.y", "plant.yd"}, Options(stop, T / 4, 1e-6, 1e-8), &r);
  ASSERT_FALSE(sink.times().empty());
  // x'' + 2 D w x' + w^2 x = w^2 u_k on [kT, (k+1)T) with u_k = sin(2 pi f k T), x(0) = x'(0) = 0.
  const double wd = w * std::sqrt(1 - D * D);
  auto propagate = [&](double u, double x, double v, double tau, double* xo, double* vo) {
    const double e0 = x - u, c = (v + D * w * e0) / wd, decay = std::exp(-D * w * tau);
    *xo = u + decay * (e0 * std::cos(wd * tau) + c * std::sin(wd * tau));
    *vo = decay * (-D * w * (e0 * std::cos(wd * tau) + c * std::sin(wd * tau)) +
                   wd * (-e0 * std::sin(wd * tau) + c * std::cos(wd * tau)));
  };
  const auto& t = sink.times();
  const auto x = sink.Column("plant.y"), v = sink.Column("plant.yd");
  double max_err = 0.0, max_err_v = 0.0;
  for (size_t i = 0; i < t.size(); ++i) {
    // At a tick the row is the left limit: the input of the interval before.
    int k_now = static_cast<int>(std::floor(t[i] / T + 1e-9));
    if (k_now > 0 && std::fabs(t[i] - k_now * T) < 1e-9) --k_now;
    double xe = 0.0, ve = 0.0;
    for (int k = 0; k <= k_now; ++k) {
      const double tau = std::min(T, t[i] - k * T);
      propagate(std::sin(2 * M_PI * f * k * T), xe, ve, tau, &xe, &ve);
    }
    max_err = std::max(max_err, std::fabs(x[i] - xe));
    max_err_v = std::max(max_err_v, std::fabs(v[i] - ve) / w);
  }
  std::printf("zoh into second order: max |y - exact| = %.2e, max |yd - exact| / w = %.2e, steps %ld, "
              "Jacobians %ld (iteration matrices %ld, %ld rebuilt), %ld events\n",
              max_err, max_err_v, r.stats.steps, r.stats.jacobian_evals, r.stats.iteration_matrices,
              r.stats.iteration_matrices_reused, r.events);
  EXPECT_LT(max_err, 1e-4);
  EXPECT_LT(max_err_v, 1e-4);
  EXPECT_EQ(r.events, static_cast<long>(stop / T + 0.5));  // every tick changes the held value
  // Measured: 3,722 steps and 165 evaluations of the model's Jacobian (3 a tick); IDA asked for
  // 596 iteration matrices (12 a tick) and 488 were rebuilt from the saved dF/dy and dF/dy'. With
  // a fresh Jacobian for each it was 686; from IDA's first-step estimate at every tick,
  // 4,011 steps and 1,204 (24 a tick: about one per doubling of h).
  EXPECT_LT(r.stats.steps, 3850);
  EXPECT_LT(r.stats.jacobian_evals, 220);
  EXPECT_GT(r.stats.iteration_matrices_reused, r.stats.iteration_matrices / 2);
  EXPECT_EQ(r.stats.quick_restarts, r.events);
}

TEST(SignalEvents, SequencerWalksItsSegmentsInOrder) {
  // Three timed segments (exit when elapsed > T_k), cyclic back to segment 2. Entering a segment
  // resets elapsed, so the next segment's exit condition (a comparator on elapsed) must be read
  // after the relations have settled, not from the values before the jump.
  Pipeline p;
  p.Add("seq", "signal.Sequencer",
        {{"table", model::Table{{800, 0}, {2050, 1}, {900, -1}}},
         {"names", std::string("N_des, lift")},
         {"restart", 2.0}});
  const double T[3] = {0.5, 1.0, 0.75};
  for (int k = 1; k <= 3; ++k) {
    const std::string c = "exit" + std::to_string(k);
    p.Add(c, "signal.GreaterThreshold");
    p.Connect({"seq.elapsed", c + ".u"});
    p.Connect({c + ".y", "seq." + c});
    p.Set(c + ".threshold", T[k - 1]);
  }
  p.Add("count", "signal.Integrator");
  p.Connect({"seq.lift", "count.u"});
  const auto sink = RunModel(p, {"seq.segment", "seq.N_des", "seq.lift", "seq.cycles", "seq.elapsed"},
                             Options(4.9, 0.01));
  ASSERT_FALSE(sink.times().empty());
  // Segment boundaries: 0.5 (1 -> 2), 1.5 (2 -> 3), 2.25 (3 -> 2), 3.25 (2 -> 3), 4.0 (3 -> 2).
  const double b[] = {0.5, 1.5, 2.25, 3.25, 4.0};
  auto expected = [&](double t) {
    if (t < b[0]) return 1;
    if (t < b[1]) return 2;
    if (t < b[2]) return 3;
    if (t < b[3]) return 2;
    if (t < b[4]) return 3;
    return 2;
  };
  const double N[] = {800, 2050, 900}, lift[] = {0, 1, -1};
  const auto& t = sink.times();
  for (size_t i = 0; i < t.size(); ++i) {
    if (NearSwitch(t[i], {b[0], b[1], b[2], b[3], b[4]})) continue;
    const int seg = expected(t[i]);
    EXPECT_EQ(sink.Column("seq.segment")[i], seg) << t[i];
    EXPECT_EQ(sink.Column("seq.N_des")[i], N[seg - 1]) << t[i];
    EXPECT_EQ(sink.Column("seq.lift")[i], lift[seg - 1]) << t[i];
  }
  EXPECT_EQ(At(sink, "seq.cycles", 2.0), 0.0);
  EXPECT_EQ(At(sink, "seq.cycles", 3.0), 1.0);
  EXPECT_EQ(At(sink, "seq.cycles", 4.5), 2.0);
  EXPECT_NEAR(At(sink, "seq.elapsed", 2.75), 0.5, 1e-9);
}

TEST(SignalEvents, SequencerRampsAndTracksPerSegment) {
  // Two segments; segment 1 ramps lift 0 -> 1 over 0.4 s, ends when the tracked clock has advanced
  // 0.6 since entry; segment 2 is final (cyclic = false).
  Pipeline p;
  AddClock(p);
  p.Add("seq", "signal.Sequencer",
        {{"table", model::Table{{0.0}, {5.0}}},
         {"ramp_to", model::Table{{1.0}, {5.0}}},
         {"ramp_time", std::vector<double>{0.4, 0.0}},
         {"cyclic", false},
         {"ntrack", 1.0}});
  p.Add("exit1", "signal.GreaterThreshold");
  p.Add("never", "signal.Constant");
  p.Connect({"clock.y", "seq.track1"});
  p.Connect({"seq.dtrack1", "exit1.u"});
  p.Connect({"exit1.y", "seq.exit1"});
  p.Connect({"never.y", "seq.exit2"});
  p.Set("exit1.threshold", 0.6);
  p.Set("never.k", 0.0);
  const auto sink = RunModel(p, {"seq.y1", "seq.segment", "seq.dtrack1"}, Options(2.0, 0.01));
  ASSERT_FALSE(sink.times().empty());
  EXPECT_NEAR(At(sink, "seq.y1", 0.2), 0.5, 1e-9);
  EXPECT_NEAR(At(sink, "seq.y1", 0.5), 1.0, 1e-9);
  EXPECT_EQ(At(sink, "seq.segment", 0.7), 2.0);
  EXPECT_EQ(At(sink, "seq.segment", 2.0), 2.0);
  EXPECT_NEAR(At(sink, "seq.y1", 1.0), 5.0, 1e-9);
  EXPECT_NEAR(At(sink, "seq.dtrack1", 1.6), 1.0, 1e-9);  // counted from the entry at 0.6
}

TEST(SignalEvents, SequencerRejectsBadTables) {
  sym::Context ctx;
  auto make = [&](std::map<std::string, model::StructuralValue> s) {
    model::ComponentContext cc(ctx, "seq", "signal.Sequencer", std::move(s));
    return Library().Create("signal.Sequencer", cc);
  };
  EXPECT_THROW(make({{"table", model::Table{{1, 2}, {3}}}}), Error);
  EXPECT_THROW(make({{"table", model::Table{{1, 2}}}, {"names", std::string("a")}}), Error);
  EXPECT_THROW(make({{"table", model::Table{{1}}}, {"names", std::string("segment")}}), Error);
  EXPECT_THROW(make({{"table", model::Table{{1}}}, {"restart", 2.0}}), Error);
  EXPECT_THROW(make({{"table", model::Table{{1}}}, {"ramp_to", model::Table{{2}}}}), Error);
  const auto ok = make({{"table", model::Table{{1, 2}, {3, 4}}}, {"names", std::string("gear, speed")}});
  EXPECT_NE(ok->FindPort("gear"), nullptr);
  EXPECT_NE(ok->FindPort("exit2"), nullptr);
}

}  // namespace
}  // namespace netdae::hydtest
