// components/rotational/gears.cc: massless transmission elements between rotational flanges: the
// MSL IdealGear, the MSL LossyGear (stuck/rolling modes, or regularized and event-free),
// IdealPlanetary, and a compliant BeltPulley (ASV paper, eq 9).
// Torque is positive into the component, so the power a flange feeds in is flange.tau*der(flange.phi).
#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "components/rotational/friction.h"
#include "components/rotational/losses.h"
#include "components/rotational/parts.h"
#include "core/sym/table.h"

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

// rotational.LossyGear. Two formulations behind the structural flag `regularized`:
//  - false (default): MSL 4.0 Components.LossyGear: lossTable interpolated at |w_a|, the quadrant of
//    the power flow chosen by tau_eta, and the stick/roll mode machine (mode, startForward,
//    startBackward, locked on pre(mode); sa is the loss torque when stuck and the acceleration
//    otherwise), so the gear sticks at zero speed and holds a load below its break-away torque.
//  - true: the older event-free element: constant efficiencies and bearing friction, the quadrant
//    and the speed sign blended by tanh. It cannot stick (a held load creeps) but needs no events.
// MSL is the default because the type claims the MSL element: a model written after MSL (lossTable)
// then behaves as in MSL, and a self-locking or friction-held gear never creeps silently; the cost
// of the events is visible. The regularized element stays for design sweeps that want no events.
class LossyGear final : public Component {
 public:
  static constexpr std::string_view kType = "rotational.LossyGear";
  static constexpr std::string_view kDoc =
      "Gear with mesh efficiency and bearing friction depending on the power-flow direction. Default "
      "(regularized = false): the MSL element with lossTable and stuck/rolling modes (it sticks at zero speed "
      "while the driving torque cannot overcome the losses). regularized = true: constant efficiencies and "
      "bearing friction, the power-flow direction and the speed sign regularized by tanh (no events, cannot "
      "stick).";
  static constexpr std::string_view kEquations =
      "both: flange_a.phi = ratio*flange_b.phi; w_a = der(flange_a.phi); "
      "0 = flange_b.tau + ratio*(flange_a.tau - tauLoss); lossPower = tauLoss*w_a. "
      "regularized = false (MSL): a_a = der(w_a); [eta_mf1, eta_mf2, tau_bf1, tau_bf2] = lossTable(|w_a|) "
      "(linear, extrapolated through the last two rows; tau_bf = |column|), *_0 the table at w_a = 0; "
      "tau_bf_a = if eta_mf1 = eta_mf2 = 1 then tau_bf1/2 else (tau_bf1 - tau_bf2)/(eta_mf1 - 1/eta_mf2) "
      "(tau_bf_a_0 likewise); tau_eta_p = flange_a.tau - tau_bf_a_0; tau_eta_m = flange_a.tau + tau_bf_a_0; "
      "tauLossMax_p = if tau_eta_p > 0 then (1 - eta_mf1_0)*flange_a.tau + tau_bf1_0 else "
      "(1 - 1/eta_mf2_0)*flange_a.tau + tau_bf2_0; tauLossMin_m = if tau_eta_m > 0 then "
      "(1 - 1/eta_mf2_0)*flange_a.tau - tau_bf2_0 else (1 - eta_mf1_0)*flange_a.tau - tau_bf1_0; "
      "quadrant1 = (1 - eta_mf1)*flange_a.tau + tau_bf1; quadrant2 = (1 - 1/eta_mf2)*flange_a.tau + tau_bf2; "
      "quadrant3 = (1 - eta_mf1)*flange_a.tau - tau_bf1; quadrant4 = (1 - 1/eta_mf2)*flange_a.tau - tau_bf2; "
      "tau_eta = if locked then flange_a.tau else if startForward or pre(mode) = Forward then "
      "flange_a.tau - tau_bf_a else flange_a.tau + tau_bf_a; tau_etaPos = tau_eta >= 0; "
      "tauLossMax = if tau_etaPos then quadrant1 else quadrant2; tauLossMin = if tau_etaPos then quadrant4 "
      "else quadrant3; startForward = pre(mode) = Stuck and sa > tauLossMax_p or initial() and w_a > 0; "
      "startBackward = pre(mode) = Stuck and sa < tauLossMin_m or initial() and w_a < 0; "
      "locked = not (pre(mode) = Forward or startForward or pre(mode) = Backward or startBackward); "
      "tauLoss = if locked then sa else if startForward or pre(mode) = Forward then tauLossMax else tauLossMin; "
      "a_a = if locked then 0 else sa - tauLoss; mode = if (pre(mode) = Forward or startForward) and w_a > 0 "
      "then Forward (1) else if (pre(mode) = Backward or startBackward) and w_a < 0 then Backward (-1) else "
      "Stuck (0), starting Free (2); lossTable = [0, 1, 1, 0, 0] is the ideal gear (tauLoss = 0, mode = Free). "
      "regularized = true: t = tanh(flange_a.tau*w_a/P_small); "
      "tauLoss = flange_a.tau*t*((1 - eta_mf1)*(1 + t) + (1/eta_mf2 - 1)*(1 - t))/2 "
      "+ (tau_bf1*(1 + t) + tau_bf2*(1 - t))/2*tanh(w_a/w_small)";
  static constexpr std::string_view kSource =
      "Modelica.Mechanics.Rotational.Components.LossyGear (MSL 4.0, useSupport = false, useHeatPort = false, "
      "smoothness = LinearSegments); regularized = true: its quadrant formulation with constant efficiencies "
      "and bearing friction, the stuck mode replaced by tanh regularization of the power flow direction and of "
      "the speed sign";
  explicit LossyGear(ComponentContext& ctx) : Component(ctx) {
    const bool regularized = GetBool(
        "regularized", false,
        "false: the MSL element (lossTable, sticks at zero speed, events); true: tanh-regularized, event-free, "
        "with the parameters eta_mf1, eta_mf2, tau_bf1, tau_bf2, P_small, w_small");
    const Expr ratio = DeclareParameter("ratio", 1.0, "1", "transmission ratio (flange_a.phi/flange_b.phi)");
    if (regularized) {
      Regularized(ratio);
    } else {
      Msl(ratio);
    }
  }

 private:
  void Regularized(const Expr& ratio) {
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

  // The lossTable columns as four tables on |w_a| (MSL: ExternalCombiTable1D, LinearSegments,
  // Extrapolation.LastTwoPoints); errors point at /params/lossTable.
  std::array<sym::Context::Table1D, 4> LossColumns(const model::Table& rows) {
    auto fail = [&](const std::string& what) {
      Location w = context().where();
      w.pointer += "/params/lossTable";
      throw Error("lossTable of '" + context().instance() + "' " + what, w);
    };
    if (rows.empty()) fail("is empty: give rows [|w_a|, eta_mf1, eta_mf2, tau_bf1, tau_bf2]");
    std::array<sym::Context::Table1D, 4> cols;
    for (const auto& r : rows) {
      if (r.size() != 5)
        fail("must be rows [|w_a|, eta_mf1, eta_mf2, tau_bf1, tau_bf2], got a row of " + std::to_string(r.size()) +
             " numbers");
      if (!(r[1] > 0.0) || !(r[2] > 0.0)) fail("must have positive mesh efficiencies (columns 2 and 3)");
      for (int c = 0; c < 4; ++c) {
        cols[c].x.push_back(r[0]);
        cols[c].y.push_back(r[c + 1]);
        cols[c].extrapolate = true;
      }
    }
    for (size_t i = 1; i < rows.size(); ++i)
      if (!(rows[i][0] > rows[i - 1][0])) fail("must have strictly increasing speeds in its first column");
    return cols;
  }

  void Msl(const Expr& ratio) {
    using mechanics::kBackward;
    using mechanics::kForward;
    using mechanics::kFree;
    using mechanics::kStuck;
    const model::Table rows = GetTable("lossTable", {{0.0, 1.0, 1.0, 0.0, 0.0}},
                                       "[|w_a|, eta_mf1, eta_mf2, tau_bf1, tau_bf2] rows: mesh efficiencies when "
                                       "flange_a / flange_b drives and bearing friction torques referred to flange_a "
                                       "(= |tau_bf_a*eta_mf1 + tau_bf_b/ratio|, |tau_bf_a/eta_mf2 + tau_bf_b/ratio|)");
    const std::array<sym::Context::Table1D, 4> cols = LossColumns(rows);
    const double eps = std::numeric_limits<double>::epsilon();
    auto near_one = [&](double v) { return std::fabs(v - 1.0) <= eps; };
    const bool ideal = rows.size() == 1 && std::fabs(rows[0][0]) <= eps && near_one(rows[0][1]) &&
                       near_one(rows[0][2]) && std::fabs(rows[0][3]) <= eps && std::fabs(rows[0][4]) <= eps;
    // With both efficiency columns at 1 everywhere (extrapolation keeps them there), MSL splits the
    // bearing friction arbitrarily in half; decided here once instead of at every step.
    bool unit_etas = true;
    for (const auto& r : rows) unit_etas = unit_etas && near_one(r[1]) && near_one(r[2]);
    // The table at w_a = 0 decides whether a stuck gear starts rolling (MSL: *_0 parameters).
    const double eta_mf1_0 = sym::Interp1(cols[0], 0.0), eta_mf2_0 = sym::Interp1(cols[1], 0.0);
    const double tau_bf1_0 = std::fabs(sym::Interp1(cols[2], 0.0)), tau_bf2_0 = std::fabs(sym::Interp1(cols[3], 0.0));
    const double tau_bf_a_0 = near_one(eta_mf1_0) && near_one(eta_mf2_0)
                                  ? tau_bf1_0 / 2.0
                                  : (tau_bf1_0 - tau_bf2_0) / (eta_mf1_0 - 1.0 / eta_mf2_0);
    std::array<int, 4> ids;
    for (int c = 0; c < 4; ++c) ids[c] = sym().AddTable1D(cols[c]);

    const auto& a = DeclarePort("flange_a", Domain::kRotational);
    const auto& b = DeclarePort("flange_b", Domain::kRotational);
    const Expr w_a = DeclareVariable("w_a", "rad/s", "angular speed of flange_a", {.output = true});
    const Expr a_a = DeclareVariable("a_a", "rad/s^2", "angular acceleration of flange_a");
    const Expr sa = DeclareVariable("sa", "1", "path variable: torque loss when stuck, acceleration when rolling");
    const Expr eta_mf1 = DeclareVariable("eta_mf1", "1", "mesh efficiency when flange_a is driving (lossTable at |w_a|)");
    const Expr eta_mf2 = DeclareVariable("eta_mf2", "1", "mesh efficiency when flange_b is driving (lossTable at |w_a|)");
    const Expr tau_bf1 = DeclareVariable("tau_bf1", "N*m", "bearing friction referred to flange_a, flange_a driving");
    const Expr tau_bf2 = DeclareVariable("tau_bf2", "N*m", "bearing friction referred to flange_a, flange_b driving");
    const Expr tau_bf_a = DeclareVariable("tau_bf_a", "N*m", "bearing friction torque on the flange_a side");
    const Expr tau_eta = DeclareVariable("tau_eta", "N*m", "torque that decides the driving side");
    const Expr tau_loss = DeclareVariable("tauLoss", "N*m", "torque loss referred to flange_a (mesh and bearings)",
                                          {.output = true});
    const Expr loss_power = DeclareVariable("lossPower", "W", "power dissipated in the gear", {.output = true});
    auto discrete = [this](const std::string& n, const std::string& d, double start) {
      return DeclareVariable(n, "1", d, {.start = start, .fixed = true, .discrete = true});
    };
    const Expr mode = discrete("mode", "-1 rolling backward, 0 stuck, 1 rolling forward, 2 free (ideal gear)", kFree);
    const Expr start_forward = discrete("startForward", "true at the instant the gear starts rolling forward", 0.0);
    const Expr start_backward = discrete("startBackward", "true at the instant the gear starts rolling backward", 0.0);
    const Expr locked = discrete("locked", "true while the gear is stuck (w_a = 0)", 0.0);
    const Expr tau_eta_pos = discrete("tau_etaPos", "true while tau_eta >= 0", 1.0);

    const Expr tau_a = a.through;
    AddEquation(a.across == ratio * b.across);
    AddEquation(Expr(0.0) == b.through + ratio * (tau_a - tau_loss));
    AddEquation(w_a == sym::der(a.across));
    AddEquation(a_a == sym::der(w_a));
    AddEquation(loss_power == tau_loss * w_a);
    if (ideal) {
      AddEquation(eta_mf1 == 1.0);
      AddEquation(eta_mf2 == 1.0);
      AddEquation(tau_bf1 == 0.0);
      AddEquation(tau_bf2 == 0.0);
      AddEquation(tau_bf_a == 0.0);
      AddEquation(tau_eta == tau_a);
      AddEquation(tau_loss == 0.0);
      AddEquation(a_a == sa);
      AddDiscreteEquation(mode, Expr(kFree));
      AddDiscreteEquation(start_forward, Expr(0.0));
      AddDiscreteEquation(start_backward, Expr(0.0));
      AddDiscreteEquation(locked, Expr(0.0));
      AddDiscreteEquation(tau_eta_pos, tau_eta >= 0.0);
      return;
    }
    const Expr speed = sym::NoEvent(sym::abs(w_a));
    AddEquation(eta_mf1 == sym::Table1DLookup(sym(), ids[0], speed));
    AddEquation(eta_mf2 == sym::Table1DLookup(sym(), ids[1], speed));
    AddEquation(tau_bf1 == sym::NoEvent(sym::abs(sym::Table1DLookup(sym(), ids[2], speed))));
    AddEquation(tau_bf2 == sym::NoEvent(sym::abs(sym::Table1DLookup(sym(), ids[3], speed))));
    if (unit_etas) {
      AddEquation(tau_bf_a == tau_bf1 / 2.0);
    } else {
      const Expr both_one = sym::And(sym::abs(eta_mf1 - 1.0) <= eps, sym::abs(eta_mf2 - 1.0) <= eps);
      AddEquation(tau_bf_a ==
                  sym::NoEvent(sym::IfThenElse(both_one, tau_bf1 / 2.0, (tau_bf1 - tau_bf2) / (eta_mf1 - 1.0 / eta_mf2))));
    }
    // Break-away thresholds from the table at w_a = 0, on the side each rolling direction would make
    // the driving one.
    const Expr tau_eta_p = tau_a - tau_bf_a_0;
    const Expr tau_eta_m = tau_a + tau_bf_a_0;
    const Expr tau_loss_max_p = sym::NoEvent(sym::IfThenElse(tau_eta_p > 0.0, (1.0 - eta_mf1_0) * tau_a + tau_bf1_0,
                                                             (1.0 - 1.0 / eta_mf2_0) * tau_a + tau_bf2_0));
    const Expr tau_loss_min_m = sym::NoEvent(sym::IfThenElse(tau_eta_m > 0.0, (1.0 - 1.0 / eta_mf2_0) * tau_a - tau_bf2_0,
                                                             (1.0 - eta_mf1_0) * tau_a - tau_bf1_0));
    const Expr quadrant1 = (1.0 - eta_mf1) * tau_a + tau_bf1;
    const Expr quadrant2 = (1.0 - 1.0 / eta_mf2) * tau_a + tau_bf2;
    const Expr quadrant3 = (1.0 - eta_mf1) * tau_a - tau_bf1;
    const Expr quadrant4 = (1.0 - 1.0 / eta_mf2) * tau_a - tau_bf2;
    const Expr pm = sym::pre(mode);
    const Expr forward = sym::Or(start_forward, sym::Equal(pm, kForward));
    AddEquation(tau_eta == sym::IfThenElse(locked, tau_a, sym::IfThenElse(forward, tau_a - tau_bf_a, tau_a + tau_bf_a)));
    const Expr tau_loss_max = sym::IfThenElse(tau_eta_pos, quadrant1, quadrant2);
    const Expr tau_loss_min = sym::IfThenElse(tau_eta_pos, quadrant4, quadrant3);
    AddEquation(tau_loss == sym::IfThenElse(locked, sa, sym::IfThenElse(forward, tau_loss_max, tau_loss_min)));
    AddEquation(a_a == sym::IfThenElse(locked, 0.0, sa - tau_loss));
    const Expr initial = sym().Initial();
    AddDiscreteEquation(tau_eta_pos, tau_eta >= 0.0);
    AddDiscreteEquation(start_forward, sym::Or(sym::And(sym::Equal(pm, kStuck), sa > tau_loss_max_p),
                                               sym::And(initial, w_a > 0.0)));
    AddDiscreteEquation(start_backward, sym::Or(sym::And(sym::Equal(pm, kStuck), sa < tau_loss_min_m),
                                                sym::And(initial, w_a < 0.0)));
    AddDiscreteEquation(locked, sym::Not(sym::Or(sym::Or(sym::Equal(pm, kForward), start_forward),
                                                 sym::Or(sym::Equal(pm, kBackward), start_backward))));
    AddDiscreteEquation(
        mode, sym::IfThenElse(sym::And(forward, w_a > 0.0), kForward,
                              sym::IfThenElse(sym::And(sym::Or(sym::Equal(pm, kBackward), start_backward), w_a < 0.0),
                                              kBackward, kStuck)));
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
