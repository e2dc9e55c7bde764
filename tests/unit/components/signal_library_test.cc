// tests/unit/components/signal_library_test.cc: library-wide checks of the signal family: the
// issue-6 blocks registered with MSL names, documented, balanced, unit-checked parameters, and the
// structural choices (initType, controllerType, coefficient vectors) checked at load.
#include "tests/unit/components/hydraulic_test_util.h"

namespace netdae::hydtest {
namespace {

TEST(SignalLibrary, TheIssueSixSignalBlocksAreRegistered) {
  for (const char* type :
       {"signal.Constant", "signal.Step", "signal.Ramp", "signal.Sine", "signal.Pulse", "signal.TimeTable",
        "signal.Table1D", "signal.Table2D", "signal.Gain", "signal.Add", "signal.Sum", "signal.Product",
        "signal.Division", "signal.Integrator", "signal.LimIntegrator", "signal.Derivative", "signal.FirstOrder",
        "signal.SecondOrder", "signal.TransferFunction", "signal.PID", "signal.StateFeedback", "signal.Limiter",
        "signal.RateLimiter", "signal.SlewRateLimiter", "signal.DeadZone", "signal.Switch",
        "signal.GreaterThreshold", "signal.LessThreshold", "signal.GreaterEqualThreshold",
        "signal.LessEqualThreshold", "signal.Greater", "signal.Less", "signal.GreaterEqual", "signal.LessEqual",
        "signal.Hysteresis", "signal.And", "signal.Or", "signal.Not", "signal.Sampler", "signal.ZeroOrderHold",
        "signal.UnitDelay", "signal.Timer", "signal.Sequencer"})
    EXPECT_NE(Library().Find(type), nullptr) << type;
}

TEST(SignalLibrary, EveryBlockIsDocumentedWithParseableUnits) { EXPECT_GE(ExpectDocumented("signal."), 43); }

TEST(SignalLibrary, EveryBlockIsBalanced) {
  for (const std::string& type : Library().Names())
    if (type.rfind("signal.", 0) == 0) ExpectBalanced(type);
  ExpectBalanced("signal.Sum", {{"nin", 5.0}});
  ExpectBalanced("signal.TransferFunction", {{"b", std::vector<double>{1, 2, 3}}, {"a", std::vector<double>{1, 4, 5, 6}}});
  ExpectBalanced("signal.TransferFunction", {{"b", std::vector<double>{2}}, {"a", std::vector<double>{4}}});
  for (const char* type : {"P", "PI", "PD", "PID"}) ExpectBalanced("signal.PID", {{"controllerType", std::string(type)}});
  ExpectBalanced("signal.StateFeedback", {{"use_schedule", false}, {"use_feedforward", false}});
  ExpectBalanced("signal.Sequencer", {{"table", model::Table{{1, 2, 3}, {4, 5, 6}}}, {"ntrack", 2.0},
                                      {"ramp_to", model::Table{{1, 2, 3}, {4, 5, 6}}},
                                      {"ramp_time", std::vector<double>{1, 2}}});
}

TEST(SignalLibrary, StructuralChoicesAreCheckedAtLoad) {
  sym::Context ctx;
  auto make = [&](const std::string& type, std::map<std::string, model::StructuralValue> s) {
    model::ComponentContext cc(ctx, "b", type, std::move(s));
    return Library().Create(type, cc);
  };
  try {
    make("signal.FirstOrder", {{"initType", std::string("Initial")}});
    ADD_FAILURE() << "bad initType accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'initType'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(make("signal.PID", {{"controllerType", std::string("PIDD")}}), Error);
  EXPECT_THROW(make("signal.TransferFunction", {{"a", std::vector<double>{0, 1}}}), Error);
  EXPECT_THROW(make("signal.TransferFunction", {{"b", std::vector<double>{1, 2, 3}}, {"a", std::vector<double>{1, 1}}}),
               Error);
  EXPECT_THROW(make("signal.TransferFunction", {{"x_start", std::vector<double>{1, 2}}}), Error);
  EXPECT_EQ(make("signal.PID", {{"controllerType", std::string("PI")}})->VariableExpr("xd"), std::nullopt);
}

TEST(SignalLibrary, OutOfRangeParametersAreLoadErrorsNamingTheParameter) {
  EXPECT_EQ(RangeError("signal.FirstOrder", "T", 0.5), "");
  EXPECT_NE(RangeError("signal.FirstOrder", "T", 0.0).find("'T'"), std::string::npos);
  EXPECT_NE(RangeError("signal.Pulse", "width", 150.0).find("'width'"), std::string::npos);
  EXPECT_NE(RangeError("signal.Sampler", "samplePeriod", -0.1).find("'samplePeriod'"), std::string::npos);
  EXPECT_NE(RangeError("signal.PID", "Ti", 0.0).find("'Ti'"), std::string::npos);
}

}  // namespace
}  // namespace netdae::hydtest
