// core/sym/expr.cc: the hash-consed node arena and the simplifying expression builders.
#include "core/sym/expr.h"

#include <bit>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>

#include "core/base/error.h"

namespace netdae::sym {

int Arity(Op op) {
  switch (op) {
    case Op::kConst:
    case Op::kParam:
    case Op::kVar:
    case Op::kTime:
    case Op::kInitial:
      return 0;
    case Op::kDer:
    case Op::kPre:
    case Op::kNeg:
    case Op::kSin:
    case Op::kCos:
    case Op::kTan:
    case Op::kAsin:
    case Op::kAcos:
    case Op::kAtan:
    case Op::kSinh:
    case Op::kCosh:
    case Op::kTanh:
    case Op::kExp:
    case Op::kLog:
    case Op::kLog10:
    case Op::kSqrt:
    case Op::kAbs:
    case Op::kSign:
    case Op::kFloor:
    case Op::kNot:
    case Op::kTable1D:
    case Op::kTable1DSlope:
    case Op::kNoEvent:
    case Op::kSmooth:
      return 1;
    case Op::kIf:
      return 3;
    default:
      return 2;
  }
}

std::string_view OpName(Op op) {
  switch (op) {
    case Op::kConst: return "const";
    case Op::kParam: return "param";
    case Op::kVar: return "var";
    case Op::kTime: return "time";
    case Op::kInitial: return "initial";
    case Op::kDer: return "der";
    case Op::kPre: return "pre";
    case Op::kAdd: return "+";
    case Op::kSub: return "-";
    case Op::kMul: return "*";
    case Op::kDiv: return "/";
    case Op::kPow: return "^";
    case Op::kNeg: return "-";
    case Op::kSin: return "sin";
    case Op::kCos: return "cos";
    case Op::kTan: return "tan";
    case Op::kAsin: return "asin";
    case Op::kAcos: return "acos";
    case Op::kAtan: return "atan";
    case Op::kSinh: return "sinh";
    case Op::kCosh: return "cosh";
    case Op::kTanh: return "tanh";
    case Op::kExp: return "exp";
    case Op::kLog: return "log";
    case Op::kLog10: return "log10";
    case Op::kSqrt: return "sqrt";
    case Op::kAbs: return "abs";
    case Op::kSign: return "sign";
    case Op::kFloor: return "floor";
    case Op::kAtan2: return "atan2";
    case Op::kMin: return "min";
    case Op::kMax: return "max";
    case Op::kIf: return "if";
    case Op::kLt: return "<";
    case Op::kLe: return "<=";
    case Op::kGt: return ">";
    case Op::kGe: return ">=";
    case Op::kEq: return "==";
    case Op::kNe: return "<>";
    case Op::kAnd: return "and";
    case Op::kOr: return "or";
    case Op::kNot: return "not";
    case Op::kTable1D: return "table1d";
    case Op::kTable1DSlope: return "table1d_slope";
    case Op::kTable2D: return "table2d";
    case Op::kTable2DDu1: return "table2d_du1";
    case Op::kTable2DDu2: return "table2d_du2";
    case Op::kNoEvent: return "noEvent";
    case Op::kSmooth: return "smooth";
  }
  return "?";
}

bool IsRelation(Op op) {
  return op == Op::kLt || op == Op::kLe || op == Op::kGt || op == Op::kGe || op == Op::kEq ||
         op == Op::kNe;
}

bool IsBoolean(Op op) { return IsRelation(op) || op == Op::kAnd || op == Op::kOr || op == Op::kNot; }

// ---- Context ----------------------------------------------------------------------------------

Context::Context() { table_.resize(1024); }

bool Context::Key::operator==(const Key& o) const {
  return op == o.op && index == o.index && std::bit_cast<uint64_t>(value) == std::bit_cast<uint64_t>(o.value) &&
         a[0] == o.a[0] && a[1] == o.a[1] && a[2] == o.a[2];
}

size_t Context::KeyHash::operator()(const Key& k) const {
  // FNV-style mix of the fields; pointers are unique per node.
  uint64_t h = 1469598103934665603ull;
  auto mix = [&h](uint64_t x) {
    h ^= x + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
  };
  mix(static_cast<uint64_t>(k.op));
  mix(static_cast<uint64_t>(static_cast<uint32_t>(k.index)));
  mix(std::bit_cast<uint64_t>(k.value));
  for (const Node* p : k.a) mix(reinterpret_cast<uintptr_t>(p));
  // Final avalanche (MurmurHash3's fmix64): the intern table probes on the low bits.
  h ^= h >> 33;
  h *= 0xff51afd7ed558ccdull;
  h ^= h >> 33;
  h *= 0xc4ceb9fe1a85ec53ull;
  h ^= h >> 33;
  return static_cast<size_t>(h);
}

uint64_t Context::HashOf(const Node& n) {
  return KeyHash{}(Key{n.op, n.index, n.value, {n.args[0], n.args[1], n.args[2]}});
}

const Node* Context::Intern(Op op, int32_t index, double value, const Node* a0, const Node* a1,
                            const Node* a2) {
  if (value == 0.0) value = 0.0;  // -0.0 and 0.0 are one constant
  // NaNs differ in sign and payload bits (0/0 gives -nan on x86, log(-1) may not); one NaN constant.
  if (std::isnan(value)) value = std::numeric_limits<double>::quiet_NaN();
  const Key key{op, index, value, {a0, a1, a2}};
  const uint64_t h = KeyHash{}(key);
  const uint32_t tag = static_cast<uint32_t>(h >> 32);
  const size_t mask = table_.size() - 1;
  size_t at = static_cast<size_t>(h) & mask;
  for (; table_[at].id_plus_one != 0; at = (at + 1) & mask) {
    if (table_[at].tag != tag) continue;
    const Node* c = NodeAt(table_[at].id_plus_one - 1);
    if (c->op == op && c->index == index && std::bit_cast<uint64_t>(c->value) == std::bit_cast<uint64_t>(value) &&
        c->args[0] == a0 && c->args[1] == a1 && c->args[2] == a2)
      return c;
  }
  NETDAE_CHECK(num_nodes_ < std::numeric_limits<uint32_t>::max());
  if ((num_nodes_ & (kChunkSize - 1)) == 0) chunks_.push_back(std::make_unique_for_overwrite<Node[]>(kChunkSize));
  const uint32_t id = static_cast<uint32_t>(num_nodes_++);
  Node& n = chunks_.back()[id & (kChunkSize - 1)];
  n = Node{};
  n.op = op;
  n.nargs = static_cast<uint8_t>(Arity(op));
  n.index = index;
  n.id = id;
  n.value = value;
  n.args[0] = a0;
  n.args[1] = a1;
  n.args[2] = a2;
  n.ctx = this;
  table_[at] = {tag, id + 1};
  if (4 * ++table_used_ > 3 * table_.size()) Grow();
  return &n;
}

void Context::Grow() {
  // Re-inserting in id order reads the nodes sequentially; the slots' tags are not enough to
  // place a node, so its hash is recomputed from its fields.
  const size_t size = table_.size() * 2;
  std::vector<Slot>().swap(table_);  // the old slots are not needed: free them before allocating
  table_.assign(size, Slot{});
  const size_t mask = table_.size() - 1;
  for (uint32_t id = 0; id < num_nodes_; ++id) {
    const uint64_t h = HashOf(*NodeAt(id));
    size_t at = static_cast<size_t>(h) & mask;
    while (table_[at].id_plus_one != 0) at = (at + 1) & mask;
    table_[at] = {static_cast<uint32_t>(h >> 32), id + 1};
  }
}

const Node* Context::Lift(const Expr& e) {
  if (e.node()) return e.node();
  return Intern(Op::kConst, 0, e.ConstantValue(), nullptr, nullptr, nullptr);
}

Expr Context::Constant(double v) { return Expr(Intern(Op::kConst, 0, v, nullptr, nullptr, nullptr)); }

int Context::NameIndex::Find(std::string_view name, const std::vector<std::string>& names) const {
  const uint64_t h = std::hash<std::string_view>{}(name);
  const uint32_t tag = static_cast<uint32_t>(h >> 32);
  const size_t mask = slots_.size() - 1;
  for (size_t at = static_cast<size_t>(h) & mask; slots_[at].index >= 0; at = (at + 1) & mask)
    if (slots_[at].tag == tag && names[slots_[at].index] == name) return slots_[at].index;
  return -1;
}

void Context::NameIndex::Insert(int index, const std::vector<std::string>& names) {
  if (2 * (used_ + 1) > slots_.size()) {
    // Double and re-place every name (the slots keep only the high half of each hash).
    const size_t size = 2 * slots_.size();
    std::vector<Slot>().swap(slots_);
    slots_.assign(size, Slot{});
    used_ = 0;
    for (int i = 0; i < index; ++i) Insert(i, names);
  }
  const uint64_t h = std::hash<std::string_view>{}(names[index]);
  const size_t mask = slots_.size() - 1;
  size_t at = static_cast<size_t>(h) & mask;
  while (slots_[at].index >= 0) at = (at + 1) & mask;
  slots_[at] = {static_cast<uint32_t>(h >> 32), index};
  ++used_;
}

Expr Context::Parameter(const std::string& name) {
  if (const int i = param_index_.Find(name, param_names_); i >= 0) return Expr(param_nodes_[i]);
  const int idx = static_cast<int>(param_names_.size());
  const Node* n = Intern(Op::kParam, idx, 0.0, nullptr, nullptr, nullptr);
  param_names_.push_back(name);
  param_nodes_.push_back(n);
  param_index_.Insert(idx, param_names_);
  return Expr(n);
}

Expr Context::Variable(const std::string& name) {
  if (const int i = var_index_.Find(name, var_names_); i >= 0) return Expr(var_nodes_[i]);
  const int idx = static_cast<int>(var_names_.size());
  const Node* n = Intern(Op::kVar, idx, 0.0, nullptr, nullptr, nullptr);
  var_names_.push_back(name);
  var_nodes_.push_back(n);
  var_index_.Insert(idx, var_names_);
  return Expr(n);
}

Expr Context::FindVariable(const std::string& name) const {
  const int i = var_index_.Find(name, var_names_);
  return i < 0 ? Expr() : Expr(var_nodes_[i]);
}

Expr Context::FindParameter(const std::string& name) const {
  const int i = param_index_.Find(name, param_names_);
  return i < 0 ? Expr() : Expr(param_nodes_[i]);
}

Expr Context::Time() { return Expr(Intern(Op::kTime, 0, 0.0, nullptr, nullptr, nullptr)); }
Expr Context::Initial() { return Expr(Intern(Op::kInitial, 0, 0.0, nullptr, nullptr, nullptr)); }

int Context::AddTable1D(Table1D t) {
  tables1d_.push_back(std::move(t));
  return static_cast<int>(tables1d_.size()) - 1;
}

int Context::AddTable2D(Table2D t) {
  tables2d_.push_back(std::move(t));
  return static_cast<int>(tables2d_.size()) - 1;
}

// ---- Expr / Equation --------------------------------------------------------------------------

bool Expr::Same(const Expr& o) const {
  if (node_ && o.node_) return node_ == o.node_;
  if (IsConstant() && o.IsConstant()) return ConstantValue() == o.ConstantValue();
  return false;
}

Equation Expr::operator==(const Expr& rhs) const {
  Context* c = ctx() ? ctx() : rhs.ctx();
  NETDAE_CHECK(c != nullptr);  // an equation between two bare numbers has no unknown
  return Equation{c->Lift(*this), c->Lift(rhs)};
}

Expr Equation::Lhs() const { return Expr(lhs); }
Expr Equation::Rhs() const { return Expr(rhs); }
Expr Equation::Residual() const { return Expr(lhs) - Expr(rhs); }

bool Equation::ResidualIsDifference() const {
  // The cases in which operator- simplifies, conservatively: constants, equal sides, a negation.
  return lhs && rhs && lhs->op != Op::kConst && rhs->op != Op::kConst && lhs != rhs && rhs->op != Op::kNeg;
}

// ---- builders ---------------------------------------------------------------------------------

namespace {

Context* CtxOf(const Expr& a, const Expr& b = Expr(), const Expr& c = Expr()) {
  if (a.ctx()) return a.ctx();
  if (b.ctx()) return b.ctx();
  return c.ctx();
}

Expr Build(Op op, const Expr& a, const Expr& b = Expr(), const Expr& c = Expr(), int index = 0) {
  Context* ctx = CtxOf(a, b, c);
  NETDAE_CHECK(ctx != nullptr);
  const int n = Arity(op);
  const Node* a0 = ctx->Lift(a);
  const Node* a1 = n > 1 ? ctx->Lift(b) : nullptr;
  const Node* a2 = n > 2 ? ctx->Lift(c) : nullptr;
  return Expr(ctx->Intern(op, index, 0.0, a0, a1, a2));
}

double Fold1(Op op, double x) {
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
    default: NETDAE_CHECK(false && "not a unary operator");
  }
  return 0.0;
}

double Fold2(Op op, double x, double y) {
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
    default: NETDAE_CHECK(false && "not a binary operator");
  }
  return 0.0;
}

// Canonical order for commutative operators: a constant first, else by creation id.
void Canonical(Expr& a, Expr& b) {
  if (b.IsConstant() && !a.IsConstant()) std::swap(a, b);
  else if (!a.IsConstant() && !b.IsConstant() && b.id() < a.id()) std::swap(a, b);
}

Expr Unary(Op op, const Expr& a) {
  if (a.IsConstant()) return Expr(Fold1(op, a.ConstantValue()));
  return Build(op, a);
}

}  // namespace

Expr operator-(const Expr& a) {
  if (a.IsConstant()) return Expr(-a.ConstantValue());
  if (a.Is(Op::kNeg)) return a.arg(0);
  if (a.Is(Op::kSub)) return a.arg(1) - a.arg(0);
  return Build(Op::kNeg, a);
}

Expr operator+(const Expr& a0, const Expr& b0) {
  Expr a = a0, b = b0;
  if (a.IsConstant() && b.IsConstant()) return Expr(a.ConstantValue() + b.ConstantValue());
  if (a.IsConstant(0.0)) return b;
  if (b.IsConstant(0.0)) return a;
  if (b.Is(Op::kNeg)) return a - b.arg(0);
  if (a.Is(Op::kNeg)) return b - a.arg(0);
  Canonical(a, b);
  return Build(Op::kAdd, a, b);
}

Expr operator-(const Expr& a, const Expr& b) {
  if (a.IsConstant() && b.IsConstant()) return Expr(a.ConstantValue() - b.ConstantValue());
  if (b.IsConstant(0.0)) return a;
  if (a.IsConstant(0.0)) return -b;
  if (a.Same(b)) return Expr(0.0);
  if (b.Is(Op::kNeg)) return a + b.arg(0);
  if (b.IsConstant() && b.ConstantValue() < 0) return a + Expr(-b.ConstantValue());
  return Build(Op::kSub, a, b);
}

Expr operator*(const Expr& a0, const Expr& b0) {
  Expr a = a0, b = b0;
  if (a.IsConstant() && b.IsConstant()) return Expr(a.ConstantValue() * b.ConstantValue());
  Canonical(a, b);
  if (a.IsConstant()) {
    const double c = a.ConstantValue();
    if (c == 0.0) return Expr(0.0);
    if (c == 1.0) return b;
    if (c == -1.0) return -b;
    // c1 * (c2 * x) = (c1 c2) * x
    if (b.Is(Op::kMul) && b.arg(0).IsConstant()) return Expr(c * b.arg(0).ConstantValue()) * b.arg(1);
    if (b.Is(Op::kNeg)) return Expr(-c) * b.arg(0);
  }
  if (a.Is(Op::kNeg) && b.Is(Op::kNeg)) return a.arg(0) * b.arg(0);
  if (a.Is(Op::kNeg)) return -(a.arg(0) * b);
  if (b.Is(Op::kNeg)) return -(a * b.arg(0));
  return Build(Op::kMul, a, b);
}

Expr operator/(const Expr& a, const Expr& b) {
  // Constants fold under IEEE rules, 1/0 to inf and 0/0 to NaN, as the tape would compute them.
  // Not folding left a node with no context when both were bare (an abort on "1/0"), and let the
  // 0/x rule below turn 0/0 into 0.
  if (a.IsConstant() && b.IsConstant()) return Expr(a.ConstantValue() / b.ConstantValue());
  if (b.IsConstant(1.0)) return a;
  if (b.IsConstant(-1.0)) return -a;
  if (a.IsConstant(0.0)) return Expr(0.0);
  if (a.Same(b)) return Expr(1.0);
  // a / (1 / c) = a * c: keeps solved forms like x = y*J instead of y/(1/J).
  if (b.Is(Op::kDiv) && b.arg(0).IsConstant(1.0)) return a * b.arg(1);
  if (a.Is(Op::kNeg) && b.Is(Op::kNeg)) return a.arg(0) / b.arg(0);
  if (b.Is(Op::kNeg)) return -(a / b.arg(0));
  if (a.Is(Op::kNeg)) return -(a.arg(0) / b);
  return Build(Op::kDiv, a, b);
}

Expr pow(const Expr& a, const Expr& b) {
  if (a.IsConstant() && b.IsConstant()) return Expr(std::pow(a.ConstantValue(), b.ConstantValue()));
  if (b.IsConstant(1.0)) return a;
  if (b.IsConstant(0.0)) return Expr(1.0);
  if (a.IsConstant(1.0)) return Expr(1.0);
  return Build(Op::kPow, a, b);
}

namespace {
Expr Relation(Op op, const Expr& a, const Expr& b) {
  if (a.IsConstant() && b.IsConstant()) return Expr(Fold2(op, a.ConstantValue(), b.ConstantValue()));
  return Build(op, a, b);
}
}  // namespace

Expr operator<(const Expr& a, const Expr& b) { return Relation(Op::kLt, a, b); }
Expr operator<=(const Expr& a, const Expr& b) { return Relation(Op::kLe, a, b); }
Expr operator>(const Expr& a, const Expr& b) { return Relation(Op::kGt, a, b); }
Expr operator>=(const Expr& a, const Expr& b) { return Relation(Op::kGe, a, b); }
Expr Equal(const Expr& a, const Expr& b) { return Relation(Op::kEq, a, b); }
Expr NotEqual(const Expr& a, const Expr& b) { return Relation(Op::kNe, a, b); }

Expr And(const Expr& a, const Expr& b) {
  if (a.IsConstant()) return a.ConstantValue() != 0.0 ? (b.IsConstant() ? Expr(b.ConstantValue() != 0.0) : b) : Expr(0.0);
  if (b.IsConstant()) return b.ConstantValue() != 0.0 ? a : Expr(0.0);
  if (a.Same(b)) return a;
  return Build(Op::kAnd, a, b);
}

Expr Or(const Expr& a, const Expr& b) {
  if (a.IsConstant()) return a.ConstantValue() != 0.0 ? Expr(1.0) : (b.IsConstant() ? Expr(b.ConstantValue() != 0.0) : b);
  if (b.IsConstant()) return b.ConstantValue() != 0.0 ? Expr(1.0) : a;
  if (a.Same(b)) return a;
  return Build(Op::kOr, a, b);
}

Expr Not(const Expr& a) {
  if (a.IsConstant()) return Expr(a.ConstantValue() == 0.0 ? 1.0 : 0.0);
  if (a.Is(Op::kNot)) return a.arg(0);
  return Build(Op::kNot, a);
}

Expr IfThenElse(const Expr& c, const Expr& a, const Expr& b) {
  if (c.IsConstant()) return c.ConstantValue() != 0.0 ? a : b;
  if (a.Same(b)) return a;
  return Build(Op::kIf, c, a, b);
}

Expr sin(const Expr& a) { return Unary(Op::kSin, a); }
Expr cos(const Expr& a) { return Unary(Op::kCos, a); }
Expr tan(const Expr& a) { return Unary(Op::kTan, a); }
Expr asin(const Expr& a) { return Unary(Op::kAsin, a); }
Expr acos(const Expr& a) { return Unary(Op::kAcos, a); }
Expr atan(const Expr& a) { return Unary(Op::kAtan, a); }
Expr sinh(const Expr& a) { return Unary(Op::kSinh, a); }
Expr cosh(const Expr& a) { return Unary(Op::kCosh, a); }
Expr tanh(const Expr& a) { return Unary(Op::kTanh, a); }
Expr exp(const Expr& a) { return Unary(Op::kExp, a); }
Expr log(const Expr& a) { return Unary(Op::kLog, a); }
Expr log10(const Expr& a) { return Unary(Op::kLog10, a); }
Expr sqrt(const Expr& a) { return Unary(Op::kSqrt, a); }
Expr abs(const Expr& a) {
  if (a.Is(Op::kNeg)) return abs(a.arg(0));
  if (a.Is(Op::kAbs)) return a;
  return Unary(Op::kAbs, a);
}
Expr sign(const Expr& a) { return Unary(Op::kSign, a); }
Expr floor(const Expr& a) { return Unary(Op::kFloor, a); }

Expr atan2(const Expr& y, const Expr& x) {
  if (y.IsConstant() && x.IsConstant()) return Expr(std::atan2(y.ConstantValue(), x.ConstantValue()));
  return Build(Op::kAtan2, y, x);
}

Expr min(const Expr& a, const Expr& b) {
  if (a.IsConstant() && b.IsConstant()) return Expr(std::fmin(a.ConstantValue(), b.ConstantValue()));
  if (a.Same(b)) return a;
  return Build(Op::kMin, a, b);
}

Expr max(const Expr& a, const Expr& b) {
  if (a.IsConstant() && b.IsConstant()) return Expr(std::fmax(a.ConstantValue(), b.ConstantValue()));
  if (a.Same(b)) return a;
  return Build(Op::kMax, a, b);
}

Expr der(const Expr& v) {
  if (v.Is(Op::kVar) || v.Is(Op::kDer)) return Build(Op::kDer, v);
  return TimeDerivative(v);
}

Expr pre(const Expr& v) {
  if (v.IsConstant() || v.Is(Op::kParam)) return v;
  if (!v.Is(Op::kVar)) throw Error("pre() takes a variable, got '" + ToString(v) + "'");
  return Build(Op::kPre, v);
}

Expr NoEvent(const Expr& a) {
  if (a.IsConstant() || a.Is(Op::kNoEvent) || a.Is(Op::kVar) || a.Is(Op::kParam)) return a;
  return Build(Op::kNoEvent, a);
}

Expr Smooth(int order, const Expr& a) {
  if (a.IsConstant() || a.Is(Op::kVar) || a.Is(Op::kParam)) return a;
  return Build(Op::kSmooth, a, Expr(), Expr(), order);
}

Expr Table1DLookup(Context& ctx, int id, const Expr& u) {
  return Expr(ctx.Intern(Op::kTable1D, id, 0.0, ctx.Lift(u), nullptr, nullptr));
}

Expr Table2DLookup(Context& ctx, int id, const Expr& u1, const Expr& u2) {
  return Expr(ctx.Intern(Op::kTable2D, id, 0.0, ctx.Lift(u1), ctx.Lift(u2), nullptr));
}

Expr Make(Op op, const std::vector<Expr>& args, int index) {
  auto A = [&](int i) { return args[i]; };
  switch (op) {
    case Op::kAdd: return A(0) + A(1);
    case Op::kSub: return A(0) - A(1);
    case Op::kMul: return A(0) * A(1);
    case Op::kDiv: return A(0) / A(1);
    case Op::kPow: return pow(A(0), A(1));
    case Op::kNeg: return -A(0);
    case Op::kLt: return A(0) < A(1);
    case Op::kLe: return A(0) <= A(1);
    case Op::kGt: return A(0) > A(1);
    case Op::kGe: return A(0) >= A(1);
    case Op::kEq: return Equal(A(0), A(1));
    case Op::kNe: return NotEqual(A(0), A(1));
    case Op::kAnd: return And(A(0), A(1));
    case Op::kOr: return Or(A(0), A(1));
    case Op::kNot: return Not(A(0));
    case Op::kIf: return IfThenElse(A(0), A(1), A(2));
    case Op::kAbs: return abs(A(0));
    case Op::kAtan2: return atan2(A(0), A(1));
    case Op::kMin: return min(A(0), A(1));
    case Op::kMax: return max(A(0), A(1));
    case Op::kDer: return der(A(0));
    case Op::kPre: return pre(A(0));
    case Op::kNoEvent: return NoEvent(A(0));
    case Op::kSmooth: return Smooth(index, A(0));
    case Op::kTable1D:
    case Op::kTable1DSlope: {
      if (A(0).IsConstant()) {
        // Fold through a temporary node: tables are context data, so we need a context here.
        NETDAE_CHECK(false && "table look-up of a bare constant has no context");
      }
      Context* c = A(0).ctx();
      return Expr(c->Intern(op, index, 0.0, c->Lift(A(0)), nullptr, nullptr));
    }
    case Op::kTable2D:
    case Op::kTable2DDu1:
    case Op::kTable2DDu2: {
      Context* c = CtxOf(A(0), A(1));
      NETDAE_CHECK(c != nullptr);
      return Expr(c->Intern(op, index, 0.0, c->Lift(A(0)), c->Lift(A(1)), nullptr));
    }
    default:
      if (Arity(op) == 1) return Unary(op, A(0));
      NETDAE_CHECK(false && "Make: operator has no builder");
  }
  return Expr();
}

}  // namespace netdae::sym
