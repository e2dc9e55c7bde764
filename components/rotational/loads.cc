// components/rotational/loads.cc: energy stores and speed-dependent loads on rotational flanges: a
// Flywheel that reports its stored energy and state of charge, the MSL quadratic speed-dependent
// torque, and the fan-type ParasiticLoad of MODELS.md.
#include "components/rotational/losses.h"
#include "components/rotational/parts.h"

namespace netdae::components {

namespace {

using model::Component;
using model::ComponentContext;
using model::Domain;
using sym::Expr;

class Flywheel final : public Component {
 public:
  static constexpr std::string_view kType = "rotational.Flywheel";
  static constexpr std::string_view kDoc =
      "Rotating body with bearing and windage drag that outputs its kinetic energy and its state of charge "
      "(speed over rated speed, as the KERS logic uses it; the energy fraction is SOC^2).";
  static constexpr std::string_view kEquations =
      "phi = flange_a.phi = flange_b.phi; w = der(phi); a = der(w); "
      "tau_drag = c0*tanh(w/w_small) + c1*w; J*a = flange_a.tau + flange_b.tau - tau_drag; "
      "lossPower = tau_drag*w; E = J*w^2/2; SOC = w/w_rated";
  static constexpr std::string_view kSource =
      "Modelica.Mechanics.Rotational.Components.Inertia plus MODELS.md C Flywheel (drag c0 + c1*w, B4), "
      "B2 (4.1) E = J*w^2/2, and B2 KERS logic SOC = N_fly/N_SRHS";
  explicit Flywheel(ComponentContext& ctx) : Component(ctx) {
    const Expr J = DeclareParameter("J", 0.02375, "kg*m^2", "moment of inertia", model::Positive());
    const Expr c0 = DeclareParameter("c0", 0.01, "N*m", "constant (Coulomb) drag torque", model::NonNegative());
    const Expr c1 = DeclareParameter("c1", 1e-5, "N*m*s/rad", "viscous drag coefficient", model::NonNegative());
    const Expr w_small = DeclareParameter("w_small", 0.1, "rad/s", "speed regularization of the constant drag",
                                          model::Positive());
    const Expr w_rated = DeclareParameter("w_rated", 6806.8, "rad/s", "rated speed, where SOC = 1 (N_SRHS)",
                                          model::Positive());
    const auto& a = DeclarePort("flange_a", Domain::kRotational);
    const auto& b = DeclarePort("flange_b", Domain::kRotational);
    const auto& e = DeclarePort("E", Domain::kRealOutput, "stored kinetic energy [J]");
    const auto& soc = DeclarePort("SOC", Domain::kRealOutput, "state of charge w/w_rated [1]");
    const Expr phi = DeclareVariable("phi", "rad", "absolute rotation angle", {.output = true});
    const Expr w = DeclareVariable("w", "rad/s", "absolute angular speed", {.output = true});
    const Expr acc = DeclareVariable("a", "rad/s^2", "absolute angular acceleration");
    const Expr tau_drag = DeclareVariable("tau_drag", "N*m", "drag torque opposing the rotation");
    const Expr loss_power = DeclareVariable("lossPower", "W", "power dissipated by the drag", {.output = true});
    AddEquation(phi == a.across);
    AddEquation(phi == b.across);
    AddEquation(w == sym::der(phi));
    AddEquation(acc == sym::der(w));
    AddEquation(tau_drag == c0 * mechanics::SmoothSign(w, w_small) + c1 * w);
    AddEquation(J * acc == a.through + b.through - tau_drag);
    AddEquation(loss_power == tau_drag * w);
    AddEquation(e.across == J * w * w / 2.0);
    AddEquation(soc.across == w / w_rated);
  }
};

class QuadraticSpeedDependentTorque final : public Component {
 public:
  static constexpr std::string_view kType = "rotational.QuadraticSpeedDependentTorque";
  static constexpr std::string_view kDoc = "Quadratic dependency of torque versus speed (housing fixed).";
  static constexpr std::string_view kEquations =
      "phi = flange.phi; w = der(phi); tau = -flange.tau; TorqueDirection: tau = tau_nominal*(w/w_nominal)^2; "
      "else tau = tau_nominal*(w/w_nominal)*|w/w_nominal|";
  static constexpr std::string_view kSource =
      "Modelica.Mechanics.Rotational.Sources.QuadraticSpeedDependentTorque (useSupport = false; the "
      "smooth(1, if w >= 0 ...) branch written as x*|x|, the same function)";
  explicit QuadraticSpeedDependentTorque(ComponentContext& ctx) : Component(ctx) {
    const bool direction = GetBool("TorqueDirection", true,
                                   "true: same direction of torque in both directions of rotation");
    const Expr tau_nominal = DeclareParameter("tau_nominal", 0.0, "N*m",
                                              "nominal torque (if negative, torque is acting as load)");
    const Expr w_nominal = DeclareParameter("w_nominal", 1.0, "rad/s", "nominal speed", model::Positive());
    const auto& flange = DeclarePort("flange", Domain::kRotational);
    const Expr phi = DeclareVariable("phi", "rad", "angle of flange");
    const Expr w = DeclareVariable("w", "rad/s", "angular velocity of flange", {.output = true});
    const Expr tau = DeclareVariable("tau", "N*m", "accelerating torque acting at flange (= -flange.tau)");
    AddEquation(phi == flange.across);
    AddEquation(w == sym::der(phi));
    AddEquation(tau == -flange.through);
    const Expr x = w / w_nominal;
    AddEquation(tau == (direction ? tau_nominal * x * x : tau_nominal * x * sym::abs(x)));
  }
};

class ParasiticLoad final : public Component {
 public:
  static constexpr std::string_view kType = "rotational.ParasiticLoad";
  static constexpr std::string_view kDoc =
      "Fan-type parasitic load: a torque against the rotation, quadratic in speed.";
  static constexpr std::string_view kEquations =
      "w = der(flange.phi); tau = -c*w*|w|; flange.tau = -tau; lossPower = flange.tau*w";
  static constexpr std::string_view kSource = "MODELS.md C ParasiticLoad and B4 parasitics (c = 2.69e-3 N*m*s^2)";
  explicit ParasiticLoad(ComponentContext& ctx) : Component(ctx) {
    const Expr c = DeclareParameter("c", 2.69e-3, "N*m*s^2/rad^2", "quadratic load coefficient",
                                    model::NonNegative());
    const auto& flange = DeclarePort("flange", Domain::kRotational);
    const Expr w = DeclareVariable("w", "rad/s", "angular speed of the flange");
    const Expr tau = DeclareVariable("tau", "N*m", "torque the load applies to the shaft (= -flange.tau)");
    const Expr loss_power = DeclareVariable("lossPower", "W", "power absorbed by the load", {.output = true});
    AddEquation(w == sym::der(flange.across));
    AddEquation(tau == -c * w * sym::abs(w));
    AddEquation(flange.through == -tau);
    AddEquation(loss_power == flange.through * w);
  }
};

}  // namespace

void RegisterRotationalLoads(model::Registry& r) {
  r.Add<Flywheel>();
  r.Add<QuadraticSpeedDependentTorque>();
  r.Add<ParasiticLoad>();
}

}  // namespace netdae::components
