// core/sym/printer.cc: writes expressions in the netlist's expression syntax with minimal
// parentheses, so that ParseExpression(ToString(e)) rebuilds e.
#include <charconv>
#include <cmath>

#include "core/sym/expr.h"

namespace netdae::sym {

namespace {

// Binding strength, loosest first. Unary minus binds tighter than * and looser than ^, as in
// Modelica: -x^2 is -(x^2).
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

std::string Number(double v) {
  if (std::isnan(v)) return "(0/0)";
  if (std::isinf(v)) return v > 0 ? "(1/0)" : "(-1/0)";
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, v);  // shortest round-trip form
  return std::string(buf, res.ptr);
}

int PrecOf(const Node* n) {
  switch (n->op) {
    case Op::kConst: return n->value < 0 ? kPrecNeg : kPrecAtom;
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

void Print(const Node* n, std::string& out);

// Prints child c of a parent with binding `p`; parenthesizes when c binds looser, or equally on the
// side where the operator does not associate.
void Child(const Node* c, int p, bool strict, std::string& out) {
  const int cp = PrecOf(c);
  const bool paren = cp < p || (strict && cp == p);
  if (paren) out += '(';
  Print(c, out);
  if (paren) out += ')';
}

void Call(std::string_view name, const Node* n, std::string& out) {
  out += name;
  out += '(';
  for (int i = 0; i < n->nargs; ++i) {
    if (i) out += ", ";
    Print(n->args[i], out);
  }
  out += ')';
}

void Print(const Node* n, std::string& out) {
  const Context& ctx = *n->ctx;
  switch (n->op) {
    case Op::kConst: out += Number(n->value); return;
    case Op::kParam: out += ctx.ParameterName(n->index); return;
    case Op::kVar: out += ctx.VariableName(n->index); return;
    case Op::kTime: out += "time"; return;
    case Op::kInitial: out += "initial()"; return;
    case Op::kDer: Call("der", n, out); return;
    case Op::kPre: Call("pre", n, out); return;
    case Op::kAdd:
    case Op::kSub:
    case Op::kMul:
    case Op::kDiv: {
      const int p = PrecOf(n);
      Child(n->args[0], p, false, out);
      out += OpName(n->op);
      Child(n->args[1], p, true, out);
      return;
    }
    case Op::kPow:  // right-associative
      Child(n->args[0], kPrecPow, true, out);
      out += '^';
      Child(n->args[1], kPrecPow, false, out);
      return;
    case Op::kNeg:
      out += '-';
      Child(n->args[0], kPrecNeg, true, out);
      return;
    case Op::kLt:
    case Op::kLe:
    case Op::kGt:
    case Op::kGe:
    case Op::kEq:
    case Op::kNe:
      Child(n->args[0], kPrecRel, true, out);
      out += ' ';
      out += OpName(n->op);
      out += ' ';
      Child(n->args[1], kPrecRel, true, out);
      return;
    case Op::kAnd:
    case Op::kOr: {
      const int p = PrecOf(n);
      Child(n->args[0], p, false, out);
      out += ' ';
      out += OpName(n->op);
      out += ' ';
      Child(n->args[1], p, true, out);
      return;
    }
    case Op::kNot:
      out += "not ";
      Child(n->args[0], kPrecNot, false, out);
      return;
    case Op::kIf:
      out += "if ";
      Print(n->args[0], out);
      out += " then ";
      Print(n->args[1], out);
      out += " else ";
      Print(n->args[2], out);
      return;
    case Op::kSmooth:
      out += "smooth(" + std::to_string(n->index) + ", ";
      Print(n->args[0], out);
      out += ')';
      return;
    case Op::kTable1D:
    case Op::kTable1DSlope:
    case Op::kTable2D:
    case Op::kTable2DDu1:
    case Op::kTable2DDu2:
      // Tables belong to components; printed for diagnostics only.
      Call(std::string(OpName(n->op)) + "#" + std::to_string(n->index), n, out);
      return;
    default: Call(OpName(n->op), n, out); return;
  }
}

}  // namespace

std::string ToString(const Expr& e) {
  if (e.IsBare()) return Number(e.ConstantValue());
  std::string out;
  Print(e.node(), out);
  return out;
}

std::string ToString(const Equation& eq) { return ToString(eq.Lhs()) + " = " + ToString(eq.Rhs()); }

}  // namespace netdae::sym
