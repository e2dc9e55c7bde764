// components/rotational/friction.cc: Clutch, Brake and OneWayClutch with the stick/slip state
// machines of the Modelica Standard Library (Modelica.Mechanics.Rotational.Interfaces.PartialFriction,
// Components.Clutch, Components.Brake, Components.OneWayClutch). One set of equations holds in every
// mode: a path variable sa is the constraint torque when stuck and the relative acceleration
// otherwise, and the mode machine reads only pre() values, so the sorter never re-sorts when a
// clutch locks or breaks away.
#include "components/rotational/friction.h"

#include <cmath>

#include "components/families.h"
#include "core/sym/table.h"

namespace netdae::components {

namespace mechanics {

FrictionTable MakeFrictionTable(sym::Context& ctx, const model::Table& rows, const std::string& name,
                                const model::ComponentContext& cc) {
  auto fail = [&](const std::string& what) {
    Location w = cc.where();
    w.pointer += "/params/" + name;
    throw Error(name + " of '" + cc.instance() + "' " + what, w);
  };
  if (rows.empty()) fail("is empty: give rows [v, y] (one row [0, y] for a constant)");
  sym::Context::Table1D t;
  for (const auto& r : rows) {
    if (r.size() != 2) fail("must be rows [v, y], got a row of " + std::to_string(r.size()) + " numbers");
    t.x.push_back(r[0]);
    t.y.push_back(r[1]);
  }
  for (size_t i = 1; i < t.x.size(); ++i)
    if (!(t.x[i] > t.x[i - 1])) fail("must have strictly increasing speeds in its first column");
  // MSL's ExternalCombiTable1D with Extrapolation.LastTwoPoints; y0 is the table at 0, as MSL's mu0/f0.
  t.extrapolate = true;
  FrictionTable f;
  f.y0 = sym::Interp1(t, 0.0);
  f.id = ctx.AddTable1D(std::move(t));
  return f;
}

sym::Expr SignedFriction(sym::Context& ctx, const FrictionTable& t, const sym::Expr& forward, const sym::Expr& v) {
  return sym::IfThenElse(forward, sym::Table1DLookup(ctx, t.id, v), -sym::Table1DLookup(ctx, t.id, -v));
}

FrictionElement::Modes FrictionElement::PartialFriction(const sym::Expr& v, const sym::Expr& a, const sym::Expr& sa,
                                                        const sym::Expr& f0, const sym::Expr& f0_max,
                                                        const sym::Expr& free_now, const sym::Expr& v_small) {
  auto discrete = [this](const std::string& n, const std::string& d, double start) {
    return DeclareVariable(n, "1", d, {.start = start, .fixed = true, .discrete = true});
  };
  Modes m;
  m.mode = discrete("mode", "stick/slip mode: -1 backward, 0 stuck, 1 forward, 2 free, 3 unknown", kUnknown);
  m.startForward = discrete("startForward", "true at the instant sliding forward begins", 0.0);
  m.startBackward = discrete("startBackward", "true at the instant sliding backward begins", 0.0);
  m.locked = discrete("locked", "true while stuck", 0.0);
  m.free = discrete("free", "true while the element is not active", 0.0);
  const sym::Expr pm = sym::pre(m.mode);
  auto pre_is = [&](double value) { return sym::Equal(pm, value); };
  const sym::Expr initial = sym().Initial();
  // startForward = pre(mode) == Stuck and (sa > f0_max or pre(startForward) and sa > f0)
  //                or pre(mode) == Backward and v > v_small or initial() and v > 0; mirrored backward.
  const sym::Expr sf = sym::Or(
      sym::Or(sym::And(pre_is(kStuck), sym::Or(sa > f0_max, sym::And(sym::pre(m.startForward), sa > f0))),
              sym::And(pre_is(kBackward), v > v_small)),
      sym::And(initial, v > 0.0));
  const sym::Expr sb = sym::Or(
      sym::Or(sym::And(pre_is(kStuck), sym::Or(sa < -f0_max, sym::And(sym::pre(m.startBackward), sa < -f0))),
              sym::And(pre_is(kForward), v < -v_small)),
      sym::And(initial, v < 0.0));
  const sym::Expr sliding_before = sym::Or(pre_is(kForward), pre_is(kBackward));
  const sym::Expr lk = sym::And(sym::Not(free_now), sym::Not(sym::Or(sym::Or(sliding_before, sf), sb)));
  const sym::Expr md = sym::IfThenElse(
      free_now, kFree,
      sym::IfThenElse(sym::And(sym::Or(sym::Or(pre_is(kForward), pre_is(kFree)), sf), v > 0.0), kForward,
                      sym::IfThenElse(sym::And(sym::Or(sym::Or(pre_is(kBackward), pre_is(kFree)), sb), v < 0.0),
                                      kBackward, kStuck)));
  AddDiscreteEquation(m.free, free_now);
  AddDiscreteEquation(m.startForward, sf);
  AddDiscreteEquation(m.startBackward, sb);
  AddDiscreteEquation(m.locked, lk);
  AddDiscreteEquation(m.mode, md);
  m.forward = sym::Or(m.startForward, sym::And(sym::Not(m.startBackward), sym::Equal(pm, kForward)));
  AddEquation(a == sym::IfThenElse(m.locked, 0.0,
                                   sym::IfThenElse(m.free, sa, sym::IfThenElse(m.forward, sa - f0_max, sa + f0_max))));
  return m;
}

}  // namespace mechanics

namespace {

using mechanics::FrictionElement;
using mechanics::FrictionTable;
using model::ComponentContext;
using model::Domain;
using sym::Expr;

model::Range AtLeastOne() { return model::Range{1.0, HUGE_VAL, false, false}; }

// The scale of the path variable sa in IDA's error test (atol*nominal), as for the hydraulic
// machines' shaft torques. sa is a torque when stuck and tau0_max + a_rel when sliding, and it is
// the unknown IDA judges for the whole locked drive line, whose torques are solved explicitly. With
// nominal 1, at atol 1e-9 a stuck sa passing through zero was asked for 1e-9 N*m, below what a
// stiff coupling (5e4 N*m/rad) between angles of 1e4 rad can resolve (about 1e-7 N*m of round-off),
// and the ASV tripod at rtol 1e-8 stalled at 1e-12 s steps there.
constexpr double kPathNominal = 100.0;

// What rotational.Clutch and rotational.OneWayClutch declare alike, in MSL's order: the friction
// table and parameters, the flanges and the normal-force input, the relative motion, the torque,
// the path variable and the normal force. The descriptions that differ are arguments.
class ClutchElement : public FrictionElement {
 protected:
  using FrictionElement::FrictionElement;

  struct Parts {
    FrictionTable mu;
    Expr peak, cgeo, fn_max, w_small;
    const model::Port* a;
    const model::Port* b;
    const model::Port* fnorm;
    Expr phi_rel, w_rel, a_rel, tau, sa, fn;
  };

  Parts DeclareClutch(const std::string& fnorm_doc, const std::string& tau_doc, const std::string& sa_doc) {
    Parts c;
    const model::Table mu_rows =
        GetTable("mu_pos", {{0.0, 0.5}}, "[w, mu] rows: friction coefficient against w_rel >= 0");
    c.mu = mechanics::MakeFrictionTable(sym(), mu_rows, "mu_pos", context());
    c.peak = DeclareParameter("peak", 1.0, "1", "peak*mu(0)*cgeo*fn is the static (break-away) torque", AtLeastOne());
    c.cgeo = DeclareParameter("cgeo", 1.0, "m", "geometry constant: tau = cgeo*mu*fn", model::NonNegative());
    c.fn_max = DeclareParameter("fn_max", 1.0, "N", "maximum normal force", model::NonNegative());
    c.w_small = DeclareParameter("w_small", 1e10, "rad/s",
                                 "relative speed near zero (small only when reinit can make speeds jump)",
                                 model::Positive());
    c.a = &DeclarePort("flange_a", Domain::kRotational);
    c.b = &DeclarePort("flange_b", Domain::kRotational);
    c.fnorm = &DeclarePort("f_normalized", Domain::kRealInput, fnorm_doc);
    c.phi_rel = DeclareVariable("phi_rel", "rad", "relative angle (flange_b.phi - flange_a.phi)");
    c.w_rel = DeclareVariable("w_rel", "rad/s", "relative speed", {.output = true});
    c.a_rel = DeclareVariable("a_rel", "rad/s^2", "relative acceleration");
    c.tau = DeclareVariable("tau", "N*m", tau_doc, {.output = true});
    c.sa = DeclareVariable("sa", "1", sa_doc, {.nominal = kPathNominal});
    c.fn = DeclareVariable("fn", "N", "normal force");
    return c;
  }

  // phi_rel = flange_b.phi - flange_a.phi, w_rel = der(phi_rel), a_rel = der(w_rel),
  // flange_b.tau = tau, flange_a.tau = -tau.
  void AddRelativeMotion(const Parts& c) {
    AddEquation(c.phi_rel == c.b->across - c.a->across);
    AddEquation(c.w_rel == sym::der(c.phi_rel));
    AddEquation(c.a_rel == sym::der(c.w_rel));
    AddEquation(c.b->through == c.tau);
    AddEquation(c.a->through == -c.tau);
  }
};

class Clutch final : public ClutchElement {
 public:
  static constexpr std::string_view kType = "rotational.Clutch";
  static constexpr std::string_view kDoc =
      "Clutch based on Coulomb friction, with stick/slip modes (locked, sliding forward, sliding backward, free).";
  static constexpr std::string_view kEquations =
      "phi_rel = flange_b.phi - flange_a.phi; w_rel = der(phi_rel); a_rel = der(w_rel); flange_b.tau = tau; "
      "flange_a.tau = -tau; fn = fn_max*f_normalized; free = fn <= 0; tau0 = mu(0)*cgeo*fn; tau0_max = peak*tau0; "
      "stuck: a_rel = 0, tau = sa; sliding: a_rel = sa -/+ tau0_max, tau = cgeo*fn*mu(w_rel) forward, "
      "-cgeo*fn*mu(-w_rel) backward; free: a_rel = sa, tau = 0; mode machine of PartialFriction on pre(mode); "
      "mu(w) from mu_pos, extrapolated through its last two points";
  static constexpr std::string_view kSource =
      "Modelica.Mechanics.Rotational.Components.Clutch and Interfaces.PartialFriction (MSL 4.0)";
  explicit Clutch(ComponentContext& ctx) : ClutchElement(ctx) {
    const Parts c = DeclareClutch("normalized force signal 0..1 (fn = fn_max*f_normalized)",
                                  "friction torque (flange_b.tau)",
                                  "path variable: torque when stuck, acceleration when sliding");
    const auto& [mu, peak, cgeo, fn_max, w_small, a, b, fnorm, phi_rel, w_rel, a_rel, tau, sa, fn] = c;
    AddRelativeMotion(c);
    AddEquation(fn == fn_max * fnorm->across);
    const Expr tau0 = mu.y0 * cgeo * fn;
    const Modes m = PartialFriction(w_rel, a_rel, sa, tau0, peak * tau0, fn <= 0.0, w_small);
    AddEquation(tau == sym::IfThenElse(m.locked, sa,
                                       sym::IfThenElse(m.free, 0.0,
                                                       cgeo * fn * mechanics::SignedFriction(sym(), mu, m.forward, w_rel))));
  }
};

class Brake final : public FrictionElement {
 public:
  static constexpr std::string_view kType = "rotational.Brake";
  static constexpr std::string_view kDoc =
      "Brake based on Coulomb friction against the housing, with stick/slip modes.";
  static constexpr std::string_view kEquations =
      "phi = flange_a.phi = flange_b.phi; w = der(phi); a = der(w); flange_a.tau + flange_b.tau - tau = 0; "
      "fn = fn_max*f_normalized; the friction torque tau and the mode machine as in rotational.Clutch with w, a";
  static constexpr std::string_view kSource =
      "Modelica.Mechanics.Rotational.Components.Brake (useSupport = false) and Interfaces.PartialFriction (MSL 4.0)";
  explicit Brake(ComponentContext& ctx) : FrictionElement(ctx) {
    const model::Table mu_rows = GetTable("mu_pos", {{0.0, 0.5}}, "[w, mu] rows: friction coefficient against w >= 0");
    const FrictionTable mu = mechanics::MakeFrictionTable(sym(), mu_rows, "mu_pos", context());
    const Expr peak = DeclareParameter("peak", 1.0, "1", "peak*mu(0)*cgeo*fn is the static (break-away) torque",
                                       AtLeastOne());
    const Expr cgeo = DeclareParameter("cgeo", 1.0, "m", "geometry constant: tau = cgeo*mu*fn", model::NonNegative());
    const Expr fn_max = DeclareParameter("fn_max", 1.0, "N", "maximum normal force", model::NonNegative());
    const Expr w_small = DeclareParameter("w_small", 1e10, "rad/s",
                                          "relative speed near zero (small only when reinit can make speeds jump)",
                                          model::Positive());
    const auto& a = DeclarePort("flange_a", Domain::kRotational);
    const auto& b = DeclarePort("flange_b", Domain::kRotational);
    const auto& fnorm =
        DeclarePort("f_normalized", Domain::kRealInput, "normalized force signal 0..1 (fn = fn_max*f_normalized)");
    const Expr phi = DeclareVariable("phi", "rad", "angle of the braked flanges against the housing");
    const Expr w = DeclareVariable("w", "rad/s", "speed against the housing", {.output = true});
    const Expr acc = DeclareVariable("a", "rad/s^2", "acceleration against the housing");
    const Expr tau = DeclareVariable("tau", "N*m", "friction torque", {.output = true});
    const Expr sa = DeclareVariable("sa", "1", "path variable: torque when stuck, acceleration when sliding",
                                    {.nominal = kPathNominal});
    const Expr fn = DeclareVariable("fn", "N", "normal force");
    AddEquation(phi == a.across);
    AddEquation(b.across == a.across);
    AddEquation(w == sym::der(phi));
    AddEquation(acc == sym::der(w));
    AddEquation(a.through + b.through - tau == 0.0);
    AddEquation(fn == fn_max * fnorm.across);
    const Expr tau0 = mu.y0 * cgeo * fn;
    const Modes m = PartialFriction(w, acc, sa, tau0, peak * tau0, fn <= 0.0, w_small);
    AddEquation(tau == sym::IfThenElse(m.locked, sa,
                                       sym::IfThenElse(m.free, 0.0,
                                                       cgeo * fn * mechanics::SignedFriction(sym(), mu, m.forward, w))));
  }
};

// MSL OneWayClutch does not extend PartialFriction: the freewheel leaves one stuck configuration
// (w_rel <= 0, the constraint carries any torque that pushes w_rel negative) and one sliding
// direction, so its mode machine is the smaller one below (it shares only the declarations of
// ClutchElement with rotational.Clutch, not PartialFriction).
class OneWayClutch final : public ClutchElement {
 public:
  static constexpr std::string_view kType = "rotational.OneWayClutch";
  static constexpr std::string_view kDoc =
      "Freewheel in parallel with a Coulomb-friction clutch: locked while flange_b would turn backwards relative "
      "to flange_a (w_rel < 0), overrunning (w_rel > 0) against the clutch friction, which is zero when "
      "f_normalized <= 0. Start it with w_rel >= 0.";
  static constexpr std::string_view kEquations =
      "phi_rel = flange_b.phi - flange_a.phi; w_rel = der(phi_rel); a_rel = der(w_rel); flange_b.tau = tau; "
      "flange_a.tau = -tau; u = f_normalized; free = u <= 0; fn = if free then 0 else fn_max*u; "
      "tau0 = mu0*cgeo*fn; tau0_max = if free then eps0*mu0*cgeo*fn_max else peak2*tau0 (eps0 = 1e-4, "
      "peak2 = max(peak, 1 + eps0)); startForward = pre(stuck) and (sa > tau0_max or pre(startForward) and "
      "sa > tau0 or w_rel > w_small) or initial() and w_rel > 0; locked = pre(stuck) and not startForward; "
      "a_rel = if locked then 0 else sa - tau0; mu = mu_pos(w_rel); tau = if locked then sa else if free then 0 "
      "else mu*cgeo*fn; stuck = locked or w_rel <= 0 (pre(stuck) = true at initialization, so a clutch starting at w_rel = 0 "
      "starts locked); lossPower = if stuck then 0 else tau*w_rel";
  static constexpr std::string_view kSource = "Modelica.Mechanics.Rotational.Components.OneWayClutch (MSL 4.0)";
  explicit OneWayClutch(ComponentContext& ctx) : ClutchElement(ctx) {
    const Parts c =
        DeclareClutch("normalized force signal 0..1 (fn = fn_max*f_normalized; clutch engaged if > 0)",
                      "torque of the clutch (flange_b.tau)",
                      "path variable: torque when locked, acceleration when overrunning");
    const auto& [mu, peak, cgeo, fn_max, w_small, a, b, fnorm, phi_rel, w_rel, a_rel, tau, sa, fn] = c;
    const Expr lossPower = DeclareVariable("lossPower", "W", "power dissipated by the clutch friction");
    auto discrete = [this](const std::string& n, const std::string& d, double start) {
      return DeclareVariable(n, "1", d, {.start = start, .fixed = true, .discrete = true});
    };
    const Expr startForward = discrete("startForward", "true at the instant overrunning (w_rel > 0) begins", 0.0);
    const Expr locked =
        discrete("locked", "true while the freewheel carries the torque (w_rel = 0, not sliding)", 0.0);
    // MSL leaves stuck's start unfixed, and Modelica tools then take pre(stuck) = stuck at
    // initialization: starting at w_rel = 0 the clutch is locked unless it starts sliding. A fixed
    // start of true gives the same initial modes here (the initializer keeps pre() at the starts).
    const Expr stuck = discrete("stuck", "true while w_rel <= 0 (locked, or at the start of overrunning)", 1.0);
    const Expr free = discrete("free", "true while the clutch is not pressed (f_normalized <= 0)", 0.0);
    // MSL's hysteresis so that a free clutch still breaks away only for a positive torque.
    const double eps0 = 1e-4;
    const Expr tau0_max_low = eps0 * mu.y0 * cgeo * fn_max;
    const Expr peak2 = sym::max(peak, 1.0 + eps0);
    AddRelativeMotion(c);
    const Expr free_now = fnorm->across <= 0.0;
    AddEquation(fn == sym::IfThenElse(free_now, 0.0, fn_max * fnorm->across));
    const Expr tau0 = mu.y0 * cgeo * fn;
    const Expr tau0_max = sym::IfThenElse(free_now, tau0_max_low, peak2 * tau0);
    const Expr sf = sym::Or(
        sym::And(sym::pre(stuck), sym::Or(sym::Or(sa > tau0_max, sym::And(sym::pre(startForward), sa > tau0)),
                                          w_rel > w_small)),
        sym::And(sym().Initial(), w_rel > 0.0));
    AddDiscreteEquation(free, free_now);
    AddDiscreteEquation(startForward, sf);
    AddDiscreteEquation(locked, sym::And(sym::pre(stuck), sym::Not(sf)));
    AddDiscreteEquation(stuck, sym::Or(sym::And(sym::pre(stuck), sym::Not(sf)), w_rel <= 0.0));
    AddEquation(a_rel == sym::IfThenElse(locked, 0.0, sa - tau0));
    const Expr mu_w = sym::Table1DLookup(sym(), mu.id, w_rel);
    AddEquation(tau == sym::IfThenElse(locked, sa, sym::IfThenElse(free, 0.0, mu_w * cgeo * fn)));
    AddEquation(lossPower == sym::IfThenElse(stuck, 0.0, tau * w_rel));
  }
};

}  // namespace

void RegisterRotationalFriction(model::Registry& r) {
  r.Add<Clutch>();
  r.Add<Brake>();
  r.Add<OneWayClutch>();
}

}  // namespace netdae::components
