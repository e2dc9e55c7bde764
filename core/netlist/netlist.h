// core/netlist/netlist.h: netlist format 1 as plain structs (what one JSON file says, every value
// with its Location), and the reader that checks a file's shape and JSON value types.
#pragma once

#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "core/base/error.h"
#include "core/model/component.h"
#include "core/netlist/json_locations.h"

namespace netdae::netlist {

/// The format version this reader understands ("netdae": 1).
inline constexpr int kFormatVersion = 1;

/// A JSON value the loader interprets later: a number, true/false, a string (a number with a unit,
/// an expression, or a structural string), a list of numbers, or a table (a list of rows of numbers).
struct Value {
  std::variant<double, bool, std::string, std::vector<double>, model::Table> data;
  Location where;
  bool plain_string = false;  // a string written without escapes (columns inside it are exact)

  /// The number, or null if the value is not one.
  const double* number() const { return std::get_if<double>(&data); }
  /// The string, or null if the value is not one.
  const std::string* string() const { return std::get_if<std::string>(&data); }
  /// "a number", "a string", "true/false", "a list of numbers", "a table".
  std::string KindName() const;
  /// The value as the component API takes structural values.
  model::StructuralValue Structural() const;
};

/// `name: value` in a "parameters" or "params" object.
struct ParameterDef {
  std::string name;
  Value value;
};

/// A "start" entry: `"w": "100 rpm"` (fixed) or `"w": {"value": 10, "fixed": false}` (a guess).
struct StartDef {
  std::string variable;  // relative to the component: "w", "flange_a.phi", "pump.w" in a subsystem
  Value value;
  bool fixed = true;
  Location where;
};

/// An Equations component's port: name -> domain ("rotational", "input", ...).
struct PortDef {
  std::string name;
  std::string domain;
  Location where;
};

/// An Equations component's variable: a bare name, or name -> {"unit", "start", "fixed"}.
struct VariableDef {
  std::string name;
  std::string unit;  // empty: not given
  std::optional<Value> start;
  bool fixed = true;  // a start value is an initial condition unless "fixed": false
  std::string description;
  Location where;
  Location unit_where;
};

/// An equation string `lhs = rhs` with where it was written.
struct EquationText {
  std::string text;
  Location where;
  bool plain_string = false;
};

/// The body of a component of type "Equations".
struct EquationsDef {
  std::vector<ParameterDef> parameters;
  std::vector<PortDef> ports;
  std::vector<VariableDef> variables;
  std::vector<EquationText> equations;
};

/// A component instance: `"fw": {"type": ..., "params": {...}, "start": {...}}`.
struct ComponentDef {
  std::string name;
  std::string type;
  std::string description;
  std::vector<ParameterDef> params;
  std::vector<StartDef> starts;
  std::optional<EquationsDef> custom;  // set exactly when type is "Equations"
  Location where;                      // the component's object
  Location type_where;                 // its "type" value
};

/// One connection set: two or more port paths.
struct ConnectionDef {
  std::vector<std::string> ports;
  std::vector<Location> port_where;
  Location where;
};

/// A subsystem port: exported name -> inner port path.
struct ExportDef {
  std::string name;
  std::string inner;
  Location where;
};

/// A reusable subsystem definition.
struct SubsystemDef {
  std::string name;
  std::string description;
  std::vector<ParameterDef> parameters;
  std::vector<ComponentDef> components;
  std::vector<ConnectionDef> connections;
  std::vector<ExportDef> ports;
  Location where;
};

/// An "initial" entry: `"lhs": value` (object form) or an equation string (list form).
struct InitialDef {
  bool is_equation = false;
  std::string lhs;             // object form
  std::optional<Value> value;  // object form
  EquationText equation;       // list form
  Location where;
};

/// An "include" entry: a library file path relative to the including file.
struct IncludeDef {
  std::string path;
  Location where;
};

/// The "experiment" object, values not yet converted or checked.
struct ExperimentDef {
  bool present = false;
  std::optional<Value> start, stop, interval, times, rtol, atol, max_step;
  Location where;
};

/// An "outputs" entry.
struct OutputDef {
  std::string path;
  Location where;
};

/// Everything one netlist file says.
struct Netlist {
  std::string file;
  std::string name;
  std::string description;
  std::vector<IncludeDef> includes;
  std::vector<ParameterDef> parameters;
  std::vector<ComponentDef> components;
  std::vector<ConnectionDef> connections;
  std::vector<SubsystemDef> subsystems;
  std::vector<InitialDef> initial;
  ExperimentDef experiment;
  bool has_outputs = false;
  std::vector<OutputDef> outputs;
  /// Top-level keys present, in file order, with their locations (for library-file checks).
  std::vector<std::pair<std::string, Location>> keys;
  /// Positions of every value, for locating errors raised after reading.
  JsonLocations locations;
};

/// Reads netlist text. `file` names it in messages and resolves includes. Throws netdae::Error for
/// bad JSON (at its line:column) and for values of the wrong JSON type, unknown keys (with a
/// suggestion), a missing or unsupported "netdae" version, or malformed names.
Netlist ReadNetlist(std::string_view text, const std::string& file);

/// Reads a netlist file. Throws netdae::Error "cannot read netlist file 'PATH': REASON".
Netlist ReadNetlistFile(const std::string& path);

/// The contents of a file, or throws netdae::Error "cannot read WHAT 'PATH': REASON" at `where`.
std::string ReadTextFile(const std::string& path, const std::string& what, const Location& where = {});

/// Checks that `text` is JSON without duplicate keys; returns the positions of its values. Throws
/// netdae::Error located in `file` otherwise (for JSON files that are not netlists, e.g. the schema).
JsonLocations CheckJsonText(std::string_view text, const std::string& file);

/// A value given outside a netlist (a command-line --set): a JSON number, true/false, list of numbers
/// or table as such, a JSON string literal as its contents, anything else as the text itself.
/// Throws netdae::Error at `where` for a list that is neither numbers nor rows of numbers.
Value ParseValueText(const std::string& text, const Location& where);

/// True for a name usable as a component, parameter, port or variable name: a letter or '_' and then
/// letters, digits or '_', and not a word of the expression syntax (time, pi, if, and, ...).
bool IsIdentifier(std::string_view name);

}  // namespace netdae::netlist
