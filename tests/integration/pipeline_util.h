// tests/integration/pipeline_util.h: builds a model in C++ and runs it through the whole pipeline
// (flatten, sort, compile, simulate), for end-to-end tests of the engine.
#pragma once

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

}  // namespace netdae::testing
