// solver/structure/sorter.cc: connects the symbolic layer to the integer-graph algorithms. The
// graphs see only equation and unknown indices; expressions are consulted to differentiate the
// equations Pantelides picks and to solve the ones BLT and tearing assign.
#include "solver/structure/sorter.h"

#include <algorithm>
#include <map>
#include <set>
#include <sstream>
#include <unordered_map>

#include "solver/structure/blt.h"
#include "solver/structure/dulmage_mendelsohn.h"
#include "solver/structure/dummy_derivatives.h"
#include "solver/structure/graph.h"
#include "solver/structure/matching.h"
#include "solver/structure/pantelides.h"
#include "solver/structure/tearing.h"

namespace netdae::structure {

namespace {

using sym::Expr;
using sym::Node;
using sym::Op;

// The unknowns of the structural problem: kVar and kDer nodes, with derivative links. The index
// of a node is kept in an array by node id (ids are dense within the Context).
class UnknownIndex {
 public:
  explicit UnknownIndex(sym::Context& ctx) : ctx_(ctx) {}

  int Of(const Node* n) {
    if (const int i = Find(n); i >= 0) return i;
    int base = -1;
    if (n->op == Op::kDer) base = Of(n->args[0]);  // der(x) needs x indexed first
    const int i = static_cast<int>(nodes_.size());
    nodes_.push_back(n);
    if (n->id >= index_.size()) index_.resize(std::max<size_t>(n->id + 1, ctx_.NumNodes()), -1);
    index_[n->id] = i;
    derivative_.push_back(kUnmatched);
    if (base >= 0) derivative_[base] = i;
    return i;
  }
  int Find(const Node* n) const { return n->id < index_.size() ? index_[n->id] : -1; }
  // Registers a variable created by Pantelides as der(nodes[base]).
  void AddDerivative(int base) {
    const Node* d = ctx_.Intern(Op::kDer, 0, 0.0, nodes_[base], nullptr, nullptr);
    Of(d);
  }
  const std::vector<const Node*>& nodes() const { return nodes_; }
  const std::vector<int>& derivative() const { return derivative_; }

 private:
  sym::Context& ctx_;
  std::vector<const Node*> nodes_;
  std::vector<int> derivative_;
  std::vector<int> index_;  // by node id; -1 for a node that is not an unknown
};

// The continuous unknowns of an equation: discrete variables are known between events. `scratch`
// is reused across calls for its capacity.
std::vector<int> UnknownsOf(const sym::Equation& eq, UnknownIndex& idx, const flatten::FlatSystem& flat,
                            std::vector<const Node*>& scratch) {
  std::vector<const Node*>& u = scratch;
  u.clear();
  sym::CollectUnknowns(Expr(eq.lhs), u);
  sym::CollectUnknowns(Expr(eq.rhs), u);
  std::vector<int> out;
  out.reserve(u.size());
  for (const Node* n : u) {
    const Node* base = n;
    while (base->op == Op::kDer) base = base->args[0];
    if (flat.variables[base->index].discrete) {
      if (n != base)
        throw Error("der(" + flat.variables[base->index].name + "): a discrete variable has no derivative");
      continue;
    }
    out.push_back(idx.Of(n));
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

// The base variable of a (possibly repeated) derivative node.
const Node* BaseOf(const Node* n) {
  while (n->op == Op::kDer) n = n->args[0];
  return n;
}

std::string NameOf(const flatten::FlatSystem& flat, const Node* n) {
  if (n->op == Op::kDer) return "der(" + NameOf(flat, n->args[0]) + ")";
  return flat.variables[n->index].name;
}

// A solvable edge: the equation is linear in the unknown with a coefficient free of unknowns.
bool Solvable(const sym::Equation& eq, const Node* v) {
  const sym::SolveResult r = sym::LinearCoefficient(eq.Residual(), Expr(v));
  if (!r.ok) return false;
  std::vector<const Node*> u;
  sym::CollectUnknowns(r.coefficient, u);
  return u.empty();
}

class Sorter {
 public:
  explicit Sorter(const flatten::FlatSystem& flat) : flat_(flat), idx_(*flat.ctx) {}

  // A discrete variable is constant between events, so its time derivative in a differentiated
  // equation is zero (an equation u = f_c*time - n, n a cycle counter, differentiates to der(u) = f_c).
  Expr DropDiscreteDerivatives(const Expr& e) const {
    std::vector<const Node*> u;
    sym::CollectUnknowns(e, u);
    std::unordered_map<const Node*, Expr> zero;
    for (const Node* n : u)
      if (n->op == Op::kDer && flat_.variables[BaseOf(n)->index].discrete) zero.emplace(n, Expr(0.0));
    return zero.empty() ? e : sym::Substitute(e, zero);
  }

  Schedule Run() {
    s_.ctx = flat_.ctx;
    s_.aliases = EliminateAliases(flat_);
    for (size_t k = 0; k < s_.aliases.kept.size(); ++k)
      s_.equations.push_back({s_.aliases.equations[k], s_.aliases.kept[k], -1, 0});
    s_.stats.flat_equations = static_cast<int>(flat_.equations.size());
    s_.stats.flat_variables = static_cast<int>(flat_.variables.size());
    s_.stats.aliases_removed = s_.aliases.removed_equations;

    // Structural problem over the remaining equations.
    std::vector<std::vector<int>> rows;
    rows.reserve(s_.equations.size());
    for (const auto& e : s_.equations) rows.push_back(UnknownsOf(e.eq, idx_, flat_, scratch_));
    const int n_vars = static_cast<int>(idx_.nodes().size());
    BipartiteGraph graph(n_vars, rows);

    const PantelidesResult reduced = Pantelides(graph, idx_.derivative());
    if (!reduced.ok()) Diagnose(graph, reduced);
    for (int v = n_vars; v < reduced.graph.NumVariables(); ++v) idx_.AddDerivative(reduced.derivative_of[v]);
    NETDAE_CHECK(static_cast<int>(idx_.nodes().size()) == reduced.graph.NumVariables());
    for (int e = reduced.num_original_equations; e < reduced.graph.NumEquations(); ++e) {
      const int f = reduced.derived_from[e];
      const sym::Equation& src = s_.equations[f].eq;
      sym::Context& ctx = *flat_.ctx;
      const sym::Equation d{ctx.Lift(DropDiscreteDerivatives(sym::TimeDerivative(src.Lhs()))),
                            ctx.Lift(DropDiscreteDerivatives(sym::TimeDerivative(src.Rhs())))};
      s_.equations.push_back({d, s_.equations[f].flat_index, f, s_.equations[f].differentiations + 1});
    }
    s_.stats.differentiations = reduced.num_differentiations;

    std::vector<int> priority(idx_.nodes().size(), 0);
    for (size_t i = 0; i < idx_.nodes().size(); ++i) {
      const Node* n = idx_.nodes()[i];
      if (n->op == Op::kVar && flat_.variables[n->index].fixed) priority[i] = 1;
    }
    DummyDerivativeOptions ddo;
    ddo.state_priority = priority;
    const DummyDerivativeResult dd = SelectDummyDerivatives(reduced, ddo);
    s_.stats.dummy_derivatives = static_cast<int>(dd.dummy_derivatives.size());
    is_state_.assign(idx_.nodes().size(), 0);
    for (int v : dd.states) is_state_[v] = 1;

    // The final system on the true (symbolic) incidence, states known.
    std::vector<std::vector<int>> final_rows;
    final_rows.reserve(s_.equations.size());
    for (size_t k = 0; k < s_.equations.size(); ++k) {
      // The incidence of the original equations is already known; only the differentiated ones
      // Pantelides added need collecting.
      std::vector<int> r = k < rows.size() ? std::move(rows[k]) : UnknownsOf(s_.equations[k].eq, idx_, flat_, scratch_);
      r.erase(std::remove_if(r.begin(), r.end(), [&](int v) { return IsState(v); }), r.end());
      final_rows.push_back(std::move(r));
    }
    const int total_vars = static_cast<int>(idx_.nodes().size());
    final_ = BipartiteGraph(total_vars, final_rows);
    is_state_.resize(total_vars, 0);
    std::vector<uint8_t> unknown(total_vars);
    for (int v = 0; v < total_vars; ++v) unknown[v] = IsState(v) ? 0 : 1;
    MatchingOptions mo;
    mo.allowed_variables = unknown;
    const Matching m = MaximumMatching(final_, mo);
    int n_unknown = 0;
    for (uint8_t u : unknown) n_unknown += u;
    if (!m.CoversEquations() || m.size != n_unknown) {
      const DmDecomposition dm = DulmageMendelsohn(final_, unknown);
      if (!dm.over_equations.empty()) Fail(final_, dm.over_equations, dm.over_variables, true);
      Fail(final_, dm.under_equations, dm.under_variables, false);
    }

    // States, in the order their variables were first met.
    derivative_row_.assign(total_vars, -1);
    for (int v = 0; v < total_vars; ++v) {
      if (!IsState(v)) continue;
      derivative_row_[idx_.derivative()[v]] = static_cast<int>(s_.unknowns.size());
      s_.unknowns.push_back({idx_.nodes()[v], idx_.nodes()[idx_.derivative()[v]]});
    }
    s_.statements.reserve(s_.equations.size() + s_.unknowns.size());
    s_.num_states = static_cast<int>(s_.unknowns.size());
    s_.stats.states = s_.num_states;

    const BltResult blt = SortBlt(final_, m);
    for (int b = 0; b < blt.NumBlocks(); ++b) EmitBlock(blt.BlockEquations(b), blt.BlockVariables(b));
    s_.stats.algebraic = static_cast<int>(s_.unknowns.size()) - s_.num_states;
    return std::move(s_);
  }

 private:
  bool IsState(int v) const { return v < static_cast<int>(is_state_.size()) && is_state_[v]; }
  // The state row whose derivative is unknown `v`, or -1.
  int DerivativeRow(const Node* v) const {
    const int i = idx_.Find(v);
    return i >= 0 && i < static_cast<int>(derivative_row_.size()) ? derivative_row_[i] : -1;
  }

  // A structurally singular system: the Dulmage-Mendelsohn parts of the system in which each
  // derivative chain counts as one unknown; the over-determined part is reported first, since
  // removing a conflict is what the user must do before anything else.
  [[noreturn]] void Diagnose(const BipartiteGraph& g, const PantelidesResult& reduced) {
    std::vector<std::vector<int>> rows;
    for (int e = 0; e < g.NumEquations(); ++e) {
      std::vector<int> r;
      for (int v : g.VarsOf(e)) r.push_back(BaseIndex(v));
      std::sort(r.begin(), r.end());
      r.erase(std::unique(r.begin(), r.end()), r.end());
      rows.push_back(std::move(r));
    }
    BipartiteGraph collapsed(g.NumVariables(), rows);
    std::vector<uint8_t> unknown(g.NumVariables(), 0);
    for (int v = 0; v < g.NumVariables(); ++v) unknown[v] = BaseIndex(v) == v ? 1 : 0;
    const DmDecomposition dm = DulmageMendelsohn(collapsed, unknown);
    if (!dm.over_equations.empty()) Fail(g, dm.over_equations, dm.over_variables, true);
    if (!dm.under_variables.empty()) Fail(g, dm.under_equations, dm.under_variables, false);
    Fail(g, reduced.singular_equations, reduced.singular_variables, reduced.singular_equations.size() > reduced.singular_variables.size());
  }

  int BaseIndex(int v) const { return idx_.Find(BaseOf(idx_.nodes()[v])); }

  [[noreturn]] void Fail(const BipartiteGraph& g, const std::vector<int>& eqs, const std::vector<int>& vars,
                         bool over) {
    (void)g;
    std::vector<const Node*> var_nodes;
    for (int v : vars) var_nodes.push_back(idx_.nodes()[v]);
    std::ostringstream msg;
    // Components whose equations conflict, and whose variables are involved.
    std::vector<std::string> eq_components;
    for (int e : eqs) {
      const int fi = s_.equations[e].flat_index;
      const std::string c = fi >= 0 ? flat_.equations[fi].origin.component : "";
      if (!c.empty() && std::find(eq_components.begin(), eq_components.end(), c) == eq_components.end())
        eq_components.push_back(c);
    }
    if (over) {
      // "The motion of X is prescribed by both A and B": a kinematic over-determination where the
      // conflicting equations come from components other than the body whose motion they fix.
      // The body is the owner of a position variable in the conflict (or aliased to one) that is
      // not itself one of the conflicting components.
      std::unordered_map<const Node*, std::vector<const Node*>> members;
      for (const auto& [v, a] : s_.aliases.aliases)
        if (a.root) members[a.root].push_back(v);
      std::string body;
      for (const Node* n : var_nodes) {
        std::vector<const Node*> cls{BaseOf(n)};
        for (const Node* m : members[BaseOf(n)]) cls.push_back(m);
        for (const Node* m : cls) {
          const auto& fv = flat_.variables[m->index];
          if (fv.unit != "rad" && fv.unit != "m") continue;
          if (std::find(eq_components.begin(), eq_components.end(), fv.component) != eq_components.end()) continue;
          const std::string local = fv.name.substr(fv.component.empty() ? 0 : fv.component.size() + 1);
          if (local.find('.') == std::string::npos) {
            body = fv.component;
            break;
          }
        }
        if (!body.empty()) break;
      }
      std::vector<std::string> sources;
      for (const auto& c : eq_components)
        if (c != body) sources.push_back(c);
      if (!body.empty() && sources.size() >= 2) {
        msg << "over-determined: the motion of " << body << " is prescribed by both ";
        for (size_t i = 0; i < sources.size(); ++i) {
          if (i) msg << (i + 1 == sources.size() ? " and " : ", ");
          msg << "'" << sources[i] << "' (" << TypeOf(sources[i]) << ")";
        }
        msg << "; remove one source or put a compliance between them";
      } else {
        msg << "over-determined: " << eqs.size() << " equations determine only " << vars.size()
            << " unknowns; remove the redundant or conflicting equations";
      }
    } else {
      msg << "under-determined: nothing determines ";
      for (size_t i = 0; i < var_nodes.size() && i < 10; ++i) msg << (i ? ", " : "") << NameOf(flat_, var_nodes[i]);
      if (var_nodes.size() > 10) msg << ", ... (" << var_nodes.size() << " in all)";
      msg << " (" << vars.size() << " unknowns, " << eqs.size()
          << " equations); connect the free port, add a boundary condition or fix the variable";
    }
    msg << "\n  equations involved:";
    for (size_t i = 0; i < eqs.size() && i < 20; ++i) msg << "\n    " << DescribeEquation(flat_, s_, eqs[i]);
    if (eqs.size() > 20) msg << "\n    ... (" << eqs.size() << " in all)";
    if (!var_nodes.empty()) {
      msg << "\n  unknowns involved:";
      for (size_t i = 0; i < var_nodes.size() && i < 20; ++i) msg << (i ? ", " : " ") << NameOf(flat_, var_nodes[i]);
    }
    throw Error(msg.str());
  }

  std::string TypeOf(const std::string& component) const {
    for (const auto& e : flat_.equations)
      if (e.origin.component == component) return e.origin.type;
    return "?";
  }

  int AlgebraicRow(const Node* v) {
    if (const int r = DerivativeRow(v); r >= 0) return r;  // der(state) torn: its residual is the state's row
    const int row = static_cast<int>(s_.unknowns.size());
    s_.unknowns.push_back({v, nullptr});
    return row;
  }

  void Assign(int eq, const Node* v, const Expr& value) {
    Statement st;
    st.kind = Statement::Kind::kAssign;
    st.target = v;
    st.value = value;
    st.equation = eq;
    s_.statements.push_back(st);
    ++s_.stats.explicit_assignments;
    if (const int row = DerivativeRow(v); row >= 0) {
      Statement r;
      r.kind = Statement::Kind::kStateResidual;
      r.row = row;
      r.equation = eq;
      s_.statements.push_back(r);
    }
  }

  void Residual(int eq, int row) {
    Statement st;
    st.kind = Statement::Kind::kResidual;
    st.value = s_.equations[eq].eq.Residual();
    st.row = row;
    st.equation = eq;
    s_.statements.push_back(st);
  }

  void EmitBlock(std::span<const int> eqs, std::span<const int> vars) {
    BlockInfo info;
    for (int v : vars) info.variables.push_back(idx_.nodes()[v]);
    info.equations.assign(eqs.begin(), eqs.end());
    if (eqs.size() == 1) {
      const Node* v = idx_.nodes()[vars[0]];
      const sym::Equation& eq = s_.equations[eqs[0]].eq;
      // Solvable(eq, v) and SolveFor in one pass: the coefficient must be free of unknowns.
      const sym::SolveResult r = sym::SolveFor(eq, Expr(v));
      std::vector<const Node*> in_coefficient;
      if (r.ok) sym::CollectUnknowns(r.coefficient, in_coefficient);
      if (r.ok && in_coefficient.empty()) {
        Assign(eqs[0], v, r.value);
        s_.blocks.push_back(std::move(info));
        return;
      }
    }
    // Tear: solvable flags for this block's edges only (one array for all blocks, so the cost
    // stays proportional to the block).
    if (solvable_.size() != static_cast<size_t>(final_.NumEdges())) solvable_.assign(final_.NumEdges(), 0);
    std::set<int> in_block(vars.begin(), vars.end());
    for (int e : eqs) {
      for (int k = final_.EdgeBegin(e); k < final_.EdgeEnd(e); ++k) {
        const int v = final_.EdgeVar(k);
        if (in_block.count(v)) solvable_[k] = Solvable(s_.equations[e].eq, idx_.nodes()[v]) ? 1 : 0;
      }
    }
    const TearingResult t = TearBlock(final_, eqs, vars, solvable_);
    std::vector<int> rows;
    for (int v : t.tear_variables) {
      rows.push_back(AlgebraicRow(idx_.nodes()[v]));
      info.tears.push_back(idx_.nodes()[v]);
    }
    for (const auto& [e, v] : t.assignments) {
      const Node* n = idx_.nodes()[v];
      Assign(e, n, sym::SolveFor(s_.equations[e].eq, Expr(n)).value);
    }
    for (size_t k = 0; k < t.residual_equations.size(); ++k) Residual(t.residual_equations[k], rows[k]);
    info.torn = true;
    ++s_.stats.algebraic_blocks;
    s_.stats.largest_block = std::max(s_.stats.largest_block, static_cast<int>(eqs.size()));
    s_.blocks.push_back(std::move(info));
  }

  const flatten::FlatSystem& flat_;
  UnknownIndex idx_;
  Schedule s_;
  BipartiteGraph final_;
  std::vector<uint8_t> solvable_;
  std::vector<uint8_t> is_state_;
  std::vector<int> derivative_row_;  // by unknown index: the state row of a der(state), else -1
  std::vector<const Node*> scratch_;
};

}  // namespace

std::string DescribeEquation(const flatten::FlatSystem& flat, const Schedule& schedule, int i) {
  const SortedEquation& se = schedule.equations[i];
  std::string out;
  if (se.flat_index >= 0) {
    const auto& o = flat.equations[se.flat_index].origin;
    if (!o.component.empty()) out = "'" + o.component + "' (" + o.type + "): ";
    else out = o.type + ": ";
    out += o.text;
  } else {
    out = sym::ToString(se.eq);
  }
  if (se.differentiations > 0) out += " [differentiated " + std::to_string(se.differentiations) + "x]";
  return out;
}

Schedule Sort(const flatten::FlatSystem& flat) {
  Sorter s(flat);
  return s.Run();
}

}  // namespace netdae::structure
