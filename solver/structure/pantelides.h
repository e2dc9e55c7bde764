// solver/structure/pantelides.h: structural index reduction (Pantelides 1988): which equations to
// differentiate, and how often, so the highest derivatives can be matched to the equations.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "solver/structure/graph.h"
#include "solver/structure/matching.h"

namespace netdae::structure {

/// Outcome of Pantelides().
enum class PantelidesStatus {
  kOk,
  // No finite number of differentiations balances the system: the equations conflict or leave
  // variables undetermined (see singular_equations / singular_variables).
  kStructurallySingular,
  // Some equation would need more than PantelidesOptions::max_order differentiations.
  kIndexTooHigh,
};

/// Knobs for Pantelides().
struct PantelidesOptions {
  /// Per input variable, nonzero when it may be differentiated (empty: all). A variable that may
  /// not (e.g. piecewise-constant) keeps no derivative: d/dt of an equation containing it contains
  /// it again but no der() of it. Derivative variables created here are always differentiable.
  std::span<const uint8_t> differentiable;
  /// Largest number of times one equation may be differentiated before giving up.
  int max_order = 100;
};

/// The index-reduced (augmented) system. Input equations and variables keep their indices; new
/// ones are appended. For every variable and equation index i of `graph`:
struct PantelidesResult {
  PantelidesStatus status = PantelidesStatus::kOk;
  /// Input incidence plus the differentiated equations; d/dt e contains {v, der(v) : v in e}.
  BipartiteGraph graph;
  int num_original_equations = 0;
  int num_original_variables = 0;
  std::vector<int> var_derivative;       // der(v)'s index, or kUnmatched when v has none
  std::vector<int> derivative_of;        // u when v = der(u), else kUnmatched (inverse of above)
  std::vector<int> equation_derivative;  // index of d/dt e, or kUnmatched if not differentiated
  std::vector<int> derived_from;         // f when e = d/dt f, else kUnmatched (inverse of above)
  std::vector<int> equation_order;       // how many times e's original was differentiated to get e
  std::vector<int> variable_order;       // derivative order of v above its base variable
  /// Number of equations added (each is one structural differentiation of one equation).
  int num_differentiations = 0;
  /// max over equations of equation_order.
  int max_equation_order = 0;
  /// Structural differentiation index (Pryce's formula): max_equation_order, plus one when some
  /// highest-derivative variable is algebraic (order 0). 3 for the Cartesian pendulum.
  int structural_index = 0;
  /// On kOk: matches every highest-order equation (equation_derivative == kUnmatched) with a
  /// highest-derivative variable (var_derivative == kUnmatched); lower-order equations and
  /// variables are unmatched. On failure: the state reached.
  Matching matching;
  /// On failure, what to show the user. From the up-front check: the over-determined equations
  /// and the under-determined base variables of the system where every variable stands for its
  /// whole derivative chain (Dulmage-Mendelsohn). From the iteration: the subset that could not be
  /// matched (its equations and highest-derivative variables).
  std::vector<int> singular_equations;
  std::vector<int> singular_variables;

  /// True when status is kOk.
  bool ok() const { return status == PantelidesStatus::kOk; }
};

/// Structural index reduction. `var_derivative[v]` is the index of der(v) among the graph's
/// variables or kUnmatched (x and der(x) are distinct variables). Pantelides, "The consistent
/// initialization of differential-algebraic systems", SIAM J. Sci. Stat. Comput. 9(2), 1988:
/// match equations against highest-derivative variables only; when an equation cannot be matched,
/// differentiate the equations and variables its failed augmenting-path search visited.
///
/// Before iterating, a Dulmage-Mendelsohn check of the system with each derivative chain collapsed
/// into one variable reports structurally singular systems (Pantelides would not terminate on
/// them; Pryce, BIT 41(2), 2001). A Hopcroft-Karp start leaves only equations that really need
/// differentiation for the per-equation searches, whose cost is bounded by what gets
/// differentiated.
PantelidesResult Pantelides(const BipartiteGraph& graph, std::span<const int> var_derivative,
                            const PantelidesOptions& options = {});

}  // namespace netdae::structure
