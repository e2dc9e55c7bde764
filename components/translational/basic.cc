// components/translational/basic.cc: rigid and compliant 1-D translational elements and sources,
// after Modelica.Mechanics.Translational (Components.Fixed, Mass, Spring, Damper, SpringDamper;
// Sources.Force, ConstantForce, Position, Speed). Force is positive into the component.
#include <cmath>

#include "components/families.h"
#include "components/translational/parts.h"

namespace netdae::components {

namespace {

using model::Component;
using model::ComponentContext;
using model::Domain;
using sym::Expr;

class Fixed final : public Component {
 public:
  static constexpr std::string_view kType = "translational.Fixed";
  static constexpr std::string_view kDoc = "Fixed flange at a given position.";
  static constexpr std::string_view kEquations = "flange.s = s0";
  static constexpr std::string_view kSource = "Modelica.Mechanics.Translational.Components.Fixed";
  explicit Fixed(ComponentContext& ctx) : Component(ctx) {
    const Expr s0 = DeclareParameter("s0", 0.0, "m", "fixed offset position of housing");
    const auto& flange = DeclarePort("flange", Domain::kTranslational);
    AddEquation(flange.across == s0);
  }
};

class Mass final : public Component {
 public:
  static constexpr std::string_view kType = "translational.Mass";
  static constexpr std::string_view kDoc = "Sliding mass with inertia (flanges at s -/+ L/2).";
  static constexpr std::string_view kEquations =
      "flange_a.s = s - L/2; flange_b.s = s + L/2; v = der(s); a = der(v); m*a = flange_a.f + flange_b.f";
  static constexpr std::string_view kSource = "Modelica.Mechanics.Translational.Components.Mass";
  explicit Mass(ComponentContext& ctx) : Component(ctx) {
    const Expr m = DeclareParameter("m", 1.0, "kg", "mass of the sliding mass", model::Positive());
    const Expr L = DeclareParameter("L", 0.0, "m", "length of component, from left flange to right flange",
                                    model::NonNegative());
    const auto& a = DeclarePort("flange_a", Domain::kTranslational);
    const auto& b = DeclarePort("flange_b", Domain::kTranslational);
    const Expr s = DeclareVariable("s", "m", "absolute position of center of component", {.output = true});
    const Expr v = DeclareVariable("v", "m/s", "absolute velocity of component", {.output = true});
    const Expr acc = DeclareVariable("a", "m/s^2", "absolute acceleration of component");
    AddEquation(a.across == s - L / 2.0);
    AddEquation(b.across == s + L / 2.0);
    AddEquation(v == sym::der(s));
    AddEquation(acc == sym::der(v));
    AddEquation(m * acc == a.through + b.through);
  }
};

// MSL PartialCompliant: s_rel = flange_b.s - flange_a.s, flange_b.f = f, flange_a.f = -f.
class CompliantBase : public Component {
 protected:
  explicit CompliantBase(ComponentContext& ctx) : Component(ctx) {
    a_ = &DeclarePort("flange_a", Domain::kTranslational);
    b_ = &DeclarePort("flange_b", Domain::kTranslational);
    s_rel_ = DeclareVariable("s_rel", "m", "relative distance (flange_b.s - flange_a.s)");
    f_ = DeclareVariable("f", "N", "force between flanges (positive in direction of flange axis R)", {.output = true});
    AddEquation(s_rel_ == b_->across - a_->across);
    AddEquation(b_->through == f_);
    AddEquation(a_->through == -f_);
  }
  Expr RelativeSpeed() {
    const Expr v_rel = DeclareVariable("v_rel", "m/s", "relative velocity (der(s_rel))");
    AddEquation(v_rel == sym::der(s_rel_));
    return v_rel;
  }
  const model::Port* a_;
  const model::Port* b_;
  Expr s_rel_, f_;
};

class Spring final : public CompliantBase {
 public:
  static constexpr std::string_view kType = "translational.Spring";
  static constexpr std::string_view kDoc = "Linear 1-D translational spring.";
  static constexpr std::string_view kEquations = "f = c*(s_rel - s_rel0)";
  static constexpr std::string_view kSource = "Modelica.Mechanics.Translational.Components.Spring";
  explicit Spring(ComponentContext& ctx) : CompliantBase(ctx) {
    const Expr c = DeclareParameter("c", 1e5, "N/m", "spring constant", model::Positive());
    const Expr s_rel0 = DeclareParameter("s_rel0", 0.0, "m", "unstretched spring length");
    AddEquation(f_ == c * (s_rel_ - s_rel0));
  }
};

class Damper final : public CompliantBase {
 public:
  static constexpr std::string_view kType = "translational.Damper";
  static constexpr std::string_view kDoc = "Linear 1-D translational damper.";
  static constexpr std::string_view kEquations = "v_rel = der(s_rel); f = d*v_rel";
  static constexpr std::string_view kSource = "Modelica.Mechanics.Translational.Components.Damper";
  explicit Damper(ComponentContext& ctx) : CompliantBase(ctx) {
    const Expr d = DeclareParameter("d", 0.0, "N*s/m", "damping constant", model::NonNegative());
    const Expr v_rel = RelativeSpeed();
    AddEquation(f_ == d * v_rel);
  }
};

class SpringDamper final : public CompliantBase {
 public:
  static constexpr std::string_view kType = "translational.SpringDamper";
  static constexpr std::string_view kDoc = "Linear 1-D translational spring and damper in parallel.";
  static constexpr std::string_view kEquations = "v_rel = der(s_rel); f = c*(s_rel - s_rel0) + d*v_rel";
  static constexpr std::string_view kSource = "Modelica.Mechanics.Translational.Components.SpringDamper";
  explicit SpringDamper(ComponentContext& ctx) : CompliantBase(ctx) {
    const Expr c = DeclareParameter("c", 1e5, "N/m", "spring constant", model::Positive());
    const Expr d = DeclareParameter("d", 0.0, "N*s/m", "damping constant", model::NonNegative());
    const Expr s_rel0 = DeclareParameter("s_rel0", 0.0, "m", "unstretched spring length");
    const Expr v_rel = RelativeSpeed();
    AddEquation(f_ == c * (s_rel_ - s_rel0) + d * v_rel);
  }
};

class SwitchedSpringDamper final : public CompliantBase {
 public:
  static constexpr std::string_view kType = "translational.SwitchedSpringDamper";
  static constexpr std::string_view kDoc =
      "Spring and damper in parallel whose force is scaled by a signal (1 = engaged, 0 = released), e.g. the "
      "ASV foot contact that is on only in support.";
  static constexpr std::string_view kEquations = "v_rel = der(s_rel); f = on*(c*(s_rel - s_rel0) + d*v_rel)";
  static constexpr std::string_view kSource =
      "MODELS.md C SpringDamper (S on) and A4 support contact; MSL SpringDamper times the input";
  explicit SwitchedSpringDamper(ComponentContext& ctx) : CompliantBase(ctx) {
    const Expr c = DeclareParameter("c", 5e6, "N/m", "spring constant when engaged", model::Positive());
    const Expr d = DeclareParameter("d", 2e4, "N*s/m", "damping constant when engaged", model::NonNegative());
    const Expr s_rel0 = DeclareParameter("s_rel0", 0.0, "m", "unstretched spring length");
    const auto& on = DeclarePort("on", Domain::kRealInput, "engagement, 0 (released) to 1 (engaged) [1]");
    const Expr v_rel = RelativeSpeed();
    AddEquation(f_ == on.across * (c * (s_rel_ - s_rel0) + d * v_rel));
  }
};

class Force final : public Component {
 public:
  static constexpr std::string_view kType = "translational.Force";
  static constexpr std::string_view kDoc = "External force acting on a flange, given by an input signal.";
  static constexpr std::string_view kEquations = "flange.f = -f";
  static constexpr std::string_view kSource = "Modelica.Mechanics.Translational.Sources.Force";
  explicit Force(ComponentContext& ctx) : Component(ctx) {
    const auto& f = DeclarePort("f", Domain::kRealInput, "driving force as input signal [N]");
    const auto& flange = DeclarePort("flange", Domain::kTranslational);
    AddEquation(flange.through == -f.across);
  }
};

class ConstantForce final : public Component {
 public:
  static constexpr std::string_view kType = "translational.ConstantForce";
  static constexpr std::string_view kDoc = "Constant force, not dependent on speed.";
  static constexpr std::string_view kEquations = "flange.f = -f_constant";
  static constexpr std::string_view kSource = "Modelica.Mechanics.Translational.Sources.ConstantForce";
  explicit ConstantForce(ComponentContext& ctx) : Component(ctx) {
    const Expr f = DeclareParameter("f_constant", 0.0, "N",
                                    "nominal force (if negative, force is acting as load in positive direction)");
    const auto& flange = DeclarePort("flange", Domain::kTranslational);
    AddEquation(flange.through == -f);
  }
};

class Position final : public Component {
 public:
  static constexpr std::string_view kType = "translational.Position";
  static constexpr std::string_view kDoc =
      "Forced movement of a flange by a reference position signal (exact: index reduction; else Bessel filter).";
  static constexpr std::string_view kEquations =
      "s = flange.s; exact: s = s_ref; not exact: v = der(s), a = der(v), "
      "a = ((s_ref - s)*w_crit - af*v)*(w_crit/bf), af = 1.3617, bf = 0.6180, w_crit = 2*pi*f_crit, "
      "initially s = s_ref";
  static constexpr std::string_view kSource = "Modelica.Mechanics.Translational.Sources.Position";
  explicit Position(ComponentContext& ctx) : Component(ctx) {
    const bool exact = GetBool("exact", false, "true: follow s_ref exactly (its derivatives are needed)");
    const Expr f_crit = DeclareParameter("f_crit", 50.0, "Hz", "if exact = false, critical frequency of the filter",
                                         model::Positive());
    const auto& s_ref = DeclarePort("s_ref", Domain::kRealInput, "reference position of flange [m]");
    const auto& flange = DeclarePort("flange", Domain::kTranslational);
    const Expr s = DeclareVariable("s", "m", "absolute position of the flange", {.output = true});
    AddEquation(s == flange.across);
    if (exact) {
      AddEquation(s == s_ref.across);
    } else {
      // Second-order Bessel filter coefficients of MSL: s*s term bf, s term af.
      const double af = 1.3617, bf = 0.6180;
      const Expr v = DeclareVariable("v", "m/s", "absolute velocity of the flange");
      const Expr a = DeclareVariable("a", "m/s^2", "absolute acceleration of the flange");
      const Expr w_crit = 2 * M_PI * f_crit;
      AddEquation(v == sym::der(s));
      AddEquation(a == sym::der(v));
      AddEquation(a == ((s_ref.across - s) * w_crit - af * v) * (w_crit / bf));
      AddInitialEquation(s == s_ref.across);
    }
  }
};

class Speed final : public Component {
 public:
  static constexpr std::string_view kType = "translational.Speed";
  static constexpr std::string_view kDoc =
      "Forced movement of a flange by a reference speed signal (exact: index reduction; else first-order filter).";
  static constexpr std::string_view kEquations =
      "s = flange.s; v = der(s); exact: v = v_ref; not exact: a = der(v), a = (v_ref - v)*w_crit, "
      "w_crit = 2*pi*f_crit, initially v = v_ref; s starts at 0 (fixed)";
  static constexpr std::string_view kSource = "Modelica.Mechanics.Translational.Sources.Speed";
  explicit Speed(ComponentContext& ctx) : Component(ctx) {
    const bool exact = GetBool("exact", false, "true: follow v_ref exactly (its derivative is needed)");
    const Expr f_crit = DeclareParameter("f_crit", 50.0, "Hz", "if exact = false, critical frequency of the filter",
                                         model::Positive());
    const auto& v_ref = DeclarePort("v_ref", Domain::kRealInput, "reference speed of flange [m/s]");
    const auto& flange = DeclarePort("flange", Domain::kTranslational);
    const Expr s = DeclareVariable("s", "m", "absolute position of the flange", {.start = 0.0, .fixed = true});
    const Expr v = DeclareVariable("v", "m/s", "absolute velocity of the flange", {.output = true});
    AddEquation(s == flange.across);
    AddEquation(v == sym::der(s));
    if (exact) {
      AddEquation(v == v_ref.across);
    } else {
      const Expr a = DeclareVariable("a", "m/s^2", "absolute acceleration of the flange");
      AddEquation(a == sym::der(v));
      AddEquation(a == (v_ref.across - v) * (2 * M_PI * f_crit));
      AddInitialEquation(v == v_ref.across);
    }
  }
};

}  // namespace

void RegisterTranslational(model::Registry& r) {
  r.Add<Fixed>();
  r.Add<Mass>();
  r.Add<Spring>();
  r.Add<Damper>();
  r.Add<SpringDamper>();
  r.Add<SwitchedSpringDamper>();
  r.Add<Force>();
  r.Add<ConstantForce>();
  r.Add<Position>();
  r.Add<Speed>();
  RegisterTranslationalFriction(r);
  RegisterTranslationalSensors(r);
}

}  // namespace netdae::components
