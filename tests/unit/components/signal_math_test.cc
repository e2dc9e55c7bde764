// tests/unit/components/signal_math_test.cc: algebraic signal blocks and sources (Add, Sum, Product,
// Division, Limiter, DeadZone, Switch, Table1D, Table2D, TimeTable, Pulse) simulated end to end.
#include <cmath>

#include "tests/unit/components/hydraulic_test_util.h"

namespace netdae::hydtest {
namespace {

// "clock.y" = time, as a signal: an integrator of a constant.
void AddClock(Pipeline& p) {
  p.Add("one", "signal.Constant");
  p.Add("clock", "signal.Integrator");
  p.Connect({"one.y", "clock.u"});
}

TEST(SignalMath, ArithmeticBlocks) {
  Pipeline p;
  AddClock(p);
  p.Add("a", "signal.Constant");
  p.Add("b", "signal.Constant");
  p.Add("add", "signal.Add");
  p.Add("sum", "signal.Sum", {{"nin", 3.0}});
  p.Add("prod", "signal.Product");
  p.Add("div", "signal.Division");
  p.Set("a.k", 3.0);
  p.Set("b.k", -4.0);
  p.Set("add.k1", 2.0);
  p.Set("add.k2", 0.5);
  p.Set("sum.k3", -1.0);
  p.Connect({"a.y", "add.u1", "sum.u1", "prod.u1", "div.u1"});
  p.Connect({"b.y", "add.u2", "sum.u2", "prod.u2", "div.u2"});
  p.Connect({"clock.y", "sum.u3"});
  const auto sink = RunModel(p, {"add.y", "sum.y", "prod.y", "div.y"}, Options(1.0, 0.5));
  ASSERT_FALSE(sink.times().empty());
  EXPECT_NEAR(At(sink, "add.y", 1.0), 2 * 3 + 0.5 * -4, 1e-12);
  EXPECT_NEAR(At(sink, "sum.y", 1.0), 3 - 4 - 1.0, 1e-9);
  EXPECT_NEAR(At(sink, "prod.y", 1.0), -12.0, 1e-12);
  EXPECT_NEAR(At(sink, "div.y", 1.0), -0.75, 1e-12);
}

TEST(SignalMath, LimiterDeadZoneAndSwitch) {
  Pipeline p;
  AddClock(p);
  p.Add("sine", "signal.Sine");
  p.Add("lim", "signal.Limiter");
  p.Add("dz", "signal.DeadZone");
  p.Add("cond", "signal.GreaterThreshold");
  p.Add("sw", "signal.Switch");
  p.Connect({"sine.y", "lim.u", "dz.u", "sw.u1"});
  p.Connect({"clock.y", "cond.u"});
  p.Connect({"cond.y", "sw.u2"});
  p.Connect({"lim.y", "sw.u3"});
  p.Set("sine.amplitude", 2.0);
  p.Set("lim.uMax", 1.5);
  p.Set("lim.uMin", -0.5);
  p.Set("dz.uMax", 1.0);
  p.Set("dz.uMin", -0.5);
  p.Set("cond.threshold", 0.5);
  const auto sink = RunModel(p, {"sine.y", "lim.y", "dz.y", "sw.y"}, Options(1.0, 0.01));
  ASSERT_FALSE(sink.times().empty());
  const auto t = sink.times();
  const auto u = sink.Column("sine.y"), lim = sink.Column("lim.y"), dz = sink.Column("dz.y"), sw = sink.Column("sw.y");
  for (size_t i = 0; i < t.size(); ++i) {
    EXPECT_NEAR(lim[i], std::clamp(u[i], -0.5, 1.5), 1e-12) << t[i];
    EXPECT_NEAR(dz[i], u[i] > 1.0 ? u[i] - 1.0 : (u[i] < -0.5 ? u[i] + 0.5 : 0.0), 1e-12) << t[i];
    if (std::fabs(t[i] - 0.5) > 1e-9) {
      EXPECT_NEAR(sw[i], t[i] > 0.5 ? u[i] : lim[i], 1e-12) << t[i];
    }
  }
}

TEST(SignalMath, Table1DInterpolatesAndExtrapolatesAsChosen) {
  Pipeline p;
  AddClock(p);
  const model::Table rows{{0.0, 1.0}, {1.0, 3.0}, {2.0, 2.0}};
  p.Add("hold", "signal.Table1D", {{"table", rows}});
  p.Add("lin", "signal.Table1D", {{"table", rows}, {"extrapolation", std::string("LastTwoPoints")}});
  p.Add("shift", "signal.Add");
  p.Add("minus", "signal.Constant");
  p.Connect({"clock.y", "shift.u1"});
  p.Connect({"minus.y", "shift.u2"});
  p.Connect({"shift.y", "hold.u", "lin.u"});
  p.Set("minus.k", -1.0);  // u = time - 1 sweeps -1 .. 3
  const auto sink = RunModel(p, {"hold.y", "lin.y"}, Options(4.0, 0.05));
  ASSERT_FALSE(sink.times().empty());
  auto expect = [](double u, bool linear) {
    if (u < 0) return linear ? 1.0 + 2.0 * u : 1.0;
    if (u < 1) return 1.0 + 2.0 * u;
    if (u < 2) return 3.0 - (u - 1.0);
    return linear ? 2.0 - (u - 2.0) : 2.0;
  };
  for (double t : {0.0, 0.5, 1.25, 2.0, 2.7, 3.5, 4.0}) {
    EXPECT_NEAR(At(sink, "hold.y", t), expect(t - 1, false), 1e-9) << t;
    EXPECT_NEAR(At(sink, "lin.y", t), expect(t - 1, true), 1e-9) << t;
  }
}

TEST(SignalMath, Table2DIsBilinear) {
  Pipeline p;
  AddClock(p);
  // z(u1, u2) = u1 + 10 u2 on the grid u1 in {0, 1, 2}, u2 in {0, 1}: bilinear reproduces it exactly.
  const model::Table table{{0.0, 0.0, 1.0}, {0.0, 0.0, 10.0}, {1.0, 1.0, 11.0}, {2.0, 2.0, 12.0}};
  p.Add("map", "signal.Table2D", {{"table", table}});
  p.Add("half", "signal.Gain");
  p.Connect({"clock.y", "map.u1", "half.u"});
  p.Connect({"half.y", "map.u2"});
  p.Set("half.k", 0.5);
  const auto sink = RunModel(p, {"map.y"}, Options(2.0, 0.1));
  ASSERT_FALSE(sink.times().empty());
  for (double t : {0.0, 0.3, 1.1, 2.0}) EXPECT_NEAR(At(sink, "map.y", t), t + 10 * 0.5 * t, 1e-9) << t;
}

TEST(SignalMath, TablesRejectBadData) {
  sym::Context ctx;
  auto make = [&](const std::string& type, std::map<std::string, model::StructuralValue> s) {
    model::ComponentContext cc(ctx, "t", type, std::move(s));
    return Library().Create(type, cc);
  };
  try {
    make("signal.Table1D", {{"table", model::Table{{0, 0}, {2, 1}, {1, 2}}}});
    ADD_FAILURE() << "decreasing x accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'table'"), std::string::npos) << e.what();
    EXPECT_NE(e.where().pointer.find("/params/table"), std::string::npos);
  }
  EXPECT_THROW(make("signal.Table1D", {{"extrapolation", std::string("Periodic")}}), Error);
  EXPECT_THROW(make("signal.Table1D", {{"table", model::Table{{0, 0, 1}}}}), Error);
  EXPECT_THROW(make("signal.Table2D", {{"table", model::Table{{0, 1, 0.5}, {0, 1, 2}}}}), Error);
  EXPECT_THROW(make("signal.Sum", {{"nin", 0.0}}), Error);
}

TEST(SignalMath, TimeTableInterpolatesAndJumpsAtARepeatedTime) {
  Pipeline p;
  AddClock(p);  // a state, so the run integrates and records its events
  p.Add("tt", "signal.TimeTable", {{"table", model::Table{{0, 0}, {1, 2}, {2, 2}, {2, 5}, {3, 4}}}});
  p.Set("tt.offset", 1.0);
  p.Set("tt.startTime", 0.5);
  run::RunResult r;
  const auto sink = RunModel(p, {"tt.y"}, Options(4.0, 0.05), &r);
  ASSERT_FALSE(sink.times().empty());
  EXPECT_NEAR(At(sink, "tt.y", 0.25), 1.0, 1e-12);        // before startTime: offset + table(0)
  EXPECT_NEAR(At(sink, "tt.y", 1.0), 1.0 + 1.0, 1e-12);   // table(0.5) = 1
  EXPECT_NEAR(At(sink, "tt.y", 2.45), 1.0 + 2.0, 1e-12);  // just before the jump at 2 (time 2.5)
  EXPECT_NEAR(At(sink, "tt.y", 2.55), 1.0 + 4.95, 1e-12);
  EXPECT_NEAR(At(sink, "tt.y", 4.0), 1.0 + 4.0, 1e-12);   // held after the end
  bool jump_event = false;
  for (double t : r.event_times) jump_event = jump_event || std::fabs(t - 2.5) < 1e-9;
  EXPECT_TRUE(jump_event);
}

TEST(SignalMath, PulseMatchesModelica) {
  Pipeline p;
  p.Add("pulse", "signal.Pulse");
  p.Set("pulse.amplitude", 3.0);
  p.Set("pulse.width", 25.0);
  p.Set("pulse.period", 0.4);
  p.Set("pulse.nperiod", 3.0);
  p.Set("pulse.offset", -1.0);
  p.Set("pulse.startTime", 0.2);
  const auto sink = RunModel(p, {"pulse.y"}, Options(2.0, 0.01));
  ASSERT_FALSE(sink.times().empty());
  const auto t = sink.times();
  const auto y = sink.Column("pulse.y");
  for (size_t i = 0; i < t.size(); ++i) {
    const double phase = std::fmod(t[i] - 0.2 + 1e-12, 0.4);
    if (std::fabs(phase) < 1e-6 || std::fabs(phase - 0.1) < 1e-6 || std::fabs(phase - 0.4) < 1e-6) continue;
    const bool on = t[i] >= 0.2 && t[i] < 0.2 + 3 * 0.4 && phase < 0.1;
    EXPECT_NEAR(y[i], on ? 2.0 : -1.0, 1e-12) << t[i];
  }
}

}  // namespace
}  // namespace netdae::hydtest
