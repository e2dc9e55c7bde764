// core/flatten/flattener.cc: walks the component tree, collects declarations and equations, and
// turns connection sets into across equalities and through sums (Modelica connection semantics).
#include <algorithm>
#include <numeric>
#include <span>
#include <string_view>

#include "core/flatten/flat_system.h"

namespace netdae::flatten {

int FlatSystem::FindVariable(const std::string& name) const {
  const sym::Expr v = ctx->FindVariable(name);
  return v.IsBare() ? -1 : v.index();
}

int FlatSystem::FindParameter(const std::string& name) const {
  const sym::Expr p = ctx->FindParameter(name);
  return p.IsBare() ? -1 : p.index();
}

namespace {

// One port of a connection set. The path and location are the ConnectionSpec's own, which the
// component tree keeps for as long as Flatten runs.
struct PortRef {
  const model::Port* port;
  const std::string* written;  // the path as the user wrote it (relative to its component)
  const Location* where;
};

// Resolves "a.b.port" relative to `c`: the last segment is a port, the others children.
const model::Port* ResolvePort(const model::Component& c, const std::string& path, const Location& where) {
  const model::Component* cur = &c;
  std::string_view rest = path;
  while (true) {
    const auto d = rest.find('.');
    if (d == std::string_view::npos) break;
    const std::string_view head = rest.substr(0, d);
    const model::Component* next = cur->FindChild(head);
    if (!next) {
      std::vector<std::string> names;
      for (const auto& ch : cur->children()) {
        const std::string& q = ch->instance();
        names.push_back(q.substr(q.rfind('.') == std::string::npos ? 0 : q.rfind('.') + 1));
      }
      // A port written with a dot typo (e.g. "J1flange_a") lands here too.
      throw Error("connection to '" + path + "': no component '" + std::string(head) + "'" +
                      (cur->instance().empty() ? "" : " in '" + cur->instance() + "'") +
                      model::DidYouMean(head, names),
                  where);
    }
    cur = next;
    rest = rest.substr(d + 1);
  }
  if (cur == &c) {
    // A bare name: a port of the component itself (a subsystem connecting its exported port).
    if (const model::Port* p = c.FindPort(rest)) return p;
    throw Error("connection to '" + path + "': a port path is 'component.port'", where);
  }
  const model::Port* p = cur->FindPort(rest);
  if (!p) {
    std::vector<std::string> names;
    for (const auto& ps : cur->port_specs()) names.push_back(ps.name);
    throw Error("connection to '" + path + "': '" + cur->instance() + "' (" + cur->type() + ") has no port '" +
                    std::string(rest) + "'" + model::DidYouMean(rest, names),
                where);
  }
  return p;
}

// Upper bounds of what Flatten emits, from one walk of the tree, so its arrays are allocated once.
struct TreeCounts {
  size_t equations = 0;  // component equations plus at most one per port for the connections
  size_t initial_equations = 0;
  size_t port_refs = 0;
  size_t connection_sets = 0;
  size_t ports = 0;
};

void Count(const model::Component& c, TreeCounts& n) {
  n.equations += c.equations().size() + c.port_specs().size();
  n.initial_equations += c.initial_equations().size();
  n.ports += c.port_specs().size();
  n.connection_sets += c.connections().size();
  for (const auto& cs : c.connections()) n.port_refs += cs.ports.size();
  for (const auto& ch : c.children()) Count(*ch, n);
}

struct UnionFind {
  std::vector<int> parent;
  int Add() {
    parent.push_back(static_cast<int>(parent.size()));
    return parent.back();
  }
  int Find(int x) {
    while (parent[x] != x) {
      parent[x] = parent[parent[x]];
      x = parent[x];
    }
    return x;
  }
  void Union(int a, int b) { parent[Find(a)] = Find(b); }
};

class Flattener {
 public:
  Flattener(std::shared_ptr<sym::Context> ctx, const Overrides& ov) : ov_(ov) {
    flat_.ctx = std::move(ctx);
    flat_.variables.resize(flat_.ctx->NumVariables());
    flat_.parameters.resize(flat_.ctx->NumParameters());
    var_seen_.assign(flat_.variables.size(), false);
    param_seen_.assign(flat_.parameters.size(), false);
  }

  FlatSystem Run(const model::Component& root) {
    for (const auto& [name, mp] : ov_.model_parameters) {
      const sym::Expr p = flat_.ctx->Parameter(name);
      Grow();
      FlatParameter& fp = flat_.parameters[p.index()];
      fp.name = name;
      fp.unit = mp.unit;
      fp.description = "model parameter";
      fp.binding = mp.value;
      fp.where = mp.where;
      param_seen_[p.index()] = true;
    }
    TreeCounts counts;
    Count(root, counts);
    flat_.equations.reserve(counts.equations);
    flat_.initial_equations.reserve(counts.initial_equations);
    refs_.reserve(counts.port_refs);
    set_begin_.reserve(counts.connection_sets + 1);
    ports_.reserve(counts.ports);
    Visit(root);
    set_begin_.push_back(refs_.size());
    Connect();
    for (size_t i = 0; i < flat_.variables.size(); ++i) NETDAE_CHECK(var_seen_[i]);
    for (size_t i = 0; i < flat_.parameters.size(); ++i) NETDAE_CHECK(param_seen_[i]);
    ApplyOverrides();
    return std::move(flat_);
  }

 private:
  void Grow() {
    flat_.variables.resize(flat_.ctx->NumVariables());
    flat_.parameters.resize(flat_.ctx->NumParameters());
    var_seen_.resize(flat_.variables.size(), false);
    param_seen_.resize(flat_.parameters.size(), false);
  }

  void Visit(const model::Component& c) {
    if (!c.instance().empty() && c.children().empty()) ++flat_.num_components;
    for (const auto& ps : c.parameter_specs()) {
      const sym::Expr p = *c.ParameterExpr(ps.name);
      FlatParameter& fp = flat_.parameters[p.index()];
      fp.name = flat_.ctx->ParameterName(p.index());
      fp.unit = ps.unit;
      fp.description = ps.description;
      fp.component = c.instance();
      fp.binding = sym::Expr(ps.default_value);
      fp.range = ps.range;
      param_seen_[p.index()] = true;
    }
    for (const auto& vs : c.variable_specs()) {
      const sym::Expr v = *c.VariableExpr(vs.name);
      FlatVariable& fv = flat_.variables[v.index()];
      fv.name = flat_.ctx->VariableName(v.index());
      fv.unit = vs.unit;
      fv.description = vs.description;
      fv.component = c.instance();
      fv.has_start = vs.options.start.has_value();
      fv.start = vs.options.start.value_or(0.0);
      fv.fixed = vs.options.fixed;
      fv.nominal = vs.options.nominal;
      fv.output = vs.options.output;
      fv.discrete = vs.options.discrete;
      var_seen_[v.index()] = true;
    }
    for (const auto& e : c.equations()) flat_.equations.push_back({e.eq, e.origin, false});
    for (const auto& e : c.initial_equations()) flat_.initial_equations.push_back({e.eq, e.origin, false});
    for (const auto& w : c.when_clauses()) flat_.when_clauses.push_back(w);
    for (const auto& d : c.discrete_equations()) flat_.discrete_equations.push_back(d);
    for (const auto& cs : c.connections()) {
      set_begin_.push_back(refs_.size());
      for (const auto& path : cs.ports) refs_.push_back({ResolvePort(c, path, cs.where), &path, &cs.where});
    }
    for (const auto& ch : c.children()) Visit(*ch);
    CollectPorts(c);
  }

  void CollectPorts(const model::Component& c) {
    for (const auto& ps : c.port_specs()) {
      const model::Port* p = c.FindPort(ps.name);
      int& id = PortId(p);
      if (id < 0) {
        id = static_cast<int>(ports_.size());
        ports_.push_back(p);
        uf_.Add();
      }
    }
  }

  // The port index of a port, by the node id of its across variable (exported ports share it).
  int& PortId(const model::Port* p) {
    const uint32_t id = p->across.node()->id;
    if (id >= port_id_.size()) port_id_.resize(std::max<size_t>(id + 1, flat_.ctx->NumNodes()), -1);
    return port_id_[id];
  }

  void Connect() {
    std::vector<int> in_set(ports_.size(), 0);
    std::vector<const Location*> first_where(ports_.size(), nullptr);
    std::vector<int> rank(ports_.size(), 0);  // order of first mention, so messages follow the netlist
    int next_rank = 0;
    for (size_t k = 0; k + 1 < set_begin_.size(); ++k) {
      const std::span<const PortRef> refs(refs_.data() + set_begin_[k], set_begin_[k + 1] - set_begin_[k]);
      if (refs.size() < 2) {
        throw Error("a connection set needs two or more ports, got " + std::to_string(refs.size()),
                    refs.empty() ? Location{} : *refs[0].where);
      }
      const int a = PortId(refs[0].port);
      for (size_t i = 0; i < refs.size(); ++i) {
        const int b = PortId(refs[i].port);
        CheckCompatible(refs[0], refs[i]);
        uf_.Union(a, b);
        if (!in_set[b]) rank[b] = next_rank++;
        in_set[b] = 1;
        if (!first_where[b] || first_where[b]->pointer.empty()) first_where[b] = refs[i].where;
      }
    }
    // Group ports by root, in first-seen order so equation order is deterministic: the members of
    // set s are members[begin[s] .. begin[s + 1]).
    std::vector<int> set_of_root(ports_.size(), -1);
    std::vector<int> begin{0};
    for (size_t i = 0; i < ports_.size(); ++i) {
      if (!in_set[i]) continue;
      int& s = set_of_root[uf_.Find(static_cast<int>(i))];
      if (s < 0) {
        s = static_cast<int>(begin.size()) - 1;
        begin.push_back(0);
      }
      ++begin[s + 1];
    }
    for (size_t s = 1; s < begin.size(); ++s) begin[s] += begin[s - 1];
    std::vector<int> members(begin.back());
    std::vector<int> fill(begin.begin(), begin.end() - 1);
    for (size_t i = 0; i < ports_.size(); ++i)
      if (in_set[i]) members[fill[set_of_root[uf_.Find(static_cast<int>(i))]]++] = static_cast<int>(i);
    for (size_t s = 0; s + 1 < begin.size(); ++s) {
      const std::span<int> m(members.data() + begin[s], begin[s + 1] - begin[s]);
      std::sort(m.begin(), m.end(), [&](int x, int y) { return rank[x] < rank[y]; });
      Emit(m, *first_where[m[0]]);
    }
    for (size_t i = 0; i < ports_.size(); ++i) {
      if (in_set[i]) continue;
      const model::Port* p = ports_[i];
      if (model::IsPhysical(p->domain)) {
        model::EquationOrigin o{ComponentOf(p->path), "unconnected port", 0,
                                "unconnected port '" + p->path + "': " + std::string(model::Info(p->domain).through) +
                                    " = 0"};
        flat_.equations.push_back({p->through == sym::Expr(0.0), o, true});
        flat_.warnings.push_back("unconnected physical port '" + p->path + "' (zero " +
                                 std::string(model::Info(p->domain).through) + " assumed)");
      } else if (model::IsInput(p->domain)) {
        throw Error("input '" + p->path + "' is not connected: connect it to exactly one output",
                    Location{.component = ComponentOf(p->path)});
      }
    }
  }

  static std::string ComponentOf(const std::string& path) {
    const auto d = path.rfind('.');
    return d == std::string::npos ? "" : path.substr(0, d);
  }

  static void CheckCompatible(const PortRef& a, const PortRef& b) {
    const model::Domain da = a.port->domain, db = b.port->domain;
    const bool pa = model::IsPhysical(da), pb = model::IsPhysical(db);
    if ((pa || pb) && da != db) {
      throw Error("cannot connect '" + *a.written + "' (" + std::string(model::Info(da).name) + ") to '" +
                      *b.written + "' (" + std::string(model::Info(db).name) + "): ports of different domains",
                  *b.where);
    }
  }

  void Emit(std::span<const int> members, const Location& where) {
    std::string text = "connect(";
    for (size_t i = 0; i < members.size(); ++i) text += (i ? ", " : "") + ports_[members[i]]->path;
    text += ")";
    const model::Port* first = ports_[members[0]];
    if (model::IsPhysical(first->domain)) {
      sym::Expr sum(0.0);
      for (size_t i = 0; i < members.size(); ++i) {
        const model::Port* p = ports_[members[i]];
        if (i > 0) {
          model::EquationOrigin o{"", "connection", static_cast<int>(i - 1), text};
          flat_.equations.push_back({first->across == p->across, o, true});
        }
        sum = sum + p->through;
      }
      model::EquationOrigin o{"", "connection", static_cast<int>(members.size() - 1), text};
      flat_.equations.push_back({sum == sym::Expr(0.0), o, true});
      return;
    }
    // Signals: exactly one source (an output), every other member an input.
    std::vector<const model::Port*> outs, ins;
    for (int m : members) (model::IsOutput(ports_[m]->domain) ? outs : ins).push_back(ports_[m]);
    if (outs.size() != 1) {
      std::string names;
      for (const auto* p : (outs.empty() ? ins : outs)) names += (names.empty() ? "'" : ", '") + p->path + "'";
      throw Error(outs.empty() ? "signal connection " + text + " has no output to drive its inputs " + names
                               : "signal connection " + text + " joins several outputs " + names +
                                     ": an input takes exactly one source",
                  where);
    }
    for (size_t i = 0; i < ins.size(); ++i) {
      model::EquationOrigin o{"", "connection", static_cast<int>(i), text};
      flat_.equations.push_back({ins[i]->across == outs[0]->across, o, true});
    }
  }

  void ApplyOverrides() {
    for (const auto& [name, b] : ov_.parameters) {
      const int i = flat_.FindParameter(name);
      if (i < 0) throw Error("no parameter '" + name + "'", b.where);
      flat_.parameters[i].binding = b.value;
      flat_.parameters[i].where = b.where;
    }
    for (const auto& [name, s] : ov_.starts) {
      const int i = flat_.FindVariable(name);
      if (i < 0) throw Error("no variable '" + name + "'", s.where);
      FlatVariable& v = flat_.variables[i];
      v.start = s.value;
      v.has_start = true;
      v.fixed = s.fixed;
      v.start_where = std::make_shared<const Location>(s.where);
    }
  }

  const Overrides& ov_;
  FlatSystem flat_;
  std::vector<bool> var_seen_, param_seen_;
  std::vector<PortRef> refs_;      // every connection set's ports, set after set
  std::vector<size_t> set_begin_;  // set k is refs_[set_begin_[k] .. set_begin_[k + 1])
  std::vector<const model::Port*> ports_;
  std::vector<int> port_id_;  // by node id of a port's across variable: index into ports_, or -1
  UnionFind uf_;
};

}  // namespace

FlatSystem Flatten(std::shared_ptr<sym::Context> ctx, const model::Component& root, const Overrides& overrides) {
  Flattener f(std::move(ctx), overrides);
  return f.Run(root);
}

}  // namespace netdae::flatten
