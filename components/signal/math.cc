// components/signal/math.cc: algebraic signal blocks after Modelica.Blocks.Math, Nonlinear and
// Logical (Add, Sum, Product, Division, Limiter, DeadZone, Switch). Limiter and DeadZone use min/max,
// which the solver treats as plain functions, so they cause no events (MSL uses noEvent there too).
#include <cmath>
#include <string>

#include "components/families.h"
#include "components/signal/parts.h"
#include "components/signal/tables.h"

namespace netdae::components {

namespace {

using model::Component;
using model::ComponentContext;
using model::Domain;
using sym::Expr;

class Add final : public Component {
 public:
  static constexpr std::string_view kType = "signal.Add";
  static constexpr std::string_view kDoc = "Output the sum of the two inputs, each with its gain.";
  static constexpr std::string_view kEquations = "y = k1*u1 + k2*u2";
  static constexpr std::string_view kSource = "Modelica.Blocks.Math.Add";
  explicit Add(ComponentContext& ctx) : Component(ctx) {
    const Expr k1 = DeclareParameter("k1", 1.0, "1", "gain of input signal 1");
    const Expr k2 = DeclareParameter("k2", 1.0, "1", "gain of input signal 2");
    const auto& u1 = DeclarePort("u1", Domain::kRealInput);
    const auto& u2 = DeclarePort("u2", Domain::kRealInput);
    const auto& y = DeclarePort("y", Domain::kRealOutput);
    AddEquation(y.across == k1 * u1.across + k2 * u2.across);
  }
};

class Sum final : public Component {
 public:
  static constexpr std::string_view kType = "signal.Sum";
  static constexpr std::string_view kDoc =
      "Output the weighted sum of nin inputs u1..u<nin> (structural nin; MSL's vector u[nin], k[nin] as u1.., k1..).";
  static constexpr std::string_view kEquations = "y = k1*u1 + k2*u2 + ... + k<nin>*u<nin>";
  static constexpr std::string_view kSource = "Modelica.Blocks.Math.Sum";
  explicit Sum(ComponentContext& ctx) : Component(ctx) {
    const double nin = GetNumber("nin", 2, "number of inputs (>= 1)");
    if (!(nin >= 1) || nin != std::floor(nin) || nin > 10000) signal::Fail(context(), "nin", "must be a whole number >= 1");
    Expr sum(0.0);
    std::vector<Expr> ks;
    for (int i = 1; i <= static_cast<int>(nin); ++i)
      ks.push_back(DeclareParameter("k" + std::to_string(i), 1.0, "1", "gain of input " + std::to_string(i)));
    for (int i = 1; i <= static_cast<int>(nin); ++i) {
      const auto& u = DeclarePort("u" + std::to_string(i), Domain::kRealInput);
      sum = sum + ks[i - 1] * u.across;
    }
    const auto& y = DeclarePort("y", Domain::kRealOutput);
    AddEquation(y.across == sum);
  }
};

class Product final : public Component {
 public:
  static constexpr std::string_view kType = "signal.Product";
  static constexpr std::string_view kDoc = "Output the product of the two inputs.";
  static constexpr std::string_view kEquations = "y = u1*u2";
  static constexpr std::string_view kSource = "Modelica.Blocks.Math.Product";
  explicit Product(ComponentContext& ctx) : Component(ctx) {
    const auto& u1 = DeclarePort("u1", Domain::kRealInput);
    const auto& u2 = DeclarePort("u2", Domain::kRealInput);
    const auto& y = DeclarePort("y", Domain::kRealOutput);
    AddEquation(y.across == u1.across * u2.across);
  }
};

class Division final : public Component {
 public:
  static constexpr std::string_view kType = "signal.Division";
  static constexpr std::string_view kDoc = "Output the first input divided by the second.";
  static constexpr std::string_view kEquations = "y = u1/u2";
  static constexpr std::string_view kSource = "Modelica.Blocks.Math.Division";
  explicit Division(ComponentContext& ctx) : Component(ctx) {
    const auto& u1 = DeclarePort("u1", Domain::kRealInput);
    const auto& u2 = DeclarePort("u2", Domain::kRealInput);
    const auto& y = DeclarePort("y", Domain::kRealOutput);
    AddEquation(y.across == u1.across / u2.across);
  }
};

class Limiter final : public Component {
 public:
  static constexpr std::string_view kType = "signal.Limiter";
  static constexpr std::string_view kDoc =
      "Limit the range of a signal to [uMin, uMax] (uMin defaults to -1, MSL's -uMax at the default uMax).";
  static constexpr std::string_view kEquations = "y = min(max(u, uMin), uMax)";
  static constexpr std::string_view kSource = "Modelica.Blocks.Nonlinear.Limiter (uMax, uMin)";
  explicit Limiter(ComponentContext& ctx) : Component(ctx) {
    const Expr uMax = DeclareParameter("uMax", 1.0, "1", "upper limit of input signal");
    const Expr uMin = DeclareParameter("uMin", -1.0, "1", "lower limit of input signal");
    const auto& u = DeclarePort("u", Domain::kRealInput);
    const auto& y = DeclarePort("y", Domain::kRealOutput);
    AddEquation(y.across == sym::min(sym::max(u.across, uMin), uMax));
  }
};

class DeadZone final : public Component {
 public:
  static constexpr std::string_view kType = "signal.DeadZone";
  static constexpr std::string_view kDoc = "Provide a region of zero output between uMin and uMax.";
  static constexpr std::string_view kEquations =
      "y = max(u - uMax, 0) + min(u - uMin, 0)  (= u - uMax above, u - uMin below, 0 between)";
  static constexpr std::string_view kSource = "Modelica.Blocks.Nonlinear.DeadZone (uMax, uMin)";
  explicit DeadZone(ComponentContext& ctx) : Component(ctx) {
    const Expr uMax = DeclareParameter("uMax", 1.0, "1", "upper limit of dead zone");
    const Expr uMin = DeclareParameter("uMin", -1.0, "1", "lower limit of dead zone");
    const auto& u = DeclarePort("u", Domain::kRealInput);
    const auto& y = DeclarePort("y", Domain::kRealOutput);
    AddEquation(y.across == sym::max(u.across - uMax, 0.0) + sym::min(u.across - uMin, 0.0));
  }
};

class Switch final : public Component {
 public:
  static constexpr std::string_view kType = "signal.Switch";
  static constexpr std::string_view kDoc =
      "Switch between two signals: u1 while the condition u2 is true (> 0.5), else u3. Booleans are 0/1 signals.";
  static constexpr std::string_view kEquations = "y = if u2 > 0.5 then u1 else u3";
  static constexpr std::string_view kSource = "Modelica.Blocks.Logical.Switch";
  explicit Switch(ComponentContext& ctx) : Component(ctx) {
    const auto& u1 = DeclarePort("u1", Domain::kRealInput);
    const auto& u2 = DeclarePort("u2", Domain::kRealInput, "condition (0/1)");
    const auto& u3 = DeclarePort("u3", Domain::kRealInput);
    const auto& y = DeclarePort("y", Domain::kRealOutput);
    AddEquation(y.across == sym::IfThenElse(u2.across > 0.5, u1.across, u3.across));
  }
};

}  // namespace

void RegisterSignalMath(model::Registry& r) {
  r.Add<Add>();
  r.Add<Sum>();
  r.Add<Product>();
  r.Add<Division>();
  r.Add<Limiter>();
  r.Add<DeadZone>();
  r.Add<Switch>();
}

}  // namespace netdae::components
