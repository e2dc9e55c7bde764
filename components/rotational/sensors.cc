// components/rotational/sensors.cc: ideal rotational sensors after Modelica.Mechanics.Rotational.Sensors.
// Absolute sensors take no torque; through sensors (torque, power) join their flanges rigidly.
#include "components/rotational/parts.h"

namespace netdae::components {

namespace {

using model::Component;
using model::ComponentContext;
using model::Domain;
using sym::Expr;

class AngleSensor final : public Component {
 public:
  static constexpr std::string_view kType = "rotational.AngleSensor";
  static constexpr std::string_view kDoc = "Ideal sensor to measure the absolute flange angle.";
  static constexpr std::string_view kEquations = "phi = flange.phi; 0 = flange.tau";
  static constexpr std::string_view kSource = "Modelica.Mechanics.Rotational.Sensors.AngleSensor";
  explicit AngleSensor(ComponentContext& ctx) : Component(ctx) {
    const auto& flange = DeclarePort("flange", Domain::kRotational);
    const auto& phi = DeclarePort("phi", Domain::kRealOutput, "absolute angle of flange [rad]");
    AddEquation(phi.across == flange.across);
    AddEquation(Expr(0.0) == flange.through);
  }
};

class SpeedSensor final : public Component {
 public:
  static constexpr std::string_view kType = "rotational.SpeedSensor";
  static constexpr std::string_view kDoc = "Ideal sensor to measure the absolute flange angular velocity.";
  static constexpr std::string_view kEquations = "w = der(flange.phi); 0 = flange.tau";
  static constexpr std::string_view kSource = "Modelica.Mechanics.Rotational.Sensors.SpeedSensor";
  explicit SpeedSensor(ComponentContext& ctx) : Component(ctx) {
    const auto& flange = DeclarePort("flange", Domain::kRotational);
    const auto& w = DeclarePort("w", Domain::kRealOutput, "absolute angular velocity of flange [rad/s]");
    AddEquation(w.across == sym::der(flange.across));
    AddEquation(Expr(0.0) == flange.through);
  }
};

class AccSensor final : public Component {
 public:
  static constexpr std::string_view kType = "rotational.AccSensor";
  static constexpr std::string_view kDoc = "Ideal sensor to measure the absolute flange angular acceleration.";
  static constexpr std::string_view kEquations = "w = der(flange.phi); a = der(w); 0 = flange.tau";
  static constexpr std::string_view kSource = "Modelica.Mechanics.Rotational.Sensors.AccSensor";
  explicit AccSensor(ComponentContext& ctx) : Component(ctx) {
    const auto& flange = DeclarePort("flange", Domain::kRotational);
    const auto& a = DeclarePort("a", Domain::kRealOutput, "absolute angular acceleration of flange [rad/s^2]");
    const Expr w = DeclareVariable("w", "rad/s", "absolute angular velocity of flange");
    AddEquation(w == sym::der(flange.across));
    AddEquation(a.across == sym::der(w));
    AddEquation(Expr(0.0) == flange.through);
  }
};

class RelAngleSensor final : public Component {
 public:
  static constexpr std::string_view kType = "rotational.RelAngleSensor";
  static constexpr std::string_view kDoc = "Ideal sensor to measure the relative angle between two flanges.";
  static constexpr std::string_view kEquations =
      "phi_rel = flange_b.phi - flange_a.phi; 0 = flange_a.tau; 0 = flange_b.tau";
  static constexpr std::string_view kSource = "Modelica.Mechanics.Rotational.Sensors.RelAngleSensor";
  explicit RelAngleSensor(ComponentContext& ctx) : Component(ctx) {
    const auto& a = DeclarePort("flange_a", Domain::kRotational);
    const auto& b = DeclarePort("flange_b", Domain::kRotational);
    const auto& phi_rel = DeclarePort("phi_rel", Domain::kRealOutput, "flange_b.phi - flange_a.phi [rad]");
    AddEquation(phi_rel.across == b.across - a.across);
    AddEquation(Expr(0.0) == a.through);
    AddEquation(Expr(0.0) == b.through);
  }
};

class RelSpeedSensor final : public Component {
 public:
  static constexpr std::string_view kType = "rotational.RelSpeedSensor";
  static constexpr std::string_view kDoc = "Ideal sensor to measure the relative angular velocity between two flanges.";
  static constexpr std::string_view kEquations =
      "phi_rel = flange_b.phi - flange_a.phi; w_rel = der(phi_rel); 0 = flange_a.tau; 0 = flange_b.tau";
  static constexpr std::string_view kSource = "Modelica.Mechanics.Rotational.Sensors.RelSpeedSensor";
  explicit RelSpeedSensor(ComponentContext& ctx) : Component(ctx) {
    const auto& a = DeclarePort("flange_a", Domain::kRotational);
    const auto& b = DeclarePort("flange_b", Domain::kRotational);
    const auto& w_rel = DeclarePort("w_rel", Domain::kRealOutput, "der(flange_b.phi - flange_a.phi) [rad/s]");
    const Expr phi_rel = DeclareVariable("phi_rel", "rad", "relative angle between the flanges");
    AddEquation(phi_rel == b.across - a.across);
    AddEquation(w_rel.across == sym::der(phi_rel));
    AddEquation(Expr(0.0) == a.through);
    AddEquation(Expr(0.0) == b.through);
  }
};

class TorqueSensor final : public Component {
 public:
  static constexpr std::string_view kType = "rotational.TorqueSensor";
  static constexpr std::string_view kDoc =
      "Ideal sensor to measure the torque transmitted from flange_a to flange_b.";
  static constexpr std::string_view kEquations =
      "flange_a.phi = flange_b.phi; 0 = flange_a.tau + flange_b.tau; tau = flange_a.tau";
  static constexpr std::string_view kSource = "Modelica.Mechanics.Rotational.Sensors.TorqueSensor";
  explicit TorqueSensor(ComponentContext& ctx) : Component(ctx) {
    const auto& a = DeclarePort("flange_a", Domain::kRotational);
    const auto& b = DeclarePort("flange_b", Domain::kRotational);
    const auto& tau = DeclarePort("tau", Domain::kRealOutput, "torque in flange flange_a and flange_b [N*m]");
    AddEquation(a.across == b.across);
    AddEquation(Expr(0.0) == a.through + b.through);
    AddEquation(tau.across == a.through);
  }
};

class PowerSensor final : public Component {
 public:
  static constexpr std::string_view kType = "rotational.PowerSensor";
  static constexpr std::string_view kDoc = "Ideal sensor to measure the power flowing from flange_a to flange_b.";
  static constexpr std::string_view kEquations =
      "flange_a.phi = flange_b.phi; 0 = flange_a.tau + flange_b.tau; power = flange_a.tau*der(flange_a.phi)";
  static constexpr std::string_view kSource = "Modelica.Mechanics.Rotational.Sensors.PowerSensor";
  explicit PowerSensor(ComponentContext& ctx) : Component(ctx) {
    const auto& a = DeclarePort("flange_a", Domain::kRotational);
    const auto& b = DeclarePort("flange_b", Domain::kRotational);
    const auto& power = DeclarePort("power", Domain::kRealOutput, "power in flange flange_a [W]");
    AddEquation(a.across == b.across);
    AddEquation(Expr(0.0) == a.through + b.through);
    AddEquation(power.across == a.through * sym::der(a.across));
  }
};

}  // namespace

void RegisterRotationalSensors(model::Registry& r) {
  r.Add<AngleSensor>();
  r.Add<SpeedSensor>();
  r.Add<AccSensor>();
  r.Add<RelAngleSensor>();
  r.Add<RelSpeedSensor>();
  r.Add<TorqueSensor>();
  r.Add<PowerSensor>();
}

}  // namespace netdae::components
