// solver/sim/jacobian_check.h: compares a system's analytic sparse Jacobian with central finite
// differences of its residual, and finds dependencies the sparsity pattern misses. For tests and
// debugging of compiled models, never on the integration path.
#pragma once

#include <span>
#include <string>

#include "solver/sim/dae_system.h"

namespace netdae::sim {

struct JacobianCheckResult {
  /// Largest |analytic - fd| / max(1, |analytic|) over the pattern's slots, and where.
  double max_error = 0.0;
  int worst_row = -1, worst_col = -1;
  double worst_analytic = 0.0, worst_fd = 0.0;
  /// Largest |fd| / max(1, largest |fd| in its column) at a position the pattern lacks, and where:
  /// a dependency the pattern (and so KLU) would never see.
  double max_outside_pattern = 0.0;
  int outside_row = -1, outside_col = -1;
  /// Empty unless a residual or Jacobian call failed (then the numbers above are meaningless).
  std::string failure;

  bool ok(double tol) const {
    return failure.empty() && max_error <= tol && max_outside_pattern <= tol;
  }
  /// One line for a test failure message.
  std::string Describe() const;
};

/// dF/dy + cj dF/dy' at (t, y, yp) against (F(y + h e_j, yp + cj h e_j) - F(y - h e_j, ...)) / 2h,
/// h = rel_step * max(1, |y_j|).
JacobianCheckResult CheckJacobian(DaeSystem& system, double t, std::span<const double> y,
                                  std::span<const double> yp, double cj, double rel_step = 1e-6);

/// dG/dx at x against central differences of G.
JacobianCheckResult CheckJacobian(NonlinearSystem& system, std::span<const double> x,
                                  double rel_step = 1e-6);

}  // namespace netdae::sim
