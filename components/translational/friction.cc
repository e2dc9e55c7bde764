// components/translational/friction.cc: SupportFriction and Brake, Coulomb friction between a
// flange and the housing with the stick/slip modes of Modelica.Mechanics.Translational.Interfaces.
// PartialFriction (the same mode machine as the rotational Clutch and Brake, components/rotational/
// friction.h). Force is positive into the component.
#include <cmath>

#include "components/rotational/friction.h"
#include "components/translational/parts.h"

namespace netdae::components {

namespace {

using mechanics::FrictionElement;
using mechanics::FrictionTable;
using model::ComponentContext;
using model::Domain;
using sym::Expr;

// MSL PartialElementaryTwoFlangesAndSupport2 with useSupport = false, and PartialFriction's
// v_relfric = v, a_relfric = a: both flanges at s, force balance against the friction force f.
class SupportBase : public FrictionElement {
 protected:
  explicit SupportBase(ComponentContext& ctx) : FrictionElement(ctx) {}
  void DeclareFlanges(const std::string& s_text) {
    const auto& a = DeclarePort("flange_a", Domain::kTranslational);
    const auto& b = DeclarePort("flange_b", Domain::kTranslational);
    s_ = DeclareVariable("s", "m", s_text);
    f_ = DeclareVariable("f", "N", "friction force", {.output = true});
    v_ = DeclareVariable("v", "m/s", "absolute velocity of flange_a and flange_b", {.output = true});
    a_ = DeclareVariable("a", "m/s^2", "absolute acceleration of flange_a and flange_b");
    sa_ = DeclareVariable("sa", "1", "path variable: force when stuck, acceleration when sliding");
    lossPower_ = DeclareVariable("lossPower", "W", "power dissipated by friction (f*v)");
    AddEquation(s_ == a.across);
    AddEquation(b.across == a.across);
    AddEquation(v_ == sym::der(s_));
    AddEquation(a_ == sym::der(v_));
    AddEquation(a.through + b.through - f_ == 0.0);
    AddEquation(lossPower_ == f_ * v_);
  }
  Expr VSmall() {
    return DeclareParameter("v_small", 1e-3, "m/s",
                            "speed near zero: sliding in one direction ends above it in the other (see PartialFriction)",
                            model::Positive());
  }
  Expr Peak(const std::string& what) {
    return DeclareParameter("peak", 1.0, "1", what, model::Range{1.0, HUGE_VAL, false, false});
  }
  Expr s_, f_, v_, a_, sa_, lossPower_;
};

class SupportFriction final : public SupportBase {
 public:
  static constexpr std::string_view kType = "translational.SupportFriction";
  static constexpr std::string_view kDoc =
      "Coulomb and viscous friction between a flange and the housing (support), with stick/slip modes; the "
      "sliding force f_pos(v) is given for v >= 0 and mirrored for v < 0.";
  static constexpr std::string_view kEquations =
      "s = flange_a.s = flange_b.s; v = der(s); a = der(v); flange_a.f + flange_b.f - f = 0; f0 = f_pos(0); "
      "f0_max = peak*f0; free = false; stuck: a = 0, f = sa; sliding forward: a = sa - f0_max, f = f_pos(v); "
      "backward: a = sa + f0_max, f = -f_pos(-v); mode machine of PartialFriction on pre(mode) with v_small; "
      "lossPower = f*v; f_pos extrapolated through its last two points";
  static constexpr std::string_view kSource =
      "Modelica.Mechanics.Translational.Components.SupportFriction (useSupport = false) and "
      "Interfaces.PartialFriction (MSL 4.0)";
  explicit SupportFriction(ComponentContext& ctx) : SupportBase(ctx) {
    const model::Table rows = GetTable("f_pos", {{0.0, 1.0}}, "[v, f] rows: sliding friction force against v >= 0");
    const FrictionTable f_pos = mechanics::MakeFrictionTable(sym(), rows, "f_pos", context());
    const Expr peak = Peak("peak*f_pos(0) is the static (break-away) friction force");
    const Expr v_small = VSmall();
    DeclareFlanges("absolute position of flange_a and flange_b (flange_a.s - support.s)");
    const Expr f0 = sym().Constant(f_pos.y0);
    const Modes m = PartialFriction(v_, a_, sa_, f0, peak * f0, sym().Constant(0.0), v_small);
    AddEquation(f_ == sym::IfThenElse(m.locked, sa_, mechanics::SignedFriction(sym(), f_pos, m.forward, v_)));
  }
};

class Brake final : public SupportBase {
 public:
  static constexpr std::string_view kType = "translational.Brake";
  static constexpr std::string_view kDoc =
      "Brake based on Coulomb friction between a flange and the housing, pressed by a normal force signal, "
      "with stick/slip modes.";
  static constexpr std::string_view kEquations =
      "s = flange_a.s = flange_b.s; v = der(s); a = der(v); flange_a.f + flange_b.f - f = 0; "
      "fn = fn_max*f_normalized; free = fn <= 0; f0 = mu(0)*cgeo*fn; f0_max = peak*f0; stuck: a = 0, f = sa; "
      "sliding: a = sa -/+ f0_max, f = cgeo*fn*mu(v) forward, -cgeo*fn*mu(-v) backward; free: a = sa, f = 0; "
      "mode machine of PartialFriction on pre(mode) with v_small; lossPower = f*v; mu from mu_pos, "
      "extrapolated through its last two points";
  static constexpr std::string_view kSource =
      "Modelica.Mechanics.Translational.Components.Brake (useSupport = false) and Interfaces.PartialFriction "
      "(MSL 4.0)";
  explicit Brake(ComponentContext& ctx) : SupportBase(ctx) {
    const model::Table rows = GetTable("mu_pos", {{0.0, 0.5}}, "[v, mu] rows: friction coefficient against v >= 0");
    const FrictionTable mu = mechanics::MakeFrictionTable(sym(), rows, "mu_pos", context());
    const Expr peak = Peak("peak*mu(0)*cgeo*fn is the static (break-away) friction force");
    const Expr cgeo = DeclareParameter("cgeo", 1.0, "1", "geometry constant: f = cgeo*mu*fn", model::NonNegative());
    const Expr fn_max = DeclareParameter("fn_max", 1.0, "N", "maximum normal force", model::NonNegative());
    const Expr v_small = VSmall();
    DeclareFlanges("absolute position of flange_a and flange_b");
    const auto& fnorm =
        DeclarePort("f_normalized", Domain::kRealInput, "normalized force signal 0..1 (fn = fn_max*f_normalized)");
    const Expr fn = DeclareVariable("fn", "N", "normal force");
    AddEquation(fn == fn_max * fnorm.across);
    const Expr f0 = mu.y0 * cgeo * fn;
    const Modes m = PartialFriction(v_, a_, sa_, f0, peak * f0, fn <= 0.0, v_small);
    AddEquation(f_ == sym::IfThenElse(m.locked, sa_,
                                      sym::IfThenElse(m.free, 0.0,
                                                      cgeo * fn * mechanics::SignedFriction(sym(), mu, m.forward, v_))));
  }
};

}  // namespace

void RegisterTranslationalFriction(model::Registry& r) {
  r.Add<SupportFriction>();
  r.Add<Brake>();
}

}  // namespace netdae::components
