// tests/unit/sim/fast_nvector_test.cc: netdae's serial N_Vector kernels against SUNDIALS' own,
// bitwise for the element-wise kernels and the sequential reductions, to rounding for the blocked.
#include "solver/sim/fast_nvector.h"

#include <gtest/gtest.h>
#include <ida/ida.h>
#include <ida/ida_ls.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "solver/sim/sundials_raii.h"

namespace netdae::sim {
namespace {

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

class SimFastNVector : public ::testing::TestWithParam<int> {
 protected:
  void SetUp() override {
    n_ = GetParam();
    ctx_ = MakeContext();
  }

  // A stock serial vector and a fast one, same random contents (sign mixed, magnitudes 1e-3..1e3,
  // with a few exact zeros so the zero-skipping kernels take both branches).
  struct Pair {
    NVectorPtr stock, fast;
  };
  Pair MakePair(ReductionOrder order, double zero_fraction = 0.1) {
    Pair p{MakeSerialVector(n_, ctx_.get()), MakeSerialVector(n_, ctx_.get())};
    InstallFastKernels(p.fast.get(), order);
    std::uniform_real_distribution<double> mag(-3.0, 3.0), unit(0.0, 1.0);
    double* s = N_VGetArrayPointer(p.stock.get());
    double* f = N_VGetArrayPointer(p.fast.get());
    for (int i = 0; i < n_; ++i) {
      double v = std::pow(10.0, mag(rng_)) * (unit(rng_) < 0.5 ? -1.0 : 1.0);
      if (unit(rng_) < zero_fraction) v = 0.0;
      s[i] = f[i] = v;
    }
    return p;
  }
  void ExpectSameData(N_Vector a, N_Vector b) {
    const double* x = N_VGetArrayPointer(a);
    const double* y = N_VGetArrayPointer(b);
    for (int i = 0; i < n_; ++i) {
      ASSERT_TRUE(SameBits(x[i], y[i])) << "entry " << i << ": " << x[i] << " vs " << y[i];
    }
  }
  // scale: the sum of the terms' magnitudes, which bounds the rounding of any summation order.
  void ExpectReduction(double stock, double fast, ReductionOrder order, double scale = 0.0) {
    if (order == ReductionOrder::kSequential) {
      EXPECT_TRUE(SameBits(stock, fast)) << stock << " vs " << fast;
    } else {
      const double bound = scale > 0 ? 2.0 * n_ * 2.3e-16 * scale : 1e-13 * std::fabs(stock);
      EXPECT_NEAR(fast, stock, bound + 1e-300) << stock << " vs " << fast;
    }
  }

  int n_ = 0;
  ContextPtr ctx_;
  std::mt19937_64 rng_{12345};
};

TEST_P(SimFastNVector, ElementwiseKernelsAreBitwiseIdentical) {
  Pair x = MakePair(ReductionOrder::kBlocked), y = MakePair(ReductionOrder::kBlocked, 0.0);
  Pair z = MakePair(ReductionOrder::kBlocked);
  const double coefs[] = {1.0, -1.0, 0.0, 2.5, -2.5, 0.3, -7.0e-3};
  for (double a : coefs) {
    for (double b : coefs) {
      N_VLinearSum_Serial(a, x.stock.get(), b, y.stock.get(), z.stock.get());
      N_VLinearSum(a, x.fast.get(), b, y.fast.get(), z.fast.get());
      ExpectSameData(z.stock.get(), z.fast.get());
      // In-place forms, which the stock kernel special-cases (axpy).
      Pair w = MakePair(ReductionOrder::kBlocked);
      N_VLinearSum_Serial(a, x.stock.get(), b, w.stock.get(), w.stock.get());
      N_VLinearSum(a, x.fast.get(), b, w.fast.get(), w.fast.get());
      ExpectSameData(w.stock.get(), w.fast.get());
      N_VLinearSum_Serial(a, w.stock.get(), b, y.stock.get(), w.stock.get());
      N_VLinearSum(a, w.fast.get(), b, y.fast.get(), w.fast.get());
      ExpectSameData(w.stock.get(), w.fast.get());
    }
    N_VScale_Serial(a, x.stock.get(), z.stock.get());
    N_VScale(a, x.fast.get(), z.fast.get());
    ExpectSameData(z.stock.get(), z.fast.get());
    N_VScale_Serial(a, z.stock.get(), z.stock.get());
    N_VScale(a, z.fast.get(), z.fast.get());
    ExpectSameData(z.stock.get(), z.fast.get());
    N_VConst_Serial(a, z.stock.get());
    N_VConst(a, z.fast.get());
    ExpectSameData(z.stock.get(), z.fast.get());
    N_VAddConst_Serial(x.stock.get(), a, z.stock.get());
    N_VAddConst(x.fast.get(), a, z.fast.get());
    ExpectSameData(z.stock.get(), z.fast.get());
    N_VCompare_Serial(std::fabs(a), x.stock.get(), z.stock.get());
    N_VCompare(std::fabs(a), x.fast.get(), z.fast.get());
    ExpectSameData(z.stock.get(), z.fast.get());
  }
  N_VProd_Serial(x.stock.get(), y.stock.get(), z.stock.get());
  N_VProd(x.fast.get(), y.fast.get(), z.fast.get());
  ExpectSameData(z.stock.get(), z.fast.get());
  N_VDiv_Serial(x.stock.get(), y.stock.get(), z.stock.get());
  N_VDiv(x.fast.get(), y.fast.get(), z.fast.get());
  ExpectSameData(z.stock.get(), z.fast.get());
  N_VAbs_Serial(x.stock.get(), z.stock.get());
  N_VAbs(x.fast.get(), z.fast.get());
  ExpectSameData(z.stock.get(), z.fast.get());
  N_VInv_Serial(y.stock.get(), z.stock.get());
  N_VInv(y.fast.get(), z.fast.get());
  ExpectSameData(z.stock.get(), z.fast.get());
  // InvTest leaves z alone where x is zero and reports whether there was one.
  N_VConst_Serial(42.0, z.stock.get());
  N_VConst(42.0, z.fast.get());
  EXPECT_EQ(N_VInvTest_Serial(x.stock.get(), z.stock.get()),
            N_VInvTest(x.fast.get(), z.fast.get()));
  ExpectSameData(z.stock.get(), z.fast.get());
  EXPECT_EQ(N_VInvTest_Serial(y.stock.get(), z.stock.get()),
            N_VInvTest(y.fast.get(), z.fast.get()));
  ExpectSameData(z.stock.get(), z.fast.get());
}

TEST_P(SimFastNVector, ConstraintKernelsMatch) {
  Pair x = MakePair(ReductionOrder::kBlocked), c = MakePair(ReductionOrder::kBlocked);
  Pair m = MakePair(ReductionOrder::kBlocked);
  const double codes[] = {0.0, 1.0, -1.0, 2.0, -2.0};
  double* cs = N_VGetArrayPointer(c.stock.get());
  double* cf = N_VGetArrayPointer(c.fast.get());
  for (int i = 0; i < n_; ++i) cs[i] = cf[i] = codes[i % 5];
  EXPECT_EQ(N_VConstrMask_Serial(c.stock.get(), x.stock.get(), m.stock.get()),
            N_VConstrMask(c.fast.get(), x.fast.get(), m.fast.get()));
  ExpectSameData(m.stock.get(), m.fast.get());
  // All satisfied: x = |x| + 1 against codes 0, 1, 2.
  for (int i = 0; i < n_; ++i) cs[i] = cf[i] = std::fabs(codes[i % 5]);
  N_VAbs_Serial(x.stock.get(), x.stock.get());
  N_VAbs(x.fast.get(), x.fast.get());
  EXPECT_EQ(N_VConstrMask_Serial(c.stock.get(), x.stock.get(), m.stock.get()),
            N_VConstrMask(c.fast.get(), x.fast.get(), m.fast.get()));
  ExpectSameData(m.stock.get(), m.fast.get());
  // MinQuotient skips zero denominators (c has zeros at every fifth entry).
  EXPECT_TRUE(SameBits(N_VMinQuotient_Serial(x.stock.get(), c.stock.get()),
                       N_VMinQuotient(x.fast.get(), c.fast.get())));
  N_VConst_Serial(0.0, c.stock.get());
  N_VConst(0.0, c.fast.get());
  EXPECT_TRUE(SameBits(N_VMinQuotient_Serial(x.stock.get(), c.stock.get()),
                       N_VMinQuotient(x.fast.get(), c.fast.get())));
}

TEST_P(SimFastNVector, ReductionsMatchInBothOrders) {
  for (ReductionOrder order : {ReductionOrder::kSequential, ReductionOrder::kBlocked}) {
    SCOPED_TRACE(order == ReductionOrder::kSequential ? "sequential" : "blocked");
    Pair x = MakePair(order), w = MakePair(order, 0.0), id = MakePair(order);
    double abs_dot = 0.0;
    for (int i = 0; i < n_; ++i) {
      abs_dot +=
          std::fabs(N_VGetArrayPointer(x.stock.get())[i] * N_VGetArrayPointer(w.stock.get())[i]);
    }
    ExpectReduction(N_VDotProd_Serial(x.stock.get(), w.stock.get()),
                    N_VDotProd(x.fast.get(), w.fast.get()), order, abs_dot);
    ExpectReduction(N_VWrmsNorm_Serial(x.stock.get(), w.stock.get()),
                    N_VWrmsNorm(x.fast.get(), w.fast.get()), order);
    ExpectReduction(N_VWrmsNormMask_Serial(x.stock.get(), w.stock.get(), id.stock.get()),
                    N_VWrmsNormMask(x.fast.get(), w.fast.get(), id.fast.get()), order);
    ExpectReduction(N_VWL2Norm_Serial(x.stock.get(), w.stock.get()),
                    N_VWL2Norm(x.fast.get(), w.fast.get()), order);
    ExpectReduction(N_VL1Norm_Serial(x.stock.get()), N_VL1Norm(x.fast.get()), order);
    ExpectReduction(N_VWSqrSumLocal_Serial(x.stock.get(), w.stock.get()),
                    N_VWSqrSumLocal(x.fast.get(), w.fast.get()), order);
    ExpectReduction(N_VWSqrSumMaskLocal_Serial(x.stock.get(), w.stock.get(), id.stock.get()),
                    N_VWSqrSumMaskLocal(x.fast.get(), w.fast.get(), id.fast.get()), order);
    // Max and min involve no rounding: identical in both orders.
    EXPECT_TRUE(SameBits(N_VMaxNorm_Serial(x.stock.get()), N_VMaxNorm(x.fast.get())));
    EXPECT_TRUE(SameBits(N_VMin_Serial(x.stock.get()), N_VMin(x.fast.get())));
    // The definition, independently: sqrt(sum (x w)^2 / n).
    const double* xd = N_VGetArrayPointer(x.fast.get());
    const double* wd = N_VGetArrayPointer(w.fast.get());
    long double sum = 0;
    for (int i = 0; i < n_; ++i) sum += static_cast<long double>(xd[i] * wd[i]) * (xd[i] * wd[i]);
    EXPECT_NEAR(N_VWrmsNorm(x.fast.get(), w.fast.get()), std::sqrt(static_cast<double>(sum / n_)),
                1e-13 * std::sqrt(static_cast<double>(sum / n_)));
  }
}

// The fused operations against SUNDIALS' own fallback (stock vectors leave them disabled, so the
// generic N_VLinearCombination etc. run as IDA would run them) and against the stock fused ones.
TEST_P(SimFastNVector, FusedAndArrayOperationsMatchTheFallbacks) {
  const ReductionOrder order = ReductionOrder::kSequential;
  constexpr int kMax = 7;
  std::vector<Pair> xs;
  for (int j = 0; j < kMax; ++j) xs.push_back(MakePair(order));
  Pair z = MakePair(order);
  double c[kMax] = {1.0, -0.5, 2.0, 1.0 / 3.0, -1.0, 0.25, 7.0};
  for (int nv = 1; nv <= kMax; ++nv) {
    SCOPED_TRACE("nv = " + std::to_string(nv));
    std::vector<N_Vector> xs_stock, xs_fast;
    for (int j = 0; j < nv; ++j) {
      xs_stock.push_back(xs[j].stock.get());
      xs_fast.push_back(xs[j].fast.get());
    }
    ASSERT_EQ(N_VLinearCombination(nv, c, xs_stock.data(), z.stock.get()), 0);
    ASSERT_EQ(N_VLinearCombination(nv, c, xs_fast.data(), z.fast.get()), 0);
    ExpectSameData(z.stock.get(), z.fast.get());
    // z aliasing X[0], as IDA uses it.
    Pair w = MakePair(order);
    xs_stock[0] = w.stock.get();
    xs_fast[0] = w.fast.get();
    ASSERT_EQ(N_VLinearCombination(nv, c, xs_stock.data(), w.stock.get()), 0);
    ASSERT_EQ(N_VLinearCombination(nv, c, xs_fast.data(), w.fast.get()), 0);
    ExpectSameData(w.stock.get(), w.fast.get());
    // The stock fused kernel itself.
    xs_stock[0] = xs[0].stock.get();
    xs_fast[0] = xs[0].fast.get();
    ASSERT_EQ(N_VLinearCombination_Serial(nv, c, xs_stock.data(), z.stock.get()), 0);
    ASSERT_EQ(N_VLinearCombination(nv, c, xs_fast.data(), z.fast.get()), 0);
    ExpectSameData(z.stock.get(), z.fast.get());

    // ScaleAddMulti: Z[j] = c[j] x + Y[j], separate outputs and in place.
    std::vector<Pair> ys, zs;
    std::vector<N_Vector> ys_stock, ys_fast, zs_stock, zs_fast;
    for (int j = 0; j < nv; ++j) {
      ys.push_back(MakePair(order));
      zs.push_back(MakePair(order));
      ys_stock.push_back(ys[j].stock.get());
      ys_fast.push_back(ys[j].fast.get());
      zs_stock.push_back(zs[j].stock.get());
      zs_fast.push_back(zs[j].fast.get());
    }
    ASSERT_EQ(N_VScaleAddMulti(nv, c, xs[0].stock.get(), ys_stock.data(), zs_stock.data()), 0);
    ASSERT_EQ(N_VScaleAddMulti(nv, c, xs[0].fast.get(), ys_fast.data(), zs_fast.data()), 0);
    for (int j = 0; j < nv; ++j) ExpectSameData(zs[j].stock.get(), zs[j].fast.get());
    ASSERT_EQ(N_VScaleAddMulti(nv, c, xs[0].stock.get(), ys_stock.data(), ys_stock.data()), 0);
    ASSERT_EQ(N_VScaleAddMulti(nv, c, xs[0].fast.get(), ys_fast.data(), ys_fast.data()), 0);
    for (int j = 0; j < nv; ++j) ExpectSameData(ys[j].stock.get(), ys[j].fast.get());

    // Vector-array forms.
    double dots_stock[kMax], dots_fast[kMax], norms_stock[kMax], norms_fast[kMax];
    ASSERT_EQ(N_VDotProdMulti(nv, xs[0].stock.get(), ys_stock.data(), dots_stock), 0);
    ASSERT_EQ(N_VDotProdMulti(nv, xs[0].fast.get(), ys_fast.data(), dots_fast), 0);
    ASSERT_EQ(N_VWrmsNormVectorArray(nv, xs_stock.data(), ys_stock.data(), norms_stock), 0);
    ASSERT_EQ(N_VWrmsNormVectorArray(nv, xs_fast.data(), ys_fast.data(), norms_fast), 0);
    for (int j = 0; j < nv; ++j) {
      EXPECT_TRUE(SameBits(dots_stock[j], dots_fast[j]));
      EXPECT_TRUE(SameBits(norms_stock[j], norms_fast[j]));
    }
    ASSERT_EQ(N_VWrmsNormMaskVectorArray(nv, xs_stock.data(), ys_stock.data(), z.stock.get(),
                                         norms_stock),
              0);
    ASSERT_EQ(
        N_VWrmsNormMaskVectorArray(nv, xs_fast.data(), ys_fast.data(), z.fast.get(), norms_fast),
        0);
    for (int j = 0; j < nv; ++j) EXPECT_TRUE(SameBits(norms_stock[j], norms_fast[j]));
    for (double a : {1.0, -1.0, 0.5}) {
      for (double b : {1.0, -1.0, 0.5, -0.5}) {
        ASSERT_EQ(
            N_VLinearSumVectorArray(nv, a, xs_stock.data(), b, ys_stock.data(), zs_stock.data()),
            0);
        ASSERT_EQ(N_VLinearSumVectorArray(nv, a, xs_fast.data(), b, ys_fast.data(), zs_fast.data()),
                  0);
        for (int j = 0; j < nv; ++j) ExpectSameData(zs[j].stock.get(), zs[j].fast.get());
      }
    }
    ASSERT_EQ(N_VScaleVectorArray(nv, c, xs_stock.data(), zs_stock.data()), 0);
    ASSERT_EQ(N_VScaleVectorArray(nv, c, xs_fast.data(), zs_fast.data()), 0);
    for (int j = 0; j < nv; ++j) ExpectSameData(zs[j].stock.get(), zs[j].fast.get());
    ASSERT_EQ(N_VConstVectorArray(nv, 3.5, zs_stock.data()), 0);
    ASSERT_EQ(N_VConstVectorArray(nv, 3.5, zs_fast.data()), 0);
    for (int j = 0; j < nv; ++j) ExpectSameData(zs[j].stock.get(), zs[j].fast.get());
  }
}

INSTANTIATE_TEST_SUITE_P(Lengths, SimFastNVector, ::testing::Values(1, 3, 4, 7, 64, 1001));

TEST(SimFastNVectorInstall, ClonesInheritTheKernels) {
  ContextPtr ctx = MakeContext();
  NVectorPtr v = MakeSerialVector(10, ctx.get());
  EXPECT_FALSE(HasFastKernels(v.get()));
  InstallFastKernels(v.get());
  EXPECT_TRUE(HasFastKernels(v.get()));
  NVectorPtr clone(N_VClone(v.get()));
  ASSERT_TRUE(clone);
  EXPECT_TRUE(HasFastKernels(clone.get()));
  // The clone has its own ops table: changing it leaves the original alone.
  EXPECT_NE(clone->ops, v->ops);
  NVectorPtr empty_clone(N_VCloneEmpty(v.get()));
  EXPECT_TRUE(HasFastKernels(empty_clone.get()));
  EXPECT_EQ(N_VGetVectorID(clone.get()), SUNDIALS_NVEC_SERIAL);
}

// IDA's own internal vectors (cloned in IDAInit) carry the kernels: the residual is always
// written into one of IDA's clones, and the dense solver's DQ Jacobian perturbs clones too.
struct SeenVectors {
  long calls = 0;
  long fast_outputs = 0;
  long foreign_fast_outputs = 0;  // rr not one of the vectors the test created, and fast
  N_Vector mine[4] = {};
};

int DecayResidual(sunrealtype, N_Vector y, N_Vector yp, N_Vector r, void* data) {
  auto* seen = static_cast<SeenVectors*>(data);
  ++seen->calls;
  const bool fast = HasFastKernels(r);
  seen->fast_outputs += fast ? 1 : 0;
  bool foreign = true;
  for (N_Vector v : seen->mine) foreign = foreign && v != r;
  seen->foreign_fast_outputs += (foreign && fast) ? 1 : 0;
  N_VLinearSum(1.0, yp, 1.0, y, r);  // y' = -y
  return 0;
}

TEST(SimFastNVectorInstall, IdaInternalVectorsInheritTheKernels) {
  ContextPtr ctx = MakeContext();
  NVectorPtr y = MakeSerialVector(4, ctx.get(), /*fast_kernels=*/true);
  NVectorPtr yp = MakeSerialVector(4, ctx.get(), /*fast_kernels=*/true);
  NVectorPtr yout = MakeSerialVector(4, ctx.get(), true),
             ypout = MakeSerialVector(4, ctx.get(), true);
  N_VConst(1.0, y.get());
  N_VConst(-1.0, yp.get());
  SeenVectors seen;
  seen.mine[0] = y.get();
  seen.mine[1] = yp.get();
  seen.mine[2] = yout.get();
  seen.mine[3] = ypout.get();
  IdaMemoryPtr mem = MakeIdaMemory(ctx.get());
  ASSERT_EQ(IDAInit(mem.get(), DecayResidual, 0.0, y.get(), yp.get()), IDA_SUCCESS);
  ASSERT_EQ(IDASStolerances(mem.get(), 1e-6, 1e-8), IDA_SUCCESS);
  ASSERT_EQ(IDASetUserData(mem.get(), &seen), IDA_SUCCESS);
  MatrixPtr a(SUNDenseMatrix(4, 4, ctx.get()));
  LinearSolverPtr ls(SUNLinSol_Dense(y.get(), a.get(), ctx.get()));
  ASSERT_EQ(IDASetLinearSolver(mem.get(), ls.get(), a.get()), IDA_SUCCESS);
  double tret = 0.0;
  ASSERT_EQ(IDASolve(mem.get(), 1.0, &tret, yout.get(), ypout.get(), IDA_NORMAL), IDA_SUCCESS);
  EXPECT_NEAR(N_VGetArrayPointer(yout.get())[0], std::exp(-1.0), 1e-5);
  EXPECT_GT(seen.calls, 10);
  EXPECT_EQ(seen.fast_outputs, seen.calls);
  EXPECT_GT(seen.foreign_fast_outputs, 0);
}

}  // namespace
}  // namespace netdae::sim
