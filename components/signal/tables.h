// components/signal/tables.h: turns the table parameters of signal blocks (1-D curves with optional
// jumps, Modelica CombiTable2D grids) into symbolic-context tables, with errors naming the parameter.
#pragma once

#include <string>

#include "core/model/component.h"
#include "core/sym/expr.h"

namespace netdae::components::signal {

/// "HoldLastPoint" (or "hold") -> false, "LastTwoPoints" (or "linear") -> true: whether a table
/// extrapolates linearly beyond its ends. Anything else is a load error naming `param`.
bool ParseExtrapolation(const model::ComponentContext& where, const std::string& param, const std::string& value);

/// y(u) for rows [x, y] with x non-decreasing: linear interpolation; a repeated x is a jump (the later
/// row holds from that x on, as in Modelica's TimeTable), expressed as a switch between strictly
/// increasing pieces so the jump is an event, not a steep slope. Errors name `param`.
sym::Expr Curve(const model::ComponentContext& where, const std::string& param, const model::Table& rows,
                bool extrapolate, const sym::Expr& u);

/// z(u1, u2) for a table in the Modelica CombiTable2D layout: row 0 is [ignored, u2_1, u2_2, ...], each
/// further row [u1_i, z(u1_i, u2_1), ...], both axes strictly increasing; bilinear. Errors name `param`.
sym::Expr Map(const model::ComponentContext& where, const std::string& param, const model::Table& table,
              bool extrapolate, const sym::Expr& u1, const sym::Expr& u2);

/// Throws the load error "parameter 'param' of 'instance' (type): message".
[[noreturn]] void Fail(const model::ComponentContext& where, const std::string& param, const std::string& message);

}  // namespace netdae::components::signal
