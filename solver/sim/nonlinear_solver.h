// solver/sim/nonlinear_solver.h: Solve, KINSOL's Newton method with the KLU sparse direct solver on
// a NonlinearSystem G(x) = 0 (every initialization pass, homotopy steps).
#pragma once

#include <string>
#include <vector>

#include "solver/sim/dae_system.h"
#include "solver/sim/fast_nvector.h"

namespace netdae::sim {

/// Newton settings. Zero means KINSOL's default for the tolerances and the step limit.
struct NonlinearOptions {
  long max_iterations = 200;
  /// KIN_LINESEARCH (backtracking on the merit function); false takes full Newton steps (KIN_NONE).
  bool line_search = true;
  /// Per unknown: the inverse of its typical magnitude (KINSOL's u_scale). Empty: all ones.
  std::vector<double> x_scale;
  /// Per equation: the inverse of its typical residual magnitude (f_scale). Empty: all ones.
  /// Convergence and the reported norms are measured in f_scale * G.
  std::vector<double> f_scale;
  /// Per unknown: 0 free, 1 keep >= 0, 2 keep > 0, -1 keep <= 0, -2 keep < 0 (KINSetConstraints).
  /// Empty: none.
  std::vector<double> constraints;
  /// Converged when max_i |f_scale_i G_i(x)| <= fnorm_tol; 0 means uround^(1/3) (about 6e-6).
  double fnorm_tol = 0.0;
  /// Stop when the scaled step is below this; 0 means uround^(2/3).
  double step_tol = 0.0;
  /// Longest scaled Newton step ||x_scale * dx||_2; 0 means 1000 * max(||x_scale * x0||_2,
  /// sqrt(n)). (KINSOL's own default lacks the sqrt(n) floor, so from a zero guess it allows unit
  /// steps only and gives up after five of them.)
  double max_newton_step = 0.0;
  /// Iterations between Jacobian refreshes. 1 = exact Newton, the robust choice for the
  /// badly scaled, small systems of initialization (KINSOL's default 10 is modified Newton).
  long max_setup_calls = 1;
  bool fast_kernels = true;
};

struct SolveResult {
  /// max_i |f_scale_i G_i(x)| <= fnorm_tol at the returned x. Also true when KINSOL stopped on a
  /// small step (KIN_STEP_LT_STPTOL) at a point that meets the tolerance; false otherwise.
  bool converged = false;
  int flag = 0;           // KINSol's return value
  std::string flag_name;  // KINGetReturnFlagName, e.g. "KIN_LINESEARCH_NONCONV"
  std::string message;    // KINSOL's message and what a callback reported, when not converged
  long iterations = 0;
  long residual_evals = 0;
  long jacobian_evals = 0;
  long backtracks = 0;
  /// Norms of f_scale * G at the initial guess and at the returned x.
  double initial_max_norm = 0.0;
  double initial_l2_norm = 0.0;
  double final_max_norm = 0.0;
  double final_l2_norm = 0.0;
  double fnorm_tol = 0.0;  // the tolerance that was applied
};

/// Solves G(x) = 0 from the guess in x (system.Size() entries), in place: x holds KINSOL's last
/// iterate on return, converged or not. Never throws for a failure to converge; throws
/// netdae::Error only for inputs that do not fit the system (sizes, pattern).
SolveResult Solve(NonlinearSystem& system, double* x, const NonlinearOptions& options = {});

}  // namespace netdae::sim
