// tests/unit/components/hydraulic_library_test.cc: library-wide checks of the hydraulic family:
// every issue-6 component registered, documented, balanced, with unit-checked parameters whose
// out-of-range values are load errors naming the parameter; structural parameters checked.
#include "tests/unit/components/hydraulic_test_util.h"

namespace netdae::hydtest {
namespace {

TEST(HydraulicLibrary, TheIssueSixHydraulicComponentsAreRegistered) {
  for (const char* type :
       {"hydraulic.Tank", "hydraulic.PressureSource", "hydraulic.FlowSource", "hydraulic.ControlVolume",
        "hydraulic.Line", "hydraulic.Orifice", "hydraulic.VariableOrifice", "hydraulic.CheckValve",
        "hydraulic.ReliefValve", "hydraulic.Accumulator", "hydraulic.FixedDisplacementPump",
        "hydraulic.VariableDisplacementPump", "hydraulic.HydraulicMotor", "hydraulic.DoubleActingCylinder",
        "hydraulic.Servovalve", "hydraulic.LoadSensingPump", "hydraulic.PressureSensor",
        "hydraulic.RelativePressureSensor", "hydraulic.FlowSensor"})
    EXPECT_NE(Library().Find(type), nullptr) << type;
}

TEST(HydraulicLibrary, EveryComponentIsDocumentedWithParseableUnits) { EXPECT_GE(ExpectDocumented("hydraulic."), 19); }

TEST(HydraulicLibrary, EveryComponentIsBalanced) {
  for (const std::string& type : Library().Names())
    if (type.rfind("hydraulic.", 0) == 0) ExpectBalanced(type);
  ExpectBalanced("hydraulic.PressureSource", {{"use_p_in", true}});
  ExpectBalanced("hydraulic.FlowSource", {{"use_q_in", true}});
  ExpectBalanced("hydraulic.Line", {{"n", 7.0}});
  ExpectBalanced("hydraulic.Servovalve", {{"signal_only", true}});
  ExpectBalanced("hydraulic.LoadSensingPump", {{"nLS", 3.0}});
}

TEST(HydraulicLibrary, OutOfRangeParametersAreLoadErrorsNamingTheParameter) {
  EXPECT_EQ(RangeError("hydraulic.ControlVolume", "V", 1e-3), "");
  EXPECT_NE(RangeError("hydraulic.ControlVolume", "V", -1e-3).find("'V'"), std::string::npos);
  EXPECT_NE(RangeError("hydraulic.Orifice", "rho", 0.0).find("'rho'"), std::string::npos);
  EXPECT_NE(RangeError("hydraulic.Accumulator", "kappa", 2.0).find("'kappa'"), std::string::npos);
  EXPECT_NE(RangeError("hydraulic.DoubleActingCylinder", "A_A", 0.0).find("'A_A'"), std::string::npos);
  EXPECT_NE(RangeError("hydraulic.CheckValve", "p_band", -1.0).find("'p_band'"), std::string::npos);
}

TEST(HydraulicLibrary, StructuralParametersAreChecked) {
  sym::Context ctx;
  auto make = [&](const std::string& type, std::map<std::string, model::StructuralValue> s) {
    model::ComponentContext cc(ctx, "c", type, std::move(s));
    return Library().Create(type, cc);
  };
  try {
    make("hydraulic.Line", {{"n", 0.0}});
    ADD_FAILURE() << "n = 0 accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'n'"), std::string::npos) << e.what();
    EXPECT_NE(e.where().pointer.find("/params/n"), std::string::npos);
  }
  EXPECT_THROW(make("hydraulic.Line", {{"n", 2.5}}), Error);
  EXPECT_THROW(make("hydraulic.LoadSensingPump", {{"nLS", 0.0}}), Error);
  const auto line = make("hydraulic.Line", {{"n", 3.0}});
  EXPECT_TRUE(line->VariableExpr("p3").has_value());
  EXPECT_TRUE(line->VariableExpr("q3").has_value());
  EXPECT_FALSE(line->VariableExpr("p4").has_value());
  const auto ls = make("hydraulic.LoadSensingPump", {{"nLS", 2.0}});
  EXPECT_NE(ls->FindPort("port_LS2"), nullptr);
}

}  // namespace
}  // namespace netdae::hydtest
