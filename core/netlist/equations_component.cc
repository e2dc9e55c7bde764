// core/netlist/equations_component.cc: declarations and equation parsing for "Equations" components,
// checked here where the netlist locations are known rather than by the flattener or the sorter.
#include "core/netlist/equations_component.h"

#include <map>

namespace netdae::netlist {

namespace {

const std::vector<std::string>& DomainNames() {
  static const std::vector<std::string> kNames = {"rotational", "translational", "hydraulic",     "input",
                                                  "output",     "boolean_input", "boolean_output"};
  return kNames;
}

}  // namespace

EquationsComponent::EquationsComponent(model::ComponentContext& ctx, const EquationsDef& def,
                                       const units::UnitSystem& units, const Scope& outer)
    : Component(ctx) {
  std::map<std::string, std::string> taken;  // name -> what declared it
  auto claim = [&](const std::string& name, const std::string& what, const Location& where) {
    const auto [it, fresh] = taken.emplace(name, what);
    if (!fresh) {
      throw Error("name '" + name + "' is declared twice in this component (as " + it->second + " and as " + what + ")",
                  where);
    }
  };
  const std::string self = "'" + ctx.instance() + "' (Equations)";

  for (const PortDef& p : def.ports) {
    const std::optional<model::Domain> domain = model::ParseDomain(p.domain);
    if (!domain) {
      std::string names;
      for (const auto& n : DomainNames()) names += (names.empty() ? "" : ", ") + n;
      throw Error("unknown domain '" + p.domain + "' for port '" + p.name + "'" +
                      model::DidYouMean(p.domain, DomainNames()) + "; the domains are " + names,
                  p.where);
    }
    claim(p.name, "a port", p.where);
    DeclarePort(p.name, *domain);
  }

  for (const VariableDef& v : def.variables) {
    claim(v.name, "a variable", v.where);
    if (!v.unit.empty()) {
      try {
        units.SIUnit(v.unit);
      } catch (const Error& e) {
        throw Error("unit of variable '" + v.name + "': " + e.message(), v.unit_where);
      }
    }
    model::VariableOptions options;
    if (v.start) {
      options.start = ParseStartValue(*v.start, units, v.unit, "start value of variable '" + v.name + "'");
      options.fixed = v.fixed;
    }
    DeclareVariable(v.name, v.unit, v.description.empty() ? "variable of an Equations component" : v.description,
                    options);
  }

  // Parameters may read each other (in any order) and the enclosing scopes.
  Scope own(&outer);
  for (const ParameterDef& p : def.parameters) {
    claim(p.name, "a parameter", p.value.where);
    own.Add(p.name, sym().Parameter(ctx.Qualify(p.name)));
  }
  for (const ParameterDef& p : def.parameters) {
    const Scalar s = ParseScalar(p.value, sym(), units, own, "", "parameter '" + p.name + "' of " + self);
    own.SetUnit(p.name, s.unit);
    DeclareParameter(p.name, s.value.IsConstant() ? s.value.ConstantValue() : 0.0,
                     s.unit.empty() ? "" : units.SIUnit(s.unit), "parameter of an Equations component");
    bindings_.push_back({ctx.Qualify(p.name), {s.value, p.value.where}});
  }

  if (def.equations.empty())
    throw Error("an Equations component needs at least one equation in \"equations\"", ctx.where());
  const sym::NameResolver resolve = [&](std::string_view name) -> std::optional<sym::Expr> {
    if (std::optional<sym::Expr> v = VariableExpr(name)) return v;
    if (const Scope::Entry* e = own.Find(name)) return e->param;
    std::vector<std::string> names = own.Names();
    for (const auto& vs : variable_specs()) names.push_back(vs.name);
    throw Error("unknown name '" + std::string(name) + "'" + model::DidYouMean(name, names));
  };
  for (const EquationText& e : def.equations) {
    sym::Equation eq{};
    try {
      eq = sym::ParseEquation(sym(), e.text, resolve);
    } catch (const Error& err) {
      RethrowParseError(err, "equation", e.text, e.where, e.plain_string);
    }
    AddEquation(eq, e.text);
  }
}

}  // namespace netdae::netlist
