// core/units/units.cc: UnitSystem on UDUNITS-2: alias rewriting, conversion to the SI coherent
// unit (found by visiting the parsed unit's basic units), and "number unit" parsing.
#include "core/units/units.h"

#include <udunits2.h>

#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <mutex>
#include <system_error>
#include <utility>

#include "core/base/error.h"

namespace netdae::units {
namespace {

// UDUNITS is not reentrant, and not per unit system: its yacc parser keeps the system being parsed
// and the result in file-static variables, and ut_get_status() is one process-wide variable. A
// mutex member would not stop two UnitSystem objects on two threads from corrupting each other, so
// every UDUNITS call in this file runs under this one lock. It guards the C library, not netdae
// state: UnitSystem objects remain independent values.
std::mutex& UdunitsMutex() {
  static std::mutex mutex;
  return mutex;
}

struct UnitDeleter {
  void operator()(ut_unit* unit) const { ut_free(unit); }
};
using UnitPtr = std::unique_ptr<ut_unit, UnitDeleter>;

struct ConverterDeleter {
  void operator()(cv_converter* converter) const { cv_free(converter); }
};
using ConverterPtr = std::unique_ptr<cv_converter, ConverterDeleter>;

struct Alias {
  std::string_view name;
  std::string_view replacement;
};

// Documented in units.h; keep the two lists in step.
constexpr std::array<Alias, 8> kAliases = {{
    {"cc", "cm^3"},
    {"deg", "arc_degree"},
    {"rev", "revolution"},
    {"kph", "km/h"},
    {"mph", "mile/h"},
    {"Nm", "N*m"},
    {"gallon", "231 in^3"},
    {"gallons", "231 in^3"},
}};

bool IsIdentifierChar(char c) {
  return std::isalpha(static_cast<unsigned char>(c)) != 0 || c == '_';
}

bool IsSpace(char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; }

std::string_view Trim(std::string_view text) {
  while (!text.empty() && IsSpace(text.front())) text.remove_prefix(1);
  while (!text.empty() && IsSpace(text.back())) text.remove_suffix(1);
  return text;
}

// Calls `visit` on each maximal run of letters and underscores: UDUNITS identifiers, since digits
// after a name are an exponent (`m3`).
template <typename Visit>
void ForEachIdentifier(std::string_view unit, Visit visit) {
  size_t i = 0;
  while (i < unit.size()) {
    if (!IsIdentifierChar(unit[i])) {
      ++i;
      continue;
    }
    const size_t start = i;
    while (i < unit.size() && IsIdentifierChar(unit[i])) ++i;
    visit(start, unit.substr(start, i - start));
  }
}

// Whole identifiers only, so `degC` and `revolution` are left alone; the replacement is
// parenthesized so that `kph^2` stays (km/h)^2.
std::string ExpandAliases(std::string_view unit) {
  std::string out;
  size_t copied = 0;
  ForEachIdentifier(unit, [&](size_t start, std::string_view name) {
    for (const Alias& alias : kAliases) {
      if (alias.name != name) continue;
      out.append(unit.substr(copied, start - copied));
      out += '(';
      out.append(alias.replacement);
      out += ')';
      copied = start + name.size();
      break;
    }
  });
  out.append(unit.substr(copied));
  return out;
}

bool MentionsGalileo(std::string_view unit) {
  bool found = false;
  ForEachIdentifier(unit, [&](size_t, std::string_view name) { found = found || name == "gal"; });
  return found;
}

// Caller holds UdunitsMutex(). `unit` is already trimmed.
UnitPtr ParseUnitLocked(ut_system* system, std::string_view unit) {
  // An embedded NUL would make UDUNITS silently parse only the part before it.
  if (unit.find('\0') != std::string_view::npos) {
    throw Error("malformed unit '" + std::string(unit) + "'");
  }
  const std::string expanded = unit.empty() ? std::string("1") : ExpandAliases(unit);
  // A syntax error leaves the status untouched (stale from an earlier call), so clear it first;
  // UDUNITS sets UT_UNKNOWN only for an unknown identifier, everything else is "malformed".
  ut_set_status(UT_SUCCESS);
  ut_unit* parsed = ut_parse(system, expanded.c_str(), UT_UTF8);
  if (parsed == nullptr) {
    const bool unknown = ut_get_status() == UT_UNKNOWN;
    throw Error((unknown ? "unknown unit '" : "malformed unit '") + std::string(unit) + "'");
  }
  return UnitPtr(parsed);
}

// Builds the SI coherent unit while visiting: the product of the basic units (m, kg, s, A, K, mol,
// cd and the dimensionless rad, sr) that UDUNITS expresses the unit in, without scale or offset.
struct SiBuilder {
  ut_unit* result = nullptr;
};

ut_status VisitBasic(const ut_unit* unit, void* arg) {
  static_cast<SiBuilder*>(arg)->result = ut_clone(unit);
  return static_cast<SiBuilder*>(arg)->result != nullptr ? UT_SUCCESS : UT_VISIT_ERROR;
}

ut_status VisitProduct(const ut_unit* unit, int count, const ut_unit* const* basic_units,
                       const int* powers, void* arg) {
  UnitPtr product(ut_get_dimensionless_unit_one(ut_get_system(unit)));
  for (int i = 0; i < count && product != nullptr; ++i) {
    UnitPtr factor(ut_raise(basic_units[i], powers[i]));
    if (factor == nullptr) return UT_VISIT_ERROR;
    product.reset(ut_multiply(product.get(), factor.get()));
  }
  if (product == nullptr) return UT_VISIT_ERROR;
  static_cast<SiBuilder*>(arg)->result = product.release();
  return UT_SUCCESS;
}

ut_status VisitGalilean(const ut_unit*, double, const ut_unit* underlying, double, void* arg);

ut_status VisitTimestamp(const ut_unit*, const ut_unit*, double, void*) { return UT_VISIT_ERROR; }
ut_status VisitLogarithmic(const ut_unit*, double, const ut_unit*, void*) {
  return UT_VISIT_ERROR;
}

const ut_visitor kSiVisitor = {VisitBasic, VisitProduct, VisitGalilean, VisitTimestamp,
                               VisitLogarithmic};

ut_status VisitGalilean(const ut_unit*, double, const ut_unit* underlying, double, void* arg) {
  return ut_accept_visitor(underlying, &kSiVisitor, arg);
}

// Caller holds UdunitsMutex().
UnitPtr SiUnitLocked(const ut_unit* unit, std::string_view written) {
  SiBuilder builder;
  if (ut_accept_visitor(unit, &kSiVisitor, &builder) != UT_SUCCESS || builder.result == nullptr) {
    ut_free(builder.result);
    throw Error("unit '" + std::string(written) + "' has no SI equivalent");
  }
  return UnitPtr(builder.result);
}

// Caller holds UdunitsMutex().
std::string FormatLocked(const ut_unit* unit) {
  std::array<char, 256> buffer{};
  const int length = ut_format(unit, buffer.data(), buffer.size(), UT_ASCII | UT_DEFINITION);
  NETDAE_CHECK(length >= 0 && static_cast<size_t>(length) < buffer.size());
  return std::string(buffer.data(), static_cast<size_t>(length));
}

std::string MalformedQuantity(std::string_view text) {
  return "expected a number followed by an optional unit, got '" + std::string(text) + "'";
}

// Units may start with these; an operator or digit right after a number means an expression such
// as "2*J_fw", not a quantity. "1/" admits rates written "10 1/s".
bool CanStartUnit(std::string_view rest) {
  const unsigned char c = static_cast<unsigned char>(rest.front());
  return std::isalpha(c) != 0 || c == '%' || c >= 0x80 || rest.starts_with("1/");
}

}  // namespace

void UnitSystem::SystemDeleter::operator()(ut_system* system) const {
  const std::lock_guard<std::mutex> lock(UdunitsMutex());
  ut_free_system(system);
}

UnitSystem::UnitSystem(std::unique_ptr<ut_system, SystemDeleter> system)
    : system_(std::move(system)) {}
UnitSystem::UnitSystem(UnitSystem&&) noexcept = default;
UnitSystem& UnitSystem::operator=(UnitSystem&&) noexcept = default;
UnitSystem::~UnitSystem() = default;

std::shared_ptr<const UnitSystem> UnitSystem::Load(const std::string& xml_path) {
  ut_system* system = nullptr;
  {
    const std::lock_guard<std::mutex> lock(UdunitsMutex());
    // The handler is process-global in UDUNITS; netdae reports every failure itself through
    // netdae::Error and never wants UDUNITS writing to stderr, so setting ut_ignore on each Load
    // is idempotent and harmless to other UnitSystem objects.
    ut_set_error_message_handler(ut_ignore);
    const char* path = xml_path.empty() ? nullptr : xml_path.c_str();
    system = ut_read_xml(path);
    if (system == nullptr) {
      ut_status status = UT_SUCCESS;
      const char* resolved = ut_get_path_xml(path, &status);
      throw Error("cannot load the UDUNITS-2 unit database '" +
                  std::string(resolved != nullptr ? resolved : xml_path) + "'");
    }
  }
  // Outside the lock: should the allocation throw, the deleter takes the lock to free the system.
  std::unique_ptr<ut_system, SystemDeleter> owned(system);
  return std::shared_ptr<const UnitSystem>(new UnitSystem(std::move(owned)));
}

double UnitSystem::ToSI(double value, std::string_view unit) const {
  NETDAE_CHECK(system_ != nullptr);
  unit = Trim(unit);
  const std::lock_guard<std::mutex> lock(UdunitsMutex());
  const UnitPtr parsed = ParseUnitLocked(system_.get(), unit);
  const UnitPtr si = SiUnitLocked(parsed.get(), unit);
  const ConverterPtr converter(ut_get_converter(parsed.get(), si.get()));
  NETDAE_CHECK(converter != nullptr);  // a unit always converts to its own SI basis
  return cv_convert_double(converter.get(), value);
}

std::string UnitSystem::SIUnit(std::string_view unit) const {
  NETDAE_CHECK(system_ != nullptr);
  unit = Trim(unit);
  const std::lock_guard<std::mutex> lock(UdunitsMutex());
  const UnitPtr parsed = ParseUnitLocked(system_.get(), unit);
  return FormatLocked(SiUnitLocked(parsed.get(), unit).get());
}

bool UnitSystem::Convertible(std::string_view a, std::string_view b) const {
  NETDAE_CHECK(system_ != nullptr);
  a = Trim(a);
  b = Trim(b);
  const std::lock_guard<std::mutex> lock(UdunitsMutex());
  const UnitPtr ua = ParseUnitLocked(system_.get(), a);
  const UnitPtr ub = ParseUnitLocked(system_.get(), b);
  return ut_are_convertible(ua.get(), ub.get()) != 0;
}

void UnitSystem::CheckDimension(std::string_view given, std::string_view expected) const {
  NETDAE_CHECK(system_ != nullptr);
  given = Trim(given);
  expected = Trim(expected);
  std::string message;
  {
    const std::lock_guard<std::mutex> lock(UdunitsMutex());
    const UnitPtr ug = ParseUnitLocked(system_.get(), given);
    const UnitPtr ue = ParseUnitLocked(system_.get(), expected);
    if (ut_are_convertible(ug.get(), ue.get()) != 0) return;
    message = "unit '" + std::string(given) + "' does not match the expected unit '" +
              std::string(expected) + "' (" + FormatLocked(SiUnitLocked(ug.get(), given).get()) +
              " vs " + FormatLocked(SiUnitLocked(ue.get(), expected).get()) + ")";
  }
  if (MentionsGalileo(given)) {
    message += "; 'gal' is the galileo, an acceleration (a US gallon is 'gallon')";
  }
  throw Error(std::move(message));
}

Quantity UnitSystem::ParseQuantity(std::string_view text) const {
  const std::string_view trimmed = Trim(text);
  std::string_view rest = trimmed;
  // from_chars takes no '+'; checking for a digit first keeps "inf", "nan" and names out.
  if (rest.starts_with('+')) rest.remove_prefix(1);
  const std::string_view digits = rest.starts_with('-') ? rest.substr(1) : rest;
  if (digits.empty() ||
      (std::isdigit(static_cast<unsigned char>(digits.front())) == 0 && digits.front() != '.')) {
    throw Error(MalformedQuantity(trimmed));
  }
  double value = 0.0;
  const auto [end, ec] = std::from_chars(rest.data(), rest.data() + rest.size(), value);
  if (ec == std::errc::result_out_of_range) {
    throw Error("number out of range in '" + std::string(trimmed) + "'");
  }
  if (ec != std::errc()) throw Error(MalformedQuantity(trimmed));
  rest.remove_prefix(static_cast<size_t>(end - rest.data()));

  const bool spaced = !rest.empty() && IsSpace(rest.front());
  rest = Trim(rest);
  if (rest.empty()) return Quantity{value, "1"};
  // "2e" or "2E5x" would otherwise read as 2 elementary charges or a broken exponent.
  if (!CanStartUnit(rest) || (!spaced && (rest.front() == 'e' || rest.front() == 'E'))) {
    throw Error(MalformedQuantity(trimmed));
  }
  const double si = ToSI(value, rest);
  if (!std::isfinite(si)) throw Error("number out of range in '" + std::string(trimmed) + "'");
  return Quantity{si, std::string(rest)};
}

std::optional<Quantity> UnitSystem::TryParseQuantity(std::string_view text) const {
  try {
    return ParseQuantity(text);
  } catch (const Error&) {
    return std::nullopt;
  }
}

bool UnitSystem::LooksLikeQuantity(std::string_view text) const {
  return TryParseQuantity(text).has_value();
}

}  // namespace netdae::units
