// components/signal/continuous.cc: continuous-time blocks after Modelica.Blocks.Continuous and
// Nonlinear (Integrator, LimIntegrator, Derivative, FirstOrder, SecondOrder, TransferFunction, PID as
// LimPID, SlewRateLimiter) and the ASV paper's state-feedback leg controller (eq 7).
#include <cmath>
#include <string>
#include <vector>

#include "components/signal/parts.h"
#include "components/signal/tables.h"

namespace netdae::components {

namespace {

using model::Component;
using model::ComponentContext;
using model::Domain;
using sym::Expr;

// Modelica.Blocks.Types.Init, read from the structural value initType.
enum class Init { kNoInit, kSteadyState, kInitialState, kInitialOutput };

constexpr std::string_view kInitDoc =
    "initialization: \"NoInit\", \"SteadyState\", \"InitialState\" or \"InitialOutput\" (Modelica.Blocks.Types.Init)";

class Block : public Component {
 protected:
  explicit Block(ComponentContext& ctx) : Component(ctx) {}
  Init ReadInit(const std::string& default_value) {
    const std::string s = GetString("initType", default_value, std::string(kInitDoc));
    if (s == "NoInit") return Init::kNoInit;
    if (s == "SteadyState") return Init::kSteadyState;
    if (s == "InitialState") return Init::kInitialState;
    if (s == "InitialOutput") return Init::kInitialOutput;
    signal::Fail(context(), "initType",
                 "must be \"NoInit\", \"SteadyState\", \"InitialState\" or \"InitialOutput\", got \"" + s + "\"");
  }
};

class Integrator final : public Block {
 public:
  static constexpr std::string_view kType = "signal.Integrator";
  static constexpr std::string_view kDoc = "Output the integral of the input signal (times k).";
  static constexpr std::string_view kEquations =
      "der(y) = k*u; initType InitialState/InitialOutput (default): y = y_start at start; SteadyState: der(y) = 0";
  static constexpr std::string_view kSource = "Modelica.Blocks.Continuous.Integrator (k, initType, y_start)";
  explicit Integrator(ComponentContext& ctx) : Block(ctx) {
    const Init init = ReadInit("InitialState");
    const Expr k = DeclareParameter("k", 1.0, "1", "integrator gain");
    const Expr y_start = DeclareParameter("y_start", 0.0, "1", "initial or guess value of output (= state)");
    const auto& u = DeclarePort("u", Domain::kRealInput);
    const auto& y = DeclarePort("y", Domain::kRealOutput);
    AddEquation(sym::der(y.across) == k * u.across);
    if (init == Init::kInitialState || init == Init::kInitialOutput) AddInitialEquation(y.across == y_start);
    if (init == Init::kSteadyState) AddInitialEquation(sym::der(y.across) == 0.0);
  }
};

class LimIntegrator final : public Block {
 public:
  static constexpr std::string_view kType = "signal.LimIntegrator";
  static constexpr std::string_view kDoc =
      "Integrator with limited output: it stops integrating at outMax or outMin (no wind-up).";
  static constexpr std::string_view kEquations =
      "der(y) = if y < outMin and k*u < 0 or y > outMax and k*u > 0 then 0 else k*u; y = y_start at start";
  static constexpr std::string_view kSource = "Modelica.Blocks.Continuous.LimIntegrator (k, outMax, outMin, y_start)";
  explicit LimIntegrator(ComponentContext& ctx) : Block(ctx) {
    const Init init = ReadInit("InitialState");
    const Expr k = DeclareParameter("k", 1.0, "1", "integrator gain");
    const Expr outMax = DeclareParameter("outMax", 1.0, "1", "upper limit of output");
    const Expr outMin = DeclareParameter("outMin", -1.0, "1", "lower limit of output");
    const Expr y_start = DeclareParameter("y_start", 0.0, "1", "initial or guess value of output (= state)");
    const auto& u = DeclarePort("u", Domain::kRealInput);
    const auto& y = DeclarePort("y", Domain::kRealOutput);
    const Expr ku = k * u.across;
    const Expr stop = sym::Or(sym::And(y.across < outMin, ku < 0.0), sym::And(y.across > outMax, ku > 0.0));
    AddEquation(sym::der(y.across) == sym::IfThenElse(stop, 0.0, ku));
    if (init == Init::kInitialState || init == Init::kInitialOutput) AddInitialEquation(y.across == y_start);
    if (init == Init::kSteadyState) AddInitialEquation(sym::der(y.across) == 0.0);
  }
};

class Derivative final : public Block {
 public:
  static constexpr std::string_view kType = "signal.Derivative";
  static constexpr std::string_view kDoc =
      "Approximated derivative: k*s/(T*s + 1), a derivative filtered with time constant T.";
  static constexpr std::string_view kEquations =
      "der(x) = (u - x)/T; y = (k/T)*(u - x); InitialState: x = x_start; InitialOutput: y = y_start; "
      "SteadyState: der(x) = 0";
  static constexpr std::string_view kSource = "Modelica.Blocks.Continuous.Derivative (k, T, initType, x_start, y_start)";
  explicit Derivative(ComponentContext& ctx) : Block(ctx) {
    const Init init = ReadInit("NoInit");
    const Expr k = DeclareParameter("k", 1.0, "1", "gain");
    const Expr T = DeclareParameter("T", 0.01, "s", "time constant of the filter", model::Positive());
    const Expr x_start = DeclareParameter("x_start", 0.0, "1", "start value of state");
    const Expr y_start = DeclareParameter("y_start", 0.0, "1", "start value of output");
    const auto& u = DeclarePort("u", Domain::kRealInput);
    const auto& y = DeclarePort("y", Domain::kRealOutput);
    const Expr x = DeclareVariable("x", "1", "state of block (filtered input)", {.start = 0.0});
    AddEquation(sym::der(x) == (u.across - x) / T);
    AddEquation(y.across == k / T * (u.across - x));
    if (init == Init::kInitialState) AddInitialEquation(x == x_start);
    if (init == Init::kInitialOutput) AddInitialEquation(y.across == y_start);
    if (init == Init::kSteadyState) AddInitialEquation(sym::der(x) == 0.0);
  }
};

class FirstOrder final : public Block {
 public:
  static constexpr std::string_view kType = "signal.FirstOrder";
  static constexpr std::string_view kDoc = "First order transfer function block k/(T*s + 1).";
  static constexpr std::string_view kEquations =
      "der(y) = (k*u - y)/T; InitialState/InitialOutput: y = y_start; SteadyState: der(y) = 0";
  static constexpr std::string_view kSource = "Modelica.Blocks.Continuous.FirstOrder (k, T, initType, y_start)";
  explicit FirstOrder(ComponentContext& ctx) : Block(ctx) {
    const Init init = ReadInit("NoInit");
    const Expr k = DeclareParameter("k", 1.0, "1", "gain");
    const Expr T = DeclareParameter("T", 1.0, "s", "time constant", model::Positive());
    const Expr y_start = DeclareParameter("y_start", 0.0, "1", "initial or guess value of output (= state)");
    const auto& u = DeclarePort("u", Domain::kRealInput);
    const auto& y = DeclarePort("y", Domain::kRealOutput);
    AddEquation(sym::der(y.across) == (k * u.across - y.across) / T);
    if (init == Init::kInitialState || init == Init::kInitialOutput) AddInitialEquation(y.across == y_start);
    if (init == Init::kSteadyState) AddInitialEquation(sym::der(y.across) == 0.0);
  }
};

class SecondOrder final : public Block {
 public:
  static constexpr std::string_view kType = "signal.SecondOrder";
  static constexpr std::string_view kDoc = "Second order transfer function block k*w^2/(s^2 + 2*D*w*s + w^2).";
  static constexpr std::string_view kEquations =
      "der(y) = yd; der(yd) = w*(w*(k*u - y) - 2*D*yd); InitialState: y = y_start, yd = yd_start; "
      "InitialOutput: y = y_start, der(y) = 0; SteadyState: der(y) = 0, der(yd) = 0";
  static constexpr std::string_view kSource =
      "Modelica.Blocks.Continuous.SecondOrder (k, w, D, initType, y_start, yd_start)";
  explicit SecondOrder(ComponentContext& ctx) : Block(ctx) {
    const Init init = ReadInit("NoInit");
    const Expr k = DeclareParameter("k", 1.0, "1", "gain");
    const Expr w = DeclareParameter("w", 1.0, "rad/s", "angular frequency", model::Positive());
    const Expr D = DeclareParameter("D", 1.0, "1", "damping", model::NonNegative());
    const Expr y_start = DeclareParameter("y_start", 0.0, "1", "initial or guess value of output (= state)");
    const Expr yd_start = DeclareParameter("yd_start", 0.0, "1/s", "initial or guess value of derivative of output");
    const auto& u = DeclarePort("u", Domain::kRealInput);
    const auto& y = DeclarePort("y", Domain::kRealOutput);
    const Expr yd = DeclareVariable("yd", "1/s", "derivative of y", {.start = 0.0});
    AddEquation(sym::der(y.across) == yd);
    AddEquation(sym::der(yd) == w * (w * (k * u.across - y.across) - 2.0 * D * yd));
    if (init == Init::kInitialState) {
      AddInitialEquation(y.across == y_start);
      AddInitialEquation(yd == yd_start);
    } else if (init == Init::kInitialOutput) {
      AddInitialEquation(y.across == y_start);
      AddInitialEquation(sym::der(y.across) == 0.0);
    } else if (init == Init::kSteadyState) {
      AddInitialEquation(sym::der(y.across) == 0.0);
      AddInitialEquation(sym::der(yd) == 0.0);
    }
  }
};

class TransferFunction final : public Block {
 public:
  static constexpr std::string_view kType = "signal.TransferFunction";
  static constexpr std::string_view kDoc =
      "Linear transfer function y/u = (b[1]*s^nb-1 + ... + b[nb])/(a[1]*s^na-1 + ... + a[na]); structural "
      "coefficient vectors b and a in descending powers of s (na >= nb, a[1] != 0).";
  static constexpr std::string_view kEquations =
      "controllable canonical form as MSL: d = bb[1]/a[1], bb = b padded with leading zeros to na; "
      "der(xs1) = (-a[2:na]*xs + a_end*u)/a[1]; der(xs_i) = xs_(i-1) (i = 2..na-1); "
      "y = ((bb[2:na] - d*a[2:na])*xs)/a_end + d*u; x = xs/a_end";
  static constexpr std::string_view kSource =
      "Modelica.Blocks.Continuous.TransferFunction (b, a, initType, x_start, y_start)";
  explicit TransferFunction(ComponentContext& ctx) : Block(ctx) {
    const std::vector<double> b = GetVector("b", {1.0}, "numerator coefficients, descending powers of s");
    const std::vector<double> a = GetVector("a", {1.0, 1.0}, "denominator coefficients, descending powers of s");
    const Init init = ReadInit("NoInit");
    const std::vector<double> x_start_v = GetVector("x_start", {}, "start values of the states x (na - 1 values)");
    if (a.empty() || a[0] == 0.0) signal::Fail(context(), "a", "needs a nonzero leading coefficient");
    if (b.empty()) signal::Fail(context(), "b", "needs at least one coefficient");
    if (b.size() > a.size()) signal::Fail(context(), "b", "must not have more coefficients than a (proper transfer function)");
    const int na = static_cast<int>(a.size());
    const int nx = na - 1;
    if (!x_start_v.empty() && static_cast<int>(x_start_v.size()) != nx)
      signal::Fail(context(), "x_start", "needs " + std::to_string(nx) + " values (one per state)");
    std::vector<double> bb(na - b.size(), 0.0);
    bb.insert(bb.end(), b.begin(), b.end());
    const double d = bb[0] / a[0];
    double norm = 0.0;
    for (double v : a) norm += v * v;
    const double a_end = std::fabs(a[na - 1]) > 100 * 2.2e-16 * std::sqrt(norm) ? a[na - 1] : 1.0;
    const Expr y_start = DeclareParameter("y_start", 0.0, "1", "initial value of output (InitialOutput)");
    const auto& u = DeclarePort("u", Domain::kRealInput);
    const auto& y = DeclarePort("y", Domain::kRealOutput);
    if (nx == 0) {
      AddEquation(y.across == d * u.across);
      return;
    }
    std::vector<Expr> xs(nx), x(nx);
    for (int i = 0; i < nx; ++i) {
      xs[i] = DeclareVariable("x_scaled" + std::to_string(i + 1), "1", "scaled state " + std::to_string(i + 1),
                              {.start = 0.0});
      x[i] = DeclareVariable("x" + std::to_string(i + 1), "1", "state " + std::to_string(i + 1) + " of the block");
    }
    Expr feedback(0.0), out(0.0);
    for (int i = 0; i < nx; ++i) {
      feedback = feedback + a[i + 1] * xs[i];
      out = out + (bb[i + 1] - d * a[i + 1]) * xs[i];
    }
    AddEquation(sym::der(xs[0]) == (-feedback + a_end * u.across) / a[0]);
    for (int i = 1; i < nx; ++i) AddEquation(sym::der(xs[i]) == xs[i - 1]);
    AddEquation(y.across == out / a_end + d * u.across);
    for (int i = 0; i < nx; ++i) AddEquation(x[i] == xs[i] / a_end);
    if (init == Init::kInitialState) {
      for (int i = 0; i < nx; ++i) AddInitialEquation(x[i] == (x_start_v.empty() ? 0.0 : x_start_v[i]));
    } else if (init == Init::kSteadyState) {
      for (int i = 0; i < nx; ++i) AddInitialEquation(sym::der(xs[i]) == 0.0);
    } else if (init == Init::kInitialOutput) {
      AddInitialEquation(y.across == y_start);
      for (int i = 1; i < nx; ++i) AddInitialEquation(sym::der(xs[i]) == 0.0);
    }
  }
};

class PID final : public Block {
 public:
  static constexpr std::string_view kType = "signal.PID";
  static constexpr std::string_view kDoc =
      "PID controller with limited output, anti-windup (back-calculation, gain 1/(k*Ni)), set-point weighting "
      "and a filtered derivative: MSL LimPID. Inputs u_s (set point) and u_m (measurement); structural "
      "controllerType \"P\", \"PI\", \"PD\" or \"PID\" (default). yMin defaults to -1 (MSL: -yMax).";
  static constexpr std::string_view kEquations =
      "controlError = u_s - u_m; P = wp*u_s - u_m; der(xi) = (u_s - u_m + (y - v)/(k*Ni))/Ti; "
      "der(xd) = (wd*u_s - u_m - xd)/(Td/Nd); D = Nd*(wd*u_s - u_m - xd); v = k*(P + xi + D); "
      "y = min(max(v, yMin), yMax)";
  static constexpr std::string_view kSource =
      "Modelica.Blocks.Continuous.LimPID (controllerType, k, Ti, Td, yMax, yMin, wp, wd, Ni, Nd, initType, "
      "xi_start, xd_start, y_start)";
  explicit PID(ComponentContext& ctx) : Block(ctx) {
    const std::string type = GetString("controllerType", "PID", "\"P\", \"PI\", \"PD\" or \"PID\"");
    if (type != "P" && type != "PI" && type != "PD" && type != "PID")
      signal::Fail(context(), "controllerType", "must be \"P\", \"PI\", \"PD\" or \"PID\", got \"" + type + "\"");
    const bool with_i = type == "PI" || type == "PID";
    const bool with_d = type == "PD" || type == "PID";
    const Init init = ReadInit("InitialState");
    const Expr k = DeclareParameter("k", 1.0, "1", "gain of controller", model::Positive());
    const Expr Ti = DeclareParameter("Ti", 0.5, "s", "time constant of integrator block", model::Positive());
    const Expr Td = DeclareParameter("Td", 0.1, "s", "time constant of derivative block", model::Positive());
    const Expr yMax = DeclareParameter("yMax", 1.0, "1", "upper limit of output");
    const Expr yMin = DeclareParameter("yMin", -1.0, "1", "lower limit of output");
    const Expr wp = DeclareParameter("wp", 1.0, "1", "set-point weight for proportional block", model::NonNegative());
    const Expr wd = DeclareParameter("wd", 0.0, "1", "set-point weight for derivative block", model::NonNegative());
    const Expr Ni = DeclareParameter("Ni", 0.9, "1", "Ni*Ti is time constant of anti-windup compensation",
                                     model::Positive());
    const Expr Nd = DeclareParameter("Nd", 10.0, "1", "the higher Nd, the more ideal the derivative block",
                                     model::Positive());
    const Expr xi_start = DeclareParameter("xi_start", 0.0, "1", "initial value of integrator state");
    const Expr xd_start = DeclareParameter("xd_start", 0.0, "1", "initial value of derivative state");
    const Expr y_start = DeclareParameter("y_start", 0.0, "1", "initial value of output (InitialOutput)");
    const auto& u_s = DeclarePort("u_s", Domain::kRealInput, "connector of setpoint input signal");
    const auto& u_m = DeclarePort("u_m", Domain::kRealInput, "connector of measurement input signal");
    const auto& y = DeclarePort("y", Domain::kRealOutput, "connector of actuator output signal");
    const Expr err = DeclareVariable("controlError", "1", "control error (set point - measurement)", {.output = true});
    const Expr v = DeclareVariable("v", "1", "output before the limiter");
    AddEquation(err == u_s.across - u_m.across);
    Expr sum = wp * u_s.across - u_m.across;
    Expr xi, xd;
    if (with_i) {
      xi = DeclareVariable("xi", "1", "integrator state (I part of the output before the gain k)", {.start = 0.0});
      AddEquation(sym::der(xi) == (err + (y.across - v) / (k * Ni)) / Ti);
      sum = sum + xi;
    }
    if (with_d) {
      xd = DeclareVariable("xd", "1", "derivative filter state", {.start = 0.0});
      const Expr ud = wd * u_s.across - u_m.across;
      AddEquation(sym::der(xd) == (ud - xd) * Nd / Td);
      sum = sum + Nd * (ud - xd);
    }
    AddEquation(v == k * sum);
    AddEquation(y.across == sym::min(sym::max(v, yMin), yMax));
    if (init == Init::kInitialState) {
      if (with_i) AddInitialEquation(xi == xi_start);
      if (with_d) AddInitialEquation(xd == xd_start);
    } else if (init == Init::kSteadyState) {
      if (with_i) AddInitialEquation(sym::der(xi) == 0.0);
      if (with_d) AddInitialEquation(sym::der(xd) == 0.0);
    } else if (init == Init::kInitialOutput) {
      AddInitialEquation(y.across == y_start);
      if (with_d) AddInitialEquation(sym::der(xd) == 0.0);
    }
  }
};

class SlewRateLimiterBase : public Block {
 protected:
  explicit SlewRateLimiterBase(ComponentContext& ctx) : Block(ctx) {
    const Init init = ReadInit("SteadyState");
    const Expr Rising = DeclareParameter("Rising", 1.0, "1/s", "maximum rising slew rate", model::Positive());
    const Expr Falling = DeclareParameter("Falling", -1.0, "1/s", "maximum falling slew rate (negative)");
    const Expr Td = DeclareParameter("Td", 0.001, "s", "derivative time constant", model::Positive());
    const Expr y_start = DeclareParameter("y_start", 0.0, "1", "initial or guess value of output (InitialOutput)");
    const auto& u = DeclarePort("u", Domain::kRealInput);
    const auto& y = DeclarePort("y", Domain::kRealOutput);
    AddEquation(sym::der(y.across) == sym::min(sym::max((u.across - y.across) / Td, Falling), Rising));
    if (init == Init::kSteadyState) AddInitialEquation(sym::der(y.across) == 0.0);
    if (init == Init::kInitialState || init == Init::kInitialOutput) AddInitialEquation(y.across == y_start);
  }
};

class SlewRateLimiter final : public SlewRateLimiterBase {
 public:
  static constexpr std::string_view kType = "signal.SlewRateLimiter";
  static constexpr std::string_view kDoc =
      "Limit the slew rate of a signal to [Falling, Rising]; follows u with time constant Td in between.";
  static constexpr std::string_view kEquations =
      "der(y) = min(max((u - y)/Td, Falling), Rising); SteadyState (default): der(y) = 0 at start";
  static constexpr std::string_view kSource = "Modelica.Blocks.Nonlinear.SlewRateLimiter (Rising, Falling, Td, initType)";
  explicit SlewRateLimiter(ComponentContext& ctx) : SlewRateLimiterBase(ctx) {}
};

class RateLimiter final : public SlewRateLimiterBase {
 public:
  static constexpr std::string_view kType = "signal.RateLimiter";
  static constexpr std::string_view kDoc = "The same block as signal.SlewRateLimiter (the issue's name for it).";
  static constexpr std::string_view kEquations =
      "der(y) = min(max((u - y)/Td, Falling), Rising); SteadyState (default): der(y) = 0 at start";
  static constexpr std::string_view kSource = "Modelica.Blocks.Nonlinear.SlewRateLimiter (Rising, Falling, Td, initType)";
  explicit RateLimiter(ComponentContext& ctx) : SlewRateLimiterBase(ctx) {}
};

// ASV eq 7 with the gain schedule of seed section 3.2 (MODELS.md A2): position and velocity control in
// transfer, pressure (force) control in support. The schedule input blends the two, so a 0/1 support
// flag switches them and a ramp fades between them.
class StateFeedback final : public Component {
 public:
  static constexpr std::string_view kType = "signal.StateFeedback";
  static constexpr std::string_view kDoc =
      "Leg state-feedback law of the ASV (eq 7): position, velocity and pressure errors times gains, plus the "
      "feedforward input phi_ff; the support input (0 transfer, 1 support) schedules the gains (K_p off in "
      "transfer, K_x and K_v off in support). Structural use_schedule = false keeps all gains on (no support "
      "input); use_feedforward = false drops phi_ff.";
  static constexpr std::string_view kEquations =
      "s = clamp(support, 0, 1); y = (1 - s)*(K_x*(x_ref - x) + K_v*(v_ref - v)) + s*K_p*(p_ref - p) + phi_ff";
  static constexpr std::string_view kSource =
      "ASV paper eq 7 (phi_d = K_x(x_d - x) + K_v(x'_d - x') + K_p(p_Ld - p_L) + phi_ff) and section 3.2; MODELS.md "
      "A2 (gain schedule) and A4 (gains)";
  explicit StateFeedback(ComponentContext& ctx) : Component(ctx) {
    const bool use_schedule = GetBool("use_schedule", true, "true: the support input schedules the gains");
    const bool use_ff = GetBool("use_feedforward", true, "true: add the feedforward input phi_ff");
    const Expr K_x = DeclareParameter("K_x", 7.1, "rad/m", "position gain");
    const Expr K_v = DeclareParameter("K_v", 0.3, "rad*s/m", "velocity gain");
    const Expr K_p = DeclareParameter("K_p", 5e-9, "rad/Pa", "pressure gain");
    const auto& x_ref = DeclarePort("x_ref", Domain::kRealInput, "desired position x_d [m]");
    const auto& v_ref = DeclarePort("v_ref", Domain::kRealInput, "desired velocity [m/s]");
    const auto& p_ref = DeclarePort("p_ref", Domain::kRealInput, "desired load pressure p_Ld [Pa]");
    const auto& x = DeclarePort("x", Domain::kRealInput, "measured position [m]");
    const auto& v = DeclarePort("v", Domain::kRealInput, "measured velocity [m/s]");
    const auto& p = DeclarePort("p", Domain::kRealInput, "measured load pressure p_L [Pa]");
    const auto& y = DeclarePort("y", Domain::kRealOutput, "control output phi_d [rad]");
    const Expr motion = K_x * (x_ref.across - x.across) + K_v * (v_ref.across - v.across);
    const Expr force = K_p * (p_ref.across - p.across);
    Expr law = motion + force;
    if (use_schedule) {
      const auto& support = DeclarePort("support", Domain::kRealInput, "gain schedule: 0 transfer, 1 support");
      const Expr s = sym::min(sym::max(support.across, 0.0), 1.0);
      law = (1.0 - s) * motion + s * force;
    }
    if (use_ff) law = law + DeclarePort("phi_ff", Domain::kRealInput, "feedforward phi_ff [rad]").across;
    AddEquation(y.across == law);
  }
};

}  // namespace

void RegisterSignalContinuous(model::Registry& r) {
  r.Add<Integrator>();
  r.Add<LimIntegrator>();
  r.Add<Derivative>();
  r.Add<FirstOrder>();
  r.Add<SecondOrder>();
  r.Add<TransferFunction>();
  r.Add<PID>();
  r.Add<SlewRateLimiter>();
  r.Add<RateLimiter>();
  r.Add<StateFeedback>();
}

}  // namespace netdae::components
