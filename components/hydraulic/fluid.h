// components/hydraulic/fluid.h: what the hydraulic components share: the oil parameters (constant
// bulk modulus and density), the regularized square root of orifice flow and the smooth valve opening.
#pragma once

#include <string>

#include "core/model/component.h"
#include "core/sym/expr.h"

namespace netdae::components::hydraulic {

/// Defaults for a mineral hydraulic oil (ISO VG 46 near 40 degC; MODELS.md B4: beta 1.5e9, rho 870).
inline constexpr double kDefaultBeta = 1.5e9;   // Pa, effective bulk modulus
inline constexpr double kDefaultRho = 870.0;    // kg/m^3
inline constexpr double kDefaultNu = 46e-6;     // m^2/s, kinematic viscosity
/// Pressure drop below which orifice flow turns laminar (see RegularizedRoot).
inline constexpr double kDefaultDpTransition = 1e4;  // Pa

/// sign(dp)*sqrt(|dp|), made smooth at dp = 0: dp/(dp^2 + dp_tr^2)^(1/4). It is linear (laminar,
/// slope 1/sqrt(dp_tr)) for |dp| << dp_tr and within 0.25 % of the turbulent root for |dp| > 10*dp_tr.
/// Chosen over a piecewise laminar/turbulent law because it is analytic everywhere: no event, no kink,
/// and a finite Jacobian at zero flow, where closed circuits spend most of their time.
inline sym::Expr RegularizedRoot(const sym::Expr& dp, const sym::Expr& dp_tr) {
  return dp / sym::pow(dp * dp + dp_tr * dp_tr, 0.25);
}

/// Cubic smoothstep of s clamped to [0, 1]: 0 below 0, 1 above 1, C1 everywhere, without events
/// (min/max are plain functions to the solver), so a valve opening over a pressure band stays smooth.
inline sym::Expr SmoothStep(const sym::Expr& s) {
  const sym::Expr x = sym::min(sym::max(s, 0.0), 1.0);
  return x * x * (3.0 - 2.0 * x);
}

/// u clamped to [lo, hi] without events.
inline sym::Expr Clamp(const sym::Expr& u, const sym::Expr& lo, const sym::Expr& hi) {
  return sym::min(sym::max(u, lo), hi);
}

/// Base of hydraulic components: the shared oil parameters, declared with the same names, units and
/// ranges everywhere so a netlist can bind them all to one model parameter.
class HydraulicComponent : public model::Component {
 protected:
  explicit HydraulicComponent(model::ComponentContext& ctx) : Component(ctx) {}
  sym::Expr DeclareBulkModulus() {
    return DeclareParameter("beta", kDefaultBeta, "Pa", "effective bulk modulus of the oil", model::Positive());
  }
  sym::Expr DeclareDensity() {
    return DeclareParameter("rho", kDefaultRho, "kg/m^3", "density of the oil", model::Positive());
  }
  sym::Expr DeclareTransitionPressure() {
    return DeclareParameter("dp_tr", kDefaultDpTransition, "Pa",
                            "pressure drop of the laminar-turbulent transition (regularization of the root)",
                            model::Positive());
  }
  /// Throws a load error naming structural parameter `name` of this instance.
  [[noreturn]] void Fail(const std::string& name, const std::string& message) const;
};

}  // namespace netdae::components::hydraulic
