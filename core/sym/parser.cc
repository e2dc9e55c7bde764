// core/sym/parser.cc: hand-written recursive-descent (precedence-climbing) parser for the netlist
// expression syntax. It builds through the simplifying builders, so ParseExpression(ToString(e)) is e.
#include "core/sym/parser.h"

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <vector>

namespace netdae::sym {

namespace {

enum class Tok : uint8_t {
  kEnd,
  kNumber,
  kName,  // identifiers and keywords alike; keywords are told apart by their text
  kLParen,
  kRParen,
  kComma,
  kPlus,
  kMinus,
  kStar,
  kSlash,
  kCaret,
  kLt,
  kLe,
  kGt,
  kGe,
  kEqEq,
  kNe,
  kAssign,
};

struct Token {
  Tok kind = Tok::kEnd;
  size_t pos = 0;  // byte offset of the first character
  size_t end = 0;  // byte offset one past the last character
  std::string_view text;
  double number = 0.0;
};

// The callable built-ins and how many arguments each takes.
struct Function {
  std::string_view name;
  Op op;
  int arity;
};

constexpr Function kFunctions[] = {
    {"sin", Op::kSin, 1},         {"cos", Op::kCos, 1},       {"tan", Op::kTan, 1},
    {"asin", Op::kAsin, 1},       {"acos", Op::kAcos, 1},     {"atan", Op::kAtan, 1},
    {"sinh", Op::kSinh, 1},       {"cosh", Op::kCosh, 1},     {"tanh", Op::kTanh, 1},
    {"exp", Op::kExp, 1},         {"log", Op::kLog, 1},       {"log10", Op::kLog10, 1},
    {"sqrt", Op::kSqrt, 1},       {"abs", Op::kAbs, 1},       {"sign", Op::kSign, 1},
    {"floor", Op::kFloor, 1},     {"atan2", Op::kAtan2, 2},   {"min", Op::kMin, 2},
    {"max", Op::kMax, 2},         {"der", Op::kDer, 1},       {"pre", Op::kPre, 1},
    {"noEvent", Op::kNoEvent, 1}, {"smooth", Op::kSmooth, 2}, {"initial", Op::kInitial, 0},
};

const Function* FindFunction(std::string_view name) {
  for (const Function& f : kFunctions)
    if (f.name == name) return &f;
  return nullptr;
}

// Words that are never handed to the resolver.
bool IsKeyword(std::string_view s) {
  static constexpr std::string_view kKeywords[] = {"if",  "then", "elseif", "else", "and",  "or",
                                                   "not", "time", "pi",     "true", "false"};
  return std::find(std::begin(kKeywords), std::end(kKeywords), s) != std::end(kKeywords);
}

size_t EditDistance(std::string_view a, std::string_view b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

// " (did you mean 'sin'?)" for a near miss. Short names get a tighter bound, or every two-letter
// typo would be "corrected" into some unrelated function.
std::string Suggestion(std::string_view name) {
  const size_t limit = std::min<size_t>(2, std::max<size_t>(1, name.size() / 2));
  const Function* best = nullptr;
  size_t best_d = limit + 1;
  for (const Function& f : kFunctions) {
    const size_t d = EditDistance(name, f.name);
    if (d < best_d) {
      best_d = d;
      best = &f;
    }
  }
  return best ? " (did you mean '" + std::string(best->name) + "'?)" : std::string();
}

bool IsDigit(char c) { return c >= '0' && c <= '9'; }
bool IsIdentStart(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }
bool IsIdentChar(char c) { return IsIdentStart(c) || IsDigit(c); }
bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

// Binding strength of the binary operators, loosest first (the printer's order). Unary minus sits
// between * and ^; `not` between and and the relations.
constexpr int kPrecOr = 1;
constexpr int kPrecAnd = 2;
constexpr int kPrecNot = 3;
constexpr int kPrecRel = 4;
constexpr int kPrecAdd = 5;
constexpr int kPrecMul = 6;

// Recursion is bounded so that a pathological input reports an error instead of overflowing the
// stack: 1000 levels take under 0.4 MB in a release build and under 2 MB with ASan at -O0. Written
// expressions stay far below it; a printed sum of older terms nests one level per term.
constexpr int kMaxNesting = 1000;

class Parser {
 public:
  Parser(Context& ctx, std::string_view text, const NameResolver& resolve, std::string_view what)
      : ctx_(ctx), text_(text), resolve_(resolve), what_(what) {}

  Expr WholeExpression() {
    FailIfBlank();
    Advance();
    const Expr e = ParseExpr();
    if (tok_.kind != Tok::kEnd) Trailing();
    return Expr(ctx_.Lift(e));
  }

  Equation WholeEquation() {
    FailIfBlank();
    Advance();
    const Expr lhs = ParseExpr();
    if (tok_.kind != Tok::kAssign) {
      if (tok_.kind == Tok::kRParen) Fail(tok_.pos, "unmatched ')'");
      std::string msg = "expected '=' in equation but found " + Describe(tok_);
      // `x == y` is the likeliest way to get here: say why the relation did not count.
      if (tok_.kind == Tok::kEnd && lhs.Is(Op::kEq)) msg += " ('==' compares; an equation is 'lhs = rhs')";
      Fail(tok_.pos, msg);
    }
    Advance();
    const Expr rhs = ParseExpr();
    if (tok_.kind != Tok::kEnd) {
      if (tok_.kind == Tok::kAssign) Fail(tok_.pos, "an equation has only one '='");
      Trailing();
    }
    return Equation{ctx_.Lift(lhs), ctx_.Lift(rhs)};
  }

 private:
  // 1-based column of a byte offset, in UTF-8 code points (what an editor shows), so a stray
  // multi-byte character does not shift the columns after it.
  int Column(size_t pos) const {
    int col = 1;
    for (size_t i = 0; i < pos && i < text_.size(); ++i)
      if ((static_cast<unsigned char>(text_[i]) & 0xC0) != 0x80) ++col;
    return col;
  }

  // Error paths are kept out of line so the recursive parsing functions keep small frames (the
  // nesting limit is what the stack has to hold).
  [[noreturn, gnu::noinline]] void Fail(size_t pos, std::string_view message) const {
    Location where;
    where.column = Column(pos);
    throw Error(std::string(message), where);
  }

  [[noreturn, gnu::noinline]] void FailTooDeep() const {
    Fail(tok_.pos, "expression nested too deeply (more than " + std::to_string(kMaxNesting) + " levels)");
  }

  std::string Describe(const Token& t) const {
    if (t.kind == Tok::kEnd) return "end of " + std::string(what_);
    return "'" + std::string(t.text) + "'";
  }

  void FailIfBlank() const {
    if (std::all_of(text_.begin(), text_.end(), IsSpace)) Fail(0, "empty " + std::string(what_));
  }

  [[noreturn, gnu::noinline]] void Trailing() const {
    if (tok_.kind == Tok::kRParen) Fail(tok_.pos, "unmatched ')'");
    if (tok_.kind == Tok::kAssign) Fail(tok_.pos, "unexpected '=' in an expression (use '==' to compare)");
    std::string msg = "unexpected " + Describe(tok_) + " after the end of the " + std::string(what_);
    if (tok_.kind == Tok::kNumber || tok_.kind == Tok::kLParen ||
        (tok_.kind == Tok::kName && !IsKeyword(tok_.text)))
      msg += " (missing an operator?)";
    Fail(tok_.pos, msg);
  }

  [[noreturn, gnu::noinline]] void ExpectedExpression() const {
    std::string msg = "expected an expression but found " + Describe(tok_);
    if (tok_.kind == Tok::kStar && prev_kind_ == Tok::kStar && prev_end_ == tok_.pos)
      msg += " (use '^' for powers)";
    Fail(tok_.pos, msg);
  }

  [[noreturn, gnu::noinline]] void FailExpected(std::string_view spelled) const {
    std::string msg = "expected '" + std::string(spelled) + "' but found " + Describe(tok_);
    if (spelled == "else" && tok_.kind == Tok::kEnd) msg += " (an if-expression needs an else branch)";
    Fail(tok_.pos, msg);
  }

  void Expect(Tok kind, std::string_view spelled) {
    if (tok_.kind != kind) FailExpected(spelled);
    Advance();
  }

  bool AtKeyword(std::string_view word) const { return tok_.kind == Tok::kName && tok_.text == word; }

  // ---- scanner ----------------------------------------------------------------------------------

  void Advance() {
    prev_end_ = tok_.end;
    prev_kind_ = tok_.kind;
    size_t i = tok_.end;
    const size_t n = text_.size();
    while (i < n && IsSpace(text_[i])) ++i;
    tok_ = Token{};
    tok_.pos = i;
    if (i == n) {
      tok_.end = i;
      return;
    }
    const char c = text_[i];
    if (IsDigit(c) || (c == '.' && i + 1 < n && IsDigit(text_[i + 1]))) return ScanNumber(i);
    if (IsIdentStart(c)) return ScanName(i);
    auto single = [&](Tok k, size_t len) {
      tok_.kind = k;
      tok_.end = i + len;
      tok_.text = text_.substr(i, len);
    };
    const char next = i + 1 < n ? text_[i + 1] : '\0';
    switch (c) {
      case '(': return single(Tok::kLParen, 1);
      case ')': return single(Tok::kRParen, 1);
      case ',': return single(Tok::kComma, 1);
      case '+': return single(Tok::kPlus, 1);
      case '-': return single(Tok::kMinus, 1);
      case '*': return single(Tok::kStar, 1);
      case '/': return single(Tok::kSlash, 1);
      case '^': return single(Tok::kCaret, 1);
      case '<':
        if (next == '=') return single(Tok::kLe, 2);
        if (next == '>') return single(Tok::kNe, 2);
        return single(Tok::kLt, 1);
      case '>':
        if (next == '=') return single(Tok::kGe, 2);
        return single(Tok::kGt, 1);
      case '=':
        if (next == '=') return single(Tok::kEqEq, 2);
        return single(Tok::kAssign, 1);
      // Operators from other languages: name the netlist spelling instead of just refusing.
      case '!':
        if (next == '=') Fail(i, "unexpected '!=' (use '<>' for not-equal)");
        Fail(i, "unexpected character '!' (use 'not')");
      case '&': Fail(i, std::string("unexpected '") + (next == '&' ? "&&" : "&") + "' (use 'and')");
      case '|': Fail(i, std::string("unexpected '") + (next == '|' ? "||" : "|") + "' (use 'or')");
      default: break;
    }
    const unsigned char u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7F) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "0x%02X", u);
      Fail(i, std::string("unexpected control character ") + buf);
    }
    // Show a whole UTF-8 sequence, not its first byte.
    size_t len = 1;
    while (i + len < n && (static_cast<unsigned char>(text_[i + len]) & 0xC0) == 0x80) ++len;
    Fail(i, "unexpected character '" + std::string(text_.substr(i, len)) + "'");
  }

  void ScanNumber(size_t i) {
    const size_t n = text_.size();
    size_t j = i;
    while (j < n && IsDigit(text_[j])) ++j;
    if (j < n && text_[j] == '.') {
      ++j;
      while (j < n && IsDigit(text_[j])) ++j;
    }
    if (j < n && (text_[j] == 'e' || text_[j] == 'E')) {
      size_t k = j + 1;
      if (k < n && (text_[k] == '+' || text_[k] == '-')) ++k;
      if (k < n && IsDigit(text_[k])) {
        while (k < n && IsDigit(text_[k])) ++k;
        j = k;
      }  // else the 'e' is left over and reported below as part of a malformed number
    }
    if (j < n && (IsIdentChar(text_[j]) || text_[j] == '.')) {
      size_t k = j;
      while (k < n && (IsIdentChar(text_[k]) || text_[k] == '.')) ++k;
      std::string msg = "malformed number '" + std::string(text_.substr(i, k - i)) + "'";
      if (IsIdentStart(text_[j]) && text_[j] != 'e' && text_[j] != 'E') msg += " (missing '*'?)";
      Fail(i, msg);
    }
    double v = 0.0;
    const auto res = std::from_chars(text_.data() + i, text_.data() + j, v);
    const std::string spelled(text_.substr(i, j - i));
    if (res.ec == std::errc::result_out_of_range) Fail(i, "number '" + spelled + "' is out of range");
    if (res.ec != std::errc() || res.ptr != text_.data() + j) Fail(i, "malformed number '" + spelled + "'");
    tok_.kind = Tok::kNumber;
    tok_.end = j;
    tok_.text = text_.substr(i, j - i);
    tok_.number = v;
  }

  void ScanName(size_t i) {
    const size_t n = text_.size();
    size_t j = i;
    while (j < n && IsIdentChar(text_[j])) ++j;
    while (j < n && text_[j] == '.') {
      if (j + 1 < n && IsIdentStart(text_[j + 1])) {
        j += 2;
        while (j < n && IsIdentChar(text_[j])) ++j;
        continue;
      }
      size_t k = j + 1;
      while (k < n && (IsIdentChar(text_[k]) || text_[k] == '.')) ++k;
      Fail(i, "malformed name '" + std::string(text_.substr(i, k - i)) + "'");
    }
    tok_.kind = Tok::kName;
    tok_.end = j;
    tok_.text = text_.substr(i, j - i);
  }

  // True if the next non-blank character after the current token is '(' (a call, not a name).
  bool CallFollows() const {
    size_t i = tok_.end;
    while (i < text_.size() && IsSpace(text_[i])) ++i;
    return i < text_.size() && text_[i] == '(';
  }

  // ---- grammar ----------------------------------------------------------------------------------
  //   expr     := 'if' expr 'then' expr {'elseif' expr 'then' expr} 'else' expr | binary(or)
  //   binary   := operand {binop binary(prec + 1)}      or < and < relations < + - < * /
  //   operand  := 'not' binary(not) | unary             ('not' only where and/or may appear)
  //   unary    := ('-' | '+') unary | power
  //   power    := primary ['^' exponent]                right-associative
  //   exponent := ('-' | '+') exponent | power
  //   primary  := number | name | call | 'time' | 'pi' | 'true' | 'false' | '(' expr ')'

  struct Nesting {
    explicit Nesting(Parser& p) : p_(p) {
      if (++p_.depth_ > kMaxNesting) p_.FailTooDeep();
    }
    ~Nesting() { --p_.depth_; }
    Nesting(const Nesting&) = delete;
    Nesting& operator=(const Nesting&) = delete;
    Parser& p_;
  };

  Expr ParseExpr() {
    Nesting guard(*this);
    if (AtKeyword("if")) return ParseIf();
    return ParseBinary(kPrecOr);
  }

  Expr ParseIf() {
    std::vector<Expr> conds, values;
    Advance();  // 'if'
    conds.push_back(ParseExpr());
    ExpectKeyword("then");
    values.push_back(ParseExpr());
    while (AtKeyword("elseif")) {
      Advance();
      conds.push_back(ParseExpr());
      ExpectKeyword("then");
      values.push_back(ParseExpr());
    }
    ExpectKeyword("else");
    Expr result = ParseExpr();
    for (size_t i = conds.size(); i-- > 0;) result = IfThenElse(conds[i], values[i], result);
    return result;
  }

  void ExpectKeyword(std::string_view word) {
    if (!AtKeyword(word)) FailExpected(word);
    Advance();
  }

  int BinaryPrec() const {
    switch (tok_.kind) {
      case Tok::kPlus:
      case Tok::kMinus: return kPrecAdd;
      case Tok::kStar:
      case Tok::kSlash: return kPrecMul;
      case Tok::kLt:
      case Tok::kLe:
      case Tok::kGt:
      case Tok::kGe:
      case Tok::kEqEq:
      case Tok::kNe: return kPrecRel;
      case Tok::kName:
        if (tok_.text == "and") return kPrecAnd;
        if (tok_.text == "or") return kPrecOr;
        return -1;
      default: return -1;
    }
  }

  static Expr Apply(Tok op, bool is_and, const Expr& a, const Expr& b) {
    switch (op) {
      case Tok::kPlus: return a + b;
      case Tok::kMinus: return a - b;
      case Tok::kStar: return a * b;
      case Tok::kSlash: return a / b;
      case Tok::kLt: return a < b;
      case Tok::kLe: return a <= b;
      case Tok::kGt: return a > b;
      case Tok::kGe: return a >= b;
      case Tok::kEqEq: return Equal(a, b);
      case Tok::kNe: return NotEqual(a, b);
      default: return is_and ? And(a, b) : Or(a, b);
    }
  }

  Expr ParseBinary(int min_prec) {
    Expr lhs;
    if (min_prec <= kPrecNot && AtKeyword("not")) {
      Nesting guard(*this);
      Advance();
      lhs = Not(ParseBinary(kPrecNot));
    } else {
      lhs = ParseUnary();
    }
    bool after_relation = false;
    for (;;) {
      const int p = BinaryPrec();
      if (p < min_prec) return lhs;
      // Relations do not associate: `a < b < c` means nothing sensible for reals.
      if (p == kPrecRel && after_relation)
        Fail(tok_.pos, "comparisons do not chain (combine them with 'and', or add parentheses)");
      const Tok op = tok_.kind;
      const bool is_and = AtKeyword("and");
      Advance();
      const Expr rhs = ParseBinary(p + 1);
      lhs = Apply(op, is_and, lhs, rhs);
      after_relation = p == kPrecRel;
    }
  }

  Expr ParseUnary() {
    if (tok_.kind == Tok::kMinus || tok_.kind == Tok::kPlus) {
      Nesting guard(*this);
      const bool minus = tok_.kind == Tok::kMinus;
      Advance();
      const Expr a = ParseUnary();
      return minus ? -a : a;
    }
    return ParsePower();
  }

  Expr ParsePower() {
    const Expr base = ParsePrimary();
    if (tok_.kind != Tok::kCaret) return base;
    Advance();
    return pow(base, ParseExponent());
  }

  // The exponent may carry its own sign (`x^-2`), which the printer writes as `x^(-2)`.
  Expr ParseExponent() {
    Nesting guard(*this);
    if (tok_.kind == Tok::kMinus || tok_.kind == Tok::kPlus) {
      const bool minus = tok_.kind == Tok::kMinus;
      Advance();
      const Expr a = ParseExponent();
      return minus ? -a : a;
    }
    return ParsePower();
  }

  Expr ParsePrimary() {
    switch (tok_.kind) {
      case Tok::kNumber: {
        const double v = tok_.number;
        Advance();
        return Expr(v);
      }
      case Tok::kLParen: {
        Advance();
        const Expr e = ParseExpr();
        Expect(Tok::kRParen, ")");
        return e;
      }
      case Tok::kName: return ParseName();
      default: ExpectedExpression();
    }
  }

  // A keyword constant, a call, or a name for the resolver.
  Expr ParseName() {
    if (IsKeyword(tok_.text)) return ParseKeyword();
    if (CallFollows()) return ParseCall();
    return ResolveName();
  }

  Expr ParseKeyword() {
    const std::string_view word = tok_.text;
    if (word == "time") {
      Advance();
      ++names_;
      return ctx_.Time();
    }
    if (word == "pi") {
      Advance();
      return Expr(std::numbers::pi);
    }
    if (word == "true" || word == "false") {
      Advance();
      return Expr(word == "true" ? 1.0 : 0.0);
    }
    // Without parentheses `x + if c then a else b + 1` would silently take `b + 1` as the branch.
    if (word == "if")
      Fail(tok_.pos, "an if-expression used as an operand needs parentheses: (if ... then ... else ...)");
    ExpectedExpression();
  }

  Expr ResolveName() {
    const Token name = tok_;
    std::optional<Expr> value;
    if (resolve_) {
      try {
        value = resolve_(name.text);
      } catch (const Error& e) {
        Location where;
        where.column = Column(name.pos);
        throw e.WithLocation(where);
      }
    }
    if (!value) {
      if (FindFunction(name.text)) {
        Advance();
        Fail(tok_.pos, "expected '(' after '" + std::string(name.text) + "' but found " + Describe(tok_));
      }
      Fail(name.pos, "unknown name '" + std::string(name.text) + "'");
    }
    Advance();
    ++names_;
    return *value;
  }

  struct Arg {
    Expr value;
    size_t pos = 0, end = 0;
    bool constant = false;  // no name, time or initial() written in it
  };

  [[noreturn, gnu::noinline]] void FailUnknownFunction() const {
    Fail(tok_.pos, "unknown function '" + std::string(tok_.text) + "'" + Suggestion(tok_.text));
  }

  [[noreturn, gnu::noinline]] void FailArgumentList(const Function& f, size_t nargs) const {
    const bool want_more = static_cast<int>(nargs) < f.arity;
    Fail(tok_.pos, std::string("expected ") + (want_more ? "','" : "')'") + " but found " + Describe(tok_));
  }

  Expr ParseCall() {
    const size_t name_pos = tok_.pos;
    const Function* f = FindFunction(tok_.text);
    if (!f) FailUnknownFunction();
    Advance();  // name
    Advance();  // '('
    std::vector<Arg> args;
    if (tok_.kind != Tok::kRParen) {
      for (;;) {
        Arg a;
        a.pos = tok_.pos;
        const int names_before = names_;
        a.value = ParseExpr();
        a.end = prev_end_;
        a.constant = names_ == names_before;
        args.push_back(a);
        if (tok_.kind == Tok::kComma) {
          Advance();
          continue;
        }
        if (tok_.kind == Tok::kRParen) break;
        FailArgumentList(*f, args.size());
      }
    }
    Advance();  // ')'
    return FinishCall(*f, name_pos, args);
  }

  // Checks the argument count and builds the call; out of line so that its frame is not on the
  // recursion path.
  [[gnu::noinline]] Expr FinishCall(const Function& f, size_t name_pos, const std::vector<Arg>& args) {
    const int got = static_cast<int>(args.size());
    if (got != f.arity) {
      std::string msg = "'" + std::string(f.name) + "' takes ";
      if (f.arity == 0) msg += "no arguments";
      else msg += std::to_string(f.arity) + (f.arity == 1 ? " argument" : " arguments");
      Fail(name_pos, msg + ", got " + std::to_string(got));
    }
    switch (f.op) {
      case Op::kInitial:
        ++names_;  // time-dependent, like a name
        return ctx_.Initial();
      case Op::kDer:
      case Op::kPre: {
        // der(2) is 0 to the builders, but written in a netlist it is a mistake worth naming; a
        // name that resolves to a constant (a folded parameter) is fine.
        if (args[0].constant)
          Fail(args[0].pos, std::string(f.name) + "() takes a variable, not the constant '" +
                                ToString(args[0].value) + "'");
        if (f.op == Op::kDer) return der(args[0].value);
        try {
          return pre(args[0].value);
        } catch (const Error& e) {
          Location where;
          where.column = Column(args[0].pos);
          throw e.WithLocation(where);
        }
      }
      case Op::kSmooth: {
        const std::string_view k = text_.substr(args[0].pos, args[0].end - args[0].pos);
        int order = 0;
        const auto res = std::from_chars(k.data(), k.data() + k.size(), order);
        if (k.empty() || !std::all_of(k.begin(), k.end(), IsDigit) || res.ec != std::errc())
          Fail(args[0].pos, "smooth() takes an integer literal order as its first argument, got '" +
                                std::string(k) + "'");
        return Smooth(order, args[1].value);
      }
      default: {
        std::vector<Expr> values;
        for (const Arg& a : args) values.push_back(a.value);
        return Make(f.op, values);
      }
    }
  }

  Context& ctx_;
  std::string_view text_;
  const NameResolver& resolve_;
  std::string_view what_;  // "expression" or "equation", for "end of ..."
  Token tok_;
  size_t prev_end_ = 0;
  Tok prev_kind_ = Tok::kEnd;
  int depth_ = 0;
  int names_ = 0;  // names, time and initial() consumed so far
};

}  // namespace

Expr ParseExpression(Context& ctx, std::string_view text, const NameResolver& resolve) {
  return Parser(ctx, text, resolve, "expression").WholeExpression();
}

Equation ParseEquation(Context& ctx, std::string_view text, const NameResolver& resolve) {
  return Parser(ctx, text, resolve, "equation").WholeEquation();
}

}  // namespace netdae::sym
