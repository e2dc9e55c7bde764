// core/sym/expr.h: the immutable, hash-consed expression DAG every equation in netdae is made of.
// Nodes live in a Context (an arena with its own hash-cons table); an Expr is a cheap handle.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace netdae::sym {

/// Node operators. Leaves first, then arithmetic, functions, logic, tables and markers.
enum class Op : uint8_t {
  // leaves
  kConst,
  kParam,    // named parameter, index into Context parameters
  kVar,      // continuous or discrete variable, index into Context variables
  kTime,
  kInitial,  // initial(): 1 during initialization, else 0
  // operators on a variable (arg0 is a kVar or, for der, a kDer)
  kDer,
  kPre,
  // arithmetic
  kAdd,
  kSub,
  kMul,
  kDiv,
  kPow,
  kNeg,
  // unary functions
  kSin,
  kCos,
  kTan,
  kAsin,
  kAcos,
  kAtan,
  kSinh,
  kCosh,
  kTanh,
  kExp,
  kLog,
  kLog10,
  kSqrt,
  kAbs,
  kSign,
  kFloor,
  // binary functions
  kAtan2,
  kMin,
  kMax,
  // conditional and logic (booleans are 0/1 reals)
  kIf,  // if arg0 then arg1 else arg2
  kLt,
  kLe,
  kGt,
  kGe,
  kEq,
  kNe,
  kAnd,
  kOr,
  kNot,
  // tables: index = table id in the Context
  kTable1D,       // table(u)
  kTable1DSlope,  // d table / d u at u
  kTable2D,       // table(u1, u2)
  kTable2DDu1,
  kTable2DDu2,
  // markers
  kNoEvent,
  kSmooth,  // index = order; arg0 the expression
};

/// Number of the operator's expression arguments.
int Arity(Op op);
/// Name used by the printer and parser ("sin", "+", "if", ...).
std::string_view OpName(Op op);
/// True for < <= > >= == <>.
bool IsRelation(Op op);
/// True for relations and and/or/not (the value is 0 or 1).
bool IsBoolean(Op op);

class Context;

/// One immutable node. Built only by Context; compared by pointer identity.
struct Node {
  Op op;
  uint8_t nargs;
  int32_t index;  // parameter, variable or table id; smooth order; unused otherwise
  uint32_t id;    // creation order within its Context (stable, used for canonical ordering)
  double value;   // for kConst
  const Node* args[3];
  Context* ctx;
};

class Expr;

/// An equation lhs = rhs, written `lhs == rhs` in C++.
struct Equation {
  const Node* lhs;
  const Node* rhs;
  Expr Lhs() const;
  Expr Rhs() const;
  /// lhs - rhs.
  Expr Residual() const;
  /// True if Residual() is the node lhs - rhs itself (no simplification applies), so a pass over
  /// lhs and then rhs (negated) sees the residual's terms in order without building it.
  bool ResidualIsDifference() const;
};

/// A handle to an expression. A bare number converts implicitly and is interned in the Context
/// of the expression it is combined with; constant-only arithmetic folds immediately.
class Expr {
 public:
  Expr() : node_(nullptr), value_(0.0) {}
  Expr(double v) : node_(nullptr), value_(v) {}  // NOLINT: implicit by design
  Expr(int v) : node_(nullptr), value_(static_cast<double>(v)) {}  // NOLINT
  explicit Expr(const Node* n) : node_(n), value_(0.0) {}

  /// True if this handle is a bare number not yet interned, or a kConst node.
  bool IsConstant() const { return node_ == nullptr || node_->op == Op::kConst; }
  /// The value of a constant (precondition: IsConstant()).
  double ConstantValue() const { return node_ ? node_->value : value_; }
  bool IsConstant(double v) const { return IsConstant() && ConstantValue() == v; }
  /// True for a handle with no node (a bare number).
  bool IsBare() const { return node_ == nullptr; }

  Op op() const { return node_ ? node_->op : Op::kConst; }
  int nargs() const { return node_ ? node_->nargs : 0; }
  Expr arg(int i) const { return Expr(node_->args[i]); }
  int index() const { return node_->index; }
  const Node* node() const { return node_; }
  Context* ctx() const { return node_ ? node_->ctx : nullptr; }
  /// Stable identity for hashing/ordering: node id, or -1 for a bare number.
  int64_t id() const { return node_ ? static_cast<int64_t>(node_->id) : -1; }

  bool Is(Op o) const { return op() == o; }
  /// Same expression (pointer identity after interning; bare numbers compare by value).
  bool Same(const Expr& o) const;

  /// Equation lhs = rhs.
  Equation operator==(const Expr& rhs) const;

 private:
  const Node* node_;
  double value_;
};

/// The arena and hash-cons table. Not copyable; share it with std::shared_ptr. Not thread-safe for
/// concurrent construction: each model build owns its own Context.
class Context {
 public:
  Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  Expr Constant(double v);
  /// Returns the parameter named `name`, creating it on first use.
  Expr Parameter(const std::string& name);
  /// Returns the variable named `name`, creating it on first use.
  Expr Variable(const std::string& name);
  /// Looks up an existing variable or parameter by name; a null Expr (IsBare) if absent.
  Expr FindVariable(const std::string& name) const;
  Expr FindParameter(const std::string& name) const;
  Expr Time();
  Expr Initial();

  int NumVariables() const { return static_cast<int>(var_names_.size()); }
  int NumParameters() const { return static_cast<int>(param_names_.size()); }
  const std::string& VariableName(int i) const { return var_names_[i]; }
  const std::string& ParameterName(int i) const { return param_names_[i]; }
  Expr VariableExpr(int i) const { return Expr(var_nodes_[i]); }
  Expr ParameterExpr(int i) const { return Expr(param_nodes_[i]); }

  /// 1-D table: x strictly increasing, linear interpolation; `extrapolate` false holds end values.
  struct Table1D {
    std::vector<double> x, y;
    bool extrapolate = false;
  };
  /// 2-D table on a grid: z[i * u2.size() + j] at (u1[i], u2[j]), bilinear.
  struct Table2D {
    std::vector<double> u1, u2, z;
    bool extrapolate = false;
  };
  int AddTable1D(Table1D t);
  int AddTable2D(Table2D t);
  const Table1D& GetTable1D(int i) const { return tables1d_[i]; }
  const Table2D& GetTable2D(int i) const { return tables2d_[i]; }
  int NumTables1D() const { return static_cast<int>(tables1d_.size()); }
  int NumTables2D() const { return static_cast<int>(tables2d_.size()); }

  /// Number of nodes created so far.
  size_t NumNodes() const { return num_nodes_; }

  /// Interns a node without simplification (used by the builders in expr.cc).
  const Node* Intern(Op op, int32_t index, double value, const Node* a0, const Node* a1,
                     const Node* a2);
  /// Turns a bare number into a node of this context.
  const Node* Lift(const Expr& e);

 private:
  struct Key {
    Op op;
    int32_t index;
    double value;
    const Node* a[3];
    bool operator==(const Key& o) const;
  };
  struct KeyHash {
    size_t operator()(const Key& k) const;
  };
  // The intern table: open addressing with linear probing, a power of two in size and at most
  // three quarters full. A slot holds a node's id (plus one; 0 is empty) and the high half of its
  // hash, so a probe compares 8-byte slots (eight to a cache line) and reads a node only when the
  // tags agree; a node's fields are its key, so no key is stored twice. Flattening and sorting a
  // 10^5-node chain do tens of millions of lookups in a table of millions of slots.
  struct Slot {
    uint32_t tag = 0;
    uint32_t id_plus_one = 0;
  };
  // Nodes live in fixed-size chunks that never move (an Expr points into them), found by id.
  static constexpr int kChunkBits = 14;
  static constexpr size_t kChunkSize = size_t{1} << kChunkBits;
  const Node* NodeAt(uint32_t id) const { return &chunks_[id >> kChunkBits][id & (kChunkSize - 1)]; }
  static uint64_t HashOf(const Node& n);
  void Grow();
  std::vector<std::unique_ptr<Node[]>> chunks_;
  size_t num_nodes_ = 0;
  std::vector<Slot> table_;
  size_t table_used_ = 0;
  std::vector<std::string> var_names_, param_names_;
  std::vector<const Node*> var_nodes_, param_nodes_;
  // Name -> index into var_names_ or param_names_: open addressing over (hash tag, index) slots,
  // so each name is stored once (in the names array) and a lookup builds nothing.
  class NameIndex {
   public:
    /// The index of `name`, or -1.
    int Find(std::string_view name, const std::vector<std::string>& names) const;
    /// Adds names[index] (not yet present).
    void Insert(int index, const std::vector<std::string>& names);

   private:
    struct Slot {
      uint32_t tag = 0;
      int32_t index = -1;  // -1: empty
    };
    std::vector<Slot> slots_ = std::vector<Slot>(64);
    size_t used_ = 0;
  };
  NameIndex var_index_, param_index_;
  std::vector<Table1D> tables1d_;
  std::vector<Table2D> tables2d_;
};

// ---- construction (simplifying) -------------------------------------------------------------
Expr operator+(const Expr& a, const Expr& b);
Expr operator-(const Expr& a, const Expr& b);
Expr operator*(const Expr& a, const Expr& b);
Expr operator/(const Expr& a, const Expr& b);
Expr operator-(const Expr& a);
Expr pow(const Expr& a, const Expr& b);
Expr operator<(const Expr& a, const Expr& b);
Expr operator<=(const Expr& a, const Expr& b);
Expr operator>(const Expr& a, const Expr& b);
Expr operator>=(const Expr& a, const Expr& b);
Expr Equal(const Expr& a, const Expr& b);
Expr NotEqual(const Expr& a, const Expr& b);
Expr And(const Expr& a, const Expr& b);
Expr Or(const Expr& a, const Expr& b);
Expr Not(const Expr& a);
/// if c then a else b.
Expr IfThenElse(const Expr& c, const Expr& a, const Expr& b);

Expr sin(const Expr& a);
Expr cos(const Expr& a);
Expr tan(const Expr& a);
Expr asin(const Expr& a);
Expr acos(const Expr& a);
Expr atan(const Expr& a);
Expr sinh(const Expr& a);
Expr cosh(const Expr& a);
Expr tanh(const Expr& a);
Expr exp(const Expr& a);
Expr log(const Expr& a);
Expr log10(const Expr& a);
Expr sqrt(const Expr& a);
Expr abs(const Expr& a);
Expr sign(const Expr& a);
Expr floor(const Expr& a);
Expr atan2(const Expr& y, const Expr& x);
Expr min(const Expr& a, const Expr& b);
Expr max(const Expr& a, const Expr& b);

/// der(v): v must be a variable or a derivative of one.
Expr der(const Expr& v);
/// pre(v): the value of v before the current event (v a variable).
Expr pre(const Expr& v);
Expr NoEvent(const Expr& a);
Expr Smooth(int order, const Expr& a);
/// Table look-ups; `ctx` owns table `id`.
Expr Table1DLookup(Context& ctx, int id, const Expr& u);
Expr Table2DLookup(Context& ctx, int id, const Expr& u1, const Expr& u2);

/// Builds a node of any operator from arguments (simplifying), e.g. for the parser and rewriting.
Expr Make(Op op, const std::vector<Expr>& args, int index = 0);

// ---- analysis and transformation ------------------------------------------------------------

/// Values of the leaves during an evaluation (not the hot path: the compiled tape is).
struct EvalEnv {
  std::function<double(const Node*)> leaf;  // kVar, kDer, kPre and kParam nodes
  double time = 0.0;
  bool initial = false;
};
/// Evaluates `e` in `env`. Throws netdae::Error if a leaf is missing its value.
double Evaluate(const Expr& e, const EvalEnv& env);

/// Partial derivative with respect to variable `v` (a kVar or kDer node, treated as independent).
Expr Differentiate(const Expr& e, const Expr& v);
/// Total time derivative: d/dt of a variable is der(v), of der(v) der(der(v)); parameters are
/// constant; pre(v) and discrete relations have zero derivative.
Expr TimeDerivative(const Expr& e);

/// Replaces leaves/nodes by other expressions (keys by node pointer).
Expr Substitute(const Expr& e, const std::unordered_map<const Node*, Expr>& map);

/// Substitute over many expressions with one memo: a subexpression shared by several equations
/// (a connection's variables, a parameter product) is rebuilt once. `map` must outlive it.
class Substituter {
 public:
  explicit Substituter(const std::unordered_map<const Node*, Expr>& map);
  Expr operator()(const Expr& e);

 private:
  bool Known(const Node* n) const { return n->id < done_.size() && done_[n->id]; }
  // Whether a node may be a key of map_: one byte per node id, so the hash lookup is made only
  // for the (few) nodes that are replaced.
  bool MaybeKey(const Node* n) const { return n->id < is_key_.size() && is_key_[n->id]; }
  void Remember(const Node* n, const Expr& e);
  const std::unordered_map<const Node*, Expr>& map_;
  std::vector<Expr> memo_;     // by node id, valid where done_
  std::vector<uint8_t> done_;
  std::vector<uint8_t> is_key_;
  std::vector<std::pair<const Node*, int>> stack_;  // scratch of operator(), kept for its capacity
  std::vector<Expr> args_;
};

/// True if `v` (a kVar or kDer node) occurs in `e`.
bool Depends(const Expr& e, const Expr& v);
/// Collects the distinct kVar and kDer nodes in `e` (kDer counted as its own unknown; the kVar
/// under a der is not collected for that occurrence). pre(v) is not an occurrence of v.
void CollectUnknowns(const Expr& e, std::vector<const Node*>& out);

/// Result of solving an equation for one unknown.
struct SolveResult {
  bool ok = false;
  Expr value;          // explicit expression when ok
  Expr coefficient;    // a in f = a*v + b (ok also when a is not constant: the caller decides)
  std::string reason;  // why not, when !ok
};
/// Solves lhs = rhs for `v` if it appears linearly with a coefficient that does not depend on `v`.
SolveResult SolveFor(const Equation& eq, const Expr& v);
/// The coefficient a in f = a*v + b if f is linear in v (a independent of v); ok=false otherwise.
SolveResult LinearCoefficient(const Expr& f, const Expr& v);

/// Prints in the netlist's expression syntax (minimal parentheses).
std::string ToString(const Expr& e);
std::string ToString(const Equation& eq);

}  // namespace netdae::sym
