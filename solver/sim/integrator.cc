// solver/sim/integrator.cc: the IDA + KLU set-up, the C callbacks into DaeSystem, and the result
// bookkeeping (statistics across re-initializations, messages for failures).
#include "solver/sim/integrator.h"

#include <ida/ida.h>
#include <ida/ida_ls.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <functional>
#include <limits>
#include <string>
#include <utility>

#include "core/base/error.h"
#include "solver/sim/csc_matrix.h"
#include "solver/sim/reduced_klu.h"
#include "solver/sim/sundials_raii.h"

namespace netdae::sim {
namespace {

std::string FlagName(int flag) {
  // IDAGetReturnFlagName mallocs the string it returns; the caller frees it.
  char* name = IDAGetReturnFlagName(flag);
  std::string out = name != nullptr ? name : "IDA flag " + std::to_string(flag);
  std::free(name);
  return out;
}

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

// The counters IDA resets on IDAReInit.
struct Counts {
  long steps = 0, residual_evals = 0, jacobian_evals = 0, linear_solver_setups = 0;
  long nonlinear_iterations = 0, nonlinear_conv_failures = 0, error_test_failures = 0;
  long root_evals = 0;
};

}  // namespace

struct Integrator::Impl {
  DaeSystem* system = nullptr;
  int n = 0;
  int num_roots = 0;
  bool has_id = false;
  bool check_finite = true;
  bool estimate_rates = false;
  bool has_algebraic = false;  // some id is 0
  double t_last = 0.0;  // time of the last returned state
  double t_init = 0.0;  // time of the last IDAInit / IDAReInit
  bool stepped_since_init = false;
  // The first step's size when none is carried into a restart (IntegratorOptions::initial_step,
  // 0 for IDA's estimate); the one the last Reinit carried (0: none); and what that first step was.
  double default_initial_step = 0.0;
  double carried_initial_step = 0.0;
  FirstStep first_step;
  std::vector<double> error_share;   // see IntegratorStats::error_share
  NVectorPtr scratch_e, scratch_w;
  // IDAReInit zeroes IDA's own counters, but the linear solver interface zeroes its Jacobian count
  // only when the next IDASolve or IDACalcIC starts; until then the old count must not be summed.
  bool solver_used_since_init = false;
  bool stop_time_set = false;
  double stop_time = 0.0;
  std::vector<double> init_y, init_yp;  // last (re)initial values, for CalcIC's retry
  std::vector<int> root_info;
  Counts base;  // totals from before the last IDAReInit
  long reinits = 0;
  int linear_system_size = 0;

  // Callback diagnostics, reported only if IDA then fails.
  std::string callback_error;  // a caught exception
  int nonfinite_index = -1;    // first residual entry found NaN or inf
  double nonfinite_t = 0.0;
  SolverMessages messages;

  // Owned SUNDIALS objects, in creation order (destroyed in reverse).
  ContextPtr ctx;
  NVectorPtr yy, yp, id, atol, constraints;
  MatrixPtr jac;
  LinearSolverPtr klu;
  IdaMemoryPtr mem;

  void* Mem() const { return mem.get(); }
  void Check(int flag, const char* what) const;
  Counts CurrentCounts() const;
  void ClearDiagnostics();
  std::string Diagnostics() const;
  void ReinitInternal(double t, const double* y, const double* yp);
  int TakeFirstStep(double tout, double* tret);
  void EstimateAlgebraicRates(double t);

  // The iteration matrix's parts dF/dy and dF/dy' on the pattern, kept for rebuilding it at
  // another cj (IntegratorOptions::reuse_jacobian); when they were evaluated (total steps); the
  // last JacobianFn call's t and cj, to tell the Newton iteration's second request at one point.
  bool reuse_jacobian = false;
  long jacobian_max_age = 0;
  std::vector<double> jac_y, jac_yp;
  bool saved_valid = false;
  long saved_step = 0;
  double last_call_t = std::numeric_limits<double>::quiet_NaN(), last_call_cj = 0.0;  // NaN: none yet
  long last_conv_failures = 0;
  long model_jacobians = 0, matrices_reused = 0;
  long TotalSteps() const;
  int EvaluateParts(double t, const double* y, const double* yp);
  int EvaluateAtCj(double t, double cj, const double* y, const double* yp, double* values);
  // A restart after a tick that changed only held inputs (Reinit with same_equations), made
  // consistent by QuickConsistentRestart instead of IDACalcIC where that converges.
  bool same_equations_restart = false;
  double rtol = 0.0;
  std::vector<double> atol_values;
  long quick_restarts = 0;
  bool EnsureRateSolver();
  bool FactorRateMatrix();
  void SolveAlgebraicRates(double t, const double* y, double* ypv);
  bool QuickConsistentRestart();
  int IterationMatrix(double t, double cj, const double* y, const double* yp, double* values);
  // IntegratorOptions::step_observer, and the failure totals at the last step it saw.
  std::function<void(const StepInfo&)> observer;
  long observed_error_test_failures = 0, observed_conv_failures = 0;
  void ObserveStep(bool first_after_restart);
  // |e_i| w_i of the last step in scratch_e (IDA's local error estimates and weights), or null.
  const double* WeightedErrors();
  int SolveObserved(double tout, double* tret);

  // EstimateAlgebraicRates' matrix and solver, made on first use.
  MatrixPtr rate_matrix;
  LinearSolverPtr rate_klu;
  NVectorPtr rate_x, rate_b;
  std::vector<double> id_values;

  // C callbacks: each catches everything and answers with a SUNDIALS return code.
  static int ResidualFn(sunrealtype t, N_Vector yy, N_Vector yp, N_Vector rr, void* data) noexcept;
  static int JacobianFn(sunrealtype t, sunrealtype cj, N_Vector yy, N_Vector yp, N_Vector rr,
                        SUNMatrix jac, void* data, N_Vector, N_Vector, N_Vector) noexcept;
  static int RootFn(sunrealtype t, N_Vector yy, N_Vector yp, sunrealtype* g, void* data) noexcept;
  void RecordException(const char* where, const std::exception* e) noexcept;
};

void Integrator::Impl::Check(int flag, const char* what) const {
  if (flag >= 0) return;
  std::string text = std::string("IDA set-up: ") + what + " failed (" + FlagName(flag) + ")";
  if (!messages.last_error.empty()) text += ": " + messages.last_error;
  throw Error(text);
}

Counts Integrator::Impl::CurrentCounts() const {
  Counts c;
  if (!solver_used_since_init) return c;
  void* m = Mem();
  IDAGetNumSteps(m, &c.steps);
  IDAGetNumResEvals(m, &c.residual_evals);
  IDAGetNumJacEvals(m, &c.jacobian_evals);
  IDAGetNumLinSolvSetups(m, &c.linear_solver_setups);
  IDAGetNumNonlinSolvIters(m, &c.nonlinear_iterations);
  IDAGetNumNonlinSolvConvFails(m, &c.nonlinear_conv_failures);
  IDAGetNumErrTestFails(m, &c.error_test_failures);
  if (num_roots > 0) IDAGetNumGEvals(m, &c.root_evals);
  return c;
}

void Integrator::Impl::ClearDiagnostics() {
  callback_error.clear();
  nonfinite_index = -1;
  messages.Clear();
}

std::string Integrator::Impl::Diagnostics() const {
  std::string text = messages.last_error;
  auto append = [&text](const std::string& more) {
    if (!text.empty()) text += "; ";
    text += more;
  };
  if (!callback_error.empty()) append(callback_error);
  if (nonfinite_index >= 0) {
    append("residual entry " + std::to_string(nonfinite_index) +
           " was not finite at t = " + Num(nonfinite_t));
  }
  return text;
}

void Integrator::Impl::ReinitInternal(double t, const double* y, const double* yp_values) {
  const Counts c = CurrentCounts();
  base.steps += c.steps;
  base.residual_evals += c.residual_evals;
  base.jacobian_evals += c.jacobian_evals;
  base.linear_solver_setups += c.linear_solver_setups;
  base.nonlinear_iterations += c.nonlinear_iterations;
  base.nonlinear_conv_failures += c.nonlinear_conv_failures;
  base.error_test_failures += c.error_test_failures;
  base.root_evals += c.root_evals;
  ++reinits;
  std::copy(y, y + n, NV_DATA_S(yy.get()));
  std::copy(yp_values, yp_values + n, NV_DATA_S(yp.get()));
  Check(IDAReInit(Mem(), t, yy.get(), yp.get()), "IDAReInit");
  init_y.assign(y, y + n);
  init_yp.assign(yp_values, yp_values + n);
  t_init = t_last = t;
  stepped_since_init = false;
  solver_used_since_init = false;
  first_step = {};
  // IDAReInit keeps the stop time in some SUNDIALS versions and not in others: set it again.
  if (stop_time_set && stop_time > t) Check(IDASetStopTime(Mem(), stop_time), "IDASetStopTime");
}

void Integrator::Impl::RecordException(const char* where, const std::exception* e) noexcept {
  try {
    callback_error =
        std::string(where) + " threw " +
        (e != nullptr ? std::string("'") + e->what() + "'" : "a non-standard exception");
  } catch (...) {
    // No memory for the text; the fatal return code still stops IDA.
  }
}

int Integrator::Impl::ResidualFn(sunrealtype t, N_Vector yy, N_Vector yp, N_Vector rr,
                                 void* data) noexcept {
  auto* impl = static_cast<Impl*>(data);
  try {
    const int rc = impl->system->Residual(t, NV_DATA_S(yy), NV_DATA_S(yp), NV_DATA_S(rr));
    if (rc != kOk || !impl->check_finite) return rc;
    const double* r = NV_DATA_S(rr);
    for (int i = 0; i < impl->n; ++i) {
      if (!std::isfinite(r[i])) {
        impl->nonfinite_index = i;
        impl->nonfinite_t = t;
        return kRecoverable;
      }
    }
    return kOk;
  } catch (const std::exception& e) {
    impl->RecordException("the residual", &e);
  } catch (...) {
    impl->RecordException("the residual", nullptr);
  }
  return kFatal;
}

int Integrator::Impl::JacobianFn(sunrealtype t, sunrealtype cj, N_Vector yy, N_Vector yp,
                                 N_Vector /*rr*/, SUNMatrix jac, void* data, N_Vector, N_Vector,
                                 N_Vector) noexcept {
  auto* impl = static_cast<Impl*>(data);
  try {
    WritePattern(impl->system->Pattern(), jac);
    return impl->IterationMatrix(t, cj, NV_DATA_S(yy), NV_DATA_S(yp), SM_DATA_S(jac));
  } catch (const std::exception& e) {
    impl->RecordException("the Jacobian", &e);
  } catch (...) {
    impl->RecordException("the Jacobian", nullptr);
  }
  return kFatal;
}

long Integrator::Impl::TotalSteps() const {
  long steps = 0;
  if (solver_used_since_init) IDAGetNumSteps(Mem(), &steps);
  return base.steps + steps;
}

// dF/dy is the model's Jacobian at cj = 0, dF/dy' its difference at cj = 1 (J is linear in cj).
int Integrator::Impl::EvaluateParts(double t, const double* y, const double* yp) {
  const size_t nnz = static_cast<size_t>(system->Pattern().nnz());
  jac_y.resize(nnz);
  jac_yp.resize(nnz);
  saved_valid = false;
  model_jacobians += 2;
  int rc = system->Jacobian(t, 0.0, y, yp, jac_y.data());
  if (rc != kOk) return rc;
  rc = system->Jacobian(t, 1.0, y, yp, jac_yp.data());
  if (rc != kOk) return rc;
  for (size_t k = 0; k < nnz; ++k) jac_yp[k] -= jac_y[k];
  saved_valid = true;
  saved_step = TotalSteps();
  return kOk;
}

// One sweep: the model's Jacobian at cj into values (which may be jac_y itself, at cj = 0), and
// dF/dy from it with the saved dF/dy', which moves slowly (it is constant where F is linear in y'
// with constant coefficients, as in J der(w) = tau).
int Integrator::Impl::EvaluateAtCj(double t, double cj, const double* y, const double* yp, double* values) {
  ++model_jacobians;
  const int rc = system->Jacobian(t, cj, y, yp, values);
  if (rc != kOk) {
    if (values == jac_y.data()) saved_valid = false;  // the saved dF/dy is overwritten
    return rc;
  }
  for (size_t k = 0; k < jac_y.size(); ++k) jac_y[k] = values[k] - cj * jac_yp[k];
  saved_step = TotalSteps();
  return kOk;
}

// IDA asks for a new iteration matrix when cj has moved by more than a quarter since the last
// (as h grows after a restart: one per doubling) and after a Newton convergence failure (with a
// smaller step, hence another cj); IDACalcIC asks again at the same point when its iteration
// stalls. The first kind is rebuilt from the saved parts; the other two, or parts older than
// jacobian_max_age steps, evaluate the model.
int Integrator::Impl::IterationMatrix(double t, double cj, const double* y, const double* yp, double* values) {
  if (!reuse_jacobian) {
    ++model_jacobians;
    return system->Jacobian(t, cj, y, yp, values);
  }
  long conv_failures = 0;
  if (solver_used_since_init) IDAGetNumNonlinSolvConvFails(Mem(), &conv_failures);
  const bool failed = conv_failures != last_conv_failures;
  last_conv_failures = conv_failures;
  const bool again = failed || (t == last_call_t && cj == last_call_cj);
  last_call_t = t;
  last_call_cj = cj;
  if (saved_valid && !again && TotalSteps() - saved_step < jacobian_max_age) {
    ++matrices_reused;
  } else if (saved_valid && !again) {
    return EvaluateAtCj(t, cj, y, yp, values);  // old parts: the matrix itself, evaluated
  } else {
    const int rc = EvaluateParts(t, y, yp);
    if (rc != kOk) return rc;
  }
  for (size_t k = 0; k < jac_y.size(); ++k) values[k] = jac_y[k] + cj * jac_yp[k];
  return kOk;
}

const double* Integrator::Impl::WeightedErrors() {
  if (IDAGetEstLocalErrors(Mem(), scratch_e.get()) != IDA_SUCCESS || IDAGetErrWeights(Mem(), scratch_w.get()) != IDA_SUCCESS)
    return nullptr;
  double* e = NV_DATA_S(scratch_e.get());
  const double* w = NV_DATA_S(scratch_w.get());
  for (int i = 0; i < n; ++i) e[i] = std::fabs(e[i] * w[i]);
  return e;
}

void Integrator::Impl::ObserveStep(bool first_after_restart) {
  StepInfo info;
  info.first_after_restart = first_after_restart;
  IDAGetCurrentTime(Mem(), &info.t);
  IDAGetLastStep(Mem(), &info.h);
  IDAGetLastOrder(Mem(), &info.order);
  const Counts c = CurrentCounts();
  const long etf = base.error_test_failures + c.error_test_failures;
  const long ncf = base.nonlinear_conv_failures + c.nonlinear_conv_failures;
  info.error_test_failures = etf - observed_error_test_failures;
  info.convergence_failures = ncf - observed_conv_failures;
  observed_error_test_failures = etf;
  observed_conv_failures = ncf;
  if (const double* we = WeightedErrors()) {
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
      const double v = we[i];
      sum += v * v;
      for (int k = 0; k < 3; ++k) {
        if (v > info.limiter_error[k] || info.limiter[k] < 0) {
          for (int j = 2; j > k; --j) {
            info.limiter[j] = info.limiter[j - 1];
            info.limiter_error[j] = info.limiter_error[j - 1];
          }
          info.limiter[k] = i;
          info.limiter_error[k] = v;
          break;
        }
      }
    }
    info.error_norm = std::sqrt(sum / n);
  }
  observer(info);
}

// IDA_NORMAL, one step at a time: past tout, IDA_NORMAL only interpolates back to it.
int Integrator::Impl::SolveObserved(double tout, double* tret) {
  const double dir = tout >= t_init ? 1.0 : -1.0;
  for (;;) {
    double tn = t_init;
    IDAGetCurrentTime(Mem(), &tn);
    if ((tn - tout) * dir >= 0) return IDASolve(Mem(), tout, tret, yy.get(), yp.get(), IDA_NORMAL);
    long before = 0, after = 0;
    IDAGetNumSteps(Mem(), &before);
    const int flag = IDASolve(Mem(), tout, tret, yy.get(), yp.get(), IDA_ONE_STEP);
    if (flag < 0) return flag;
    IDAGetNumSteps(Mem(), &after);
    if (after > before) ObserveStep(false);
    if (flag != IDA_SUCCESS) return flag;  // a root or the stop time
  }
}

int Integrator::Impl::RootFn(sunrealtype t, N_Vector yy, N_Vector yp, sunrealtype* g,
                             void* data) noexcept {
  auto* impl = static_cast<Impl*>(data);
  try {
    // IDA treats any nonzero return as fatal (IDA_RTFUNC_FAIL).
    return impl->system->Roots(t, NV_DATA_S(yy), NV_DATA_S(yp), g);
  } catch (const std::exception& e) {
    impl->RecordException("a root function", &e);
  } catch (...) {
    impl->RecordException("a root function", nullptr);
  }
  return kFatal;
}

Integrator::Integrator(DaeSystem& system, double t0, std::span<const double> y0,
                       std::span<const double> yp0, std::span<const double> id,
                       const IntegratorOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.system = &system;
  s.n = system.Size();
  const int n = s.n;
  if (n < 1) throw Error("Integrator: the system has no unknowns");
  const std::string bad = CheckPattern(system.Pattern(), n);
  if (!bad.empty()) throw Error("Integrator: Jacobian sparsity pattern: " + bad);
  auto check_size = [n](size_t size, const char* what) {
    if (size != static_cast<size_t>(n)) {
      throw Error(std::string("Integrator: ") + what + " has " + std::to_string(size) +
                  " entries, the system has " + std::to_string(n) + " unknowns");
    }
  };
  check_size(y0.size(), "y0");
  check_size(yp0.size(), "yp0");
  if (!id.empty()) check_size(id.size(), "the id vector");
  if (!options.atol_per_variable.empty()) {
    check_size(options.atol_per_variable.size(), "atol_per_variable");
  }
  if (!options.constraints.empty()) check_size(options.constraints.size(), "constraints");
  s.num_roots = system.NumRoots();
  if (!options.root_directions.empty() &&
      options.root_directions.size() != static_cast<size_t>(s.num_roots)) {
    throw Error("Integrator: root_directions has " +
                std::to_string(options.root_directions.size()) + " entries for " +
                std::to_string(s.num_roots) + " root functions");
  }
  if (options.suppress_algebraic_error && id.empty()) {
    throw Error("Integrator: suppress_algebraic_error needs the differential/algebraic id vector");
  }
  s.has_id = !id.empty();
  s.check_finite = options.check_finite_residual;
  s.rtol = options.rtol;
  if (options.atol_per_variable.empty()) s.atol_values.assign(static_cast<size_t>(n), options.atol);
  else s.atol_values = options.atol_per_variable;
  s.observer = options.step_observer;
  s.reuse_jacobian = options.reuse_jacobian && options.jacobian_max_age > 0;
  s.jacobian_max_age = options.jacobian_max_age;
  s.t_last = s.t_init = t0;
  s.init_y.assign(y0.begin(), y0.end());
  s.init_yp.assign(yp0.begin(), yp0.end());
  s.root_info.assign(static_cast<size_t>(s.num_roots), 0);

  s.ctx = MakeContext();
  SUNContext ctx = s.ctx.get();
  // Kernels go in before IDAInit: IDA clones its internal vectors from yy and copies the ops.
  auto make_vector = [&]() {
    NVectorPtr v = MakeSerialVector(n, ctx);
    if (options.fast_kernels) InstallFastKernels(v.get(), options.reduction_order);
    return v;
  };
  s.yy = make_vector();
  s.yp = make_vector();
  s.scratch_e = MakeSerialVector(n, ctx);
  s.scratch_w = MakeSerialVector(n, ctx);
  s.error_share.assign(n, 0.0);
  std::copy(y0.begin(), y0.end(), NV_DATA_S(s.yy.get()));
  std::copy(yp0.begin(), yp0.end(), NV_DATA_S(s.yp.get()));
  s.id_values.assign(id.begin(), id.end());
  s.has_algebraic = std::find(s.id_values.begin(), s.id_values.end(), 0.0) != s.id_values.end();
  s.estimate_rates = s.has_id && options.estimate_algebraic_rates;
  if (s.estimate_rates) {
    s.EstimateAlgebraicRates(t0);
    s.init_yp.assign(NV_DATA_S(s.yp.get()), NV_DATA_S(s.yp.get()) + n);
  }

  s.mem = MakeIdaMemory(ctx);
  void* mem = s.Mem();
  s.Check(IDASetErrHandlerFn(mem, CaptureSolverMessage, &s.messages), "IDASetErrHandlerFn");
  s.Check(IDAInit(mem, Impl::ResidualFn, t0, s.yy.get(), s.yp.get()), "IDAInit");
  if (options.atol_per_variable.empty()) {
    s.Check(IDASStolerances(mem, options.rtol, options.atol), "IDASStolerances");
  } else {
    s.atol = make_vector();
    std::copy(options.atol_per_variable.begin(), options.atol_per_variable.end(),
              NV_DATA_S(s.atol.get()));
    s.Check(IDASVtolerances(mem, options.rtol, s.atol.get()), "IDASVtolerances");
  }
  s.Check(IDASetUserData(mem, &s), "IDASetUserData");

  const SparsityPattern& pattern = system.Pattern();
  s.jac = MakeSparseMatrix(n, pattern.nnz(), ctx);
  ReductionPlan plan = ReductionPlan::Make(
      pattern, options.reduce_linear_system ? system.LinkRows() : std::span<const int>{});
  s.linear_system_size = plan.m;
  s.klu.reset(MakeReducedKluSolver(std::move(plan), s.jac.get(), ctx));
  s.Check(IDASetLinearSolver(mem, s.klu.get(), s.jac.get()), "IDASetLinearSolver");
  s.Check(IDASetJacFn(mem, Impl::JacobianFn), "IDASetJacFn");

  if (s.has_id) {
    s.id = make_vector();
    std::copy(id.begin(), id.end(), NV_DATA_S(s.id.get()));
    s.Check(IDASetId(mem, s.id.get()), "IDASetId");
  }
  if (options.suppress_algebraic_error) {
    s.Check(IDASetSuppressAlg(mem, SUNTRUE), "IDASetSuppressAlg");
  }
  if (!options.constraints.empty()) {
    s.constraints = make_vector();
    std::copy(options.constraints.begin(), options.constraints.end(),
              NV_DATA_S(s.constraints.get()));
    s.Check(IDASetConstraints(mem, s.constraints.get()), "IDASetConstraints");
  }
  if (options.max_num_steps > 0) {
    s.Check(IDASetMaxNumSteps(mem, options.max_num_steps), "IDASetMaxNumSteps");
  }
  if (options.max_step > 0) s.Check(IDASetMaxStep(mem, options.max_step), "IDASetMaxStep");
  if (options.min_step > 0) s.Check(IDASetMinStep(mem, options.min_step), "IDASetMinStep");
  if (options.initial_step > 0) {
    s.Check(IDASetInitStep(mem, options.initial_step), "IDASetInitStep");
    s.default_initial_step = options.initial_step;
  }
  if (options.max_order > 0) s.Check(IDASetMaxOrd(mem, options.max_order), "IDASetMaxOrd");
  if (options.max_nonlinear_iterations > 0) {
    s.Check(IDASetMaxNonlinIters(mem, options.max_nonlinear_iterations), "IDASetMaxNonlinIters");
  }
  if (options.max_convergence_failures > 0) {
    s.Check(IDASetMaxConvFails(mem, options.max_convergence_failures), "IDASetMaxConvFails");
  }
  if (options.max_error_test_failures > 0) {
    s.Check(IDASetMaxErrTestFails(mem, options.max_error_test_failures), "IDASetMaxErrTestFails");
  }
  if (options.ic_max_iterations > 0) {
    s.Check(IDASetMaxNumItersIC(mem, options.ic_max_iterations), "IDASetMaxNumItersIC");
  }
  if (options.ic_max_jacobians > 0) {
    s.Check(IDASetMaxNumJacsIC(mem, options.ic_max_jacobians), "IDASetMaxNumJacsIC");
  }
  if (options.ic_max_step_reductions > 0) {
    s.Check(IDASetMaxNumStepsIC(mem, options.ic_max_step_reductions), "IDASetMaxNumStepsIC");
  }
  if (s.num_roots > 0) {
    s.Check(IDARootInit(mem, s.num_roots, Impl::RootFn), "IDARootInit");
    if (!options.root_directions.empty()) {
      std::vector<int> directions = options.root_directions;  // IDA takes a non-const pointer
      s.Check(IDASetRootDirection(mem, directions.data()), "IDASetRootDirection");
    }
    if (!options.warn_inactive_roots) {
      s.Check(IDASetNoInactiveRootWarn(mem), "IDASetNoInactiveRootWarn");
    }
  }
  if (std::isfinite(options.stop_time)) SetStopTime(options.stop_time);
}

bool Integrator::Impl::EnsureRateSolver() {
  if (rate_matrix) return rate_klu != nullptr;
  SUNContext c = yy->sunctx;
  rate_matrix = MakeSparseMatrix(n, system->Pattern().nnz(), c);
  rate_x = MakeSerialVector(n, c);
  rate_b = MakeSerialVector(n, c);
  rate_klu = MakeKluSolver(rate_x.get(), rate_matrix.get(), c);
  if (SUNLinSolInitialize(rate_klu.get()) != SUNLS_SUCCESS) {
    rate_klu.reset();
    return false;
  }
  return true;
}

// [dF/dz | dF/dy'_d] from the saved parts, factored.
bool Integrator::Impl::FactorRateMatrix() {
  const SparsityPattern& pattern = system->Pattern();
  WritePattern(pattern, rate_matrix.get());
  double* m = SUNSparseMatrix_Data(rate_matrix.get());
  for (int j = 0; j < n; ++j)
    for (int64_t k = pattern.colptr[j]; k < pattern.colptr[j + 1]; ++k)
      m[k] = id_values[j] == 0.0 ? jac_y[k] : jac_yp[k];
  return SUNLinSolSetup(rate_klu.get(), rate_matrix.get()) == SUNLS_SUCCESS;
}

// With the factored rate matrix: the algebraic unknowns' y' (see EstimateAlgebraicRates).
void Integrator::Impl::SolveAlgebraicRates(double t, const double* y, double* ypv) {
  std::vector<double> r0(n), r1(n), y1(y, y + n);
  const double eps = 1e-7 * std::max(1.0, std::fabs(t));
  for (int j = 0; j < n; ++j)
    if (id_values[j] != 0.0) y1[j] += eps * ypv[j];
  if (system->Residual(t, y, ypv, r0.data()) != kOk || system->Residual(t + eps, y1.data(), ypv, r1.data()) != kOk)
    return;
  double* rhs = NV_DATA_S(rate_b.get());
  for (int i = 0; i < n; ++i) rhs[i] = -(r1[i] - r0[i]) / eps;
  if (SUNLinSolSolve(rate_klu.get(), rate_matrix.get(), rate_x.get(), rate_b.get(), 0.0) != SUNLS_SUCCESS) return;
  const double* x = NV_DATA_S(rate_x.get());
  for (int j = 0; j < n; ++j)
    if (!std::isfinite(x[j])) return;
  for (int j = 0; j < n; ++j)
    if (id_values[j] == 0.0) ypv[j] = x[j];
}

// IDA's predictor extrapolates every unknown with its y', but IDACalcIC computes y' of the states
// only; the algebraic unknowns keep theirs (zero at the start, the left limit's after an event).
// One that moves at the (re)start then fails the first error tests until h is below its tolerance
// over its rate (atol 1e-10 on a clutch torque rising at 50 N*m/s: 2e-12 s, beyond IDA's ten
// failures from its first step). Their rates follow from differentiating F = 0 along the
// solution: [dF/dz | dF/dy'_d] (z', y''_d) = -(dF/dy_d y'_d + dF/dt), z the algebraic unknowns and
// y_d the states, whose y' is known. The right-hand side is a difference quotient of F along
// (1, y'_d, 0); the matrix comes from the iteration matrix at cj = 0 and cj = 1. Where that fails
// (a singular matrix, a non-finite value) the rates stay as they were.
void Integrator::Impl::EstimateAlgebraicRates(double t) {
  if (!has_algebraic || !EnsureRateSolver()) return;
  const double* y = NV_DATA_S(yy.get());
  double* ypv = NV_DATA_S(yp.get());
  // The same parts serve the iteration matrices that follow (IntegratorOptions::reuse_jacobian).
  if (EvaluateParts(t, y, ypv) != kOk || !FactorRateMatrix()) return;
  SolveAlgebraicRates(t, y, ypv);
}

// After a tick that changed only held inputs the states hold and the unknowns that may jump are
// the algebraic z and the states' y'_d: F(y_d, z, y'_d) = 0 is solved for them by Newton's method
// with the matrix [dF/dz | dF/dy'_d], the rate estimate's, factored at the left limit and again
// at the iterate only when the correction shrinks less than tenfold (often F is linear in them,
// and one iteration is exact). Converged when the last correction, z's in IDA's weights and y'_d's
// over the first step to be tried, is below 1e-3 of the tolerance (IDA's own initial-condition
// test is 0.0033 with its own step scale), within eight iterations. Then the algebraic rates
// follow from the same factorization (where F is linear in the jumping unknowns) or one at the
// solution. Anything else falls back to IDACalcIC.
bool Integrator::Impl::QuickConsistentRestart() {
  if (!EnsureRateSolver()) return false;
  double* y = NV_DATA_S(yy.get());
  double* ypv = NV_DATA_S(yp.get());
  const double t = t_init;
  // dF/dy anew, dF/dy' kept across the tick (the same equations); slow contraction below
  // evaluates both.
  if (saved_valid ? EvaluateAtCj(t, 0.0, y, ypv, jac_y.data()) != kOk : EvaluateParts(t, y, ypv) != kOk) return false;
  if (!FactorRateMatrix()) return false;
  const double h_ref = carried_initial_step > 0 ? carried_initial_step : 1e-6;
  std::vector<double> r(n);
  double last_norm = HUGE_VAL;
  bool fresh = true;
  for (int it = 0; it < 8; ++it) {
    if (system->Residual(t, y, ypv, r.data()) != kOk) return false;
    double* rhs = NV_DATA_S(rate_b.get());
    for (int i = 0; i < n; ++i) rhs[i] = -r[i];
    if (SUNLinSolSolve(rate_klu.get(), rate_matrix.get(), rate_x.get(), rate_b.get(), 0.0) != SUNLS_SUCCESS)
      return false;
    const double* dx = NV_DATA_S(rate_x.get());
    double norm = 0.0;
    for (int j = 0; j < n; ++j) {
      if (!std::isfinite(dx[j])) return false;
      double e;
      if (id_values[j] == 0.0) {
        y[j] += dx[j];
        e = dx[j] / (rtol * std::fabs(y[j]) + atol_values[j]);
      } else {
        ypv[j] += dx[j];
        e = dx[j] * h_ref / (rtol * std::fabs(y[j]) + atol_values[j]);
      }
      norm += e * e;
    }
    norm = std::sqrt(norm / n);
    if (norm < 1e-3) {
      // More than one correction before this confirming one: F is nonlinear in the jumping
      // unknowns, and the rates need the matrix at the solution.
      if (estimate_rates && has_algebraic) {
        if (it >= 2 && (EvaluateParts(t, y, ypv) != kOk || !FactorRateMatrix())) return false;
        SolveAlgebraicRates(t, y, ypv);
      }
      return true;
    }
    // Slow contraction (the matrix is far from the one at the iterate): a fresh matrix, i.e.
    // Newton's method proper, for the next iteration; a growing correction on a fresh one fails.
    if (!(norm < last_norm) && fresh) return false;
    fresh = !(norm < 0.1 * last_norm);
    if (fresh && (EvaluateParts(t, y, ypv) != kOk || !FactorRateMatrix())) return false;
    last_norm = norm;
  }
  return false;
}

Integrator::~Integrator() = default;
Integrator::Integrator(Integrator&&) noexcept = default;
Integrator& Integrator::operator=(Integrator&&) noexcept = default;

int Integrator::Size() const { return impl_->n; }

double Integrator::t() const { return impl_->t_last; }

CalcIcResult Integrator::CalcIC(double tout1, double* y, double* yp) {
  Impl& s = *impl_;
  CalcIcResult result;
  if (!s.has_id) {
    result.flag = IDA_ILL_INPUT;
    result.flag_name = FlagName(IDA_ILL_INPUT);
    result.message = "CalcIC needs the differential/algebraic id vector";
    return result;
  }
  s.ClearDiagnostics();
  const bool quick = s.same_equations_restart;
  s.same_equations_restart = false;
  if (quick) {
    if (s.QuickConsistentRestart()) {
      ++s.quick_restarts;
      const std::vector<double> ycons(NV_DATA_S(s.yy.get()), NV_DATA_S(s.yy.get()) + s.n);
      const std::vector<double> ypcons(NV_DATA_S(s.yp.get()), NV_DATA_S(s.yp.get()) + s.n);
      s.ReinitInternal(s.t_init, ycons.data(), ypcons.data());
      --s.reinits;  // internal, not the caller's re-initialization
      if (y != nullptr) std::copy(ycons.begin(), ycons.end(), y);
      if (yp != nullptr) std::copy(ypcons.begin(), ypcons.end(), yp);
      result.ok = true;
      result.flag_name = FlagName(IDA_SUCCESS);
      return result;
    }
    // It moved the iterate in place; IDACalcIC starts again from the guess (init_y, init_yp).
    std::copy(s.init_y.begin(), s.init_y.end(), NV_DATA_S(s.yy.get()));
    std::copy(s.init_yp.begin(), s.init_yp.end(), NV_DATA_S(s.yp.get()));
  }
  s.solver_used_since_init = true;
  int flag = IDACalcIC(s.Mem(), IDA_YA_YDP_INIT, tout1);
  if (flag < 0 && flag != IDA_ILL_INPUT && flag != IDA_MEM_NULL && flag != IDA_NO_MALLOC) {
    // IDACalcIC may have moved its iterate: start the retry from the same guess.
    std::string first = FlagName(flag) + ": " + s.Diagnostics();
    const std::vector<double> guess_y = s.init_y;
    const std::vector<double> guess_yp = s.init_yp;
    s.ReinitInternal(s.t_init, guess_y.data(), guess_yp.data());
    --s.reinits;  // internal, not the caller's re-initialization
    s.ClearDiagnostics();
    IDASetLineSearchOffIC(s.Mem(), SUNTRUE);
    s.solver_used_since_init = true;
    flag = IDACalcIC(s.Mem(), IDA_YA_YDP_INIT, tout1);
    IDASetLineSearchOffIC(s.Mem(), SUNFALSE);
    result.retried_without_line_search = true;
    if (flag < 0) result.message = "with line search: " + first + "; without: ";
  }
  result.flag = flag;
  result.flag_name = FlagName(flag);
  if (flag < 0) {
    result.message += s.Diagnostics();
    return result;
  }
  s.Check(IDAGetConsistentIC(s.Mem(), s.yy.get(), s.yp.get()), "IDAGetConsistentIC");
  if (s.estimate_rates) {
    s.EstimateAlgebraicRates(s.t_init);
    const std::vector<double> ycopy(NV_DATA_S(s.yy.get()), NV_DATA_S(s.yy.get()) + s.n);
    const std::vector<double> ypcopy(NV_DATA_S(s.yp.get()), NV_DATA_S(s.yp.get()) + s.n);
    s.ReinitInternal(s.t_init, ycopy.data(), ypcopy.data());
    --s.reinits;  // internal, not the caller's re-initialization
  }
  const double* ycons = NV_DATA_S(s.yy.get());
  const double* ypcons = NV_DATA_S(s.yp.get());
  // TakeFirstStep's fallback restarts from here.
  s.init_y.assign(ycons, ycons + s.n);
  s.init_yp.assign(ypcons, ypcons + s.n);
  if (y != nullptr) std::copy(ycons, ycons + s.n, y);
  if (yp != nullptr) std::copy(ypcons, ypcons + s.n, yp);
  result.ok = true;
  return result;
}

AdvanceResult Integrator::AdvanceTo(double tout, double* y, double* yp) {
  Impl& s = *impl_;
  AdvanceResult result;
  auto copy_out = [&]() {
    const double* ycur = NV_DATA_S(s.yy.get());
    const double* ypcur = NV_DATA_S(s.yp.get());
    if (y != nullptr) std::copy(ycur, ycur + s.n, y);
    if (yp != nullptr) std::copy(ypcur, ypcur + s.n, yp);
  };
  // IDA refuses a first tout within round-off of t0 ("tout too close to t0": |tout - t0| below
  // 2 u (|t0| + |tout|), u the unit round-off); the answer is the initial state. Output times and
  // event times are rounded on their own (150000 * 1e-5 is 1.5000000000000002, a tick or a
  // crossing at 1.5), so an output can fall just past a restart.
  const double roundoff = 2.0 * std::numeric_limits<double>::epsilon() * (std::fabs(s.t_init) + std::fabs(tout));
  if (!s.stepped_since_init && std::fabs(tout - s.t_init) <= roundoff) {
    result.status = AdvanceStatus::kReachedTout;
    result.t = tout;
    result.flag_name = FlagName(IDA_SUCCESS);
    copy_out();
    return result;
  }
  s.ClearDiagnostics();
  double tret = s.t_last;
  s.solver_used_since_init = true;
  int flag = IDA_SUCCESS;
  if (!s.stepped_since_init) {
    flag = s.TakeFirstStep(tout, &tret);
    if (flag >= 0 && s.observer) s.ObserveStep(true);
    // Past tout already (or at a stop time at or past it): IDA_NORMAL interpolates back to tout.
    if (flag == IDA_TSTOP_RETURN && (tret - tout) * (tout - s.t_init) >= 0) flag = IDA_SUCCESS;
  }
  if (flag == IDA_SUCCESS) {
    flag = s.observer ? s.SolveObserved(tout, &tret) : IDASolve(s.Mem(), tout, &tret, s.yy.get(), s.yp.get(), IDA_NORMAL);
  }
  s.stepped_since_init = true;
  if (const double* we = flag >= 0 ? s.WeightedErrors() : nullptr) {
    for (int i = 0; i < s.n; ++i) s.error_share[i] += we[i];
  }
  result.flag = flag;
  result.flag_name = FlagName(flag);
  result.t = tret;
  s.t_last = tret;
  switch (flag) {
    case IDA_SUCCESS:
      result.status = AdvanceStatus::kReachedTout;
      break;
    case IDA_TSTOP_RETURN:
      result.status = AdvanceStatus::kReachedStopTime;
      s.stop_time_set = false;
      break;
    case IDA_ROOT_RETURN:
      result.status = AdvanceStatus::kRootFound;
      IDAGetRootInfo(s.Mem(), s.root_info.data());
      result.roots = s.root_info;
      break;
    default:
      result.status = AdvanceStatus::kFailed;
      result.message = s.Diagnostics();
      break;
  }
  copy_out();
  return result;
}

void Integrator::Reinit(double t, std::span<const double> y, std::span<const double> yp, double initial_step,
                        bool same_equations) {
  Impl& s = *impl_;
  if (y.size() != static_cast<size_t>(s.n) || yp.size() != static_cast<size_t>(s.n)) {
    throw Error("Integrator::Reinit: state has " + std::to_string(y.size()) + " / " +
                std::to_string(yp.size()) + " entries, the system has " + std::to_string(s.n));
  }
  s.ClearDiagnostics();
  if (!same_equations) s.saved_valid = false;
  s.same_equations_restart = same_equations && s.has_id;
  s.carried_initial_step = initial_step > 0 ? initial_step : 0.0;
  s.Check(IDASetInitStep(s.Mem(), initial_step > 0 ? initial_step : s.default_initial_step), "IDASetInitStep");
  s.ReinitInternal(t, y.data(), yp.data());
}

Integrator::FirstStep Integrator::FirstStepTaken() const { return impl_->first_step; }

// The first step after (re)initialization, alone (IDA_ONE_STEP takes the same step IDA_NORMAL
// would), to record its size. A carried initial step that fails even after IDA's own cuts (ten
// error test or convergence failures) is dropped: the restart is made again with IDA's estimate.
int Integrator::Impl::TakeFirstStep(double tout, double* tret) {
  int flag = IDASolve(Mem(), tout, tret, yy.get(), yp.get(), IDA_ONE_STEP);
  if (flag < 0 && carried_initial_step > 0 && callback_error.empty()) {
    carried_initial_step = 0.0;
    Check(IDASetInitStep(Mem(), default_initial_step), "IDASetInitStep");
    const std::vector<double> y0 = init_y, yp0 = init_yp;
    ReinitInternal(t_init, y0.data(), yp0.data());
    --reinits;  // internal, not the caller's re-initialization
    ClearDiagnostics();
    solver_used_since_init = true;
    *tret = t_init;
    flag = IDASolve(Mem(), tout, tret, yy.get(), yp.get(), IDA_ONE_STEP);
  }
  if (flag >= 0) {
    long failures = 0, conv_failures = 0;
    IDAGetNumErrTestFails(Mem(), &failures);
    IDAGetNumNonlinSolvConvFails(Mem(), &conv_failures);
    IDAGetLastStep(Mem(), &first_step.size);
    first_step.size = std::fabs(first_step.size);
    first_step.first_try = failures == 0 && conv_failures == 0;
  }
  return flag;
}

void Integrator::SetStopTime(double t_stop) {
  Impl& s = *impl_;
  s.Check(IDASetStopTime(s.Mem(), t_stop), "IDASetStopTime");
  s.stop_time_set = true;
  s.stop_time = t_stop;
}

void Integrator::ClearStopTime() {
  Impl& s = *impl_;
  if (!s.stop_time_set) return;
  // SUNDIALS 6.4 has no IDAClearStopTime; a stop time beyond any reachable time is the same.
  const double far = s.stop_time >= s.t_last ? std::numeric_limits<double>::max()
                                             : -std::numeric_limits<double>::max();
  s.Check(IDASetStopTime(s.Mem(), far), "IDASetStopTime");
  s.stop_time_set = false;
}

bool Integrator::GetDky(double t, int k, double* dky) const {
  const Impl& s = *impl_;
  // A vector wrapped around the caller's array (N_VMake_Serial does not copy or own it).
  NVectorPtr out(N_VMake_Serial(s.n, dky, s.ctx.get()));
  if (!out) return false;
  InstallFastKernels(out.get());
  return IDAGetDky(s.Mem(), t, k, out.get()) == IDA_SUCCESS;
}

std::vector<double> Integrator::WeightedLocalErrors() const {
  const double* we = impl_->WeightedErrors();
  return we != nullptr ? std::vector<double>(we, we + impl_->n) : std::vector<double>(static_cast<size_t>(impl_->n), 0.0);
}

IntegratorStats Integrator::Stats() const {
  const Impl& s = *impl_;
  const Counts c = s.CurrentCounts();
  IntegratorStats st;
  st.steps = s.base.steps + c.steps;
  st.residual_evals = s.base.residual_evals + c.residual_evals;
  st.jacobian_evals = s.model_jacobians;
  st.iteration_matrices = s.base.jacobian_evals + c.jacobian_evals;
  st.iteration_matrices_reused = s.matrices_reused;
  st.linear_solver_setups = s.base.linear_solver_setups + c.linear_solver_setups;
  st.nonlinear_iterations = s.base.nonlinear_iterations + c.nonlinear_iterations;
  st.nonlinear_conv_failures = s.base.nonlinear_conv_failures + c.nonlinear_conv_failures;
  st.error_test_failures = s.base.error_test_failures + c.error_test_failures;
  st.root_evals = s.base.root_evals + c.root_evals;
  st.reinits = s.reinits;
  st.quick_restarts = s.quick_restarts;
  st.linear_system_size = s.linear_system_size;
  void* m = s.Mem();
  IDAGetLastOrder(m, &st.last_order);
  IDAGetCurrentOrder(m, &st.current_order);
  IDAGetLastStep(m, &st.last_step);
  IDAGetCurrentStep(m, &st.current_step);
  IDAGetCurrentTime(m, &st.current_time);
  IDAGetActualInitStep(m, &st.actual_initial_step);
  st.error_share = s.error_share;
  return st;
}

}  // namespace netdae::sim
