// solver/run/simulator.h: one simulation run: initialization, the IDA loop with output by
// interpolation, and event handling (mode updates, event iteration, consistent re-initialization).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "solver/compile/compiled_model.h"
#include "solver/sim/integrator.h"

namespace netdae::run {

/// Experiment settings, in SI.
struct RunOptions {
  double start = 0.0;
  double stop = 1.0;
  double interval = 0.0;      // output spacing; 0: 500 intervals
  std::vector<double> times;  // explicit output times (override interval)
  double rtol = 1e-6;
  double atol = 1e-8;  // scaled by each variable's nominal value
  double max_step = 0.0;
  int max_event_iterations = 20;
  /// See sim::IntegratorOptions::reduce_linear_system.
  bool reduce_linear_system = true;
  /// Called now and then with the simulated time, for progress display; may be empty.
  std::function<void(double t)> progress;
  /// Called after every integrator step (sim::IntegratorOptions::step_observer); may be empty.
  std::function<void(const sim::StepInfo&)> step_observer;
};

/// Receives the results as they are computed.
class ResultSink {
 public:
  virtual ~ResultSink() = default;
  virtual void Begin(const std::vector<compile::OutputSpec>& outputs) = 0;
  virtual void Row(double t, const std::vector<double>& values) = 0;
  /// `complete` is false when the run failed part-way; what was written stays valid.
  virtual void End(bool complete, const std::string& message) = 0;
};

/// A sink that keeps everything in memory (tests, batch metrics).
class MemorySink final : public ResultSink {
 public:
  void Begin(const std::vector<compile::OutputSpec>& outputs) override { outputs_ = outputs; }
  void Row(double t, const std::vector<double>& values) override {
    times_.push_back(t);
    rows_.push_back(values);
  }
  void End(bool complete, const std::string& message) override {
    complete_ = complete;
    message_ = message;
  }
  /// Column of output `name`; throws if absent.
  std::vector<double> Column(const std::string& name) const;
  const std::vector<double>& times() const { return times_; }
  const std::vector<std::vector<double>>& rows() const { return rows_; }
  const std::vector<compile::OutputSpec>& outputs() const { return outputs_; }
  bool complete() const { return complete_; }

 private:
  std::vector<compile::OutputSpec> outputs_;
  std::vector<double> times_;
  std::vector<std::vector<double>> rows_;
  bool complete_ = false;
  std::string message_;
};

/// A discrete variable that an event changed: its index in model().discrete(), its values before
/// the event (left limit) and after it.
struct DiscreteChange {
  int index = -1;
  double before = 0.0, after = 0.0;
};

struct RunResult {
  bool ok = false;
  std::string message;  // on failure: what happened, where, and the worst equations
  double t_end = 0.0;   // last time reached
  sim::IntegratorStats stats;
  long events = 0;
  std::vector<double> event_times;  // times of the events that changed something
  /// Per entry of event_times, the discrete variables whose value the event changed.
  std::vector<std::vector<DiscreteChange>> event_changes;
  std::vector<std::string> init_warnings;
  double init_seconds = 0.0;
  double integrate_seconds = 0.0;
};

/// Runs `model` with parameter values `params` (SI, indexed as the flat system's parameters).
RunResult Simulate(std::shared_ptr<const compile::CompiledModel> model, const std::vector<double>& params,
                   const RunOptions& options, ResultSink& sink);

/// The output times of an experiment: explicit times, or start..stop every interval.
std::vector<double> OutputTimes(const RunOptions& options);

}  // namespace netdae::run
