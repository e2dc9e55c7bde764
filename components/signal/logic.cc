// components/signal/logic.cc: comparators and logic after Modelica.Blocks.Logical (GreaterThreshold,
// LessThreshold, GreaterEqualThreshold, LessEqualThreshold, Greater, Less, GreaterEqual, LessEqual,
// And, Or, Not, Hysteresis, Timer). Booleans are 0/1 Real signals (true is > 0.5): every signal port
// stays an ordinary continuous-system variable, so a logic output can drive any Real input; the
// relations inside hold their value between events, so the outputs change only at events.
#include <cmath>
#include <string>

#include "components/signal/parts.h"
#include "components/signal/tables.h"

namespace netdae::components {

namespace {

using model::Component;
using model::ComponentContext;
using model::Domain;
using sym::Expr;

Expr Bool(const Expr& condition) { return sym::IfThenElse(condition, 1.0, 0.0); }
Expr IsTrue(const Expr& signal) { return signal > 0.5; }

enum class Rel { kGreater, kLess, kGreaterEqual, kLessEqual };

Expr Compare(Rel r, const Expr& a, const Expr& b) {
  switch (r) {
    case Rel::kGreater: return a > b;
    case Rel::kLess: return a < b;
    case Rel::kGreaterEqual: return a >= b;
    case Rel::kLessEqual: return a <= b;
  }
  return a > b;
}

template <Rel R>
class ThresholdComparator : public Component {
 protected:
  explicit ThresholdComparator(ComponentContext& ctx) : Component(ctx) {
    const Expr threshold = DeclareParameter("threshold", 0.0, "1", "comparison with respect to threshold");
    const auto& u = DeclarePort("u", Domain::kRealInput);
    const auto& y = DeclarePort("y", Domain::kRealOutput, "1 if the comparison holds, else 0");
    AddEquation(y.across == Bool(Compare(R, u.across, threshold)));
  }
};

class GreaterThreshold final : public ThresholdComparator<Rel::kGreater> {
 public:
  static constexpr std::string_view kType = "signal.GreaterThreshold";
  static constexpr std::string_view kDoc = "Output 1 if the input is greater than the threshold, else 0.";
  static constexpr std::string_view kEquations = "y = if u > threshold then 1 else 0";
  static constexpr std::string_view kSource = "Modelica.Blocks.Logical.GreaterThreshold";
  explicit GreaterThreshold(ComponentContext& ctx) : ThresholdComparator(ctx) {}
};
class LessThreshold final : public ThresholdComparator<Rel::kLess> {
 public:
  static constexpr std::string_view kType = "signal.LessThreshold";
  static constexpr std::string_view kDoc = "Output 1 if the input is less than the threshold, else 0.";
  static constexpr std::string_view kEquations = "y = if u < threshold then 1 else 0";
  static constexpr std::string_view kSource = "Modelica.Blocks.Logical.LessThreshold";
  explicit LessThreshold(ComponentContext& ctx) : ThresholdComparator(ctx) {}
};
class GreaterEqualThreshold final : public ThresholdComparator<Rel::kGreaterEqual> {
 public:
  static constexpr std::string_view kType = "signal.GreaterEqualThreshold";
  static constexpr std::string_view kDoc = "Output 1 if the input is greater than or equal to the threshold, else 0.";
  static constexpr std::string_view kEquations = "y = if u >= threshold then 1 else 0";
  static constexpr std::string_view kSource = "Modelica.Blocks.Logical.GreaterEqualThreshold";
  explicit GreaterEqualThreshold(ComponentContext& ctx) : ThresholdComparator(ctx) {}
};
class LessEqualThreshold final : public ThresholdComparator<Rel::kLessEqual> {
 public:
  static constexpr std::string_view kType = "signal.LessEqualThreshold";
  static constexpr std::string_view kDoc = "Output 1 if the input is less than or equal to the threshold, else 0.";
  static constexpr std::string_view kEquations = "y = if u <= threshold then 1 else 0";
  static constexpr std::string_view kSource = "Modelica.Blocks.Logical.LessEqualThreshold";
  explicit LessEqualThreshold(ComponentContext& ctx) : ThresholdComparator(ctx) {}
};

template <Rel R>
class Comparator : public Component {
 protected:
  explicit Comparator(ComponentContext& ctx) : Component(ctx) {
    const auto& u1 = DeclarePort("u1", Domain::kRealInput);
    const auto& u2 = DeclarePort("u2", Domain::kRealInput);
    const auto& y = DeclarePort("y", Domain::kRealOutput, "1 if the comparison holds, else 0");
    AddEquation(y.across == Bool(Compare(R, u1.across, u2.across)));
  }
};

class Greater final : public Comparator<Rel::kGreater> {
 public:
  static constexpr std::string_view kType = "signal.Greater";
  static constexpr std::string_view kDoc = "Output 1 if u1 is greater than u2, else 0.";
  static constexpr std::string_view kEquations = "y = if u1 > u2 then 1 else 0";
  static constexpr std::string_view kSource = "Modelica.Blocks.Logical.Greater";
  explicit Greater(ComponentContext& ctx) : Comparator(ctx) {}
};
class Less final : public Comparator<Rel::kLess> {
 public:
  static constexpr std::string_view kType = "signal.Less";
  static constexpr std::string_view kDoc = "Output 1 if u1 is less than u2, else 0.";
  static constexpr std::string_view kEquations = "y = if u1 < u2 then 1 else 0";
  static constexpr std::string_view kSource = "Modelica.Blocks.Logical.Less";
  explicit Less(ComponentContext& ctx) : Comparator(ctx) {}
};
class GreaterEqual final : public Comparator<Rel::kGreaterEqual> {
 public:
  static constexpr std::string_view kType = "signal.GreaterEqual";
  static constexpr std::string_view kDoc = "Output 1 if u1 is greater than or equal to u2, else 0.";
  static constexpr std::string_view kEquations = "y = if u1 >= u2 then 1 else 0";
  static constexpr std::string_view kSource = "Modelica.Blocks.Logical.GreaterEqual";
  explicit GreaterEqual(ComponentContext& ctx) : Comparator(ctx) {}
};
class LessEqual final : public Comparator<Rel::kLessEqual> {
 public:
  static constexpr std::string_view kType = "signal.LessEqual";
  static constexpr std::string_view kDoc = "Output 1 if u1 is less than or equal to u2, else 0.";
  static constexpr std::string_view kEquations = "y = if u1 <= u2 then 1 else 0";
  static constexpr std::string_view kSource = "Modelica.Blocks.Logical.LessEqual";
  explicit LessEqual(ComponentContext& ctx) : Comparator(ctx) {}
};

class And final : public Component {
 public:
  static constexpr std::string_view kType = "signal.And";
  static constexpr std::string_view kDoc = "Logical 'and': 1 if both inputs are true (> 0.5), else 0.";
  static constexpr std::string_view kEquations = "y = if u1 > 0.5 and u2 > 0.5 then 1 else 0";
  static constexpr std::string_view kSource = "Modelica.Blocks.Logical.And";
  explicit And(ComponentContext& ctx) : Component(ctx) {
    const auto& u1 = DeclarePort("u1", Domain::kRealInput, "Boolean as 0/1");
    const auto& u2 = DeclarePort("u2", Domain::kRealInput, "Boolean as 0/1");
    const auto& y = DeclarePort("y", Domain::kRealOutput, "Boolean as 0/1");
    AddEquation(y.across == Bool(sym::And(IsTrue(u1.across), IsTrue(u2.across))));
  }
};

class Or final : public Component {
 public:
  static constexpr std::string_view kType = "signal.Or";
  static constexpr std::string_view kDoc = "Logical 'or': 1 if either input is true (> 0.5), else 0.";
  static constexpr std::string_view kEquations = "y = if u1 > 0.5 or u2 > 0.5 then 1 else 0";
  static constexpr std::string_view kSource = "Modelica.Blocks.Logical.Or";
  explicit Or(ComponentContext& ctx) : Component(ctx) {
    const auto& u1 = DeclarePort("u1", Domain::kRealInput, "Boolean as 0/1");
    const auto& u2 = DeclarePort("u2", Domain::kRealInput, "Boolean as 0/1");
    const auto& y = DeclarePort("y", Domain::kRealOutput, "Boolean as 0/1");
    AddEquation(y.across == Bool(sym::Or(IsTrue(u1.across), IsTrue(u2.across))));
  }
};

class Not final : public Component {
 public:
  static constexpr std::string_view kType = "signal.Not";
  static constexpr std::string_view kDoc = "Logical 'not': 1 if the input is false (<= 0.5), else 0.";
  static constexpr std::string_view kEquations = "y = if u > 0.5 then 0 else 1";
  static constexpr std::string_view kSource = "Modelica.Blocks.Logical.Not";
  explicit Not(ComponentContext& ctx) : Component(ctx) {
    const auto& u = DeclarePort("u", Domain::kRealInput, "Boolean as 0/1");
    const auto& y = DeclarePort("y", Domain::kRealOutput, "Boolean as 0/1");
    AddEquation(y.across == Bool(sym::Not(IsTrue(u.across))));
  }
};

// MSL: y = not pre(y) and u > uHigh or pre(y) and u >= uLow. Here the state in the band is a discrete
// variable set by when-clauses when u leaves the outer regions (from above: 1, from below: 0), and
// the output follows the thresholds directly outside the band; so y is right at the start whatever
// pre_y_start says, which when-clauses alone (they never fire at initialization) would not give.
class Hysteresis final : public Component {
 public:
  static constexpr std::string_view kType = "signal.Hysteresis";
  static constexpr std::string_view kDoc =
      "Transform a Real signal into a 0/1 signal with hysteresis: 1 above uHigh, 0 below uLow, unchanged in "
      "between (pre_y_start, structural, is the value in the band until u first leaves it).";
  static constexpr std::string_view kEquations =
      "when u <= uHigh (coming down from above) then y_band := 1; when u >= uLow (coming up from below) then "
      "y_band := 0; y = if u > uHigh then 1 else if u < uLow then 0 else y_band";
  static constexpr std::string_view kSource = "Modelica.Blocks.Logical.Hysteresis (uLow, uHigh, pre_y_start)";
  explicit Hysteresis(ComponentContext& ctx) : Component(ctx) {
    const bool pre_y_start = GetBool("pre_y_start", false, "value of pre(y) at initial time");
    const Expr uLow = DeclareParameter("uLow", 0.0, "1", "if y = 1 and u <= uLow, switch to y = 0");
    const Expr uHigh = DeclareParameter("uHigh", 1.0, "1", "if y = 0 and u >= uHigh, switch to y = 1");
    const auto& u = DeclarePort("u", Domain::kRealInput);
    const auto& y = DeclarePort("y", Domain::kRealOutput, "Boolean as 0/1");
    const Expr y_band = DeclareVariable("y_band", "1", "output while u is between uLow and uHigh",
                                        {.start = pre_y_start ? 1.0 : 0.0, .discrete = true});
    AddWhen(u.across <= uHigh, {{y_band, 1.0}}, {}, "when u <= uHigh then y_band := 1");
    AddWhen(u.across >= uLow, {{y_band, 0.0}}, {}, "when u >= uLow then y_band := 0");
    AddEquation(y.across == sym::IfThenElse(u.across > uHigh, 1.0, sym::IfThenElse(u.across < uLow, 0.0, y_band)));
  }
};

class Timer final : public Component {
 public:
  static constexpr std::string_view kType = "signal.Timer";
  static constexpr std::string_view kDoc =
      "Time since the input became true (> 0.5); 0 while it is false. If the input is true at the start, it "
      "counts from time 0 (the start value of entryTime).";
  static constexpr std::string_view kEquations = "when u > 0.5 then entryTime := time; y = if u > 0.5 then time - entryTime else 0";
  static constexpr std::string_view kSource = "Modelica.Blocks.Logical.Timer";
  explicit Timer(ComponentContext& ctx) : Component(ctx) {
    const auto& u = DeclarePort("u", Domain::kRealInput, "Boolean as 0/1");
    const auto& y = DeclarePort("y", Domain::kRealOutput, "time since u became true [s]");
    const Expr entry = DeclareVariable("entryTime", "s", "time instant when u became true",
                                       {.start = 0.0, .discrete = true});
    AddWhen(IsTrue(u.across), {{entry, time()}}, {}, "when u then entryTime := time");
    AddEquation(y.across == sym::IfThenElse(IsTrue(u.across), time() - entry, 0.0));
  }
};

}  // namespace

void RegisterSignalLogic(model::Registry& r) {
  r.Add<GreaterThreshold>();
  r.Add<LessThreshold>();
  r.Add<GreaterEqualThreshold>();
  r.Add<LessEqualThreshold>();
  r.Add<Greater>();
  r.Add<Less>();
  r.Add<GreaterEqual>();
  r.Add<LessEqual>();
  r.Add<And>();
  r.Add<Or>();
  r.Add<Not>();
  r.Add<Hysteresis>();
  r.Add<Timer>();
}

}  // namespace netdae::components
