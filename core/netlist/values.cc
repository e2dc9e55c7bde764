// core/netlist/values.cc: numbers, quantities and parameter expressions in netlist values.
#include "core/netlist/values.h"

#include <cctype>

namespace netdae::netlist {

void Scope::Add(const std::string& name, sym::Expr param, std::string unit) {
  entries_[name] = Entry{name, param, std::move(unit)};
}

void Scope::SetUnit(const std::string& name, std::string unit) {
  auto it = entries_.find(name);
  if (it != entries_.end()) it->second.unit = std::move(unit);
}

const Scope::Entry* Scope::Find(std::string_view name) const {
  for (const Scope* s = this; s; s = s->parent_) {
    auto it = s->entries_.find(name);
    if (it != s->entries_.end()) return &it->second;
  }
  return nullptr;
}

const Scope::Entry* Scope::FindParam(const sym::Node* node) const {
  for (const Scope* s = this; s; s = s->parent_)
    for (const auto& [name, e] : s->entries_)
      if (e.param.node() == node) return &e;
  return nullptr;
}

std::vector<std::string> Scope::Names() const {
  std::vector<std::string> out;
  for (const Scope* s = this; s; s = s->parent_)
    for (const auto& [name, e] : s->entries_) out.push_back(name);
  return out;
}

sym::NameResolver Scope::Resolver() const {
  return [this](std::string_view name) -> std::optional<sym::Expr> {
    if (const Entry* e = Find(name)) return e->param;
    throw Error("unknown parameter '" + std::string(name) + "'" + model::DidYouMean(name, Names()));
  };
}

Location InnerLocation(const Location& where, bool plain_string, int inner_column) {
  Location w = where;
  // The value's column is its opening quote, so inner column c sits at column + c.
  if (plain_string && inner_column > 0 && w.column > 0) w.column += inner_column;
  return w;
}

void RethrowParseError(const Error& e, const std::string& kind, const std::string& text, const Location& where,
                       bool plain_string) {
  Location w = InnerLocation(where, plain_string, e.where().column);
  throw Error("in " + kind + " '" + text + "': " + e.message(), w);
}

namespace {

bool IsDigit(char c) { return c >= '0' && c <= '9'; }

// Length of a leading decimal literal (after blanks and a sign), or 0.
size_t NumberPrefix(std::string_view t, size_t& after) {
  size_t i = 0;
  while (i < t.size() && std::isspace(static_cast<unsigned char>(t[i]))) ++i;
  if (i < t.size() && (t[i] == '+' || t[i] == '-')) ++i;
  const size_t digits_from = i;
  while (i < t.size() && IsDigit(t[i])) ++i;
  if (i < t.size() && t[i] == '.') {
    ++i;
    while (i < t.size() && IsDigit(t[i])) ++i;
  }
  if (i == digits_from || (i == digits_from + 1 && t[digits_from] == '.')) return 0;
  if (i < t.size() && (t[i] == 'e' || t[i] == 'E')) {
    size_t k = i + 1;
    if (k < t.size() && (t[k] == '+' || t[k] == '-')) ++k;
    if (k < t.size() && IsDigit(t[k])) {
      while (k < t.size() && IsDigit(t[k])) ++k;
      i = k;
    }
  }
  after = i;
  return i;
}

// "200 barr", "3 lbf*inn": a number and then something that can only be meant as a unit (an
// expression never has a name right after a number). Such text gets the unit system's message
// ("unknown unit 'barr'") instead of the expression parser's.
bool MeantAsQuantity(std::string_view t, std::string& unit_text) {
  size_t after = 0;
  if (NumberPrefix(t, after) == 0) return false;
  size_t i = after;
  const bool blank = i < t.size() && std::isspace(static_cast<unsigned char>(t[i]));
  while (i < t.size() && std::isspace(static_cast<unsigned char>(t[i]))) ++i;
  if (i >= t.size()) return false;
  const unsigned char c = static_cast<unsigned char>(t[i]);
  const bool letter = std::isalpha(c) || c == '%' || c >= 0x80;
  // Without a blank, "2e3x" is a malformed number to the expression parser, which says so.
  if (!letter || (!blank && (c == 'e' || c == 'E'))) return false;
  unit_text = std::string(t.substr(i));
  while (!unit_text.empty() && std::isspace(static_cast<unsigned char>(unit_text.back()))) unit_text.pop_back();
  return true;
}

void CheckConstantInTime(const sym::Expr& e, const std::string& text, const Value& v) {
  if (e.IsBare()) return;
  std::vector<const sym::Node*> stack{e.node()};
  while (!stack.empty()) {
    const sym::Node* n = stack.back();
    stack.pop_back();
    const char* why = nullptr;
    switch (n->op) {
      case sym::Op::kTime:
        why = "time";
        break;
      case sym::Op::kInitial:
        why = "initial()";
        break;
      case sym::Op::kVar:
      case sym::Op::kDer:
      case sym::Op::kPre:
        why = "variables";
        break;
      default:
        break;
    }
    if (why) {
      throw Error("in expression '" + text + "': a parameter is constant during a run and cannot depend on " + why,
                  v.where);
    }
    for (int i = 0; i < n->nargs; ++i) stack.push_back(n->args[i]);
  }
}

struct Inferred {
  enum Kind { kUnknown, kScalar, kUnit } kind = kUnknown;
  std::string unit;
};

Inferred Infer(const sym::Expr& e, const Scope& scope, int depth) {
  if (e.IsConstant()) return {Inferred::kScalar, ""};
  if (depth > 64) return {};
  switch (e.op()) {
    case sym::Op::kParam: {
      const Scope::Entry* entry = scope.FindParam(e.node());
      if (entry && !entry->unit.empty()) return {Inferred::kUnit, entry->unit};
      return {};
    }
    case sym::Op::kNeg:
      return Infer(e.arg(0), scope, depth + 1);
    case sym::Op::kMul:
    case sym::Op::kDiv:
    case sym::Op::kAdd:
    case sym::Op::kSub: {
      const Inferred a = Infer(e.arg(0), scope, depth + 1), b = Infer(e.arg(1), scope, depth + 1);
      if (a.kind == Inferred::kUnknown || b.kind == Inferred::kUnknown) return {};
      if (a.kind == Inferred::kScalar && b.kind == Inferred::kScalar) return a;
      if (e.op() == sym::Op::kDiv) return b.kind == Inferred::kScalar ? a : Inferred{};
      if (e.op() == sym::Op::kMul)
        return a.kind == Inferred::kScalar ? b : (b.kind == Inferred::kScalar ? a : Inferred{});
      // A sum: a number added to a dimensioned parameter is taken to be in the same unit.
      return a.kind == Inferred::kUnit ? a : b;
    }
    default:
      return {};
  }
}

}  // namespace

bool IsQuantityText(const units::UnitSystem& units, std::string_view text) {
  std::string unit_text;
  return units.LooksLikeQuantity(text) || MeantAsQuantity(text, unit_text);
}

std::string InferUnit(const sym::Expr& e, const Scope& scope) {
  const Inferred i = Infer(e, scope, 0);
  return i.kind == Inferred::kUnit ? i.unit : "";
}

Scalar ParseScalar(const Value& v, sym::Context& ctx, const units::UnitSystem& units, const Scope& scope,
                   const std::string& expected_unit, const std::string& what) {
  if (const double* d = v.number()) return {sym::Expr(*d), ""};
  const std::string* s = v.string();
  if (!s) {
    throw Error(
        what + " must be a number, a number with a unit (\"3.24 lbf*in*s^2\") or an expression (\"2*J_fw\"), got " +
            v.KindName(),
        v.where);
  }
  const std::string& text = *s;
  std::string unit_text;
  if (units.LooksLikeQuantity(text) || MeantAsQuantity(text, unit_text)) {
    units::Quantity q;
    try {
      q = units.ParseQuantity(text);
    } catch (const Error& e) {
      std::string hint;
      if (!unit_text.empty() && scope.Find(unit_text)) {
        size_t after = 0;
        NumberPrefix(text, after);
        std::string number = text.substr(0, after);
        while (!number.empty() && std::isspace(static_cast<unsigned char>(number.front()))) number.erase(0, 1);
        hint = " ('" + unit_text + "' is a parameter: write '" + number + "*" + unit_text + "')";
      }
      throw Error(what + ": " + e.message() + hint, v.where);
    }
    if (q.unit == "1") return {sym::Expr(q.value_si), ""};
    if (!expected_unit.empty()) {
      try {
        units.CheckDimension(q.unit, expected_unit);
      } catch (const Error& e) {
        throw Error(what + ": " + e.message(), v.where);
      }
    }
    return {sym::Expr(q.value_si), q.unit};
  }
  sym::Expr e;
  try {
    e = sym::ParseExpression(ctx, text, scope.Resolver());
  } catch (const Error& err) {
    RethrowParseError(err, "expression", text, v.where, v.plain_string);
  }
  CheckConstantInTime(e, text, v);
  const std::string unit = InferUnit(e, scope);
  if (!unit.empty() && !expected_unit.empty()) {
    try {
      units.CheckDimension(unit, expected_unit);
    } catch (const Error& err) {
      throw Error(what + ": in expression '" + text + "': " + err.message(), v.where);
    }
  }
  return {e, unit};
}

double ParseStartValue(const Value& v, const units::UnitSystem& units, const std::string& unit,
                       const std::string& what) {
  if (const double* d = v.number()) return *d;
  const std::string* s = v.string();
  if (!s) throw Error(what + " must be a number or a number with a unit, got " + v.KindName(), v.where);
  std::string unit_text;
  if (!units.LooksLikeQuantity(*s) && !MeantAsQuantity(*s, unit_text)) {
    throw Error(what + " must be a number or a number with a unit, got '" + *s +
                    "' (a start value computed from parameters belongs in \"initial\")",
                v.where);
  }
  units::Quantity q;
  try {
    q = units.ParseQuantity(*s);
  } catch (const Error& e) {
    throw Error(what + ": " + e.message(), v.where);
  }
  if (q.unit != "1" && !unit.empty()) {
    try {
      units.CheckDimension(q.unit, unit);
    } catch (const Error& e) {
      throw Error(what + ": " + e.message(), v.where);
    }
  }
  return q.value_si;
}

}  // namespace netdae::netlist
