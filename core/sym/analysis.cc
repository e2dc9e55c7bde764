// core/sym/analysis.cc: evaluation, differentiation, substitution and solve-for on the DAG. Every
// traversal is an explicit-stack post-order with a memo, so long chains never overflow the stack and
// shared subexpressions are visited once.
#include <algorithm>
#include <array>
#include <cmath>
#include <unordered_map>
#include <unordered_set>

#include "core/base/error.h"
#include "core/sym/expr.h"
#include "core/sym/table.h"

namespace netdae::sym {

namespace {

// A stack whose first N entries live inline. The traversals below run millions of times on single
// equations of a few dozen nodes (the sorter's incidence, solvability and solve-for), and a heap
// allocation per call made them allocation-bound.
template <class T, size_t N>
class InlineStack {
 public:
  InlineStack() = default;
  explicit InlineStack(const T& first) { push_back(first); }
  InlineStack(const InlineStack&) = delete;
  InlineStack& operator=(const InlineStack&) = delete;

  void push_back(const T& x) {
    if (size_ == capacity_) Spill();
    data_[size_++] = x;
  }
  template <class... A>
  void emplace_back(A&&... a) {
    push_back(T{std::forward<A>(a)...});
  }
  T& back() { return data_[size_ - 1]; }
  void pop_back() { --size_; }
  bool empty() const { return size_ == 0; }

 private:
  void Spill() {
    if (data_ == inline_.data()) heap_.assign(inline_.begin(), inline_.end());
    heap_.resize(2 * capacity_);
    data_ = heap_.data();
    capacity_ = heap_.size();
  }
  std::array<T, N> inline_{};
  std::vector<T> heap_;
  T* data_ = inline_.data();
  size_t size_ = 0;
  size_t capacity_ = N;
};

// A visited set for one traversal: a flat array searched linearly while small (an equation has a
// few dozen nodes), a hash set beyond that.
class SeenSet {
 public:
  SeenSet() = default;
  explicit SeenSet(const Node* first) { Insert(first); }
  bool Insert(const Node* n) {
    if (big_.empty()) {
      for (size_t i = 0; i < size_; ++i)
        if (small_[i] == n) return false;
      if (size_ < small_.size()) {
        small_[size_++] = n;
        return true;
      }
      big_.insert(small_.begin(), small_.end());
    }
    return big_.insert(n).second;
  }

 private:
  std::array<const Node*, 48> small_{};
  size_t size_ = 0;
  std::unordered_set<const Node*> big_;
};

using NodeStack = InlineStack<const Node*, 64>;
using VisitStack = InlineStack<std::pair<const Node*, int>, 64>;  // node, next argument to visit

// Nodes reachable from root, children before parents, each once.
std::vector<const Node*> PostOrder(const Node* root) {
  std::vector<const Node*> order;
  if (!root) return order;
  SeenSet seen(root);
  VisitStack stack({root, 0});
  while (!stack.empty()) {
    auto& [n, next] = stack.back();
    if (next < n->nargs) {
      const Node* c = n->args[next++];
      if (seen.Insert(c)) stack.emplace_back(c, 0);
    } else {
      order.push_back(n);
      stack.pop_back();
    }
  }
  return order;
}

double Eval1(Op op, double x) {
  switch (op) {
    case Op::kNeg: return -x;
    case Op::kSin: return std::sin(x);
    case Op::kCos: return std::cos(x);
    case Op::kTan: return std::tan(x);
    case Op::kAsin: return std::asin(x);
    case Op::kAcos: return std::acos(x);
    case Op::kAtan: return std::atan(x);
    case Op::kSinh: return std::sinh(x);
    case Op::kCosh: return std::cosh(x);
    case Op::kTanh: return std::tanh(x);
    case Op::kExp: return std::exp(x);
    case Op::kLog: return std::log(x);
    case Op::kLog10: return std::log10(x);
    case Op::kSqrt: return std::sqrt(x);
    case Op::kAbs: return std::fabs(x);
    case Op::kSign: return x > 0 ? 1.0 : (x < 0 ? -1.0 : 0.0);
    case Op::kFloor: return std::floor(x);
    case Op::kNot: return x == 0.0 ? 1.0 : 0.0;
    case Op::kNoEvent:
    case Op::kSmooth: return x;
    default: return NAN;
  }
}

double Eval2(Op op, double x, double y) {
  switch (op) {
    case Op::kAdd: return x + y;
    case Op::kSub: return x - y;
    case Op::kMul: return x * y;
    case Op::kDiv: return x / y;
    case Op::kPow: return std::pow(x, y);
    case Op::kAtan2: return std::atan2(x, y);
    case Op::kMin: return std::fmin(x, y);
    case Op::kMax: return std::fmax(x, y);
    case Op::kLt: return x < y;
    case Op::kLe: return x <= y;
    case Op::kGt: return x > y;
    case Op::kGe: return x >= y;
    case Op::kEq: return x == y;
    case Op::kNe: return x != y;
    case Op::kAnd: return (x != 0.0) && (y != 0.0);
    case Op::kOr: return (x != 0.0) || (y != 0.0);
    default: return NAN;
  }
}

}  // namespace

double Evaluate(const Expr& e, const EvalEnv& env) {
  if (e.IsBare()) return e.ConstantValue();
  const std::vector<const Node*> order = PostOrder(e.node());
  std::unordered_map<const Node*, double> val;
  val.reserve(order.size());
  const Context& ctx = *e.ctx();
  for (const Node* n : order) {
    double v = 0.0;
    auto A = [&](int i) { return val[n->args[i]]; };
    switch (n->op) {
      case Op::kConst: v = n->value; break;
      case Op::kTime: v = env.time; break;
      case Op::kInitial: v = env.initial ? 1.0 : 0.0; break;
      case Op::kParam:
      case Op::kVar:
      case Op::kDer:
      case Op::kPre:
        if (!env.leaf) throw Error("expression '" + ToString(Expr(n)) + "' needs values for its unknowns");
        v = env.leaf(n);
        break;
      case Op::kIf: v = A(0) != 0.0 ? A(1) : A(2); break;
      case Op::kTable1D: v = Interp1(ctx.GetTable1D(n->index), A(0)); break;
      case Op::kTable1DSlope: v = Slope1(ctx.GetTable1D(n->index), A(0)); break;
      case Op::kTable2D: v = Interp2(ctx.GetTable2D(n->index), A(0), A(1)); break;
      case Op::kTable2DDu1: v = Interp2Du1(ctx.GetTable2D(n->index), A(0), A(1)); break;
      case Op::kTable2DDu2: v = Interp2Du2(ctx.GetTable2D(n->index), A(0), A(1)); break;
      default:
        v = n->nargs == 1 ? Eval1(n->op, A(0)) : Eval2(n->op, A(0), A(1));
        break;
    }
    val[n] = v;
  }
  return val[e.node()];
}

namespace {

enum class DiffMode { kPartial, kTime };

// d(node) given the children's derivatives. `d` maps a child node to its derivative.
Expr DiffNode(const Node* n, const std::unordered_map<const Node*, Expr>& d, DiffMode mode,
              const Node* wrt) {
  auto a = [&](int i) { return Expr(n->args[i]); };
  auto da = [&](int i) { return d.at(n->args[i]); };
  Context& ctx = *n->ctx;
  switch (n->op) {
    case Op::kConst:
    case Op::kParam:
    case Op::kInitial:
    case Op::kPre:
      return Expr(0.0);
    case Op::kTime:
      return mode == DiffMode::kTime ? Expr(1.0) : Expr(0.0);
    case Op::kVar:
      if (mode == DiffMode::kTime) return Expr(ctx.Intern(Op::kDer, 0, 0.0, n, nullptr, nullptr));
      return Expr(n == wrt ? 1.0 : 0.0);
    case Op::kDer:
      if (mode == DiffMode::kTime) return Expr(ctx.Intern(Op::kDer, 0, 0.0, n, nullptr, nullptr));
      // der(x) is an unknown of its own in a partial derivative; the x below it is not visited.
      return Expr(n == wrt ? 1.0 : 0.0);
    case Op::kAdd: return da(0) + da(1);
    case Op::kSub: return da(0) - da(1);
    case Op::kMul: return da(0) * a(1) + a(0) * da(1);
    case Op::kDiv: return da(0) / a(1) - a(0) * da(1) / (a(1) * a(1));
    case Op::kPow: {
      if (da(1).IsConstant(0.0)) {
        const Expr k = a(1);
        return k * pow(a(0), k - 1.0) * da(0);
      }
      return Expr(n) * (da(1) * log(a(0)) + a(1) * da(0) / a(0));
    }
    case Op::kNeg: return -da(0);
    case Op::kSin: return cos(a(0)) * da(0);
    case Op::kCos: return -(sin(a(0)) * da(0));
    case Op::kTan: return da(0) / (cos(a(0)) * cos(a(0)));
    case Op::kAsin: return da(0) / sqrt(1.0 - a(0) * a(0));
    case Op::kAcos: return -(da(0) / sqrt(1.0 - a(0) * a(0)));
    case Op::kAtan: return da(0) / (1.0 + a(0) * a(0));
    case Op::kSinh: return cosh(a(0)) * da(0);
    case Op::kCosh: return sinh(a(0)) * da(0);
    case Op::kTanh: return (1.0 - Expr(n) * Expr(n)) * da(0);
    case Op::kExp: return Expr(n) * da(0);
    case Op::kLog: return da(0) / a(0);
    case Op::kLog10: return da(0) / (a(0) * std::log(10.0));
    case Op::kSqrt: return da(0) / (2.0 * Expr(n));
    case Op::kAbs: return sign(a(0)) * da(0);
    case Op::kSign:
    case Op::kFloor:
      return Expr(0.0);
    case Op::kAtan2:  // atan2(y, x)
      return (a(1) * da(0) - a(0) * da(1)) / (a(0) * a(0) + a(1) * a(1));
    case Op::kMin: return IfThenElse(NoEvent(a(0) < a(1)), da(0), da(1));
    case Op::kMax: return IfThenElse(NoEvent(a(0) > a(1)), da(0), da(1));
    case Op::kIf: return IfThenElse(a(0), da(1), da(2));
    case Op::kLt:
    case Op::kLe:
    case Op::kGt:
    case Op::kGe:
    case Op::kEq:
    case Op::kNe:
    case Op::kAnd:
    case Op::kOr:
    case Op::kNot:
      return Expr(0.0);
    case Op::kTable1D:
      return Expr(ctx.Intern(Op::kTable1DSlope, n->index, 0.0, n->args[0], nullptr, nullptr)) * da(0);
    case Op::kTable1DSlope:
      return Expr(0.0);  // piecewise linear: the slope is piecewise constant
    case Op::kTable2D: {
      const Expr d1(ctx.Intern(Op::kTable2DDu1, n->index, 0.0, n->args[0], n->args[1], nullptr));
      const Expr d2(ctx.Intern(Op::kTable2DDu2, n->index, 0.0, n->args[0], n->args[1], nullptr));
      return d1 * da(0) + d2 * da(1);
    }
    case Op::kTable2DDu1:
    case Op::kTable2DDu2:
      return Expr(0.0);
    case Op::kNoEvent: return NoEvent(da(0));
    case Op::kSmooth: return Smooth(n->index > 0 ? n->index - 1 : 0, da(0));
  }
  return Expr(0.0);
}

Expr Diff(const Expr& e, DiffMode mode, const Node* wrt) {
  if (e.IsBare()) return Expr(0.0);
  // Post-order that does not descend below der() or pre(): their operand is not an occurrence.
  std::vector<const Node*> order;
  {
    SeenSet seen(e.node());
    VisitStack stack({e.node(), 0});
    while (!stack.empty()) {
      auto& [n, next] = stack.back();
      const bool leaf = n->op == Op::kDer || n->op == Op::kPre;
      if (!leaf && next < n->nargs) {
        const Node* c = n->args[next++];
        if (seen.Insert(c)) stack.emplace_back(c, 0);
      } else {
        order.push_back(n);
        stack.pop_back();
      }
    }
  }
  std::unordered_map<const Node*, Expr> d;
  d.reserve(order.size());
  for (const Node* n : order) d.emplace(n, DiffNode(n, d, mode, wrt));
  return d.at(e.node());
}

}  // namespace

Expr Differentiate(const Expr& e, const Expr& v) {
  NETDAE_CHECK(v.Is(Op::kVar) || v.Is(Op::kDer));
  return Diff(e, DiffMode::kPartial, v.node());
}

Expr TimeDerivative(const Expr& e) { return Diff(e, DiffMode::kTime, nullptr); }

namespace {

// pre() of an expression: pre of each variable in it (parameters and constants are their own pre).
Expr PreOf(const Expr& a);

// Post-order that optionally does not descend below der() and pre().
std::vector<const Node*> PostOrderOpaque(const Node* root, bool opaque_der) {
  std::vector<const Node*> order;
  SeenSet seen(root);
  VisitStack stack({root, 0});
  while (!stack.empty()) {
    auto& [n, next] = stack.back();
    const bool leaf = opaque_der && (n->op == Op::kDer || n->op == Op::kPre);
    if (!leaf && next < n->nargs) {
      const Node* c = n->args[next++];
      if (seen.Insert(c)) stack.emplace_back(c, 0);
    } else {
      order.push_back(n);
      stack.pop_back();
    }
  }
  return order;
}

// Node n with its arguments replaced: der(x) with x replaced is the replacement's time derivative,
// pre(x) the pre of each of its variables, anything else the same operation on the new arguments.
Expr Rebuild(const Node* n, const std::vector<Expr>& args) {
  if (n->op == Op::kDer) return der(args[0]);
  if (n->op == Op::kPre) return PreOf(args[0]);
  return Make(n->op, args, n->index);
}

Expr SubstituteImpl(const Expr& e, const std::unordered_map<const Node*, Expr>& map, bool opaque_der) {
  if (e.IsBare()) return e;
  const std::vector<const Node*> order = PostOrderOpaque(e.node(), opaque_der);
  std::unordered_map<const Node*, Expr> out;
  out.reserve(order.size());
  for (const Node* n : order) {
    auto it = map.find(n);
    if (it != map.end()) {
      out.emplace(n, it->second);
      continue;
    }
    if (n->nargs == 0 || (opaque_der && (n->op == Op::kDer || n->op == Op::kPre))) {
      out.emplace(n, Expr(n));
      continue;
    }
    bool changed = false;
    std::vector<Expr> args;
    args.reserve(n->nargs);
    for (int i = 0; i < n->nargs; ++i) {
      const Expr& c = out.at(n->args[i]);
      changed |= c.node() != n->args[i];
      args.push_back(c);
    }
    out.emplace(n, changed ? Rebuild(n, args) : Expr(n));
  }
  return out.at(e.node());
}

Expr PreOf(const Expr& a) {
  if (a.IsConstant() || a.Is(Op::kParam) || a.Is(Op::kVar)) return pre(a);
  std::vector<const Node*> unknowns;
  CollectUnknowns(a, unknowns);
  std::unordered_map<const Node*, Expr> m;
  for (const Node* x : unknowns)
    if (x->op == Op::kVar) m.emplace(x, pre(Expr(x)));
  return SubstituteImpl(a, m, true);
}

}  // namespace

Expr Substitute(const Expr& e, const std::unordered_map<const Node*, Expr>& map) {
  return SubstituteImpl(e, map, false);
}

Substituter::Substituter(const std::unordered_map<const Node*, Expr>& map) : map_(map) {
  if (map_.empty()) return;
  // One pass over the (node-based, cache-unfriendly) map; the keys' context sizes the flags.
  is_key_.assign(map_.begin()->first->ctx->NumNodes(), 0);
  for (const auto& [n, e] : map_) {
    if (n->id >= is_key_.size()) is_key_.resize(n->id + 1, 0);
    is_key_[n->id] = 1;
  }
}

void Substituter::Remember(const Node* n, const Expr& e) {
  if (n->id >= done_.size()) {
    // Sized to the context at once: growing by doubling copied the memo of 10^6 nodes repeatedly.
    const size_t size = std::max<size_t>({n->id + 1, 2 * done_.size(), n->ctx->NumNodes()});
    done_.resize(size, 0);
    memo_.resize(size);
  }
  done_[n->id] = 1;
  memo_[n->id] = e;
}

Expr Substituter::operator()(const Expr& e) {
  if (e.IsBare()) return e;
  if (Known(e.node())) return memo_[e.node()->id];
  // Post-order over the nodes not yet in the memo (stack_ and args_ are reused across calls).
  std::vector<std::pair<const Node*, int>>& stack = stack_;
  std::vector<Expr>& args = args_;
  stack.assign(1, {e.node(), 0});
  while (!stack.empty()) {
    auto& [n, next] = stack.back();
    if (next == 0 && MaybeKey(n)) {
      if (auto it = map_.find(n); it != map_.end()) {
        Remember(n, it->second);
        stack.pop_back();
        continue;
      }
    }
    if (next < n->nargs) {
      const Node* c = n->args[next++];
      if (!Known(c)) stack.emplace_back(c, 0);
      continue;
    }
    const Node* node = n;
    stack.pop_back();
    if (node->nargs == 0) {
      Remember(node, Expr(node));
      continue;
    }
    bool changed = false;
    args.clear();
    for (int i = 0; i < node->nargs; ++i) {
      const Expr& c = memo_[node->args[i]->id];
      changed |= c.node() != node->args[i];
      args.push_back(c);
    }
    Remember(node, changed ? Rebuild(node, args) : Expr(node));
  }
  return memo_[e.node()->id];
}

bool Depends(const Expr& e, const Expr& v) {
  if (e.IsBare()) return false;
  std::vector<const Node*> u;
  CollectUnknowns(e, u);
  for (const Node* n : u)
    if (n == v.node()) return true;
  return false;
}

void CollectUnknowns(const Expr& e, std::vector<const Node*>& out) {
  if (e.IsBare()) return;
  SeenSet seen(e.node());
  NodeStack stack(e.node());
  while (!stack.empty()) {
    const Node* n = stack.back();
    stack.pop_back();
    if (n->op == Op::kVar || n->op == Op::kDer) {
      out.push_back(n);
      continue;
    }
    if (n->op == Op::kPre) continue;
    for (int i = 0; i < n->nargs; ++i)
      if (seen.Insert(n->args[i])) stack.push_back(n->args[i]);
  }
}

namespace {

// True if f is affine in v: v enters only through +, -, unary -, multiplication by a factor free
// of v, division by a divisor free of v, and branches of an if whose condition is free of v.
bool IsAffine(const Node* f, const Node* v, std::unordered_map<const Node*, int>& memo) {
  // memo: 0 = free of v, 1 = affine in v, 2 = not affine
  std::vector<const Node*> order;
  {
    SeenSet seen(f);
    VisitStack stack({f, 0});
    while (!stack.empty()) {
      auto& [n, next] = stack.back();
      const bool leaf = n->op == Op::kDer || n->op == Op::kPre;
      if (!leaf && next < n->nargs) {
        const Node* c = n->args[next++];
        if (seen.Insert(c)) stack.emplace_back(c, 0);
      } else {
        order.push_back(n);
        stack.pop_back();
      }
    }
  }
  for (const Node* n : order) {
    int s = 0;
    if (n == v) {
      s = 1;
    } else if (n->nargs == 0 || n->op == Op::kDer || n->op == Op::kPre) {
      s = 0;
    } else {
      int worst = 0;
      for (int i = 0; i < n->nargs; ++i) worst = std::max(worst, memo.at(n->args[i]));
      if (worst == 0) {
        s = 0;
      } else if (worst == 2) {
        s = 2;
      } else {
        auto st = [&](int i) { return memo.at(n->args[i]); };
        switch (n->op) {
          case Op::kAdd:
          case Op::kSub:
          case Op::kNeg:
          case Op::kNoEvent:
          case Op::kSmooth:
            s = 1;
            break;
          case Op::kMul: s = (st(0) == 0 || st(1) == 0) ? 1 : 2; break;
          case Op::kDiv: s = st(1) == 0 ? 1 : 2; break;
          case Op::kIf: s = st(0) == 0 ? 1 : 2; break;
          default: s = 2; break;
        }
      }
    }
    memo[n] = s;
  }
  return memo.at(f) <= 1;
}

}  // namespace

SolveResult LinearCoefficient(const Expr& f, const Expr& v) {
  SolveResult r;
  if (f.IsBare() || !Depends(f, v)) {
    r.reason = "'" + ToString(v) + "' does not occur in it";
    return r;
  }
  std::unordered_map<const Node*, int> memo;
  if (!IsAffine(f.node(), v.node(), memo)) {
    r.reason = "'" + ToString(v) + "' occurs nonlinearly";
    return r;
  }
  r.coefficient = Differentiate(f, v);
  if (r.coefficient.IsConstant(0.0)) {
    r.reason = "the coefficient of '" + ToString(v) + "' is zero";
    return r;
  }
  r.ok = true;
  return r;
}

namespace {

// f = a*v + b by one recursive pass for the shapes equations usually have (sums, differences,
// negations, products and quotients by factors free of v); false for anything else, which the
// general path (IsAffine, Differentiate, Substitute) then handles.
bool SplitLinear(const Expr& f, const Node* v, Expr& a, Expr& b, int depth) {
  if (depth > 24) return false;
  if (f.IsBare()) {
    a = 0.0;
    b = f;
    return true;
  }
  const Node* n = f.node();
  if (n == v) {
    a = 1.0;
    b = 0.0;
    return true;
  }
  switch (n->op) {
    case Op::kConst: case Op::kParam: case Op::kTime: case Op::kVar: case Op::kDer: case Op::kPre:
      if (n->op == Op::kDer && n->args[0] == v) return false;  // der(v) is not free of v's meaning
      a = 0.0;
      b = f;
      return true;
    case Op::kAdd: case Op::kSub: {
      Expr a0, b0, a1, b1;
      if (!SplitLinear(Expr(n->args[0]), v, a0, b0, depth + 1) || !SplitLinear(Expr(n->args[1]), v, a1, b1, depth + 1))
        return false;
      if (n->op == Op::kAdd) {
        a = a0 + a1;
        b = b0 + b1;
      } else {
        a = a0 - a1;
        b = b0 - b1;
      }
      return true;
    }
    case Op::kNeg: {
      Expr a0, b0;
      if (!SplitLinear(Expr(n->args[0]), v, a0, b0, depth + 1)) return false;
      a = -a0;
      b = -b0;
      return true;
    }
    case Op::kMul: case Op::kDiv: {
      Expr a0, b0, a1, b1;
      if (!SplitLinear(Expr(n->args[0]), v, a0, b0, depth + 1) || !SplitLinear(Expr(n->args[1]), v, a1, b1, depth + 1))
        return false;
      if (n->op == Op::kMul) {
        if (a0.IsConstant(0.0)) {  // factor * (a1 v + b1)
          a = b0 * a1;
          b = b0 * b1;
          return true;
        }
        if (a1.IsConstant(0.0)) {
          a = a0 * b1;
          b = b0 * b1;
          return true;
        }
        return false;
      }
      if (!a1.IsConstant(0.0)) return false;  // v in a divisor
      a = a0 / b1;
      b = b0 / b1;
      return true;
    }
    default: {
      // Any other operation: fine if v does not occur below it.
      std::vector<const Node*> u;
      CollectUnknowns(f, u);
      for (const Node* x : u)
        if (x == v) return false;
      a = 0.0;
      b = f;
      return true;
    }
  }
}

}  // namespace

SolveResult SolveFor(const Equation& eq, const Expr& v) {
  if (!v.IsBare()) {
    // The residual's split from its two sides when it is their plain difference: the sorter
    // solves 10^6 equations, and building each one's residual node only to split it interned a
    // node per equation.
    Expr a, b;
    bool split;
    if (eq.ResidualIsDifference()) {
      Expr a0, b0, a1, b1;
      split = SplitLinear(eq.Lhs(), v.node(), a0, b0, 1) && SplitLinear(eq.Rhs(), v.node(), a1, b1, 1);
      if (split) {
        a = a0 - a1;
        b = b0 - b1;
      }
    } else {
      split = SplitLinear(eq.Residual(), v.node(), a, b, 0);
    }
    if (split && !a.IsConstant(0.0)) {
      // a free of v by construction (it is built from factors free of v).
      SolveResult fast;
      fast.ok = true;
      fast.coefficient = a;
      fast.value = (-b) / a;
      return fast;
    }
  }
  const Expr f = eq.Residual();
  SolveResult r = LinearCoefficient(f, v);
  if (!r.ok) return r;
  std::unordered_map<const Node*, Expr> zero{{v.node(), Expr(0.0)}};
  const Expr b = SubstituteImpl(f, zero, /*opaque_der=*/true);
  // f = a v + b  =>  v = -b / a
  r.value = (-b) / r.coefficient;
  return r;
}

}  // namespace netdae::sym
