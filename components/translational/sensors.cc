// components/translational/sensors.cc: ideal translational sensors after
// Modelica.Mechanics.Translational.Sensors. Absolute sensors take no force; through sensors (force,
// power) join their flanges rigidly.
#include "components/translational/parts.h"

namespace netdae::components {

namespace {

using model::Component;
using model::ComponentContext;
using model::Domain;
using sym::Expr;

class PositionSensor final : public Component {
 public:
  static constexpr std::string_view kType = "translational.PositionSensor";
  static constexpr std::string_view kDoc = "Ideal sensor to measure the absolute position of a flange.";
  static constexpr std::string_view kEquations = "s = flange.s; 0 = flange.f";
  static constexpr std::string_view kSource = "Modelica.Mechanics.Translational.Sensors.PositionSensor";
  explicit PositionSensor(ComponentContext& ctx) : Component(ctx) {
    const auto& flange = DeclarePort("flange", Domain::kTranslational);
    const auto& s = DeclarePort("s", Domain::kRealOutput, "absolute position of flange [m]");
    AddEquation(s.across == flange.across);
    AddEquation(Expr(0.0) == flange.through);
  }
};

class SpeedSensor final : public Component {
 public:
  static constexpr std::string_view kType = "translational.SpeedSensor";
  static constexpr std::string_view kDoc = "Ideal sensor to measure the absolute velocity of a flange.";
  static constexpr std::string_view kEquations = "v = der(flange.s); 0 = flange.f";
  static constexpr std::string_view kSource = "Modelica.Mechanics.Translational.Sensors.SpeedSensor";
  explicit SpeedSensor(ComponentContext& ctx) : Component(ctx) {
    const auto& flange = DeclarePort("flange", Domain::kTranslational);
    const auto& v = DeclarePort("v", Domain::kRealOutput, "absolute velocity of flange [m/s]");
    AddEquation(v.across == sym::der(flange.across));
    AddEquation(Expr(0.0) == flange.through);
  }
};

class AccSensor final : public Component {
 public:
  static constexpr std::string_view kType = "translational.AccSensor";
  static constexpr std::string_view kDoc = "Ideal sensor to measure the absolute acceleration of a flange.";
  static constexpr std::string_view kEquations = "v = der(flange.s); a = der(v); 0 = flange.f";
  static constexpr std::string_view kSource = "Modelica.Mechanics.Translational.Sensors.AccSensor";
  explicit AccSensor(ComponentContext& ctx) : Component(ctx) {
    const auto& flange = DeclarePort("flange", Domain::kTranslational);
    const auto& a = DeclarePort("a", Domain::kRealOutput, "absolute acceleration of flange [m/s^2]");
    const Expr v = DeclareVariable("v", "m/s", "absolute velocity of flange");
    AddEquation(v == sym::der(flange.across));
    AddEquation(a.across == sym::der(v));
    AddEquation(Expr(0.0) == flange.through);
  }
};

class RelPositionSensor final : public Component {
 public:
  static constexpr std::string_view kType = "translational.RelPositionSensor";
  static constexpr std::string_view kDoc = "Ideal sensor to measure the relative position between two flanges.";
  static constexpr std::string_view kEquations = "s_rel = flange_b.s - flange_a.s; 0 = flange_a.f; 0 = flange_b.f";
  static constexpr std::string_view kSource = "Modelica.Mechanics.Translational.Sensors.RelPositionSensor";
  explicit RelPositionSensor(ComponentContext& ctx) : Component(ctx) {
    const auto& a = DeclarePort("flange_a", Domain::kTranslational);
    const auto& b = DeclarePort("flange_b", Domain::kTranslational);
    const auto& s_rel = DeclarePort("s_rel", Domain::kRealOutput, "flange_b.s - flange_a.s [m]");
    AddEquation(s_rel.across == b.across - a.across);
    AddEquation(Expr(0.0) == a.through);
    AddEquation(Expr(0.0) == b.through);
  }
};

class RelSpeedSensor final : public Component {
 public:
  static constexpr std::string_view kType = "translational.RelSpeedSensor";
  static constexpr std::string_view kDoc = "Ideal sensor to measure the relative speed between two flanges.";
  static constexpr std::string_view kEquations =
      "s_rel = flange_b.s - flange_a.s; v_rel = der(s_rel); 0 = flange_a.f; 0 = flange_b.f";
  static constexpr std::string_view kSource = "Modelica.Mechanics.Translational.Sensors.RelSpeedSensor";
  explicit RelSpeedSensor(ComponentContext& ctx) : Component(ctx) {
    const auto& a = DeclarePort("flange_a", Domain::kTranslational);
    const auto& b = DeclarePort("flange_b", Domain::kTranslational);
    const auto& v_rel = DeclarePort("v_rel", Domain::kRealOutput, "der(flange_b.s - flange_a.s) [m/s]");
    const Expr s_rel = DeclareVariable("s_rel", "m", "relative position between the flanges");
    AddEquation(s_rel == b.across - a.across);
    AddEquation(v_rel.across == sym::der(s_rel));
    AddEquation(Expr(0.0) == a.through);
    AddEquation(Expr(0.0) == b.through);
  }
};

class ForceSensor final : public Component {
 public:
  static constexpr std::string_view kType = "translational.ForceSensor";
  static constexpr std::string_view kDoc = "Ideal sensor to measure the force transmitted from flange_a to flange_b.";
  static constexpr std::string_view kEquations = "flange_a.s = flange_b.s; 0 = flange_a.f + flange_b.f; f = flange_a.f";
  static constexpr std::string_view kSource = "Modelica.Mechanics.Translational.Sensors.ForceSensor";
  explicit ForceSensor(ComponentContext& ctx) : Component(ctx) {
    const auto& a = DeclarePort("flange_a", Domain::kTranslational);
    const auto& b = DeclarePort("flange_b", Domain::kTranslational);
    const auto& f = DeclarePort("f", Domain::kRealOutput, "force in flange_a and flange_b [N]");
    AddEquation(a.across == b.across);
    AddEquation(Expr(0.0) == a.through + b.through);
    AddEquation(f.across == a.through);
  }
};

class PowerSensor final : public Component {
 public:
  static constexpr std::string_view kType = "translational.PowerSensor";
  static constexpr std::string_view kDoc = "Ideal sensor to measure the power flowing from flange_a to flange_b.";
  static constexpr std::string_view kEquations =
      "flange_a.s = flange_b.s; 0 = flange_a.f + flange_b.f; power = flange_a.f*der(flange_a.s)";
  static constexpr std::string_view kSource = "Modelica.Mechanics.Translational.Sensors.PowerSensor";
  explicit PowerSensor(ComponentContext& ctx) : Component(ctx) {
    const auto& a = DeclarePort("flange_a", Domain::kTranslational);
    const auto& b = DeclarePort("flange_b", Domain::kTranslational);
    const auto& power = DeclarePort("power", Domain::kRealOutput, "power in flange flange_a [W]");
    AddEquation(a.across == b.across);
    AddEquation(Expr(0.0) == a.through + b.through);
    AddEquation(power.across == a.through * sym::der(a.across));
  }
};

}  // namespace

void RegisterTranslationalSensors(model::Registry& r) {
  r.Add<PositionSensor>();
  r.Add<SpeedSensor>();
  r.Add<AccSensor>();
  r.Add<RelPositionSensor>();
  r.Add<RelSpeedSensor>();
  r.Add<ForceSensor>();
  r.Add<PowerSensor>();
}

}  // namespace netdae::components
