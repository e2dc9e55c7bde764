// solver/sim/fast_nvector.cc: the serial N_Vector kernels, written so g++ -O2 keeps everything in
// registers and vectorizes the element-wise loops, with SUNDIALS 6.4.1's exact semantics.
#include "solver/sim/fast_nvector.h"

#include <nvector/nvector_serial.h>

#include <cmath>

namespace netdae::sim {
namespace {

using Real = sunrealtype;
using Index = sunindextype;

inline Real* Data(N_Vector v) { return NV_DATA_S(v); }
inline Index Length(N_Vector v) { return NV_LENGTH_S(v); }

// SUNRsqrt: a non-positive argument (a rounding artifact of an empty sum) gives 0, NaN stays NaN.
inline Real SafeSqrt(Real x) { return x <= Real(0) ? Real(0) : std::sqrt(x); }

// ---- element-wise kernels (no restrict: SUNDIALS calls them with z aliasing x or y) ----

void LinearSum(Real a, N_Vector x, Real b, N_Vector y, N_Vector z) {
  const Real* xd = Data(x);
  const Real* yd = Data(y);
  Real* zd = Data(z);
  const Index n = Length(x);
  // Stock N_VLinearSum dispatches to special cases; all but two of them round exactly like
  // a*x + b*y. The two that do not are reproduced here so results stay bitwise identical.
  const bool unit_a = (a == Real(1) || a == Real(-1));
  if (a == b && !unit_a) {
    for (Index i = 0; i < n; ++i) zd[i] = a * (xd[i] + yd[i]);
  } else if (a == -b && !unit_a) {
    for (Index i = 0; i < n; ++i) zd[i] = a * (xd[i] - yd[i]);
  } else {
    for (Index i = 0; i < n; ++i) zd[i] = a * xd[i] + b * yd[i];
  }
}

void Const(Real c, N_Vector z) {
  Real* zd = Data(z);
  const Index n = Length(z);
  for (Index i = 0; i < n; ++i) zd[i] = c;
}

void Prod(N_Vector x, N_Vector y, N_Vector z) {
  const Real* xd = Data(x);
  const Real* yd = Data(y);
  Real* zd = Data(z);
  const Index n = Length(x);
  for (Index i = 0; i < n; ++i) zd[i] = xd[i] * yd[i];
}

void Div(N_Vector x, N_Vector y, N_Vector z) {
  const Real* xd = Data(x);
  const Real* yd = Data(y);
  Real* zd = Data(z);
  const Index n = Length(x);
  for (Index i = 0; i < n; ++i) zd[i] = xd[i] / yd[i];
}

// Stock N_VScale's special cases (copy, negate, in place) all equal c * x exactly.
void Scale(Real c, N_Vector x, N_Vector z) {
  const Real* xd = Data(x);
  Real* zd = Data(z);
  const Index n = Length(x);
  for (Index i = 0; i < n; ++i) zd[i] = c * xd[i];
}

void Abs(N_Vector x, N_Vector z) {
  const Real* xd = Data(x);
  Real* zd = Data(z);
  const Index n = Length(x);
  for (Index i = 0; i < n; ++i) zd[i] = std::fabs(xd[i]);
}

void Inv(N_Vector x, N_Vector z) {
  const Real* xd = Data(x);
  Real* zd = Data(z);
  const Index n = Length(x);
  for (Index i = 0; i < n; ++i) zd[i] = Real(1) / xd[i];
}

void AddConst(N_Vector x, Real b, N_Vector z) {
  const Real* xd = Data(x);
  Real* zd = Data(z);
  const Index n = Length(x);
  for (Index i = 0; i < n; ++i) zd[i] = xd[i] + b;
}

void Compare(Real c, N_Vector x, N_Vector z) {
  const Real* xd = Data(x);
  Real* zd = Data(z);
  const Index n = Length(x);
  for (Index i = 0; i < n; ++i) zd[i] = (std::fabs(xd[i]) >= c) ? Real(1) : Real(0);
}

// z[i] is left alone where x[i] == 0, as in SUNDIALS.
sunbooleantype InvTest(N_Vector x, N_Vector z) {
  const Real* xd = Data(x);
  Real* zd = Data(z);
  const Index n = Length(x);
  bool no_zero = true;
  for (Index i = 0; i < n; ++i) {
    if (xd[i] == Real(0)) {
      no_zero = false;
    } else {
      zd[i] = Real(1) / xd[i];
    }
  }
  return no_zero ? SUNTRUE : SUNFALSE;
}

// Constraint codes: 0 none, +-1 means x * c >= 0, +-2 means x * c > 0.
sunbooleantype ConstrMask(N_Vector c, N_Vector x, N_Vector m) {
  const Real* cd = Data(c);
  const Real* xd = Data(x);
  Real* md = Data(m);
  const Index n = Length(x);
  bool all_ok = true;
  for (Index i = 0; i < n; ++i) {
    md[i] = Real(0);
    if (cd[i] == Real(0)) continue;
    const Real prod = xd[i] * cd[i];
    const Real mag = std::fabs(cd[i]);
    if ((mag > Real(1.5) && prod <= Real(0)) || (mag > Real(0.5) && prod < Real(0))) {
      md[i] = Real(1);
      all_ok = false;
    }
  }
  return all_ok ? SUNTRUE : SUNFALSE;
}

// Minimum of num/denom over denom != 0; SUN_BIG_REAL when every denominator is zero.
Real MinQuotient(N_Vector num, N_Vector denom) {
  const Real* nd = Data(num);
  const Real* dd = Data(denom);
  const Index n = Length(num);
  bool first = true;
  Real min = SUN_BIG_REAL;
  for (Index i = 0; i < n; ++i) {
    if (dd[i] == Real(0)) continue;
    const Real q = nd[i] / dd[i];
    if (first) {
      min = q;
      first = false;
    } else {
      min = (min < q) ? min : q;  // SUNMIN's operand order, which decides NaN handling
    }
  }
  return min;
}

Real MaxNorm(N_Vector x) {
  const Real* xd = Data(x);
  const Index n = Length(x);
  Real max = 0;
  for (Index i = 0; i < n; ++i) {
    const Real a = std::fabs(xd[i]);
    max = (a > max) ? a : max;
  }
  return max;
}

Real Min(N_Vector x) {
  const Real* xd = Data(x);
  const Index n = Length(x);
  if (n == 0) return SUN_BIG_REAL;  // stock reads x[0] regardless; never reached by IDA
  Real min = xd[0];
  for (Index i = 1; i < n; ++i) min = (xd[i] < min) ? xd[i] : min;
  return min;
}

// ---- reductions: the one place where the two orders differ ----

// Sum of term(i) for i < n, in the chosen order. The blocked order keeps four independent
// dependency chains so the adds overlap instead of waiting on each other's latency.
template <bool kBlocked, typename Term>
inline Real Sum(Index n, Term term) {
  if constexpr (kBlocked) {
    Real s0 = 0, s1 = 0, s2 = 0, s3 = 0;
    Index i = 0;
    for (; i + 4 <= n; i += 4) {
      s0 += term(i);
      s1 += term(i + 1);
      s2 += term(i + 2);
      s3 += term(i + 3);
    }
    for (; i < n; ++i) s0 += term(i);
    return (s0 + s1) + (s2 + s3);
  } else {
    Real s = 0;
    for (Index i = 0; i < n; ++i) s += term(i);
    return s;
  }
}

template <bool kBlocked>
Real DotProd(N_Vector x, N_Vector y) {
  const Real* xd = Data(x);
  const Real* yd = Data(y);
  return Sum<kBlocked>(Length(x), [=](Index i) { return xd[i] * yd[i]; });
}

template <bool kBlocked>
Real WSqrSum(N_Vector x, N_Vector w) {
  const Real* xd = Data(x);
  const Real* wd = Data(w);
  return Sum<kBlocked>(Length(x), [=](Index i) {
    const Real p = xd[i] * wd[i];
    return p * p;
  });
}

// Entries with id <= 0 (algebraic variables) are skipped; a select, not a multiply, so an
// infinite or NaN masked entry cannot leak into the sum.
template <bool kBlocked>
Real WSqrSumMask(N_Vector x, N_Vector w, N_Vector id) {
  const Real* xd = Data(x);
  const Real* wd = Data(w);
  const Real* idd = Data(id);
  return Sum<kBlocked>(Length(x), [=](Index i) {
    const Real p = xd[i] * wd[i];
    return idd[i] > Real(0) ? p * p : Real(0);
  });
}

// sqrt(sum (x w)^2 / n), exactly as N_VWrmsNorm_Serial.
template <bool kBlocked>
Real WrmsNorm(N_Vector x, N_Vector w) {
  return SafeSqrt(WSqrSum<kBlocked>(x, w) / static_cast<Real>(Length(x)));
}

template <bool kBlocked>
Real WrmsNormMask(N_Vector x, N_Vector w, N_Vector id) {
  return SafeSqrt(WSqrSumMask<kBlocked>(x, w, id) / static_cast<Real>(Length(x)));
}

template <bool kBlocked>
Real WL2Norm(N_Vector x, N_Vector w) {
  return SafeSqrt(WSqrSum<kBlocked>(x, w));
}

template <bool kBlocked>
Real L1Norm(N_Vector x) {
  const Real* xd = Data(x);
  return Sum<kBlocked>(Length(x), [=](Index i) { return std::fabs(xd[i]); });
}

// ---- fused and vector-array operations ----

// z = sum_j c[j] X[j], accumulated per element in j order: the same rounding as SUNDIALS'
// fallback (N_VScale, then N_VLinearSum(c[j], X[j], 1, z, z) for each j), and since every z[i]
// is written after all X[j][i] are read, any aliasing of z with an X[j] is safe.
template <int kNv>
void LinearCombinationFixed(const Real* c, const Real* const* xs, Real* zd, Index n) {
  for (Index i = 0; i < n; ++i) {
    Real s = c[0] * xs[0][i];
    for (int j = 1; j < kNv; ++j) s += c[j] * xs[j][i];
    zd[i] = s;
  }
}

int LinearCombination(int nv, Real* c, N_Vector* xv, N_Vector z) {
  if (nv < 1) return -1;
  if (nv == 1) {
    Scale(c[0], xv[0], z);
    return 0;
  }
  if (nv == 2) {
    // Stock dispatches to N_VLinearSum here, special cases included.
    LinearSum(c[0], xv[0], c[1], xv[1], z);
    return 0;
  }
  Real* zd = Data(z);
  const Index n = Length(z);
  if (nv <= 6) {
    const Real* xs[6];
    for (int j = 0; j < nv; ++j) xs[j] = Data(xv[j]);
    switch (nv) {
      case 3:
        LinearCombinationFixed<3>(c, xs, zd, n);
        break;
      case 4:
        LinearCombinationFixed<4>(c, xs, zd, n);
        break;
      case 5:
        LinearCombinationFixed<5>(c, xs, zd, n);
        break;
      default:
        LinearCombinationFixed<6>(c, xs, zd, n);
        break;
    }
    return 0;
  }
  // Longer combinations (IDA's are at most maxord + 1 = 6 long): vector by vector, same order;
  // z may alias X[0] only, as with SUNDIALS.
  Scale(c[0], xv[0], z);
  for (int j = 1; j < nv; ++j) {
    const Real* xd = Data(xv[j]);
    const Real cj = c[j];
    for (Index i = 0; i < n; ++i) zd[i] += cj * xd[i];
  }
  return 0;
}

// Z[j] = a[j] x + Y[j].
int ScaleAddMulti(int nv, Real* a, N_Vector x, N_Vector* yv, N_Vector* zv) {
  if (nv < 1) return -1;
  const Real* xd = Data(x);
  const Index n = Length(x);
  for (int j = 0; j < nv; ++j) {
    const Real* yd = Data(yv[j]);
    Real* zd = Data(zv[j]);
    const Real aj = a[j];
    for (Index i = 0; i < n; ++i) zd[i] = aj * xd[i] + yd[i];
  }
  return 0;
}

template <bool kBlocked>
int DotProdMulti(int nv, N_Vector x, N_Vector* yv, Real* dots) {
  if (nv < 1) return -1;
  for (int j = 0; j < nv; ++j) dots[j] = DotProd<kBlocked>(x, yv[j]);
  return 0;
}

int LinearSumVectorArray(int nv, Real a, N_Vector* xv, Real b, N_Vector* yv, N_Vector* zv) {
  if (nv < 1) return -1;
  for (int j = 0; j < nv; ++j) LinearSum(a, xv[j], b, yv[j], zv[j]);
  return 0;
}

int ScaleVectorArray(int nv, Real* c, N_Vector* xv, N_Vector* zv) {
  if (nv < 1) return -1;
  for (int j = 0; j < nv; ++j) Scale(c[j], xv[j], zv[j]);
  return 0;
}

int ConstVectorArray(int nv, Real c, N_Vector* zv) {
  if (nv < 1) return -1;
  for (int j = 0; j < nv; ++j) Const(c, zv[j]);
  return 0;
}

template <bool kBlocked>
int WrmsNormVectorArray(int nv, N_Vector* xv, N_Vector* wv, Real* norms) {
  if (nv < 1) return -1;
  for (int j = 0; j < nv; ++j) norms[j] = WrmsNorm<kBlocked>(xv[j], wv[j]);
  return 0;
}

template <bool kBlocked>
int WrmsNormMaskVectorArray(int nv, N_Vector* xv, N_Vector* wv, N_Vector id, Real* norms) {
  if (nv < 1) return -1;
  for (int j = 0; j < nv; ++j) norms[j] = WrmsNormMask<kBlocked>(xv[j], wv[j], id);
  return 0;
}

template <bool kBlocked>
void Install(N_Vector_Ops ops) {
  ops->nvlinearsum = LinearSum;
  ops->nvconst = Const;
  ops->nvprod = Prod;
  ops->nvdiv = Div;
  ops->nvscale = Scale;
  ops->nvabs = Abs;
  ops->nvinv = Inv;
  ops->nvaddconst = AddConst;
  ops->nvdotprod = DotProd<kBlocked>;
  ops->nvmaxnorm = MaxNorm;
  ops->nvwrmsnorm = WrmsNorm<kBlocked>;
  ops->nvwrmsnormmask = WrmsNormMask<kBlocked>;
  ops->nvmin = Min;
  ops->nvwl2norm = WL2Norm<kBlocked>;
  ops->nvl1norm = L1Norm<kBlocked>;
  ops->nvcompare = Compare;
  ops->nvinvtest = InvTest;
  ops->nvconstrmask = ConstrMask;
  ops->nvminquotient = MinQuotient;

  ops->nvlinearcombination = LinearCombination;
  ops->nvscaleaddmulti = ScaleAddMulti;
  ops->nvdotprodmulti = DotProdMulti<kBlocked>;
  ops->nvlinearsumvectorarray = LinearSumVectorArray;
  ops->nvscalevectorarray = ScaleVectorArray;
  ops->nvconstvectorarray = ConstVectorArray;
  ops->nvwrmsnormvectorarray = WrmsNormVectorArray<kBlocked>;
  ops->nvwrmsnormmaskvectorarray = WrmsNormMaskVectorArray<kBlocked>;
  // nvscaleaddmultivectorarray and nvlinearcombinationvectorarray (sensitivity solvers only) stay
  // as they are; SUNDIALS' fallbacks for them call the fused kernels above.

  ops->nvdotprodlocal = DotProd<kBlocked>;
  ops->nvmaxnormlocal = MaxNorm;
  ops->nvminlocal = Min;
  ops->nvl1normlocal = L1Norm<kBlocked>;
  ops->nvinvtestlocal = InvTest;
  ops->nvconstrmasklocal = ConstrMask;
  ops->nvminquotientlocal = MinQuotient;
  ops->nvwsqrsumlocal = WSqrSum<kBlocked>;
  ops->nvwsqrsummasklocal = WSqrSumMask<kBlocked>;
  ops->nvdotprodmultilocal = DotProdMulti<kBlocked>;
}

}  // namespace

void InstallFastKernels(N_Vector v, ReductionOrder order) {
  if (order == ReductionOrder::kBlocked) {
    Install<true>(v->ops);
  } else {
    Install<false>(v->ops);
  }
}

bool HasFastKernels(N_Vector v) { return v->ops->nvlinearsum == LinearSum; }

}  // namespace netdae::sim
