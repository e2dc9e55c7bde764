// solver/batch/metrics.h: metric expressions over one run's recorded results (aggregates such as
// max, mean, integral over a time window, and the time a condition first holds) and their evaluator.
#pragma once

#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace netdae::batch {

/// A metric expression, e.g. "max(engine.tau) - min(engine.tau)" or "pi/2 / first_time(J1.w < J2.w)".
///
/// A dedicated little parser rather than core/sym's: the netlist syntax has no one-argument max/min
/// and no aggregates, and a metric's names are recorded outputs, not model parameters. Syntax:
///   numbers, pi, time, output names (dotted paths such as J1.w), ( )
///   + - * / ^ (right-associative), unary -, < <= > >= == <> (!= too), and, or, not
///   pointwise: abs sqrt exp log log10 sin cos tan asin acos atan sinh cosh tanh sign floor ceil,
///              atan2(a, b), min(a, b), max(a, b)
///   aggregates over the window (a scalar): max(x) min(x) mean(x) rms(x) integral(x) final(x)
///              initial(x) first_time(condition) at(x, t)
/// An output name or `time` is a time series; an aggregate of a series is a number, and the whole
/// expression must be a number. mean and rms are time-weighted (trapezoidal rule), integral is the
/// trapezoidal integral; first_time of a relation interpolates linearly between the two samples
/// around the first one where it holds (another condition gives that sample's time), and is NaN
/// when the condition never holds in the window. at(x, t) interpolates x at time t.
class MetricExpr {
 public:
  MetricExpr() = default;

  /// Parses `text`. Throws netdae::Error whose Location.column is the 1-based column of the
  /// offending token and whose message says what was expected.
  static MetricExpr Parse(std::string_view text);

  /// Looks up a recorded column by output name; returns null when there is none.
  using ColumnLookup = std::function<const std::vector<double>*(const std::string& name)>;

  /// The value over the samples of `times` (ascending) within [from, to]. Throws netdae::Error
  /// for an output that was not recorded or a window without samples.
  double Evaluate(const std::vector<double>& times, const ColumnLookup& column, double from, double to) const;

  /// Output names the expression reads (not `time`), in first-seen order.
  const std::vector<std::string>& names() const { return names_; }
  const std::string& text() const { return text_; }
  bool empty() const { return nodes_.empty(); }

 private:
  friend class MetricParser;
  friend class MetricEvaluator;
  enum class Kind { kNumber, kName, kTime, kNeg, kNot, kBinary, kCall };
  struct Node {
    Kind kind = Kind::kNumber;
    double value = 0.0;
    std::string name;  // kName: output; kBinary: operator; kCall: function
    std::vector<int> args;
    bool series = false;
  };
  std::string text_;
  std::vector<Node> nodes_;
  int root_ = -1;
  std::vector<std::string> names_;
};

}  // namespace netdae::batch
