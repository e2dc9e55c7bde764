// components/powertrain/maps.cc: validation of curve and map tables for powertrain components.
#include "components/powertrain/maps.h"

#include <cmath>

#include "core/base/error.h"

namespace netdae::components::mechanics {

namespace {

[[noreturn]] void Bad(const model::ComponentContext& c, const std::string& name, const std::string& what) {
  Location w = c.where();
  w.pointer += "/params/" + name;
  throw Error("parameter '" + name + "' of '" + c.instance() + "' (" + c.type() + "): " + what, w);
}

void CheckIncreasing(const model::ComponentContext& c, const std::string& name, const std::vector<double>& x,
                     const std::string& axis) {
  for (size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i])) Bad(c, name, axis + " value " + std::to_string(i + 1) + " is not a finite number");
    if (i > 0 && !(x[i] > x[i - 1]))
      Bad(c, name,
          axis + " must be strictly increasing (value " + std::to_string(i + 1) + " is not above the one before)");
  }
}

}  // namespace

int AddCurve(const model::ComponentContext& where, const std::string& name, const model::Table& rows) {
  if (rows.size() < 2) Bad(where, name, "needs at least two rows [x, y]");
  sym::Context::Table1D t;
  for (size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].size() != 2)
      Bad(where, name, "row " + std::to_string(i + 1) + " has " + std::to_string(rows[i].size()) +
                           " values, expected 2 ([x, y])");
    if (!std::isfinite(rows[i][1])) Bad(where, name, "row " + std::to_string(i + 1) + " has a non-finite y");
    t.x.push_back(rows[i][0]);
    t.y.push_back(rows[i][1]);
  }
  CheckIncreasing(where, name, t.x, "the first column");
  return where.sym().AddTable1D(std::move(t));
}

int AddMap(const model::ComponentContext& where, const std::string& name, const model::Table& table) {
  if (table.size() < 3 || table[0].size() < 3)
    Bad(where, name, "needs a header row [0, u2...] and at least two rows [u1, z...], with at least two u2 values");
  sym::Context::Table2D t;
  t.u2.assign(table[0].begin() + 1, table[0].end());
  for (size_t i = 1; i < table.size(); ++i) {
    if (table[i].size() != table[0].size())
      Bad(where, name, "row " + std::to_string(i + 1) + " has " + std::to_string(table[i].size()) +
                           " values, expected " + std::to_string(table[0].size()) + " like the header row");
    t.u1.push_back(table[i][0]);
    for (size_t j = 1; j < table[i].size(); ++j) {
      if (!std::isfinite(table[i][j])) Bad(where, name, "row " + std::to_string(i + 1) + " has a non-finite value");
      t.z.push_back(table[i][j]);
    }
  }
  CheckIncreasing(where, name, t.u1, "the first column");
  CheckIncreasing(where, name, t.u2, "the header row");
  return where.sym().AddTable2D(std::move(t));
}

}  // namespace netdae::components::mechanics
