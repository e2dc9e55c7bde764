// solver/batch/metrics.cc: recursive-descent parser and vectorised evaluator of metric expressions.
#include "solver/batch/metrics.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>

#include "core/base/error.h"

namespace netdae::batch {

namespace {

const char* const kPointwise1[] = {"abs",  "sqrt", "exp",  "log",  "log10", "sin",  "cos",   "tan", "asin",
                                   "acos", "atan", "sinh", "cosh", "tanh",  "sign", "floor", "ceil"};
const char* const kAggregates1[] = {"max", "min", "mean", "rms", "integral", "final", "initial", "first_time"};

bool In(const char* const* begin, const char* const* end, const std::string& name) {
  return std::find_if(begin, end, [&](const char* s) { return name == s; }) != end;
}

bool IsPointwise1(const std::string& n) { return In(std::begin(kPointwise1), std::end(kPointwise1), n); }
bool IsAggregate1(const std::string& n) { return In(std::begin(kAggregates1), std::end(kAggregates1), n); }
std::string Text(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

bool IsRelation(const std::string& op) {
  return op == "<" || op == "<=" || op == ">" || op == ">=" || op == "==" || op == "<>";
}

}  // namespace

// ---- parser -------------------------------------------------------------------------------------

class MetricParser {
 public:
  explicit MetricParser(std::string_view text) : s_(text) {}

  MetricExpr Parse() {
    m_.text_ = std::string(s_);
    Skip();
    if (pos_ >= s_.size()) Fail("expected an expression");
    m_.root_ = Or();
    Skip();
    if (pos_ < s_.size()) Fail("unexpected '" + std::string(1, s_[pos_]) + "' after the expression");
    if (m_.nodes_[m_.root_].series) {
      throw Error(
          "the metric is a time series, not a number: wrap it in an aggregate such as final(...), max(...) or "
          "mean(...)",
          Location{.column = 1});
    }
    return std::move(m_);
  }

 private:
  using Kind = MetricExpr::Kind;

  [[noreturn]] void Fail(const std::string& what, size_t at = std::string_view::npos) const {
    const size_t p = at == std::string_view::npos ? pos_ : at;
    throw Error(what, Location{.column = static_cast<int>(p) + 1});
  }

  void Skip() {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
  }

  bool Eat(std::string_view tok) {
    Skip();
    if (s_.substr(pos_, tok.size()) != tok) return false;
    // A word operator must not be the start of a longer name ("order" is not "or").
    if (std::isalpha(static_cast<unsigned char>(tok[0])) && pos_ + tok.size() < s_.size()) {
      const char c = s_[pos_ + tok.size()];
      if (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.') return false;
    }
    pos_ += tok.size();
    return true;
  }

  void Expect(char c) {
    Skip();
    if (pos_ >= s_.size() || s_[pos_] != c) {
      Fail(std::string("expected '") + c + "'" + (pos_ >= s_.size() ? " at the end" : ""));
    }
    ++pos_;
  }

  int Add(MetricExpr::Node n) {
    m_.nodes_.push_back(std::move(n));
    return static_cast<int>(m_.nodes_.size()) - 1;
  }

  int Binary(const std::string& op, int a, int b) {
    MetricExpr::Node n;
    n.kind = Kind::kBinary;
    n.name = op;
    n.args = {a, b};
    n.series = m_.nodes_[a].series || m_.nodes_[b].series;
    return Add(std::move(n));
  }

  int Or() {
    int a = And();
    while (Eat("or")) a = Binary("or", a, And());
    return a;
  }
  int And() {
    int a = Not();
    while (Eat("and")) a = Binary("and", a, Not());
    return a;
  }
  int Not() {
    if (Eat("not")) {
      const int a = Not();
      MetricExpr::Node n;
      n.kind = Kind::kNot;
      n.args = {a};
      n.series = m_.nodes_[a].series;
      return Add(std::move(n));
    }
    return Relation();
  }
  int Relation() {
    const int a = Sum();
    // Longest operators first so that "<=" is not read as "<".
    for (const char* op : {"<=", ">=", "==", "<>", "!=", "<", ">"}) {
      if (!Eat(op)) continue;
      const int b = Sum();
      Skip();
      for (const char* again : {"<", ">", "=="}) {
        if (s_.substr(pos_, std::string_view(again).size()) == again)
          Fail("relations do not chain: write (a < b) and (b < c)");
      }
      return Binary(std::string(op) == "!=" ? "<>" : op, a, b);
    }
    return a;
  }
  int Sum() {
    int a = Product();
    for (;;) {
      if (Eat("+")) {
        a = Binary("+", a, Product());
      } else if (Eat("-")) {
        a = Binary("-", a, Product());
      } else {
        return a;
      }
    }
  }
  int Product() {
    int a = Unary();
    for (;;) {
      if (Eat("*")) {
        a = Binary("*", a, Unary());
      } else if (Eat("/")) {
        a = Binary("/", a, Unary());
      } else {
        return a;
      }
    }
  }
  int Unary() {
    if (Eat("-")) {
      const int a = Unary();
      MetricExpr::Node n;
      n.kind = Kind::kNeg;
      n.args = {a};
      n.series = m_.nodes_[a].series;
      return Add(std::move(n));
    }
    if (Eat("+")) return Unary();
    return Power();
  }
  int Power() {
    const int a = Atom();
    if (Eat("^")) return Binary("^", a, Unary());  // x^y^z is x^(y^z); x^-2 is allowed
    return a;
  }

  int Atom() {
    Skip();
    if (pos_ >= s_.size()) Fail("expected a number, a name or '(' at the end");
    const char c = s_[pos_];
    if (c == '(') {
      ++pos_;
      const int a = Or();
      Expect(')');
      return a;
    }
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') return Number();
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') return NameOrCall();
    Fail("expected a number, a name or '(', got '" + std::string(1, c) + "'");
  }

  int Number() {
    const size_t start = pos_;
    while (pos_ < s_.size() && (std::isdigit(static_cast<unsigned char>(s_[pos_])) || s_[pos_] == '.')) ++pos_;
    if (pos_ < s_.size() && (s_[pos_] == 'e' || s_[pos_] == 'E')) {
      size_t p = pos_ + 1;
      if (p < s_.size() && (s_[p] == '+' || s_[p] == '-')) ++p;
      if (p < s_.size() && std::isdigit(static_cast<unsigned char>(s_[p]))) {
        pos_ = p;
        while (pos_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[pos_]))) ++pos_;
      }
    }
    double v = 0.0;
    const auto r = std::from_chars(s_.data() + start, s_.data() + pos_, v);
    if (r.ec != std::errc() || r.ptr != s_.data() + pos_) {
      Fail("malformed number '" + std::string(s_.substr(start, pos_ - start)) + "'", start);
    }
    MetricExpr::Node n;
    n.kind = Kind::kNumber;
    n.value = v;
    return Add(std::move(n));
  }

  std::string Identifier() {
    const size_t start = pos_;
    while (pos_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[pos_])) || s_[pos_] == '_')) ++pos_;
    return std::string(s_.substr(start, pos_ - start));
  }

  int NameOrCall() {
    const size_t start = pos_;
    std::string name = Identifier();
    while (pos_ + 1 < s_.size() && s_[pos_] == '.' &&
           (std::isalpha(static_cast<unsigned char>(s_[pos_ + 1])) || s_[pos_ + 1] == '_')) {
      ++pos_;
      name += "." + Identifier();
    }
    Skip();
    if (pos_ < s_.size() && s_[pos_] == '(' && name.find('.') == std::string::npos) return Call(name, start);
    MetricExpr::Node n;
    if (name == "pi") {
      n.kind = Kind::kNumber;
      n.value = M_PI;
    } else if (name == "time") {
      n.kind = Kind::kTime;
      n.series = true;
    } else if (name == "and" || name == "or" || name == "not") {
      Fail("expected an operand before '" + name + "'", start);
    } else {
      n.kind = Kind::kName;
      n.name = name;
      n.series = true;
      if (std::find(m_.names_.begin(), m_.names_.end(), name) == m_.names_.end()) m_.names_.push_back(name);
    }
    return Add(std::move(n));
  }

  int Call(const std::string& fn, size_t start) {
    ++pos_;  // '('
    std::vector<int> args;
    Skip();
    if (pos_ < s_.size() && s_[pos_] == ')') {
      ++pos_;
    } else {
      for (;;) {
        args.push_back(Or());
        Skip();
        if (pos_ < s_.size() && s_[pos_] == ',') {
          ++pos_;
          continue;
        }
        Expect(')');
        break;
      }
    }
    const size_t n_args = args.size();
    auto arity = [&](size_t want) {
      if (n_args != want) {
        Fail(fn + "() takes " + std::to_string(want) + " argument" + (want == 1 ? "" : "s") + ", got " +
                 std::to_string(n_args),
             start);
      }
    };
    MetricExpr::Node n;
    n.kind = Kind::kCall;
    n.name = fn;
    bool any_series = false;
    for (int a : args) any_series = any_series || m_.nodes_[a].series;
    if ((fn == "max" || fn == "min") && n_args == 2) {
      n.series = any_series;  // pointwise
    } else if (fn == "atan2") {
      arity(2);
      n.series = any_series;
    } else if (IsPointwise1(fn)) {
      arity(1);
      n.series = any_series;
    } else if (IsAggregate1(fn)) {
      if (n_args != 1) {
        Fail(fn + "() takes 1 argument" +
                 std::string(fn == "max" || fn == "min" ? " (the aggregate) or 2 (pointwise)" : "") + ", got " +
                 std::to_string(n_args),
             start);
      }
      n.series = false;
    } else if (fn == "at") {
      arity(2);
      if (m_.nodes_[args[1]].series) Fail("the time of at(x, t) must be a number, not a time series", start);
      n.series = false;
    } else {
      Fail("unknown function '" + fn +
               "' (pointwise: abs sqrt exp log log10 sin cos tan asin acos atan sinh cosh tanh sign floor ceil "
               "atan2 min max; aggregates: max min mean rms integral final initial first_time at)",
           start);
    }
    n.args = std::move(args);
    return Add(std::move(n));
  }

  std::string_view s_;
  size_t pos_ = 0;
  MetricExpr m_;
};

MetricExpr MetricExpr::Parse(std::string_view text) { return MetricParser(text).Parse(); }

// ---- evaluator ----------------------------------------------------------------------------------

class MetricEvaluator {
 public:
  MetricEvaluator(const MetricExpr& m, const std::vector<double>& t, const MetricExpr::ColumnLookup& column,
                  double from, double to)
      : m_(m), t_(t), column_(column), from_(from), to_(to) {
    // The window is [i0_, i1_): samples with from <= t <= to.
    i0_ = std::lower_bound(t_.begin(), t_.end(), from_) - t_.begin();
    i1_ = std::upper_bound(t_.begin(), t_.end(), to_) - t_.begin();
  }

  double Run() { return Eval(m_.root_).s; }

 private:
  using Kind = MetricExpr::Kind;
  // A number or a full-length series (aggregates read only the window).
  struct Val {
    bool series = false;
    double s = 0.0;
    std::vector<double> v;
    double At(size_t i) const { return series ? v[i] : s; }
  };

  Val Scalar(double x) const {
    Val r;
    r.s = x;
    return r;
  }

  template <class F>
  Val Map(const Val& a, F f) const {
    if (!a.series) return Scalar(f(a.s));
    Val r;
    r.series = true;
    r.v.resize(a.v.size());
    for (size_t i = 0; i < a.v.size(); ++i) r.v[i] = f(a.v[i]);
    return r;
  }

  template <class F>
  Val Zip(const Val& a, const Val& b, F f) const {
    if (!a.series && !b.series) return Scalar(f(a.s, b.s));
    Val r;
    r.series = true;
    r.v.resize(t_.size());
    for (size_t i = 0; i < t_.size(); ++i) r.v[i] = f(a.At(i), b.At(i));
    return r;
  }

  void NeedWindow(const std::string& fn) const {
    if (i1_ > i0_) return;
    throw Error(fn + "(): no recorded sample in the window [" + Text(from_) + ", " + Text(to_) + "] s (the run has " +
                (t_.empty() ? std::string("none") : Text(t_.front()) + " to " + Text(t_.back())) + ")");
  }

  // Trapezoidal integral of x over the window.
  double Integral(const Val& x) const {
    double sum = 0.0;
    for (size_t i = i0_ + 1; i < i1_; ++i) sum += 0.5 * (x.At(i) + x.At(i - 1)) * (t_[i] - t_[i - 1]);
    return sum;
  }

  double Duration() const { return t_[i1_ - 1] - t_[i0_]; }

  // Mean over the window: time-weighted, or the plain mean when the window is one instant.
  double Mean(const Val& x) const {
    if (Duration() > 0) return Integral(x) / Duration();
    double sum = 0.0;
    for (size_t i = i0_; i < i1_; ++i) sum += x.At(i);
    return sum / static_cast<double>(i1_ - i0_);
  }

  static bool Holds(const std::string& op, double a, double b) {
    if (op == "<") return a < b;
    if (op == "<=") return a <= b;
    if (op == ">") return a > b;
    if (op == ">=") return a >= b;
    if (op == "==") return a == b;
    return a != b;
  }

  double FirstTime(int cond) {
    const MetricExpr::Node& c = m_.nodes_[cond];
    const Val v = Eval(cond);
    size_t first = i1_;
    for (size_t i = i0_; i < i1_; ++i) {
      if (v.At(i) != 0.0) {
        first = i;
        break;
      }
    }
    if (first == i1_) return std::numeric_limits<double>::quiet_NaN();
    if (first == i0_ || c.kind != Kind::kBinary || !IsRelation(c.name) || c.name == "==" || c.name == "<>")
      return t_[first];
    // g = lhs - rhs changes sign between the two samples: interpolate where it crosses zero.
    const Val a = Eval(c.args[0]), b = Eval(c.args[1]);
    const double g0 = a.At(first - 1) - b.At(first - 1), g1 = a.At(first) - b.At(first);
    if (!(g0 != g1) || !std::isfinite(g0) || !std::isfinite(g1)) return t_[first];
    const double f = std::clamp(g0 / (g0 - g1), 0.0, 1.0);
    return t_[first - 1] + f * (t_[first] - t_[first - 1]);
  }

  double AtTime(const Val& x, double when) const {
    if (!x.series) return x.s;
    if (t_.empty()) throw Error("at(): no recorded sample");
    if (when <= t_.front()) return x.v.front();
    if (when >= t_.back()) return x.v.back();
    // The last sample at or before `when` (after an event, the right limit).
    const size_t k = std::upper_bound(t_.begin(), t_.end(), when) - t_.begin();
    const double dt = t_[k] - t_[k - 1];
    if (dt <= 0) return x.v[k];
    const double f = (when - t_[k - 1]) / dt;
    return x.v[k - 1] + f * (x.v[k] - x.v[k - 1]);
  }

  Val Eval(int id) {
    const MetricExpr::Node& n = m_.nodes_[id];
    switch (n.kind) {
      case Kind::kNumber:
        return Scalar(n.value);
      case Kind::kTime: {
        Val r;
        r.series = true;
        r.v = t_;
        return r;
      }
      case Kind::kName: {
        const std::vector<double>* c = column_(n.name);
        if (!c) throw Error("no recorded output '" + n.name + "'");
        Val r;
        r.series = true;
        r.v = *c;
        return r;
      }
      case Kind::kNeg:
        return Map(Eval(n.args[0]), [](double x) { return -x; });
      case Kind::kNot:
        return Map(Eval(n.args[0]), [](double x) { return x == 0.0 ? 1.0 : 0.0; });
      case Kind::kBinary:
        return EvalBinary(n);
      case Kind::kCall:
        return EvalCall(n);
    }
    return Scalar(0.0);
  }

  Val EvalBinary(const MetricExpr::Node& n) {
    const Val a = Eval(n.args[0]), b = Eval(n.args[1]);
    const std::string& op = n.name;
    if (op == "+") return Zip(a, b, [](double x, double y) { return x + y; });
    if (op == "-") return Zip(a, b, [](double x, double y) { return x - y; });
    if (op == "*") return Zip(a, b, [](double x, double y) { return x * y; });
    if (op == "/") return Zip(a, b, [](double x, double y) { return x / y; });
    if (op == "^") return Zip(a, b, [](double x, double y) { return std::pow(x, y); });
    if (op == "and") return Zip(a, b, [](double x, double y) { return x != 0.0 && y != 0.0 ? 1.0 : 0.0; });
    if (op == "or") return Zip(a, b, [](double x, double y) { return x != 0.0 || y != 0.0 ? 1.0 : 0.0; });
    return Zip(a, b, [&op](double x, double y) { return Holds(op, x, y) ? 1.0 : 0.0; });
  }

  Val EvalCall(const MetricExpr::Node& n) {
    const std::string& fn = n.name;
    if (fn == "first_time") {
      NeedWindow(fn);
      return Scalar(FirstTime(n.args[0]));
    }
    if (fn == "at") {
      const Val x = Eval(n.args[0]);
      return Scalar(AtTime(x, Eval(n.args[1]).s));
    }
    if (n.args.size() == 2) {
      const Val a = Eval(n.args[0]), b = Eval(n.args[1]);
      if (fn == "atan2") return Zip(a, b, [](double x, double y) { return std::atan2(x, y); });
      if (fn == "min") return Zip(a, b, [](double x, double y) { return std::min(x, y); });
      return Zip(a, b, [](double x, double y) { return std::max(x, y); });
    }
    const Val x = Eval(n.args[0]);
    if (IsAggregate1(fn)) {
      NeedWindow(fn);
      if (fn == "max" || fn == "min") {
        double r = x.At(i0_);
        for (size_t i = i0_ + 1; i < i1_; ++i) r = fn == "max" ? std::max(r, x.At(i)) : std::min(r, x.At(i));
        return Scalar(r);
      }
      if (fn == "mean") return Scalar(Mean(x));
      if (fn == "rms") return Scalar(std::sqrt(Mean(Map(x, [](double v) { return v * v; }))));
      if (fn == "integral") return Scalar(Integral(x));
      if (fn == "final") return Scalar(x.At(i1_ - 1));
      return Scalar(x.At(i0_));  // initial
    }
    static constexpr auto kSign = [](double v) { return v > 0 ? 1.0 : (v < 0 ? -1.0 : 0.0); };
    if (fn == "abs") return Map(x, [](double v) { return std::fabs(v); });
    if (fn == "sqrt") return Map(x, [](double v) { return std::sqrt(v); });
    if (fn == "exp") return Map(x, [](double v) { return std::exp(v); });
    if (fn == "log") return Map(x, [](double v) { return std::log(v); });
    if (fn == "log10") return Map(x, [](double v) { return std::log10(v); });
    if (fn == "sin") return Map(x, [](double v) { return std::sin(v); });
    if (fn == "cos") return Map(x, [](double v) { return std::cos(v); });
    if (fn == "tan") return Map(x, [](double v) { return std::tan(v); });
    if (fn == "asin") return Map(x, [](double v) { return std::asin(v); });
    if (fn == "acos") return Map(x, [](double v) { return std::acos(v); });
    if (fn == "atan") return Map(x, [](double v) { return std::atan(v); });
    if (fn == "sinh") return Map(x, [](double v) { return std::sinh(v); });
    if (fn == "cosh") return Map(x, [](double v) { return std::cosh(v); });
    if (fn == "tanh") return Map(x, [](double v) { return std::tanh(v); });
    if (fn == "sign") return Map(x, kSign);
    if (fn == "floor") return Map(x, [](double v) { return std::floor(v); });
    return Map(x, [](double v) { return std::ceil(v); });  // ceil
  }

  const MetricExpr& m_;
  const std::vector<double>& t_;
  const MetricExpr::ColumnLookup& column_;
  double from_, to_;
  size_t i0_ = 0, i1_ = 0;
};

double MetricExpr::Evaluate(const std::vector<double>& times, const ColumnLookup& column, double from,
                            double to) const {
  NETDAE_CHECK(root_ >= 0);
  return MetricEvaluator(*this, times, column, from, to).Run();
}

}  // namespace netdae::batch
