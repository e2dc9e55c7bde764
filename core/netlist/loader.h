// core/netlist/loader.h: netlist file -> built model: includes resolved, subsystems instantiated,
// parameters bound and unit-converted, the component tree flattened, every value range-checked.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/base/error.h"
#include "core/flatten/flat_system.h"
#include "core/model/component.h"
#include "core/model/registry.h"
#include "core/sym/expr.h"
#include "core/units/units.h"

namespace netdae::netlist {

/// The "experiment" of a netlist, in seconds, with defaults where the netlist is silent.
struct Experiment {
  double start = 0.0;
  double stop = 1.0;
  double interval = 0.0;      // output spacing; 0 when not given
  std::vector<double> times;  // explicit output times (strictly increasing, within [start, stop])
  double rtol = 1e-6;
  double atol = 1e-8;
  double max_step = 0.0;  // 0: no limit
  bool has_start = false, has_stop = false, has_interval = false, has_times = false;
  bool has_rtol = false, has_atol = false, has_max_step = false;
  Location where;  // the "experiment" object (empty if absent)
};

/// Options that change a netlist as it is loaded.
struct LoadOptions {
  /// `--set PATH=VALUE` overrides in order: a model parameter ("J_fw", "6.48 lbf*in*s^2"), a component or
  /// subsystem-instance parameter ("fw.J", "0.74"; "leg3.pump.D"), or a component's structural value
  /// ("s.exact", "true"). VALUE is read like a netlist value: a JSON number, true/false or list, else a
  /// string (a number with a unit or an expression).
  std::vector<std::pair<std::string, std::string>> sets;
};

/// A loaded, flattened model.
struct LoadedModel {
  std::string name;
  std::string description;
  std::string path;  // the netlist file as given
  std::shared_ptr<sym::Context> ctx;
  std::unique_ptr<model::Component> root;  // the component tree (instance "", type "model")
  flatten::FlatSystem flat;                // parameters bound (SI), start values and initial equations applied
  std::vector<double> parameter_values;    // flatten::EvaluateParameters(flat), already range-checked
  Experiment experiment;
  std::vector<std::string> outputs;   // validated variable paths; empty: the default set
  bool has_outputs = false;           // "outputs" was given (possibly empty)
  std::vector<std::string> warnings;  // located, e.g. "m.json:4:12: /parameters/x: parameter 'x' is set but never used"
};

/// Loads the netlist at `path` (includes resolved relative to each including file). Throws
/// netdae::Error, located by file, JSON Pointer and line:column, for every mistake in the netlist.
LoadedModel LoadModel(const std::string& path, const model::Registry& registry, const units::UnitSystem& units,
                      const LoadOptions& options = {});

/// LoadModel on text in memory; `virtual_path` names it in messages and anchors relative includes.
LoadedModel LoadModelFromString(const std::string& text, const std::string& virtual_path,
                                const model::Registry& registry, const units::UnitSystem& units,
                                const LoadOptions& options = {});

/// Splits a command-line "PATH=VALUE" at its first '='. Throws netdae::Error
/// "--set expects PATH=VALUE, got 'X'" when there is no '=' or PATH is empty.
std::pair<std::string, std::string> ParseSetArgument(const std::string& argument);

}  // namespace netdae::netlist
