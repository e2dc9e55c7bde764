// tests/unit/sim/nonlinear_solver_test.cc: Solve (KINSOL + KLU) on small sparse systems with known
// roots, on one without a root, and with callbacks that fail.
#include "solver/sim/nonlinear_solver.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include "core/base/error.h"
#include "solver/sim/jacobian_check.h"

namespace netdae::sim {
namespace {

// A tridiagonal nonlinear system (a discretized Bratu-like problem):
//   G_i = 2 x_i - x_{i-1} - x_{i+1} + h^2 (exp(x_i) - c_i) = 0,
// with c_i chosen so that x_i = sin(pi (i + 1) / (n + 1)) is the root.
class Tridiagonal final : public NonlinearSystem {
 public:
  explicit Tridiagonal(int n) : n_(n), h2_(1.0 / ((n + 1.0) * (n + 1.0))) {
    pattern_.n = n;
    pattern_.colptr.push_back(0);
    for (int j = 0; j < n; ++j) {
      for (int i = std::max(0, j - 1); i <= std::min(n - 1, j + 1); ++i)
        pattern_.rowind.push_back(i);
      pattern_.colptr.push_back(static_cast<int64_t>(pattern_.rowind.size()));
    }
    for (int i = 0; i < n; ++i) root_.push_back(std::sin(M_PI * (i + 1) / (n + 1.0)));
    for (int i = 0; i < n; ++i) {
      const double lap =
          2.0 * root_[i] - (i > 0 ? root_[i - 1] : 0.0) - (i < n - 1 ? root_[i + 1] : 0.0);
      c_.push_back(lap / h2_ + std::exp(root_[i]));
    }
  }
  int Size() const override { return n_; }
  int Residual(const double* x, double* r) override {
    for (int i = 0; i < n_; ++i) {
      r[i] = 2.0 * x[i] - (i > 0 ? x[i - 1] : 0.0) - (i < n_ - 1 ? x[i + 1] : 0.0) +
             h2_ * (std::exp(x[i]) - c_[i]);
    }
    return kOk;
  }
  int Jacobian(const double* x, double* v) override {
    for (int j = 0; j < n_; ++j) {
      int64_t p = pattern_.colptr[j];
      for (int i = std::max(0, j - 1); i <= std::min(n_ - 1, j + 1); ++i, ++p) {
        v[p] = (i == j) ? 2.0 + h2_ * std::exp(x[j]) : -1.0;
      }
    }
    return kOk;
  }
  const SparsityPattern& Pattern() const override { return pattern_; }
  const std::vector<double>& Root() const { return root_; }

 private:
  int n_;
  double h2_;
  std::vector<double> root_, c_;
  SparsityPattern pattern_;
};

TEST(SimNonlinearSolver, TestSystemJacobiansMatchFiniteDifferences) {
  Tridiagonal system(7);
  const std::vector<double> x = {0.1, -0.2, 0.3, 0.5, 1.0, -1.0, 2.0};
  const JacobianCheckResult r = CheckJacobian(system, x);
  EXPECT_TRUE(r.ok(1e-7)) << r.Describe();
}

TEST(SimNonlinearSolver, FindsTheRootOfASparseSystem) {
  Tridiagonal system(50);
  std::vector<double> x(50, 0.0);
  // The residual carries a factor h^2 = 4e-4: KINSOL's default tolerance (6e-6 on max |G|) would
  // leave x wrong in the fifth digit.
  NonlinearOptions options;
  options.fnorm_tol = 1e-12;
  const SolveResult r = Solve(system, x.data(), options);
  ASSERT_TRUE(r.converged) << r.flag_name << ": " << r.message;
  EXPECT_TRUE(r.flag_name == "KIN_SUCCESS" || r.flag_name == "KIN_STEP_LT_STPTOL") << r.flag_name;
  for (int i = 0; i < 50; ++i) EXPECT_NEAR(x[i], system.Root()[i], 1e-8) << i;
  EXPECT_GT(r.iterations, 0);
  EXPECT_GT(r.jacobian_evals, 0);
  EXPECT_GT(r.initial_max_norm, r.final_max_norm);
  EXPECT_LE(r.final_max_norm, r.fnorm_tol);
  EXPECT_GE(r.initial_l2_norm, r.initial_max_norm);
  std::printf("tridiagonal n=50: %s, %ld iterations, ||G|| max %.2e -> %.2e, l2 %.2e -> %.2e\n",
              r.flag_name.c_str(), r.iterations, r.initial_max_norm, r.final_max_norm,
              r.initial_l2_norm, r.final_l2_norm);
}

// Two unknowns, strongly nonlinear: x^2 + y^2 = 4, exp(x) + y = 1; root near (-1.8163, 0.8374).
class Circle final : public NonlinearSystem {
 public:
  explicit Circle(double radius2) : radius2_(radius2) {
    pattern_.n = 2;
    pattern_.colptr = {0, 2, 4};
    pattern_.rowind = {0, 1, 0, 1};
  }
  int Size() const override { return 2; }
  int Residual(const double* x, double* r) override {
    r[0] = x[0] * x[0] + x[1] * x[1] - radius2_;
    r[1] = std::exp(x[0]) + x[1] - 1.0;
    return kOk;
  }
  int Jacobian(const double* x, double* v) override {
    v[0] = 2.0 * x[0];
    v[1] = std::exp(x[0]);
    v[2] = 2.0 * x[1];
    v[3] = 1.0;
    return kOk;
  }
  const SparsityPattern& Pattern() const override { return pattern_; }

 private:
  double radius2_;
  SparsityPattern pattern_;
};

TEST(SimNonlinearSolver, LineSearchFromAFarGuess) {
  Circle system(4.0);
  double x[2] = {-4.0, 4.0};
  NonlinearOptions options;
  options.fnorm_tol = 1e-12;
  const SolveResult r = Solve(system, x, options);
  ASSERT_TRUE(r.converged) << r.flag_name << ": " << r.message;
  EXPECT_NEAR(x[0] * x[0] + x[1] * x[1], 4.0, 1e-12);
  EXPECT_NEAR(std::exp(x[0]) + x[1], 1.0, 1e-12);
  EXPECT_GT(r.backtracks + r.iterations, 3);
}

TEST(SimNonlinearSolver, ReportsFailureWithoutARoot) {
  // x^2 + y^2 = -1 has no real solution.
  Circle system(-1.0);
  double x[2] = {0.5, 0.5};
  NonlinearOptions options;
  options.max_iterations = 50;
  const SolveResult r = Solve(system, x, options);
  EXPECT_FALSE(r.converged);
  EXPECT_TRUE(std::isfinite(x[0]) && std::isfinite(x[1]));
  EXPECT_GT(r.final_max_norm, r.fnorm_tol);
  EXPECT_FALSE(r.flag_name.empty());
  std::printf("no root: %s after %ld iterations, final ||G||max %.3e: %s\n", r.flag_name.c_str(),
              r.iterations, r.final_max_norm, r.message.c_str());
}

TEST(SimNonlinearSolver, InitialGuessAlreadySolved) {
  Tridiagonal system(5);
  std::vector<double> x = system.Root();
  const SolveResult r = Solve(system, x.data());
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.flag_name, "KIN_INITIAL_GUESS_OK");
  EXPECT_EQ(r.iterations, 0);
}

TEST(SimNonlinearSolver, ScalingAndFullNewtonSteps) {
  Tridiagonal system(20);
  std::vector<double> x(20, 0.5);
  NonlinearOptions options;
  options.line_search = false;
  options.f_scale.assign(20, 10.0);
  options.x_scale.assign(20, 2.0);
  options.fnorm_tol = 1e-10;
  const SolveResult r = Solve(system, x.data(), options);
  ASSERT_TRUE(r.converged) << r.flag_name << ": " << r.message;
  EXPECT_LE(r.final_max_norm, 1e-10);
  for (int i = 0; i < 20; ++i) EXPECT_NEAR(x[i], system.Root()[i], 1e-8);
}

class ThrowingSystem final : public NonlinearSystem {
 public:
  ThrowingSystem() {
    pattern_.n = 1;
    pattern_.colptr = {0, 1};
    pattern_.rowind = {0};
  }
  int Size() const override { return 1; }
  int Residual(const double* x, double* r) override {
    if (++calls_ > 2) throw std::runtime_error("residual exploded");
    r[0] = x[0] * x[0] - 2.0;
    return kOk;
  }
  int Jacobian(const double* x, double* v) override {
    v[0] = 2.0 * x[0];
    return kOk;
  }
  const SparsityPattern& Pattern() const override { return pattern_; }

 private:
  int calls_ = 0;
  SparsityPattern pattern_;
};

TEST(SimNonlinearSolver, ExceptionInACallbackIsReportedNotThrown) {
  ThrowingSystem system;
  double x = 10.0;
  SolveResult r;
  EXPECT_NO_THROW(r = Solve(system, &x));
  EXPECT_FALSE(r.converged);
  EXPECT_NE(r.message.find("residual exploded"), std::string::npos) << r.message;
}

TEST(SimNonlinearSolver, RejectsMismatchedOptions) {
  Tridiagonal system(4);
  std::vector<double> x(4, 0.0);
  NonlinearOptions options;
  options.f_scale = {1.0, 2.0};
  EXPECT_THROW(Solve(system, x.data(), options), Error);
}

}  // namespace
}  // namespace netdae::sim
