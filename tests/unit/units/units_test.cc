// tests/unit/units/units_test.cc: UnitSystem conversions to SI, aliases, dimension checks, quantity
// parsing, exact error messages, and concurrent use.
#include "core/units/units.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <string>
#include <thread>
#include <vector>

#include "core/base/error.h"

namespace netdae::units {
namespace {

constexpr double kLbf = 4.4482216152605;  // N, exact by definition
constexpr double kInch = 0.0254;          // m, exact by definition
constexpr double kPi = std::numbers::pi;

// Loading the XML once per suite keeps the tests fast; the library itself caches nothing.
class UnitsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { system_ = UnitSystem::Load(); }
  static void TearDownTestSuite() { system_.reset(); }
  static const UnitSystem& units() { return *system_; }

 private:
  static std::shared_ptr<const UnitSystem> system_;
};
std::shared_ptr<const UnitSystem> UnitsTest::system_;

// UDUNITS composes converters, so allow a few ulps rather than demanding bit equality.
void ExpectRel(double actual, double expected, double rel = 1e-14) {
  EXPECT_NEAR(actual, expected, rel * std::abs(expected)) << "expected " << expected;
}

// The netdae::Error message thrown by `fn`, or "" if nothing was thrown.
template <typename Fn>
std::string ErrorMessage(Fn fn) {
  try {
    fn();
  } catch (const Error& e) {
    return e.message();
  }
  return "";
}

using UnitsConversion = UnitsTest;

TEST_F(UnitsConversion, MomentOfInertiaInImperial) {
  ExpectRel(units().ToSI(3.24, "lbf*in*s^2"), 3.24 * kLbf * kInch);
  ExpectRel(units().ToSI(3.24, "lbf*in*s^2"), 0.3660708460494781);
  EXPECT_EQ(units().SIUnit("lbf*in*s^2"), "m2.kg");
}

TEST_F(UnitsConversion, RpmIsRadiansPerSecond) {
  EXPECT_DOUBLE_EQ(units().ToSI(1, "rpm"), 0.10471975511965977);
  EXPECT_DOUBLE_EQ(units().ToSI(1800, "rpm"), 188.49555921538757);
  EXPECT_EQ(units().SIUnit("rpm"), "s-1.rad");
  EXPECT_EQ(units().SIUnit("rad/s"), "s-1.rad");
}

TEST_F(UnitsConversion, Pressure) {
  EXPECT_DOUBLE_EQ(units().ToSI(200, "bar"), 2e7);
  ExpectRel(units().ToSI(1, "psi"), kLbf / (kInch * kInch));
  ExpectRel(units().ToSI(1, "psi"), 6894.757293168361);
  EXPECT_DOUBLE_EQ(units().ToSI(2.5e9, "Pa"), 2.5e9);
  EXPECT_DOUBLE_EQ(units().ToSI(3, "MPa"), 3e6);
  EXPECT_EQ(units().SIUnit("bar"), "m-1.kg.s-2");
}

TEST_F(UnitsConversion, VolumeAndFlow) {
  ExpectRel(units().ToSI(45, "L/min"), 7.5e-4);
  ExpectRel(units().ToSI(45, "l/min"), 7.5e-4);
  ExpectRel(units().ToSI(110, "cm^3"), 1.1e-4);
  ExpectRel(units().ToSI(110, "cm3"), 1.1e-4);
  EXPECT_EQ(units().SIUnit("L/min"), "m3.s-1");
}

TEST_F(UnitsConversion, PowerSpeedTorqueInertia) {
  EXPECT_DOUBLE_EQ(units().ToSI(7.5, "kW"), 7500);
  ExpectRel(units().ToSI(10, "ft/s"), 3.048);
  EXPECT_DOUBLE_EQ(units().ToSI(0.37, "N*m*s^2"), 0.37);
  EXPECT_DOUBLE_EQ(units().ToSI(0.37, "kg*m^2"), 0.37);
  EXPECT_DOUBLE_EQ(units().ToSI(-5, "N*m"), -5);
  EXPECT_DOUBLE_EQ(units().ToSI(-5, "N m"), -5);
  EXPECT_DOUBLE_EQ(units().ToSI(2, "kN*m"), 2000);
}

TEST_F(UnitsConversion, TimeIsSeconds) {
  EXPECT_DOUBLE_EQ(units().ToSI(2, "h"), 7200);
  EXPECT_DOUBLE_EQ(units().ToSI(3, "min"), 180);
  EXPECT_DOUBLE_EQ(units().ToSI(5, "ms"), 5e-3);
}

TEST_F(UnitsConversion, TemperatureOffsets) {
  ExpectRel(units().ToSI(20, "degC"), 293.15);
  ExpectRel(units().ToSI(0, "celsius"), 273.15);
  ExpectRel(units().ToSI(212, "degF"), 373.15, 1e-12);
  EXPECT_DOUBLE_EQ(units().ToSI(300, "K"), 300);
  // A rate has no offset: 1 degC/s is 1 K/s.
  EXPECT_DOUBLE_EQ(units().ToSI(1, "degC/s"), 1);
  EXPECT_EQ(units().SIUnit("degC"), "K");
}

TEST_F(UnitsConversion, DimensionlessAndPercent) {
  EXPECT_DOUBLE_EQ(units().ToSI(45, "percent"), 0.45);
  EXPECT_DOUBLE_EQ(units().ToSI(45, "%"), 0.45);
  EXPECT_DOUBLE_EQ(units().ToSI(7, "1"), 7);
  EXPECT_DOUBLE_EQ(units().ToSI(7, ""), 7);
  EXPECT_EQ(units().SIUnit("percent"), "1");
}

TEST_F(UnitsConversion, WhitespaceAroundUnitIsIgnored) {
  EXPECT_DOUBLE_EQ(units().ToSI(200, "  bar "), 2e7);
}

using UnitsAliases = UnitsTest;

TEST_F(UnitsAliases, CcIsCubicCentimetre) {
  ExpectRel(units().ToSI(110, "cc"), 1.1e-4);
  ExpectRel(units().ToSI(2, "cc/s"), 2e-6);
}

TEST_F(UnitsAliases, AnglesAreRadians) {
  EXPECT_DOUBLE_EQ(units().ToSI(90, "deg"), kPi / 2);
  EXPECT_DOUBLE_EQ(units().ToSI(180, "degree"), kPi);
  EXPECT_DOUBLE_EQ(units().ToSI(1, "rev"), 2 * kPi);
  EXPECT_DOUBLE_EQ(units().ToSI(1, "revolution"), 2 * kPi);
  EXPECT_DOUBLE_EQ(units().ToSI(1800, "rev/min"), 188.49555921538757);
  EXPECT_DOUBLE_EQ(units().ToSI(360, "deg/s"), 2 * kPi);
  EXPECT_DOUBLE_EQ(units().ToSI(1, "rad"), 1);
  // Whole identifiers only: degC keeps its meaning although it starts with "deg".
  ExpectRel(units().ToSI(20, "degC"), 293.15);
}

TEST_F(UnitsAliases, RoadSpeeds) {
  // UDUNITS alone reads kph and mph as kilo- and milli-phot (illuminance).
  ExpectRel(units().ToSI(100, "kph"), 27.77777777777778);
  ExpectRel(units().ToSI(100, "km/h"), 27.77777777777778);
  ExpectRel(units().ToSI(60, "mph"), 26.8224);
  EXPECT_EQ(units().SIUnit("kph"), "m.s-1");
  EXPECT_EQ(units().SIUnit("mph"), "m.s-1");
  // Parenthesized replacement: kph^2 is (km/h)^2.
  ExpectRel(units().ToSI(3.6 * 3.6, "kph^2"), 1.0);
}

TEST_F(UnitsAliases, ForceAndTorque) {
  ExpectRel(units().ToSI(10, "lbf"), 10 * kLbf);
  EXPECT_DOUBLE_EQ(units().ToSI(12, "Nm"), 12);
}

TEST_F(UnitsAliases, GallonIsUsGallonAndGalIsGalileo) {
  ExpectRel(units().ToSI(1, "gallon"), 231 * kInch * kInch * kInch);
  ExpectRel(units().ToSI(2, "gallons"), 2 * 231 * kInch * kInch * kInch);
  ExpectRel(units().ToSI(10, "gallon/min"), 10 * 231 * kInch * kInch * kInch / 60);
  EXPECT_DOUBLE_EQ(units().ToSI(1, "gal"), 0.01);
  EXPECT_EQ(units().SIUnit("gal"), "m.s-2");
}

TEST_F(UnitsAliases, LitreSpellings) {
  EXPECT_DOUBLE_EQ(units().ToSI(1, "L"), 1e-3);
  EXPECT_DOUBLE_EQ(units().ToSI(1, "l"), 1e-3);
  EXPECT_DOUBLE_EQ(units().ToSI(1, "liter"), 1e-3);
}

using UnitsDimension = UnitsTest;

TEST_F(UnitsDimension, Convertible) {
  EXPECT_TRUE(units().Convertible("kW", "W"));
  EXPECT_TRUE(units().Convertible("rpm", "rad/s"));
  EXPECT_TRUE(units().Convertible("bar", "psi"));
  EXPECT_TRUE(units().Convertible("lbf*in*s^2", "kg*m^2"));
  EXPECT_TRUE(units().Convertible("degC", "K"));
  EXPECT_TRUE(units().Convertible("cc", "m^3"));
  EXPECT_TRUE(units().Convertible("percent", "1"));
  // The radian is dimensionless in UDUNITS: acceptable, documented.
  EXPECT_TRUE(units().Convertible("rad/s", "1/s"));
  EXPECT_FALSE(units().Convertible("rpm", "N*m"));
  EXPECT_FALSE(units().Convertible("bar", "m^3"));
  EXPECT_FALSE(units().Convertible("gal", "m^3"));
  EXPECT_FALSE(units().Convertible("kph", "lx"));
}

TEST_F(UnitsDimension, CheckDimensionPassesForMatchingUnits) {
  EXPECT_NO_THROW(units().CheckDimension("kW", "W"));
  EXPECT_NO_THROW(units().CheckDimension("lbf*in*s^2", "kg*m^2"));
  EXPECT_NO_THROW(units().CheckDimension("rpm", "rad/s"));
}

TEST_F(UnitsDimension, CheckDimensionMessage) {
  EXPECT_EQ(ErrorMessage([&] { units().CheckDimension("rpm", "N*m"); }),
            "unit 'rpm' does not match the expected unit 'N*m' (s-1.rad vs m2.kg.s-2)");
  EXPECT_EQ(ErrorMessage([&] { units().CheckDimension("bar", "kg*m^2"); }),
            "unit 'bar' does not match the expected unit 'kg*m^2' (m-1.kg.s-2 vs m2.kg)");
}

TEST_F(UnitsDimension, CheckDimensionExplainsGal) {
  EXPECT_EQ(ErrorMessage([&] { units().CheckDimension("gal/min", "m^3/s"); }),
            "unit 'gal/min' does not match the expected unit 'm^3/s' (m.s-3 vs m3.s-1); 'gal' is "
            "the galileo, an acceleration (a US gallon is 'gallon')");
}

using UnitsErrors = UnitsTest;

TEST_F(UnitsErrors, UnknownUnit) {
  EXPECT_EQ(ErrorMessage([&] { units().ToSI(1, "foo"); }), "unknown unit 'foo'");
  EXPECT_EQ(ErrorMessage([&] { units().ToSI(1, " foo "); }), "unknown unit 'foo'");
  EXPECT_EQ(ErrorMessage([&] { units().Convertible("W", "barr"); }), "unknown unit 'barr'");
  EXPECT_EQ(ErrorMessage([&] { units().CheckDimension("J_fw", "kg*m^2"); }),
            "unknown unit 'J_fw'");
  EXPECT_EQ(ErrorMessage([&] { units().SIUnit("lbm"); }), "unknown unit 'lbm'");
}

TEST_F(UnitsErrors, MalformedUnit) {
  EXPECT_EQ(ErrorMessage([&] { units().ToSI(1, "*W"); }), "malformed unit '*W'");
  EXPECT_EQ(ErrorMessage([&] { units().ToSI(1, "m/"); }), "malformed unit 'm/'");
  // Right after an unknown-unit failure: UDUNITS' stale status must not leak into the message.
  EXPECT_EQ(ErrorMessage([&] { units().ToSI(1, "foo"); }), "unknown unit 'foo'");
  EXPECT_EQ(ErrorMessage([&] { units().ToSI(1, "m^"); }), "malformed unit 'm^'");
  EXPECT_EQ(ErrorMessage([&] { units().ParseQuantity("5 m/"); }), "malformed unit 'm/'");
  EXPECT_EQ(ErrorMessage([&] { units().ToSI(1, std::string("m\0s", 3)); }),
            std::string("malformed unit 'm\0s'", 20));
}

TEST_F(UnitsErrors, TimestampHasNoSiEquivalent) {
  EXPECT_EQ(ErrorMessage([&] { units().ToSI(1, "s since 1970-01-01"); }),
            "unit 's since 1970-01-01' has no SI equivalent");
}

TEST_F(UnitsErrors, ErrorCarriesNoLocationOfItsOwn) {
  try {
    units().ToSI(1, "foo");
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "unknown unit 'foo'");
  }
}

using UnitsParseQuantity = UnitsTest;

TEST_F(UnitsParseQuantity, NumbersWithUnits) {
  Quantity q = units().ParseQuantity("3.24 lbf*in*s^2");
  ExpectRel(q.value_si, 3.24 * kLbf * kInch);
  EXPECT_EQ(q.unit, "lbf*in*s^2");

  q = units().ParseQuantity("1800 rpm");
  EXPECT_DOUBLE_EQ(q.value_si, 188.49555921538757);
  EXPECT_EQ(q.unit, "rpm");

  EXPECT_DOUBLE_EQ(units().ParseQuantity("200 bar").value_si, 2e7);
  ExpectRel(units().ParseQuantity("45 L/min").value_si, 7.5e-4);
  ExpectRel(units().ParseQuantity("110 cm^3").value_si, 1.1e-4);
  ExpectRel(units().ParseQuantity("110 cc").value_si, 1.1e-4);
  EXPECT_DOUBLE_EQ(units().ParseQuantity("0.37 N*m*s^2").value_si, 0.37);
  EXPECT_DOUBLE_EQ(units().ParseQuantity("-5 N*m").value_si, -5);
  EXPECT_DOUBLE_EQ(units().ParseQuantity("+5 N*m").value_si, 5);
  EXPECT_DOUBLE_EQ(units().ParseQuantity("2.5e9 Pa").value_si, 2.5e9);
  EXPECT_DOUBLE_EQ(units().ParseQuantity("90 deg").value_si, kPi / 2);
  ExpectRel(units().ParseQuantity("20 degC").value_si, 293.15);
  EXPECT_DOUBLE_EQ(units().ParseQuantity("50 %").value_si, 0.5);
  EXPECT_DOUBLE_EQ(units().ParseQuantity("10 1/s").value_si, 10);
  EXPECT_DOUBLE_EQ(units().ParseQuantity("3 µm").value_si, 3e-6);
}

TEST_F(UnitsParseQuantity, UnitWrittenDirectlyAfterNumber) {
  EXPECT_DOUBLE_EQ(units().ParseQuantity("200bar").value_si, 2e7);
  ExpectRel(units().ParseQuantity("45L/min").value_si, 7.5e-4);
  EXPECT_EQ(units().ParseQuantity("45L/min").unit, "L/min");
  EXPECT_DOUBLE_EQ(units().ParseQuantity("2e3Pa").value_si, 2e3);
}

TEST_F(UnitsParseQuantity, BareNumbersHaveUnitOne) {
  Quantity q = units().ParseQuantity("1e-3");
  EXPECT_DOUBLE_EQ(q.value_si, 1e-3);
  EXPECT_EQ(q.unit, "1");
  EXPECT_DOUBLE_EQ(units().ParseQuantity("  6 ").value_si, 6);
  EXPECT_DOUBLE_EQ(units().ParseQuantity(".5").value_si, 0.5);
  EXPECT_DOUBLE_EQ(units().ParseQuantity("-0.25").value_si, -0.25);
}

TEST_F(UnitsParseQuantity, MalformedTextMessages) {
  EXPECT_EQ(ErrorMessage([&] { units().ParseQuantity("abc"); }),
            "expected a number followed by an optional unit, got 'abc'");
  EXPECT_EQ(ErrorMessage([&] { units().ParseQuantity("2*J_fw"); }),
            "expected a number followed by an optional unit, got '2*J_fw'");
  EXPECT_EQ(ErrorMessage([&] { units().ParseQuantity(""); }),
            "expected a number followed by an optional unit, got ''");
  EXPECT_EQ(ErrorMessage([&] { units().ParseQuantity(" inf "); }),
            "expected a number followed by an optional unit, got 'inf'");
  EXPECT_EQ(ErrorMessage([&] { units().ParseQuantity("2e"); }),
            "expected a number followed by an optional unit, got '2e'");
  EXPECT_EQ(ErrorMessage([&] { units().ParseQuantity("1,000 Pa"); }),
            "expected a number followed by an optional unit, got '1,000 Pa'");
  EXPECT_EQ(ErrorMessage([&] { units().ParseQuantity("1e999 Pa"); }),
            "number out of range in '1e999 Pa'");
  EXPECT_EQ(ErrorMessage([&] { units().ParseQuantity("1e308 km"); }),
            "number out of range in '1e308 km'");
}

TEST_F(UnitsParseQuantity, UnknownUnitMessageNamesTheUnit) {
  EXPECT_EQ(ErrorMessage([&] { units().ParseQuantity("200 barr"); }), "unknown unit 'barr'");
  EXPECT_EQ(ErrorMessage([&] { units().ParseQuantity("2 J_fw"); }), "unknown unit 'J_fw'");
}

TEST_F(UnitsParseQuantity, TryParseQuantity) {
  const std::optional<Quantity> q = units().TryParseQuantity("200 bar");
  ASSERT_TRUE(q.has_value());
  EXPECT_DOUBLE_EQ(q->value_si, 2e7);
  EXPECT_FALSE(units().TryParseQuantity("W/6").has_value());
}

using UnitsLooksLikeQuantity = UnitsTest;

TEST_F(UnitsLooksLikeQuantity, QuantitiesAndExpressions) {
  EXPECT_TRUE(units().LooksLikeQuantity("200 bar"));
  EXPECT_TRUE(units().LooksLikeQuantity("1800 rpm"));
  EXPECT_TRUE(units().LooksLikeQuantity("3.24 lbf*in*s^2"));
  EXPECT_TRUE(units().LooksLikeQuantity("6"));
  EXPECT_TRUE(units().LooksLikeQuantity("-1e-3"));
  EXPECT_TRUE(units().LooksLikeQuantity("110 cc"));
  EXPECT_FALSE(units().LooksLikeQuantity("2*J_fw"));
  EXPECT_FALSE(units().LooksLikeQuantity("W/6"));
  EXPECT_FALSE(units().LooksLikeQuantity("J_fw"));
  EXPECT_FALSE(units().LooksLikeQuantity("2 * W"));
  EXPECT_FALSE(units().LooksLikeQuantity("2*W"));
  EXPECT_FALSE(units().LooksLikeQuantity("2/W"));
  EXPECT_FALSE(units().LooksLikeQuantity("2 + x"));
  EXPECT_FALSE(units().LooksLikeQuantity("(2)"));
  EXPECT_FALSE(units().LooksLikeQuantity("sin(x)"));
  EXPECT_FALSE(units().LooksLikeQuantity("200 barr"));
  EXPECT_FALSE(units().LooksLikeQuantity("nan"));
  EXPECT_FALSE(units().LooksLikeQuantity(""));
}

TEST(UnitsSystem, LoadReturnsIndependentSystems) {
  const std::shared_ptr<const UnitSystem> a = UnitSystem::Load();
  const std::shared_ptr<const UnitSystem> b = UnitSystem::Load();
  ASSERT_NE(a, nullptr);
  ASSERT_NE(b, nullptr);
  EXPECT_NE(a.get(), b.get());
  EXPECT_DOUBLE_EQ(a->ToSI(200, "bar"), b->ToSI(200, "bar"));
}

TEST(UnitsSystem, MissingDatabaseThrows) {
  EXPECT_EQ(ErrorMessage([] { UnitSystem::Load("/nonexistent/udunits2.xml"); }),
            "cannot load the UDUNITS-2 unit database '/nonexistent/udunits2.xml'");
}

using UnitsThreads = UnitsTest;

TEST_F(UnitsThreads, ConcurrentConversionsFromOneSystem) {
  constexpr int kIterations = 2000;
  std::vector<int> failures(2, 0);
  auto work = [&](int id) {
    for (int i = 0; i < kIterations; ++i) {
      if (id == 0) {
        if (units().ToSI(1800, "rpm") != units().ToSI(1800, "rpm")) ++failures[id];
        if (std::abs(units().ParseQuantity("200 bar").value_si - 2e7) > 1e-6) ++failures[id];
        if (!units().Convertible("kW", "W")) ++failures[id];
      } else {
        if (std::abs(units().ToSI(45, "L/min") - 7.5e-4) > 1e-15) ++failures[id];
        if (units().LooksLikeQuantity("2*J_fw")) ++failures[id];
        if (units().Convertible("rpm", "N*m")) ++failures[id];
      }
    }
  };
  std::thread t0(work, 0);
  std::thread t1(work, 1);
  t0.join();
  t1.join();
  EXPECT_EQ(failures[0], 0);
  EXPECT_EQ(failures[1], 0);
}

TEST(UnitsSystem, ConcurrentUseOfTwoSystems) {
  // Separate systems still share UDUNITS' static parser state; the module's lock covers that.
  const std::shared_ptr<const UnitSystem> a = UnitSystem::Load();
  const std::shared_ptr<const UnitSystem> b = UnitSystem::Load();
  int bad_a = 0;
  int bad_b = 0;
  std::thread ta([&] {
    for (int i = 0; i < 2000; ++i) bad_a += a->ToSI(200, "bar") != 2e7;
  });
  std::thread tb([&] {
    for (int i = 0; i < 2000; ++i) bad_b += std::abs(b->ToSI(110, "cc") - 1.1e-4) > 1e-18;
  });
  ta.join();
  tb.join();
  EXPECT_EQ(bad_a, 0);
  EXPECT_EQ(bad_b, 0);
}

}  // namespace
}  // namespace netdae::units
