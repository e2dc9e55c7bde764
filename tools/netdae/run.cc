// tools/netdae/run.cc: `netdae run MODEL.json [-o OUT.csv|OUT.h5] [--stop T] [--rtol R] [--atol A]
// [--set P=V]... [--stats] [--step-log STEPS.csv]`.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "solver/results/writers.h"
#include "tools/netdae/commands.h"
#include "tools/netdae/session.h"

namespace netdae::cli {

CLI::App* AddRun(CLI::App& app, RunArgs& args) {
  CLI::App* c = app.add_subcommand("run", "Simulate a netlist and write the results.");
  c->add_option("model", args.model, "netlist (.json)")->required();
  c->add_option("-o,--output", args.output, "result file, .csv or .h5 (default: MODEL_res.csv here)");
  c->add_option("--stop", args.stop, "stop time [s], overriding the experiment's");
  c->add_option("--rtol", args.rtol, "relative tolerance, overriding the experiment's");
  c->add_option("--atol", args.atol,
                "absolute tolerance, overriding the experiment's (each unknown's is this times its nominal)");
  c->add_option("--set", args.sets, "override a parameter: PATH=VALUE, e.g. fw.J=0.74 (repeatable)");
  c->add_flag("--stats", args.stats, "print solver statistics and where the time went");
  c->add_flag("-q,--quiet", args.quiet, "no progress line");
  c->add_option("--step-log", args.step_log,
                 "write every integrator step to this CSV file: time, size, order, error estimate, failures "
                 "before it, and the three unknowns limiting it");
  c->add_flag("--full-matrix", args.full_matrix,
              "factor IDA's whole iteration matrix, without eliminating the derivative-chain rows "
              "(der(phi) = w) first; for comparison");
  c->footer("Example: netdae run examples/two_inertias.json -o out.csv --set spring.c=200 --stats");
  return c;
}

namespace {

// The unknowns whose local error estimates weighed most, summed over the output points: where a
// model spends its steps (a stiff spring, a sharp friction law, a fast valve).
void PrintStepLimiters(const std::vector<double>& share, const std::vector<std::string>& names) {
  double total = 0.0;
  for (double v : share) total += v;
  if (!(total > 0) || share.size() != names.size()) return;
  std::vector<size_t> order(share.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  const size_t k = std::min<size_t>(5, order.size());
  std::partial_sort(order.begin(), order.begin() + k, order.end(),
                    [&](size_t a, size_t b) { return share[a] > share[b]; });
  std::cerr << "  step-size limiters (share of the weighted local error):";
  for (size_t i = 0; i < k; ++i) {
    std::cerr << (i ? ", " : " ") << names[order[i]] << " " << static_cast<int>(100.0 * share[order[i]] / total + 0.5)
              << " %";
  }
  std::cerr << "\n";
}

// A progress line on standard error, only on a terminal and only once the run has taken a second.
class Progress {
 public:
  Progress(double start, double stop, bool enabled)
      : start_(start), stop_(stop), enabled_(enabled && isatty(2)), t0_(std::chrono::steady_clock::now()) {}
  void Update(double t) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - t0_ < std::chrono::seconds(1) || now - last_ < std::chrono::milliseconds(200)) return;
    last_ = now;
    const double frac = stop_ > start_ ? (t - start_) / (stop_ - start_) : 1.0;
    std::fprintf(stderr, "\r  t = %.6g s of %.6g s (%3.0f%%)", t, stop_, 100.0 * frac);
    shown_ = true;
  }
  ~Progress() {
    if (shown_) std::fprintf(stderr, "\r%60s\r", "");
  }

 private:
  double start_, stop_;
  bool enabled_;
  bool shown_ = false;
  std::chrono::steady_clock::time_point t0_, last_;
};

}  // namespace

int RunRun(const RunArgs& args) {
  const Library lib = Library::Load();
  netlist::LoadOptions lo;
  lo.sets = ParseSets(args.sets);
  const Session s = OpenSession(lib, args.model, lo, /*compile=*/true);
  PrintWarnings(s.loaded.warnings);
  run::RunOptions ro = RunOptionsOf(s.loaded.experiment);
  if (args.stop >= 0) {
    if (args.stop <= ro.start) throw Error("--stop must be after the start time " + std::to_string(ro.start));
    ro.stop = args.stop;
    std::vector<double> kept;
    for (double t : ro.times)
      if (t <= ro.stop) kept.push_back(t);
    ro.times = kept;
  }
  if (args.rtol != -1.0) {
    if (!(args.rtol > 0 && args.rtol < 1)) throw Error("--rtol must be > 0 and < 1, got " + std::to_string(args.rtol));
    ro.rtol = args.rtol;
  }
  if (args.atol != -1.0) {
    if (!(args.atol > 0)) throw Error("--atol must be > 0, got " + std::to_string(args.atol));
    ro.atol = args.atol;
  }
  std::string out = args.output;
  if (out.empty()) out = std::filesystem::path(args.model).stem().string() + "_res.csv";

  ro.reduce_linear_system = !args.full_matrix;
  // The step log opens before the result file, so that a bad path leaves no result file behind.
  std::ofstream step_log;
  if (!args.step_log.empty()) {
    step_log.open(args.step_log);
    if (!step_log) throw Error("cannot write the step log " + args.step_log);
    step_log << "t [s],h [s],order,error_norm,restart,error_test_failures,convergence_failures,"
                "limiter_1,error_1,limiter_2,error_2,limiter_3,error_3\n";
    step_log.precision(10);
    const std::vector<std::string>& names = s.compiled->unknown_names();
    ro.step_observer = [&step_log, &names](const sim::StepInfo& i) {
      step_log << i.t << ',' << i.h << ',' << i.order << ',' << i.error_norm << ',' << (i.first_after_restart ? 1 : 0)
               << ',' << i.error_test_failures << ',' << i.convergence_failures;
      for (int k = 0; k < 3; ++k)
        step_log << ',' << (i.limiter[k] >= 0 ? names[i.limiter[k]] : "") << ',' << i.limiter_error[k];
      step_log << '\n';
    };
  }
  results::RunInfo info;
  info.model_name = s.loaded.name;
  for (size_t i = 0; i < s.loaded.flat.parameters.size(); ++i)
    info.parameters.emplace_back(s.loaded.flat.parameters[i].name, s.loaded.parameter_values[i]);
  std::unique_ptr<run::ResultSink> sink = results::OpenWriter(out, info);

  Progress progress(ro.start, ro.stop, !args.quiet);
  ro.progress = [&](double t) { progress.Update(t); };
  const run::RunResult r = run::Simulate(s.compiled, s.loaded.parameter_values, ro, *sink);
  PrintWarnings(r.init_warnings);  // e.g. consistent redundant initial conditions
  const double build = s.load_seconds + s.sort_seconds + s.compile_seconds;
  if (args.stats || !r.ok) {
    const auto& st = r.stats;
    std::cerr << "statistics:\n"
              << "  unknowns (IDA): " << s.compiled->Size() << " (" << s.compiled->NumStates() << " states)\n"
              << "  linear system (KLU): " << st.linear_system_size << " unknowns";
    if (st.linear_system_size > 0 && st.linear_system_size < s.compiled->Size())
      std::cerr << " (" << s.compiled->Size() - st.linear_system_size << " derivative-chain rows eliminated)";
    std::cerr << "\n"
              << "  steps: " << st.steps << "\n"
              << "  residual evaluations: " << st.residual_evals << "\n"
              << "  Jacobian evaluations: " << st.jacobian_evals << " (" << s.compiled->NumColors()
              << " colours)\n"
              << "  iteration matrices: " << st.iteration_matrices << " (" << st.iteration_matrices_reused
              << " rebuilt from saved dF/dy and dF/dy')\n"
              << "  Newton iterations: " << st.nonlinear_iterations << "\n"
              << "  Newton convergence failures: " << st.nonlinear_conv_failures << "\n"
              << "  error test failures: " << st.error_test_failures << "\n"
              << "  events: " << r.events << " (restarts made consistent without IDACalcIC: " << st.quick_restarts
              << ")\n"
              << "  time: build " << build << " s (load " << s.load_seconds << ", sort " << s.sort_seconds
              << ", compile " << s.compile_seconds << "), initialize " << r.init_seconds << " s, integrate "
              << r.integrate_seconds << " s\n";
    if (r.ok && r.integrate_seconds > 0)
      std::cerr << "  speed: " << (ro.stop - ro.start) / r.integrate_seconds << " simulated s per wall s\n";
    PrintStepLimiters(st.error_share, s.compiled->unknown_names());
  }
  if (!r.ok) {
    PrintError(r.message);
    std::cerr << "netdae: partial results (up to t = " << r.t_end << " s) are in " << out << "\n";
    return kExitSimFailure;
  }
  if (!args.quiet) std::cerr << "netdae: results written to " << out << "\n";
  return kExitOk;
}

}  // namespace netdae::cli
