// components/rotational/backlash.cc: ElastoBacklash, a backlash in series with a spring and damper,
// after Modelica.Mechanics.Rotational.Components.ElastoBacklash (MSL 4.0): no torque inside the
// gap, the spring/damper law outside it with the damping limited so that the contact never pulls.
#include <cmath>

#include "components/rotational/parts.h"

namespace netdae::components {

namespace {

using model::Component;
using model::ComponentContext;
using model::Domain;
using sym::Expr;

class ElastoBacklash final : public Component {
 public:
  static constexpr std::string_view kType = "rotational.ElastoBacklash";
  static constexpr std::string_view kDoc =
      "Backlash in series with a linear spring and damper (the backlash is modeled with elasticity): no torque "
      "while |phi_rel - phi_rel0| <= b/2; in contact the damping torque is limited by the spring torque, so the "
      "contact torque is continuous at the start of contact and never pulls. b < 1e-10 rad: a plain "
      "spring/damper.";
  static constexpr std::string_view kEquations =
      "phi_rel = flange_b.phi - flange_a.phi; w_rel = der(phi_rel); flange_b.tau = tau; flange_a.tau = -tau; "
      "phi_diff = phi_rel - phi_rel0; bMax = b/2; tau_d = d*w_rel; "
      "b <= bEps (1e-10): tau_c = c*phi_diff, tau = tau_c + tau_d, lossPower = tau_d*w_rel; "
      "phi_diff > bMax: tau_c = c*(phi_diff - bMax), tau = noEvent(if tau_c + tau_d <= 0 then 0 else "
      "tau_c + min(tau_c, tau_d)), lossPower = noEvent(if tau_c + tau_d <= 0 then 0 else min(tau_c, tau_d)*w_rel); "
      "phi_diff < -bMax: tau_c = c*(phi_diff + bMax), tau = noEvent(if tau_c + tau_d >= 0 then 0 else "
      "tau_c + max(tau_c, tau_d)), lossPower likewise with max; in the gap: tau_c = 0, tau = 0, lossPower = 0; "
      "during initialization: tau_c = c*(phi_diff - bMax) above 1.5*bMax, c*(phi_diff + bMax) below -1.5*bMax, "
      "else (c/3)*phi_diff, tau = tau_c + tau_d, lossPower = tau_d*w_rel";
  static constexpr std::string_view kSource =
      "Modelica.Mechanics.Rotational.Components.ElastoBacklash (MSL 4.0; useHeatPort = false)";
  explicit ElastoBacklash(ComponentContext& ctx) : Component(ctx) {
    const Expr c = DeclareParameter("c", 1e5, "N*m/rad", "spring constant (c > 0 required)", model::Positive());
    const Expr d = DeclareParameter("d", 0.0, "N*m*s/rad", "damping constant", model::NonNegative());
    const Expr b = DeclareParameter("b", 0.0, "rad", "total backlash", model::NonNegative());
    const Expr phi_rel0 = DeclareParameter("phi_rel0", 0.0, "rad", "unstretched spring angle");
    const auto& fa = DeclarePort("flange_a", Domain::kRotational);
    const auto& fb = DeclarePort("flange_b", Domain::kRotational);
    const Expr phi_rel = DeclareVariable("phi_rel", "rad", "relative rotation angle (flange_b.phi - flange_a.phi)");
    const Expr w_rel = DeclareVariable("w_rel", "rad/s", "relative angular speed (der(phi_rel))");
    const Expr tau = DeclareVariable("tau", "N*m", "torque between the flanges (flange_b.tau)", {.output = true});
    const Expr phi_diff = DeclareVariable("phi_diff", "rad", "phi_rel - phi_rel0");
    const Expr tau_c = DeclareVariable("tau_c", "N*m", "spring torque");
    const Expr tau_d = DeclareVariable("tau_d", "N*m", "damper torque");
    const Expr lossPower = DeclareVariable("lossPower", "W", "power dissipated by the damper (>= 0)");
    AddEquation(phi_rel == fb.across - fa.across);
    AddEquation(w_rel == sym::der(phi_rel));
    AddEquation(fb.through == tau);
    AddEquation(fa.through == -tau);
    AddEquation(phi_diff == phi_rel - phi_rel0);

    // A minimum backlash, so that b = 0 does not produce an endless chain of state events.
    const double bEps = 1e-10;
    const Expr bMax = b / 2.0;
    const Expr bMin = -bMax;
    const Expr no_gap = sym::abs(b) <= bEps;  // parameters only: no event
    const Expr above = phi_diff > bMax;       // contact in the positive direction (a state event)
    const Expr below = phi_diff < bMin;       // contact in the negative direction
    const Expr initial = sym().Initial();
    // During initialization a strictly rising characteristic (linear, c/3, inside 1.5*bMin..1.5*bMax)
    // keeps the system invertible; its relations need no events, initialization has none.
    const Expr tau_c_init = sym::NoEvent(sym::IfThenElse(
        phi_diff > 1.5 * bMax, c * (phi_diff - bMax),
        sym::IfThenElse(phi_diff < 1.5 * bMin, c * (phi_diff - bMin), (c / 3.0) * phi_diff)));
    const Expr tau_c_run = sym::IfThenElse(
        no_gap, c * phi_diff,
        sym::IfThenElse(above, c * (phi_diff - bMax), sym::IfThenElse(below, c * (phi_diff - bMin), 0.0)));
    AddEquation(tau_c == sym::IfThenElse(initial, tau_c_init, tau_c_run));
    AddEquation(tau_d == d * w_rel);
    // Pushing contact: the damping torque counts at most as much as the spring torque; a contact
    // that would pull (tau_c + tau_d of the wrong sign) carries nothing.
    const Expr push_pos = sym::NoEvent(sym::IfThenElse(tau_c + tau_d <= 0.0, 0.0, tau_c + sym::min(tau_c, tau_d)));
    const Expr push_neg = sym::NoEvent(sym::IfThenElse(tau_c + tau_d >= 0.0, 0.0, tau_c + sym::max(tau_c, tau_d)));
    const Expr tau_run =
        sym::IfThenElse(no_gap, tau_c + tau_d, sym::IfThenElse(above, push_pos, sym::IfThenElse(below, push_neg, 0.0)));
    AddEquation(tau == sym::IfThenElse(initial, tau_c + tau_d, tau_run));
    const Expr loss_pos = sym::NoEvent(sym::IfThenElse(tau_c + tau_d <= 0.0, 0.0, sym::min(tau_c, tau_d) * w_rel));
    const Expr loss_neg = sym::NoEvent(sym::IfThenElse(tau_c + tau_d >= 0.0, 0.0, sym::max(tau_c, tau_d) * w_rel));
    const Expr loss_run = sym::IfThenElse(
        no_gap, tau_d * w_rel, sym::IfThenElse(above, loss_pos, sym::IfThenElse(below, loss_neg, 0.0)));
    AddEquation(lossPower == sym::IfThenElse(initial, tau_d * w_rel, loss_run));
  }
};

}  // namespace

void RegisterRotationalBacklash(model::Registry& r) { r.Add<ElastoBacklash>(); }

}  // namespace netdae::components
