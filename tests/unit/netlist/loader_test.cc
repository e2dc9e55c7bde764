// tests/unit/netlist/loader_test.cc: good netlists load with the right counts, SI values, start
// values, subsystems (reused, nested, included), Equations components, initial equations, the
// experiment, outputs, warnings and --set overrides.
#include <cmath>
#include <filesystem>
#include <numbers>

#include "core/flatten/parameters.h"
#include "core/netlist/netlist.h"
#include "tests/unit/netlist/netlist_test_util.h"

namespace netdae::netlist {
namespace {

using testing::Fixture;
using testing::Library;
using testing::LoadError;
using testing::LoadText;
using testing::Units;

constexpr double kRpm = 2 * std::numbers::pi / 60;
constexpr double kLbfInS2 = 4.4482216152605 * 0.0254;  // 1 lbf*in*s^2 in kg*m^2

double Param(const LoadedModel& m, const std::string& name) {
  const int i = m.flat.FindParameter(name);
  EXPECT_GE(i, 0) << name;
  return i < 0 ? NAN : m.parameter_values[i];
}

const flatten::FlatVariable& Var(const LoadedModel& m, const std::string& name) {
  const int i = m.flat.FindVariable(name);
  EXPECT_GE(i, 0) << name;
  return m.flat.variables.at(i < 0 ? 0 : i);
}

TEST(NetlistLoader, FlywheelConvertsUnitsAndAppliesStarts) {
  const LoadedModel m = LoadModel(Fixture("good/flywheel.json"), Library(), Units());
  EXPECT_EQ(m.name, "flywheel");
  EXPECT_EQ(m.flat.num_components, 5);
  EXPECT_EQ(m.flat.variables.size(), m.flat.equations.size());
  EXPECT_NEAR(Param(m, "J_fw"), 3.24 * kLbfInS2, 1e-12);
  EXPECT_NEAR(Param(m, "fw.J"), 3.24 * kLbfInS2, 1e-12);
  EXPECT_NEAR(Param(m, "load.J"), 3.24 * kLbfInS2 / 2, 1e-12);
  EXPECT_DOUBLE_EQ(Param(m, "shaft.c"), 1.2e4);
  EXPECT_DOUBLE_EQ(Param(m, "damper.d"), 0.37);
  EXPECT_NEAR(Param(m, "w0"), 1800 * kRpm, 1e-12);
  // Model parameters carry their SI unit.
  EXPECT_EQ(m.flat.parameters[m.flat.FindParameter("J_fw")].unit, Units().SIUnit("kg*m^2"));

  const auto& fw_w = Var(m, "fw.w");
  EXPECT_TRUE(fw_w.has_start);
  EXPECT_TRUE(fw_w.fixed);
  EXPECT_NEAR(fw_w.start, 1800 * kRpm, 1e-12);
  ASSERT_NE(fw_w.start_where, nullptr);
  EXPECT_EQ(fw_w.start_where->pointer, "/components/fw/start/w");
  EXPECT_EQ(fw_w.start_where->line, 12);
  const auto& load_w = Var(m, "load.w");
  EXPECT_TRUE(load_w.has_start);
  EXPECT_FALSE(load_w.fixed);
  EXPECT_NEAR(load_w.start, 1800 * kRpm, 1e-12);

  ASSERT_EQ(m.flat.initial_equations.size(), 2u);
  EXPECT_EQ(m.flat.initial_equations[0].origin.type, "initial");
  EXPECT_EQ(m.flat.initial_equations[0].origin.text, "load.phi = 0");
  EXPECT_EQ(m.flat.initial_equations[1].origin.text, "der(load.w) = 0 rad/s^2");
  EXPECT_EQ(sym::ToString(m.flat.initial_equations[1].eq), "der(load.w) = 0");

  EXPECT_TRUE(m.experiment.has_stop);
  EXPECT_DOUBLE_EQ(m.experiment.stop, 2.0);
  EXPECT_DOUBLE_EQ(m.experiment.interval, 1e-3);
  EXPECT_DOUBLE_EQ(m.experiment.rtol, 1e-7);
  EXPECT_DOUBLE_EQ(m.experiment.atol, 1e-9);
  EXPECT_DOUBLE_EQ(m.experiment.max_step, 0.01);
  EXPECT_FALSE(m.experiment.has_times);
  EXPECT_EQ(m.outputs, (std::vector<std::string>{"fw.w", "load.w", "shaft.tau"}));

  // w0 is set and never read; fw.flange_a and load.flange_b are open.
  std::string all;
  for (const auto& w : m.warnings) all += w + "\n";
  ASSERT_EQ(m.warnings.size(), 3u) << all;
  EXPECT_EQ(m.warnings[0], "unconnected physical port 'fw.flange_a' (zero tau assumed)");
  EXPECT_EQ(m.warnings[1], "unconnected physical port 'load.flange_b' (zero tau assumed)");
  EXPECT_EQ(m.warnings[2],
            Fixture("good/flywheel.json") + ":9:11: /parameters/w0: parameter 'w0' is set but never used");
}

TEST(NetlistLoader, SubsystemReusedThreeTimesAndNested) {
  const LoadedModel m = LoadModel(Fixture("good/three_stages.json"), Library(), Units());
  // 3 stages + a pair (2 stages and a damped link) + ground: 3*2 + (2*2 + 1) + 1 leaf components.
  EXPECT_EQ(m.flat.num_components, 12);
  EXPECT_EQ(m.flat.variables.size(), m.flat.equations.size());
  EXPECT_DOUBLE_EQ(Param(m, "leg1.J"), 0.5);
  EXPECT_DOUBLE_EQ(Param(m, "leg1.J.J"), 0.5);
  EXPECT_DOUBLE_EQ(Param(m, "leg2.J.J"), 0.4);
  EXPECT_NEAR(Param(m, "leg3.J.J"), 0.6, 1e-15);
  EXPECT_DOUBLE_EQ(Param(m, "leg3.k.c"), 5000);
  EXPECT_DOUBLE_EQ(Param(m, "leg2.k.c"), 1e4);
  EXPECT_DOUBLE_EQ(Param(m, "pair.J"), 0.2);
  EXPECT_DOUBLE_EQ(Param(m, "pair.s1.J.J"), 0.2);
  EXPECT_DOUBLE_EQ(Param(m, "pair.s2.J.J"), 0.4);
  EXPECT_DOUBLE_EQ(Param(m, "pair.s2.k.c"), 2e4);
  EXPECT_DOUBLE_EQ(Param(m, "pair.d.damper.d"), 10);
  EXPECT_EQ(m.flat.parameters[m.flat.FindParameter("leg3.c")].component, "leg3");
  EXPECT_NEAR(Var(m, "leg3.J.w").start, 100 * kRpm, 1e-12);
  EXPECT_TRUE(Var(m, "leg3.J.w").fixed);
  EXPECT_EQ(m.outputs, (std::vector<std::string>{"leg3.J.w", "pair.s2.J.w"}));
  // J_half is never used: one warning for the definition, not one per instance.
  std::vector<std::string> unused;
  for (const auto& w : m.warnings)
    if (w.find("never used") != std::string::npos) unused.push_back(w);
  ASSERT_EQ(unused.size(), 1u);
  EXPECT_EQ(unused[0], std::filesystem::path(Fixture("lib/stages.json")).lexically_normal().string() +
                           ":9:71: /subsystems/Stage/parameters/J_half: parameter 'J_half' of 'leg1' (Stage) is set "
                           "but never used");
}

TEST(NetlistLoader, EquationsComponentAndInitialEquations) {
  const LoadedModel m = LoadModel(Fixture("good/custom_drag.json"), Library(), Units());
  EXPECT_EQ(m.flat.variables.size(), m.flat.equations.size());
  EXPECT_DOUBLE_EQ(Param(m, "drag.c"), 0.01);
  EXPECT_DOUBLE_EQ(Param(m, "source.f"), 2);
  EXPECT_GE(m.flat.FindVariable("drag.flange.phi"), 0);
  EXPECT_GE(m.flat.FindVariable("drag.P"), 0);
  EXPECT_EQ(Var(m, "drag.P").unit, "W");
  EXPECT_FALSE(Var(m, "drag.w").fixed);
  EXPECT_TRUE(Var(m, "drag.w").has_start);
  int drag_equations = 0;
  for (const auto& e : m.flat.equations) {
    if (e.origin.component != "drag") continue;
    if (drag_equations == 1) {
      EXPECT_EQ(e.origin.text, "flange.tau = k*c*w*abs(w)");
    }
    EXPECT_EQ(e.origin.type, "Equations");
    ++drag_equations;
  }
  EXPECT_EQ(drag_equations, 3);
  ASSERT_EQ(m.flat.initial_equations.size(), 1u);
  EXPECT_EQ(m.flat.initial_equations[0].origin.text, "J1.phi = 0");
  EXPECT_EQ(m.experiment.times, (std::vector<double>{0, 0.1, 1, 10}));
  EXPECT_TRUE(m.experiment.has_times);
  EXPECT_FALSE(m.has_outputs);
}

TEST(NetlistLoader, StructuralValuesReachTheComponent) {
  const LoadedModel m = LoadModel(Fixture("good/signals.json"), Library(), Units());
  // exact = true: the speed source has no filter state, so no speed.a variable.
  EXPECT_LT(m.flat.FindVariable("speed.a"), 0);
  EXPECT_DOUBLE_EQ(Param(m, "ref.f"), 0.5);
  EXPECT_EQ(m.flat.variables.size(), m.flat.equations.size());
}

TEST(NetlistLoader, SetOverridesComponentAndModelParameters) {
  LoadOptions o;
  o.sets = {{"fw.J", "0.74"}, {"J_fw", "6.48 lbf*in*s^2"}, {"shaft.c", "2*k_shaft"}};
  const LoadedModel m = LoadModel(Fixture("good/flywheel.json"), Library(), Units(), o);
  EXPECT_DOUBLE_EQ(Param(m, "fw.J"), 0.74);
  EXPECT_NEAR(Param(m, "J_fw"), 6.48 * kLbfInS2, 1e-12);
  EXPECT_NEAR(Param(m, "load.J"), 6.48 * kLbfInS2 / 2, 1e-12);
  EXPECT_DOUBLE_EQ(Param(m, "shaft.c"), 2.4e4);
  EXPECT_EQ(m.flat.parameters[m.flat.FindParameter("fw.J")].where.file, "--set fw.J=0.74");
}

TEST(NetlistLoader, SetReachesSubsystemInstancesAndStructuralValues) {
  LoadOptions o;
  o.sets = {{"leg2.J", "1.5"}, {"pair.s1.k.c", "7 kN*m/rad"}};
  const LoadedModel m = LoadModel(Fixture("good/three_stages.json"), Library(), Units(), o);
  EXPECT_DOUBLE_EQ(Param(m, "leg2.J.J"), 1.5);
  EXPECT_DOUBLE_EQ(Param(m, "pair.s1.k.c"), 7000);

  LoadOptions s;
  s.sets = {{"speed.exact", "false"}};
  const LoadedModel m2 = LoadModel(Fixture("good/signals.json"), Library(), Units(), s);
  EXPECT_GE(m2.flat.FindVariable("speed.a"), 0);
}

TEST(NetlistLoader, SetArgumentSplitsAtTheFirstEquals) {
  EXPECT_EQ(ParseSetArgument("J_fw=6.48 lbf*in*s^2"), (std::pair<std::string, std::string>{"J_fw", "6.48 lbf*in*s^2"}));
  EXPECT_EQ(ParseSetArgument("a.b=c=d"), (std::pair<std::string, std::string>{"a.b", "c=d"}));
  try {
    ParseSetArgument("fw.J");
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "--set expects PATH=VALUE, got 'fw.J'");
  }
}

TEST(NetlistLoader, MinimalNetlistHasDefaults) {
  const LoadedModel m = LoadText(R"({"netdae": 1, "components": {"J": {"type": "rotational.Inertia"}}})");
  EXPECT_EQ(m.flat.num_components, 1);
  EXPECT_DOUBLE_EQ(m.experiment.start, 0);
  EXPECT_DOUBLE_EQ(m.experiment.stop, 1);
  EXPECT_DOUBLE_EQ(m.experiment.interval, 0);
  EXPECT_DOUBLE_EQ(m.experiment.rtol, 1e-6);
  EXPECT_FALSE(m.experiment.has_stop);
  EXPECT_TRUE(m.outputs.empty());
  EXPECT_DOUBLE_EQ(Param(m, "J.J"), 1.0);
}

TEST(NetlistLoader, ParameterExpressionsAndUnitsInExpressions) {
  const LoadedModel m = LoadText(R"({
    "netdae": 1,
    "parameters": {"W": "600 N*m", "n": 6, "T": "W/n", "w": "sqrt(4)*pi"},
    "components": {"t": {"type": "rotational.ConstantTorque", "params": {"tau_constant": "T"}},
                   "c": {"type": "rotational.ConstantSpeed", "params": {"w_fixed": "w + 1"}}}
  })");
  EXPECT_DOUBLE_EQ(Param(m, "t.tau_constant"), 100);
  EXPECT_DOUBLE_EQ(Param(m, "c.w_fixed"), 2 * std::numbers::pi + 1);
}

TEST(NetlistLoader, EveryExampleUnderGoodLoads) {
  int n = 0;
  for (const auto& entry : std::filesystem::directory_iterator(Fixture("good"))) {
    if (entry.path().extension() != ".json") continue;
    SCOPED_TRACE(entry.path().string());
    EXPECT_NO_THROW(LoadModel(entry.path().string(), Library(), Units()));
    ++n;
  }
  EXPECT_GE(n, 4);
}

TEST(NetlistLoader, DocumentationExamplesLoad) {
  // Every ```json block in docs/netlist.md that starts with {"netdae" is a complete netlist.
  const std::string doc = ReadTextFile(std::string(NETDAE_SOURCE_DIR) + "/docs/netlist.md", "doc");
  int n = 0;
  for (size_t at = doc.find("```json\n"); at != std::string::npos; at = doc.find("```json\n", at + 1)) {
    const size_t begin = at + 8, end = doc.find("```", begin);
    const std::string block = doc.substr(begin, end - begin);
    if (block.rfind("{\n  \"netdae\"", 0) != 0) continue;
    SCOPED_TRACE(block);
    EXPECT_NO_THROW(LoadText(block, Fixture("good/doc_example.json")));
    ++n;
  }
  EXPECT_GE(n, 3);
}

// A parameter read only by a sample clock (samplePeriod, startTime) is used: no warning.
TEST(NetlistLoader, ParametersOfSampleClocksAreUsed) {
  const LoadedModel m = LoadModel(Fixture("good/sampled_period.json"), Library(), Units());
  std::string all;
  for (const auto& w : m.warnings) all += w + "\n";
  EXPECT_TRUE(m.warnings.empty()) << all;
}

}  // namespace
}  // namespace netdae::netlist
