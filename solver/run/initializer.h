// solver/run/initializer.h: the initial system (the DAE at t0, fixed start values and the netlist's
// initial equations) solved with KINSOL + KLU; when the full solve fails, Dynasty's multi-pass
// approach, then a homotopy; and a report a user can debug a failed initialization with.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "solver/compile/compiled_model.h"
#include "solver/run/simulator.h"

namespace netdae::run {

/// One solve of a subset of the initial system.
struct InitPass {
  std::string name;  // "full", "pass 1 (derivative unknowns only)", ..., "homotopy"
  std::vector<std::string> equations;
  std::vector<std::string> unknowns;
  long iterations = 0;
  double norm_before = 0.0;  // max-norm of the scaled residuals of the pass's equations
  double norm_after = 0.0;
  bool converged = false;
  std::string flag;
};

struct InitReport {
  bool ok = false;
  std::vector<double> y, yp;  // the consistent values (or the last iterate on failure)
  std::vector<InitPass> passes;
  std::vector<std::string> warnings;
  std::string failure;  // worst equations and the variables most likely to need a better start
  /// The --trace report: every pass, then warnings and the failure analysis.
  std::string Format() const;
};

struct InitOptions {
  double t0 = 0.0;
  /// Skip the full solve and go straight to the passes (tests of the multi-pass path).
  bool force_passes = false;
  long max_iterations = 100;
};

/// Initializes `inst` (its modes as they are) at t0 from the model's start values.
InitReport Initialize(compile::Instance& inst, const InitOptions& options);

/// Initializes `inst` at t0 with initial() true, the way a simulation starts: the relations and the
/// discrete equations are first settled at the start values (the initial system of a Modelica model
/// includes its discrete equations, so a mode machine such as a clutch's starts in the mode its
/// equations give, not in its start value), then the initial system is solved, and modes and
/// discrete equations are re-evaluated at the solution until none changes. Every solve's passes are
/// in the report, the later ones named "re-initialization N: ...".
InitReport InitializeModes(compile::Instance& inst, const InitOptions& options, int max_event_iterations);

/// Initializes a fresh instance with the given parameters (InitializeModes).
InitReport Initialize(std::shared_ptr<const compile::CompiledModel> model, const std::vector<double>& params,
                      const RunOptions& run_options);

}  // namespace netdae::run
