// components/signal/gait.cc: the per-leg gait and load generator of a walking machine (MODELS.md A1
// "gait/load generator", A2 "Gait", A4 "transfer references"): a periodic phase with events at the wrap
// and at lift-off, support/transfer references for the drive (x) and lift (z) actuators, the ground
// forces of the tripod load distribution and the matching load-pressure references.
#include <numbers>

#include "components/signal/parts.h"

namespace netdae::components {

namespace {

using model::Component;
using model::ComponentContext;
using model::Domain;
using sym::Expr;

class LegGait final : public Component {
 public:
  static constexpr std::string_view kType = "signal.LegGait";
  static constexpr std::string_view kDoc =
      "Gait and load generator for one leg of a walking machine. The cycle frequency is f_c = v_M*beta_d/R_l; "
      "the leg's phase u runs from 0 to 1 once per cycle (u = phase at t = 0), support for u < beta_d, transfer "
      "after. Support: the drive actuator follows the body, x_ref = x_front - (R_l/gamma_x)*sigma with sigma = "
      "u/beta_d the support fraction, and the lift actuator holds z_support; transfer: a quintic x profile back to "
      "x_front and a raised-cosine lift of the foot by h_step. Ground forces on the foot in support: F_z = F0 + "
      "F1*sigma (the tripod distribution: middle leg W/2, front (W/2)*sigma, rear (W/2)*(1 - sigma)) and F_x = "
      "grade*F_z; in transfer both are 0. Load-pressure references p_ref = (a6 - gamma*F)/A for each axis "
      "in support (the actuator balances the ground force gamma*F reflected to it and the leg weight a6_z), "
      "0 in transfer. Events at lift-off and at the cycle wrap.";
  static constexpr std::string_view kEquations =
      "f_c = v_M*beta_d/R_l; when f_c*time + phase - n >= 1 then n := pre(n) + 1; u = f_c*time + phase - n; "
      "support = (u < beta_d); sigma = u/beta_d; tau = (u - beta_d)/(1 - beta_d); S = R_l/gamma_x; "
      "x_ref = support ? x_front - S*sigma : x_front - S + S*(10*tau^3 - 15*tau^4 + 6*tau^5); "
      "vx_ref = support ? -S*f_c/beta_d : S*30*tau^2*(1 - tau)^2*f_c/(1 - beta_d); "
      "z_ref = z_support + (support ? 0 : (h_step/gamma_z)*(1 - cos(2*pi*tau))/2); "
      "vz_ref = support ? 0 : (h_step/gamma_z)*pi*sin(2*pi*tau)*f_c/(1 - beta_d); "
      "F_z = support*(F0 + F1*sigma); F_x = grade*F_z; px_ref = -support*gamma_x*F_x/A_x; "
      "pz_ref = support*(a6_z - gamma_z*F_z)/A_z";
  static constexpr std::string_view kSource =
      "ASV paper section 3 (tripod gait, duty factor beta_d, stroke R_l, f_c = v_M*beta_d/R_l; x_F = gamma_x*x, "
      "z_F = gamma_z*z; middle leg half the weight, front and rear varying linearly); MODELS.md A1 (gait/load "
      "generator outputs), A2 Gait and eqs 1 and 7 (ground forces by virtual work, p_Ld in support, 0 in "
      "transfer), A4 (quintic x profile, raised-cosine lift)";
  explicit LegGait(ComponentContext& ctx) : Component(ctx) {
    const Expr v_M = DeclareParameter("v_M", 1.097, "m/s", "body speed (0: standing)", model::NonNegative());
    const Expr R_l = DeclareParameter("R_l", 1.646, "m", "stroke of the foot in support (step length)",
                                      model::Positive());
    const Expr beta_d = DeclareParameter("beta_d", 0.5, "1", "duty factor: support fraction of the cycle",
                                         {.lo = 0, .hi = 1, .lo_open = true, .hi_open = true});
    const Expr phase = DeclareParameter("phase", 0.0, "1", "phase of the leg at t = 0 (0: touch-down)",
                                        {.lo = 0, .hi = 1, .hi_open = true});
    const Expr gamma_x = DeclareParameter("gamma_x", 5.0, "1", "foot to drive-actuator ratio x_F/x",
                                          model::Positive());
    const Expr gamma_z = DeclareParameter("gamma_z", -4.0, "1", "foot to lift-actuator ratio z_F/z (z_F up)");
    const Expr x_front = DeclareParameter("x_front", 0.35, "m", "drive actuator position at touch-down");
    const Expr z_support = DeclareParameter("z_support", 0.15, "m", "lift actuator position in support");
    const Expr h_step = DeclareParameter("h_step", 0.30, "m", "foot lift in transfer", model::NonNegative());
    const Expr F0 = DeclareParameter("F0", 5560.0, "N", "vertical ground force at touch-down");
    const Expr F1 = DeclareParameter("F1", 0.0, "N", "change of the vertical ground force over the support");
    const Expr grade = DeclareParameter("grade", 0.0, "1", "horizontal over vertical ground force (0.6: 60 % grade)");
    const Expr A_x = DeclareParameter("A_x", 2.0e-3, "m^2", "drive actuator area", model::Positive());
    const Expr A_z = DeclareParameter("A_z", 3.0e-3, "m^2", "lift actuator area", model::Positive());
    const Expr a6_z = DeclareParameter("a6_z", 1180.0, "N", "reflected leg weight on the lift actuator (a62)");

    const Expr n = DeclareVariable("n", "1", "completed cycles", {.start = 0.0, .discrete = true});
    const Expr f_c = DeclareVariable("f_c", "Hz", "cycle frequency");
    const Expr u = DeclareVariable("u", "1", "phase in the cycle, 0 to 1", {.output = true});
    const auto& support = DeclarePort("support", Domain::kRealOutput, "1 in support, 0 in transfer");
    const auto& x_ref = DeclarePort("x_ref", Domain::kRealOutput, "drive actuator position reference [m]");
    const auto& vx_ref = DeclarePort("vx_ref", Domain::kRealOutput, "drive actuator velocity reference [m/s]");
    const auto& z_ref = DeclarePort("z_ref", Domain::kRealOutput, "lift actuator position reference [m]");
    const auto& vz_ref = DeclarePort("vz_ref", Domain::kRealOutput, "lift actuator velocity reference [m/s]");
    const auto& F_x = DeclarePort("F_x", Domain::kRealOutput, "horizontal ground force on the foot [N]");
    const auto& F_z = DeclarePort("F_z", Domain::kRealOutput, "vertical ground force on the foot [N]");
    const auto& px_ref = DeclarePort("px_ref", Domain::kRealOutput, "drive load-pressure reference [Pa]");
    const auto& pz_ref = DeclarePort("pz_ref", Domain::kRealOutput, "lift load-pressure reference [Pa]");
    const auto& cycles = DeclarePort("cycles", Domain::kRealOutput, "completed cycles");

    AddEquation(f_c == v_M * beta_d / R_l);
    const Expr raw = f_c * time() + phase - n;
    AddWhen(raw >= 1.0, {{n, n + 1.0}}, {}, "when f_c*time + phase - n >= 1 then n := pre(n) + 1");
    AddEquation(u == raw);
    AddEquation(cycles.across == n);
    const Expr in_support = u < beta_d;
    const Expr s = sym::IfThenElse(in_support, 1.0, 0.0);
    AddEquation(support.across == s);

    const Expr sigma = u / beta_d;
    const Expr tau = (u - beta_d) / (1.0 - beta_d);
    const Expr dtau = f_c / (1.0 - beta_d);
    const Expr S = R_l / gamma_x;
    const Expr quintic = tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau);
    const Expr dquintic = 30.0 * tau * tau * (1.0 - tau) * (1.0 - tau);
    AddEquation(x_ref.across == sym::IfThenElse(in_support, x_front - S * sigma, x_front - S + S * quintic));
    AddEquation(vx_ref.across == sym::IfThenElse(in_support, -S * f_c / beta_d, S * dquintic * dtau));
    const Expr dz = h_step / gamma_z;
    const Expr two_pi_tau = 2.0 * std::numbers::pi * tau;
    AddEquation(z_ref.across == z_support + sym::IfThenElse(in_support, 0.0, dz * (1.0 - sym::cos(two_pi_tau)) / 2.0));
    AddEquation(vz_ref.across == sym::IfThenElse(in_support, 0.0, dz * std::numbers::pi * sym::sin(two_pi_tau) * dtau));
    const Expr Fz = s * (F0 + F1 * sigma);
    AddEquation(F_z.across == Fz);
    AddEquation(F_x.across == grade * Fz);
    AddEquation(px_ref.across == -s * gamma_x * grade * Fz / A_x);
    AddEquation(pz_ref.across == s * (a6_z - gamma_z * Fz) / A_z);
  }
};

}  // namespace

void RegisterSignalGait(model::Registry& r) { r.Add<LegGait>(); }

}  // namespace netdae::components
