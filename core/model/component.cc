// core/model/component.cc: declaration bookkeeping of components, subsystems and name suggestions.
#include "core/model/component.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>

#include "core/model/registry.h"

namespace netdae::model {

namespace {
const DomainInfo kDomains[] = {
    {"rotational", "phi", "rad", "tau", "N*m"},
    {"translational", "s", "m", "f", "N"},
    {"hydraulic", "p", "Pa", "q", "m^3/s"},
    {"input", "", "", "", ""},
    {"output", "", "", "", ""},
    {"boolean_input", "", "", "", ""},
    {"boolean_output", "", "", "", ""},
};
}  // namespace

const DomainInfo& Info(Domain d) { return kDomains[static_cast<int>(d)]; }
bool IsPhysical(Domain d) { return d == Domain::kRotational || d == Domain::kTranslational || d == Domain::kHydraulic; }
bool IsInput(Domain d) { return d == Domain::kRealInput || d == Domain::kBooleanInput; }
bool IsOutput(Domain d) { return d == Domain::kRealOutput || d == Domain::kBooleanOutput; }

std::optional<Domain> ParseDomain(std::string_view name) {
  for (int i = 0; i < 7; ++i)
    if (kDomains[i].name == name) return static_cast<Domain>(i);
  return std::nullopt;
}

bool Range::Contains(double v) const {
  if (std::isnan(v)) return false;
  if (lo_open ? !(v > lo) : !(v >= lo)) return false;
  if (hi_open ? !(v < hi) : !(v <= hi)) return false;
  return true;
}

namespace {
std::string Num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}
}  // namespace

std::string Range::Describe() const {
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  if (!has_lo && !has_hi) return "any";
  if (has_lo && !has_hi) return (lo_open ? "> " : ">= ") + Num(lo);
  if (!has_lo && has_hi) return (hi_open ? "< " : "<= ") + Num(hi);
  return std::string(lo_open ? "(" : "[") + Num(lo) + ", " + Num(hi) + (hi_open ? ")" : "]");
}

Range Any() { return {}; }
Range Positive() {
  Range r;
  r.lo = 0.0;
  r.lo_open = true;
  return r;
}
Range NonNegative() {
  Range r;
  r.lo = 0.0;
  return r;
}
Range Between(double lo, double hi) {
  Range r;
  r.lo = lo;
  r.hi = hi;
  return r;
}

ComponentContext::ComponentContext(sym::Context& ctx, std::string instance, std::string type,
                                   std::map<std::string, StructuralValue> structural, Location where)
    : ctx_(&ctx), instance_(std::move(instance)), type_(std::move(type)), structural_(std::move(structural)),
      where_(std::move(where)) {
  if (where_.component.empty()) where_.component = instance_;
}

std::string ComponentContext::Qualify(std::string_view local) const {
  if (instance_.empty()) return std::string(local);
  std::string q = instance_;
  q += '.';
  q += local;
  return q;
}

Component::Component(ComponentContext& ctx)
    : context_(ctx), sym_(&ctx.sym()), instance_(ctx.instance()), type_(ctx.type()) {}

sym::Expr Component::DeclareParameter(const std::string& name, double default_value, const std::string& unit,
                                      const std::string& description, Range range) {
  NETDAE_CHECK(!parameters_.count(name));
  parameter_specs_.push_back({name, default_value, unit, description, range});
  sym::Expr p = sym_->Parameter(context_.Qualify(name));
  parameters_.emplace(name, p);
  return p;
}

sym::Expr Component::DeclareVariable(const std::string& name, const std::string& unit,
                                     const std::string& description, VariableOptions options) {
  NETDAE_CHECK(!variables_.count(name));
  variable_specs_.push_back({name, unit, description, options});
  sym::Expr v = sym_->Variable(context_.Qualify(name));
  variables_.emplace(name, v);
  return v;
}

const Port& Component::DeclarePort(const std::string& name, Domain domain, const std::string& description) {
  NETDAE_CHECK(!ports_.count(name));
  port_specs_.push_back({name, domain, description});
  Port port;
  port.path = context_.Qualify(name);
  port.domain = domain;
  const DomainInfo& info = Info(domain);
  if (IsPhysical(domain)) {
    port.across = DeclareVariable(name + "." + std::string(info.across), std::string(info.across_unit),
                                  std::string(info.across) + " at " + name);
    port.through = DeclareVariable(name + "." + std::string(info.through), std::string(info.through_unit),
                                   std::string(info.through) + " into the component at " + name);
  } else {
    VariableOptions opts;
    opts.output = IsOutput(domain);
    opts.discrete = domain == Domain::kBooleanInput || domain == Domain::kBooleanOutput;
    port.across = DeclareVariable(name, "", description.empty() ? "signal " + name : description, opts);
  }
  return ports_.emplace(name, port).first->second;
}

namespace {
// The printed equation with this instance's prefix removed, so it reads as the component wrote it:
// "J1.J*J1.a = ..." becomes "J*a = ...". Only whole names are touched.
std::string LocalText(const std::string& printed, const std::string& instance) {
  if (instance.empty()) return printed;
  const std::string prefix = instance + ".";
  std::string out;
  out.reserve(printed.size());
  for (size_t i = 0; i < printed.size();) {
    const bool boundary = i == 0 || !(std::isalnum(static_cast<unsigned char>(printed[i - 1])) ||
                                      printed[i - 1] == '_' || printed[i - 1] == '.');
    if (boundary && printed.compare(i, prefix.size(), prefix) == 0) {
      i += prefix.size();
      continue;
    }
    out += printed[i++];
  }
  return out;
}
}  // namespace

void Component::AddEquation(const sym::Equation& eq, std::string text) {
  EquationOrigin o{instance_, type_, static_cast<int>(equations_.size()),
                   text.empty() ? LocalText(sym::ToString(eq), instance_) : text};
  equations_.push_back({eq, std::move(o)});
}

void Component::AddInitialEquation(const sym::Equation& eq, std::string text) {
  EquationOrigin o{instance_, type_, static_cast<int>(initial_equations_.size()),
                   text.empty() ? LocalText(sym::ToString(eq), instance_) : text};
  initial_equations_.push_back({eq, std::move(o)});
}

void Component::AddWhen(const sym::Expr& condition, std::vector<std::pair<sym::Expr, sym::Expr>> assignments,
                        std::vector<std::pair<sym::Expr, sym::Expr>> reinits, std::string text) {
  WhenClause w;
  w.condition = condition;
  w.assignments = std::move(assignments);
  w.reinits = std::move(reinits);
  w.origin = {instance_, type_, static_cast<int>(when_clauses_.size()),
              text.empty() ? "when " + sym::ToString(condition) : std::move(text)};
  when_clauses_.push_back(std::move(w));
}

void Component::AddDiscreteEquation(const sym::Expr& v, const sym::Expr& value, std::string text) {
  DiscreteEquation d;
  d.variable = v;
  d.value = value;
  d.origin = {instance_, type_, static_cast<int>(discrete_equations_.size()),
              text.empty() ? LocalText(sym::ToString(v) + " := " + sym::ToString(value), instance_) : std::move(text)};
  discrete_equations_.push_back(std::move(d));
}

void Component::AddSampled(const sym::Expr& start, const sym::Expr& interval,
                           std::vector<std::pair<sym::Expr, sym::Expr>> assignments, std::string text) {
  WhenClause w;
  w.sampled = true;
  w.sample_start = start;
  w.sample_interval = interval;
  w.assignments = std::move(assignments);
  w.origin = {instance_, type_, static_cast<int>(when_clauses_.size()),
              text.empty() ? "when sample(" + sym::ToString(start) + ", " + sym::ToString(interval) + ")"
                           : std::move(text)};
  when_clauses_.push_back(std::move(w));
}

std::optional<sym::Expr> Component::ParameterExpr(std::string_view local) const {
  auto it = parameters_.find(local);
  if (it == parameters_.end()) return std::nullopt;
  return it->second;
}

std::optional<sym::Expr> Component::VariableExpr(std::string_view local) const {
  auto it = variables_.find(local);
  if (it == variables_.end()) return std::nullopt;
  return it->second;
}

const Port* Component::FindPort(std::string_view local) const {
  auto it = ports_.find(local);
  return it == ports_.end() ? nullptr : &it->second;
}

Component* Component::FindChild(std::string_view local) const {
  auto it = child_index_.find(local);
  return it == child_index_.end() ? nullptr : it->second;
}

std::vector<std::string> Component::UnusedStructural() const {
  std::vector<std::string> out;
  for (const auto& [name, v] : context_.structural())
    if (!structural_used_.count(name)) out.push_back(name);
  return out;
}

Component& Component::AddChild(const Registry& registry, const std::string& local_name, const std::string& type,
                               std::map<std::string, StructuralValue> structural, Location where) {
  ComponentContext cc(*sym_, context_.Qualify(local_name), type, std::move(structural), std::move(where));
  return AdoptChild(registry.Create(type, cc));
}

Component& Component::AdoptChild(std::unique_ptr<Component> child) {
  // Found by the local name that Qualify() turns into its instance name (a child whose name
  // does not start with this component's prefix cannot be found, as with a qualified key).
  const std::string_view name = child->instance();
  if (instance_.empty()) {
    child_index_.emplace(name, child.get());
  } else if (name.size() > instance_.size() && name.starts_with(instance_) && name[instance_.size()] == '.') {
    child_index_.emplace(name.substr(instance_.size() + 1), child.get());
  }
  children_.push_back(std::move(child));
  return *children_.back();
}

void Component::Connect(std::vector<std::string> ports, Location where) {
  connections_.push_back({std::move(ports), std::move(where)});
}

void Component::ExportPort(const std::string& name, const std::string& inner_path, Location where) {
  const auto dot = inner_path.find('.');
  if (dot == std::string::npos) {
    throw Error("exported port '" + name + "' must name a child's port as 'child.port', got '" + inner_path + "'",
                where);
  }
  // Walk down the path: child names, then a port of the last child.
  const Component* c = this;
  std::string rest = inner_path;
  while (true) {
    const auto d = rest.find('.');
    if (d == std::string::npos) break;
    const std::string head = rest.substr(0, d);
    const Component* next = c->FindChild(head);
    if (!next) {
      // Could be a port name with dots? Ports never contain dots.
      std::vector<std::string> names;
      for (const auto& ch : c->children()) names.push_back(ch->instance().substr(ch->instance().rfind('.') + 1));
      throw Error("exported port '" + name + "': no component '" + head + "'" + DidYouMean(head, names), where);
    }
    c = next;
    rest = rest.substr(d + 1);
  }
  const Port* p = c->FindPort(rest);
  if (!p) {
    std::vector<std::string> names;
    for (const auto& ps : c->port_specs()) names.push_back(ps.name);
    throw Error("exported port '" + name + "': component '" + c->instance() + "' has no port '" + rest + "'" +
                    DidYouMean(rest, names),
                where);
  }
  if (ports_.count(name)) throw Error("port '" + name + "' is declared twice", where);
  port_specs_.push_back({name, p->domain, "exported from " + inner_path});
  ports_.emplace(name, *p);
}

const StructuralValue* Component::Structural(const std::string& name, const std::string& expected) {
  structural_specs_.push_back({name, expected, ""});
  auto it = context_.structural().find(name);
  if (it == context_.structural().end()) return nullptr;
  structural_used_[name] = true;
  return &it->second;
}

namespace {
[[noreturn]] void WrongKind(const ComponentContext& c, const std::string& name, const std::string& expected) {
  Location w = c.where();
  w.pointer += "/params/" + name;
  throw Error("parameter '" + name + "' of '" + c.instance() + "' (" + c.type() + ") must be " + expected, w);
}
}  // namespace

double Component::GetNumber(const std::string& name, double default_value, const std::string& description) {
  const StructuralValue* v = Structural(name, "number");
  structural_specs_.back().description = description;
  if (!v) return default_value;
  if (const double* d = std::get_if<double>(v)) return *d;
  if (const bool* b = std::get_if<bool>(v)) return *b ? 1.0 : 0.0;
  WrongKind(context_, name, "a number");
}

bool Component::GetBool(const std::string& name, bool default_value, const std::string& description) {
  const StructuralValue* v = Structural(name, "bool");
  structural_specs_.back().description = description;
  if (!v) return default_value;
  if (const bool* b = std::get_if<bool>(v)) return *b;
  WrongKind(context_, name, "true or false");
}

std::string Component::GetString(const std::string& name, const std::string& default_value,
                                 const std::string& description) {
  const StructuralValue* v = Structural(name, "string");
  structural_specs_.back().description = description;
  if (!v) return default_value;
  if (const std::string* s = std::get_if<std::string>(v)) return *s;
  WrongKind(context_, name, "a string");
}

Table Component::GetTable(const std::string& name, const Table& default_value, const std::string& description) {
  const StructuralValue* v = Structural(name, "table");
  structural_specs_.back().description = description;
  if (!v) return default_value;
  if (const Table* t = std::get_if<Table>(v)) return *t;
  WrongKind(context_, name, "a table (a list of rows of numbers)");
}

std::vector<double> Component::GetVector(const std::string& name, const std::vector<double>& default_value,
                                         const std::string& description) {
  const StructuralValue* v = Structural(name, "vector");
  structural_specs_.back().description = description;
  if (!v) return default_value;
  if (const auto* x = std::get_if<std::vector<double>>(v)) return *x;
  if (const double* d = std::get_if<double>(v)) return {*d};
  WrongKind(context_, name, "a list of numbers");
}

namespace {
int EditDistance(std::string_view a, std::string_view b) {
  std::vector<int> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = static_cast<int>(j);
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = static_cast<int>(i);
    for (size_t j = 1; j <= b.size(); ++j) {
      const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                        std::tolower(static_cast<unsigned char>(b[j - 1]));
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (same ? 0 : 1)});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}
}  // namespace

std::string ClosestName(std::string_view name, const std::vector<std::string>& candidates) {
  std::string best;
  int best_d = 3;
  for (const auto& c : candidates) {
    // Compare the last dotted segment too, so "Inertai" finds "rotational.Inertia".
    int d = EditDistance(name, c);
    const auto dot = c.rfind('.');
    if (dot != std::string::npos && name.find('.') == std::string_view::npos)
      d = std::min(d, EditDistance(name, std::string_view(c).substr(dot + 1)));
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

std::string DidYouMean(std::string_view name, const std::vector<std::string>& candidates) {
  const std::string c = ClosestName(name, candidates);
  return c.empty() ? "" : " (did you mean '" + c + "'?)";
}

}  // namespace netdae::model
