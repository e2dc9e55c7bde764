// tests/integration/pipeline_util.h: builds a model in C++ and runs it through the whole pipeline
// (flatten, sort, compile, simulate), for end-to-end tests of the engine.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "components/register_all.h"
#include "core/flatten/flat_system.h"
#include "core/flatten/parameters.h"
#include "solver/compile/compiled_model.h"
#include "solver/run/simulator.h"
#include "solver/structure/sorter.h"

namespace netdae::testing {

class RootModel final : public model::Component {
 public:
  explicit RootModel(model::ComponentContext& ctx) : Component(ctx) {}
};

/// A model under construction: add children and connections to `root`, then Run.
struct Pipeline {
  std::shared_ptr<sym::Context> ctx = std::make_shared<sym::Context>();
  model::Registry lib = components::MakeLibrary();
  model::ComponentContext root_ctx{*ctx, "", "model"};
  RootModel root{root_ctx};
  flatten::Overrides overrides;
  flatten::FlatSystem flat;
  structure::Schedule schedule;
  std::shared_ptr<const compile::CompiledModel> compiled;

  model::Component& Add(const std::string& name, const std::string& type,
                        std::map<std::string, model::StructuralValue> structural = {}) {
    return root.AddChild(lib, name, type, std::move(structural));
  }
  void Connect(std::vector<std::string> ports) { root.Connect(std::move(ports)); }
  void Set(const std::string& param, double v) { overrides.parameters[param] = {sym::Expr(v), {}}; }
  void Start(const std::string& var, double v, bool fixed = true) { overrides.starts[var] = {v, fixed, {}}; }

  /// Flattens, sorts and compiles.
  void Build(const std::vector<std::string>& outputs = {}) {
    flat = flatten::Flatten(ctx, root, overrides);
    schedule = structure::Sort(flat);
    compiled = compile::CompiledModel::Compile(flat, schedule, outputs);
  }

  run::RunResult Run(const run::RunOptions& options, run::MemorySink& sink) {
    if (!compiled) Build();
    return run::Simulate(compiled, flatten::EvaluateParameters(flat), options, sink);
  }
};

/// Run options with tight tolerances (the tests compare with analytic answers).
inline run::RunOptions Options(double stop, double interval, double rtol = 1e-9, double atol = 1e-11) {
  run::RunOptions o;
  o.stop = stop;
  o.interval = interval;
  o.rtol = rtol;
  o.atol = atol;
  return o;
}

/// Value of a column at the output time nearest to t (which must be an output time).
inline double At(const run::MemorySink& sink, const std::string& name, double t) {
  const std::vector<double> col = sink.Column(name);
  const auto& times = sink.times();
  size_t best = 0;
  for (size_t i = 0; i < times.size(); ++i)
    if (std::fabs(times[i] - t) < std::fabs(times[best] - t)) best = i;
  EXPECT_NEAR(times[best], t, 1e-9) << name;
  return col[best];
}

/// The event time nearest to t, or NaN if there is none within 0.05 s.
inline double EventNear(const run::RunResult& r, double t) {
  double best = NAN;
  for (const double te : r.event_times)
    if (std::fabs(te - t) < 0.05 && !(std::fabs(te - t) >= std::fabs(best - t))) best = te;
  return best;
}

}  // namespace netdae::testing
