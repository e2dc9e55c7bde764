// components/powertrain/engine.cc: a mean-value combustion engine on one flange: full-load torque
// curve, throttle, first-order torque build-up, motoring friction, fuel rate (Willans line or a map),
// cumulative fuel and brake specific fuel consumption (MODELS.md A2 engine, B2 and B4).
#include <cmath>

#include "components/powertrain/maps.h"
#include "components/powertrain/parts.h"
#include "components/rotational/losses.h"

namespace netdae::components {

namespace {

using model::Component;
using model::ComponentContext;
using model::Domain;
using sym::Expr;

// MODELS.md B4 gross lug curve of the 966-class loader, rpm converted to rad/s.
model::Table DefaultLugCurve() {
  const double rpm = M_PI / 30.0;
  return {{800 * rpm, 850},   {1000 * rpm, 1150}, {1200 * rpm, 1330}, {1400 * rpm, 1380}, {1600 * rpm, 1300},
          {1800 * rpm, 1130}, {1900 * rpm, 1000}, {2000 * rpm, 450},  {2050 * rpm, 0}};
}

class Engine final : public Component {
 public:
  static constexpr std::string_view kType = "powertrain.Engine";
  static constexpr std::string_view kDoc =
      "Mean-value engine: throttle times the full-load torque curve, built up with a first-order lag, less "
      "motoring friction at part throttle; fuel rate from a Willans line or a speed-torque map, cumulative fuel "
      "and BSFC as outputs. A governor is a controller on the throttle input.";
  static constexpr std::string_view kEquations =
      "w = der(flange.phi); tau_max = tau_max_table(w); u = min(max(throttle, 0), 1); tau_cmd = u*tau_max; "
      "tau_e*der(tau_comb) = tau_cmd - tau_comb; tau_fric = f0*tanh(w/w_small) + f1*w; "
      "tau = tau_comb - (1 - u)*tau_fric; flange.tau = -tau; P = tau*w; "
      "fuel_rate = fuel_map(w, tau_comb) or mdot_idle*(max(w, 0)/w_idle)^1.5 + max(tau_comb*w, 0)/(eta_m*LHV); "
      "der(m_fuel) = fuel_rate, m_fuel(0) = 0; fuel = m_fuel; bsfc = fuel_rate/max(P, P_min)";
  static constexpr std::string_view kSource =
      "MODELS.md A2 engine (tau*dT_e/dt + T_e = alpha*T_max(w)) and B2 engine (flange torque T - (1 - u)*T_fric, "
      "T_fric = 30 + 0.25*w, Willans fuel model), B4 lug curve and fuel data as defaults";
  explicit Engine(ComponentContext& ctx) : Component(ctx) {
    const int lug_id = mechanics::AddCurve(
        context(), "tau_max_table",
        GetTable("tau_max_table", DefaultLugCurve(), "full-load torque against speed: rows [w in rad/s, tau in N*m]"));
    const model::Table fuel_map = GetTable(
        "fuel_map", {},
        "optional fuel rate map, CombiTable2D layout: header row [0, tau_comb in N*m...], rows [w in rad/s, fuel "
        "rate in kg/s...]; without it the Willans line is used");
    const Expr tau_e = DeclareParameter("tau_e", 0.05, "s", "time constant of the torque response", model::Positive());
    const Expr f0 = DeclareParameter("f0", 30.0, "N*m", "constant part of the motoring friction torque",
                                     model::NonNegative());
    const Expr f1 = DeclareParameter("f1", 0.25, "N*m*s/rad", "speed-proportional part of the motoring friction",
                                     model::NonNegative());
    const Expr w_small = DeclareParameter("w_small", 1.0, "rad/s", "speed regularization of the constant friction",
                                          model::Positive());
    const Expr mdot_idle = DeclareParameter("mdot_idle", 2.0 * 0.84 / 3600.0, "kg/s",
                                            "Willans: fuel rate at idle speed and no load", model::NonNegative());
    const Expr w_idle = DeclareParameter("w_idle", 800.0 * M_PI / 30.0, "rad/s", "Willans: idle speed",
                                         model::Positive());
    const Expr eta_m = DeclareParameter("eta_m", 0.46, "1", "Willans: marginal efficiency of combustion torque",
                                        mechanics::Efficiency());
    const Expr lhv = DeclareParameter("LHV", 42.8e6, "J/kg", "Willans: lower heating value of the fuel",
                                      model::Positive());
    const Expr p_min = DeclareParameter("P_min", 1000.0, "W", "brake power below which bsfc is referred to P_min",
                                        model::Positive());
    const auto& flange = DeclarePort("flange", Domain::kRotational, "crankshaft flange");
    const auto& throttle = DeclarePort("throttle", Domain::kRealInput, "throttle, 0 (closed) to 1 (full load) [1]");
    const auto& fuel_rate = DeclarePort("fuel_rate", Domain::kRealOutput, "fuel mass flow rate [kg/s]");
    const auto& fuel = DeclarePort("fuel", Domain::kRealOutput, "fuel mass used since the start [kg]");
    const auto& bsfc = DeclarePort("bsfc", Domain::kRealOutput, "brake specific fuel consumption [kg/J]");
    const Expr w = DeclareVariable("w", "rad/s", "engine speed", {.output = true});
    const Expr u = DeclareVariable("u", "1", "throttle clamped to [0, 1]");
    const Expr tau_max = DeclareVariable("tau_max", "N*m", "full-load torque at the current speed");
    const Expr tau_cmd = DeclareVariable("tau_cmd", "N*m", "commanded combustion torque");
    const Expr tau_comb = DeclareVariable("tau_comb", "N*m", "combustion torque after the first-order response");
    const Expr tau_fric = DeclareVariable("tau_fric", "N*m", "motoring friction torque");
    const Expr tau = DeclareVariable("tau", "N*m", "brake torque delivered to the flange (= -flange.tau)",
                                     {.output = true});
    const Expr p = DeclareVariable("P", "W", "brake power", {.output = true});
    const Expr m_fuel =
        DeclareVariable("m_fuel", "kg", "fuel mass used since the start", {.start = 0.0, .fixed = true});
    AddEquation(w == sym::der(flange.across));
    AddEquation(tau_max == sym::Table1DLookup(sym(), lug_id, w));
    AddEquation(u == sym::min(sym::max(throttle.across, 0.0), 1.0));
    AddEquation(tau_cmd == u * tau_max);
    AddEquation(tau_e * sym::der(tau_comb) == tau_cmd - tau_comb);
    AddEquation(tau_fric == f0 * mechanics::SmoothSign(w, w_small) + f1 * w);
    // The lug curve is brake torque at full load; with the throttle closed the engine motors against friction.
    AddEquation(tau == tau_comb - (1.0 - u) * tau_fric);
    AddEquation(flange.through == -tau);
    AddEquation(p == tau * w);
    if (fuel_map.empty()) {
      AddEquation(fuel_rate.across == mdot_idle * sym::pow(sym::max(w, 0.0) / w_idle, 1.5) +
                                          sym::max(tau_comb * w, 0.0) / (eta_m * lhv));
    } else {
      const int map_id = mechanics::AddMap(context(), "fuel_map", fuel_map);
      AddEquation(fuel_rate.across == sym::Table2DLookup(sym(), map_id, w, tau_comb));
    }
    AddEquation(sym::der(m_fuel) == fuel_rate.across);
    AddEquation(fuel.across == m_fuel);
    AddEquation(bsfc.across == fuel_rate.across / sym::max(p, p_min));
  }
};

}  // namespace

void RegisterPowertrainEngines(model::Registry& r) { r.Add<Engine>(); }

}  // namespace netdae::components
