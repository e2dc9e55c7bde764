// components/signal/tables.cc: table blocks after Modelica.Blocks.Tables and Sources (Table1D as
// CombiTable1Ds, Table2D as CombiTable2Ds, TimeTable), and the table checks they share.
#include "components/signal/tables.h"

#include <cmath>
#include <sstream>
#include <vector>

#include "components/signal/parts.h"

namespace netdae::components {

namespace signal {

void Fail(const model::ComponentContext& where, const std::string& param, const std::string& message) {
  Location w = where.where();
  w.pointer += "/params/" + param;
  throw Error("parameter '" + param + "' of '" + where.instance() + "' (" + where.type() + "): " + message, w);
}

bool ParseExtrapolation(const model::ComponentContext& where, const std::string& param, const std::string& value) {
  if (value == "HoldLastPoint" || value == "hold") return false;
  if (value == "LastTwoPoints" || value == "linear") return true;
  Fail(where, param, "must be \"HoldLastPoint\" (or \"hold\") or \"LastTwoPoints\" (or \"linear\"), got \"" + value +
                         "\"");
}

namespace {
std::string Num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}
}  // namespace

sym::Expr Curve(const model::ComponentContext& where, const std::string& param, const model::Table& rows,
                bool extrapolate, const sym::Expr& u) {
  if (rows.empty()) Fail(where, param, "needs at least one row [x, y]");
  for (size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].size() != 2) Fail(where, param, "row " + std::to_string(i) + " must be [x, y]");
    if (!std::isfinite(rows[i][0]) || !std::isfinite(rows[i][1]))
      Fail(where, param, "row " + std::to_string(i) + " is not finite");
    if (i > 0 && rows[i][0] < rows[i - 1][0])
      Fail(where, param, "x must not decrease (row " + std::to_string(i) + ": " + Num(rows[i][0]) + " after " +
                             Num(rows[i - 1][0]) + ")");
    if (i > 1 && rows[i][0] == rows[i - 1][0] && rows[i][0] == rows[i - 2][0])
      Fail(where, param, "x = " + Num(rows[i][0]) + " appears more than twice (a jump takes exactly two rows)");
  }
  // Strictly increasing pieces, split where x repeats.
  std::vector<sym::Context::Table1D> pieces(1);
  for (size_t i = 0; i < rows.size(); ++i) {
    if (i > 0 && rows[i][0] == rows[i - 1][0]) pieces.emplace_back();
    pieces.back().x.push_back(rows[i][0]);
    pieces.back().y.push_back(rows[i][1]);
  }
  // Jump positions: the first x of every piece after the first.
  std::vector<double> jumps;
  for (size_t k = 1; k < pieces.size(); ++k) jumps.push_back(pieces[k].x.front());
  auto piece_expr = [&](sym::Context::Table1D& t) -> sym::Expr {
    if (t.x.size() == 1) return t.y[0];
    t.extrapolate = extrapolate;
    const int id = where.sym().AddTable1D(std::move(t));
    return sym::Table1DLookup(where.sym(), id, u);
  };
  // if u < jump_1 then piece_0 else if u < jump_2 then piece_1 ... else piece_m.
  sym::Expr out = piece_expr(pieces.back());
  for (size_t k = pieces.size() - 1; k-- > 0;) out = sym::IfThenElse(u < jumps[k], piece_expr(pieces[k]), out);
  return out;
}

sym::Expr Map(const model::ComponentContext& where, const std::string& param, const model::Table& table,
              bool extrapolate, const sym::Expr& u1, const sym::Expr& u2) {
  if (table.size() < 2 || table[0].size() < 2)
    Fail(where, param,
         "needs the CombiTable2D layout: a first row [0, u2_1, u2_2, ...] and rows [u1_i, z_i1, z_i2, ...]");
  const size_t cols = table[0].size();
  sym::Context::Table2D t;
  for (size_t j = 1; j < cols; ++j) t.u2.push_back(table[0][j]);
  for (size_t i = 1; i < table.size(); ++i) {
    if (table[i].size() != cols)
      Fail(where, param, "row " + std::to_string(i) + " has " + std::to_string(table[i].size()) + " values, row 0 has " +
                             std::to_string(cols));
    t.u1.push_back(table[i][0]);
    for (size_t j = 1; j < cols; ++j) t.z.push_back(table[i][j]);
  }
  for (double v : t.z)
    if (!std::isfinite(v)) Fail(where, param, "has a value that is not finite");
  for (size_t j = 1; j < t.u2.size(); ++j)
    if (!(t.u2[j] > t.u2[j - 1])) Fail(where, param, "the u2 axis (row 0) must be strictly increasing");
  for (size_t i = 1; i < t.u1.size(); ++i)
    if (!(t.u1[i] > t.u1[i - 1])) Fail(where, param, "the u1 axis (column 0) must be strictly increasing");
  t.extrapolate = extrapolate;
  const int id = where.sym().AddTable2D(std::move(t));
  return sym::Table2DLookup(where.sym(), id, u1, u2);
}

}  // namespace signal

namespace {

using model::Component;
using model::ComponentContext;
using model::Domain;
using sym::Expr;

constexpr std::string_view kExtrapolationDoc =
    "beyond the ends: \"HoldLastPoint\"/\"hold\" (default) or \"LastTwoPoints\"/\"linear\"";

class Table1D final : public Component {
 public:
  static constexpr std::string_view kType = "signal.Table1D";
  static constexpr std::string_view kDoc =
      "Output y = table(u) by linear interpolation. Structural 'table': rows [u, y] with u non-decreasing (a "
      "repeated u is a jump); 'extrapolation': \"HoldLastPoint\" (default, MODELS.md: clamped at the ends) or "
      "\"LastTwoPoints\".";
  static constexpr std::string_view kEquations = "y = table(u)";
  static constexpr std::string_view kSource =
      "Modelica.Blocks.Tables.CombiTable1Ds (table, extrapolation; one output column); MODELS.md part C (Table1D)";
  explicit Table1D(ComponentContext& ctx) : Component(ctx) {
    const model::Table rows = GetTable("table", {{0.0, 0.0}, {1.0, 1.0}}, "rows [u, y], u non-decreasing");
    const bool extrapolate = signal::ParseExtrapolation(
        context(), "extrapolation", GetString("extrapolation", "HoldLastPoint", std::string(kExtrapolationDoc)));
    const auto& u = DeclarePort("u", Domain::kRealInput);
    const auto& y = DeclarePort("y", Domain::kRealOutput);
    AddEquation(y.across == signal::Curve(context(), "table", rows, extrapolate, u.across));
  }
};

class Table2D final : public Component {
 public:
  static constexpr std::string_view kType = "signal.Table2D";
  static constexpr std::string_view kDoc =
      "Output y = table(u1, u2) by bilinear interpolation. Structural 'table' in the CombiTable2D layout: first "
      "row [0, u2_1, u2_2, ...], then rows [u1_i, y(u1_i, u2_1), y(u1_i, u2_2), ...]; 'extrapolation' as Table1D.";
  static constexpr std::string_view kEquations = "y = table(u1, u2)";
  static constexpr std::string_view kSource =
      "Modelica.Blocks.Tables.CombiTable2Ds (table layout, extrapolation); MODELS.md part C (Table2D)";
  explicit Table2D(ComponentContext& ctx) : Component(ctx) {
    const model::Table table = GetTable("table", {{0.0, 0.0, 1.0}, {0.0, 0.0, 0.0}, {1.0, 0.0, 1.0}},
                                        "CombiTable2D layout: [[0, u2...], [u1_1, y...], ...]");
    const bool extrapolate = signal::ParseExtrapolation(
        context(), "extrapolation", GetString("extrapolation", "HoldLastPoint", std::string(kExtrapolationDoc)));
    const auto& u1 = DeclarePort("u1", Domain::kRealInput);
    const auto& u2 = DeclarePort("u2", Domain::kRealInput);
    const auto& y = DeclarePort("y", Domain::kRealOutput);
    AddEquation(y.across == signal::Map(context(), "table", table, extrapolate, u1.across, u2.across));
  }
};

class TimeTable final : public Component {
 public:
  static constexpr std::string_view kType = "signal.TimeTable";
  static constexpr std::string_view kDoc =
      "Output a signal from a table of [time, y] rows, linearly interpolated; a repeated time is a jump (an "
      "event). Structural 'table' and 'extrapolation' as Table1D.";
  static constexpr std::string_view kEquations =
      "y = offset + (if time < startTime then table(0) else table((time - startTime)/timeScale))";
  static constexpr std::string_view kSource = "Modelica.Blocks.Sources.TimeTable (table, offset, startTime, timeScale)";
  explicit TimeTable(ComponentContext& ctx) : Component(ctx) {
    const model::Table rows = GetTable("table", {{0.0, 0.0}, {1.0, 1.0}}, "rows [time, y], time non-decreasing");
    const bool extrapolate = signal::ParseExtrapolation(
        context(), "extrapolation", GetString("extrapolation", "HoldLastPoint", std::string(kExtrapolationDoc)));
    const Expr offset = DeclareParameter("offset", 0.0, "1", "offset of output signal");
    const Expr start = DeclareParameter("startTime", 0.0, "s", "output = offset + table(0) for time < startTime");
    const Expr scale = DeclareParameter("timeScale", 1.0, "s", "time scale of the first table column",
                                        model::Positive());
    const auto& y = DeclarePort("y", Domain::kRealOutput);
    const Expr t = (time() - start) / scale;
    AddEquation(y.across ==
                offset + signal::Curve(context(), "table", rows, extrapolate, sym::IfThenElse(time() < start, 0.0, t)));
  }
};

}  // namespace

void RegisterSignalTables(model::Registry& r) {
  r.Add<Table1D>();
  r.Add<Table2D>();
  r.Add<TimeTable>();
}

}  // namespace netdae::components
