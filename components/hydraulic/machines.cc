// components/hydraulic/machines.cc: hydrostatic machines with a rotational shaft flange
// (FixedDisplacementPump, HydraulicMotor, VariableDisplacementPump, LoadSensingPump). Losses are the
// ASV paper's: laminar leakage C_l*dp across the machine, Coulomb friction T_f (tanh-regularized, eq 8)
// and an optional viscous term, so shaft power = hydraulic power + leakage loss + friction loss.
#include <cmath>
#include <string>

#include "components/hydraulic/fluid.h"
#include "components/hydraulic/parts.h"

namespace netdae::components {

namespace {

using hydraulic::Clamp;
using hydraulic::HydraulicComponent;
using model::ComponentContext;
using model::Domain;
using sym::Expr;

// A four-quadrant displacement machine between port_a and port_b: q (port_a to port_b) = D*w -
// C_l*(p_b - p_a), shaft torque tau = D*(p_b - p_a) + friction. A pump and a motor are the same
// equations; they differ only in which port is the nominal high-pressure side.
class DisplacementMachine : public HydraulicComponent {
 protected:
  explicit DisplacementMachine(ComponentContext& ctx) : HydraulicComponent(ctx) {
    flange_ = &DeclarePort("flange", Domain::kRotational, "shaft (torque positive into the machine)");
    a_ = &DeclarePort("port_a", Domain::kHydraulic);
    b_ = &DeclarePort("port_b", Domain::kHydraulic);
    C_l_ = DeclareParameter("C_l", 0.0, "m^3/(s*Pa)", "laminar leakage coefficient from port_b to port_a",
                            model::NonNegative());
    T_f_ = DeclareParameter("T_f", 0.0, "N*m", "Coulomb friction torque", model::NonNegative());
    w_eps_ = DeclareParameter("w_eps", 1.0, "rad/s", "speed over which the Coulomb friction builds up (tanh)",
                              model::Positive());
    b_visc_ = DeclareParameter("b", 0.0, "N*m*s/rad", "viscous friction coefficient", model::NonNegative());
    w_ = DeclareVariable("w", "rad/s", "shaft speed", {.nominal = 100.0, .output = true});
    q_ = DeclareVariable("q", "m^3/s", "volume flow from port_a to port_b", {.nominal = 1e-4, .output = true});
    tau_ = DeclareVariable("tau", "N*m", "shaft torque into the machine", {.nominal = 100.0, .output = true});
    AddEquation(w_ == sym::der(flange_->across));
    AddEquation(a_->through == q_);
    AddEquation(b_->through == -q_);
    AddEquation(flange_->through == tau_);
  }
  // D: displacement per radian (may be a swashplate expression).
  void AddMachineEquations(const Expr& D) {
    const Expr rise = b_->across - a_->across;
    AddEquation(q_ == D * w_ - C_l_ * rise);
    AddEquation(tau_ == D * rise + T_f_ * sym::tanh(w_ / w_eps_) + b_visc_ * w_);
  }
  const model::Port* flange_;
  const model::Port* a_;
  const model::Port* b_;
  Expr C_l_, T_f_, w_eps_, b_visc_, w_, q_, tau_;
};

constexpr std::string_view kMachineEquations =
    "w = der(flange.phi); dp = port_b.p - port_a.p; q = D*w - C_l*dp; port_a.q = q; port_b.q = -q; "
    "tau = flange.tau = D*dp + T_f*tanh(w/w_eps) + b*w";

class FixedDisplacementPump final : public DisplacementMachine {
 public:
  static constexpr std::string_view kType = "hydraulic.FixedDisplacementPump";
  static constexpr std::string_view kDoc =
      "Fixed-displacement pump: draws from port_a (suction) and delivers D*w out of port_b (pressure side); "
      "four-quadrant, so it motors when the pressure drives it.";
  static constexpr std::string_view kEquations = kMachineEquations;
  static constexpr std::string_view kSource =
      "ASV paper eqs 3 and 8 with a fixed displacement (q = D*w, T = D*dp + T_f*sgn(w)); MODELS.md part C";
  explicit FixedDisplacementPump(ComponentContext& ctx) : DisplacementMachine(ctx) {
    const Expr D = DeclareParameter("D", 3.18e-6, "m^3/rad", "displacement per radian (per revolution / 2*pi)",
                                    model::Positive());
    const Expr dp = DeclareVariable("dp", "Pa", "pressure rise port_b.p - port_a.p", {.nominal = 1e6});
    AddEquation(dp == b_->across - a_->across);
    AddMachineEquations(D);
  }
};

class HydraulicMotor final : public DisplacementMachine {
 public:
  static constexpr std::string_view kType = "hydraulic.HydraulicMotor";
  static constexpr std::string_view kDoc =
      "Fixed-displacement motor: oil from port_a (inlet) to port_b (outlet) turns the shaft at q/D; the "
      "pressure drop gives D*dp of output torque less friction. The same machine equations as the pump.";
  static constexpr std::string_view kEquations =
      "w = der(flange.phi); dp = port_a.p - port_b.p; q = D*w + C_l*dp; port_a.q = q; port_b.q = -q; "
      "tau = flange.tau = -D*dp + T_f*tanh(w/w_eps) + b*w (the shaft delivers -tau)";
  static constexpr std::string_view kSource = "ASV paper eqs 3 and 8 read as a motor; MODELS.md part C";
  explicit HydraulicMotor(ComponentContext& ctx) : DisplacementMachine(ctx) {
    const Expr D = DeclareParameter("D", 3.18e-6, "m^3/rad", "displacement per radian (per revolution / 2*pi)",
                                    model::Positive());
    const Expr dp = DeclareVariable("dp", "Pa", "pressure drop port_a.p - port_b.p", {.nominal = 1e6});
    AddEquation(dp == a_->across - b_->across);
    AddMachineEquations(D);
  }
};

class VariableDisplacementPump final : public DisplacementMachine {
 public:
  static constexpr std::string_view kType = "hydraulic.VariableDisplacementPump";
  static constexpr std::string_view kDoc =
      "Over-centre variable-displacement pump: displacement K_pm*phi from the swashplate angle input phi "
      "(limited to +-phi_max); flow leaves through port_b for w*phi > 0.";
  static constexpr std::string_view kEquations =
      "phi_s = clamp(phi, -phi_max, phi_max); D = K_pm*phi_s; w = der(flange.phi); dp = port_b.p - port_a.p; "
      "q = K_pm*w*phi_s - C_l*dp (eq 3 with leakage); port_a.q = q; port_b.q = -q; "
      "tau = flange.tau = K_pm*phi_s*dp + T_f*tanh(w/w_eps) + b*w (eq 8)";
  static constexpr std::string_view kSource =
      "ASV paper eq 3 (q = K_pm*w_p*phi), eq 8 (T = K_pm*phi*dp + T_f, sgn regularized by tanh); MODELS.md part "
      "C (VariableDisplacementPump)";
  explicit VariableDisplacementPump(ComponentContext& ctx) : DisplacementMachine(ctx) {
    const Expr K_pm = DeclareParameter("K_pm", 1.06e-5, "m^3/rad^2",
                                       "pump gain: displacement per radian of shaft per radian of swashplate",
                                       model::Positive());
    const Expr phi_max = DeclareParameter("phi_max", 0.3, "rad", "largest swashplate angle", model::Positive());
    const auto& phi = DeclarePort("phi", Domain::kRealInput, "swashplate angle [rad]");
    const Expr D = DeclareVariable("D", "m^3/rad", "displacement per radian", {.nominal = 1e-6, .output = true});
    const Expr dp = DeclareVariable("dp", "Pa", "pressure rise port_b.p - port_a.p", {.nominal = 1e6});
    AddEquation(D == K_pm * Clamp(phi.across, -phi_max, phi_max));
    AddEquation(dp == b_->across - a_->across);
    AddMachineEquations(D);
  }
};

// MODELS.md part C: tau_sw*der(eps) = clamp(eps + K*(p_LS + dp_m - p_P)) - eps, with a cut-off
// override: the compensator follows the smaller of the margin error and the cut-off error, so the
// pump de-strokes when p_P reaches p_cut whatever the load sensing asks.
class LoadSensingPump final : public HydraulicComponent {
 public:
  static constexpr std::string_view kType = "hydraulic.LoadSensingPump";
  static constexpr std::string_view kDoc =
      "Load-sensing variable pump (port_P pressure, port_T suction): holds port_P a margin dp_margin above the "
      "highest of its nLS load-sensing ports (a max-select; the sensing ports take no flow), with a "
      "pressure-limiting compensator that de-strokes it at p_cut.";
  static constexpr std::string_view kEquations =
      "p_LS = max(port_LS1.p, ..., port_LSn.p); port_LSk.q = 0; e = min(p_LS + dp_margin - port_P.p, p_cut - "
      "port_P.p); tau_sw*der(eps) = clamp(eps + K*e, 0, 1) - eps; dp = port_P.p - port_T.p; w = der(flange.phi); "
      "q = eps*D_max*w - C_l*dp; port_T.q = q; port_P.q = -q; tau = flange.tau = eps*D_max*dp + "
      "T_f*tanh(w/w_eps) + b*w";
  static constexpr std::string_view kSource =
      "MODELS.md part C (LoadSensingPump) and B4 (margin 2.0 MPa, cut-off 27.5 MPa, swash tau 0.05 s); torque "
      "and leakage as ASV paper eq 8";
  explicit LoadSensingPump(ComponentContext& ctx) : HydraulicComponent(ctx) {
    const double n_value = GetNumber("nLS", 1, "number of load-sensing ports port_LS1..port_LSn (>= 1)");
    if (!(n_value >= 1.0) || n_value != std::floor(n_value) || n_value > 1000) Fail("nLS", "must be a whole number >= 1");
    const int n = static_cast<int>(n_value);
    const Expr D_max = DeclareParameter("D_max", 2.31e-5, "m^3/rad", "largest displacement per radian",
                                        model::Positive());
    const Expr dp_margin = DeclareParameter("dp_margin", 2e6, "Pa", "margin over the highest load pressure",
                                            model::NonNegative());
    const Expr p_cut = DeclareParameter("p_cut", 27.5e6, "Pa", "cut-off (pressure-limiting) pressure",
                                        model::Positive());
    const Expr tau_sw = DeclareParameter("tau_sw", 0.05, "s", "time constant of the swashplate", model::Positive());
    const Expr K = DeclareParameter("K", 1e-6, "1/Pa", "compensator gain: stroke fraction per pascal of error",
                                    model::Positive());
    const Expr C_l = DeclareParameter("C_l", 0.0, "m^3/(s*Pa)", "laminar leakage coefficient", model::NonNegative());
    const Expr T_f = DeclareParameter("T_f", 0.0, "N*m", "Coulomb friction torque", model::NonNegative());
    const Expr w_eps = DeclareParameter("w_eps", 1.0, "rad/s", "speed over which the Coulomb friction builds up",
                                        model::Positive());
    const Expr b = DeclareParameter("b", 0.0, "N*m*s/rad", "viscous friction coefficient", model::NonNegative());
    const auto& flange = DeclarePort("flange", Domain::kRotational, "shaft (torque positive into the pump)");
    const auto& P = DeclarePort("port_P", Domain::kHydraulic);
    const auto& T = DeclarePort("port_T", Domain::kHydraulic);
    Expr p_max;
    for (int k = 1; k <= n; ++k) {
      const auto& ls = DeclarePort("port_LS" + std::to_string(k), Domain::kHydraulic, "load-sensing line (no flow)");
      AddEquation(ls.through == 0.0);
      p_max = k == 1 ? ls.across : sym::max(p_max, ls.across);
    }
    const Expr p_LS = DeclareVariable("p_LS", "Pa", "highest load-sensing pressure", {.nominal = 1e6, .output = true});
    const Expr eps = DeclareVariable("eps", "1", "displacement fraction (0 to 1)", {.start = 0.0, .output = true});
    const Expr w = DeclareVariable("w", "rad/s", "shaft speed", {.nominal = 100.0});
    const Expr dp = DeclareVariable("dp", "Pa", "pressure rise port_P.p - port_T.p", {.nominal = 1e6});
    const Expr q = DeclareVariable("q", "m^3/s", "delivered volume flow", {.nominal = 1e-3, .output = true});
    const Expr tau = DeclareVariable("tau", "N*m", "shaft torque into the pump", {.nominal = 100.0, .output = true});
    AddEquation(p_LS == p_max);
    const Expr e = sym::min(p_LS + dp_margin - P.across, p_cut - P.across);
    AddEquation(tau_sw * sym::der(eps) == Clamp(eps + K * e, 0.0, 1.0) - eps);
    AddEquation(dp == P.across - T.across);
    AddEquation(w == sym::der(flange.across));
    AddEquation(q == eps * D_max * w - C_l * dp);
    AddEquation(T.through == q);
    AddEquation(P.through == -q);
    AddEquation(tau == eps * D_max * dp + T_f * sym::tanh(w / w_eps) + b * w);
    AddEquation(flange.through == tau);
  }
};

}  // namespace

void RegisterHydraulicMachines(model::Registry& r) {
  r.Add<FixedDisplacementPump>();
  r.Add<HydraulicMotor>();
  r.Add<VariableDisplacementPump>();
  r.Add<LoadSensingPump>();
}

}  // namespace netdae::components
