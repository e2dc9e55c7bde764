// tests/unit/structure/dummy_derivatives_test.cc: dummy derivative selection after Pantelides.
#include "solver/structure/dummy_derivatives.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "solver/structure/blt.h"
#include "tests/unit/structure/structure_models.h"

namespace netdae::structure {
namespace {

// The invariants of a valid selection: a dummy's derivative is a dummy, states are exactly the
// non-dummy variables with a non-dummy derivative, and the final system is square and matched.
void ExpectValid(const PantelidesResult& p, const DummyDerivativeResult& d) {
  ASSERT_TRUE(d.ok);
  const int n_var = p.graph.NumVariables();
  for (int v = 0; v < n_var; ++v) {
    const int dv = p.var_derivative[v];
    if (d.is_dummy[v]) {
      EXPECT_NE(p.derivative_of[v], kUnmatched) << "only derivatives can be dummies";
      if (dv != kUnmatched) { EXPECT_TRUE(d.is_dummy[dv]) << "derivative of dummy " << v; }
    }
    EXPECT_EQ(d.is_state[v] != 0, dv != kUnmatched && !d.is_dummy[v] && !d.is_dummy[dv]);
  }
  EXPECT_EQ(std::count(d.is_state.begin(), d.is_state.end(), 1),
            static_cast<long>(d.states.size()));
  EXPECT_TRUE(d.matching.CoversEquations());
  EXPECT_EQ(p.graph.NumEquations(), n_var - static_cast<int>(d.states.size()));
  for (const int s : d.states) EXPECT_EQ(d.matching.eq_of_var[s], kUnmatched);
  // What the integrator gets must sort.
  const BltResult blt = SortBlt(p.graph, d.matching);
  EXPECT_EQ(blt.equations.size(), static_cast<size_t>(p.graph.NumEquations()));
}

TEST(StructureDummyDerivatives, PendulumKeepsTwoStates) {
  namespace pd = testing::pendulum;
  const testing::Model m = pd::Make();
  const PantelidesResult p = Pantelides(m.graph, m.var_derivative);
  ASSERT_TRUE(p.ok());
  const DummyDerivativeResult d = SelectDummyDerivatives(p);
  ExpectValid(p, d);
  EXPECT_EQ(d.states.size(), 2u);
  EXPECT_EQ(d.dummy_derivatives.size(), 4u);  // 3 at the second-derivative level, 1 below
  // One position and its own velocity: a consistent pair, never x and vy.
  ASSERT_EQ(d.states.size(), 2u);
  const bool x_pair = d.states == std::vector<int>{pd::kX, pd::kVx};
  const bool y_pair = d.states == std::vector<int>{pd::kY, pd::kVy};
  EXPECT_TRUE(x_pair || y_pair);
}

TEST(StructureDummyDerivatives, PriorityKeepsPreferredState) {
  namespace pd = testing::pendulum;
  const testing::Model m = pd::Make();
  const PantelidesResult p = Pantelides(m.graph, m.var_derivative);
  ASSERT_TRUE(p.ok());
  for (const int preferred : {pd::kX, pd::kY}) {
    std::vector<int> priority(pd::kLambda + 1, 0);
    priority[preferred] = 1;  // stateSelect.prefer
    DummyDerivativeOptions o;
    o.state_priority = priority;
    const DummyDerivativeResult d = SelectDummyDerivatives(p, o);
    ExpectValid(p, d);
    EXPECT_EQ(d.states.size(), 2u);
    EXPECT_TRUE(d.is_state[preferred]) << "preferred " << preferred;
    // "avoid" on the same variable makes the other position the state.
    priority[preferred] = -1;
    const DummyDerivativeResult a = SelectDummyDerivatives(p, o);
    ExpectValid(p, a);
    EXPECT_FALSE(a.is_state[preferred]);
    EXPECT_TRUE(a.is_state[preferred == pd::kX ? pd::kY : pd::kX]);
  }
}

TEST(StructureDummyDerivatives, PrescribedSpeedLeavesAngleAsState) {
  namespace in = testing::inertia;
  const testing::Model m = in::Make(/*prescribe_angle=*/false);
  const PantelidesResult p = Pantelides(m.graph, m.var_derivative);
  ASSERT_TRUE(p.ok());
  const DummyDerivativeResult d = SelectDummyDerivatives(p);
  ExpectValid(p, d);
  EXPECT_EQ(d.dummy_derivatives, (std::vector<int>{in::kDw}));
  EXPECT_EQ(d.states, (std::vector<int>{in::kPhi}));
}

TEST(StructureDummyDerivatives, PrescribedAngleLeavesNoState) {
  namespace in = testing::inertia;
  const testing::Model m = in::Make(/*prescribe_angle=*/true);
  const PantelidesResult p = Pantelides(m.graph, m.var_derivative);
  ASSERT_TRUE(p.ok());
  const DummyDerivativeResult d = SelectDummyDerivatives(p);
  ExpectValid(p, d);
  EXPECT_TRUE(d.states.empty());
  EXPECT_EQ(d.dummy_derivatives.size(), 3u);  // der(phi), der(der(phi)), der(w)
}

TEST(StructureDummyDerivatives, IndexOneHasNoDummies) {
  BipartiteGraph rc(3, {{1, 2}, {2, 0}});
  const std::vector<int> der = {1, kUnmatched, kUnmatched};
  const PantelidesResult p = Pantelides(rc, der);
  ASSERT_TRUE(p.ok());
  const DummyDerivativeResult d = SelectDummyDerivatives(p);
  ExpectValid(p, d);
  EXPECT_TRUE(d.dummy_derivatives.empty());
  EXPECT_EQ(d.states, (std::vector<int>{0}));
}

}  // namespace
}  // namespace netdae::structure
