// core/sym/printer.cc: writes expressions in the netlist's expression syntax with minimal
// parentheses, so that ParseExpression(ToString(e)) rebuilds e.
#include <charconv>
#include <cmath>
#include <string>
#include <vector>

#include "core/sym/expr.h"

namespace netdae::sym {

namespace {

// Binding strength, loosest first. Unary minus binds tighter than * and looser than ^, as in
// Modelica: -x^2 is -(x^2). The parser (parser.cc) uses the same order.
enum Prec : int {
  kPrecIf = 0,
  kPrecOr = 1,
  kPrecAnd = 2,
  kPrecNot = 3,
  kPrecRel = 4,
  kPrecAdd = 5,
  kPrecMul = 6,
  kPrecNeg = 7,
  kPrecPow = 8,
  kPrecAtom = 9,
};

// Non-finite values are written as constant divisions, which the builders fold back to the same
// value (division of constants folds under IEEE rules, see operator/ in expr.cc).
std::string Number(double v) {
  if (std::isnan(v)) return "(0/0)";
  if (std::isinf(v)) return v > 0 ? "(1/0)" : "(-1/0)";
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, v);  // shortest round-trip form
  return std::string(buf, res.ptr);
}

int PrecOf(const Node* n) {
  switch (n->op) {
    case Op::kConst: return n->value < 0 && std::isfinite(n->value) ? kPrecNeg : kPrecAtom;
    case Op::kIf: return kPrecIf;
    case Op::kOr: return kPrecOr;
    case Op::kAnd: return kPrecAnd;
    case Op::kNot: return kPrecNot;
    case Op::kLt:
    case Op::kLe:
    case Op::kGt:
    case Op::kGe:
    case Op::kEq:
    case Op::kNe:
      return kPrecRel;
    case Op::kAdd:
    case Op::kSub:
      return kPrecAdd;
    case Op::kMul:
    case Op::kDiv:
      return kPrecMul;
    case Op::kNeg: return kPrecNeg;
    case Op::kPow: return kPrecPow;
    default: return kPrecAtom;
  }
}

// True if n prints with a leading '-' (a negative constant or a unary minus down its left spine).
bool StartsWithMinus(const Node* n) {
  for (;;) {
    switch (n->op) {
      case Op::kConst: return n->value < 0 && std::isfinite(n->value);
      case Op::kNeg: return true;
      case Op::kAdd:
      case Op::kSub:
      case Op::kMul:
      case Op::kDiv:
        if (PrecOf(n->args[0]) < PrecOf(n)) return false;  // left operand in parentheses
        n = n->args[0];
        break;
      default: return false;
    }
  }
}

// The printer keeps its own stack of pending pieces instead of recursing, so a sum of 10^5 terms
// (a left-deep chain) prints without overflowing the call stack.
class Printer {
 public:
  std::string Run(const Node* root) {
    std::string out;
    stack_.push_back(Piece{root, {}});
    while (!stack_.empty()) {
      Piece p = std::move(stack_.back());
      stack_.pop_back();
      if (p.node) Expand(p.node, out);
      else out += p.text;
    }
    return out;
  }

 private:
  struct Piece {
    const Node* node;  // a node still to print, or null for literal text
    std::string text;
  };

  // Pieces of one node, collected in reading order and then pushed reversed.
  struct Seq {
    std::vector<Piece> items;
    void Text(std::string t) { items.push_back(Piece{nullptr, std::move(t)}); }
    void Child(const Node* n, bool paren) {
      if (paren) Text("(");
      items.push_back(Piece{n, {}});
      if (paren) Text(")");
    }
  };

  void Push(Seq& s) {
    for (auto it = s.items.rbegin(); it != s.items.rend(); ++it) stack_.push_back(std::move(*it));
  }

  void Call(std::string name, const Node* n) {
    Seq& s = Fresh();
    s.Text(std::move(name) + "(");
    for (int i = 0; i < n->nargs; ++i) {
      if (i) s.Text(", ");
      s.Child(n->args[i], false);
    }
    s.Text(")");
    Push(s);
  }

  void Expand(const Node* n, std::string& out) {
    const Context& ctx = *n->ctx;
    Seq& s = Fresh();
    switch (n->op) {
      case Op::kConst: out += Number(n->value); return;
      case Op::kParam: out += ctx.ParameterName(n->index); return;
      case Op::kVar: out += ctx.VariableName(n->index); return;
      case Op::kTime: out += "time"; return;
      case Op::kInitial: out += "initial()"; return;
      case Op::kAdd:
      case Op::kSub:
      case Op::kMul:
      case Op::kDiv: {
        const int p = PrecOf(n);
        s.Child(n->args[0], PrecOf(n->args[0]) < p);
        s.Text(std::string(OpName(n->op)));
        // Right operands do not associate; one starting with '-' is parenthesized too, since
        // `a--2*x` and `x/-2` parse but read badly.
        const Node* r = n->args[1];
        s.Child(r, PrecOf(r) <= p || StartsWithMinus(r));
        break;
      }
      case Op::kPow:  // right-associative
        s.Child(n->args[0], PrecOf(n->args[0]) <= kPrecPow);
        s.Text("^");
        s.Child(n->args[1], PrecOf(n->args[1]) < kPrecPow);
        break;
      case Op::kNeg:
        s.Text("-");
        s.Child(n->args[0], PrecOf(n->args[0]) <= kPrecNeg);
        break;
      case Op::kLt:
      case Op::kLe:
      case Op::kGt:
      case Op::kGe:
      case Op::kEq:
      case Op::kNe:  // relations do not chain: both sides bind tighter
        s.Child(n->args[0], PrecOf(n->args[0]) <= kPrecRel);
        s.Text(" " + std::string(OpName(n->op)) + " ");
        s.Child(n->args[1], PrecOf(n->args[1]) <= kPrecRel);
        break;
      case Op::kAnd:
      case Op::kOr: {
        const int p = PrecOf(n);
        s.Child(n->args[0], PrecOf(n->args[0]) < p);
        s.Text(" " + std::string(OpName(n->op)) + " ");
        s.Child(n->args[1], PrecOf(n->args[1]) <= p);
        break;
      }
      case Op::kNot:
        s.Text("not ");
        s.Child(n->args[0], PrecOf(n->args[0]) < kPrecNot);
        break;
      case Op::kIf: {
        // An if in the else branch prints as an elseif chain; one in a condition or a then branch
        // gets parentheses (not needed by the parser, but `if if` is unreadable).
        s.Text("if ");
        const Node* c = n;
        for (;;) {
          s.Child(c->args[0], c->args[0]->op == Op::kIf);
          s.Text(" then ");
          s.Child(c->args[1], c->args[1]->op == Op::kIf);
          c = c->args[2];
          if (c->op != Op::kIf) break;
          s.Text(" elseif ");
        }
        s.Text(" else ");
        s.Child(c, false);
        break;
      }
      case Op::kSmooth:
        s.Text("smooth(" + std::to_string(n->index) + ", ");
        s.Child(n->args[0], false);
        s.Text(")");
        break;
      case Op::kTable1D:
      case Op::kTable1DSlope:
      case Op::kTable2D:
      case Op::kTable2DDu1:
      case Op::kTable2DDu2:
        // Tables belong to components; printed for diagnostics only (the parser has no syntax).
        return Call(std::string(OpName(n->op)) + "#" + std::to_string(n->index), n);
      default: return Call(std::string(OpName(n->op)), n);  // der, pre, functions, noEvent
    }
    Push(s);
  }

  // One node's pieces at a time (Expand does not recurse), kept for its capacity: a vector per
  // printed node was the printer's most frequent allocation.
  Seq& Fresh() {
    seq_.items.clear();
    return seq_;
  }

  std::vector<Piece> stack_;
  Seq seq_;
};

}  // namespace

std::string ToString(const Expr& e) {
  if (e.IsBare()) return Number(e.ConstantValue());
  return Printer().Run(e.node());
}

std::string ToString(const Equation& eq) { return ToString(eq.Lhs()) + " = " + ToString(eq.Rhs()); }

}  // namespace netdae::sym
