// solver/sim/jacobian_check.cc: column-by-column central differences against the analytic values.
#include "solver/sim/jacobian_check.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <vector>

namespace netdae::sim {
namespace {

// residual(j, h, r): the residual with unknown j moved by h (h = 0: unperturbed).
using PerturbedResidual = std::function<int(int j, double h, double* r)>;

JacobianCheckResult Compare(int n, const SparsityPattern& pattern,
                            const std::vector<double>& values, const std::vector<double>& scale,
                            double rel_step, const PerturbedResidual& residual) {
  JacobianCheckResult result;
  std::vector<double> plus(n), minus(n), fd(n);
  std::vector<char> in_pattern(n);
  for (int j = 0; j < n; ++j) {
    const double h = rel_step * std::max(1.0, std::fabs(scale[j]));
    if (residual(j, h, plus.data()) != kOk || residual(j, -h, minus.data()) != kOk) {
      result.failure = "the residual failed with unknown " + std::to_string(j) + " perturbed";
      return result;
    }
    double col_max = 0.0;
    for (int i = 0; i < n; ++i) {
      fd[i] = (plus[i] - minus[i]) / (2.0 * h);
      col_max = std::max(col_max, std::fabs(fd[i]));
    }
    std::fill(in_pattern.begin(), in_pattern.end(), 0);
    for (int64_t p = pattern.colptr[j]; p < pattern.colptr[j + 1]; ++p) {
      const int i = static_cast<int>(pattern.rowind[p]);
      in_pattern[i] = 1;
      const double err = std::fabs(values[p] - fd[i]) / std::max(1.0, std::fabs(values[p]));
      if (!(err <= result.max_error)) {  // also catches NaN
        result.max_error = err;
        result.worst_row = i;
        result.worst_col = j;
        result.worst_analytic = values[p];
        result.worst_fd = fd[i];
      }
    }
    for (int i = 0; i < n; ++i) {
      if (in_pattern[i]) continue;
      const double outside = std::fabs(fd[i]) / std::max(1.0, col_max);
      if (!(outside <= result.max_outside_pattern)) {
        result.max_outside_pattern = outside;
        result.outside_row = i;
        result.outside_col = j;
      }
    }
  }
  return result;
}

}  // namespace

std::string JacobianCheckResult::Describe() const {
  if (!failure.empty()) return failure;
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "max error %.3e at (%d, %d): analytic %.6e, finite difference %.6e; largest "
                "dependency outside the pattern %.3e at (%d, %d)",
                max_error, worst_row, worst_col, worst_analytic, worst_fd, max_outside_pattern,
                outside_row, outside_col);
  return buf;
}

JacobianCheckResult CheckJacobian(DaeSystem& system, double t, std::span<const double> y,
                                  std::span<const double> yp, double cj, double rel_step) {
  const int n = system.Size();
  const SparsityPattern& pattern = system.Pattern();
  std::vector<double> values(static_cast<size_t>(pattern.nnz()));
  std::vector<double> yw(y.begin(), y.end()), ypw(yp.begin(), yp.end());
  JacobianCheckResult result;
  if (static_cast<int>(y.size()) != n || static_cast<int>(yp.size()) != n) {
    result.failure = "state size does not match the system";
    return result;
  }
  if (system.Jacobian(t, cj, yw.data(), ypw.data(), values.data()) != kOk) {
    result.failure = "the Jacobian failed";
    return result;
  }
  return Compare(n, pattern, values, yw, rel_step, [&](int j, double h, double* r) {
    const double y_j = yw[j], yp_j = ypw[j];
    yw[j] += h;
    ypw[j] += cj * h;
    const int rc = system.Residual(t, yw.data(), ypw.data(), r);
    yw[j] = y_j;
    ypw[j] = yp_j;
    return rc;
  });
}

JacobianCheckResult CheckJacobian(NonlinearSystem& system, std::span<const double> x,
                                  double rel_step) {
  const int n = system.Size();
  const SparsityPattern& pattern = system.Pattern();
  std::vector<double> values(static_cast<size_t>(pattern.nnz()));
  std::vector<double> xw(x.begin(), x.end());
  JacobianCheckResult result;
  if (static_cast<int>(x.size()) != n) {
    result.failure = "x size does not match the system";
    return result;
  }
  if (system.Jacobian(xw.data(), values.data()) != kOk) {
    result.failure = "the Jacobian failed";
    return result;
  }
  return Compare(n, pattern, values, xw, rel_step, [&](int j, double h, double* r) {
    const double x_j = xw[j];
    xw[j] += h;
    const int rc = system.Residual(xw.data(), r);
    xw[j] = x_j;
    return rc;
  });
}

}  // namespace netdae::sim
