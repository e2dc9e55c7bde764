// tests/unit/sim/reduced_klu_test.cc: the derivative-chain elimination plan (which rows qualify,
// the reduced pattern) and the reduced KLU solver against a dense LU of the full matrix.
#include "solver/sim/reduced_klu.h"

#include <gtest/gtest.h>
#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "solver/sim/csc_matrix.h"
#include "solver/sim/sundials_raii.h"

namespace netdae::sim {
namespace {

// CSC pattern from per-column row lists (sorted here).
SparsityPattern Pattern(int n, std::vector<std::vector<int>> rows_of_col) {
  SparsityPattern p;
  p.n = n;
  p.colptr.push_back(0);
  for (auto& rows : rows_of_col) {
    std::sort(rows.begin(), rows.end());
    for (int r : rows) p.rowind.push_back(r);
    p.colptr.push_back(static_cast<int64_t>(p.rowind.size()));
  }
  return p;
}

std::vector<std::vector<int>> Columns(const SparsityPattern& p) {
  std::vector<std::vector<int>> out(p.n);
  for (int c = 0; c < p.n; ++c)
    for (int64_t k = p.colptr[c]; k < p.colptr[c + 1]; ++k) out[c].push_back(static_cast<int>(p.rowind[k]));
  return out;
}

// Two masses on springs: unknowns x1 x2 v1 v2; rows 0, 1 are x' = v, rows 2, 3 the dynamics (each
// reads both positions and its own speed).
SparsityPattern TwoMasses() { return Pattern(4, {{0, 2, 3}, {1, 2, 3}, {0, 2}, {1, 3}}); }

TEST(ReductionPlan, EliminatesThePositionsAndFoldsTheirColumnsIntoTheSpeeds) {
  const std::vector<int> candidates = {0, 1};
  const ReductionPlan p = ReductionPlan::Make(TwoMasses(), candidates);
  ASSERT_EQ(p.links.size(), 2u);
  EXPECT_EQ(p.links[0].row, 0);
  EXPECT_EQ(p.links[0].other, 2);
  EXPECT_EQ(p.links[1].row, 1);
  EXPECT_EQ(p.links[1].other, 3);
  EXPECT_EQ(p.m, 2);
  EXPECT_EQ(p.full_index, (std::vector<int>{2, 3}));
  EXPECT_EQ(p.reduced_index, (std::vector<int>{-1, -1, 0, 1}));
  // Speed v1 (reduced 0) gains rows 2 and 3 of x1's column: a full 2 x 2 pattern.
  EXPECT_EQ(Columns(p.pattern), (std::vector<std::vector<int>>{{0, 1}, {0, 1}}));
  EXPECT_EQ(p.fill.size(), 4u);
  EXPECT_EQ(p.rhs.size(), 4u);
}

TEST(ReductionPlan, RejectsRowsThatDoNotQualify) {
  // Unknowns x v a u. Row 0: x' = v (qualifies). Row 1: v' = a, but v is row 0's kept column.
  // Row 2 has three entries. Row 3 reads only u and x, no diagonal pivot.
  const SparsityPattern full = Pattern(4, {{0, 2, 3}, {0, 1, 2}, {1, 2}, {2, 3}});
  const std::vector<int> candidates = {0, 1, 2, 3, 7, -1};
  const ReductionPlan p = ReductionPlan::Make(full, candidates);
  ASSERT_EQ(p.links.size(), 1u);
  EXPECT_EQ(p.links[0].row, 0);
  EXPECT_EQ(p.links[0].other, 1);
  EXPECT_EQ(p.m, 3);

  // A chain x' = v, v' = a taken the other way round: v goes first, then x's kept column would be
  // the eliminated v, so x stays.
  const SparsityPattern chain = Pattern(3, {{0, 2}, {0, 1, 2}, {1, 2}});
  const std::vector<int> backwards = {1, 0};
  const ReductionPlan q = ReductionPlan::Make(chain, backwards);
  ASSERT_EQ(q.links.size(), 1u);
  EXPECT_EQ(q.links[0].row, 1);
  EXPECT_EQ(q.links[0].other, 2);

  EXPECT_TRUE(ReductionPlan::Make(full, std::vector<int>{}).links.empty());
}

// A random sparse system: the first n_links rows are links x_k' = f(y_j) (entries -cj and a random
// slope), the rest random with a dominant diagonal.
struct RandomSystem {
  int n = 0;
  SparsityPattern pattern;
  std::vector<double> values;  // in pattern order
  std::vector<int> links;
};

RandomSystem MakeRandom(int n, int n_links, double cj, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::bernoulli_distribution dense(0.15);
  std::vector<std::vector<bool>> nz(n, std::vector<bool>(n, false));  // nz[row][col]
  for (int k = 0; k < n_links; ++k) {
    nz[k][k] = true;
    nz[k][n_links + (k * 7) % (n - n_links)] = true;
  }
  for (int r = n_links; r < n; ++r) {
    nz[r][r] = true;
    for (int c = 0; c < n; ++c)
      if (dense(rng)) nz[r][c] = true;
  }
  RandomSystem s;
  s.n = n;
  std::vector<std::vector<int>> cols(n);
  for (int c = 0; c < n; ++c)
    for (int r = 0; r < n; ++r)
      if (nz[r][c]) cols[c].push_back(r);
  s.pattern = Pattern(n, cols);
  for (int c = 0; c < n; ++c) {
    for (int r : cols[c]) {
      double v = u(rng);
      if (r == c) v = r < n_links ? -cj : 4.0 + n * 0.1 + u(rng);
      s.values.push_back(v);
    }
  }
  for (int k = 0; k < n_links; ++k) s.links.push_back(k);
  return s;
}

Eigen::MatrixXd Dense(const RandomSystem& s) {
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(s.n, s.n);
  for (int c = 0; c < s.n; ++c)
    for (int64_t k = s.pattern.colptr[c]; k < s.pattern.colptr[c + 1]; ++k) a(s.pattern.rowind[k], c) = s.values[k];
  return a;
}

TEST(ReducedKlu, SolvesLikeADenseLuOfTheFullMatrix) {
  ContextPtr ctx = MakeContext();
  for (unsigned seed = 1; seed <= 5; ++seed) {
    RandomSystem s = MakeRandom(40, 15, 250.0, seed);
    ReductionPlan plan = ReductionPlan::Make(s.pattern, s.links);
    ASSERT_EQ(plan.links.size(), 15u);
    MatrixPtr a = MakeSparseMatrix(s.n, s.pattern.nnz(), ctx.get());
    WritePattern(s.pattern, a.get());
    LinearSolverPtr ls(MakeReducedKluSolver(std::move(plan), a.get(), ctx.get()));
    EXPECT_EQ(SUNLinSolGetType(ls.get()), SUNLINEARSOLVER_DIRECT);
    NVectorPtr x = MakeSerialVector(s.n, ctx.get());
    NVectorPtr b = MakeSerialVector(s.n, ctx.get());
    ASSERT_EQ(SUNLinSolInitialize(ls.get()), SUNLS_SUCCESS);
    // Twice with different values: the first setup factors, the second refactors.
    for (int round = 0; round < 2; ++round) {
      if (round == 1) {  // same pattern, other values, another cj
        std::mt19937 rng(seed + 100);
        std::uniform_real_distribution<double> u(0.5, 1.5);
        for (int c = 0; c < s.n; ++c) {
          for (int64_t k = s.pattern.colptr[c]; k < s.pattern.colptr[c + 1]; ++k) {
            const bool pivot = s.pattern.rowind[k] == c && c < static_cast<int>(s.links.size());
            s.values[k] = pivot ? -80.0 : s.values[k] * u(rng);
          }
        }
      }
      std::copy(s.values.begin(), s.values.end(), SM_DATA_S(a.get()));
      ASSERT_EQ(SUNLinSolSetup(ls.get(), a.get()), SUNLS_SUCCESS);
      std::mt19937 rng(seed);
      std::uniform_real_distribution<double> u(-1.0, 1.0);
      Eigen::VectorXd rhs(s.n);
      for (int i = 0; i < s.n; ++i) rhs[i] = u(rng);
      const Eigen::VectorXd want = Dense(s).partialPivLu().solve(rhs);
      std::copy(rhs.data(), rhs.data() + s.n, NV_DATA_S(b.get()));
      ASSERT_EQ(SUNLinSolSolve(ls.get(), a.get(), x.get(), b.get(), 0.0), SUNLS_SUCCESS);
      for (int i = 0; i < s.n; ++i)
        EXPECT_NEAR(NV_DATA_S(x.get())[i], want[i], 1e-12 * (1.0 + std::abs(want[i]))) << "seed " << seed << " i " << i;
      // In place, as IDA may call it: x and b the same vector.
      ASSERT_EQ(SUNLinSolSolve(ls.get(), a.get(), b.get(), b.get(), 0.0), SUNLS_SUCCESS);
      for (int i = 0; i < s.n; ++i) EXPECT_NEAR(NV_DATA_S(b.get())[i], want[i], 1e-12 * (1.0 + std::abs(want[i])));
    }
  }
}

TEST(ReducedKlu, AZeroPivotIsARecoverableFailure) {
  ContextPtr ctx = MakeContext();
  RandomSystem s = MakeRandom(10, 3, 1.0, 7);
  MatrixPtr a = MakeSparseMatrix(s.n, s.pattern.nnz(), ctx.get());
  WritePattern(s.pattern, a.get());
  LinearSolverPtr ls(MakeReducedKluSolver(ReductionPlan::Make(s.pattern, s.links), a.get(), ctx.get()));
  std::copy(s.values.begin(), s.values.end(), SM_DATA_S(a.get()));
  SM_DATA_S(a.get())[s.pattern.colptr[1]] = 0.0;  // entry (1, 1): link row 1's pivot
  ASSERT_EQ(s.pattern.rowind[s.pattern.colptr[1]], 1);
  ASSERT_EQ(SUNLinSolInitialize(ls.get()), SUNLS_SUCCESS);
  EXPECT_EQ(SUNLinSolSetup(ls.get(), a.get()), SUNLS_PACKAGE_FAIL_REC);
}

// Solves a x = b with ls after setting up a with `values`; returns x.
std::vector<double> SetupAndSolve(SUNLinearSolver ls, SUNMatrix a, const std::vector<double>& values,
                                  const std::vector<double>& b, SUNContext ctx, int* setup_rc) {
  std::copy(values.begin(), values.end(), SM_DATA_S(a));
  *setup_rc = SUNLinSolSetup(ls, a);
  const int n = static_cast<int>(b.size());
  NVectorPtr x = MakeSerialVector(n, ctx), bv = MakeSerialVector(n, ctx);
  std::copy(b.begin(), b.end(), NV_DATA_S(bv.get()));
  if (*setup_rc == SUNLS_SUCCESS) {
    EXPECT_EQ(SUNLinSolSolve(ls, a, x.get(), bv.get(), 0.0), SUNLS_SUCCESS);
  }
  return std::vector<double>(NV_DATA_S(x.get()), NV_DATA_S(x.get()) + n);
}

TEST(ReducedKlu, WithNothingToEliminateFactorsTheFullMatrix) {
  ContextPtr ctx = MakeContext();
  RandomSystem s = MakeRandom(30, 10, 50.0, 3);
  MatrixPtr a = MakeSparseMatrix(s.n, s.pattern.nnz(), ctx.get());
  WritePattern(s.pattern, a.get());
  const ReductionPlan plan = ReductionPlan::Make(s.pattern, std::vector<int>{});
  EXPECT_EQ(plan.m, s.n);
  LinearSolverPtr ls(MakeReducedKluSolver(plan, a.get(), ctx.get()));
  ASSERT_EQ(SUNLinSolInitialize(ls.get()), SUNLS_SUCCESS);
  std::vector<double> b(s.n);
  for (int i = 0; i < s.n; ++i) b[i] = std::cos(i);
  int rc = 0;
  const std::vector<double> x = SetupAndSolve(ls.get(), a.get(), s.values, b, ctx.get(), &rc);
  ASSERT_EQ(rc, SUNLS_SUCCESS);
  const Eigen::VectorXd want = Dense(s).partialPivLu().solve(Eigen::Map<const Eigen::VectorXd>(b.data(), s.n));
  for (int i = 0; i < s.n; ++i) EXPECT_NEAR(x[i], want[i], 1e-12 * (1.0 + std::abs(want[i])));
}

TEST(ReducedKlu, KeepsItsAnalysisAcrossReinitializationAndStartsOverWhenTheOldPivotsFail) {
  ContextPtr ctx = MakeContext();
  const SparsityPattern full = Pattern(2, {{0, 1}, {0, 1}});
  MatrixPtr a = MakeSparseMatrix(2, 4, ctx.get());
  WritePattern(full, a.get());
  LinearSolverPtr ls(MakeReducedKluSolver(ReductionPlan::Make(full, std::vector<int>{}), a.get(), ctx.get()));
  const std::vector<double> b = {1.0, 2.0};
  int rc = 0;
  // Column-major values. [[2, 1], [1, 2]]: KLU pivots on the diagonal.
  ASSERT_EQ(SUNLinSolInitialize(ls.get()), SUNLS_SUCCESS);
  std::vector<double> x = SetupAndSolve(ls.get(), a.get(), {2.0, 1.0, 1.0, 2.0}, b, ctx.get(), &rc);
  ASSERT_EQ(rc, SUNLS_SUCCESS);
  EXPECT_NEAR(x[0], 0.0, 1e-15);
  EXPECT_NEAR(x[1], 1.0, 1e-15);
  EXPECT_EQ(KluAnalyses(ls.get()), 1);
  // IDA re-initializes its solver at every restart: the analysis stays, the matrix is refactored.
  ASSERT_EQ(SUNLinSolInitialize(ls.get()), SUNLS_SUCCESS);
  x = SetupAndSolve(ls.get(), a.get(), {4.0, 1.0, 1.0, 3.0}, b, ctx.get(), &rc);
  ASSERT_EQ(rc, SUNLS_SUCCESS);
  EXPECT_NEAR(x[0], 1.0 / 11.0, 1e-15);
  EXPECT_NEAR(x[1], 7.0 / 11.0, 1e-15);
  EXPECT_EQ(KluAnalyses(ls.get()), 1);
  // [[0, 1], [1, 0]]: the old diagonal pivots meet a zero, so the solver analyses afresh.
  x = SetupAndSolve(ls.get(), a.get(), {0.0, 1.0, 1.0, 0.0}, b, ctx.get(), &rc);
  ASSERT_EQ(rc, SUNLS_SUCCESS);
  EXPECT_NEAR(x[0], 2.0, 1e-15);
  EXPECT_NEAR(x[1], 1.0, 1e-15);
  EXPECT_EQ(KluAnalyses(ls.get()), 2);
  EXPECT_EQ(KluAnalyses(nullptr), -1);
}

}  // namespace
}  // namespace netdae::sim
