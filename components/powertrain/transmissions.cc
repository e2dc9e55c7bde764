// components/powertrain/transmissions.cc: continuous powertrain couplings: a CVT whose speed ratio
// comes from a signal, and a hydrodynamic TorqueConverter with a smooth lock-up clutch (MODELS.md B2).
// Torque is positive into the component.
#include "components/families.h"
#include "components/powertrain/maps.h"
#include "components/powertrain/parts.h"
#include "components/rotational/losses.h"

namespace netdae::components {

namespace {

using model::Component;
using model::ComponentContext;
using model::Domain;
using sym::Expr;

class CVT final : public Component {
 public:
  static constexpr std::string_view kType = "powertrain.CVT";
  static constexpr std::string_view kDoc =
      "Continuously variable transmission: speed ratio r = w_b/w_a from a signal, efficiency eta in the "
      "direction of the power flow (smooth; rate-limit r upstream, e.g. with a rate limiter).";
  static constexpr std::string_view kEquations =
      "w_a = der(flange_a.phi); w_b = der(flange_b.phi); w_b = r*w_a; "
      "0 = r*flange_b.tau + (flange_a.tau - tauLoss); t = tanh(flange_a.tau*w_a/P_small); "
      "tauLoss = flange_a.tau*t*((1 - eta)*(1 + t) + (1/eta - 1)*(1 - t))/2; lossPower = tauLoss*w_a";
  static constexpr std::string_view kSource =
      "MODELS.md B2 CVT: w_b = r*w_a, tau_b = -(tau_a/r)*eta^sgn(tau_a*w_a), with sgn regularized by tanh as in "
      "rotational.LossyGear";
  explicit CVT(ComponentContext& ctx) : Component(ctx) {
    const Expr eta = DeclareParameter("eta", 0.92, "1", "efficiency, in either direction of power flow",
                                      mechanics::Efficiency());
    const Expr p_small = DeclareParameter(
        "P_small", 1.0, "W", "power-flow regularization: eta applies exactly for |flange_a.tau*w_a| >> P_small",
        model::Positive());
    const auto& a = DeclarePort("flange_a", Domain::kRotational, "input flange");
    const auto& b = DeclarePort("flange_b", Domain::kRotational, "output flange");
    const auto& r = DeclarePort("r", Domain::kRealInput, "speed ratio w_b/w_a (not 0) [1]");
    const Expr w_a = DeclareVariable("w_a", "rad/s", "angular speed of flange_a", {.output = true});
    const Expr w_b = DeclareVariable("w_b", "rad/s", "angular speed of flange_b", {.output = true});
    const Expr tau_loss = DeclareVariable("tauLoss", "N*m", "torque loss referred to flange_a");
    const Expr loss_power = DeclareVariable("lossPower", "W", "power dissipated in the CVT", {.output = true});
    // The ratio changes in time, so the flanges are tied at the velocity level (non-holonomic).
    AddEquation(w_a == sym::der(a.across));
    AddEquation(w_b == sym::der(b.across));
    AddEquation(w_b == r.across * w_a);
    AddEquation(Expr(0.0) == r.across * b.through + (a.through - tau_loss));
    AddEquation(tau_loss == mechanics::MeshLossTorque(a.through, w_a, eta, eta, p_small));
    AddEquation(loss_power == tau_loss * w_a);
  }
};

// MODELS.md B4 converter maps [A]: torque ratio and capacity factor against speed ratio w_t/w_p.
const model::Table kTorqueRatio = {{-0.5, 3.0}, {-0.2, 2.8}, {0.0, 2.5},  {0.2, 2.15}, {0.4, 1.80},
                                   {0.6, 1.42}, {0.7, 1.25}, {0.8, 1.08}, {0.85, 1.0}};
const model::Table kCapacity = {{-0.5, 1.15}, {-0.2, 1.05}, {0.0, 1.00}, {0.2, 0.99}, {0.4, 0.96},  {0.6, 0.89},
                                {0.7, 0.83},  {0.8, 0.74},  {0.85, 0.66}, {0.9, 0.55}, {0.95, 0.35}, {1.0, 0.0},
                                {1.1, -0.55}, {1.2, -0.75}, {1.5, -0.9},  {2.0, -1.0}};

class TorqueConverter final : public Component {
 public:
  static constexpr std::string_view kType = "powertrain.TorqueConverter";
  static constexpr std::string_view kDoc =
      "Hydrodynamic torque converter from capacity-factor and torque-ratio tables against speed ratio, with an "
      "optional smooth lock-up clutch driven by a 0..1 signal.";
  static constexpr std::string_view kEquations =
      "w_p = der(impeller.phi); w_t = der(turbine.phi); SR = w_t*w_p/(w_p^2 + w_eps^2); TR = TR_table(SR); "
      "tau_p = lambda0*k_table(SR)*w_p*|w_p|; tau_t = TR*tau_p; "
      "tau_lock = lock*tau_lock_max*tanh((w_p - w_t)/w_lock) (0 without lock-up); "
      "impeller.tau = tau_p + tau_lock; turbine.tau = -(tau_t + tau_lock); eta = SR*TR; "
      "lossPower = impeller.tau*w_p + turbine.tau*w_t";
  static constexpr std::string_view kSource =
      "MODELS.md B2 torque converter (T_p = lambda0*k(SR)*w_p^2, T_t = TR(SR)*T_p, eta = SR*TR; w_p^2 written "
      "w_p*|w_p| and SR regularized at w_p -> 0) with the B4 maps as defaults; lock-up torque regularized by tanh "
      "as the B2 clutch";
  explicit TorqueConverter(ComponentContext& ctx) : Component(ctx) {
    const bool use_lock = GetBool("useLockUp", true, "true: a lock-up clutch driven by the input 'lock'");
    const int tr_id = mechanics::AddCurve(
        context(), "TR_table",
        GetTable("TR_table", kTorqueRatio, "torque ratio tau_t/tau_p against speed ratio: rows [SR, TR]"));
    const int k_id = mechanics::AddCurve(
        context(), "k_table",
        GetTable("k_table", kCapacity, "capacity factor against speed ratio (multiplies lambda0): rows [SR, k]"));
    const Expr lambda0 = DeclareParameter("lambda0", 0.0225, "N*m*s^2/rad^2",
                                          "impeller torque at k = 1 per squared impeller speed", model::Positive());
    const Expr w_eps = DeclareParameter("w_eps", 1.0, "rad/s", "impeller speed below which SR is regularized",
                                        model::Positive());
    const Expr tau_lock_max = DeclareParameter("tau_lock_max", 2500.0, "N*m", "lock-up clutch torque capacity",
                                               model::NonNegative());
    const Expr w_lock = DeclareParameter("w_lock", 1.0, "rad/s", "slip speed regularization of the lock-up clutch",
                                         model::Positive());
    const auto& imp = DeclarePort("impeller", Domain::kRotational, "impeller (pump) flange, engine side");
    const auto& tur = DeclarePort("turbine", Domain::kRotational, "turbine flange, transmission side");
    const Expr w_p = DeclareVariable("w_p", "rad/s", "impeller speed", {.output = true});
    const Expr w_t = DeclareVariable("w_t", "rad/s", "turbine speed", {.output = true});
    const Expr sr = DeclareVariable("SR", "1", "speed ratio w_t/w_p", {.output = true});
    const Expr tr = DeclareVariable("TR", "1", "torque ratio of the hydrodynamic path");
    const Expr tau_p = DeclareVariable("tau_p", "N*m", "hydrodynamic impeller torque");
    const Expr tau_t = DeclareVariable("tau_t", "N*m", "hydrodynamic turbine torque");
    const Expr tau_lock = DeclareVariable("tau_lock", "N*m", "lock-up clutch torque from impeller to turbine");
    const Expr eta = DeclareVariable("eta", "1", "hydrodynamic efficiency SR*TR", {.output = true});
    const Expr loss_power = DeclareVariable("lossPower", "W", "power dissipated in the converter", {.output = true});
    AddEquation(w_p == sym::der(imp.across));
    AddEquation(w_t == sym::der(tur.across));
    // w_t/w_p except near a stopped impeller, where the maps are meaningless and the torques vanish.
    AddEquation(sr == w_t * w_p / (w_p * w_p + w_eps * w_eps));
    AddEquation(tr == sym::Table1DLookup(sym(), tr_id, sr));
    AddEquation(tau_p == lambda0 * sym::Table1DLookup(sym(), k_id, sr) * w_p * sym::abs(w_p));
    AddEquation(tau_t == tr * tau_p);
    if (use_lock) {
      const auto& lock = DeclarePort("lock", Domain::kRealInput, "lock-up clutch engagement, 0 to 1 [1]");
      AddEquation(tau_lock == lock.across * tau_lock_max * mechanics::SmoothSign(w_p - w_t, w_lock));
    } else {
      AddEquation(tau_lock == 0.0);
    }
    AddEquation(imp.through == tau_p + tau_lock);
    AddEquation(tur.through == -(tau_t + tau_lock));
    AddEquation(eta == sr * tr);
    AddEquation(loss_power == imp.through * w_p + tur.through * w_t);
  }
};

}  // namespace

void RegisterPowertrain(model::Registry& r) {
  r.Add<CVT>();
  r.Add<TorqueConverter>();
  RegisterPowertrainEngines(r);
}

}  // namespace netdae::components
