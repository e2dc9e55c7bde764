// components/hydraulic/actuators.cc: the double-acting cylinder (compressible chambers, friction,
// smooth end stops; ASV eqs 4 to 6) and the gas-charged accumulator.
#include <cmath>

#include "components/hydraulic/fluid.h"
#include "components/hydraulic/parts.h"

namespace netdae::components {

namespace {

using hydraulic::HydraulicComponent;
using model::ComponentContext;
using model::Domain;
using sym::Expr;

// Penetration e of an end stop, softened over s_tr: g(e) = e^2/(e + s_tr) for e > 0 (0 otherwise),
// which is C1 at contact and tends to e - s_tr deep in, so the stop force k*g(e) has no kink and no
// event. h(e) = e/(e + s_tr) fades the stop damping in with penetration (Hunt-Crossley-like), so the
// damper does not jerk at first contact.
Expr StopSpring(const Expr& e, const Expr& s_tr) {
  const Expr pen = sym::max(e, 0.0);
  return pen * pen / (pen + s_tr);
}
Expr StopFade(const Expr& e, const Expr& s_tr) {
  const Expr pen = sym::max(e, 0.0);
  return pen / (pen + s_tr);
}

class DoubleActingCylinder final : public HydraulicComponent {
 public:
  static constexpr std::string_view kType = "hydraulic.DoubleActingCylinder";
  static constexpr std::string_view kDoc =
      "Double-acting cylinder: chamber A (port_A, piston area A_A) pushes the rod out, chamber B (port_B, annulus "
      "A_B) pulls it in; compressible chambers of volume V0 + A*x, internal leakage, viscous and Coulomb friction, "
      "and stiff smooth end stops at x = 0 and x = stroke. flange_a is the cylinder case, flange_b the rod; "
      "x = flange_b.s - flange_a.s. Set A_B = A_A for a symmetric (through-rod) cylinder.";
  static constexpr std::string_view kEquations =
      "x = flange_b.s - flange_a.s; v = der(x); V_A = V0_A + A_A*x; V_B = V0_B + A_B*(stroke - x); "
      "(V_A/beta)*der(p_A) = port_A.q - A_A*v - C_il*(p_A - p_B); "
      "(V_B/beta)*der(p_B) = port_B.q + A_B*v + C_il*(p_A - p_B); "
      "F_stop = k_stop*(g(-x) - g(x - stroke)) - d_stop*v*(h(-x) + h(x - stroke)), g(e) = max(e,0)^2/(max(e,0) + "
      "s_tr), h(e) = max(e,0)/(max(e,0) + s_tr); F = p_A*A_A - p_B*A_B - b*v - F_c*tanh(v/v_eps) + F_stop; "
      "flange_b.f = -F; flange_a.f = F";
  static constexpr std::string_view kSource =
      "ASV paper eqs 4 and 5 (flow balance with V(x) = V0 + A_x*x and leakage C_l), eq 6 (F = A_x*p_L - b_l*x' - "
      "F_f, with the missing sgn(x') regularized by tanh, MODELS.md A2); MODELS.md part C (HydraulicCylinder)";
  explicit DoubleActingCylinder(ComponentContext& ctx) : HydraulicComponent(ctx) {
    const Expr A_A = DeclareParameter("A_A", 2e-3, "m^2", "piston area of chamber A", model::Positive());
    const Expr A_B = DeclareParameter("A_B", 2e-3, "m^2", "annulus area of chamber B", model::Positive());
    const Expr stroke = DeclareParameter("stroke", 0.33, "m", "stroke (x from 0 to stroke)", model::Positive());
    const Expr V0_A = DeclareParameter("V0_A", 5e-4, "m^3", "dead volume of chamber A at x = 0 (with its lines)",
                                       model::Positive());
    const Expr V0_B = DeclareParameter("V0_B", 5e-4, "m^3", "dead volume of chamber B at x = stroke (with its lines)",
                                       model::Positive());
    const Expr beta = DeclareBulkModulus();
    const Expr C_il = DeclareParameter("C_il", 0.0, "m^3/(s*Pa)", "internal leakage coefficient from A to B",
                                       model::NonNegative());
    const Expr b = DeclareParameter("b", 0.0, "N*s/m", "viscous friction coefficient", model::NonNegative());
    const Expr F_c = DeclareParameter("F_c", 0.0, "N", "Coulomb friction force", model::NonNegative());
    const Expr v_eps = DeclareParameter("v_eps", 1e-3, "m/s", "speed over which the Coulomb friction builds up (tanh)",
                                        model::Positive());
    const Expr k_stop = DeclareParameter("k_stop", 1e9, "N/m", "stiffness of the end stops", model::Positive());
    const Expr d_stop = DeclareParameter("d_stop", 1e6, "N*s/m", "damping of the end stops", model::NonNegative());
    const Expr s_tr = DeclareParameter("s_tr", 1e-4, "m", "penetration over which the end-stop force is softened",
                                       model::Positive());
    const auto& A = DeclarePort("port_A", Domain::kHydraulic, "chamber A (pushes the rod out)");
    const auto& B = DeclarePort("port_B", Domain::kHydraulic, "chamber B (pulls the rod in)");
    const auto& case_flange = DeclarePort("flange_a", Domain::kTranslational, "cylinder case");
    const auto& rod = DeclarePort("flange_b", Domain::kTranslational, "rod");
    const Expr x = DeclareVariable("x", "m", "piston position (0 at the A end)", {.start = 0.0, .output = true});
    const Expr v = DeclareVariable("v", "m/s", "piston speed", {.start = 0.0});
    const Expr p_A = DeclareVariable("p_A", "Pa", "pressure in chamber A", {.start = 0.0, .nominal = 1e6, .output = true});
    const Expr p_B = DeclareVariable("p_B", "Pa", "pressure in chamber B", {.start = 0.0, .nominal = 1e6, .output = true});
    const Expr V_A = DeclareVariable("V_A", "m^3", "volume of chamber A", {.nominal = 1e-3});
    const Expr V_B = DeclareVariable("V_B", "m^3", "volume of chamber B", {.nominal = 1e-3});
    const Expr F_stop = DeclareVariable("F_stop", "N", "end-stop force on the rod (outward positive)", {.nominal = 1e4});
    const Expr F = DeclareVariable("F", "N", "force of the rod on its load (outward positive)",
                                   {.nominal = 1e4, .output = true});
    AddEquation(x == rod.across - case_flange.across);
    AddEquation(v == sym::der(x));
    AddEquation(p_A == A.across);
    AddEquation(p_B == B.across);
    AddEquation(V_A == V0_A + A_A * x);
    AddEquation(V_B == V0_B + A_B * (stroke - x));
    AddEquation(V_A / beta * sym::der(p_A) == A.through - A_A * v - C_il * (p_A - p_B));
    AddEquation(V_B / beta * sym::der(p_B) == B.through + A_B * v + C_il * (p_A - p_B));
    AddEquation(F_stop == k_stop * (StopSpring(-x, s_tr) - StopSpring(x - stroke, s_tr)) -
                              d_stop * v * (StopFade(-x, s_tr) + StopFade(x - stroke, s_tr)));
    AddEquation(F == p_A * A_A - p_B * A_B - b * v - F_c * sym::tanh(v / v_eps) + F_stop);
    AddEquation(rod.through == -F);
    AddEquation(case_flange.through == F);
  }
};

class Accumulator final : public HydraulicComponent {
 public:
  static constexpr std::string_view kType = "hydraulic.Accumulator";
  static constexpr std::string_view kDoc =
      "Gas-charged accumulator: polytropic gas of volume V0 at precharge p_pre, compressed by the stored oil V. "
      "Below the precharge it holds no oil; the port then sees the dead volume V_dead of oil (a stiff but "
      "continuous characteristic, no event).";
  static constexpr std::string_view kEquations =
      "der(V) = port.q; V_gas = V0 - max(V, 0); p = port.p = (p_pre + p_atm)*(V0/V_gas)^kappa - p_atm + "
      "(beta/V_dead)*min(V, 0)";
  static constexpr std::string_view kSource =
      "MODELS.md part C (Accumulator: V0, p_pre, kappa); polytropic gas law p*V^kappa = constant (absolute pressure)";
  explicit Accumulator(ComponentContext& ctx) : HydraulicComponent(ctx) {
    const Expr V0 = DeclareParameter("V0", 1e-3, "m^3", "gas volume at the precharge pressure (capacity)",
                                     model::Positive());
    const Expr p_pre = DeclareParameter("p_pre", 5e6, "Pa", "precharge pressure (gauge)", model::NonNegative());
    const Expr kappa = DeclareParameter("kappa", 1.4, "1", "polytropic exponent (1 isothermal, 1.4 adiabatic)",
                                        model::Between(1.0, 1.7));
    const Expr p_atm = DeclareParameter("p_atm", 101325.0, "Pa", "ambient pressure (gauge to absolute)",
                                        model::Positive());
    const Expr V_dead = DeclareParameter("V_dead", 1e-5, "m^3", "oil dead volume at the port", model::Positive());
    const Expr beta = DeclareBulkModulus();
    const auto& port = DeclarePort("port", Domain::kHydraulic);
    const Expr V = DeclareVariable("V", "m^3", "stored oil volume", {.start = 0.0, .nominal = 1e-3, .output = true});
    const Expr V_gas = DeclareVariable("V_gas", "m^3", "gas volume", {.nominal = 1e-3});
    const Expr p = DeclareVariable("p", "Pa", "pressure at the port", {.nominal = 1e6, .output = true});
    AddEquation(sym::der(V) == port.through);
    AddEquation(V_gas == V0 - sym::max(V, 0.0));
    AddEquation(p == (p_pre + p_atm) * sym::pow(V0 / V_gas, kappa) - p_atm + beta / V_dead * sym::min(V, 0.0));
    AddEquation(p == port.across);
  }
};

}  // namespace

void RegisterHydraulicActuators(model::Registry& r) {
  r.Add<DoubleActingCylinder>();
  r.Add<Accumulator>();
}

}  // namespace netdae::components
