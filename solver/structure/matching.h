// solver/structure/matching.h: maximum-cardinality matching of equations to variables
// (Hopcroft & Karp 1973), optionally restricted to subsets of equations, variables or edges.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "solver/structure/graph.h"

namespace netdae::structure {

/// A matching: equation e is paired with variable var_of_eq[e] and vice versa (kUnmatched if
/// unpaired). The two arrays are always mutually consistent.
struct Matching {
  std::vector<int> var_of_eq;  // size NumEquations()
  std::vector<int> eq_of_var;  // size NumVariables()
  int size = 0;                // number of matched pairs

  Matching() = default;
  /// An empty matching for a graph of the given shape.
  Matching(int num_equations, int num_variables)
      : var_of_eq(num_equations, kUnmatched), eq_of_var(num_variables, kUnmatched) {}
  /// True when every equation and every variable is matched (so the graph is square).
  bool IsPerfect() const {
    return size == static_cast<int>(var_of_eq.size()) && size == static_cast<int>(eq_of_var.size());
  }
  /// True when every equation is matched (variables may be left over).
  bool CoversEquations() const { return size == static_cast<int>(var_of_eq.size()); }
};

/// Restrictions and warm start for MaximumMatching. Every span is either empty (no restriction)
/// or sized to the graph (equations, variables, edges respectively); nonzero means allowed.
struct MatchingOptions {
  std::span<const uint8_t> allowed_equations;
  std::span<const uint8_t> allowed_variables;
  std::span<const uint8_t> allowed_edges;  // indexed by BipartiteGraph edge id
  /// Pairs to start from (must use allowed edges only); augmenting keeps their number growing.
  const Matching* initial = nullptr;
  /// Pair each unmatched equation with its first free allowed variable before augmenting: cheap,
  /// and on DAE incidence it usually leaves only a few equations for the augmenting phases.
  bool greedy_start = true;
};

/// Maximum-cardinality matching over the allowed edges (an edge is allowed when its equation, its
/// variable and the edge itself are allowed). Hopcroft & Karp, "An n^{5/2} algorithm for maximum
/// matchings in bipartite graphs", SIAM J. Comput. 2(4), 1973: O(E sqrt(V)), DFS iterative.
Matching MaximumMatching(const BipartiteGraph& graph, const MatchingOptions& options = {});

}  // namespace netdae::structure
