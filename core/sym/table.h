// core/sym/table.h: linear interpolation in 1-D and 2-D tables and their slopes, shared by the
// expression evaluator and the compiled tape so both give bit-identical values.
#pragma once

#include "core/sym/expr.h"

namespace netdae::sym {

/// y(u) by linear interpolation; outside the range, held at the end values unless t.extrapolate.
double Interp1(const Context::Table1D& t, double u);
/// dy/du of Interp1 (the segment's slope; 0 outside the range when held).
double Slope1(const Context::Table1D& t, double u);
/// z(u1, u2) by bilinear interpolation with the same end rule.
double Interp2(const Context::Table2D& t, double u1, double u2);
double Interp2Du1(const Context::Table2D& t, double u1, double u2);
double Interp2Du2(const Context::Table2D& t, double u1, double u2);

}  // namespace netdae::sym
