// solver/structure/tearing.h: tearing of one algebraic loop (a BLT block): which variables to
// iterate on so the rest of the block is a sequence of explicit assignments.
#pragma once

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "solver/structure/graph.h"

namespace netdae::structure {

/// One torn block. Evaluation: take the tear variables as given, run `assignments` in order
/// (each equation solved explicitly for its variable, from already-known values), then evaluate
/// the residual equations, which a nonlinear solver drives to zero by adjusting the tear variables.
struct TearingResult {
  /// (equation, variable) in evaluation order; every edge used is solvable.
  std::vector<std::pair<int, int>> assignments;
  /// Iteration unknowns, ascending.
  std::vector<int> tear_variables;
  /// Equations left as residuals, ascending; as many as tear_variables.
  std::vector<int> residual_equations;
};

/// Tears the block (block_equations, block_variables) of `graph` (same count, e.g. one BLT block).
/// solvable_edge[k] != 0 when edge k's equation can be solved explicitly for its variable (size
/// graph.NumEdges()). Variables outside the block count as known. Cost O(E_block log N_block),
/// independent of the graph's size, so tearing every block of a large model stays linear.
///
/// Heuristic after Cellier & Kofman, "Continuous System Simulation", Springer 2006, ch. 7
/// (Tarjan-style causalization with tearing): repeatedly (1) solve forward any equation with one
/// unknown left, if solvable for it; (2) solve backward (evaluated last) any unknown left in one
/// equation, if solvable there; (3) tear an unknown no remaining equation can be solved for (it can
/// never be assigned); (4) otherwise tear the unknown in the most remaining equations, ties broken
/// by how many equations it leaves with a single unknown, then by lower index. Equations whose
/// unknowns are all gone without being assigned become residuals.
TearingResult TearBlock(const BipartiteGraph& graph, std::span<const int> block_equations,
                        std::span<const int> block_variables,
                        std::span<const uint8_t> solvable_edge);

}  // namespace netdae::structure
