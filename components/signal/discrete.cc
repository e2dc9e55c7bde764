// components/signal/discrete.cc: blocks sampled at a fixed interval after Modelica.Blocks.Discrete
// (Sampler, ZeroOrderHold, UnitDelay). Each holds a discrete variable assigned by a sampled clause at
// startTime + k*samplePeriod; the output port is an ordinary signal equal to it.
#include <string>

#include "components/signal/parts.h"

namespace netdae::components {

namespace {

using model::Component;
using model::ComponentContext;
using model::Domain;
using sym::Expr;

class SampledBlock : public Component {
 protected:
  explicit SampledBlock(ComponentContext& ctx) : Component(ctx) {
    period_ = DeclareParameter("samplePeriod", 0.1, "s", "sample period of component", model::Positive());
    start_ = DeclareParameter("startTime", 0.0, "s", "first sample time instant");
    u_ = &DeclarePort("u", Domain::kRealInput, "continuous input signal");
    y_ = &DeclarePort("y", Domain::kRealOutput, "held output signal");
  }
  Expr period_, start_;
  const model::Port* u_;
  const model::Port* y_;
};

class Sampler final : public SampledBlock {
 public:
  static constexpr std::string_view kType = "signal.Sampler";
  static constexpr std::string_view kDoc =
      "Ideal sampler of a continuous signal: the output holds the input's value at the last sample instant.";
  static constexpr std::string_view kEquations = "when sample(startTime, samplePeriod) then ySample := u; y = ySample";
  static constexpr std::string_view kSource = "Modelica.Blocks.Discrete.Sampler (samplePeriod, startTime)";
  explicit Sampler(ComponentContext& ctx) : SampledBlock(ctx) {
    const Expr ys = DeclareVariable("ySample", "1", "value of the last sample (before the first: its start value)",
                                    {.start = 0.0, .discrete = true});
    AddSampled(start_, period_, {{ys, u_->across}}, "when sample(startTime, samplePeriod) then ySample := u");
    AddEquation(y_->across == ys);
  }
};

class ZeroOrderHold final : public SampledBlock {
 public:
  static constexpr std::string_view kType = "signal.ZeroOrderHold";
  static constexpr std::string_view kDoc =
      "Zero-order hold of a sampled signal: the output holds the input's value from one sample instant to the "
      "next (before the first sample: the start value of ySample, 0 unless the netlist sets it).";
  static constexpr std::string_view kEquations = "when sample(startTime, samplePeriod) then ySample := u; y = ySample";
  static constexpr std::string_view kSource = "Modelica.Blocks.Discrete.ZeroOrderHold (samplePeriod, startTime)";
  explicit ZeroOrderHold(ComponentContext& ctx) : SampledBlock(ctx) {
    const Expr ys = DeclareVariable("ySample", "1", "held sample", {.start = 0.0, .discrete = true});
    AddSampled(start_, period_, {{ys, u_->across}}, "when sample(startTime, samplePeriod) then ySample := u");
    AddEquation(y_->across == ys);
  }
};

// y(k) = u(k-1): the clause reads the values from before the tick, so assigning y from the stored
// sample and the store from u in one clause delays by exactly one period.
class UnitDelay final : public SampledBlock {
 public:
  static constexpr std::string_view kType = "signal.UnitDelay";
  static constexpr std::string_view kDoc =
      "Unit delay: at each sample instant the output takes the input sampled one period earlier (y_start, "
      "structural, at the first instant and before).";
  static constexpr std::string_view kEquations =
      "when sample(startTime, samplePeriod) then ySample := uPrevious; uPrevious := u; y = ySample";
  static constexpr std::string_view kSource = "Modelica.Blocks.Discrete.UnitDelay (samplePeriod, startTime, y_start)";
  explicit UnitDelay(ComponentContext& ctx) : SampledBlock(ctx) {
    const double y_start = GetNumber("y_start", 0.0, "initial value of output signal");
    const Expr ys = DeclareVariable("ySample", "1", "delayed sample", {.start = y_start, .discrete = true});
    const Expr prev = DeclareVariable("uPrevious", "1", "input at the previous sample instant",
                                      {.start = y_start, .discrete = true});
    AddSampled(start_, period_, {{ys, prev}, {prev, u_->across}},
               "when sample(startTime, samplePeriod) then ySample := uPrevious; uPrevious := u");
    AddEquation(y_->across == ys);
  }
};

}  // namespace

void RegisterSignalDiscrete(model::Registry& r) {
  r.Add<Sampler>();
  r.Add<ZeroOrderHold>();
  r.Add<UnitDelay>();
}

}  // namespace netdae::components
