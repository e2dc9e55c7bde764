// components/rotational/basic.cc: rigid and compliant 1-D rotational elements and sources, after
// Modelica.Mechanics.Rotational (Components.Fixed, Inertia, Spring, Damper, SpringDamper;
// Sources.Torque, Speed, Position, ConstantSpeed). Torque is positive into the component.
#include <cmath>

#include "components/families.h"
#include "components/rotational/parts.h"

namespace netdae::components {

namespace {

using model::Component;
using model::ComponentContext;
using model::Domain;
using sym::Expr;

class Fixed final : public Component {
 public:
  static constexpr std::string_view kType = "rotational.Fixed";
  static constexpr std::string_view kDoc = "Flange fixed in the housing at a given angle.";
  static constexpr std::string_view kEquations = "flange.phi = phi0";
  static constexpr std::string_view kSource = "Modelica.Mechanics.Rotational.Components.Fixed";
  explicit Fixed(ComponentContext& ctx) : Component(ctx) {
    const Expr phi0 = DeclareParameter("phi0", 0.0, "rad", "fixed offset angle of the housing");
    const auto& flange = DeclarePort("flange", Domain::kRotational);
    AddEquation(flange.across == phi0);
  }
};

class Inertia final : public Component {
 public:
  static constexpr std::string_view kType = "rotational.Inertia";
  static constexpr std::string_view kDoc = "Rigid rotating body between two flanges.";
  static constexpr std::string_view kEquations =
      "phi = flange_a.phi = flange_b.phi; w = der(phi); a = der(w); J*a = flange_a.tau + flange_b.tau";
  static constexpr std::string_view kSource = "Modelica.Mechanics.Rotational.Components.Inertia";
  explicit Inertia(ComponentContext& ctx) : Component(ctx) {
    const Expr J = DeclareParameter("J", 1.0, "kg*m^2", "moment of inertia", model::Positive());
    const auto& a = DeclarePort("flange_a", Domain::kRotational);
    const auto& b = DeclarePort("flange_b", Domain::kRotational);
    const Expr phi = DeclareVariable("phi", "rad", "absolute rotation angle", {.output = true});
    const Expr w = DeclareVariable("w", "rad/s", "absolute angular speed", {.output = true});
    const Expr acc = DeclareVariable("a", "rad/s^2", "absolute angular acceleration");
    AddEquation(phi == a.across);
    AddEquation(phi == b.across);
    AddEquation(w == sym::der(phi));
    AddEquation(acc == sym::der(w));
    AddEquation(J * acc == a.through + b.through);
  }
};

// MSL PartialCompliant: phi_rel = flange_b.phi - flange_a.phi, flange_b.tau = tau, flange_a.tau = -tau.
class CompliantBase : public Component {
 protected:
  explicit CompliantBase(ComponentContext& ctx) : Component(ctx) {
    a_ = &DeclarePort("flange_a", Domain::kRotational);
    b_ = &DeclarePort("flange_b", Domain::kRotational);
    phi_rel_ = DeclareVariable("phi_rel", "rad", "relative rotation angle (flange_b.phi - flange_a.phi)");
    tau_ = DeclareVariable("tau", "N*m", "torque between the flanges (flange_b.tau)", {.output = true});
    AddEquation(phi_rel_ == b_->across - a_->across);
    AddEquation(b_->through == tau_);
    AddEquation(a_->through == -tau_);
  }
  Expr RelativeSpeed() {
    const Expr w_rel = DeclareVariable("w_rel", "rad/s", "relative angular speed (der(phi_rel))");
    AddEquation(w_rel == sym::der(phi_rel_));
    return w_rel;
  }
  const model::Port* a_;
  const model::Port* b_;
  Expr phi_rel_, tau_;
};

class Spring final : public CompliantBase {
 public:
  static constexpr std::string_view kType = "rotational.Spring";
  static constexpr std::string_view kDoc = "Linear 1-D rotational spring.";
  static constexpr std::string_view kEquations = "tau = c*(phi_rel - phi_rel0)";
  static constexpr std::string_view kSource = "Modelica.Mechanics.Rotational.Components.Spring";
  explicit Spring(ComponentContext& ctx) : CompliantBase(ctx) {
    const Expr c = DeclareParameter("c", 1e5, "N*m/rad", "spring constant", model::Positive());
    const Expr phi_rel0 = DeclareParameter("phi_rel0", 0.0, "rad", "unstretched spring angle");
    AddEquation(tau_ == c * (phi_rel_ - phi_rel0));
  }
};

class Damper final : public CompliantBase {
 public:
  static constexpr std::string_view kType = "rotational.Damper";
  static constexpr std::string_view kDoc = "Linear 1-D rotational damper.";
  static constexpr std::string_view kEquations = "w_rel = der(phi_rel); tau = d*w_rel";
  static constexpr std::string_view kSource = "Modelica.Mechanics.Rotational.Components.Damper";
  explicit Damper(ComponentContext& ctx) : CompliantBase(ctx) {
    const Expr d = DeclareParameter("d", 0.0, "N*m*s/rad", "damping constant", model::NonNegative());
    const Expr w_rel = RelativeSpeed();
    AddEquation(tau_ == d * w_rel);
  }
};

class SpringDamper final : public CompliantBase {
 public:
  static constexpr std::string_view kType = "rotational.SpringDamper";
  static constexpr std::string_view kDoc =
      "Linear 1-D rotational spring and damper in parallel (also MODELS.md's TorsionSpringDamper: k = c, b = d).";
  static constexpr std::string_view kEquations = "w_rel = der(phi_rel); tau = c*(phi_rel - phi_rel0) + d*w_rel";
  static constexpr std::string_view kSource = "Modelica.Mechanics.Rotational.Components.SpringDamper";
  explicit SpringDamper(ComponentContext& ctx) : CompliantBase(ctx) {
    const Expr c = DeclareParameter("c", 1e5, "N*m/rad", "spring constant", model::Positive());
    const Expr d = DeclareParameter("d", 0.0, "N*m*s/rad", "damping constant", model::NonNegative());
    const Expr phi_rel0 = DeclareParameter("phi_rel0", 0.0, "rad", "unstretched spring angle");
    const Expr w_rel = RelativeSpeed();
    AddEquation(tau_ == c * (phi_rel_ - phi_rel0) + d * w_rel);
  }
};

class Torque final : public Component {
 public:
  static constexpr std::string_view kType = "rotational.Torque";
  static constexpr std::string_view kDoc = "Input signal acting as external torque on a flange.";
  static constexpr std::string_view kEquations = "flange.tau = -tau";
  static constexpr std::string_view kSource = "Modelica.Mechanics.Rotational.Sources.Torque";
  explicit Torque(ComponentContext& ctx) : Component(ctx) {
    const auto& tau = DeclarePort("tau", Domain::kRealInput, "accelerating torque acting at the flange [N*m]");
    const auto& flange = DeclarePort("flange", Domain::kRotational);
    AddEquation(flange.through == -tau.across);
  }
};

class ConstantTorque final : public Component {
 public:
  static constexpr std::string_view kType = "rotational.ConstantTorque";
  static constexpr std::string_view kDoc = "Constant torque, not dependent on speed.";
  static constexpr std::string_view kEquations = "flange.tau = -tau_constant";
  static constexpr std::string_view kSource = "Modelica.Mechanics.Rotational.Sources.ConstantTorque";
  explicit ConstantTorque(ComponentContext& ctx) : Component(ctx) {
    const Expr t = DeclareParameter("tau_constant", 0.0, "N*m", "constant torque (positive accelerates)");
    const auto& flange = DeclarePort("flange", Domain::kRotational);
    AddEquation(flange.through == -t);
  }
};

class Speed final : public Component {
 public:
  static constexpr std::string_view kType = "rotational.Speed";
  static constexpr std::string_view kDoc =
      "Forced movement of a flange by a reference speed signal (exact: index reduction; else filtered).";
  static constexpr std::string_view kEquations =
      "phi = flange.phi; w = der(phi); exact: w = w_ref; not exact: a = der(w), a = (w_ref - w)*w_crit, "
      "w_crit = 2*pi*f_crit, initially w = w_ref";
  static constexpr std::string_view kSource = "Modelica.Mechanics.Rotational.Sources.Speed";
  explicit Speed(ComponentContext& ctx) : Component(ctx) {
    const bool exact = GetBool("exact", false, "true: follow w_ref exactly (its derivative is needed)");
    const Expr f_crit = DeclareParameter("f_crit", 50.0, "Hz", "if exact = false, critical frequency of the filter",
                                         model::Positive());
    const auto& w_ref = DeclarePort("w_ref", Domain::kRealInput, "reference angular speed [rad/s]");
    const auto& flange = DeclarePort("flange", Domain::kRotational);
    const Expr phi = DeclareVariable("phi", "rad", "rotation angle of the flange");
    const Expr w = DeclareVariable("w", "rad/s", "angular speed of the flange", {.output = true});
    AddEquation(phi == flange.across);
    AddEquation(w == sym::der(phi));
    if (exact) {
      AddEquation(w == w_ref.across);
    } else {
      const Expr a = DeclareVariable("a", "rad/s^2", "angular acceleration of the flange");
      AddEquation(a == sym::der(w));
      AddEquation(a == (w_ref.across - w) * (2 * M_PI * f_crit));
      // MSL: initial equation if not exact then w = w_ref (the filter starts settled).
      AddInitialEquation(w == w_ref.across);
    }
  }
};

class Position final : public Component {
 public:
  static constexpr std::string_view kType = "rotational.Position";
  static constexpr std::string_view kDoc =
      "Forced movement of a flange by a reference angle signal (exact: index reduction; else 2nd-order filter).";
  static constexpr std::string_view kEquations =
      "phi = flange.phi; w = der(phi); a = der(w); exact: phi = phi_ref; not exact: "
      "a = ((phi_ref - phi)*w_crit - af*w)*(w_crit/bf), af = 1.3617, bf = 0.6180, w_crit = 2*pi*f_crit, "
      "initially phi = phi_ref";
  static constexpr std::string_view kSource = "Modelica.Mechanics.Rotational.Sources.Position";
  explicit Position(ComponentContext& ctx) : Component(ctx) {
    const bool exact = GetBool("exact", false, "true: follow phi_ref exactly (its derivatives are needed)");
    const Expr f_crit = DeclareParameter("f_crit", 50.0, "Hz", "if exact = false, critical frequency of the filter",
                                         model::Positive());
    const auto& phi_ref = DeclarePort("phi_ref", Domain::kRealInput, "reference angle [rad]");
    const auto& flange = DeclarePort("flange", Domain::kRotational);
    const Expr phi = DeclareVariable("phi", "rad", "rotation angle of the flange", {.output = true});
    AddEquation(phi == flange.across);
    if (exact) {
      AddEquation(phi == phi_ref.across);
    } else {
      // MSL's second-order critically damped filter: af = 1.3617, bf = 0.6180.
      const double af = 1.3617, bf = 0.6180;
      const Expr w = DeclareVariable("w", "rad/s", "angular speed of the flange");
      const Expr a = DeclareVariable("a", "rad/s^2", "angular acceleration of the flange");
      const Expr w_crit = 2 * M_PI * f_crit;
      AddEquation(w == sym::der(phi));
      AddEquation(a == sym::der(w));
      AddEquation(a == ((phi_ref.across - phi) * w_crit - af * w) * (w_crit / bf));
      // MSL: initial equation if not exact then phi = phi_ref (the filter starts on its reference).
      AddInitialEquation(phi == phi_ref.across);
    }
  }
};

class ConstantSpeed final : public Component {
 public:
  static constexpr std::string_view kType = "rotational.ConstantSpeed";
  static constexpr std::string_view kDoc = "Constant speed, not dependent on torque.";
  static constexpr std::string_view kEquations = "phi = flange.phi; w = der(phi); w = w_fixed";
  static constexpr std::string_view kSource = "Modelica.Mechanics.Rotational.Sources.ConstantSpeed";
  explicit ConstantSpeed(ComponentContext& ctx) : Component(ctx) {
    const Expr w_fixed = DeclareParameter("w_fixed", 0.0, "rad/s", "fixed speed");
    const auto& flange = DeclarePort("flange", Domain::kRotational);
    const Expr phi = DeclareVariable("phi", "rad", "rotation angle of the flange");
    const Expr w = DeclareVariable("w", "rad/s", "angular speed of the flange", {.output = true});
    AddEquation(phi == flange.across);
    AddEquation(w == sym::der(phi));
    AddEquation(w == w_fixed);
  }
};

}  // namespace

void RegisterRotational(model::Registry& r) {
  r.Add<Fixed>();
  r.Add<Inertia>();
  r.Add<Spring>();
  r.Add<Damper>();
  r.Add<SpringDamper>();
  r.Add<Torque>();
  r.Add<ConstantTorque>();
  r.Add<Speed>();
  r.Add<Position>();
  r.Add<ConstantSpeed>();
  RegisterRotationalBacklash(r);
  RegisterRotationalGears(r);
  RegisterRotationalLoads(r);
  RegisterRotationalSensors(r);
}

}  // namespace netdae::components
