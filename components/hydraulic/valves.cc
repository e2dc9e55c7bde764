// components/hydraulic/valves.cc: orifices and valves (Orifice, VariableOrifice, CheckValve,
// ReliefValve, Servovalve). Flow q is from port_a to port_b (port_a.q = q, port_b.q = -q); every
// characteristic is smooth in the pressure drop, so no valve generates events.
#include <cmath>

#include "components/hydraulic/fluid.h"
#include "components/hydraulic/parts.h"

namespace netdae::components {

namespace {

using hydraulic::Clamp;
using hydraulic::HydraulicComponent;
using hydraulic::RegularizedRoot;
using hydraulic::SmoothStep;
using model::ComponentContext;
using model::Domain;
using sym::Expr;

// Two ports, flow from a to b, and dp = port_a.p - port_b.p.
class TwoPortValve : public HydraulicComponent {
 protected:
  explicit TwoPortValve(ComponentContext& ctx) : HydraulicComponent(ctx) {
    a_ = &DeclarePort("port_a", Domain::kHydraulic);
    b_ = &DeclarePort("port_b", Domain::kHydraulic);
    dp_ = DeclareVariable("dp", "Pa", "pressure drop port_a.p - port_b.p", {.nominal = 1e6});
    q_ = DeclareVariable("q", "m^3/s", "volume flow from port_a to port_b", {.nominal = 1e-4, .output = true});
    AddEquation(dp_ == a_->across - b_->across);
    AddEquation(a_->through == q_);
    AddEquation(b_->through == -q_);
  }
  const model::Port* a_;
  const model::Port* b_;
  Expr dp_, q_;
};

class Orifice final : public TwoPortValve {
 public:
  static constexpr std::string_view kType = "hydraulic.Orifice";
  static constexpr std::string_view kDoc =
      "Sharp-edged fixed orifice: turbulent square-root law, laminar (linear) for |dp| below about dp_tr.";
  static constexpr std::string_view kEquations =
      "q = Cd*A*sqrt(2/rho)*dp/(dp^2 + dp_tr^2)^(1/4)  (-> Cd*A*sqrt(2*|dp|/rho)*sign(dp) for |dp| >> dp_tr)";
  static constexpr std::string_view kSource =
      "MODELS.md part C (Orifice: q = Cd*A*sqrt(2|dp|/rho)*sgn(dp), laminar near 0); textbook orifice equation";
  explicit Orifice(ComponentContext& ctx) : TwoPortValve(ctx) {
    const Expr Cd = DeclareParameter("Cd", 0.7, "1", "discharge coefficient", model::Positive());
    const Expr A = DeclareParameter("A", 1e-5, "m^2", "orifice area", model::NonNegative());
    const Expr rho = DeclareDensity();
    const Expr dp_tr = DeclareTransitionPressure();
    AddEquation(q_ == Cd * A * sym::sqrt(2.0 / rho) * RegularizedRoot(dp_, dp_tr));
  }
};

class VariableOrifice final : public TwoPortValve {
 public:
  static constexpr std::string_view kType = "hydraulic.VariableOrifice";
  static constexpr std::string_view kDoc =
      "Orifice whose area comes from the input A (negative values are taken as closed), plus a laminar leak.";
  static constexpr std::string_view kEquations =
      "q = Cd*max(A, 0)*sqrt(2/rho)*dp/(dp^2 + dp_tr^2)^(1/4) + G_leak*dp";
  static constexpr std::string_view kSource = "MODELS.md part C (Orifice with optional S area)";
  explicit VariableOrifice(ComponentContext& ctx) : TwoPortValve(ctx) {
    const Expr Cd = DeclareParameter("Cd", 0.7, "1", "discharge coefficient", model::Positive());
    const Expr G_leak = DeclareParameter("G_leak", 0.0, "m^3/(s*Pa)", "laminar leakage conductance when closed",
                                         model::NonNegative());
    const Expr rho = DeclareDensity();
    const Expr dp_tr = DeclareTransitionPressure();
    const auto& A = DeclarePort("A", Domain::kRealInput, "opening area [m^2]");
    AddEquation(q_ == Cd * sym::max(A.across, 0.0) * sym::sqrt(2.0 / rho) * RegularizedRoot(dp_, dp_tr) + G_leak * dp_);
  }
};

// A spring-loaded poppet that opens when dp exceeds p_crack and is fully open p_band above it: the
// opening is a C1 smoothstep of dp, so the valve needs no events (it never chatters at the crack point).
class PressureValve : public TwoPortValve {
 protected:
  PressureValve(ComponentContext& ctx, double p_crack_default, double p_band_default, double A_default)
      : TwoPortValve(ctx) {
    const Expr Cd = DeclareParameter("Cd", 0.7, "1", "discharge coefficient", model::Positive());
    const Expr A_max = DeclareParameter("A_max", A_default, "m^2", "area when fully open", model::NonNegative());
    const Expr p_crack =
        DeclareParameter("p_crack", p_crack_default, "Pa", "cracking pressure (dp at which it starts to open)");
    const Expr p_band = DeclareParameter("p_band", p_band_default, "Pa",
                                         "pressure rise above p_crack to open fully", model::Positive());
    const Expr G_leak = DeclareParameter("G_leak", 1e-13, "m^3/(s*Pa)", "laminar leakage conductance when closed",
                                         model::NonNegative());
    const Expr rho = DeclareDensity();
    const Expr dp_tr = DeclareTransitionPressure();
    const Expr opening = DeclareVariable("opening", "1", "opening, 0 (closed) to 1 (fully open)", {.output = true});
    AddEquation(opening == SmoothStep((dp_ - p_crack) / p_band));
    AddEquation(q_ == Cd * A_max * opening * sym::sqrt(2.0 / rho) * RegularizedRoot(dp_, dp_tr) + G_leak * dp_);
  }
};

class CheckValve final : public PressureValve {
 public:
  static constexpr std::string_view kType = "hydraulic.CheckValve";
  static constexpr std::string_view kDoc =
      "Check valve: free flow from port_a to port_b once dp exceeds the cracking pressure, closed the other way; "
      "opens smoothly over p_band (no events).";
  static constexpr std::string_view kEquations =
      "x = clamp((dp - p_crack)/p_band, 0, 1); opening = x^2*(3 - 2*x); "
      "q = Cd*A_max*opening*sqrt(2/rho)*dp/(dp^2 + dp_tr^2)^(1/4) + G_leak*dp";
  static constexpr std::string_view kSource =
      "MODELS.md part C (CheckValve: orifice law with cracking pressure and opening gain)";
  explicit CheckValve(ComponentContext& ctx) : PressureValve(ctx, 3e4, 1e5, 1e-4) {}
};

class ReliefValve final : public PressureValve {
 public:
  static constexpr std::string_view kType = "hydraulic.ReliefValve";
  static constexpr std::string_view kDoc =
      "Direct-acting relief valve from port_a (protected line) to port_b (tank): closed below p_crack, fully "
      "open p_band above it, smooth in between (no events).";
  static constexpr std::string_view kEquations =
      "x = clamp((dp - p_crack)/p_band, 0, 1); opening = x^2*(3 - 2*x); "
      "q = Cd*A_max*opening*sqrt(2/rho)*dp/(dp^2 + dp_tr^2)^(1/4) + G_leak*dp";
  static constexpr std::string_view kSource =
      "MODELS.md part C (ReliefValve: orifice law with cracking pressure and opening gain); B4 (main relief 29 MPa)";
  explicit ReliefValve(ComponentContext& ctx) : PressureValve(ctx, 29e6, 1e6, 1e-4) {}
};

// ASV eq 2: q_L/i_s = K_sl*sqrt(p_s - p_L)/(s^2/w_ns^2 + 2*zeta_s*s/w_ns + 1), as MODELS.md A2
// implements it: second-order spool y (in ampere) driven by the limited current, and the load flow
// q_L = K_sl*y*sqrt(p_s - sign(y)*p_L) of a critically lapped, matched four-way valve (Merritt).
class Servovalve final : public HydraulicComponent {
 public:
  static constexpr std::string_view kType = "hydraulic.Servovalve";
  static constexpr std::string_view kDoc =
      "Four-way servovalve (ports P, T, A, B; input current i): second-order spool dynamics and a load-flow gain "
      "proportional to the square root of the pressure drop. signal_only = true drops the hydraulic ports and "
      "uses the supply pressure p_s with zero load pressure (the ASV's swashplate control stage); the load flow "
      "is always the output q_L.";
  static constexpr std::string_view kEquations =
      "i_lim = clamp(i, -i_max, i_max); der(y) = yd; der(yd) = w_ns^2*(i_lim - y) - 2*zeta_s*w_ns*yd; "
      "p_s = port_P.p - port_T.p; p_L = port_A.p - port_B.p; "
      "q_L = K_sl*(max(y, 0)*root(p_s - p_L) + min(y, 0)*root(p_s + p_L)) with root(x) = x/(x^2 + dp_tr^2)^(1/4); "
      "port_A.q = -q_L; port_B.q = q_L; port_P.q = |q_L|; port_T.q = -|q_L|";
  static constexpr std::string_view kSource =
      "ASV paper eq 2 (servovalve transfer function and flow gain K_sl*sqrt(p_s - p_L)); MODELS.md A2 "
      "(y'' = w_ns^2*(i_s - y) - 2*zeta_s*w_ns*y', q_L = K_sl*y*sqrt(p_s - sgn(y)*p_L), i limited to i_max)";
  explicit Servovalve(ComponentContext& ctx) : HydraulicComponent(ctx) {
    const bool signal_only = GetBool("signal_only", false, "true: no hydraulic ports; supply pressure p_s, no load");
    const Expr K_sl = DeclareParameter("K_sl", 6.3e-6, "m^3/(s*A*Pa^0.5)",
                                       "flow gain (load flow per ampere per square root of pressure drop)",
                                       model::Positive());
    const Expr w_ns = DeclareParameter("w_ns", 2 * M_PI * 120, "rad/s", "natural frequency of the spool",
                                       model::Positive());
    const Expr zeta_s = DeclareParameter("zeta_s", 0.7, "1", "damping ratio of the spool", model::Positive());
    const Expr i_max = DeclareParameter("i_max", 0.01, "A", "rated (saturation) current", model::Positive());
    const Expr dp_tr = DeclareTransitionPressure();
    const auto& i = DeclarePort("i", Domain::kRealInput, "input current [A]");
    const auto& q_out = DeclarePort("q_L", Domain::kRealOutput, "load flow out of port_A (into port_B) [m^3/s]");
    const Expr y = DeclareVariable("y", "A", "spool position in current units", {.start = 0.0, .nominal = 1e-2});
    const Expr yd = DeclareVariable("yd", "A/s", "spool velocity in current units", {.start = 0.0, .nominal = 10.0});
    const Expr q_L = DeclareVariable("q", "m^3/s", "load flow", {.nominal = 1e-4});
    AddEquation(sym::der(y) == yd);
    AddEquation(sym::der(yd) == w_ns * w_ns * (Clamp(i.across, -i_max, i_max) - y) - 2.0 * zeta_s * w_ns * yd);
    AddEquation(q_out.across == q_L);
    Expr p_s, p_L;
    if (signal_only) {
      p_s = DeclareParameter("p_s", 14e6, "Pa", "supply pressure", model::Positive());
      p_L = 0.0;
    } else {
      const auto& P = DeclarePort("port_P", Domain::kHydraulic);
      const auto& T = DeclarePort("port_T", Domain::kHydraulic);
      const auto& A = DeclarePort("port_A", Domain::kHydraulic);
      const auto& B = DeclarePort("port_B", Domain::kHydraulic);
      const Expr p_supply = DeclareVariable("p_s", "Pa", "supply pressure drop port_P.p - port_T.p", {.nominal = 1e6});
      const Expr p_load = DeclareVariable("p_L", "Pa", "load pressure port_A.p - port_B.p", {.nominal = 1e6});
      AddEquation(p_supply == P.across - T.across);
      AddEquation(p_load == A.across - B.across);
      p_s = p_supply;
      p_L = p_load;
      // The supply side carries |q_L|: in through P on either spool side, out through T.
      const Expr q_abs = K_sl * (sym::max(y, 0.0) * RegularizedRoot(p_s - p_L, dp_tr) -
                                 sym::min(y, 0.0) * RegularizedRoot(p_s + p_L, dp_tr));
      AddEquation(A.through == -q_L);
      AddEquation(B.through == q_L);
      AddEquation(P.through == q_abs);
      AddEquation(T.through == -q_abs);
    }
    AddEquation(q_L == K_sl * (sym::max(y, 0.0) * RegularizedRoot(p_s - p_L, dp_tr) +
                               sym::min(y, 0.0) * RegularizedRoot(p_s + p_L, dp_tr)));
  }
};

}  // namespace

void RegisterHydraulicValves(model::Registry& r) {
  r.Add<Orifice>();
  r.Add<VariableOrifice>();
  r.Add<CheckValve>();
  r.Add<ReliefValve>();
  r.Add<Servovalve>();
}

}  // namespace netdae::components
