// solver/structure/dulmage_mendelsohn.h: coarse Dulmage-Mendelsohn decomposition of a possibly
// non-square system into over-, under- and well-determined parts, for structural diagnostics.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "solver/structure/graph.h"
#include "solver/structure/matching.h"

namespace netdae::structure {

/// The coarse decomposition. Every list is ascending; each unknown variable and each equation is
/// in exactly one of the three parts. Unmatched equations are always in the over-determined part
/// and unmatched variables always in the under-determined part.
struct DmDecomposition {
  Matching matching;  // a maximum matching (restricted to the unknown variables)
  // Over-determined: equations reachable from an unmatched equation by alternating paths, and the
  // variables they contain. More equations than variables: "these equations conflict".
  std::vector<int> over_equations, over_variables;
  // Under-determined: variables reachable from an unmatched variable by alternating paths, and
  // the equations containing them. More variables than equations: "these are undetermined".
  std::vector<int> under_equations, under_variables;
  // Well-determined: the rest, square and perfectly matched.
  std::vector<int> well_equations, well_variables;
  // The unmatched ones (subsets of over_equations / under_variables). Which ones are unmatched
  // depends on the matching; the three parts do not.
  std::vector<int> unmatched_equations, unmatched_variables;

  /// True when the system is square and structurally nonsingular.
  bool IsWellDetermined() const { return over_equations.empty() && under_variables.empty(); }
};

/// Decomposes the system whose unknowns are the variables with unknown[v] != 0 (empty span: all);
/// other variables are treated as known and appear in no list. Pothen & Fan, "Computing the block
/// triangular form of a sparse matrix", ACM TOMS 16(4), 1990 (coarse decomposition). O(E sqrt V).
DmDecomposition DulmageMendelsohn(const BipartiteGraph& graph,
                                  std::span<const uint8_t> unknown = {});

}  // namespace netdae::structure
