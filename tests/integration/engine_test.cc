// tests/integration/engine_test.cc: end-to-end runs of small models against analytic solutions.
#include <gtest/gtest.h>

#include <cmath>

#include "tests/integration/pipeline_util.h"

namespace netdae::testing {
namespace {

// Zero crossings (rising) of a sampled signal, by linear interpolation.
std::vector<double> RisingZeros(const std::vector<double>& t, const std::vector<double>& x) {
  std::vector<double> z;
  for (size_t i = 1; i < x.size(); ++i)
    if (x[i - 1] < 0 && x[i] >= 0) z.push_back(t[i - 1] + (t[i] - t[i - 1]) * (-x[i - 1]) / (x[i] - x[i - 1]));
  return z;
}

TEST(Engine, TwoInertiasAndASpringOscillateAtTheAnalyticFrequency) {
  Pipeline p;
  p.Add("J1", "rotational.Inertia");
  p.Add("J2", "rotational.Inertia");
  p.Add("spring", "rotational.Spring");
  p.Connect({"J1.flange_b", "spring.flange_a"});
  p.Connect({"spring.flange_b", "J2.flange_a"});
  const double J1 = 1.0, J2 = 2.0, c = 100.0;
  p.Set("J1.J", J1);
  p.Set("J2.J", J2);
  p.Set("spring.c", c);
  p.Start("J1.w", 1.0);
  p.Start("J2.w", 0.0);
  p.Start("J1.phi", 0.0);
  p.Start("J2.phi", 0.0);
  p.Build({"spring.tau", "J1.w", "J2.w"});
  EXPECT_EQ(p.compiled->NumStates(), 4);
  EXPECT_EQ(p.compiled->Size(), 4);  // the sorter leaves no algebraic unknowns for IDA
  run::RunOptions o;
  o.stop = 10.0;
  o.interval = 1e-3;
  o.rtol = 1e-9;
  o.atol = 1e-11;
  run::MemorySink sink;
  const run::RunResult r = p.Run(o, sink);
  ASSERT_TRUE(r.ok) << r.message;
  const std::vector<double> tau = sink.Column("spring.tau");
  const std::vector<double> zeros = RisingZeros(sink.times(), tau);
  ASSERT_GE(zeros.size(), 10u);
  const double period = (zeros.back() - zeros.front()) / static_cast<double>(zeros.size() - 1);
  const double omega = 2 * M_PI / period;
  const double expected = std::sqrt(c * (J1 + J2) / (J1 * J2));
  EXPECT_NEAR(omega / expected, 1.0, 1e-4);
  // Momentum is conserved: J1 w1 + J2 w2 = J1 * 1.
  const std::vector<double> w1 = sink.Column("J1.w"), w2 = sink.Column("J2.w");
  for (size_t i = 0; i < w1.size(); i += 500) EXPECT_NEAR(J1 * w1[i] + J2 * w2[i], J1, 1e-7);
}

}  // namespace
}  // namespace netdae::testing
