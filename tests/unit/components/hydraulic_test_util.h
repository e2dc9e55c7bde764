// tests/unit/components/hydraulic_test_util.h: helpers shared by the hydraulic and signal component
// tests: running a small model through the whole pipeline, reading columns at times, measuring
// periods, and the library-wide metadata checks.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "components/register_all.h"
#include "core/flatten/parameters.h"
#include "core/model/component.h"
#include "core/units/units.h"
#include "tests/integration/pipeline_util.h"

namespace netdae::hydtest {

using testing::Options;
using testing::Pipeline;

/// The whole component library, built once per test binary.
inline const model::Registry& Library() {
  static const model::Registry lib = components::MakeLibrary();
  return lib;
}

/// Builds and runs `p`, recording `outputs`; fails the test (and returns an empty sink) on error.
inline run::MemorySink RunModel(Pipeline& p, const std::vector<std::string>& outputs, const run::RunOptions& o,
                                run::RunResult* result = nullptr) {
  run::MemorySink sink;
  try {
    p.Build(outputs);
    const run::RunResult r = p.Run(o, sink);
    if (result) *result = r;
    EXPECT_TRUE(r.ok) << r.message;
  } catch (const Error& e) {
    ADD_FAILURE() << "pipeline error: " << e.what();
  }
  return sink;
}

/// The value of column `name` at the output time nearest `t`.
inline double At(const run::MemorySink& sink, const std::string& name, double t) {
  const auto& ts = sink.times();
  if (ts.empty()) return NAN;
  size_t best = 0;
  for (size_t i = 1; i < ts.size(); ++i)
    if (std::fabs(ts[i] - t) < std::fabs(ts[best] - t)) best = i;
  return sink.Column(name)[best];
}

/// Times where x crosses `level` upwards, by linear interpolation.
inline std::vector<double> RisingCrossings(const std::vector<double>& t, const std::vector<double>& x,
                                           double level = 0.0) {
  std::vector<double> z;
  for (size_t i = 1; i < x.size(); ++i)
    if (x[i - 1] < level && x[i] >= level)
      z.push_back(t[i - 1] + (t[i] - t[i - 1]) * (level - x[i - 1]) / (x[i] - x[i - 1]));
  return z;
}

/// Mean period between rising crossings of `level` (NaN with fewer than two).
inline double Period(const std::vector<double>& t, const std::vector<double>& x, double level = 0.0) {
  const auto z = RisingCrossings(t, x, level);
  if (z.size() < 2) return NAN;
  return (z.back() - z.front()) / static_cast<double>(z.size() - 1);
}

/// Modelica's balance rule for a component: equations = variables - flows - inputs, where the
/// discrete variables (set by when-clauses, not equations) are left out.
inline void ExpectBalanced(const std::string& type, std::map<std::string, model::StructuralValue> structural = {}) {
  sym::Context ctx;
  model::ComponentContext cc(ctx, "c", type, std::move(structural));
  const auto comp = Library().Create(type, cc);
  int variables = 0, flows = 0, inputs = 0;
  for (const auto& v : comp->variable_specs())
    if (!v.options.discrete) ++variables;
  for (const auto& p : comp->port_specs()) {
    if (model::IsPhysical(p.domain)) ++flows;
    if (model::IsInput(p.domain)) ++inputs;
  }
  const int equations = static_cast<int>(comp->equations().size());
  EXPECT_EQ(equations, variables - flows - inputs)
      << type << ": " << equations << " equations, " << variables << " continuous variables, " << flows
      << " flows, " << inputs << " inputs";
}

/// Every component of `family` ("hydraulic.") is documented, its parameters have a unit UDUNITS
/// parses, a description and a default inside their range, and its variables are described; returns
/// how many components were checked.
inline int ExpectDocumented(const std::string& family) {
  static const std::shared_ptr<const units::UnitSystem> units = units::UnitSystem::Load();
  int n = 0;
  for (const auto& [name, t] : Library().types()) {
    if (name.rfind(family, 0) != 0) continue;
    ++n;
    EXPECT_FALSE(t.doc.empty()) << name;
    EXPECT_FALSE(t.equations.empty()) << name;
    EXPECT_FALSE(t.source.empty()) << name;
    sym::Context ctx;
    model::ComponentContext cc(ctx, "c", name);
    const auto comp = t.factory(cc);
    for (const auto& p : comp->parameter_specs()) {
      EXPECT_FALSE(p.unit.empty()) << name << "." << p.name;
      EXPECT_NO_THROW(units->SIUnit(p.unit)) << name << "." << p.name << " [" << p.unit << "]";
      EXPECT_FALSE(p.description.empty()) << name << "." << p.name;
      EXPECT_TRUE(p.range.Contains(p.default_value))
          << name << "." << p.name << " = " << p.default_value << " outside " << p.range.Describe();
    }
    for (const auto& v : comp->variable_specs()) {
      EXPECT_FALSE(v.description.empty()) << name << "." << v.name;
      if (!v.unit.empty()) {
        EXPECT_NO_THROW(units->SIUnit(v.unit)) << name << "." << v.name << " [" << v.unit << "]";
      }
    }
  }
  return n;
}

/// Flattens a model with `type` as "c" and parameter `param` set to `value`; returns the range
/// check's error message (empty if the value passes).
inline std::string RangeError(const std::string& type, const std::string& param, double value,
                              std::map<std::string, model::StructuralValue> structural = {}) {
  auto ctx = std::make_shared<sym::Context>();
  model::ComponentContext rc(*ctx, "", "model");
  testing::RootModel root(rc);
  const model::Component& c = root.AddChild(Library(), "c", type, std::move(structural));
  // Inputs must be driven for the model to flatten.
  for (const auto& port : c.port_specs()) {
    if (!model::IsInput(port.domain)) continue;
    root.AddChild(Library(), "src_" + port.name, "signal.Constant");
    root.Connect({"src_" + port.name + ".y", "c." + port.name});
  }
  flatten::Overrides ov;
  ov.parameters["c." + param] = {sym::Expr(value), {}};
  const flatten::FlatSystem flat = flatten::Flatten(ctx, root, ov);
  try {
    flatten::CheckParameterRanges(flat, flatten::EvaluateParameters(flat));
  } catch (const Error& e) {
    return e.message();
  }
  return "";
}

}  // namespace netdae::hydtest
