// core/netlist/loader.cc: netlist structs -> component tree -> FlatSystem, with includes, parameter
// scopes, --set, start values, initial equations, the experiment, outputs and warnings.
#include "core/netlist/loader.h"

#include <charconv>
#include <cmath>
#include <deque>
#include <filesystem>
#include <map>
#include <set>
#include <unordered_set>

#include "core/flatten/parameters.h"
#include "core/netlist/equations_component.h"
#include "core/netlist/netlist.h"
#include "core/netlist/values.h"
#include "core/sym/parser.h"

namespace netdae::netlist {

namespace {

namespace fs = std::filesystem;

std::string Quote(const std::string& s) { return "'" + s + "'"; }

std::string Number(double v) {
  if (std::isnan(v)) return "nan";  // to_chars would print the sign bit ("-nan")
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

// The model itself: the root of the component tree.
class RootComponent final : public model::Component {
 public:
  explicit RootComponent(model::ComponentContext& ctx) : Component(ctx) {}
};

// An instance of a netlist subsystem: its parameters are declared like a component's, so that they
// are qualified by instance ("leg3.K_x"), can be --set, and show in the flat system.
class SubsystemComponent final : public model::Component {
 public:
  explicit SubsystemComponent(model::ComponentContext& ctx) : Component(ctx) {}
  void AddParameter(const std::string& name, double default_value, const std::string& unit) {
    DeclareParameter(name, default_value, unit, "subsystem parameter");
  }
};

struct SubsystemEntry {
  const SubsystemDef* def;
  const Netlist* file;
};

// A --set value waiting for the instance (or model parameter) it names.
struct PendingSet {
  std::string path;
  Value value;
  bool used = false;
};

// Domain of a port for messages: "rotational", "input", ...
std::string DomainName(model::Domain d) { return std::string(model::Info(d).name); }

// Local names of a component's children.
std::vector<std::string> ChildNames(const model::Component& c) {
  std::vector<std::string> names;
  for (const auto& ch : c.children()) {
    const std::string& q = ch->instance();
    const auto dot = q.rfind('.');
    names.push_back(dot == std::string::npos ? q : q.substr(dot + 1));
  }
  return names;
}

// Every variable below `c`, as paths relative to it.
void CollectVariablePaths(const model::Component& c, const std::string& prefix, std::vector<std::string>& out) {
  for (const auto& vs : c.variable_specs()) out.push_back(prefix + vs.name);
  for (const auto& ch : c.children()) {
    const std::string& q = ch->instance();
    CollectVariablePaths(*ch, prefix + q.substr(q.rfind('.') + 1) + ".", out);
  }
}

// The declaration of variable `path` (relative to `c`, e.g. "w", "flange_a.phi", "pump.w").
const model::VariableSpec* FindVariableSpec(const model::Component& c, const std::string& path) {
  for (const auto& vs : c.variable_specs())
    if (vs.name == path) return &vs;
  const auto dot = path.find('.');
  if (dot == std::string::npos) return nullptr;
  const model::Component* child = c.FindChild(path.substr(0, dot));
  return child ? FindVariableSpec(*child, path.substr(dot + 1)) : nullptr;
}

class Loader {
 public:
  Loader(const model::Registry& registry, const units::UnitSystem& units, const LoadOptions& options)
      : registry_(registry), units_(units), options_(options) {}

  LoadedModel Load(const std::string& text, const std::string& path) {
    files_.push_back(ReadNetlist(text, path));
    const Netlist& main = files_.front();
    std::vector<std::pair<std::string, std::string>> chain{{Canonical(path), path}};
    RegisterSubsystems(main);
    ReadIncludes(main, chain);
    ReadSets();

    LoadedModel m;
    m.name = main.name;
    m.description = main.description;
    m.path = path;
    m.ctx = ctx_ = std::make_shared<sym::Context>();

    Scope model_scope;
    BindModelParameters(main, model_scope);

    model::ComponentContext rc(*ctx_, "", "model", {}, Location{path, "", 0, 0});
    auto root = std::make_unique<RootComponent>(rc);
    BuildBody(*root, main.components, main.connections, model_scope);
    CheckSetsUsed();

    try {
      m.flat = flatten::Flatten(ctx_, *root, overrides_);
    } catch (const Error& e) {
      throw LocateByComponent(e);
    }
    m.root = std::move(root);
    AddInitialEquations(main, model_scope, m.flat);
    m.parameter_values = flatten::EvaluateParameters(m.flat);
    flatten::CheckParameterRanges(m.flat, m.parameter_values);
    m.experiment = ReadExperiment(main.experiment);
    m.has_outputs = main.has_outputs;
    m.outputs = CheckOutputs(main, m.flat);
    m.warnings = m.flat.warnings;
    WarnUnused(m.flat, m.warnings);
    return m;
  }

 private:
  // ---- files ------------------------------------------------------------------------------------

  static std::string Canonical(const std::string& path) {
    std::error_code ec;
    const fs::path p = fs::weakly_canonical(fs::path(path), ec);
    return ec ? fs::path(path).lexically_normal().string() : p.string();
  }

  // Includes of `file`, depth first. `chain` holds (canonical, as shown) of the files being read.
  void ReadIncludes(const Netlist& file, std::vector<std::pair<std::string, std::string>>& chain) {
    for (const IncludeDef& inc : file.includes) {
      const fs::path resolved = (fs::path(file.file).parent_path() / inc.path).lexically_normal();
      const std::string shown = resolved.string();
      const std::string canonical = Canonical(shown);
      for (const auto& [c, name] : chain) {
        if (c != canonical) continue;
        std::string names;
        bool on = false;
        for (const auto& [c2, n2] : chain) {
          on = on || c2 == canonical;
          if (on) names += n2 + " -> ";
        }
        throw Error("cyclic include: " + names + shown, inc.where);
      }
      if (!loaded_.insert(canonical).second) continue;  // already read through another include
      files_.push_back(ReadNetlist(ReadTextFile(shown, "included file", inc.where), shown));
      const Netlist& lib = files_.back();
      for (const auto& [key, where] : lib.keys) {
        static const std::set<std::string> kLibraryKeys = {"$schema",     "netdae",  "name",
                                                           "description", "include", "subsystems"};
        if (!kLibraryKeys.count(key)) {
          throw Error("an included file holds only subsystems (and includes): " + Quote(key) +
                          " is not allowed here (it is included from " + file.file + ")",
                      where);
        }
      }
      RegisterSubsystems(lib);
      chain.emplace_back(canonical, shown);
      ReadIncludes(lib, chain);
      chain.pop_back();
    }
  }

  void RegisterSubsystems(const Netlist& file) {
    for (const SubsystemDef& s : file.subsystems) {
      if (s.name == EquationsComponent::kType)
        throw Error("'Equations' is the custom component type and cannot name a subsystem", s.where);
      const auto [it, fresh] = subsystems_.emplace(s.name, SubsystemEntry{&s, &file});
      if (!fresh) {
        throw Error(
            "subsystem " + Quote(s.name) + " is defined twice (first at " + it->second.def->where.Format() + ")",
            s.where);
      }
    }
  }

  // Fills in line:column for an error raised with only a JSON Pointer, or with the pointer of a
  // value inside the component but the line:column of the component itself (what a constructor
  // does when it appends "/params/x" to its own location).
  Error Relocate(const Error& e, const Location& component) const {
    Location w = e.where();
    const bool stale =
        w.line == 0 || (w.pointer != component.pointer && w.line == component.line && w.column == component.column);
    // A top-level instance is already named by the pointer; keep the instance only where it adds
    // something (inside a subsystem, where one definition serves several instances).
    if (!w.pointer.empty() && w.component.find('.') == std::string::npos) w.component.clear();
    for (const Netlist& f : files_) {
      if (f.file != w.file) continue;
      const JsonPosition p = f.locations.Find(w.pointer);
      if (stale && p.line > 0) {
        w.line = p.line;
        w.column = p.column;
      }
      break;
    }
    return Error(e.message(), w);
  }

  // Errors the flattener raises name a component instance: point them at its netlist entry.
  Error LocateByComponent(const Error& e) const {
    if (!e.where().pointer.empty() || e.where().component.empty()) return e;
    auto it = instance_where_.find(e.where().component);
    return it == instance_where_.end() ? e : e.WithLocation(it->second);
  }

  // ---- --set ------------------------------------------------------------------------------------

  void ReadSets() {
    for (const auto& [path, text] : options_.sets) {
      PendingSet s;
      s.path = path;
      s.value = ParseValueText(text, Location{"--set " + path + "=" + text, "", 0, 0});
      if (path.empty()) throw Error("--set expects PATH=VALUE, got '=" + text + "'");
      sets_.push_back(std::move(s));
    }
  }

  // The --set values that name `instance` (qualified) or, for instance "", model parameters.
  std::vector<PendingSet*> SetsFor(const std::string& instance) {
    std::vector<PendingSet*> out;
    for (PendingSet& s : sets_) {
      const auto dot = s.path.rfind('.');
      const std::string owner = dot == std::string::npos ? "" : s.path.substr(0, dot);
      if (owner == instance) out.push_back(&s);
    }
    return out;
  }

  static std::string SetKey(const PendingSet& s) {
    const auto dot = s.path.rfind('.');
    return dot == std::string::npos ? s.path : s.path.substr(dot + 1);
  }

  // Merges the --set values for `instance` into its "params" (replacing what the netlist says).
  std::vector<ParameterDef> WithSets(const std::string& instance, std::vector<ParameterDef> params) {
    for (PendingSet* s : SetsFor(instance)) {
      s->used = true;
      const std::string key = SetKey(*s);
      bool replaced = false;
      for (ParameterDef& p : params) {
        if (p.name != key) continue;
        p.value = s->value;
        replaced = true;
      }
      if (!replaced) params.push_back({key, s->value});
    }
    return params;
  }

  void CheckSetsUsed() const {
    for (const PendingSet& s : sets_) {
      if (s.used) continue;
      std::vector<std::string> names;
      for (int i = 0; i < ctx_->NumParameters(); ++i) names.push_back(ctx_->ParameterName(i));
      throw Error("no parameter " + Quote(s.path) + model::DidYouMean(s.path, names), s.value.where);
    }
  }

  // ---- parameters -------------------------------------------------------------------------------

  void BindModelParameters(const Netlist& main, Scope& scope) {
    for (const ParameterDef& p : main.parameters) scope.Add(p.name, ctx_->Parameter(p.name));
    std::map<std::string, const PendingSet*> sets;
    for (PendingSet* s : SetsFor("")) {
      for (const ParameterDef& p : main.parameters) {
        if (p.name != s->path) continue;
        s->used = true;
        sets[p.name] = s;
      }
    }
    for (const ParameterDef& p : main.parameters) {
      const std::string what = "parameter " + Quote(p.name);
      Scalar s = ParseScalar(p.value, *ctx_, units_, scope, "", what);
      Location where = p.value.where;
      if (auto it = sets.find(p.name); it != sets.end()) {
        Scalar set = ParseScalar(it->second->value, *ctx_, units_, scope, s.unit, what);
        // A bare number is SI of the same dimension: the written unit still describes it.
        if (set.unit.empty()) set.unit = s.unit;
        s = set;
        where = it->second->value.where;
      }
      scope.SetUnit(p.name, s.unit);
      overrides_.model_parameters.push_back({p.name, {SIUnitOf(s.unit), s.value, where}});
    }
  }

  std::string SIUnitOf(const std::string& unit) const { return unit.empty() ? "" : units_.SIUnit(unit); }

  // ---- components -------------------------------------------------------------------------------

  void BuildBody(model::Component& owner, const std::vector<ComponentDef>& components,
                 const std::vector<ConnectionDef>& connections, const Scope& scope) {
    for (const ComponentDef& def : components) BuildInstance(owner, def, scope);
    for (const ConnectionDef& c : connections) {
      CheckConnection(owner, c);
      owner.Connect(c.ports, c.where);
    }
  }

  void BuildInstance(model::Component& owner, const ComponentDef& def, const Scope& scope) {
    const std::string qualified = owner.instance().empty() ? def.name : owner.instance() + "." + def.name;
    const std::vector<ParameterDef> params = WithSets(qualified, def.params);
    instance_where_[qualified] = def.where;
    instance_type_[qualified] = def.type;

    std::map<std::string, model::StructuralValue> structural;
    for (const ParameterDef& p : params) structural[p.name] = p.value.Structural();
    model::ComponentContext cc(*ctx_, qualified, def.type, structural, def.where);
    std::unique_ptr<model::Component> comp;
    if (def.type == EquationsComponent::kType) {
      std::unique_ptr<EquationsComponent> eq;
      try {
        eq = std::make_unique<EquationsComponent>(cc, *def.custom, units_, scope);
      } catch (const Error& e) {
        throw Relocate(e, def.where);
      }
      for (const auto& [name, binding] : eq->bindings()) overrides_.parameters[name] = binding;
      comp = std::move(eq);
      ApplyParams(*comp, params, scope);
    } else if (auto sub = subsystems_.find(def.type); sub != subsystems_.end()) {
      comp = BuildSubsystem(cc, def, *sub->second.def, params, scope);
    } else if (const model::ComponentType* type = registry_.Find(def.type)) {
      try {
        comp = type->factory(cc);
      } catch (const Error& e) {
        throw Relocate(e, def.where);
      }
      ApplyParams(*comp, params, scope);
    } else {
      std::vector<std::string> names = registry_.Names();
      for (const auto& [name, entry] : subsystems_) names.push_back(name);
      names.push_back(std::string(EquationsComponent::kType));
      throw Error("unknown component type " + Quote(def.type) + model::DidYouMean(def.type, names), def.type_where);
    }
    ApplyStarts(*comp, def.starts);
    owner.AdoptChild(std::move(comp));
  }

  void ApplyParams(const model::Component& comp, const std::vector<ParameterDef>& params, const Scope& scope) {
    for (const ParameterDef& p : params) {
      const model::ParameterSpec* spec = nullptr;
      for (const auto& ps : comp.parameter_specs())
        if (ps.name == p.name) spec = &ps;
      const std::string self = Quote(comp.instance()) + " (" + comp.type() + ")";
      if (spec) {
        const Scalar s =
            ParseScalar(p.value, *ctx_, units_, scope, spec->unit, "parameter " + Quote(p.name) + " of " + self);
        overrides_.parameters[comp.instance() + "." + p.name] = {s.value, p.value.where};
        continue;
      }
      // A structural value the constructor asked for. (Component::UnusedStructural() cannot tell:
      // it records only the names that were read, so it never lists one that was not.)
      bool asked = false;
      for (const auto& ss : comp.structural_specs()) asked = asked || ss.name == p.name;
      if (asked) continue;
      std::vector<std::string> names;
      for (const auto& ps : comp.parameter_specs()) names.push_back(ps.name);
      for (const auto& ss : comp.structural_specs()) names.push_back(ss.name);
      throw Error("component " + self + " has no parameter " + Quote(p.name) + model::DidYouMean(p.name, names),
                  p.value.where);
    }
  }

  void ApplyStarts(const model::Component& comp, const std::vector<StartDef>& starts) {
    for (const StartDef& s : starts) {
      const model::VariableSpec* spec = FindVariableSpec(comp, s.variable);
      if (!spec) {
        std::vector<std::string> names;
        CollectVariablePaths(comp, "", names);
        throw Error("component " + Quote(comp.instance()) + " (" + comp.type() + ") has no variable " +
                        Quote(s.variable) + model::DidYouMean(s.variable, names),
                    s.where);
      }
      const double v = ParseStartValue(s.value, units_, spec->unit,
                                       "start value of " + Quote(s.variable) + " of " + Quote(comp.instance()));
      overrides_.starts[comp.instance() + "." + s.variable] = {v, s.fixed, s.value.where};
    }
  }

  std::unique_ptr<model::Component> BuildSubsystem(model::ComponentContext& cc, const ComponentDef& use,
                                                   const SubsystemDef& def, const std::vector<ParameterDef>& params,
                                                   const Scope& scope) {
    for (size_t i = 0; i < subsystem_stack_.size(); ++i) {
      if (subsystem_stack_[i] != def.name) continue;
      std::string names;
      for (size_t k = i; k < subsystem_stack_.size(); ++k) names += subsystem_stack_[k] + " -> ";
      throw Error("subsystem " + Quote(def.name) + " contains itself: " + names + def.name, use.type_where);
    }
    if (use.custom) throw Error("internal: Equations body on a subsystem", use.where);
    subsystem_stack_.push_back(def.name);
    auto sub = std::make_unique<SubsystemComponent>(cc);
    const std::string& q = cc.instance();
    const std::string self = Quote(q) + " (" + def.name + ")";

    // Instance values are read in the scope that instantiates the subsystem.
    std::map<std::string, const ParameterDef*> given;
    for (const ParameterDef& p : params) {
      bool known = false;
      for (const ParameterDef& d : def.parameters) known = known || d.name == p.name;
      if (!known) {
        std::vector<std::string> names;
        for (const ParameterDef& d : def.parameters) names.push_back(d.name);
        throw Error(
            "subsystem " + Quote(def.name) + " has no parameter " + Quote(p.name) + model::DidYouMean(p.name, names),
            p.value.where);
      }
      given[p.name] = &p;
    }
    Scope own(&scope);
    for (const ParameterDef& d : def.parameters) own.Add(d.name, ctx_->Parameter(q + "." + d.name));
    for (const ParameterDef& d : def.parameters) {
      const std::string what = "parameter " + Quote(d.name) + " of " + self;
      Scalar s = ParseScalar(d.value, *ctx_, units_, own, "", what);
      Location where = d.value.where;
      if (auto it = given.find(d.name); it != given.end()) {
        Scalar set = ParseScalar(it->second->value, *ctx_, units_, scope, s.unit, what);
        if (set.unit.empty()) set.unit = s.unit;  // a bare number is SI of the default's dimension
        s = set;
        where = it->second->value.where;
      }
      own.SetUnit(d.name, s.unit);
      sub->AddParameter(d.name, s.value.IsConstant() ? s.value.ConstantValue() : 0.0, SIUnitOf(s.unit));
      overrides_.parameters[q + "." + d.name] = {s.value, where};
    }
    BuildBody(*sub, def.components, def.connections, own);
    for (const ExportDef& e : def.ports) sub->ExportPort(e.name, e.inner, e.where);
    subsystem_stack_.pop_back();
    return sub;
  }

  // ---- connections ------------------------------------------------------------------------------

  // The flattener makes the same checks; doing them here lets each message point at the path.
  static const model::Port* ResolvePort(const model::Component& owner, const std::string& path, const Location& where) {
    const model::Component* cur = &owner;
    std::string rest = path;
    for (auto d = rest.find('.'); d != std::string::npos; d = rest.find('.')) {
      const std::string head = rest.substr(0, d);
      const model::Component* next = cur->FindChild(head);
      if (!next) {
        throw Error("connection to " + Quote(path) + ": no component " + Quote(head) +
                        (cur->instance().empty() ? "" : " in " + Quote(cur->instance())) +
                        model::DidYouMean(head, ChildNames(*cur)),
                    where);
      }
      cur = next;
      rest = rest.substr(d + 1);
    }
    if (cur == &owner) {
      if (const model::Port* p = owner.FindPort(rest)) return p;
      std::string hint;
      if (const model::Component* child = owner.FindChild(rest)) {
        for (const auto& ps : child->port_specs()) hint += (hint.empty() ? "" : ", ") + Quote(ps.name);
        hint = " (" + Quote(rest) + " is a component" + (hint.empty() ? " without ports" : " with ports " + hint) + ")";
      } else {
        hint = model::DidYouMean(rest, ChildNames(owner));
      }
      throw Error("connection to " + Quote(path) + ": a port path is 'component.port'" + hint, where);
    }
    if (const model::Port* p = cur->FindPort(rest)) return p;
    std::vector<std::string> names;
    for (const auto& ps : cur->port_specs()) names.push_back(ps.name);
    throw Error("connection to " + Quote(path) + ": " + Quote(cur->instance()) + " (" + cur->type() + ") has no port " +
                    Quote(rest) + model::DidYouMean(rest, names),
                where);
  }

  static void CheckConnection(const model::Component& owner, const ConnectionDef& c) {
    if (c.ports.size() < 2) {
      throw Error("a connection set needs two or more ports, got " + std::to_string(c.ports.size()), c.where);
    }
    std::vector<const model::Port*> ports;
    for (size_t k = 0; k < c.ports.size(); ++k) {
      const model::Port* p = ResolvePort(owner, c.ports[k], c.port_where[k]);
      for (size_t i = 0; i < ports.size(); ++i) {
        if (ports[i]->across.node() != p->across.node()) continue;
        throw Error("port " + Quote(c.ports[k]) +
                        (c.ports[i] == c.ports[k] ? " appears twice" : " is the same port as " + Quote(c.ports[i])) +
                        " in this connection set",
                    c.port_where[k]);
      }
      const model::Domain da = ports.empty() ? p->domain : ports[0]->domain, db = p->domain;
      if ((model::IsPhysical(da) || model::IsPhysical(db)) && da != db) {
        throw Error("cannot connect " + Quote(c.ports[0]) + " (" + DomainName(da) + ") to " + Quote(c.ports[k]) + " (" +
                        DomainName(db) + "): ports of different domains",
                    c.port_where[k]);
      }
      ports.push_back(p);
    }
  }

  // ---- after flattening -------------------------------------------------------------------------

  sym::NameResolver ModelResolver(const Scope& scope, const flatten::FlatSystem& flat) const {
    return [&scope, &flat](std::string_view name) -> std::optional<sym::Expr> {
      if (const Scope::Entry* e = scope.Find(name)) return e->param;
      const std::string n(name);
      const sym::Expr v = flat.ctx->FindVariable(n);
      if (!v.IsBare()) return v;
      const sym::Expr p = flat.ctx->FindParameter(n);
      if (!p.IsBare()) return p;
      std::vector<std::string> names = scope.Names();
      for (const auto& fv : flat.variables) names.push_back(fv.name);
      throw Error("unknown variable or parameter " + Quote(n) + model::DidYouMean(name, names));
    };
  }

  void AddInitialEquations(const Netlist& main, const Scope& scope, flatten::FlatSystem& flat) const {
    const sym::NameResolver resolve = ModelResolver(scope, flat);
    int index = 0;
    for (const InitialDef& d : main.initial) {
      sym::Equation eq{};
      std::string text;
      if (d.is_equation) {
        text = d.equation.text;
        try {
          eq = sym::ParseEquation(*flat.ctx, text, resolve);
        } catch (const Error& e) {
          RethrowParseError(e, "equation", text, d.equation.where, d.equation.plain_string);
        }
      } else {
        sym::Expr lhs;
        try {
          lhs = sym::ParseExpression(*flat.ctx, d.lhs, resolve);
        } catch (const Error& e) {
          RethrowParseError(e, "expression", d.lhs, d.where, false);
        }
        std::string unit;
        if (lhs.Is(sym::Op::kVar)) unit = flat.variables[lhs.index()].unit;
        if (lhs.Is(sym::Op::kDer) && lhs.arg(0).Is(sym::Op::kVar) && !flat.variables[lhs.arg(0).index()].unit.empty())
          unit = "(" + flat.variables[lhs.arg(0).index()].unit + ")/s";
        const Value& v = *d.value;
        sym::Expr rhs;
        if (const double* x = v.number()) {
          rhs = sym::Expr(*x);
          text = d.lhs + " = " + Number(*x);
        } else if (const std::string* s = v.string()) {
          text = d.lhs + " = " + *s;
          if (IsQuantityText(units_, *s)) {
            rhs = sym::Expr(ParseStartValue(v, units_, unit, "initial value of " + Quote(d.lhs)));
          } else {
            try {
              rhs = sym::ParseExpression(*flat.ctx, *s, resolve);
            } catch (const Error& e) {
              RethrowParseError(e, "expression", *s, v.where, v.plain_string);
            }
          }
        } else {
          throw Error("initial value of " + Quote(d.lhs) +
                          " must be a number, a number with a unit or an expression, got " + v.KindName(),
                      v.where);
        }
        eq = lhs == rhs;
      }
      model::EquationOrigin origin{"", "initial", index++, text};
      flat.initial_equations.push_back({eq, origin, false});
    }
  }

  double Seconds(const Value& v, const std::string& key, bool time) const {
    if (const double* d = v.number()) return *d;
    const std::string* s = v.string();
    if (!time || !s) {
      throw Error("\"" + key + "\" must be a number" +
                      std::string(time ? " (seconds) or a time with a unit (\"10 min\")" : "") + ", got " +
                      v.KindName(),
                  v.where);
    }
    return ParseStartValue(v, units_, "s", "\"" + key + "\"");
  }

  Experiment ReadExperiment(const ExperimentDef& d) const {
    Experiment e;
    if (!d.present) return e;
    e.where = d.where;
    if (d.start) e.start = Seconds(*d.start, "start", true), e.has_start = true;
    if (d.stop) e.stop = Seconds(*d.stop, "stop", true), e.has_stop = true;
    if (d.interval) e.interval = Seconds(*d.interval, "interval", true), e.has_interval = true;
    if (d.rtol) e.rtol = Seconds(*d.rtol, "rtol", false), e.has_rtol = true;
    if (d.atol) e.atol = Seconds(*d.atol, "atol", false), e.has_atol = true;
    if (d.max_step) e.max_step = Seconds(*d.max_step, "max_step", true), e.has_max_step = true;
    if (!(e.stop > e.start)) {
      throw Error("\"stop\" (" + Number(e.stop) + ") must be greater than \"start\" (" + Number(e.start) + ")",
                  d.stop ? d.stop->where : d.start->where);
    }
    if (d.interval && !(e.interval > 0))
      throw Error("\"interval\" must be > 0, got " + Number(e.interval), d.interval->where);
    if (d.rtol && !(e.rtol > 0)) throw Error("\"rtol\" must be > 0, got " + Number(e.rtol), d.rtol->where);
    if (d.atol && !(e.atol > 0)) throw Error("\"atol\" must be > 0, got " + Number(e.atol), d.atol->where);
    if (d.max_step && !(e.max_step >= 0))
      throw Error("\"max_step\" must be >= 0 (0: no limit), got " + Number(e.max_step), d.max_step->where);
    if (d.times) {
      if (d.interval) throw Error("give either \"interval\" or \"times\", not both", d.times->where);
      const auto* xs = std::get_if<std::vector<double>>(&d.times->data);
      if (!xs) {
        throw Error("\"times\" must be a list of output times in seconds, got " + d.times->KindName(), d.times->where);
      }
      if (xs->empty()) throw Error("\"times\" must list at least one output time", d.times->where);
      const Netlist& main = files_.front();
      for (size_t i = 0; i < xs->size(); ++i) {
        const Location at = main.locations.At(d.times->where.pointer + "/" + std::to_string(i));
        const double t = (*xs)[i];
        if (i > 0 && !(t > (*xs)[i - 1])) {
          throw Error("\"times\" must be strictly increasing: " + Number(t) + " follows " + Number((*xs)[i - 1]), at);
        }
        if (t < e.start || t > e.stop) {
          throw Error("output time " + Number(t) + " is outside [start, stop] = [" + Number(e.start) + ", " +
                          Number(e.stop) + "]",
                      at);
        }
      }
      e.times = *xs;
      e.has_times = true;
    }
    return e;
  }

  std::vector<std::string> CheckOutputs(const Netlist& main, const flatten::FlatSystem& flat) const {
    std::vector<std::string> out;
    std::vector<std::string> names;
    for (const OutputDef& o : main.outputs) {
      if (flat.FindVariable(o.path) < 0) {
        if (names.empty())
          for (const auto& v : flat.variables) names.push_back(v.name);
        throw Error("no variable " + Quote(o.path) + " to output" + model::DidYouMean(o.path, names), o.where);
      }
      if (std::find(out.begin(), out.end(), o.path) != out.end())
        throw Error("output " + Quote(o.path) + " is listed twice", o.where);
      out.push_back(o.path);
    }
    return out;
  }

  // Parameters the netlist sets that no equation reads, directly or through another parameter.
  void WarnUnused(const flatten::FlatSystem& flat, std::vector<std::string>& warnings) const {
    std::vector<bool> used(flat.parameters.size(), false);
    std::unordered_set<const sym::Node*> seen;
    std::vector<const sym::Node*> stack;
    auto visit = [&](const sym::Expr& e) {
      if (e.IsBare()) return;
      stack.push_back(e.node());
      while (!stack.empty()) {
        const sym::Node* n = stack.back();
        stack.pop_back();
        if (!seen.insert(n).second) continue;
        if (n->op == sym::Op::kParam && !used[n->index]) {
          used[n->index] = true;
          visit_binding_.push_back(n->index);
        }
        for (int i = 0; i < n->nargs; ++i) stack.push_back(n->args[i]);
      }
    };
    for (const auto& e : flat.equations) visit(e.eq.Lhs()), visit(e.eq.Rhs());
    for (const auto& e : flat.initial_equations) visit(e.eq.Lhs()), visit(e.eq.Rhs());
    for (const auto& w : flat.when_clauses) {
      if (w.sampled) visit(w.sample_start), visit(w.sample_interval);
      else visit(w.condition);
      for (const auto& [v, value] : w.assignments) visit(value);
      for (const auto& [v, value] : w.reinits) visit(value);
    }
    for (const auto& d : flat.discrete_equations) visit(d.value);
    while (!visit_binding_.empty()) {
      const int i = visit_binding_.back();
      visit_binding_.pop_back();
      visit(flat.parameters[i].binding);
    }
    std::set<std::string> said;
    for (size_t i = 0; i < flat.parameters.size(); ++i) {
      const flatten::FlatParameter& p = flat.parameters[i];
      if (used[i] || p.where.file.empty()) continue;
      std::string what = "parameter " + Quote(p.name);
      if (!p.component.empty()) {
        auto it = instance_type_.find(p.component);
        what = "parameter " + Quote(p.name.substr(p.component.size() + 1)) + " of " + Quote(p.component) +
               (it == instance_type_.end() ? "" : " (" + it->second + ")");
      }
      const std::string loc = p.where.Format();
      // A subsystem definition used three times has one place to fix, so one warning.
      if (!said.insert(loc + "|" + p.name.substr(p.component.empty() ? 0 : p.component.size() + 1)).second) continue;
      warnings.push_back(loc + ": " + what + " is set but never used");
    }
  }

  const model::Registry& registry_;
  const units::UnitSystem& units_;
  const LoadOptions& options_;
  std::deque<Netlist> files_;  // the model first, then included files (stable addresses)
  std::set<std::string> loaded_;
  std::map<std::string, SubsystemEntry, std::less<>> subsystems_;
  std::vector<PendingSet> sets_;
  std::shared_ptr<sym::Context> ctx_;
  flatten::Overrides overrides_;
  std::map<std::string, Location> instance_where_;
  std::map<std::string, std::string> instance_type_;
  std::vector<std::string> subsystem_stack_;
  mutable std::vector<int> visit_binding_;
};

}  // namespace

LoadedModel LoadModelFromString(const std::string& text, const std::string& virtual_path,
                                const model::Registry& registry, const units::UnitSystem& units,
                                const LoadOptions& options) {
  return Loader(registry, units, options).Load(text, virtual_path);
}

LoadedModel LoadModel(const std::string& path, const model::Registry& registry, const units::UnitSystem& units,
                      const LoadOptions& options) {
  return LoadModelFromString(ReadTextFile(path, "netlist file"), path, registry, units, options);
}

std::pair<std::string, std::string> ParseSetArgument(const std::string& argument) {
  const auto eq = argument.find('=');
  if (eq == std::string::npos || eq == 0) throw Error("--set expects PATH=VALUE, got " + Quote(argument));
  return {argument.substr(0, eq), argument.substr(eq + 1)};
}

}  // namespace netdae::netlist
