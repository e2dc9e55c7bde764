// tools/netdae/session.h: what every subcommand shares: loading a netlist into a sorted, compiled
// model, and reporting errors the same way.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/model/registry.h"
#include "core/netlist/loader.h"
#include "core/units/units.h"
#include "solver/compile/compiled_model.h"
#include "solver/run/simulator.h"
#include "solver/structure/schedule.h"

namespace netdae::cli {

/// A netlist loaded, sorted and compiled, with the timings of each stage.
struct Session {
  netlist::LoadedModel loaded;
  structure::Schedule schedule;
  std::shared_ptr<const compile::CompiledModel> compiled;
  double load_seconds = 0.0;
  double sort_seconds = 0.0;
  double compile_seconds = 0.0;
};

/// The component library and the unit database (built once per command).
struct Library {
  model::Registry registry;
  std::shared_ptr<const units::UnitSystem> units;
  static Library Load();
};

/// Loads and sorts; compiles too when `compile` is set. Throws netdae::Error.
Session OpenSession(const Library& lib, const std::string& path, const netlist::LoadOptions& options, bool compile);

/// The run options of a loaded experiment.
run::RunOptions RunOptionsOf(const netlist::Experiment& e);

/// Prints "netdae: error: ..." on standard error.
void PrintError(const std::string& what);
/// Prints each warning as "netdae: warning: ...".
void PrintWarnings(const std::vector<std::string>& warnings);

}  // namespace netdae::cli
