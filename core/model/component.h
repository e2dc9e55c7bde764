// core/model/component.h: the component API. A component declares parameters, variables, ports
// and residual equations symbolically; subsystems are components made of child components.
#pragma once

#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <variant>
#include <vector>

#include "core/base/error.h"
#include "core/sym/expr.h"

namespace netdae::model {

/// Physical domains (acausal: across and through variables) and causal signal kinds.
enum class Domain { kRotational, kTranslational, kHydraulic, kRealInput, kRealOutput, kBooleanInput, kBooleanOutput };

struct DomainInfo {
  std::string_view name;          // "rotational", "input", ...
  std::string_view across;        // "phi" (empty for signals)
  std::string_view across_unit;   // "rad"
  std::string_view through;       // "tau"
  std::string_view through_unit;  // "N*m"
};
const DomainInfo& Info(Domain d);
bool IsPhysical(Domain d);
bool IsInput(Domain d);
bool IsOutput(Domain d);
/// Parses "rotational", "translational", "hydraulic", "input", "output", "boolean_input", "boolean_output".
std::optional<Domain> ParseDomain(std::string_view name);

/// Valid range of a parameter (closed or open at each end).
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;
  bool Contains(double v) const;
  /// "> 0", "[0, 1]", "any" ...
  std::string Describe() const;
};
Range Any();
Range Positive();
Range NonNegative();
Range Between(double lo, double hi);

struct ParameterSpec {
  std::string name;
  double default_value = 0.0;
  std::string unit;  // "1" for dimensionless
  std::string description;
  Range range;
};

struct VariableOptions {
  std::optional<double> start{};
  bool fixed = false;     // start is an initial condition, not a guess
  double nominal = 1.0;   // scale for tolerances and residual scaling
  bool output = false;    // part of the default result set
  bool discrete = false;  // changes only at events
};

struct VariableSpec {
  std::string name;  // local name ("w", or "flange_a.tau" for port variables)
  std::string unit;
  std::string description;
  VariableOptions options;
};

struct PortSpec {
  std::string name;
  Domain domain;
  std::string description;
};

/// A port's variables as symbolic expressions. Signals use `across` for their value.
struct Port {
  std::string path;  // qualified, e.g. "leg3.pump.flange_a"
  Domain domain;
  sym::Expr across;   // phi, s, p, or the signal value
  sym::Expr through;  // tau, f, q (bare for signals)
};

/// A structural value given by the netlist for a component: what parameters that shape the
/// equations (table data, lump counts, switches) need at construction time.
using Table = std::vector<std::vector<double>>;
using StructuralValue = std::variant<double, bool, std::string, std::vector<double>, Table>;

/// Where a component is built: its qualified name, the symbolic context, and the structural values
/// the netlist gave it. Passed to the constructor of every component.
class ComponentContext {
 public:
  ComponentContext(sym::Context& ctx, std::string instance, std::string type,
                   std::map<std::string, StructuralValue> structural = {}, Location where = {});

  sym::Context& sym() const { return *ctx_; }
  const std::string& instance() const { return instance_; }
  const std::string& type() const { return type_; }
  const Location& where() const { return where_; }
  /// The qualified name of a local name: "leg3.pump" + "w" -> "leg3.pump.w".
  std::string Qualify(std::string_view local) const;

  const std::map<std::string, StructuralValue>& structural() const { return structural_; }

 private:
  sym::Context* ctx_;
  std::string instance_;
  std::string type_;
  std::map<std::string, StructuralValue> structural_;
  Location where_;
};

/// Origin of an equation, for diagnostics.
struct EquationOrigin {
  std::string component;  // qualified instance name; empty for connection equations at top level
  std::string type;       // component type
  int index = -1;         // 0-based number within its component
  std::string text;       // source text as the component or user wrote it
};

struct ComponentEquation {
  sym::Equation eq;
  EquationOrigin origin;
};

/// A discrete event: when `condition` becomes true (it was false just before the event), the
/// discrete variables are assigned and states re-initialized, in order. A sampled clause fires at
/// t = start + k*interval instead (start and interval parameter expressions, evaluated per run).
/// Assigned values may read pre(v) and the current values of everything else.
struct WhenClause {
  sym::Expr condition;  // a Boolean expression (ignored when sampled)
  bool sampled = false;
  sym::Expr sample_start;
  sym::Expr sample_interval;
  std::vector<std::pair<sym::Expr, sym::Expr>> assignments;  // discrete variable := value
  std::vector<std::pair<sym::Expr, sym::Expr>> reinits;      // state := value
  EquationOrigin origin;
};

/// A discrete equation v := value, re-evaluated at every event iteration (and at initialization),
/// held between events: Modelica's equations for Boolean and Integer variables, e.g. the
/// stick/slip mode of a friction element. `value` may read pre() and continuous values.
struct DiscreteEquation {
  sym::Expr variable;
  sym::Expr value;
  EquationOrigin origin;
};

/// One connection set inside a component (a subsystem or the model root): port paths relative to
/// that component, as written.
struct ConnectionSpec {
  std::vector<std::string> ports;
  Location where;
};

class Registry;

/// Base of every component. Constructors declare everything; the sorter decides causality.
class Component {
 public:
  explicit Component(ComponentContext& ctx);
  virtual ~Component() = default;
  Component(const Component&) = delete;
  Component& operator=(const Component&) = delete;

  const std::string& instance() const { return instance_; }
  const std::string& type() const { return type_; }

  const std::vector<ParameterSpec>& parameter_specs() const { return parameter_specs_; }
  const std::vector<VariableSpec>& variable_specs() const { return variable_specs_; }
  const std::vector<PortSpec>& port_specs() const { return port_specs_; }
  const std::vector<ComponentEquation>& equations() const { return equations_; }
  const std::vector<ComponentEquation>& initial_equations() const { return initial_equations_; }
  const std::vector<WhenClause>& when_clauses() const { return when_clauses_; }
  const std::vector<DiscreteEquation>& discrete_equations() const { return discrete_equations_; }
  const std::vector<ConnectionSpec>& connections() const { return connections_; }
  const std::vector<std::unique_ptr<Component>>& children() const { return children_; }

  /// The symbolic parameter of a declared parameter (qualified name), or null if undeclared.
  std::optional<sym::Expr> ParameterExpr(std::string_view local) const;
  /// The symbolic variable of a declared variable (local name, e.g. "w" or "flange_a.tau").
  std::optional<sym::Expr> VariableExpr(std::string_view local) const;
  /// A declared or exported port by local name.
  const Port* FindPort(std::string_view local) const;
  /// A child by local name.
  Component* FindChild(std::string_view local) const;
  /// The structural values the netlist gave that the constructor never read (for warnings).
  std::vector<std::string> UnusedStructural() const;

  /// Adds a child component of a registered type (subsystems); `params` as structural values.
  Component& AddChild(const Registry& registry, const std::string& local_name, const std::string& type,
                      std::map<std::string, StructuralValue> structural = {}, Location where = {});
  /// Adopts an already built child (its instance name must be Qualify(local_name)).
  Component& AdoptChild(std::unique_ptr<Component> child);
  /// Connects ports given by paths relative to this component ("J1.flange_b", "flange_a").
  void Connect(std::vector<std::string> ports, Location where = {});
  /// Makes a child's port (path relative to this component) a port of this component.
  void ExportPort(const std::string& name, const std::string& inner_path, Location where = {});

 protected:
  /// Declares a parameter with its default (SI), unit, description and valid range.
  sym::Expr DeclareParameter(const std::string& name, double default_value, const std::string& unit,
                             const std::string& description, Range range = Any());
  /// Declares an internal variable.
  sym::Expr DeclareVariable(const std::string& name, const std::string& unit, const std::string& description,
                            VariableOptions options = {});
  /// Declares a physical or signal port; physical ports create "<port>.<across>" and "<port>.<through>".
  const Port& DeclarePort(const std::string& name, Domain domain, const std::string& description = "");
  /// Adds a residual equation; `text` is the source text for diagnostics (printed form if empty).
  void AddEquation(const sym::Equation& eq, std::string text = "");
  /// Adds an equation that holds only during initialization.
  void AddInitialEquation(const sym::Equation& eq, std::string text = "");
  /// when condition then v1 := e1; ...; reinit(x, e); end when. Assigned variables must be declared
  /// with VariableOptions::discrete; re-initialized ones must be states (appear under der()).
  void AddWhen(const sym::Expr& condition, std::vector<std::pair<sym::Expr, sym::Expr>> assignments,
               std::vector<std::pair<sym::Expr, sym::Expr>> reinits = {}, std::string text = "");
  /// A clause that fires at start + k*interval (k = 0, 1, ...): discrete controllers, samplers.
  void AddSampled(const sym::Expr& start, const sym::Expr& interval,
                  std::vector<std::pair<sym::Expr, sym::Expr>> assignments, std::string text = "");
  /// v := value at every event iteration (v declared with VariableOptions::discrete).
  void AddDiscreteEquation(const sym::Expr& v, const sym::Expr& value, std::string text = "");
  /// edge(b): b became true at this event. change(v): v differs from pre(v).
  static sym::Expr Edge(const sym::Expr& b) { return sym::And(b, sym::Not(sym::pre(b))); }
  static sym::Expr Change(const sym::Expr& v) { return sym::NotEqual(v, sym::pre(v)); }

  /// Structural values given by the netlist (read at construction).
  double GetNumber(const std::string& name, double default_value, const std::string& description);
  bool GetBool(const std::string& name, bool default_value, const std::string& description);
  std::string GetString(const std::string& name, const std::string& default_value, const std::string& description);
  Table GetTable(const std::string& name, const Table& default_value, const std::string& description);
  std::vector<double> GetVector(const std::string& name, const std::vector<double>& default_value,
                                const std::string& description);

  sym::Context& sym() const { return *sym_; }
  sym::Expr time() const { return sym_->Time(); }
  const ComponentContext& context() const { return context_; }

 private:
  const StructuralValue* Structural(const std::string& name, const std::string& expected);
  ComponentContext context_;
  sym::Context* sym_;
  std::string instance_;
  std::string type_;
  std::vector<ParameterSpec> parameter_specs_;
  std::vector<VariableSpec> variable_specs_;
  std::vector<PortSpec> port_specs_;
  std::map<std::string, sym::Expr, std::less<>> parameters_;
  std::map<std::string, sym::Expr, std::less<>> variables_;
  std::map<std::string, Port, std::less<>> ports_;
  std::vector<ComponentEquation> equations_;
  std::vector<ComponentEquation> initial_equations_;
  std::vector<WhenClause> when_clauses_;
  std::vector<DiscreteEquation> discrete_equations_;
  std::vector<ConnectionSpec> connections_;
  std::vector<std::unique_ptr<Component>> children_;
  // Local name -> child, so resolving a port path costs O(1) per segment with no string built.
  // The key views the tail of the child's own instance name, which lives as long as the child.
  std::unordered_map<std::string_view, Component*> child_index_;
  std::map<std::string, bool> structural_used_;

 public:
  /// Structural parameters the constructor asked for (name, description), for documentation.
  struct StructuralSpec {
    std::string name;
    std::string kind;  // "number", "bool", "string", "table", "vector"
    std::string description;
  };
  const std::vector<StructuralSpec>& structural_specs() const { return structural_specs_; }

 private:
  std::vector<StructuralSpec> structural_specs_;
};

/// Closest candidate within edit distance 2 (case-insensitive), or empty: for "did you mean".
std::string ClosestName(std::string_view name, const std::vector<std::string>& candidates);
/// " (did you mean 'x'?)" or "".
std::string DidYouMean(std::string_view name, const std::vector<std::string>& candidates);

}  // namespace netdae::model
