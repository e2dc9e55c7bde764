// components/rotational/friction.cc: Clutch and Brake with the stick/slip state machine of the
// Modelica Standard Library (Modelica.Mechanics.Rotational.Interfaces.PartialFriction, Components.
// Clutch, Components.Brake). One set of equations holds in every mode: a path variable sa is the
// constraint torque when stuck and the relative acceleration otherwise, and the mode machine reads
// only pre(mode), so the sorter never re-sorts when a clutch locks or breaks away.
#include <cmath>
#include <functional>

#include "components/families.h"

namespace netdae::components {

namespace {

using model::Component;
using model::ComponentContext;
using model::Domain;
using sym::Expr;

constexpr double kBackward = -1, kStuck = 0, kForward = 1, kFree = 2, kUnknown = 3;

// The friction law mu(w) from an [w, mu] table (a single row means a constant mu).
struct MuTable {
  int id = -1;
  double mu0 = 0.0;
};

MuTable MakeMuTable(sym::Context& ctx, const model::Table& rows, const ComponentContext& cc) {
  sym::Context::Table1D t;
  for (const auto& r : rows) {
    if (r.size() != 2) {
      Location w = cc.where();
      w.pointer += "/params/mu_pos";
      throw Error("mu_pos of '" + cc.instance() + "' must be rows [w, mu], got a row of " + std::to_string(r.size()) +
                      " numbers",
                  w);
    }
    t.x.push_back(r[0]);
    t.y.push_back(r[1]);
  }
  for (size_t i = 1; i < t.x.size(); ++i) {
    if (!(t.x[i] > t.x[i - 1])) {
      Location w = cc.where();
      w.pointer += "/params/mu_pos";
      throw Error("mu_pos of '" + cc.instance() + "': the speeds w must increase", w);
    }
  }
  if (t.x.empty() || t.x[0] != 0.0) {
    Location w = cc.where();
    w.pointer += "/params/mu_pos";
    throw Error("mu_pos of '" + cc.instance() + "' must start at w = 0 (mu at w = 0 is the sliding friction at rest)", w);
  }
  MuTable m;
  m.mu0 = t.y[0];
  m.id = ctx.AddTable1D(std::move(t));
  return m;
}

// The PartialFriction state machine on top of the relative speed and acceleration w and a, the
// path variable sa and the normal-force quantities. Adds the discrete equations and the continuous
// ones for a (acceleration as a function of sa) and returns the friction torque expression.
Expr StickSlip(sym::Context& ctx, const MuTable& mu, Expr w, Expr a, Expr sa, Expr fn, Expr cgeo,
               Expr peak, Expr w_small, const std::function<Expr(const std::string&, const std::string&, double)>& discrete,
               const std::function<void(const sym::Equation&)>& add,
               const std::function<void(const Expr&, const Expr&)>& add_discrete) {
  const Expr tau0 = mu.mu0 * cgeo * fn;
  const Expr tau0_max = peak * tau0;
  const Expr mode = discrete("mode", "stick/slip mode: -1 backward, 0 stuck, 1 forward, 2 free, 3 unknown", kUnknown);
  const Expr start_fwd = discrete("startForward", "true at the instant sliding forward begins", 0.0);
  const Expr start_bwd = discrete("startBackward", "true at the instant sliding backward begins", 0.0);
  const Expr locked = discrete("locked", "true while stuck", 0.0);
  const Expr free = discrete("free", "true while the normal force is zero", 0.0);
  const Expr pm = sym::pre(mode);
  auto pre_is = [&](double v) { return sym::Equal(pm, v); };
  const Expr initial = ctx.Initial();
  const Expr free_now = fn <= 0.0;
  const Expr sf = sym::Or(sym::Or(sym::And(pre_is(kStuck), sym::Or(sa > tau0_max, sym::And(sym::pre(start_fwd), sa > tau0))),
                                  sym::And(pre_is(kBackward), w > w_small)),
                          sym::And(initial, w > 0.0));
  const Expr sb = sym::Or(sym::Or(sym::And(pre_is(kStuck), sym::Or(sa < -tau0_max, sym::And(sym::pre(start_bwd), sa < -tau0))),
                                  sym::And(pre_is(kForward), w < -w_small)),
                          sym::And(initial, w < 0.0));
  const Expr sliding_before = sym::Or(pre_is(kForward), pre_is(kBackward));
  const Expr lk = sym::And(sym::Not(free_now), sym::Not(sym::Or(sym::Or(sliding_before, sf), sb)));
  const Expr md = sym::IfThenElse(
      free_now, kFree,
      sym::IfThenElse(sym::And(sym::Or(sym::Or(pre_is(kForward), pre_is(kFree)), sf), w > 0.0), kForward,
                      sym::IfThenElse(sym::And(sym::Or(sym::Or(pre_is(kBackward), pre_is(kFree)), sb), w < 0.0), kBackward,
                                      kStuck)));
  add_discrete(free, free_now);
  add_discrete(start_fwd, sf);
  add_discrete(start_bwd, sb);
  add_discrete(locked, lk);
  add_discrete(mode, md);
  // Relative acceleration as a function of the path variable.
  const Expr fwd_branch = sym::Or(start_fwd, sym::And(sym::Not(start_bwd), sym::Equal(pm, kForward)));
  add(a == sym::IfThenElse(locked, 0.0,
                           sym::IfThenElse(free, sa, sym::IfThenElse(fwd_branch, sa - tau0_max, sa + tau0_max))));
  // Friction torque: constraint torque when stuck, the sliding law otherwise.
  const Expr mu_fwd = Table1DLookup(ctx, mu.id, w);
  const Expr mu_bwd = -Table1DLookup(ctx, mu.id, -w);
  return sym::IfThenElse(locked, sa, sym::IfThenElse(free, 0.0, cgeo * fn * sym::IfThenElse(fwd_branch, mu_fwd, mu_bwd)));
}

class Clutch final : public Component {
 public:
  static constexpr std::string_view kType = "rotational.Clutch";
  static constexpr std::string_view kDoc =
      "Clutch based on Coulomb friction, with stick/slip modes (locked, sliding forward, sliding backward, free).";
  static constexpr std::string_view kEquations =
      "phi_rel = flange_b.phi - flange_a.phi; w_rel = der(phi_rel); a_rel = der(w_rel); flange_b.tau = tau; "
      "flange_a.tau = -tau; fn = fn_max*f_normalized; tau0 = mu(0)*cgeo*fn; tau0_max = peak*tau0; stuck: a_rel = 0, "
      "tau = sa; sliding: a_rel = sa -/+ tau0_max, tau = +/-cgeo*fn*mu(|w_rel|); free (fn <= 0): tau = 0; mode "
      "machine of PartialFriction on pre(mode)";
  static constexpr std::string_view kSource =
      "Modelica.Mechanics.Rotational.Components.Clutch and Interfaces.PartialFriction (MSL 4.0)";
  explicit Clutch(ComponentContext& ctx) : Component(ctx) {
    const model::Table mu_rows = GetTable("mu_pos", {{0.0, 0.5}}, "[w, mu] rows: friction coefficient against w_rel >= 0");
    const MuTable mu = MakeMuTable(sym(), mu_rows, context());
    const Expr peak = DeclareParameter("peak", 1.0, "1", "peak*mu(0)*cgeo*fn is the static (break-away) torque",
                                       model::Range{1.0, HUGE_VAL, false, false});
    const Expr cgeo = DeclareParameter("cgeo", 1.0, "m", "geometry constant: tau = cgeo*mu*fn", model::NonNegative());
    const Expr fn_max = DeclareParameter("fn_max", 1.0, "N", "maximum normal force", model::NonNegative());
    const Expr w_small = DeclareParameter("w_small", 1e10, "rad/s",
                                          "relative speed near zero (small only when reinit can make speeds jump)",
                                          model::Positive());
    const auto& a = DeclarePort("flange_a", Domain::kRotational);
    const auto& b = DeclarePort("flange_b", Domain::kRotational);
    const auto& fnorm = DeclarePort("f_normalized", Domain::kRealInput, "normalized force signal 0..1 (fn = fn_max*f_normalized)");
    const Expr phi_rel = DeclareVariable("phi_rel", "rad", "relative angle (flange_b.phi - flange_a.phi)");
    const Expr w_rel = DeclareVariable("w_rel", "rad/s", "relative speed", {.output = true});
    const Expr a_rel = DeclareVariable("a_rel", "rad/s^2", "relative acceleration");
    const Expr tau = DeclareVariable("tau", "N*m", "friction torque (flange_b.tau)", {.output = true});
    const Expr sa = DeclareVariable("sa", "1", "path variable: torque when stuck, acceleration when sliding");
    const Expr fn = DeclareVariable("fn", "N", "normal force");
    AddEquation(phi_rel == b.across - a.across);
    AddEquation(w_rel == sym::der(phi_rel));
    AddEquation(a_rel == sym::der(w_rel));
    AddEquation(b.through == tau);
    AddEquation(a.through == -tau);
    AddEquation(fn == fn_max * fnorm.across);
    auto discrete = [this](const std::string& n, const std::string& d, double start) {
      return DeclareVariable(n, "1", d, {.start = start, .fixed = true, .discrete = true});
    };
    const Expr friction = StickSlip(
        sym(), mu, w_rel, a_rel, sa, fn, cgeo, peak, w_small, discrete,
        [this](const sym::Equation& e) { AddEquation(e); },
        [this](const Expr& v, const Expr& value) { AddDiscreteEquation(v, value); });
    AddEquation(tau == friction);
  }
};

class Brake final : public Component {
 public:
  static constexpr std::string_view kType = "rotational.Brake";
  static constexpr std::string_view kDoc =
      "Brake based on Coulomb friction against the housing, with stick/slip modes.";
  static constexpr std::string_view kEquations =
      "phi = flange_a.phi = flange_b.phi; w = der(phi); a = der(w); flange_a.tau + flange_b.tau - tau = 0; "
      "fn = fn_max*f_normalized; the friction torque tau and the mode machine as in rotational.Clutch with w, a";
  static constexpr std::string_view kSource =
      "Modelica.Mechanics.Rotational.Components.Brake and Interfaces.PartialFriction (MSL 4.0)";
  explicit Brake(ComponentContext& ctx) : Component(ctx) {
    const model::Table mu_rows = GetTable("mu_pos", {{0.0, 0.5}}, "[w, mu] rows: friction coefficient against w >= 0");
    const MuTable mu = MakeMuTable(sym(), mu_rows, context());
    const Expr peak = DeclareParameter("peak", 1.0, "1", "peak*mu(0)*cgeo*fn is the static (break-away) torque",
                                       model::Range{1.0, HUGE_VAL, false, false});
    const Expr cgeo = DeclareParameter("cgeo", 1.0, "m", "geometry constant: tau = cgeo*mu*fn", model::NonNegative());
    const Expr fn_max = DeclareParameter("fn_max", 1.0, "N", "maximum normal force", model::NonNegative());
    const Expr w_small = DeclareParameter("w_small", 1e10, "rad/s",
                                          "relative speed near zero (small only when reinit can make speeds jump)",
                                          model::Positive());
    const auto& a = DeclarePort("flange_a", Domain::kRotational);
    const auto& b = DeclarePort("flange_b", Domain::kRotational);
    const auto& fnorm = DeclarePort("f_normalized", Domain::kRealInput, "normalized force signal 0..1 (fn = fn_max*f_normalized)");
    const Expr phi = DeclareVariable("phi", "rad", "angle of the braked flanges against the housing");
    const Expr w = DeclareVariable("w", "rad/s", "speed against the housing", {.output = true});
    const Expr acc = DeclareVariable("a", "rad/s^2", "acceleration against the housing");
    const Expr tau = DeclareVariable("tau", "N*m", "friction torque", {.output = true});
    const Expr sa = DeclareVariable("sa", "1", "path variable: torque when stuck, acceleration when sliding");
    const Expr fn = DeclareVariable("fn", "N", "normal force");
    AddEquation(phi == a.across);
    AddEquation(b.across == a.across);
    AddEquation(w == sym::der(phi));
    AddEquation(acc == sym::der(w));
    AddEquation(a.through + b.through - tau == 0.0);
    AddEquation(fn == fn_max * fnorm.across);
    auto discrete = [this](const std::string& n, const std::string& d, double start) {
      return DeclareVariable(n, "1", d, {.start = start, .fixed = true, .discrete = true});
    };
    const Expr friction = StickSlip(
        sym(), mu, w, acc, sa, fn, cgeo, peak, w_small, discrete,
        [this](const sym::Equation& e) { AddEquation(e); },
        [this](const Expr& v, const Expr& value) { AddDiscreteEquation(v, value); });
    AddEquation(tau == friction);
  }
};

}  // namespace

void RegisterRotationalFriction(model::Registry& r) {
  r.Add<Clutch>();
  r.Add<Brake>();
}

}  // namespace netdae::components
