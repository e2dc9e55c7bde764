// tests/integration/robertson_test.cc: the Robertson chemical kinetics problem of SUNDIALS'
// idaRoberts_dns example, written as a netlist Equations component (tests/data/models/
// robertson.json), against the reference values in ../shared/reference/SUNDIALS_idaRoberts.md.
#include <gtest/gtest.h>

#include <cmath>
#include <iterator>
#include <string>
#include <vector>

#include "solver/run/simulator.h"
#include "tests/unit/sim/robertson_reference.h"
#include "tools/netdae/session.h"

namespace netdae::testing {
namespace {

using Reference = testdata::RobertsonRow;

// The reference page's high-accuracy table (3-stage Radau IIA; it matches the Hairer & Wanner
// value at t = 40 and the Bari test set at t = 1e11). The example's own .out file is only as
// accurate as its rtol = 1e-4; these values are the sharp check.
const std::vector<Reference> kRadau(std::begin(testdata::kRobertsonRadau), std::end(testdata::kRobertsonRadau));

TEST(Robertson, EquationsComponentMatchesTheReferenceAtTheExampleOutputTimes) {
  const cli::Library lib = cli::Library::Load();
  const cli::Session s =
      cli::OpenSession(lib, std::string(NETDAE_SOURCE_DIR) + "/tests/data/models/robertson.json", {}, true);
  // y3 = 1 - y1 - y2 is explicit: IDA integrates y1 and y2.
  EXPECT_EQ(s.compiled->NumStates(), 2);
  EXPECT_EQ(s.compiled->Size(), 2);
  const run::RunOptions o = cli::RunOptionsOf(s.loaded.experiment);
  run::MemorySink sink;
  const run::RunResult r = run::Simulate(s.compiled, s.loaded.parameter_values, o, sink);
  ASSERT_TRUE(r.ok) << r.message;
  // The start, then exactly the example's 12 output times.
  const auto& t = sink.times();
  ASSERT_EQ(t.size(), kRadau.size() + 1);
  EXPECT_EQ(t[0], 0.0);
  const auto y1 = sink.Column("rob.y1"), y2 = sink.Column("rob.y2"), y3 = sink.Column("rob.y3");
  EXPECT_EQ(y1[0], 1.0);
  EXPECT_EQ(y2[0], 0.0);
  EXPECT_EQ(y3[0], 0.0);
  for (size_t k = 0; k < kRadau.size(); ++k) {
    const Reference& ref = kRadau[k];
    const size_t i = k + 1;
    EXPECT_EQ(t[i], ref.t);
    // Run with rtol = 1e-8: every species within 1e-6 of its own size (y1 and y2 fall to 5e-8 and
    // 2e-13 while y3 goes to 1), and the mass balance exact.
    EXPECT_NEAR(y1[i], ref.y1, 1e-6 * ref.y1) << "y1 at t = " << ref.t;
    EXPECT_NEAR(y2[i], ref.y2, 1e-6 * ref.y2) << "y2 at t = " << ref.t;
    EXPECT_NEAR(y3[i], ref.y3, 1e-6 * ref.y3) << "y3 at t = " << ref.t;
    EXPECT_NEAR(y1[i] + y2[i] + y3[i], 1.0, 1e-14) << ref.t;
  }
  // SUNDIALS' own pass/fail test (check_ans) at t = 4e10: WRMS norm of the error with weights
  // 1/(rtol |ref| + 10 atol), rtol = 1e-4, atol = (1e-8, 1e-6, 1e-6), below 1.
  {
    const double ref[3] = {5.2083474251394888e-08, 2.0833390772616859e-13, 9.9999994791631752e-01};
    const double atol[3] = {1e-8, 1e-6, 1e-6};
    const double y[3] = {y1.back(), y2.back(), y3.back()};
    double sum = 0.0;
    for (int j = 0; j < 3; ++j) {
      const double w = 1.0 / (1e-4 * std::fabs(ref[j]) + 10.0 * atol[j]);
      sum += (y[j] - ref[j]) * w * (y[j] - ref[j]) * w;
    }
    EXPECT_LT(std::sqrt(sum / 3.0), 1.0);
  }
  // The example's root functions, as relations: y3 = 0.01 at t = 0.26401907819 and y1 = 1e-4 at
  // t = 2.0795496883e7 (the reference page's high-accuracy instants).
  ASSERT_EQ(r.event_times.size(), 2u);
  EXPECT_NEAR(r.event_times[0], 0.26401907819, 1e-7);
  EXPECT_NEAR(r.event_times[1], 2.0795496883e7, 1e-6 * 2.0795496883e7);
  const auto high = sink.Column("rob.y3_high"), low = sink.Column("rob.y1_low");
  for (size_t i = 0; i < t.size(); ++i) {
    EXPECT_EQ(high[i], t[i] > 0.26401907819 ? 1.0 : 0.0) << t[i];
    EXPECT_EQ(low[i], t[i] > 2.0795496883e7 ? 1.0 : 0.0) << t[i];
  }
}

}  // namespace
}  // namespace netdae::testing
