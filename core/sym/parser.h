// core/sym/parser.h: parser for the netlist expression syntax (the inverse of sym::ToString).
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include "core/base/error.h"
#include "core/sym/expr.h"

namespace netdae::sym {

/// Resolves a (possibly dotted) identifier such as `flange.phi` or `J1.w` to an expression.
/// Returns std::nullopt for an unknown name; the parser then reports it with its column.
/// `time`, `pi` and `e`-notation numbers are built in and never reach the resolver.
using NameResolver = std::function<std::optional<Expr>(std::string_view name)>;

/// Parses one expression. Throws netdae::Error whose Location.column is the 1-based column of the
/// offending token and whose message says what was expected.
Expr ParseExpression(Context& ctx, std::string_view text, const NameResolver& resolve);

/// Parses `lhs = rhs`.
Equation ParseEquation(Context& ctx, std::string_view text, const NameResolver& resolve);

}  // namespace netdae::sym
