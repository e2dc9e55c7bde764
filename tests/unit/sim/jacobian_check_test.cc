// tests/unit/sim/jacobian_check_test.cc: CheckJacobian accepts a right Jacobian, points at a wrong
// entry, and finds a dependency missing from the pattern.
#include "solver/sim/jacobian_check.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace netdae::sim {
namespace {

// F0 = y0' - y0 y1, F1 = sin(y0) + y1^2 (semi-explicit, with a knob for a wrong entry and a
// knob for a pattern that misses dF1/dy0).
class Small final : public DaeSystem {
 public:
  Small(bool wrong_entry, bool drop_dependency) : wrong_(wrong_entry), drop_(drop_dependency) {
    pattern_.n = 2;
    if (drop_) {
      pattern_.colptr = {0, 1, 3};
      pattern_.rowind = {0, 0, 1};
    } else {
      pattern_.colptr = {0, 2, 4};
      pattern_.rowind = {0, 1, 0, 1};
    }
  }
  int Size() const override { return 2; }
  int Residual(double, const double* y, const double* yp, double* r) override {
    r[0] = yp[0] - y[0] * y[1];
    r[1] = std::sin(y[0]) + y[1] * y[1];
    return kOk;
  }
  int Jacobian(double, double cj, const double* y, const double*, double* v) override {
    int p = 0;
    v[p++] = cj - y[1];
    if (!drop_) v[p++] = std::cos(y[0]);
    v[p++] = -y[0];
    v[p++] = wrong_ ? 3.0 * y[1] : 2.0 * y[1];
    return kOk;
  }
  const SparsityPattern& Pattern() const override { return pattern_; }

 private:
  bool wrong_, drop_;
  SparsityPattern pattern_;
};

TEST(SimJacobianCheck, AcceptsTheRightJacobian) {
  Small system(false, false);
  const std::vector<double> y = {0.7, -1.3}, yp = {0.2, 0.0};
  const JacobianCheckResult r = CheckJacobian(system, 0.0, y, yp, 25.0);
  EXPECT_TRUE(r.ok(1e-6)) << r.Describe();
}

TEST(SimJacobianCheck, PointsAtAWrongEntry) {
  Small system(true, false);
  const std::vector<double> y = {0.7, -1.3}, yp = {0.2, 0.0};
  const JacobianCheckResult r = CheckJacobian(system, 0.0, y, yp, 25.0);
  EXPECT_FALSE(r.ok(1e-6));
  EXPECT_EQ(r.worst_row, 1);
  EXPECT_EQ(r.worst_col, 1);
  EXPECT_NEAR(r.worst_fd, -2.6, 1e-6);
}

TEST(SimJacobianCheck, FindsADependencyMissingFromThePattern) {
  Small system(false, true);
  const std::vector<double> y = {0.7, -1.3}, yp = {0.2, 0.0};
  const JacobianCheckResult r = CheckJacobian(system, 0.0, y, yp, 25.0);
  EXPECT_LT(r.max_error, 1e-6);
  EXPECT_FALSE(r.ok(1e-6));
  EXPECT_EQ(r.outside_row, 1);
  EXPECT_EQ(r.outside_col, 0);
}

}  // namespace
}  // namespace netdae::sim
