// core/netlist/values.h: netlist values as parameters and start values (SI numbers, unit strings,
// expressions in parameters) and the scopes of parameter names that expressions read.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/netlist/netlist.h"
#include "core/sym/parser.h"
#include "core/units/units.h"

namespace netdae::netlist {

/// Parameter names visible to an expression: the model's parameters, a subsystem instance's
/// parameters, an Equations component's own parameters. Lookup falls back to the enclosing scope.
class Scope {
 public:
  struct Entry {
    std::string name;  // as written in expressions
    sym::Expr param;   // the sym parameter (qualified name)
    std::string unit;  // unit the value was written in, or inferred; empty if unknown
  };

  explicit Scope(const Scope* parent = nullptr) : parent_(parent) {}

  /// Adds or replaces a name of this scope.
  void Add(const std::string& name, sym::Expr param, std::string unit = "");
  /// Sets the unit of a name already added here.
  void SetUnit(const std::string& name, std::string unit);
  /// The entry for `name` here or in an enclosing scope, or null.
  const Entry* Find(std::string_view name) const;
  /// The entry whose parameter is `node`, here or in an enclosing scope, or null.
  const Entry* FindParam(const sym::Node* node) const;
  /// Every visible name (for suggestions).
  std::vector<std::string> Names() const;
  /// A resolver that throws netdae::Error "unknown parameter 'x' (did you mean 'y'?)" for a name
  /// not visible here.
  sym::NameResolver Resolver() const;

 private:
  const Scope* parent_;
  std::map<std::string, Entry, std::less<>> entries_;
};

/// A parameter value: the binding (SI) and the unit it was written in (empty if not known).
struct Scalar {
  sym::Expr value;
  std::string unit;
};

/// Interprets `v` as a parameter value: a number (SI), a string "number unit" (converted to SI and,
/// if `expected_unit` is not empty, checked against it), or an expression over the names in
/// `scope`. `what` names the parameter in messages ("parameter 'J' of 'J1' (rotational.Inertia)").
/// Throws netdae::Error at v.where (the column inside an expression when it is known).
Scalar ParseScalar(const Value& v, sym::Context& ctx, const units::UnitSystem& units, const Scope& scope,
                   const std::string& expected_unit, const std::string& what);

/// Interprets `v` as a start value: a number (SI) or a number with a unit, checked against `unit`
/// when that is not empty. `what` names it in messages ("start value 'w' of 'J1'").
double ParseStartValue(const Value& v, const units::UnitSystem& units, const std::string& unit,
                       const std::string& what);

/// The location of column `inner_column` (1-based) of the string value at `where`: exact when the
/// string was written without escapes, else the string's own location.
Location InnerLocation(const Location& where, bool plain_string, int inner_column);

/// Rethrows an expression parser error `e` as "in KIND 'TEXT': MESSAGE" located at the offending
/// column of the string value at `where`.
[[noreturn]] void RethrowParseError(const Error& e, const std::string& kind, const std::string& text,
                                    const Location& where, bool plain_string);

/// True for text meant as "number unit": what UnitSystem::LooksLikeQuantity accepts, and also a number
/// followed by a word that is no known unit ("200 barr"), so that its error names the unit.
bool IsQuantityText(const units::UnitSystem& units, std::string_view text);

/// The unit of an expression when it follows from its parameters' units (a parameter, a constant
/// times or divided by one, sums of such); empty when it cannot be told.
std::string InferUnit(const sym::Expr& e, const Scope& scope);

}  // namespace netdae::netlist
