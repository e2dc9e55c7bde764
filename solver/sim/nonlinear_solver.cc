// solver/sim/nonlinear_solver.cc: KINSOL + KLU set-up for one solve, its C callbacks into
// NonlinearSystem, and the residual norms reported before and after.
#include "solver/sim/nonlinear_solver.h"

#include <kinsol/kinsol.h>
#include <kinsol/kinsol_ls.h>
#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "core/base/error.h"
#include "solver/sim/csc_matrix.h"
#include "solver/sim/sundials_raii.h"

namespace netdae::sim {
namespace {

std::string KinFlagName(int flag) {
  char* name = KINGetReturnFlagName(flag);  // malloc'd by KINSOL
  std::string out = name != nullptr ? name : "KINSOL flag " + std::to_string(flag);
  std::free(name);
  return out;
}

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3e", v);
  return buf;
}

// What the callbacks need, on Solve's stack for the duration of one KINSol call.
struct Problem {
  NonlinearSystem* system = nullptr;
  int n = 0;
  std::string callback_error;
  int nonfinite_index = -1;

  void RecordException(const char* where, const std::exception* e) noexcept {
    try {
      callback_error =
          std::string(where) + " threw " +
          (e != nullptr ? std::string("'") + e->what() + "'" : "a non-standard exception");
    } catch (...) {
    }
  }
};

int ResidualFn(N_Vector u, N_Vector f, void* data) noexcept {
  auto* p = static_cast<Problem*>(data);
  try {
    const int rc = p->system->Residual(NV_DATA_S(u), NV_DATA_S(f));
    if (rc != kOk) return rc;
    const double* r = NV_DATA_S(f);
    for (int i = 0; i < p->n; ++i) {
      if (!std::isfinite(r[i])) {
        p->nonfinite_index = i;
        return kRecoverable;  // KINSOL backs off the step
      }
    }
    return kOk;
  } catch (const std::exception& e) {
    p->RecordException("the residual", &e);
  } catch (...) {
    p->RecordException("the residual", nullptr);
  }
  return kFatal;
}

int JacobianFn(N_Vector u, N_Vector /*f*/, SUNMatrix jac, void* data, N_Vector, N_Vector) noexcept {
  auto* p = static_cast<Problem*>(data);
  try {
    WritePattern(p->system->Pattern(), jac);
    return p->system->Jacobian(NV_DATA_S(u), SM_DATA_S(jac));
  } catch (const std::exception& e) {
    p->RecordException("the Jacobian", &e);
  } catch (...) {
    p->RecordException("the Jacobian", nullptr);
  }
  return kFatal;
}

// Max and 2-norm of scale * r (scale may be null: ones); a NaN entry makes the max-norm NaN.
void ScaledNorms(const double* r, const double* scale, int n, double* max_norm, double* l2) {
  double m = 0.0, s = 0.0;
  for (int i = 0; i < n; ++i) {
    const double v = std::fabs(scale != nullptr ? scale[i] * r[i] : r[i]);
    m = std::isnan(v) ? v : std::max(m, v);
    s += v * v;
  }
  *max_norm = m;
  *l2 = std::sqrt(s);
}

}  // namespace

SolveResult Solve(NonlinearSystem& system, double* x, const NonlinearOptions& options) {
  const int n = system.Size();
  if (n < 1) throw Error("Solve: the nonlinear system has no unknowns");
  const std::string bad = CheckPattern(system.Pattern(), n);
  if (!bad.empty()) throw Error("Solve: Jacobian sparsity pattern: " + bad);
  auto check_size = [n](const std::vector<double>& v, const char* what) {
    if (!v.empty() && v.size() != static_cast<size_t>(n)) {
      throw Error(std::string("Solve: ") + what + " has " + std::to_string(v.size()) +
                  " entries, the system has " + std::to_string(n) + " unknowns");
    }
  };
  check_size(options.x_scale, "x_scale");
  check_size(options.f_scale, "f_scale");
  check_size(options.constraints, "constraints");

  SolveResult result;
  result.fnorm_tol =
      options.fnorm_tol > 0 ? options.fnorm_tol : std::cbrt(static_cast<double>(DBL_EPSILON));
  const double* fscale = options.f_scale.empty() ? nullptr : options.f_scale.data();

  Problem problem;
  problem.system = &system;
  problem.n = n;

  ContextPtr ctx = MakeContext();
  auto make_vector = [&]() {
    NVectorPtr v = MakeSerialVector(n, ctx.get());
    if (options.fast_kernels) InstallFastKernels(v.get());
    return v;
  };
  NVectorPtr u = make_vector();
  NVectorPtr r = make_vector();
  NVectorPtr uscale = make_vector();
  NVectorPtr fscale_v = make_vector();
  std::copy(x, x + n, NV_DATA_S(u.get()));
  N_VConst(1.0, uscale.get());
  N_VConst(1.0, fscale_v.get());
  if (!options.x_scale.empty()) {
    std::copy(options.x_scale.begin(), options.x_scale.end(), NV_DATA_S(uscale.get()));
  }
  if (fscale != nullptr) std::copy(fscale, fscale + n, NV_DATA_S(fscale_v.get()));

  // The initial norms, from our own evaluation (KINSOL does not report them).
  const int rc0 = ResidualFn(u.get(), r.get(), &problem);
  ScaledNorms(NV_DATA_S(r.get()), fscale, n, &result.initial_max_norm, &result.initial_l2_norm);
  if (rc0 != kOk) {
    result.flag = KIN_FIRST_SYSFUNC_ERR;
    result.flag_name = KinFlagName(result.flag);
    result.message =
        problem.callback_error.empty()
            ? "the residual failed at the initial guess (code " + std::to_string(rc0) + ")"
            : problem.callback_error;
    if (problem.nonfinite_index >= 0) {
      result.message += "; residual entry " + std::to_string(problem.nonfinite_index) +
                        " is not finite at the initial guess";
    }
    result.final_max_norm = result.initial_max_norm;
    result.final_l2_norm = result.initial_l2_norm;
    return result;
  }
  problem.nonfinite_index = -1;

  SolverMessages messages;
  KinMemoryPtr kmem = MakeKinMemory(ctx.get());
  void* mem = kmem.get();
  auto check = [&](int flag, const char* what) {
    if (flag >= 0) return;
    std::string text =
        std::string("KINSOL set-up: ") + what + " failed (" + KinFlagName(flag) + ")";
    if (!messages.last_error.empty()) text += ": " + messages.last_error;
    throw Error(text);
  };
  check(KINSetErrHandlerFn(mem, CaptureSolverMessage, &messages), "KINSetErrHandlerFn");
  check(KINInit(mem, ResidualFn, u.get()), "KINInit");
  check(KINSetUserData(mem, &problem), "KINSetUserData");
  MatrixPtr jac = MakeSparseMatrix(n, system.Pattern().nnz(), ctx.get());
  LinearSolverPtr klu = MakeKluSolver(u.get(), jac.get(), ctx.get());
  check(KINSetLinearSolver(mem, klu.get(), jac.get()), "KINSetLinearSolver");
  check(KINSetJacFn(mem, JacobianFn), "KINSetJacFn");
  check(KINSetNumMaxIters(mem, options.max_iterations), "KINSetNumMaxIters");
  check(KINSetMaxSetupCalls(mem, options.max_setup_calls), "KINSetMaxSetupCalls");
  check(KINSetFuncNormTol(mem, result.fnorm_tol), "KINSetFuncNormTol");
  if (options.step_tol > 0)
    check(KINSetScaledStepTol(mem, options.step_tol), "KINSetScaledStepTol");
  double max_step = options.max_newton_step;
  if (max_step <= 0) {
    // KINSOL's default, 1000 ||x_scale x0||_2 but at least 1, allows only a unit step from a zero
    // guess, and five such steps in a row end the solve (KIN_MXNEWT_5X_EXCEEDED) on any system
    // whose root is a few units away. Initialization often starts from zeros, so allow at least
    // 1000 per scaled unknown.
    const double guess_norm = N_VWL2Norm(u.get(), uscale.get());
    max_step = 1000.0 * std::max(guess_norm, std::sqrt(static_cast<double>(n)));
  }
  check(KINSetMaxNewtonStep(mem, max_step), "KINSetMaxNewtonStep");
  NVectorPtr constraints;
  if (!options.constraints.empty()) {
    constraints = make_vector();
    std::copy(options.constraints.begin(), options.constraints.end(), NV_DATA_S(constraints.get()));
    check(KINSetConstraints(mem, constraints.get()), "KINSetConstraints");
  }

  const int strategy = options.line_search ? KIN_LINESEARCH : KIN_NONE;
  const int flag = KINSol(mem, u.get(), strategy, uscale.get(), fscale_v.get());
  result.flag = flag;
  result.flag_name = KinFlagName(flag);
  KINGetNumNonlinSolvIters(mem, &result.iterations);
  KINGetNumFuncEvals(mem, &result.residual_evals);
  KINGetNumJacEvals(mem, &result.jacobian_evals);
  KINGetNumBacktrackOps(mem, &result.backtracks);

  std::copy(NV_DATA_S(u.get()), NV_DATA_S(u.get()) + n, x);
  // Judge convergence by the residual at the returned point, whatever KINSOL's path there.
  problem.callback_error.clear();
  const int rc1 = ResidualFn(u.get(), r.get(), &problem);
  ++result.residual_evals;
  ScaledNorms(NV_DATA_S(r.get()), fscale, n, &result.final_max_norm, &result.final_l2_norm);
  const bool flag_ok =
      flag == KIN_SUCCESS || flag == KIN_INITIAL_GUESS_OK || flag == KIN_STEP_LT_STPTOL;
  result.converged = flag_ok && rc1 == kOk && result.final_max_norm <= result.fnorm_tol;
  if (!result.converged) {
    std::string text = messages.last_error;
    auto append = [&text](const std::string& more) {
      if (!text.empty()) text += "; ";
      text += more;
    };
    if (!problem.callback_error.empty()) append(problem.callback_error);
    if (problem.nonfinite_index >= 0) {
      append("residual entry " + std::to_string(problem.nonfinite_index) + " was not finite");
    }
    if (flag_ok && result.final_max_norm > result.fnorm_tol) {
      append("stopped on a small step with scaled residual " + Num(result.final_max_norm) +
             " above the tolerance");
    }
    result.message = text;
  }
  return result;
}

}  // namespace netdae::sim
