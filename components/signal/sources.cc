// components/signal/sources.cc: signal sources and simple blocks after Modelica.Blocks.Sources and
// Modelica.Blocks.Math (Constant, Step, Ramp, Sine, Pulse, Gain); RegisterSignal, which also
// registers the family's other files.
#include <cmath>

#include "components/families.h"
#include "components/signal/parts.h"

namespace netdae::components {

namespace {

using model::Component;
using model::ComponentContext;
using model::Domain;
using sym::Expr;

class Constant final : public Component {
 public:
  static constexpr std::string_view kType = "signal.Constant";
  static constexpr std::string_view kDoc = "Generate a constant signal.";
  static constexpr std::string_view kEquations = "y = k";
  static constexpr std::string_view kSource = "Modelica.Blocks.Sources.Constant";
  explicit Constant(ComponentContext& ctx) : Component(ctx) {
    const Expr k = DeclareParameter("k", 1.0, "1", "constant output value");
    const auto& y = DeclarePort("y", Domain::kRealOutput);
    AddEquation(y.across == k);
  }
};

class Step final : public Component {
 public:
  static constexpr std::string_view kType = "signal.Step";
  static constexpr std::string_view kDoc = "Generate a step signal.";
  static constexpr std::string_view kEquations = "y = offset + (if time < startTime then 0 else height)";
  static constexpr std::string_view kSource = "Modelica.Blocks.Sources.Step";
  explicit Step(ComponentContext& ctx) : Component(ctx) {
    const Expr height = DeclareParameter("height", 1.0, "1", "height of step");
    const Expr offset = DeclareParameter("offset", 0.0, "1", "offset of output signal");
    const Expr start = DeclareParameter("startTime", 0.0, "s", "output = offset for time < startTime");
    const auto& y = DeclarePort("y", Domain::kRealOutput);
    AddEquation(y.across == offset + sym::IfThenElse(time() < start, 0.0, height));
  }
};

class Ramp final : public Component {
 public:
  static constexpr std::string_view kType = "signal.Ramp";
  static constexpr std::string_view kDoc = "Generate a ramp signal.";
  static constexpr std::string_view kEquations =
      "y = offset + (if time < startTime then 0 else if time < startTime + duration then "
      "(time - startTime)*height/duration else height)";
  static constexpr std::string_view kSource = "Modelica.Blocks.Sources.Ramp";
  explicit Ramp(ComponentContext& ctx) : Component(ctx) {
    const Expr height = DeclareParameter("height", 1.0, "1", "height of ramps");
    const Expr duration = DeclareParameter("duration", 1.0, "s", "duration of ramp", model::Positive());
    const Expr offset = DeclareParameter("offset", 0.0, "1", "offset of output signal");
    const Expr start = DeclareParameter("startTime", 0.0, "s", "output = offset for time < startTime");
    const auto& y = DeclarePort("y", Domain::kRealOutput);
    const Expr t = time();
    AddEquation(y.across == offset + sym::IfThenElse(t < start, 0.0,
                                                     sym::IfThenElse(t < start + duration,
                                                                     (t - start) * height / duration, height)));
  }
};

class Sine final : public Component {
 public:
  static constexpr std::string_view kType = "signal.Sine";
  static constexpr std::string_view kDoc = "Generate a sine signal.";
  static constexpr std::string_view kEquations =
      "y = offset + (if time < startTime then 0 else amplitude*sin(2*pi*f*(time - startTime) + phase))";
  static constexpr std::string_view kSource = "Modelica.Blocks.Sources.Sine";
  explicit Sine(ComponentContext& ctx) : Component(ctx) {
    const Expr amplitude = DeclareParameter("amplitude", 1.0, "1", "amplitude of sine wave");
    const Expr f = DeclareParameter("f", 1.0, "Hz", "frequency of sine wave", model::NonNegative());
    const Expr phase = DeclareParameter("phase", 0.0, "rad", "phase of sine wave");
    const Expr offset = DeclareParameter("offset", 0.0, "1", "offset of output signal");
    const Expr start = DeclareParameter("startTime", 0.0, "s", "output = offset for time < startTime");
    const auto& y = DeclarePort("y", Domain::kRealOutput);
    const Expr t = time();
    AddEquation(y.across ==
                offset + sym::IfThenElse(t < start, 0.0, amplitude * sym::sin(2 * M_PI * f * (t - start) + phase)));
  }
};

// MSL keeps the start of the current period in a variable set by a sampled clause; floor() gives
// the same instant directly, and the relations on it still put an event at every edge.
class Pulse final : public Component {
 public:
  static constexpr std::string_view kType = "signal.Pulse";
  static constexpr std::string_view kDoc = "Generate a pulse signal of type Real.";
  static constexpr std::string_view kEquations =
      "count = floor((time - startTime)/period); T_start = startTime + count*period; y = offset + (if time < "
      "startTime or (nperiod >= 0 and count >= nperiod) then 0 else if time < T_start + width/100*period then "
      "amplitude else 0)";
  static constexpr std::string_view kSource = "Modelica.Blocks.Sources.Pulse";
  explicit Pulse(ComponentContext& ctx) : Component(ctx) {
    const Expr amplitude = DeclareParameter("amplitude", 1.0, "1", "amplitude of pulse");
    const Expr width = DeclareParameter("width", 50.0, "1", "width of pulse in % of period", model::Between(0.0, 100.0));
    const Expr period = DeclareParameter("period", 1.0, "s", "time for one period", model::Positive());
    const Expr nperiod = DeclareParameter("nperiod", -1.0, "1", "number of periods (< 0 means infinite number of periods)");
    const Expr offset = DeclareParameter("offset", 0.0, "1", "offset of output signals");
    const Expr start = DeclareParameter("startTime", 0.0, "s", "output = offset for time < startTime");
    const auto& y = DeclarePort("y", Domain::kRealOutput);
    const Expr t = time();
    const Expr count = sym::floor((t - start) / period);
    const Expr t_start = start + count * period;
    const Expr off = sym::Or(t < start, sym::And(nperiod >= 0.0, count >= nperiod));
    AddEquation(y.across ==
                offset + sym::IfThenElse(off, 0.0, sym::IfThenElse(t < t_start + width / 100.0 * period, amplitude, 0.0)));
  }
};

class Gain final : public Component {
 public:
  static constexpr std::string_view kType = "signal.Gain";
  static constexpr std::string_view kDoc = "Output the product of a gain value with the input signal.";
  static constexpr std::string_view kEquations = "y = k*u";
  static constexpr std::string_view kSource = "Modelica.Blocks.Math.Gain";
  explicit Gain(ComponentContext& ctx) : Component(ctx) {
    const Expr k = DeclareParameter("k", 1.0, "1", "gain value multiplied with input signal");
    const auto& u = DeclarePort("u", Domain::kRealInput);
    const auto& y = DeclarePort("y", Domain::kRealOutput);
    AddEquation(y.across == k * u.across);
  }
};

}  // namespace

void RegisterSignal(model::Registry& r) {
  r.Add<Constant>();
  r.Add<Step>();
  r.Add<Ramp>();
  r.Add<Sine>();
  r.Add<Pulse>();
  r.Add<Gain>();
  RegisterSignalTables(r);
  RegisterSignalMath(r);
  RegisterSignalContinuous(r);
  RegisterSignalLogic(r);
  RegisterSignalDiscrete(r);
  RegisterSignalSequencer(r);
  RegisterSignalGait(r);
}

}  // namespace netdae::components
