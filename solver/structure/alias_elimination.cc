// solver/structure/alias_elimination.cc: a union-find over variables whose links carry an affine
// relation x = scale * parent + offset. Each accepted equation eliminates one class root.
#include "solver/structure/alias_elimination.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <string_view>

#include "core/base/error.h"

namespace netdae::structure {

namespace {

using sym::Expr;
using sym::Node;
using sym::Op;

// True if `e` contains no variables (only constants and parameters): constant in time; time,
// initial() and pre() also make an expression non-constant. Memoized by node id: Decompose asks
// it of every subexpression of every equation, so each node is classified once, from its
// arguments' classes.
class ParameterOnlyCache {
 public:
  bool operator()(const Expr& e) {
    if (e.IsBare()) return true;
    const Node* root = e.node();
    if (Get(root) < 0) Classify(root);
    return Get(root) == 1;
  }

 private:
  int8_t Get(const Node* n) const { return n->id < known_.size() ? known_[n->id] : -1; }
  void Set(const Node* n, bool v) {
    if (n->id >= known_.size()) known_.resize(std::max<size_t>(n->id + 1, 2 * known_.size()), -1);
    known_[n->id] = v ? 1 : 0;
  }
  void Classify(const Node* root) {
    stack_.assign(1, {root, 0});
    while (!stack_.empty()) {
      auto& [n, next] = stack_.back();
      const Op op = n->op;
      if (op == Op::kVar || op == Op::kDer || op == Op::kPre || op == Op::kTime || op == Op::kInitial) {
        Set(n, false);
        stack_.pop_back();
        continue;
      }
      if (next < n->nargs) {
        const Node* c = n->args[next++];
        if (Get(c) < 0) stack_.emplace_back(c, 0);
        continue;
      }
      bool constant = true;
      for (int i = 0; i < n->nargs; ++i) constant = constant && Get(n->args[i]) == 1;
      const Node* done = n;
      stack_.pop_back();
      Set(done, constant);
    }
  }
  std::vector<int8_t> known_;  // by node id: -1 unknown, 0 no, 1 yes
  std::vector<std::pair<const Node*, int>> stack_;
};

// residual = sum coef_i * var_i + constant, with coefficients and constant parameter-only.
struct AffineForm {
  std::vector<std::pair<const Node*, Expr>> terms;  // at most two
  Expr constant = 0.0;
};

// Decomposes small affine residuals in at most two variables; false for anything else.
bool Decompose(const Expr& e, const Expr& factor, AffineForm& out, int depth, ParameterOnlyCache& parameter_only) {
  if (depth > 12) return false;
  if (parameter_only(e)) {
    out.constant = out.constant + factor * e;
    return true;
  }
  switch (e.op()) {
    case Op::kVar: {
      for (auto& [v, c] : out.terms) {
        if (v == e.node()) {
          c = c + factor;
          return true;
        }
      }
      if (out.terms.size() == 2) return false;
      out.terms.emplace_back(e.node(), factor);
      return true;
    }
    case Op::kAdd: return Decompose(e.arg(0), factor, out, depth + 1, parameter_only) && Decompose(e.arg(1), factor, out, depth + 1, parameter_only);
    case Op::kSub:
      return Decompose(e.arg(0), factor, out, depth + 1, parameter_only) && Decompose(e.arg(1), -factor, out, depth + 1, parameter_only);
    case Op::kNeg: return Decompose(e.arg(0), -factor, out, depth + 1, parameter_only);
    case Op::kMul:
      if (parameter_only(e.arg(0))) return Decompose(e.arg(1), factor * e.arg(0), out, depth + 1, parameter_only);
      if (parameter_only(e.arg(1))) return Decompose(e.arg(0), factor * e.arg(1), out, depth + 1, parameter_only);
      return false;
    case Op::kDiv:
      if (parameter_only(e.arg(1))) return Decompose(e.arg(0), factor / e.arg(1), out, depth + 1, parameter_only);
      return false;
    default: return false;
  }
}

// Decompose of the equation's residual lhs - rhs. When the residual is the plain difference
// node, its two sides are decomposed directly (the same terms in the same order) instead of
// building 10^6 residual nodes that nothing else uses.
bool DecomposeEquation(const sym::Equation& eq, AffineForm& out, ParameterOnlyCache& parameter_only) {
  if (!eq.ResidualIsDifference()) return Decompose(eq.Residual(), Expr(1.0), out, 0, parameter_only);
  if (parameter_only(eq.Lhs()) && parameter_only(eq.Rhs())) {
    out.constant = eq.Residual();
    return true;
  }
  return Decompose(eq.Lhs(), Expr(1.0), out, 1, parameter_only) &&
         Decompose(eq.Rhs(), Expr(-1.0), out, 1, parameter_only);
}

class AliasSets {
 public:
  AliasSets(const flatten::FlatSystem& flat, const std::vector<int>& score)
      : flat_(flat), score_(score), link_(flat.variables.size()), linked_(flat.variables.size(), 0) {}

  // Root, scale and offset of x (x = scale * root + offset), with path compression.
  AliasOf Find(const Node* x) {
    const int i = x->index;
    if (!linked_[i]) return {x, Expr(1.0), Expr(0.0)};
    AliasOf l = link_[i];
    if (l.root == nullptr || !linked_[l.root->index]) return l;
    AliasOf up = Find(l.root);
    AliasOf composed{up.root, l.scale * up.scale, l.scale * up.offset + l.offset};
    link_[i] = composed;
    return composed;
  }

  void Link(const Node* x, AliasOf to) {
    const int i = x->index;
    if (!linked_[i]) order_.push_back(x);
    linked_[i] = 1;
    link_[i] = std::move(to);
  }

  // Tries to use a*x (+ b*y) + c = 0 to eliminate one class root. False: keep the equation.
  bool Absorb(const AffineForm& f) {
    if (f.terms.empty()) return false;
    // In terms of roots: sum coef_i * (scale_i * root_i + offset_i) + c = 0.
    struct Term {
      const Node* root;
      Expr coef;
    };
    std::vector<Term> roots;
    Expr constant = f.constant;
    for (const auto& [v, c] : f.terms) {
      if (Discrete(v)) return false;
      const AliasOf r = Find(v);
      constant = constant + c * r.offset;
      if (r.root == nullptr) continue;
      bool merged = false;
      for (Term& t : roots) {
        if (t.root == r.root) {
          t.coef = t.coef + c * r.scale;
          merged = true;
        }
      }
      if (!merged) roots.push_back({r.root, c * r.scale});
    }
    if (roots.size() == 1) {
      // coef * root + constant = 0: the root is fixed to a parameter expression.
      if (!SafeCoefficient(roots[0].coef)) return false;
      Link(roots[0].root, {nullptr, Expr(0.0), (-constant) / roots[0].coef});
      return true;
    }
    if (roots.size() != 2) return false;
    // Eliminate the lower-scored root whose coefficient is a safe divisor.
    int e = score_[roots[0].root->index] >= score_[roots[1].root->index] ? 1 : 0;
    if (!SafeCoefficient(roots[e].coef)) e = 1 - e;
    if (!SafeCoefficient(roots[e].coef)) return false;
    const Term& gone = roots[e];
    const Term& kept = roots[1 - e];
    // gone = -(kept.coef * kept + constant) / gone.coef
    Link(gone.root, {kept.root, (-kept.coef) / gone.coef, (-constant) / gone.coef});
    return true;
  }

  /// The eliminated variables, in the order they were linked.
  const std::vector<const Node*>& linked() const { return order_; }

 private:
  // Only a nonzero constant is divided by, so no parameter value can make an alias singular.
  static bool SafeCoefficient(const Expr& c) { return c.IsConstant() && c.ConstantValue() != 0.0; }
  bool Discrete(const Node* v) const { return flat_.variables[v->index].discrete; }

  const flatten::FlatSystem& flat_;
  const std::vector<int>& score_;
  std::vector<AliasOf> link_;     // by variable index, valid where linked_
  std::vector<uint8_t> linked_;
  std::vector<const Node*> order_;
};

// How much a variable is worth keeping: under der() (a state), fixed start, any start, own (not a
// port's) variable.
std::vector<int> KeepScores(const flatten::FlatSystem& flat) {
  std::vector<int> score(flat.variables.size(), 0);
  std::vector<uint8_t> seen(flat.ctx->NumNodes(), 0);  // by node id
  std::vector<const Node*> stack;
  for (const auto& eq : flat.equations) {
    for (const Node* root : {eq.eq.lhs, eq.eq.rhs}) {
      if (root == nullptr) continue;
      stack.push_back(root);
      while (!stack.empty()) {
        const Node* n = stack.back();
        stack.pop_back();
        if (seen[n->id]) continue;
        seen[n->id] = 1;
        if (n->op == Op::kDer) {
          const Node* v = n->args[0];
          while (v->op == Op::kDer) v = v->args[0];
          score[v->index] |= 8;
        }
        for (int i = 0; i < n->nargs; ++i) stack.push_back(n->args[i]);
      }
    }
  }
  for (size_t i = 0; i < flat.variables.size(); ++i) {
    const auto& v = flat.variables[i];
    if (v.fixed) score[i] |= 4;
    if (v.has_start) score[i] |= 2;
    const std::string_view name = v.name;
    const std::string_view local = v.component.empty() ? name : name.substr(v.component.size() + 1);
    if (local.find('.') == std::string_view::npos) score[i] |= 1;
  }
  return score;
}

// Fixed start values on variables that alias elimination joined must agree: x = scale*root +
// offset with constant scale and offset turns each fixed start into a value of the root. Two that
// differ can never both hold, so the model is refused here, naming both (netdae check sees it).
// Relations through parameters are left to the initialization, which reports the same conflict.
void CheckFixedStarts(const flatten::FlatSystem& flat, AliasSets& sets) {
  struct Witness {
    const Node* var;
    double root_value;
  };
  std::unordered_map<const Node*, Witness> first;  // root (nullptr: a constant class) -> first fixed start
  auto visit = [&](const Node* v) {
    const flatten::FlatVariable& fv = flat.variables[v->index];
    if (!fv.fixed || !fv.has_start || fv.discrete) return;
    const AliasOf a = sets.Find(v);
    if (!a.scale.IsConstant() || !a.offset.IsConstant()) return;
    const double scale = a.scale.ConstantValue(), offset = a.offset.ConstantValue();
    double value;
    if (a.root == nullptr) {
      value = offset;  // the class is a constant: compare with it directly
      if (std::fabs(fv.start - value) <= 1e-9 * std::max(1.0, std::fabs(value))) return;
    } else {
      if (scale == 0.0) return;
      value = (fv.start - offset) / scale;
    }
    auto [it, inserted] = first.emplace(a.root, Witness{v, value});
    const bool conflict = a.root == nullptr ||
                          (!inserted && std::fabs(it->second.root_value - value) >
                                            1e-9 * std::max(1.0, std::max(std::fabs(value), std::fabs(it->second.root_value))));
    if (!conflict) return;
    std::ostringstream msg;
    msg.precision(12);
    auto describe = [&](const Node* n) {
      const auto& f = flat.variables[n->index];
      std::ostringstream d;
      d.precision(12);
      d << "'" << f.name << "' = " << f.start << " (fixed start";
      if (!f.component.empty()) d << " of component '" << f.component << "'";
      d << ")";
      return d.str();
    };
    if (a.root == nullptr) {
      msg << "conflicting initial conditions: " << describe(v) << ", but the equations fix '" << fv.name << "' = "
          << value;
    } else {
      const Node* other = it->second.var;
      msg << "conflicting initial conditions: " << describe(other) << " and " << describe(v)
          << " cannot both hold: the connections make them one variable";
      if (scale != 1.0 || offset != 0.0)
        msg << " (" << fv.name << " = " << sym::ToString(a.scale) << "*" << flat.variables[a.root->index].name
            << (offset != 0.0 ? " + " + sym::ToString(a.offset) : std::string()) << ")";
    }
    msg << "; remove one of them or make it a guess ({\"value\": ..., \"fixed\": false})";
    throw Error(msg.str(), fv.start_where ? *fv.start_where : Location{});
  };
  for (const Node* v : sets.linked()) visit(v);
  // Then each kept variable that a fixed start reached (an eliminated variable's start is the one
  // most often written at a port, so it is the first witness).
  std::vector<const Node*> roots;
  for (const auto& [root, witness] : first)
    if (root != nullptr) roots.push_back(root);
  std::sort(roots.begin(), roots.end(), [](const Node* a, const Node* b) { return a->index < b->index; });
  for (const Node* r : roots) visit(r);
}

}  // namespace

AliasResult EliminateAliases(const flatten::FlatSystem& flat) {
  AliasResult out;
  const std::vector<int> score = KeepScores(flat);
  AliasSets sets(flat, score);
  std::vector<char> absorbed(flat.equations.size(), 0);
  ParameterOnlyCache parameter_only;
  for (size_t i = 0; i < flat.equations.size(); ++i) {
    AffineForm f;
    if (!DecomposeEquation(flat.equations[i].eq, f, parameter_only)) continue;
    if (sets.Absorb(f)) {
      absorbed[i] = 1;
      ++out.removed_equations;
    }
  }
  CheckFixedStarts(flat, sets);
  out.aliases.reserve(sets.linked().size());
  out.substitution.reserve(sets.linked().size());
  for (const Node* v : sets.linked()) {
    const AliasOf r = sets.Find(v);
    out.aliases.emplace(v, r);
    out.substitution.emplace(v, r.root ? r.scale * Expr(r.root) + r.offset : r.offset);
  }
  sym::Substituter substitute(out.substitution);
  for (size_t i = 0; i < flat.equations.size(); ++i) {
    if (absorbed[i]) continue;
    const sym::Equation& eq = flat.equations[i].eq;
    out.kept.push_back(static_cast<int>(i));
    if (out.substitution.empty()) {
      out.equations.push_back(eq);
      continue;
    }
    const Expr l = substitute(eq.Lhs());
    const Expr r = substitute(eq.Rhs());
    sym::Context& ctx = *flat.ctx;
    out.equations.push_back(sym::Equation{ctx.Lift(l), ctx.Lift(r)});
  }
  return out;
}

Expr Resolve(const AliasResult& aliases, const sym::Node* v) {
  auto it = aliases.substitution.find(v);
  return it == aliases.substitution.end() ? Expr(v) : it->second;
}

}  // namespace netdae::structure
