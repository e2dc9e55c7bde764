// core/sym/table.cc: table interpolation (binary search for the segment, then linear).
#include "core/sym/table.h"

#include <algorithm>

namespace netdae::sym {

namespace {

// Index i of the segment [x[i], x[i+1]] used for u, and whether u is outside (held).
struct Segment {
  size_t i;
  bool below;
  bool above;
};

Segment Locate(const std::vector<double>& x, double u) {
  const size_t n = x.size();
  if (n < 2) return {0, false, false};
  if (u <= x.front()) return {0, u < x.front(), false};
  if (u >= x.back()) return {n - 2, false, u > x.back()};
  const size_t hi = static_cast<size_t>(std::upper_bound(x.begin(), x.end(), u) - x.begin());
  return {hi - 1, false, false};
}

}  // namespace

double Interp1(const Context::Table1D& t, double u) {
  if (t.x.size() == 1) return t.y[0];
  const Segment s = Locate(t.x, u);
  if (!t.extrapolate) {
    if (s.below) return t.y.front();
    if (s.above) return t.y.back();
  }
  const double x0 = t.x[s.i], x1 = t.x[s.i + 1];
  const double w = (u - x0) / (x1 - x0);
  return t.y[s.i] + w * (t.y[s.i + 1] - t.y[s.i]);
}

double Slope1(const Context::Table1D& t, double u) {
  if (t.x.size() == 1) return 0.0;
  const Segment s = Locate(t.x, u);
  if (!t.extrapolate && (s.below || s.above)) return 0.0;
  return (t.y[s.i + 1] - t.y[s.i]) / (t.x[s.i + 1] - t.x[s.i]);
}

namespace {

struct Bilinear {
  double w1, w2;  // weights within the cell
  size_t i, j;
  bool held1, held2;
};

Bilinear Cell(const Context::Table2D& t, double u1, double u2) {
  Bilinear b{};
  const Segment s1 = Locate(t.u1, u1);
  const Segment s2 = Locate(t.u2, u2);
  b.i = s1.i;
  b.j = s2.i;
  b.held1 = !t.extrapolate && (s1.below || s1.above);
  b.held2 = !t.extrapolate && (s2.below || s2.above);
  auto weight = [&](const std::vector<double>& x, const Segment& s, double u, bool held) {
    if (x.size() < 2) return 0.0;
    if (held) return s.below ? 0.0 : 1.0;
    return (u - x[s.i]) / (x[s.i + 1] - x[s.i]);
  };
  b.w1 = weight(t.u1, s1, u1, b.held1);
  b.w2 = weight(t.u2, s2, u2, b.held2);
  return b;
}

double Z(const Context::Table2D& t, size_t i, size_t j) {
  const size_t n2 = t.u2.size();
  i = std::min(i, t.u1.size() - 1);
  j = std::min(j, n2 - 1);
  return t.z[i * n2 + j];
}

}  // namespace

double Interp2(const Context::Table2D& t, double u1, double u2) {
  const Bilinear b = Cell(t, u1, u2);
  const double z00 = Z(t, b.i, b.j), z01 = Z(t, b.i, b.j + 1), z10 = Z(t, b.i + 1, b.j),
               z11 = Z(t, b.i + 1, b.j + 1);
  return (1 - b.w1) * ((1 - b.w2) * z00 + b.w2 * z01) + b.w1 * ((1 - b.w2) * z10 + b.w2 * z11);
}

double Interp2Du1(const Context::Table2D& t, double u1, double u2) {
  if (t.u1.size() < 2) return 0.0;
  const Bilinear b = Cell(t, u1, u2);
  if (b.held1) return 0.0;
  const double z00 = Z(t, b.i, b.j), z01 = Z(t, b.i, b.j + 1), z10 = Z(t, b.i + 1, b.j),
               z11 = Z(t, b.i + 1, b.j + 1);
  const double dx = t.u1[b.i + 1] - t.u1[b.i];
  return ((1 - b.w2) * (z10 - z00) + b.w2 * (z11 - z01)) / dx;
}

double Interp2Du2(const Context::Table2D& t, double u1, double u2) {
  if (t.u2.size() < 2) return 0.0;
  const Bilinear b = Cell(t, u1, u2);
  if (b.held2) return 0.0;
  const double z00 = Z(t, b.i, b.j), z01 = Z(t, b.i, b.j + 1), z10 = Z(t, b.i + 1, b.j),
               z11 = Z(t, b.i + 1, b.j + 1);
  const double dy = t.u2[b.j + 1] - t.u2[b.j];
  return ((1 - b.w1) * (z01 - z00) + b.w1 * (z11 - z10)) / dy;
}

}  // namespace netdae::sym
