// core/units/units.h: unit strings on UDUNITS-2: values converted to the SI coherent unit of their
// dimension, dimension checks, "number unit" quantities, and the aliases engineers expect.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>

// UDUNITS' opaque handle, declared here so that only units.cc includes <udunits2.h>.
struct ut_system;

namespace netdae::units {

/// A parsed "number unit" text: the value in the SI coherent unit of its dimension.
struct Quantity {
  // Not `si_value`: glibc's <signal.h> defines that as a macro (a siginfo_t field).
  double value_si = 0.0;
  std::string unit;  // the unit as written (trimmed), "1" for a bare number
};

/// A UDUNITS-2 unit database. Hold one (usually via Load) and share it; it is immutable and every
/// method may be called from several threads at once.
///
/// Unit syntax is UDUNITS-2's: `*`, `.`, `·` or a space multiply, `/` divides, `^` (or a trailing
/// digit, `m3`) raises; SI prefixes; names and plurals (`meters`); `K @ 273.15` offsets.
///
/// Aliases, applied to whole identifiers before UDUNITS sees the text (so `rev/min`, `kph^2` work):
///   cc           -> cm^3        (UDUNITS 2.2.28 knows it; kept so it never depends on the XML)
///   deg          -> arc_degree  (UDUNITS has `degree`, `arc_degree`, `°`, but not `deg`)
///   rev          -> revolution  (UDUNITS has `revolution`, `rotation`, `turn`, `cycle`, not `rev`)
///   kph          -> km/h        (UDUNITS reads `kph` as the kilo-phot, an illuminance)
///   mph          -> mile/h      (UDUNITS reads `mph` as the milli-phot, an illuminance)
///   Nm           -> N*m         (UDUNITS rejects `Nm`)
///   gallon(s)    -> 231 in^3    (the exact US gallon; UDUNITS rounds it to 3.785412e-3 m^3)
/// Deliberately NOT aliased: `gal` stays UDUNITS' galileo (0.01 m/s^2, an acceleration); a US
/// gallon is `gallon`. A dimension mismatch that involves `gal` says so in its message.
///
/// Angles: the radian is SI's angle and UDUNITS treats it as dimensionless, so `rad/s` and `1/s`
/// are convertible. `rpm` converts to rad/s (1 rpm = 2*pi/60 = 0.10471975511965977 rad/s), `rev`
/// to 2*pi rad, `deg` to pi/180 rad. Beware: UDUNITS therefore also converts 1 rpm to 0.1047 Hz,
/// not 1/60 Hz; write rotational speeds in rpm or rad/s, frequencies in Hz.
///
/// Other UDUNITS readings worth knowing: `%` and `percent` are 0.01 (a fraction), `ppm` 1e-6,
/// `lb` is the pound mass (force is `lbf`), `hp` is 745.6999 W and `slug` 14.5939 kg (UDUNITS
/// rounds them), `h`/`hr`, `min`, `L`/`l`/`liter` are as expected, `degC`/`°C`/`celsius` and
/// `degF` carry offsets. A unit may contain a number (`W/6`, `2 m`): UDUNITS reads it as a scale
/// factor, and it tolerates a stray trailing `)` (`m)` is m).
///
/// Error messages (the text of netdae::Error::message(), relied on by tests and callers):
///   "unknown unit 'X'"                            X names no unit UDUNITS (or an alias) knows
///   "malformed unit 'X'"                          X is not UDUNITS unit syntax
///   "unit 'X' has no SI equivalent"               X is a timestamp or logarithmic unit
///   "unit 'X' does not match the expected unit 'Y' (SX vs SY)"
///                                                 CheckDimension; SX, SY as SIUnit() prints them,
///                                                 e.g. "(s-1.rad vs m2.kg.s-2)"; when X uses
///                                                 `gal`, "; 'gal' is the galileo, an
///                                                 acceleration (a US gallon is 'gallon')"
///                                                 follows
///   "expected a number followed by an optional unit, got 'T'"   ParseQuantity on malformed text T
///   "number out of range in 'T'"                  ParseQuantity: the value overflows a double
/// X, Y and T are quoted exactly as given (units trimmed of surrounding whitespace).
class UnitSystem {
 public:
  /// Reads the UDUNITS-2 XML database: `xml_path`, or if empty $UDUNITS2_XML_PATH, or the installed
  /// default. Slow-ish (tens of ms): load once and pass the object around. Throws netdae::Error
  /// "cannot load the UDUNITS-2 unit database 'PATH'" if it cannot be read.
  static std::shared_ptr<const UnitSystem> Load(const std::string& xml_path = "");

  UnitSystem(const UnitSystem&) = delete;
  UnitSystem& operator=(const UnitSystem&) = delete;
  UnitSystem(UnitSystem&&) noexcept;
  UnitSystem& operator=(UnitSystem&&) noexcept;
  ~UnitSystem();

  /// `value` in `unit` converted to the SI coherent unit of its dimension (offsets applied: 20 degC
  /// -> 293.15). An empty unit is "1". Throws netdae::Error for an unknown or malformed unit.
  double ToSI(double value, std::string_view unit) const;

  /// The SI coherent unit of `unit`'s dimension in UDUNITS' base-unit notation: "m-1.kg.s-2" for
  /// bar, "s-1.rad" for rpm, "m2.kg" for lbf*in*s^2, "1" for percent. For messages and printing.
  std::string SIUnit(std::string_view unit) const;

  /// Whether values in `a` can be converted to `b` (same dimension; the radian counts as 1).
  /// Throws netdae::Error if either unit is unknown or malformed.
  bool Convertible(std::string_view a, std::string_view b) const;

  /// Throws netdae::Error "unit 'X' does not match the expected unit 'Y' (SX vs SY)" unless
  /// `given` is convertible to `expected` (or the unknown/malformed unit errors).
  void CheckDimension(std::string_view given, std::string_view expected) const;

  /// Parses "3.24 lbf*in*s^2", "1800 rpm", "-5 N*m", "2.5e9 Pa", "45L/min", "1e-3" (unit "1").
  /// The number is a decimal literal (optional sign, no inf/nan/hex); the unit follows after
  /// optional whitespace and must start with a letter, `%`, a non-ASCII character (`°`, `µ`) or
  /// `1/`; written directly after the number it must not start with e/E (write "2 eV").
  /// Throws netdae::Error (messages above); an unknown unit gives "unknown unit 'X'".
  Quantity ParseQuantity(std::string_view text) const;

  /// ParseQuantity, or nullopt where it would throw.
  std::optional<Quantity> TryParseQuantity(std::string_view text) const;

  /// True exactly when ParseQuantity(text) succeeds: "200 bar", "6", "1800 rpm" are quantities;
  /// "2*J_fw", "W/6", "J_fw", "2 * W", "200 barr" are not (so a loader can treat them as
  /// expressions).
  bool LooksLikeQuantity(std::string_view text) const;

 private:
  struct SystemDeleter {
    void operator()(ut_system* system) const;
  };

  explicit UnitSystem(std::unique_ptr<ut_system, SystemDeleter> system);

  std::unique_ptr<ut_system, SystemDeleter> system_;
};

}  // namespace netdae::units
