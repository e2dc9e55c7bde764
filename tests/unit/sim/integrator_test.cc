// tests/unit/sim/integrator_test.cc: Integrator (IDA + KLU) on hand-coded DaeSystems: Robertson
// against SUNDIALS' published output, an oscillator against cos, CalcIC, roots and Reinit.
#include "solver/sim/integrator.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <utility>
#include <vector>

#include "core/base/error.h"
#include "solver/sim/jacobian_check.h"
#include "tests/unit/sim/robertson_reference.h"

namespace netdae::sim {
namespace {

// CSC pattern from a dense n x n incidence (column-major bool), rows sorted.
SparsityPattern PatternFromDense(int n, const std::vector<bool>& nz) {
  SparsityPattern p;
  p.n = n;
  p.colptr.push_back(0);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      if (nz[static_cast<size_t>(j) * n + i]) p.rowind.push_back(i);
    }
    p.colptr.push_back(static_cast<int64_t>(p.rowind.size()));
  }
  return p;
}

// ---------------------------------------------------------------------------------------------
// Robertson kinetics (SUNDIALS idaRoberts_dns / idaRoberts_klu), residual exactly as coded there.
class Robertson final : public DaeSystem {
 public:
  Robertson() : pattern_(PatternFromDense(3, std::vector<bool>(9, true))) {}
  int Size() const override { return 3; }
  int Residual(double, const double* y, const double* yp, double* r) override {
    const double rate = -0.04 * y[0] + 1.0e4 * y[1] * y[2];
    r[0] = rate - yp[0];
    r[1] = -rate - 3.0e7 * y[1] * y[1] - yp[1];
    r[2] = y[0] + y[1] + y[2] - 1.0;
    return kOk;
  }
  int Jacobian(double, double cj, const double* y, const double*, double* v) override {
    // Column y1, then y2, then y3; rows 0, 1, 2 in each.
    v[0] = -0.04 - cj;
    v[1] = 0.04;
    v[2] = 1.0;
    v[3] = 1.0e4 * y[2];
    v[4] = -1.0e4 * y[2] - 6.0e7 * y[1] - cj;
    v[5] = 1.0;
    v[6] = 1.0e4 * y[1];
    v[7] = -1.0e4 * y[1];
    v[8] = 1.0;
    return kOk;
  }
  const SparsityPattern& Pattern() const override { return pattern_; }
  int NumRoots() const override { return 2; }
  int Roots(double, const double* y, const double*, double* g) override {
    g[0] = y[0] - 1.0e-4;
    g[1] = y[2] - 0.01;
    return kOk;
  }

 private:
  SparsityPattern pattern_;
};

using testdata::RobertsonRow;

// idaRoberts_klu.out as shipped with Debian's SUNDIALS 6.4.1
// (/usr/share/doc/libsundials-dev/examples/ida/serial/), identical to the v7.5.0 output quoted in
// shared/reference/SUNDIALS_idaRoberts.md.
constexpr RobertsonRow kRobertsonKlu[] = {
    {4.0e-01, 9.8517e-01, 3.3864e-05, 1.4794e-02}, {4.0e+00, 9.0553e-01, 2.2406e-05, 9.4452e-02},
    {4.0e+01, 7.1579e-01, 9.1838e-06, 2.8420e-01}, {4.0e+02, 4.5044e-01, 3.2218e-06, 5.4956e-01},
    {4.0e+03, 1.8320e-01, 8.9444e-07, 8.1680e-01}, {4.0e+04, 3.8992e-02, 1.6221e-07, 9.6101e-01},
    {4.0e+05, 4.9369e-03, 1.9842e-08, 9.9506e-01}, {4.0e+06, 5.1693e-04, 2.0688e-09, 9.9948e-01},
    {4.0e+07, 5.2043e-05, 2.0818e-10, 9.9995e-01}, {4.0e+08, 5.2113e-06, 2.0845e-11, 9.9999e-01},
    {4.0e+09, 5.2515e-07, 2.1006e-12, 1.0000e+00}, {4.0e+10, 5.1251e-08, 2.0500e-13, 1.0000e+00},
};

// High-accuracy solution (tests/unit/sim/robertson_reference.h).
constexpr const auto& kRobertsonExact = testdata::kRobertsonRadau;

struct RobertsonRun {
  std::vector<RobertsonRow> outputs;
  std::vector<std::pair<double, std::vector<int>>> roots;
  IntegratorStats stats;
};

// reuse_jacobian off: the published output comes from IDA evaluating the Jacobian at every setup.
RobertsonRun RunRobertson(bool fast_kernels, bool reuse_jacobian = false) {
  Robertson system;
  IntegratorOptions options;
  options.reuse_jacobian = reuse_jacobian;
  options.rtol = 1.0e-4;
  options.atol_per_variable = {1.0e-8, 1.0e-6, 1.0e-6};
  options.fast_kernels = fast_kernels;
  // idaRoberts leaves every other setting at IDA's default, including mxstep = 500.
  options.max_num_steps = 500;
  const std::vector<double> y0 = {1.0, 0.0, 0.0}, yp0 = {-0.04, 0.04, 0.0};
  Integrator integrator(system, 0.0, y0, yp0, {}, options);
  RobertsonRun run;
  double y[3], yp[3];
  double tout = 0.4;
  for (int iout = 0; iout < 12;) {
    const AdvanceResult r = integrator.AdvanceTo(tout, y, yp);
    EXPECT_TRUE(r.ok()) << r.flag_name << ": " << r.message;
    if (!r.ok()) break;
    if (r.status == AdvanceStatus::kRootFound) {
      run.roots.emplace_back(r.t, r.roots);
      continue;
    }
    EXPECT_EQ(r.status, AdvanceStatus::kReachedTout);
    EXPECT_EQ(r.t, tout);
    run.outputs.push_back({r.t, y[0], y[1], y[2]});
    ++iout;
    tout *= 10.0;
  }
  run.stats = integrator.Stats();
  return run;
}

TEST(SimIntegratorRobertson, MatchesPublishedOutputAndRoots) {
  const RobertsonRun run = RunRobertson(/*fast_kernels=*/true);
  ASSERT_EQ(run.outputs.size(), 12u);
  std::printf(
      "      t        y1 (ours)     published    rel.diff | y3 (ours)   published  rel.diff\n");
  double max_rel_early = 0.0, max_rel_all_y1 = 0.0, max_wrms = 0.0;
  for (size_t k = 0; k < run.outputs.size(); ++k) {
    const RobertsonRow& ours = run.outputs[k];
    const RobertsonRow& pub = kRobertsonKlu[k];
    const RobertsonRow& ex = kRobertsonExact[k];
    ASSERT_EQ(ours.t, pub.t);
    const double rel1 = std::fabs(ours.y1 - pub.y1) / pub.y1;
    const double rel2 = std::fabs(ours.y2 - pub.y2) / pub.y2;
    const double rel3 = std::fabs(ours.y3 - pub.y3) / pub.y3;
    std::printf("%10.1e  %.5e  %.4e  %.1e | %.5e  %.4e  %.1e\n", ours.t, ours.y1, pub.y1, rel1,
                ours.y3, pub.y3, rel3);
    // 1e-3 relative is a few units in the fifth printed digit.
    EXPECT_LT(rel1, 1e-3) << "y1 at t = " << ours.t;
    EXPECT_LT(rel2, 1e-3) << "y2 at t = " << ours.t;
    EXPECT_LT(rel3, 1e-3) << "y3 at t = " << ours.t;
    if (ours.t <= 4e5) max_rel_early = std::max({max_rel_early, rel1, rel2, rel3});
    max_rel_all_y1 = std::max(max_rel_all_y1, rel1);
    // SUNDIALS' own acceptance (check_ans): WRMS of the error against the accurate solution with
    // weights 1 / (rtol |ref| + 10 atol) below 1.
    const double atol[3] = {1e-8, 1e-6, 1e-6};
    const double ref[3] = {ex.y1, ex.y2, ex.y3}, got[3] = {ours.y1, ours.y2, ours.y3};
    double sum = 0.0;
    for (int i = 0; i < 3; ++i) {
      const double e = (got[i] - ref[i]) / (1e-4 * std::fabs(ref[i]) + 10.0 * atol[i]);
      sum += e * e;
    }
    const double wrms = std::sqrt(sum / 3.0);
    max_wrms = std::max(max_wrms, wrms);
    // check_ans applies it at the final time only; at intermediate times the published output
    // itself reaches 1.4 (rtol = 1e-4 allows no better), so only gross errors fail there.
    EXPECT_LT(wrms, k + 1 == run.outputs.size() ? 1.0 : 2.0) << "t = " << ours.t;
  }
  std::printf(
      "max rel. diff vs published up to 4e5: %.2e; y1 over all outputs: %.2e; "
      "max check_ans WRMS vs accurate: %.3f\n",
      max_rel_early, max_rel_all_y1, max_wrms);

  // Roots: y3 = 0.01 rising near 0.264, then y1 = 1e-4 falling near 2.08e7.
  ASSERT_EQ(run.roots.size(), 2u);
  EXPECT_NEAR(run.roots[0].first, 2.6402e-01, 1e-3 * 2.6402e-01);
  EXPECT_NEAR(run.roots[0].first, 0.26401907819, 1e-3 * 0.264);
  EXPECT_EQ(run.roots[0].second, (std::vector<int>{0, 1}));
  EXPECT_NEAR(run.roots[1].first, 2.0801e+07, 1e-3 * 2.0801e+07);
  EXPECT_NEAR(run.roots[1].first, 2.0795496883e7, 2e-3 * 2.08e7);
  EXPECT_EQ(run.roots[1].second, (std::vector<int>{-1, 0}));
  std::printf(
      "roots: t = %.6e %s, t = %.6e %s (published 2.6402e-01, 2.0801e+07; accurate "
      "0.26401907819, 2.0795496883e7)\n",
      run.roots[0].first, "[0 1]", run.roots[1].first, "[-1 0]");
  std::printf(
      "stats: steps %ld, residual evals %ld, jacobian evals %ld, nonlinear iters %ld, "
      "conv fails %ld, error test fails %ld, root evals %ld, last order %d, last step %.4e\n",
      run.stats.steps, run.stats.residual_evals, run.stats.jacobian_evals,
      run.stats.nonlinear_iterations, run.stats.nonlinear_conv_failures,
      run.stats.error_test_failures, run.stats.root_evals, run.stats.last_order,
      run.stats.last_step);
  EXPECT_GT(run.stats.steps, 100);
  EXPECT_GT(run.stats.jacobian_evals, 0);
  EXPECT_GT(run.stats.root_evals, 0);
}

// With the iteration matrix rebuilt from saved dF/dy and dF/dy' (the default), the trajectory
// departs from the published one within the tolerance (y1 = 5.8e-8 at t = 4e10 against 5.1e-8,
// atol 1e-8), so the check is SUNDIALS' own acceptance against the accurate solution.
TEST(SimIntegratorRobertson, ReusedJacobianPartsMeetSundialsAcceptance) {
  const RobertsonRun run = RunRobertson(/*fast_kernels=*/true, /*reuse_jacobian=*/true);
  ASSERT_EQ(run.outputs.size(), 12u);
  const double atol[3] = {1e-8, 1e-6, 1e-6};
  for (size_t k = 0; k < run.outputs.size(); ++k) {
    const RobertsonRow& ours = run.outputs[k];
    const RobertsonRow& ex = kRobertsonExact[k];
    const double ref[3] = {ex.y1, ex.y2, ex.y3}, got[3] = {ours.y1, ours.y2, ours.y3};
    double sum = 0.0;
    for (int i = 0; i < 3; ++i) {
      const double e = (got[i] - ref[i]) / (1e-4 * std::fabs(ref[i]) + 10.0 * atol[i]);
      sum += e * e;
    }
    EXPECT_LT(std::sqrt(sum / 3.0), k + 1 == run.outputs.size() ? 1.0 : 2.0) << "t = " << ours.t;
  }
  ASSERT_EQ(run.roots.size(), 2u);
  EXPECT_NEAR(run.roots[0].first, 0.26401907819, 1e-3 * 0.264);
  EXPECT_NEAR(run.roots[1].first, 2.0795496883e7, 2e-3 * 2.08e7);
  std::printf("reused parts: %ld iteration matrices, %ld of them rebuilt, %ld model Jacobians, %ld steps\n",
              run.stats.iteration_matrices, run.stats.iteration_matrices_reused, run.stats.jacobian_evals,
              run.stats.steps);
  EXPECT_GT(run.stats.iteration_matrices_reused, 0);
  EXPECT_LT(run.stats.jacobian_evals, run.stats.iteration_matrices);
}

TEST(SimIntegratorRobertson, HandCodedJacobianMatchesFiniteDifferences) {
  Robertson system;
  const std::vector<double> y = {0.9, 3e-5, 0.1}, yp = {-0.03, 0.01, 0.02};
  const JacobianCheckResult r = CheckJacobian(system, 1.0, y, yp, 1234.5);
  EXPECT_TRUE(r.ok(1e-6)) << r.Describe();
}

TEST(SimIntegratorRobertson, StockAndFastKernelsGiveTheSameTrajectory) {
  // n = 3: the blocked reductions reduce to the sequential sum, so the runs must agree bitwise.
  const RobertsonRun fast = RunRobertson(true);
  const RobertsonRun stock = RunRobertson(false);
  ASSERT_EQ(fast.outputs.size(), stock.outputs.size());
  for (size_t k = 0; k < fast.outputs.size(); ++k) {
    EXPECT_EQ(fast.outputs[k].y1, stock.outputs[k].y1);
    EXPECT_EQ(fast.outputs[k].y2, stock.outputs[k].y2);
    EXPECT_EQ(fast.outputs[k].y3, stock.outputs[k].y3);
  }
  EXPECT_EQ(fast.stats.steps, stock.stats.steps);
  EXPECT_EQ(fast.stats.residual_evals, stock.stats.residual_evals);
}

// ---------------------------------------------------------------------------------------------
// x' = v, v' = -w^2 x: x = cos(w t) from x(0) = 1, v(0) = 0.
class Oscillator final : public DaeSystem {
 public:
  explicit Oscillator(double w) : w2_(w * w) {
    pattern_.n = 2;
    pattern_.colptr = {0, 2, 4};
    pattern_.rowind = {0, 1, 0, 1};
  }
  int Size() const override { return 2; }
  int Residual(double, const double* y, const double* yp, double* r) override {
    r[0] = yp[0] - y[1];
    r[1] = yp[1] + w2_ * y[0];
    return kOk;
  }
  int Jacobian(double, double cj, const double*, const double*, double* v) override {
    v[0] = cj;    // dF0/dx
    v[1] = w2_;   // dF1/dx
    v[2] = -1.0;  // dF0/dv
    v[3] = cj;    // dF1/dv
    return kOk;
  }
  const SparsityPattern& Pattern() const override { return pattern_; }

 private:
  double w2_;
  SparsityPattern pattern_;
};

TEST(SimIntegratorOscillator, MatchesCosine) {
  const double w = 2.0 * M_PI * 1.5;
  Oscillator system(w);
  IntegratorOptions options;
  options.rtol = 1e-10;
  options.atol = 1e-12;
  const std::vector<double> y0 = {1.0, 0.0}, yp0 = {0.0, -w * w};
  Integrator integrator(system, 0.0, y0, yp0, std::vector<double>{1.0, 1.0}, options);
  double y[2], yp[2], max_err = 0.0, max_err_v = 0.0;
  for (int k = 1; k <= 200; ++k) {
    const double t = 0.05 * k;  // 10 s, 15 periods
    const AdvanceResult r = integrator.AdvanceTo(t, y, yp);
    ASSERT_EQ(r.status, AdvanceStatus::kReachedTout) << r.flag_name << ": " << r.message;
    max_err = std::max(max_err, std::fabs(y[0] - std::cos(w * t)));
    max_err_v = std::max(max_err_v, std::fabs(y[1] + w * std::sin(w * t)) / w);
  }
  std::printf("oscillator: max |x - cos(wt)| = %.2e, max |v + w sin(wt)| / w = %.2e, steps %ld\n",
              max_err, max_err_v, integrator.Stats().steps);
  EXPECT_LT(max_err, 1e-5);
  EXPECT_LT(max_err_v, 1e-5);

  // The interpolating polynomial's derivative within the last step.
  const double t = integrator.t();
  double dky[2];
  ASSERT_TRUE(integrator.GetDky(t, 1, dky));
  EXPECT_NEAR(dky[0], -w * std::sin(w * t), 1e-5 * w);
  // IDA 6.4 extrapolates past the last step but refuses times before it.
  EXPECT_FALSE(integrator.GetDky(t - 100.0, 0, dky));
}

// A step observer sees every step IDA takes, one call each, and changes nothing: the outputs,
// with a stop time and a restart among them, are bitwise those of the run without it.
TEST(SimIntegratorOscillator, StepObserverSeesEveryStepAndChangesNothing) {
  const std::vector<double> y0 = {1.0, 0.0}, yp0 = {0.0, -1.0};
  std::vector<std::vector<double>> rows[2];
  std::vector<StepInfo> steps;
  long total_steps[2] = {0, 0};
  for (int observed = 0; observed < 2; ++observed) {
    Oscillator system(3.0);
    IntegratorOptions options;
    options.rtol = 1e-8;
    options.atol = 1e-10;
    if (observed) options.step_observer = [&steps](const StepInfo& i) { steps.push_back(i); };
    Integrator integrator(system, 0.0, y0, yp0, {}, options);
    integrator.SetStopTime(0.75);
    double y[2], yp[2];
    for (double tout = 0.1; tout < 2.0; tout += 0.1) {
      AdvanceResult r = integrator.AdvanceTo(tout, y, yp);
      if (r.status == AdvanceStatus::kReachedStopTime) {
        rows[observed].push_back({r.t, y[0], y[1]});
        integrator.Reinit(r.t, {y, 2}, {yp, 2});
        r = integrator.AdvanceTo(tout, y, yp);
      }
      ASSERT_EQ(r.status, AdvanceStatus::kReachedTout) << r.flag_name << ": " << r.message;
      rows[observed].push_back({r.t, y[0], y[1]});
    }
    total_steps[observed] = integrator.Stats().steps;
  }
  EXPECT_EQ(rows[0], rows[1]);
  EXPECT_EQ(total_steps[0], total_steps[1]);
  ASSERT_EQ(static_cast<long>(steps.size()), total_steps[1]);
  int restarts = 0;
  for (size_t k = 0; k < steps.size(); ++k) {
    EXPECT_GT(steps[k].h, 0.0);
    EXPECT_LE(steps[k].error_norm, 1.0);  // a step passed the error test
    EXPECT_GE(steps[k].order, 1);
    EXPECT_GE(steps[k].limiter[0], 0);
    EXPECT_GE(steps[k].limiter_error[0], steps[k].limiter_error[1]);
    if (k > 0 && !steps[k].first_after_restart) {
      EXPECT_NEAR(steps[k].t - steps[k - 1].t, steps[k].h, 1e-14);
    }
    restarts += steps[k].first_after_restart;
  }
  EXPECT_EQ(restarts, 2);  // the start and the restart at the stop time
  EXPECT_TRUE(steps.front().first_after_restart);
}

TEST(SimIntegratorOscillator, StopTimeStopsOnceAndOutputAtT0) {
  Oscillator system(1.0);
  const std::vector<double> y0 = {1.0, 0.0}, yp0 = {0.0, -1.0};
  IntegratorOptions options;
  options.rtol = 1e-8;
  options.atol = 1e-10;
  options.stop_time = 0.5;
  Integrator integrator(system, 0.0, y0, yp0, {}, options);
  double y[2], yp[2];
  AdvanceResult r = integrator.AdvanceTo(0.0, y, yp);  // tout == t0: the initial state
  EXPECT_EQ(r.status, AdvanceStatus::kReachedTout);
  EXPECT_EQ(y[0], 1.0);
  r = integrator.AdvanceTo(1.0, y, yp);
  ASSERT_EQ(r.status, AdvanceStatus::kReachedStopTime) << r.flag_name << ": " << r.message;
  EXPECT_EQ(r.t, 0.5);
  EXPECT_NEAR(y[0], std::cos(0.5), 1e-6);
  EXPECT_GE(integrator.Stats().current_time, 0.5 - 1e-12);
  EXPECT_LE(integrator.Stats().current_time, 0.5 + 1e-12);  // IDA did not step past it
  r = integrator.AdvanceTo(1.0, y, yp);
  ASSERT_EQ(r.status, AdvanceStatus::kReachedTout) << r.flag_name << ": " << r.message;
  EXPECT_NEAR(y[0], std::cos(1.0), 1e-6);
  integrator.SetStopTime(3.0);
  integrator.ClearStopTime();
  r = integrator.AdvanceTo(4.0, y, yp);
  ASSERT_EQ(r.status, AdvanceStatus::kReachedTout) << r.flag_name << ": " << r.message;
  EXPECT_NEAR(y[0], std::cos(4.0), 1e-6);
}

// Output times and event times are rounded on their own: the output 150000 * 1e-5 s is
// 1.5000000000000002 and a crossing or tick at 1.5 s restarts IDA there. IDA refuses a first tout
// within round-off of t0; the integrator answers with the restart state instead.
TEST(SimIntegratorOscillator, AFirstOutputWithinRoundOffOfARestartIsTheRestartState) {
  Oscillator system(1.0);
  const std::vector<double> y0 = {1.0, 0.0}, yp0 = {0.0, -1.0};
  IntegratorOptions options;
  options.rtol = 1e-8;
  options.atol = 1e-10;
  const double t_event = 150 * 0.01, t_out = 150000 * 1e-5;
  ASSERT_GT(t_out, t_event);  // the rounding this test is about
  Integrator integrator(system, 0.0, y0, yp0, {}, options);
  double y[2], yp[2];
  ASSERT_EQ(integrator.AdvanceTo(t_event, y, yp).status, AdvanceStatus::kReachedTout);
  integrator.Reinit(t_event, {y, 2}, {yp, 2});
  const double y_restart = y[0];
  AdvanceResult r = integrator.AdvanceTo(t_out, y, yp);
  ASSERT_EQ(r.status, AdvanceStatus::kReachedTout) << r.flag_name << ": " << r.message;
  EXPECT_EQ(r.t, t_out);
  EXPECT_EQ(y[0], y_restart);
  r = integrator.AdvanceTo(1.50001, y, yp);  // and it goes on from there
  ASSERT_EQ(r.status, AdvanceStatus::kReachedTout) << r.flag_name << ": " << r.message;
  EXPECT_NEAR(y[0], std::cos(1.50001), 1e-6);
}

// ---------------------------------------------------------------------------------------------
// x' = -x + 3 z, 0 = z^3 + z - 2 x - u: at x = 1 and u = 0 the algebraic z is 1 and x' = 2. The
// input u stands for one held between sample ticks: when it jumps, x holds while z and x' jump.
class SemiExplicit final : public DaeSystem {
 public:
  SemiExplicit() {
    pattern_.n = 2;
    pattern_.colptr = {0, 2, 4};
    pattern_.rowind = {0, 1, 0, 1};
  }
  double u = 0.0;
  int Size() const override { return 2; }
  int Residual(double, const double* y, const double* yp, double* r) override {
    r[0] = yp[0] + y[0] - 3.0 * y[1];
    r[1] = y[1] * y[1] * y[1] + y[1] - 2.0 * y[0] - u;
    return kOk;
  }
  int Jacobian(double, double cj, const double* y, const double*, double* v) override {
    v[0] = cj + 1.0;
    v[1] = -2.0;
    v[2] = -3.0;
    v[3] = 3.0 * y[1] * y[1] + 1.0;
    return kOk;
  }
  const SparsityPattern& Pattern() const override { return pattern_; }

 private:
  SparsityPattern pattern_;
};

TEST(SimIntegratorCalcIC, MakesAnInconsistentAlgebraicValueConsistent) {
  SemiExplicit system;
  const std::vector<double> y0 = {1.0, 5.0}, yp0 = {0.0, 0.0}, id = {1.0, 0.0};
  IntegratorOptions options;
  options.rtol = 1e-8;
  options.atol = 1e-10;
  Integrator integrator(system, 0.0, y0, yp0, id, options);
  double y[2], yp[2];
  const CalcIcResult ic = integrator.CalcIC(0.1, y, yp);
  ASSERT_TRUE(ic.ok) << ic.flag_name << ": " << ic.message;
  EXPECT_EQ(y[0], 1.0);  // differential value held
  EXPECT_NEAR(y[1], 1.0, 1e-8);
  EXPECT_NEAR(yp[0], 2.0, 1e-7);
  // And the integration goes on from there (z stays on its constraint).
  const AdvanceResult r = integrator.AdvanceTo(1.0, y, yp);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_NEAR(y[1] * y[1] * y[1] + y[1] - 2.0 * y[0], 0.0, 1e-7);
  EXPECT_GT(y[0], 1.0);
}

// A restart after a tick (Reinit with same_equations) is made consistent by Newton's method on
// [dF/dz | dF/dx'] without IDACalcIC, to the same point IDACalcIC finds after a Reinit without
// it, and the algebraic rate z' follows from differentiating the constraint.
TEST(SimIntegratorCalcIC, ARestartAfterATickIsMadeConsistentWithoutIdaCalcIc) {
  const std::vector<double> y0 = {1.0, 1.0}, yp0 = {2.0, 0.0}, id = {1.0, 0.0};
  IntegratorOptions options;
  options.rtol = 1e-8;
  options.atol = 1e-10;
  double x_tick = 0.0;
  std::vector<double> quick(4), full(4);
  for (bool same : {true, false}) {
    SemiExplicit system;
    Integrator integrator(system, 0.0, y0, yp0, id, options);
    double y[2], yp[2];
    ASSERT_EQ(integrator.AdvanceTo(0.5, y, yp).status, AdvanceStatus::kReachedTout);
    x_tick = y[0];
    system.u = 4.0;
    integrator.Reinit(0.5, {y, 2}, {yp, 2}, 1e-4, same);
    const CalcIcResult ic = integrator.CalcIC(0.6, y, yp);
    ASSERT_TRUE(ic.ok) << ic.flag_name << ": " << ic.message;
    EXPECT_EQ(integrator.Stats().quick_restarts, same ? 1 : 0);
    EXPECT_EQ(y[0], x_tick);  // the state holds
    (same ? quick : full) = {y[1], yp[0], yp[1], 0.0};
    const AdvanceResult r = integrator.AdvanceTo(1.0, y, yp);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_NEAR(y[1] * y[1] * y[1] + y[1] - 2.0 * y[0] - 4.0, 0.0, 1e-6);
  }
  const double z = quick[0];
  EXPECT_NEAR(z * z * z + z - 2.0 * x_tick - 4.0, 0.0, 1e-10);
  EXPECT_NEAR(quick[0], full[0], 1e-8);
  EXPECT_NEAR(quick[1], -x_tick + 3.0 * z, 1e-8);  // x'
  EXPECT_NEAR(quick[1], full[1], 1e-7);
  // z' from (3 z^2 + 1) z' = 2 x'.
  EXPECT_NEAR(quick[2], 2.0 * quick[1] / (3.0 * z * z + 1.0), 1e-5);
}

TEST(SimIntegratorCalcIC, NeedsTheIdVector) {
  SemiExplicit system;
  const std::vector<double> y0 = {1.0, 5.0}, yp0 = {0.0, 0.0};
  Integrator integrator(system, 0.0, y0, yp0, {});
  const CalcIcResult ic = integrator.CalcIC(0.1);
  EXPECT_FALSE(ic.ok);
  EXPECT_EQ(ic.flag_name, "IDA_ILL_INPUT");
}

// 0 = z^2 + 1 has no real solution: both CalcIC attempts fail, and the report says so.
class NoConsistentState final : public DaeSystem {
 public:
  NoConsistentState() {
    pattern_.n = 2;
    pattern_.colptr = {0, 1, 3};
    pattern_.rowind = {0, 0, 1};
  }
  int Size() const override { return 2; }
  int Residual(double, const double* y, const double* yp, double* r) override {
    r[0] = yp[0] - y[1];
    r[1] = y[1] * y[1] + 1.0;
    return kOk;
  }
  int Jacobian(double, double cj, const double* y, const double*, double* v) override {
    v[0] = cj;
    v[1] = -1.0;
    v[2] = 2.0 * y[1];
    return kOk;
  }
  const SparsityPattern& Pattern() const override { return pattern_; }

 private:
  SparsityPattern pattern_;
};

TEST(SimIntegratorCalcIC, ReportsFailureAfterRetryingWithoutLineSearch) {
  NoConsistentState system;
  const std::vector<double> y0 = {1.0, 0.5}, yp0 = {0.0, 0.0}, id = {1.0, 0.0};
  Integrator integrator(system, 0.0, y0, yp0, id);
  const CalcIcResult ic = integrator.CalcIC(1.0);
  EXPECT_FALSE(ic.ok);
  EXPECT_TRUE(ic.retried_without_line_search);
  EXPECT_LT(ic.flag, 0);
  EXPECT_FALSE(ic.message.empty());
  std::printf("CalcIC failure report: %s: %s\n", ic.flag_name.c_str(), ic.message.c_str());
  EXPECT_EQ(integrator.Stats().reinits, 0);  // the internal restart is not counted
}

// ---------------------------------------------------------------------------------------------
// Ball: h' = v, v' = -g; root h = 0 falling; at impact v := -e v and IDA restarts.
class Ball final : public DaeSystem {
 public:
  static constexpr double kG = 9.81;
  Ball() {
    pattern_.n = 2;
    pattern_.colptr = {0, 1, 3};
    pattern_.rowind = {0, 0, 1};
  }
  int Size() const override { return 2; }
  int Residual(double, const double* y, const double* yp, double* r) override {
    r[0] = yp[0] - y[1];
    r[1] = yp[1] + kG;
    return kOk;
  }
  int Jacobian(double, double cj, const double*, const double*, double* v) override {
    v[0] = cj;    // dF0/dh
    v[1] = -1.0;  // dF0/dv
    v[2] = cj;    // dF1/dv
    return kOk;
  }
  const SparsityPattern& Pattern() const override { return pattern_; }
  int NumRoots() const override { return 1; }
  int Roots(double, const double* y, const double*, double* g) override {
    g[0] = y[0];
    return kOk;
  }

 private:
  SparsityPattern pattern_;
};

TEST(SimIntegratorReinit, BouncingBallRestartsAtEachImpact) {
  Ball system;
  const double e = 0.8, h0 = 1.0, g = Ball::kG;
  IntegratorOptions options;
  options.rtol = 1e-9;
  options.atol = 1e-11;
  options.root_directions = {-1};  // only downward crossings are impacts
  const std::vector<double> y0 = {h0, 0.0}, yp0 = {0.0, -g};
  Integrator integrator(system, 0.0, y0, yp0, std::vector<double>{1.0, 1.0}, options);

  // Analytic impact times: t1 = sqrt(2 h0 / g); each flight after lasts 2 v_k / g, v_k = e^k v_1.
  std::vector<double> expected;
  const double v1 = std::sqrt(2.0 * g * h0);
  double t_impact = v1 / g, v = v1;
  for (int k = 0; k < 5; ++k) {
    expected.push_back(t_impact);
    v *= e;
    t_impact += 2.0 * v / g;
  }
  std::vector<double> impacts;
  double y[2], yp[2];
  const double t_end = expected.back() + 0.1;
  double peak_after_first = 0.0;
  while (impacts.size() < 5) {
    const AdvanceResult r = integrator.AdvanceTo(t_end, y, yp);
    ASSERT_TRUE(r.ok()) << r.flag_name << ": " << r.message;
    if (r.status != AdvanceStatus::kRootFound) break;
    ASSERT_EQ(r.roots, std::vector<int>{-1});
    EXPECT_LT(y[1], 0.0);  // falling when it hits
    impacts.push_back(r.t);
    const std::vector<double> y_new = {0.0, -e * y[1]}, yp_new = {-e * y[1], -g};
    integrator.Reinit(r.t, y_new, yp_new);
    if (impacts.size() == 1) {
      // Apex of the first rebound: h = (e v1)^2 / (2 g) at t1 + e v1 / g.
      const double t_apex = r.t + e * v1 / g;
      ASSERT_EQ(integrator.AdvanceTo(t_apex, y, yp).status, AdvanceStatus::kReachedTout);
      peak_after_first = y[0];
    }
  }
  ASSERT_EQ(impacts.size(), 5u);
  for (size_t k = 0; k < impacts.size(); ++k) {
    EXPECT_NEAR(impacts[k], expected[k], 1e-6) << "impact " << k;
  }
  EXPECT_NEAR(peak_after_first, (e * v1) * (e * v1) / (2.0 * g), 1e-6);
  const IntegratorStats stats = integrator.Stats();
  EXPECT_EQ(stats.reinits, 5);
  EXPECT_GT(stats.steps, 5 * 5);  // summed over the restarts, not just the last flight
}

// A restart can carry the first step's size: the first step is tried at it, FirstStepTaken reports
// what was accepted, and a size the error test cannot cut down to in IDA's ten tries is dropped
// for IDA's own estimate. The solution is the same within the tolerances either way.
TEST(SimIntegratorReinit, CarriedInitialStepIsTriedAndATooLargeOneFallsBack) {
  const double w = 2.0 * M_PI;
  Oscillator system(w);
  IntegratorOptions options;
  options.rtol = 1e-8;
  options.atol = 1e-10;
  const std::vector<double> y0 = {1.0, 0.0}, yp0 = {0.0, -w * w};
  Integrator integrator(system, 0.0, y0, yp0, std::vector<double>{1.0, 1.0}, options);
  EXPECT_EQ(integrator.FirstStepTaken().size, 0.0);  // no step yet
  double y[2], yp[2];
  ASSERT_EQ(integrator.AdvanceTo(0.25, y, yp).status, AdvanceStatus::kReachedTout);
  // IDA's estimate, 0.5 / ||y'||: far below what the error test allows.
  const Integrator::FirstStep estimated = integrator.FirstStepTaken();
  EXPECT_GT(estimated.size, 0.0);
  EXPECT_LT(estimated.size, 1e-6);

  auto restart_and_check = [&](double t, double initial_step) {
    const std::vector<double> ys(y, y + 2), yps(yp, yp + 2);
    integrator.Reinit(t, ys, yps, initial_step);
    const AdvanceResult r = integrator.AdvanceTo(t + 0.25, y, yp);
    EXPECT_EQ(r.status, AdvanceStatus::kReachedTout) << r.flag_name << ": " << r.message;
    EXPECT_NEAR(y[0], std::cos(w * (t + 0.25)), 1e-6) << "restart at " << t << " with " << initial_step;
    EXPECT_NEAR(y[1], -w * std::sin(w * (t + 0.25)), 1e-6 * w) << "restart at " << t << " with " << initial_step;
    return integrator.FirstStepTaken();
  };
  // A size order 1 accepts at once is the first step.
  const Integrator::FirstStep carried = restart_and_check(0.25, 1e-5);
  EXPECT_DOUBLE_EQ(carried.size, 1e-5);
  EXPECT_TRUE(carried.first_try);
  // Too large to pass, small enough for IDA's cuts: a smaller first step, not at the first try.
  const Integrator::FirstStep cut = restart_and_check(0.5, 1e-2);
  EXPECT_LT(cut.size, 1e-2);
  EXPECT_FALSE(cut.first_try);
  // Far beyond IDA's ten cuts (1e7 * 0.25^10 ~ 10 s): the restart falls back to IDA's estimate.
  const Integrator::FirstStep fallback = restart_and_check(0.75, 1e7);
  EXPECT_GT(fallback.size, 0.0);
  EXPECT_LT(fallback.size, 1e-6);
  // Without a carried size the restart takes IDA's estimate again, not the size carried before.
  const Integrator::FirstStep plain = restart_and_check(1.0, 0.0);
  EXPECT_LT(plain.size, 1e-6);
  EXPECT_EQ(integrator.Stats().reinits, 4);  // the fallback's second restart is internal
}

// ---------------------------------------------------------------------------------------------
// Failures are reported, never thrown through IDA.
class Throwing final : public DaeSystem {
 public:
  Throwing() {
    pattern_.n = 1;
    pattern_.colptr = {0, 1};
    pattern_.rowind = {0};
  }
  int Size() const override { return 1; }
  int Residual(double t, const double* y, const double* yp, double* r) override {
    if (t > 0.5) throw std::runtime_error("boom at t > 0.5");
    r[0] = yp[0] + y[0];
    return kOk;
  }
  int Jacobian(double, double cj, const double*, const double*, double* v) override {
    v[0] = cj + 1.0;
    return kOk;
  }
  const SparsityPattern& Pattern() const override { return pattern_; }

 private:
  SparsityPattern pattern_;
};

TEST(SimIntegratorFailure, ExceptionInResidualBecomesAFailedStatus) {
  Throwing system;
  const std::vector<double> y0 = {1.0}, yp0 = {-1.0};
  Integrator integrator(system, 0.0, y0, yp0, {});
  double y[1], yp[1];
  const AdvanceResult r = integrator.AdvanceTo(1.0, y, yp);
  EXPECT_EQ(r.status, AdvanceStatus::kFailed);
  EXPECT_LT(r.flag, 0);
  EXPECT_FALSE(r.flag_name.empty());
  EXPECT_NE(r.message.find("boom at t > 0.5"), std::string::npos) << r.message;
  EXPECT_LE(r.t, 0.5 + 1e-9);
  EXPECT_NEAR(y[0], std::exp(-r.t), 1e-4);
  std::printf("failure report: %s: %s\n", r.flag_name.c_str(), r.message.c_str());
}

// y' = -sqrt(y) reaches y = 0 at t = 2 and IDA's predictor overshoots into y < 0, where the
// residual is NaN: the integrator turns that into a recoverable error and IDA cuts the step.
class SqrtDecay final : public DaeSystem {
 public:
  SqrtDecay() {
    pattern_.n = 1;
    pattern_.colptr = {0, 1};
    pattern_.rowind = {0};
  }
  int Size() const override { return 1; }
  int Residual(double, const double* y, const double* yp, double* r) override {
    r[0] = yp[0] + std::sqrt(y[0]);
    return kOk;
  }
  int Jacobian(double, double cj, const double* y, const double*, double* v) override {
    v[0] = cj + 0.5 / std::sqrt(std::max(y[0], 1e-300));
    return kOk;
  }
  const SparsityPattern& Pattern() const override { return pattern_; }

 private:
  SparsityPattern pattern_;
};

TEST(SimIntegratorFailure, NonFiniteResidualIsRecoverableAndReported) {
  SqrtDecay system;
  const std::vector<double> y0 = {1.0}, yp0 = {-1.0};
  IntegratorOptions options;
  options.rtol = 1e-6;
  options.atol = 1e-10;
  Integrator integrator(system, 0.0, y0, yp0, {}, options);
  double y[1], yp[1];
  // Exact: y = (1 - t/2)^2 for t <= 2.
  AdvanceResult r = integrator.AdvanceTo(1.0, y, yp);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_NEAR(y[0], 0.25, 1e-5);
  // Past t = 2 no real solution continues below zero; IDA must stop with a report, not crash.
  r = integrator.AdvanceTo(3.0, y, yp);
  if (!r.ok()) {
    EXPECT_NE(r.message.find("not finite"), std::string::npos) << r.message;
    std::printf("sqrt decay past 0: %s at t = %.6f: %s\n", r.flag_name.c_str(), r.t,
                r.message.c_str());
  } else {
    EXPECT_TRUE(std::isfinite(y[0]));
  }
}

TEST(SimIntegratorFailure, RejectsMismatchedSizesAndPatterns) {
  Oscillator system(1.0);
  const std::vector<double> y0 = {1.0, 0.0}, yp0 = {0.0, -1.0}, bad = {1.0};
  EXPECT_THROW(Integrator(system, 0.0, bad, yp0, {}), Error);
  IntegratorOptions options;
  options.atol_per_variable = {1e-6};
  EXPECT_THROW(Integrator(system, 0.0, y0, yp0, {}, options), Error);
  options = {};
  options.rtol = -1.0;
  EXPECT_THROW(Integrator(system, 0.0, y0, yp0, {}, options), Error);
  options = {};
  options.suppress_algebraic_error = true;
  EXPECT_THROW(Integrator(system, 0.0, y0, yp0, {}, options), Error);
}

// ---------------------------------------------------------------------------------------------
// A torsional chain (inertias, spring-damper torques as algebraic unknowns, a nonlinear load):
// long enough vectors for the blocked reductions to differ from the sequential ones.
class Chain final : public DaeSystem {
 public:
  explicit Chain(int nodes) : nodes_(nodes), n_(3 * nodes - 1) {
    std::vector<bool> nz(static_cast<size_t>(n_) * n_, false);
    auto mark = [&](int row, int col) { nz[static_cast<size_t>(col) * n_ + row] = true; };
    for (int i = 0; i < nodes_; ++i) {
      mark(P(i), P(i));
      mark(P(i), W(i));
      mark(W(i), W(i));
      if (i > 0) mark(W(i), T(i - 1));
      if (i < nodes_ - 1) {
        mark(W(i), T(i));
        mark(T(i), T(i));
        mark(T(i), P(i));
        mark(T(i), P(i + 1));
        mark(T(i), W(i));
        mark(T(i), W(i + 1));
      }
    }
    pattern_ = PatternFromDense(n_, nz);
    dense_.assign(static_cast<size_t>(n_) * n_, 0.0);
  }
  int Size() const override { return n_; }
  std::vector<double> Id() const {
    std::vector<double> id(n_, 1.0);
    for (int i = 0; i + 1 < nodes_; ++i) id[T(i)] = 0.0;
    return id;
  }
  int Residual(double t, const double* y, const double* yp, double* r) override {
    for (int i = 0; i < nodes_; ++i) {
      const double w = y[W(i)];
      double torque = (i > 0 ? y[T(i - 1)] : 0.0) - (i < nodes_ - 1 ? y[T(i)] : 0.0) -
                      kLoad * w * std::fabs(w) * (1.0 + 0.5 * std::sin(2.0 * t * (1 + i % 3)));
      if (i == 0) torque += 100.0 * (1.0 - w / 300.0);
      r[P(i)] = yp[P(i)] - w;
      r[W(i)] = J(i) * yp[W(i)] - torque;
      if (i < nodes_ - 1) {
        r[T(i)] = y[T(i)] - kK * (y[P(i)] - y[P(i + 1)]) - kB * (w - y[W(i + 1)]);
      }
    }
    return kOk;
  }
  int Jacobian(double t, double cj, const double* y, const double*, double* v) override {
    std::fill(dense_.begin(), dense_.end(), 0.0);
    auto at = [&](int row, int col) -> double& {
      return dense_[static_cast<size_t>(col) * n_ + row];
    };
    for (int i = 0; i < nodes_; ++i) {
      const double w = y[W(i)];
      at(P(i), P(i)) = cj;
      at(P(i), W(i)) = -1.0;
      double d = 2.0 * kLoad * std::fabs(w) * (1.0 + 0.5 * std::sin(2.0 * t * (1 + i % 3)));
      if (i == 0) d += 100.0 / 300.0;
      at(W(i), W(i)) = cj * J(i) + d;
      if (i > 0) at(W(i), T(i - 1)) = -1.0;
      if (i < nodes_ - 1) {
        at(W(i), T(i)) = 1.0;
        at(T(i), T(i)) = 1.0;
        at(T(i), P(i)) = -kK;
        at(T(i), P(i + 1)) = kK;
        at(T(i), W(i)) = -kB;
        at(T(i), W(i + 1)) = kB;
      }
    }
    for (int j = 0; j < n_; ++j) {
      for (int64_t p = pattern_.colptr[j]; p < pattern_.colptr[j + 1]; ++p) {
        v[p] = at(static_cast<int>(pattern_.rowind[p]), j);
      }
    }
    return kOk;
  }
  const SparsityPattern& Pattern() const override { return pattern_; }

  static constexpr double kK = 1.0e4, kB = 2.0, kLoad = 0.01;
  int P(int i) const { return 3 * i; }
  int W(int i) const { return 3 * i + 1; }
  int T(int i) const { return 3 * i + 2; }
  double J(int i) const { return 0.01 + 0.001 * ((i + 1) % 7); }

 private:
  int nodes_, n_;
  SparsityPattern pattern_;
  std::vector<double> dense_;
};

struct ChainRun {
  std::vector<double> y;
  IntegratorStats stats;
  double seconds = 0.0;
};

ChainRun RunChain(int nodes, bool fast, ReductionOrder order, double t_end) {
  Chain system(nodes);
  const int n = system.Size();
  std::vector<double> y0(n, 0.0), yp0(n, 0.0);
  yp0[system.W(0)] = 100.0 / system.J(0);
  yp0[system.T(0)] = Chain::kB * yp0[system.W(0)];
  IntegratorOptions options;
  options.rtol = 1e-6;
  options.atol = 1e-8;
  options.fast_kernels = fast;
  options.reduction_order = order;
  Integrator integrator(system, 0.0, y0, yp0, system.Id(), options);
  ChainRun run;
  run.y.resize(n);
  std::vector<double> yp(n);
  const auto start = std::chrono::steady_clock::now();
  for (int k = 1; k <= static_cast<int>(std::lround(t_end / 0.01)); ++k) {
    const AdvanceResult r = integrator.AdvanceTo(0.01 * k, run.y.data(), yp.data());
    EXPECT_EQ(r.status, AdvanceStatus::kReachedTout) << r.flag_name << ": " << r.message;
    if (!r.ok()) break;
  }
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  run.stats = integrator.Stats();
  return run;
}

TEST(SimIntegratorKernels, ChainJacobianMatchesFiniteDifferences) {
  Chain system(6);
  std::vector<double> y(system.Size()), yp(system.Size());
  for (int i = 0; i < system.Size(); ++i) {
    y[i] = 0.3 * std::sin(1.0 + i);
    yp[i] = 0.1 * std::cos(2.0 + i);
  }
  const JacobianCheckResult r = CheckJacobian(system, 0.37, y, yp, 50.0);
  EXPECT_TRUE(r.ok(1e-5)) << r.Describe();
}

TEST(SimIntegratorKernels, SequentialFastKernelsReproduceStockBitwise) {
  const int nodes = 40;  // n = 119
  const ChainRun stock = RunChain(nodes, false, ReductionOrder::kSequential, 1.0);
  const ChainRun sequential = RunChain(nodes, true, ReductionOrder::kSequential, 1.0);
  const ChainRun blocked = RunChain(nodes, true, ReductionOrder::kBlocked, 1.0);
  ASSERT_EQ(stock.y.size(), sequential.y.size());
  EXPECT_EQ(stock.stats.steps, sequential.stats.steps);
  EXPECT_EQ(stock.stats.residual_evals, sequential.stats.residual_evals);
  EXPECT_EQ(std::memcmp(stock.y.data(), sequential.y.data(), stock.y.size() * sizeof(double)), 0);
  double max_diff = 0.0;
  for (size_t i = 0; i < stock.y.size(); ++i) {
    max_diff =
        std::max(max_diff, std::fabs(stock.y[i] - blocked.y[i]) / (1.0 + std::fabs(stock.y[i])));
  }
  EXPECT_LT(max_diff, 1e-4);  // a different but equally accurate path
  std::printf(
      "chain n=%zu to t=1: stock %.3f s (%ld steps), fast sequential %.3f s, fast blocked "
      "%.3f s (%ld steps, max rel. diff %.1e)\n",
      stock.y.size(), stock.seconds, stock.stats.steps, sequential.seconds, blocked.seconds,
      blocked.stats.steps, max_diff);
}

}  // namespace
}  // namespace netdae::sim
