// components/rotational/gears.cc: massless transmission elements between rotational flanges: the
// MSL IdealGear, a smooth LossyGear, IdealPlanetary, and a compliant BeltPulley (ASV paper, eq 9).
// Torque is positive into the component, so the power a flange feeds in is flange.tau*der(flange.phi).
#include "components/rotational/losses.h"
#include "components/rotational/parts.h"

namespace netdae::components {

namespace {

using model::Component;
using model::ComponentContext;
using model::Domain;
using sym::Expr;

class IdealGear final : public Component {
 public:
  static constexpr std::string_view kType = "rotational.IdealGear";
  static constexpr std::string_view kDoc =
      "Ideal gear without inertia and losses, housing fixed (a negative ratio reverses, e.g. an idler).";
  static constexpr std::string_view kEquations =
      "flange_a.phi = ratio*flange_b.phi; 0 = ratio*flange_a.tau + flange_b.tau";
  static constexpr std::string_view kSource =
      "Modelica.Mechanics.Rotational.Components.IdealGear (useSupport = false)";
  explicit IdealGear(ComponentContext& ctx) : Component(ctx) {
    const Expr ratio = DeclareParameter("ratio", 1.0, "1", "transmission ratio (flange_a.phi/flange_b.phi)");
    const auto& a = DeclarePort("flange_a", Domain::kRotational);
    const auto& b = DeclarePort("flange_b", Domain::kRotational);
    AddEquation(a.across == ratio * b.across);
    AddEquation(Expr(0.0) == ratio * a.through + b.through);
  }
};

class LossyGear final : public Component {
 public:
  static constexpr std::string_view kType = "rotational.LossyGear";
  static constexpr std::string_view kDoc =
      "Gear with mesh efficiency and bearing friction depending on the power-flow direction, regularized "
      "so that it needs no events (it cannot stick at zero speed, unlike the MSL element).";
  static constexpr std::string_view kEquations =
      "flange_a.phi = ratio*flange_b.phi; w_a = der(flange_a.phi); "
      "0 = flange_b.tau + ratio*(flange_a.tau - tauLoss); t = tanh(flange_a.tau*w_a/P_small); "
      "tauLoss = flange_a.tau*t*((1 - eta_mf1)*(1 + t) + (1/eta_mf2 - 1)*(1 - t))/2 "
      "+ (tau_bf1*(1 + t) + tau_bf2*(1 - t))/2*tanh(w_a/w_small); lossPower = tauLoss*w_a";
  static constexpr std::string_view kSource =
      "Modelica.Mechanics.Rotational.Components.LossyGear (quadrant formulation; constant efficiencies and "
      "bearing friction instead of lossTable; the stuck mode replaced by tanh regularization of the power "
      "flow direction and of the speed sign)";
  explicit LossyGear(ComponentContext& ctx) : Component(ctx) {
    const Expr ratio = DeclareParameter("ratio", 1.0, "1", "transmission ratio (flange_a.phi/flange_b.phi)");
    const Expr eta_mf1 = DeclareParameter("eta_mf1", 1.0, "1", "mesh efficiency when flange_a is driving",
                                          mechanics::Efficiency());
    const Expr eta_mf2 = DeclareParameter("eta_mf2", 1.0, "1", "mesh efficiency when flange_b is driving",
                                          mechanics::Efficiency());
    const Expr tau_bf1 = DeclareParameter(
        "tau_bf1", 0.0, "N*m", "bearing friction torque referred to flange_a when flange_a is driving",
        model::NonNegative());
    const Expr tau_bf2 = DeclareParameter(
        "tau_bf2", 0.0, "N*m", "bearing friction torque referred to flange_a when flange_b is driving",
        model::NonNegative());
    const Expr p_small = DeclareParameter(
        "P_small", 1.0, "W", "power-flow regularization: the quadrant is exact for |flange_a.tau*w_a| >> P_small",
        model::Positive());
    const Expr w_small = DeclareParameter("w_small", 1e-2, "rad/s", "speed regularization of the bearing friction",
                                          model::Positive());
    const auto& a = DeclarePort("flange_a", Domain::kRotational);
    const auto& b = DeclarePort("flange_b", Domain::kRotational);
    const Expr w_a = DeclareVariable("w_a", "rad/s", "angular speed of flange_a");
    const Expr tau_loss = DeclareVariable("tauLoss", "N*m", "torque loss referred to flange_a");
    const Expr loss_power = DeclareVariable("lossPower", "W", "power dissipated in the gear", {.output = true});
    AddEquation(a.across == ratio * b.across);
    AddEquation(w_a == sym::der(a.across));
    AddEquation(Expr(0.0) == b.through + ratio * (a.through - tau_loss));
    const Expr t = mechanics::SmoothSign(a.through * w_a, p_small);
    const Expr bearing = (tau_bf1 * (1.0 + t) + tau_bf2 * (1.0 - t)) / 2.0 * mechanics::SmoothSign(w_a, w_small);
    AddEquation(tau_loss == mechanics::MeshLossTorque(a.through, w_a, eta_mf1, eta_mf2, p_small) + bearing);
    AddEquation(loss_power == tau_loss * w_a);
  }
};

class IdealPlanetary final : public Component {
 public:
  static constexpr std::string_view kType = "rotational.IdealPlanetary";
  static constexpr std::string_view kDoc =
      "Ideal planetary gear box (sun, planet carrier, ring), without inertia and losses.";
  static constexpr std::string_view kEquations =
      "(1 + ratio)*carrier.phi = sun.phi + ratio*ring.phi; ring.tau = ratio*sun.tau; "
      "carrier.tau = -(1 + ratio)*sun.tau";
  static constexpr std::string_view kSource =
      "Modelica.Mechanics.Rotational.Components.IdealPlanetary (the Willis equation of MODELS.md B2 with "
      "ratio = N_a/N_s)";
  explicit IdealPlanetary(ComponentContext& ctx) : Component(ctx) {
    const Expr ratio = DeclareParameter("ratio", 2.0, "1", "number of ring teeth / number of sun teeth",
                                        model::Positive());
    const auto& sun = DeclarePort("sun", Domain::kRotational, "sun gear flange");
    const auto& carrier = DeclarePort("carrier", Domain::kRotational, "planet carrier flange");
    const auto& ring = DeclarePort("ring", Domain::kRotational, "ring gear flange");
    AddEquation((1.0 + ratio) * carrier.across == sun.across + ratio * ring.across);
    AddEquation(ring.through == ratio * sun.through);
    AddEquation(carrier.through == -(1.0 + ratio) * sun.through);
  }
};

class BeltPulley final : public Component {
 public:
  static constexpr std::string_view kType = "rotational.BeltPulley";
  static constexpr std::string_view kDoc =
      "Belt drive between two pulleys with a linear elastic, damped belt (no slip; the belt also pushes, "
      "i.e. the spans stay pretensioned).";
  static constexpr std::string_view kEquations =
      "e = r_a*flange_a.phi - r_b*flange_b.phi; e_dot = der(e); F = c*e + d*e_dot; "
      "flange_a.tau = r_a*F; flange_b.tau = -r_b*F";
  static constexpr std::string_view kSource =
      "ASV paper eq 9 belt terms (MODELS.md A2 (9) and C BeltDrive, with k_B = c, b_B = d); MODELS.md writes the "
      "torques the belt applies to the shafts (tau_a = -r_a*F), the flange torques here are their reactions";
  explicit BeltPulley(ComponentContext& ctx) : Component(ctx) {
    const Expr r_a = DeclareParameter("r_a", 0.08, "m", "pitch radius of the pulley at flange_a", model::Positive());
    const Expr r_b = DeclareParameter("r_b", 0.08, "m", "pitch radius of the pulley at flange_b", model::Positive());
    const Expr c = DeclareParameter("c", 5e6, "N/m", "belt stiffness (k_B)", model::Positive());
    const Expr d = DeclareParameter("d", 500.0, "N*s/m", "belt damping (b_B)", model::NonNegative());
    const auto& a = DeclarePort("flange_a", Domain::kRotational);
    const auto& b = DeclarePort("flange_b", Domain::kRotational);
    const Expr e = DeclareVariable("e", "m", "belt stretch (r_a*flange_a.phi - r_b*flange_b.phi)");
    const Expr e_dot = DeclareVariable("e_dot", "m/s", "belt stretch rate");
    const Expr f = DeclareVariable("F", "N", "belt force (tight-span tension above pretension)", {.output = true});
    AddEquation(e == r_a * a.across - r_b * b.across);
    AddEquation(e_dot == sym::der(e));
    AddEquation(f == c * e + d * e_dot);
    // Turning flange_a forward stretches the belt, which holds flange_a back (-r_a*F on its shaft) and
    // drags flange_b forward (+r_b*F); the component feels the reactions.
    AddEquation(a.through == r_a * f);
    AddEquation(b.through == -r_b * f);
  }
};

}  // namespace

void RegisterRotationalGears(model::Registry& r) {
  r.Add<IdealGear>();
  r.Add<LossyGear>();
  r.Add<IdealPlanetary>();
  r.Add<BeltPulley>();
}

}  // namespace netdae::components
