// solver/structure/dummy_derivatives.h: structural dummy-derivative selection (Mattsson &
// Soederlind 1993): which derivatives of an index-reduced system become algebraic unknowns.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "solver/structure/graph.h"
#include "solver/structure/matching.h"
#include "solver/structure/pantelides.h"

namespace netdae::structure {

/// Knobs for SelectDummyDerivatives().
struct DummyDerivativeOptions {
  /// Per variable (missing entries count as 0): higher means "keep as a state", as Modelica's
  /// stateSelect (never -2, avoid -1, default 0, prefer 1, always 2). A variable's whole
  /// derivative chain shares one priority: the minimum over the chain when any member is
  /// negative (an explicit "avoid" wins), else the maximum, so the value may be set on x or der(x).
  std::span<const int> state_priority;
};

/// The selection. Every list is ascending.
struct DummyDerivativeResult {
  /// False when some level's differentiated equations had no structurally nonsingular set of
  /// derivative columns (deficient_equations lists them) or the final system has no perfect
  /// matching; neither happens after a successful Pantelides().
  bool ok = true;
  /// Derivative variables that become algebraic unknowns ("dummy derivatives").
  std::vector<int> dummy_derivatives;
  /// Variables integrated by the solver: v has a derivative der(v), and neither v nor der(v) is a
  /// dummy. der(v) of each state is that state's derivative unknown (IDA's y').
  std::vector<int> states;
  std::vector<uint8_t> is_dummy;  // per variable
  std::vector<uint8_t> is_state;  // per variable
  std::vector<int> deficient_equations;
  /// Every equation (all orders, the augmented system) matched to a variable that is not a state:
  /// the square system the BLT sorter solves once the states are known.
  Matching matching;
};

/// Dummy derivative selection on an index-reduced system given as the augmented graph and its
/// derivative links (var_derivative / equation_derivative as in PantelidesResult). Mattsson &
/// Soederlind, "Index reduction in differential-algebraic equations using dummy derivatives",
/// SIAM J. Sci. Comput. 14(3), 1993, structural form: starting from the highest-order equations,
/// take the differentiated ones G and candidate columns Z (highest derivatives, initially every
/// highest-derivative variable that is a derivative); choose |G| columns of Z that G can be
/// matched to, as dummies; then step down one order (G := the equations G was differentiated
/// from that are themselves derivatives, Z := the variables the chosen dummies are derivatives
/// of, if those are derivatives too) until G is empty. The choice is the transversal-matroid
/// greedy: candidates in ascending chain priority, ties broken by higher variable index first
/// (so earlier-declared variables stay states), each kept when an augmenting path admits it.
/// That picks a lexicographically lowest-priority dummy set, i.e. keeps preferred states.
DummyDerivativeResult SelectDummyDerivatives(const BipartiteGraph& graph,
                                             std::span<const int> var_derivative,
                                             std::span<const int> equation_derivative,
                                             const DummyDerivativeOptions& options = {});

/// SelectDummyDerivatives on the output of a successful Pantelides().
DummyDerivativeResult SelectDummyDerivatives(const PantelidesResult& reduced,
                                             const DummyDerivativeOptions& options = {});

}  // namespace netdae::structure
