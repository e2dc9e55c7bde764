// tests/integration/jacobian_test.cc: the compiled model's coloured forward-mode Jacobian
// dF/dy + cj dF/dy' against central finite differences, with no dependency missing from the
// structurally found pattern, on models with torn loops, index reduction and tables.
#include <gtest/gtest.h>

#include <random>

#include "core/flatten/parameters.h"
#include "solver/sim/jacobian_check.h"
#include "tests/integration/pipeline_util.h"

namespace netdae::testing {
namespace {

void ExpectJacobianMatches(Pipeline& p, double t) {
  compile::Instance inst(p.compiled, flatten::EvaluateParameters(p.flat));
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  const int n = p.compiled->Size();
  std::vector<double> y(n), yp(n);
  for (int trial = 0; trial < 5; ++trial) {
    for (int i = 0; i < n; ++i) {
      y[i] = u(rng);
      yp[i] = u(rng);
    }
    for (double cj : {1.0, 37.5}) {
      const sim::JacobianCheckResult r = sim::CheckJacobian(inst, t, y, yp, cj);
      // Finite differences of residuals of size ~c*phi (c = 1e5 by default) carry ~1e-5 relative noise.
      EXPECT_TRUE(r.ok(1e-4)) << r.Describe();
    }
  }
}

TEST(Jacobian, ChainWithDampersMatchesFiniteDifferences) {
  Pipeline p;
  p.Add("J1", "rotational.Inertia");
  p.Add("J2", "rotational.Inertia");
  p.Add("J3", "rotational.Inertia");
  p.Add("k12", "rotational.SpringDamper");
  p.Add("k23", "rotational.SpringDamper");
  p.Add("src", "signal.Sine");
  p.Add("drive", "rotational.Torque");
  p.Connect({"J1.flange_b", "k12.flange_a"});
  p.Connect({"k12.flange_b", "J2.flange_a"});
  p.Connect({"J2.flange_b", "k23.flange_a"});
  p.Connect({"k23.flange_b", "J3.flange_a"});
  p.Connect({"src.y", "drive.tau"});
  p.Connect({"drive.flange", "J1.flange_a"});
  p.Set("k12.d", 3.0);
  p.Set("k23.d", 0.5);
  p.Build();
  ExpectJacobianMatches(p, 0.3);
}

// A nonlinear algebraic loop: x + y^3 = u(t), x*y + exp(x) = 2 - torn, so IDA iterates on it.
class Loop final : public model::Component {
 public:
  explicit Loop(model::ComponentContext& ctx) : Component(ctx) {
    const sym::Expr x = DeclareVariable("x", "1", "x", {.start = 0.5});
    const sym::Expr y = DeclareVariable("y", "1", "y", {.start = 0.5});
    const sym::Expr z = DeclareVariable("z", "1", "integral of x*y", {.start = 0.0, .fixed = true});
    AddEquation(x + y * y * y == 1.0 + 0.1 * sym::sin(time()));
    AddEquation(x * y + sym::exp(x) == 2.0);
    AddEquation(sym::der(z) == x * y + sym::tanh(z));
  }
};

TEST(Jacobian, TornNonlinearLoopMatchesFiniteDifferences) {
  Pipeline p;
  model::ComponentContext cc(*p.ctx, "loop", "Loop");
  p.root.AdoptChild(std::make_unique<Loop>(cc));
  p.Build();
  EXPECT_GE(p.schedule.stats.algebraic_blocks, 1);
  EXPECT_GE(p.compiled->Size() - p.compiled->NumStates(), 1);  // a tear variable reaches IDA
  ExpectJacobianMatches(p, 0.7);
  run::RunOptions o;
  o.stop = 1.0;
  run::MemorySink sink;
  const run::RunResult r = p.Run(o, sink);
  ASSERT_TRUE(r.ok) << r.message;
}

TEST(Jacobian, IndexReducedPendulumMatchesFiniteDifferences) {
  Pipeline p;
  p.Add("ref", "signal.Sine");
  p.Add("speed", "rotational.Speed", {{"exact", true}});
  p.Add("J", "rotational.Inertia");
  p.Add("k", "rotational.SpringDamper");
  p.Add("J2", "rotational.Inertia");
  p.Connect({"ref.y", "speed.w_ref"});
  p.Connect({"speed.flange", "J.flange_a"});
  p.Connect({"J.flange_b", "k.flange_a"});
  p.Connect({"k.flange_b", "J2.flange_a"});
  p.Build();
  ExpectJacobianMatches(p, 0.2);
}

}  // namespace
}  // namespace netdae::testing
