// components/rotational/friction.h: the stick/slip machinery of the Modelica Standard Library's
// Interfaces.PartialFriction (Rotational and Translational share it), for the friction elements of
// both families (rotational/friction.cc, translational/friction.cc).
#pragma once

#include <string>

#include "core/model/component.h"
#include "core/sym/expr.h"

namespace netdae::components::mechanics {

/// Values of a friction mode, as in PartialFriction (mode is an Integer there).
inline constexpr double kBackward = -1, kStuck = 0, kForward = 1, kFree = 2, kUnknown = 3;

/// A friction characteristic y(v) for v >= 0 from structural rows [v, y] (mu_pos, f_pos), linearly
/// interpolated and extrapolated through the last two points (MSL Extrapolation.LastTwoPoints).
struct FrictionTable {
  int id = -1;      // Table1D id in the symbolic context
  double y0 = 0.0;  // y(0): the sliding friction at rest, mu0 or f0
};

/// Checks the rows (two numbers each, v strictly increasing) and adds the table; errors point at
/// /params/<name> of the component.
FrictionTable MakeFrictionTable(sym::Context& ctx, const model::Table& rows, const std::string& name,
                                const model::ComponentContext& cc);

/// y(v) of the table on the branch that PartialFriction's table_signs selects: y(v) forward,
/// -y(-v) backward.
sym::Expr SignedFriction(sym::Context& ctx, const FrictionTable& t, const sym::Expr& forward, const sym::Expr& v);

/// Base of the event-based friction elements: declares PartialFriction's discrete variables and
/// equations on top of the element's relative speed, acceleration and path variable.
class FrictionElement : public model::Component {
 protected:
  using Component::Component;

  /// The discrete variables of PartialFriction and `forward`, the sign of the sliding branch
  /// (table_signs = +1 in MSL): startForward, or not startBackward and pre(mode) == Forward.
  struct Modes {
    sym::Expr mode, startForward, startBackward, locked, free, forward;
  };

  /// Declares mode, startForward, startBackward, locked and free with their discrete equations
  /// (reading only pre(mode), pre(startForward), pre(startBackward)) and adds
  /// a_relfric = if locked then 0 else if free then sa else sa -/+ f0_max. `f0` is the sliding
  /// friction at rest, `f0_max` the static (break-away) friction, `free_now` the condition for an
  /// inactive element, `v_small` the speed that ends a sliding phase in the other direction.
  Modes PartialFriction(const sym::Expr& v_relfric, const sym::Expr& a_relfric, const sym::Expr& sa,
                        const sym::Expr& f0, const sym::Expr& f0_max, const sym::Expr& free_now,
                        const sym::Expr& v_small);
};

}  // namespace netdae::components::mechanics
