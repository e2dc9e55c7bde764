// components/rotational/losses.h: smooth (event-free) friction and efficiency terms shared by the
// gears, CVT, final drive, flywheel and engine, so every lossy element regularizes the same way.
#pragma once

#include <limits>

#include "core/model/component.h"
#include "core/sym/expr.h"

namespace netdae::components::mechanics {

/// sgn(x) regularized as tanh(x / x_small): smooth, so a sign change never needs an event.
inline sym::Expr SmoothSign(const sym::Expr& x, const sym::Expr& x_small) { return sym::tanh(x / x_small); }

/// Torque loss, referred to flange_a, of a mesh with efficiency eta1 when flange_a drives (power in at
/// a, p_a = tau_a*w_a > 0) and eta2 when the other side drives (p_a < 0), after the quadrant
/// formulation of Modelica.Mechanics.Rotational.Components.LossyGear without its stuck mode:
/// quadrants 1/3 give (1 - eta1)*tau_a, quadrants 2/4 give (1 - 1/eta2)*tau_a. With
/// t = tanh(p_a/p_small) the coefficient is c = t*((1 - eta1)*(1 + t) + (1/eta2 - 1)*(1 - t))/2, which
/// is exactly the quadrant value once |p_a| >> p_small and, unlike a plain blend of the two
/// quadrant values, has the sign of p_a everywhere, so the loss power tau_loss*w_a is never negative.
inline sym::Expr MeshLossTorque(const sym::Expr& tau_a, const sym::Expr& w_a, const sym::Expr& eta1,
                                const sym::Expr& eta2, const sym::Expr& p_small) {
  const sym::Expr t = SmoothSign(tau_a * w_a, p_small);
  const sym::Expr a = 1.0 - eta1;
  const sym::Expr b = 1.0 / eta2 - 1.0;
  return tau_a * t * (a * (1.0 + t) + b * (1.0 - t)) / 2.0;
}

/// Valid range of an efficiency: (0, 1].
inline model::Range Efficiency() {
  model::Range r;
  r.lo = 0.0;
  r.lo_open = true;
  r.hi = 1.0;
  return r;
}

}  // namespace netdae::components::mechanics
