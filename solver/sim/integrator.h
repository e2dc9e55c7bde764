// solver/sim/integrator.h: Integrator, SUNDIALS IDA with the KLU sparse direct solver on a
// DaeSystem: consistent initial conditions, output by interpolation, roots, re-initialization.
#pragma once

#include <array>
#include <functional>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "solver/sim/dae_system.h"
#include "solver/sim/fast_nvector.h"

namespace netdae::sim {

/// One step IDA took and passed (IntegratorOptions::step_observer).
struct StepInfo {
  double t = 0.0;           // the time it reached
  double h = 0.0;           // its size
  int order = 0;            // its BDF order
  double error_norm = 0.0;  // the weighted RMS of its local error estimate (the test passes at <= 1)
  bool first_after_restart = false;
  long error_test_failures = 0;   // failed attempts before it (since the step before)
  long convergence_failures = 0;  // Newton iterations that failed before it
  /// The unknowns with the largest weighted local errors |e_i| w_i, largest first (-1: none).
  std::array<int, 3> limiter{-1, -1, -1};
  std::array<double, 3> limiter_error{0.0, 0.0, 0.0};
};

/// Integrator settings. Zero means "IDA's default" for every count and step size below.
struct IntegratorOptions {
  double rtol = 1e-6;
  /// Absolute tolerance for every variable, unless atol_per_variable is given.
  double atol = 1e-8;
  /// One absolute tolerance per variable (size DaeSystem::Size()); overrides atol when non-empty.
  std::vector<double> atol_per_variable;
  double max_step = 0.0;      // largest |h|
  double min_step = 0.0;      // smallest |h| before IDA gives up
  double initial_step = 0.0;  // first |h|; 0 lets IDA estimate it
  /// Steps IDA may take inside one AdvanceTo call (IDA counts per IDASolve call; its default 500
  /// is far too small for output intervals that span a long, stiff transient).
  long max_num_steps = 100000;
  int max_order = 0;  // 1..5
  int max_nonlinear_iterations = 0;
  int max_convergence_failures = 0;
  int max_error_test_failures = 0;
  /// Leave the algebraic variables (id 0) out of the local error test (IDASetSuppressAlg). Needs
  /// the id vector. Usually right for index-reduced models, whose algebraic variables can be poorly
  /// scaled; it also hides their errors, so it is off by default.
  bool suppress_algebraic_error = false;
  /// Give the algebraic variables (id 0) their rates y' at the start and after each CalcIC, from
  /// differentiating F = 0 (IDA's predictor uses them; left at zero or stale, an algebraic variable
  /// that moves fails the first error tests). Needs the id vector.
  bool estimate_algebraic_rates = true;
  /// Per variable: 0 free, 1 keep >= 0, 2 keep > 0, -1 keep <= 0, -2 keep < 0 (IDASetConstraints:
  /// a step whose corrector violates one is retried smaller). Empty: none.
  std::vector<double> constraints;
  /// Initial stop time (IDASetStopTime); infinite means none. See Integrator::SetStopTime.
  double stop_time = std::numeric_limits<double>::infinity();
  /// Per root function: +1 report only rising crossings, -1 only falling ones, 0 both. Empty:
  /// both for all. A root function that starts at exactly zero is made inactive until it moves
  /// away from zero (IDA's rule); IDA's warning about it is silenced unless this is set.
  std::vector<int> root_directions;
  bool warn_inactive_roots = false;
  /// Treat a non-finite residual value (NaN or inf from, say, sqrt of a negative) as a
  /// recoverable error, so IDA retries with a smaller step instead of diverging. Costs one pass
  /// over the residual per evaluation.
  bool check_finite_residual = true;
  /// netdae's optimized N_Vector kernels (see fast_nvector.h); off only to benchmark the stock
  /// ones.
  bool fast_kernels = true;
  /// Blocked: the norms IDA takes several times per step run up to 4x faster (see fast_nvector.h).
  ReductionOrder reduction_order = ReductionOrder::kBlocked;
  /// Eliminate the system's derivative-chain rows (DaeSystem::LinkRows, e.g. der(phi) = w) from
  /// the iteration matrix before KLU factors it (see reduced_klu.h); off factors the full matrix.
  bool reduce_linear_system = true;
  /// Rebuild IDA's iteration matrix J = dF/dy + cj dF/dy' from saved parts when IDA asks for a
  /// new one because cj changed, instead of evaluating the model's Jacobian again (CVODE's way
  /// with its saved Jacobian). The parts are evaluated anew when they are older than
  /// jacobian_max_age steps, after a Newton convergence failure, when IDACalcIC asks again at
  /// the same point, and at each restart that changed the equations.
  bool reuse_jacobian = true;
  long jacobian_max_age = 20;
  /// Called after every step IDA takes (it then steps one at a time, IDA_ONE_STEP, and
  /// interpolates at tout as IDA_NORMAL would: the same steps and results). Empty: none.
  std::function<void(const StepInfo&)> step_observer;
  /// IDACalcIC limits; 0 = IDA's defaults (10 Newton iterations, 4 Jacobians, 5 step reductions).
  int ic_max_iterations = 0;
  int ic_max_jacobians = 0;
  int ic_max_step_reductions = 0;
};

/// Counters since construction, summed over every Reinit (IDA itself resets them on IDAReInit),
/// and the step state at the last return.
struct IntegratorStats {
  long steps = 0;
  long residual_evals = 0;
  /// Evaluations of the model's Jacobian (DaeSystem::Jacobian, every colour), for IDA's iteration
  /// matrix and for the algebraic-rate estimate at (re)starts.
  long jacobian_evals = 0;
  /// Iteration matrices IDA asked for (IDAGetNumJacEvals), and how many of them were rebuilt
  /// from the saved dF/dy and dF/dy' without evaluating the model (IntegratorOptions::reuse_jacobian).
  long iteration_matrices = 0;
  long iteration_matrices_reused = 0;
  long linear_solver_setups = 0;
  long nonlinear_iterations = 0;
  long nonlinear_conv_failures = 0;
  long error_test_failures = 0;
  long root_evals = 0;
  long reinits = 0;
  /// Restarts after a sample tick (Reinit with same_equations) that CalcIC made consistent with
  /// its own Newton solve on [dF/dz | dF/dy'_d] rather than IDACalcIC.
  long quick_restarts = 0;
  int linear_system_size = 0;  // unknowns KLU factors: Size() less the eliminated chain rows
  int last_order = 0;         // order of the last successful step
  int current_order = 0;      // order to be tried next
  double last_step = 0.0;     // size of the last successful step
  double current_step = 0.0;  // size to be tried next
  double current_time = 0.0;  // IDA's internal time (ahead of the last output time)
  double actual_initial_step = 0.0;
  /// Per unknown, the weighted local error estimate |e_i|*w_i of the last step, summed over the
  /// returns of AdvanceTo: the unknowns with the largest shares are the ones limiting the step size.
  std::vector<double> error_share;
};

/// What AdvanceTo did.
enum class AdvanceStatus {
  kReachedTout,      // y, yp are the solution at tout (interpolated)
  kRootFound,        // y, yp are at the root time t < tout; roots says which function crossed
  kReachedStopTime,  // y, yp are at the stop time (which was before tout, or equal to it)
  kFailed,           // IDA gave up; y, yp are at the last time reached
};

struct AdvanceResult {
  AdvanceStatus status = AdvanceStatus::kFailed;
  /// The time y, yp refer to (tout, the root, the stop time, or where IDA stopped).
  double t = 0.0;
  /// kRootFound only: per root function, +1 crossed rising, -1 falling, 0 did not cross.
  std::vector<int> roots;
  int flag = 0;           // IDASolve's return value
  std::string flag_name;  // IDAGetReturnFlagName, e.g. "IDA_CONV_FAIL"
  /// kFailed only: IDA's own message ("At t = ... the corrector convergence failed repeatedly
  /// ..."), and what a callback reported (a thrown exception, a non-finite residual entry).
  std::string message;
  bool ok() const { return status != AdvanceStatus::kFailed; }
};

struct CalcIcResult {
  bool ok = false;
  int flag = 0;
  std::string flag_name;
  std::string message;
  /// The first attempt failed and the second, with IDA's line search off, was used.
  bool retried_without_line_search = false;
};

/// IDA + KLU on one DaeSystem. The system must outlive the integrator and is called from the
/// thread that calls the integrator. Movable, not copyable; everything SUNDIALS is owned inside.
class Integrator {
 public:
  /// Sets up IDA at t0 with y(t0) = y0 and y'(t0) = yp0. id marks each variable differential
  /// (1.0, y' appears) or algebraic (0.0); it may be empty, but CalcIC and
  /// suppress_algebraic_error need it. Throws netdae::Error on sizes that do not match the system
  /// or options IDA rejects.
  Integrator(DaeSystem& system, double t0, std::span<const double> y0, std::span<const double> yp0,
             std::span<const double> id, const IntegratorOptions& options = {});
  ~Integrator();
  Integrator(Integrator&&) noexcept;
  Integrator& operator=(Integrator&&) noexcept;
  Integrator(const Integrator&) = delete;
  Integrator& operator=(const Integrator&) = delete;

  int Size() const;

  /// Makes the state given at construction or the last Reinit consistent: solves for the
  /// algebraic y and the differential y' with the differential y held (IDACalcIC with
  /// IDA_YA_YDP_INIT); on failure retries from the same guess with the line search off. tout1 is
  /// the first output time: IDA takes its direction and scale from it, so it must differ from t.
  /// On success the integrator starts from the consistent values, which are also copied to y and
  /// yp when those are non-null.
  CalcIcResult CalcIC(double tout1, double* y = nullptr, double* yp = nullptr);

  /// Integrates towards tout (IDA_NORMAL: IDA steps past tout and interpolates back, so output
  /// times do not shorten the steps) and writes the state at the returned time into y and yp
  /// (either may be null). After kRootFound, call again with the same tout to go on (or Reinit).
  AdvanceResult AdvanceTo(double tout, double* y, double* yp);

  /// Restarts at (t, y, yp) after a discontinuity (IDAReInit): history, step size and order are
  /// dropped, the root functions and options stay. Follow with CalcIC if y may be inconsistent.
  /// initial_step > 0 is the size the first step after the restart is tried at (IDASetInitStep;
  /// the error test still decides, and if that first step fails altogether it is retried once from
  /// IDA's own estimate); 0 leaves it to IntegratorOptions::initial_step or IDA's estimate
  /// 0.5 / ||y'||, which after an event is often far smaller than the step IDA then accepts.
  /// same_equations: only inputs held between events changed (a sample tick), not a mode or a
  /// reinit, so the saved parts of the iteration matrix (IntegratorOptions::reuse_jacobian) may
  /// serve on; otherwise they are dropped.
  void Reinit(double t, std::span<const double> y, std::span<const double> yp, double initial_step = 0.0,
              bool same_equations = false);

  /// The first step since the last construction or Reinit: its size once taken (0 before), and
  /// whether it passed at the size first tried (no error test or convergence failure). A caller
  /// restarting at similar events can pass the size on as the next Reinit's initial_step.
  struct FirstStep {
    double size = 0.0;
    bool first_try = false;
  };
  FirstStep FirstStepTaken() const;

  /// IDA will not step past t_stop and AdvanceTo returns kReachedStopTime there. The stop time is
  /// used once: after it has been reached, integration beyond it needs no further call.
  void SetStopTime(double t_stop);
  /// Removes a stop time that has not been reached yet.
  void ClearStopTime();

  /// The k-th derivative (0 <= k <= current order) of IDA's interpolating polynomial at t; false
  /// if IDA refuses (t before the start of the last step, k too large). IDA 6.4 extrapolates
  /// beyond its current time without complaint, so keep t within the last step.
  bool GetDky(double t, int k, double* dky) const;

  /// Per variable, |estimated local error| * error weight for the last step: IDA's error test
  /// compares the WRMS norm of these (times an order-dependent constant) with 1, so the largest
  /// entries name the variables that limit the step size. Allocates; for diagnostics.
  std::vector<double> WeightedLocalErrors() const;

  IntegratorStats Stats() const;

  /// Time of the last returned state (t0 before the first AdvanceTo).
  double t() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace netdae::sim
