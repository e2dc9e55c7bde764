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

// Syntax, loosest binding first (the printer's order):
//   if c then a {elseif c then a} else b      only as a whole expression, an argument or in ( )
//   or   and   not   < <= > >= == <>          relations do not chain: (a < b) < c needs ( )
//   + -   * /   unary - +   ^                 -x^2 is -(x^2); x^y^z is x^(y^z); x^-2 is allowed
//   numbers 2, 2.5, .5, 1e-3, 2.5E+6; names a.b_2.c; time, pi, true, false
//   sin cos tan asin acos atan sinh cosh tanh exp log log10 sqrt abs sign floor (1 argument),
//   atan2 min max (2), der(e), pre(v), noEvent(e), smooth(k, e) with k an integer literal, initial()
// Everything is built with the simplifying builders, so ParseExpression(ToString(e)) is e's node.
// der(e) of an expression is its time derivative (sym::der); der() or pre() of an argument written
// without any name, like der(2), is reported as a mistake rather than folded to 0. Nesting deeper
// than 1000 levels is reported instead of overflowing the stack. Table look-ups have no syntax.

/// Parses one expression; the result is always a node of `ctx` (a constant too). Throws
/// netdae::Error whose Location.column is the 1-based column (in code points) of the offending
/// token, or one past the end for a missing token, and whose message says what was expected.
Expr ParseExpression(Context& ctx, std::string_view text, const NameResolver& resolve);

/// Parses `lhs = rhs` (one '='; '==' is the equality relation). Errors as for ParseExpression.
Equation ParseEquation(Context& ctx, std::string_view text, const NameResolver& resolve);

}  // namespace netdae::sym
