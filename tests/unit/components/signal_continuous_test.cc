// tests/unit/components/signal_continuous_test.cc: continuous signal blocks (FirstOrder, Integrator,
// LimIntegrator, Derivative, SecondOrder, TransferFunction, PID, SlewRateLimiter, StateFeedback)
// simulated end to end against their analytic responses.
#include <cmath>

#include "tests/unit/components/hydraulic_test_util.h"

namespace netdae::hydtest {
namespace {

TEST(SignalContinuous, FirstOrderStepResponse) {
  Pipeline p;
  p.Add("step", "signal.Step");
  p.Add("f", "signal.FirstOrder", {{"initType", std::string("InitialOutput")}});
  p.Connect({"step.y", "f.u"});
  const double k = 2.5, T = 0.4, y0 = 0.3;
  p.Set("f.k", k);
  p.Set("f.T", T);
  p.Set("f.y_start", y0);
  const auto sink = RunModel(p, {"f.y"}, Options(2.0, 0.01));
  ASSERT_FALSE(sink.times().empty());
  for (double t : {0.0, 0.1, 0.4, 1.0, 2.0})
    EXPECT_NEAR(At(sink, "f.y", t), k + (y0 - k) * std::exp(-t / T), 1e-7) << t;
}

TEST(SignalContinuous, IntegratorOfAConstantIsARamp) {
  Pipeline p;
  p.Add("c", "signal.Constant");
  p.Add("i", "signal.Integrator");
  p.Connect({"c.y", "i.u"});
  p.Set("c.k", 3.0);
  p.Set("i.k", 0.5);
  p.Set("i.y_start", -1.0);
  const auto sink = RunModel(p, {"i.y"}, Options(4.0, 0.1));
  ASSERT_FALSE(sink.times().empty());
  for (double t : {0.0, 1.0, 2.5, 4.0}) EXPECT_NEAR(At(sink, "i.y", t), -1.0 + 1.5 * t, 1e-9) << t;
}

// The limit is met exactly (IDA's root lands on y == outMax), so the relation y > outMax must keep
// the value its crossing direction gave it through the whole event iteration.
TEST(SignalContinuous, LimIntegratorStopsAtItsLimits) {
  Pipeline p;
  p.Add("s", "signal.Sine");
  p.Add("i", "signal.LimIntegrator");
  p.Connect({"s.y", "i.u"});
  p.Set("s.f", 0.25);
  p.Set("s.amplitude", 1.0);
  p.Set("i.outMax", 0.5);
  p.Set("i.outMin", -0.2);
  const auto sink = RunModel(p, {"i.y"}, Options(8.0, 0.01));
  ASSERT_FALSE(sink.times().empty());
  const auto y = sink.Column("i.y");
  EXPECT_NEAR(*std::max_element(y.begin(), y.end()), 0.5, 1e-6);
  // int_0^t sin(pi/2 s) ds = (2/pi)(1 - cos(pi t / 2)) reaches 0.5 at t = 2/pi*acos(1 - pi/4).
  const double t_hit = 2 / M_PI * std::acos(1 - M_PI / 4);
  ASSERT_LT(0.43, t_hit);
  EXPECT_NEAR(At(sink, "i.y", 0.43), 2 / M_PI * (1 - std::cos(M_PI * 0.43 / 2)), 1e-6);
  EXPECT_NEAR(At(sink, "i.y", 1.9), 0.5, 1e-6);  // held while the input stays positive
  // From t = 2 the input is negative: it winds down at once (no wind-up), from 0.5 ...
  EXPECT_NEAR(At(sink, "i.y", 3.0), 0.5 - 2 / M_PI * (std::cos(M_PI * 3.0 / 2) - std::cos(M_PI)), 1e-5);
  // ... until it stops at outMin, where it stays while the input is negative (to t = 4).
  EXPECT_NEAR(At(sink, "i.y", 3.9), -0.2, 1e-6);
  EXPECT_NEAR(*std::min_element(y.begin(), y.end()), -0.2, 1e-6);
}

TEST(SignalContinuous, DerivativeOfARampApproachesItsSlope) {
  Pipeline p;
  p.Add("r", "signal.Ramp");
  p.Add("d", "signal.Derivative", {{"initType", std::string("InitialState")}});
  p.Connect({"r.y", "d.u"});
  const double k = 2.0, T = 0.05, slope = 3.0;
  p.Set("r.height", slope * 10);
  p.Set("r.duration", 10.0);
  p.Set("d.k", k);
  p.Set("d.T", T);
  const auto sink = RunModel(p, {"d.y"}, Options(1.0, 0.01));
  ASSERT_FALSE(sink.times().empty());
  for (double t : {0.05, 0.2, 1.0}) EXPECT_NEAR(At(sink, "d.y", t), k * slope * (1 - std::exp(-t / T)), 1e-6) << t;
}

TEST(SignalContinuous, SecondOrderAndTransferFunctionAgreeWithTheAnalyticStepResponse) {
  // k w^2/(s^2 + 2 D w s + w^2) as SecondOrder and as TransferFunction b = {k w^2}, a = {1, 2 D w, w^2}.
  const double k = 1.5, w = 4.0, D = 0.3;
  Pipeline p;
  p.Add("step", "signal.Step");
  p.Add("so", "signal.SecondOrder", {{"initType", std::string("InitialState")}});
  p.Add("tf", "signal.TransferFunction",
        {{"b", std::vector<double>{k * w * w}},
         {"a", std::vector<double>{1.0, 2 * D * w, w * w}},
         {"initType", std::string("InitialState")}});
  p.Connect({"step.y", "so.u", "tf.u"});
  p.Set("so.k", k);
  p.Set("so.w", w);
  p.Set("so.D", D);
  const auto sink = RunModel(p, {"so.y", "tf.y"}, Options(5.0, 0.01));
  ASSERT_FALSE(sink.times().empty());
  const double wd = w * std::sqrt(1 - D * D);
  for (double t : {0.2, 0.8, 2.0, 5.0}) {
    const double y = k * (1 - std::exp(-D * w * t) * (std::cos(wd * t) + D * w / wd * std::sin(wd * t)));
    EXPECT_NEAR(At(sink, "so.y", t), y, 1e-7) << t;
    EXPECT_NEAR(At(sink, "tf.y", t), y, 1e-7) << t;
  }
}

TEST(SignalContinuous, TransferFunctionWithDirectFeedthrough) {
  // (2 s + 3)/(s + 1) = 2 + 1/(s + 1): a unit step gives 2 + (1 - exp(-t)).
  Pipeline p;
  p.Add("step", "signal.Step");
  p.Add("tf", "signal.TransferFunction",
        {{"b", std::vector<double>{2.0, 3.0}}, {"a", std::vector<double>{1.0, 1.0}},
         {"initType", std::string("InitialState")}});
  p.Connect({"step.y", "tf.u"});
  const auto sink = RunModel(p, {"tf.y", "tf.x1"}, Options(3.0, 0.01));
  ASSERT_FALSE(sink.times().empty());
  for (double t : {0.0, 0.5, 3.0}) EXPECT_NEAR(At(sink, "tf.y", t), 2 + 1 * (1 - std::exp(-t)), 1e-7) << t;
}

TEST(SignalContinuous, PidWithAFirstOrderPlantSettlesOnItsSetPoint) {
  // PI on k_p/(T_p s + 1); the closed loop has no steady-state error.
  Pipeline p;
  p.Add("sp", "signal.Step");
  p.Add("pid", "signal.PID", {{"controllerType", std::string("PI")}});
  p.Add("plant", "signal.FirstOrder", {{"initType", std::string("InitialOutput")}});
  p.Connect({"sp.y", "pid.u_s"});
  p.Connect({"pid.y", "plant.u"});
  p.Connect({"plant.y", "pid.u_m"});
  p.Set("sp.height", 0.8);
  p.Set("pid.k", 2.0);
  p.Set("pid.Ti", 0.5);
  p.Set("pid.yMax", 10.0);
  p.Set("pid.yMin", -10.0);
  p.Set("plant.T", 1.0);
  const auto sink = RunModel(p, {"plant.y", "pid.y", "pid.controlError"}, Options(10.0, 0.01));
  ASSERT_FALSE(sink.times().empty());
  EXPECT_NEAR(At(sink, "plant.y", 10.0), 0.8, 1e-4);
  // At t = 0 the plant is at 0: the output is k*(e + xi) = 2*0.8.
  EXPECT_NEAR(At(sink, "pid.y", 0.0), 1.6, 1e-9);
}

TEST(SignalContinuous, PidProportionalPartAndLimits) {
  Pipeline p;
  p.Add("sp", "signal.Ramp");
  p.Add("m", "signal.Constant");
  p.Add("pid", "signal.PID", {{"controllerType", std::string("P")}});
  p.Connect({"sp.y", "pid.u_s"});
  p.Connect({"m.y", "pid.u_m"});
  p.Set("sp.height", 4.0);
  p.Set("sp.duration", 4.0);
  p.Set("m.k", 1.0);
  p.Set("pid.k", 0.5);
  p.Set("pid.yMax", 1.0);
  p.Set("pid.yMin", -0.25);
  const auto sink = RunModel(p, {"pid.y"}, Options(4.0, 0.01));
  ASSERT_FALSE(sink.times().empty());
  for (double t : {0.0, 0.6, 1.5, 2.5, 3.5}) EXPECT_NEAR(At(sink, "pid.y", t), std::clamp(0.5 * (t - 1), -0.25, 1.0), 1e-9) << t;
}

TEST(SignalContinuous, PidAntiWindupRecoversFasterThanAFreeIntegrator) {
  // A saturated PI: while the output sits at yMax the back-calculation keeps xi near the limit, so
  // when the error changes sign the output leaves the limit almost at once.
  Pipeline p;
  p.Add("sp", "signal.Pulse");
  p.Add("m", "signal.Constant");
  p.Add("pid", "signal.PID", {{"controllerType", std::string("PI")}});
  p.Connect({"sp.y", "pid.u_s"});
  p.Connect({"m.y", "pid.u_m"});
  p.Set("sp.amplitude", 2.0);
  p.Set("sp.offset", -1.0);
  p.Set("sp.period", 10.0);  // +1 for 5 s, then -1
  p.Set("m.k", 0.0);
  p.Set("pid.k", 1.0);
  p.Set("pid.Ti", 0.1);
  p.Set("pid.yMax", 2.0);
  p.Set("pid.yMin", -2.0);
  const auto sink = RunModel(p, {"pid.y", "pid.xi"}, Options(6.0, 0.01));
  ASSERT_FALSE(sink.times().empty());
  EXPECT_NEAR(At(sink, "pid.y", 4.9), 2.0, 1e-9);
  // Without anti-windup xi would be e*t/Ti = 49 at t = 4.9; with it, der(xi) = 0 where
  // e + (yMax - k*(e + xi))/(k*Ni) = 0, i.e. xi = yMax/k - e + Ni*e = 1.9.
  EXPECT_NEAR(At(sink, "pid.xi", 4.9), 1.9, 1e-6);
  EXPECT_NEAR(At(sink, "pid.y", 6.0), -2.0, 1e-6);  // and it reaches the other limit within 1 s
}

TEST(SignalContinuous, SlewRateLimiterRampsAtItsRisingRate) {
  Pipeline p;
  p.Add("step", "signal.Step");
  p.Add("rl", "signal.SlewRateLimiter");
  p.Add("alias", "signal.RateLimiter");
  p.Connect({"step.y", "rl.u", "alias.u"});
  p.Set("step.height", 2.0);
  p.Set("step.startTime", 0.5);
  p.Set("rl.Rising", 1.0);
  p.Set("rl.Falling", -1.0);
  p.Set("alias.Rising", 4.0);
  const auto sink = RunModel(p, {"rl.y", "alias.y"}, Options(3.0, 0.01));
  ASSERT_FALSE(sink.times().empty());
  EXPECT_NEAR(At(sink, "rl.y", 0.4), 0.0, 1e-9);
  EXPECT_NEAR(At(sink, "rl.y", 1.5), 1.0, 1e-3);  // 1/s for 1 s
  EXPECT_NEAR(At(sink, "rl.y", 3.0), 2.0, 1e-3);
  EXPECT_NEAR(At(sink, "alias.y", 0.75), 1.0, 1e-3);  // 4/s for 0.25 s
}

TEST(SignalContinuous, StateFeedbackFollowsAsvEquationSevenWithItsSchedule) {
  for (const double support : {0.0, 1.0}) {
    Pipeline p;
    p.Add("sf", "signal.StateFeedback");
    const std::map<std::string, double> in{{"x_ref", 0.2}, {"v_ref", 0.4}, {"p_ref", 8e6}, {"x", 0.15},
                                           {"v", 0.1},     {"p", 6e6},     {"phi_ff", 0.02}, {"support", support}};
    for (const auto& [name, value] : in) {
      p.Add("c_" + name, "signal.Constant");
      p.Connect({"c_" + name + ".y", "sf." + name});
      p.Set("c_" + name + ".k", value);
    }
    const double K_x = 7.1, K_v = 0.3, K_p = 5e-9;
    const auto sink = RunModel(p, {"sf.y"}, Options(0.1, 0.1));
    ASSERT_FALSE(sink.times().empty());
    const double motion = K_x * (0.2 - 0.15) + K_v * (0.4 - 0.1), force = K_p * (8e6 - 6e6);
    EXPECT_NEAR(At(sink, "sf.y", 0.1), (support > 0.5 ? force : motion) + 0.02, 1e-12) << support;
  }
}

}  // namespace
}  // namespace netdae::hydtest
