// solver/structure/blt.h: block lower triangular ordering of a matched system: the strongly
// connected components of the equation dependency graph, in evaluation order (Tarjan 1972).
#pragma once

#include <span>
#include <vector>

#include "solver/structure/graph.h"
#include "solver/structure/matching.h"

namespace netdae::structure {

/// Blocks stored flat: block b owns positions block_begin[b] .. block_begin[b + 1] - 1 of
/// `equations` and `variables`, and variables[i] is the variable equations[i] is matched to.
/// Blocks are in evaluation order: every block comes after all blocks it depends on.
struct BltResult {
  std::vector<int> block_begin;        // size NumBlocks() + 1
  std::vector<int> equations;          // all equations, grouped by block
  std::vector<int> variables;          // parallel to equations
  std::vector<int> block_of_equation;  // size NumEquations(): the block each equation is in

  /// Number of blocks.
  int NumBlocks() const { return static_cast<int>(block_begin.size()) - 1; }
  /// Size of block b (1 for an explicit scalar assignment, > 1 for an algebraic loop).
  int BlockSize(int b) const { return block_begin[b + 1] - block_begin[b]; }
  /// Equations of block b.
  std::span<const int> BlockEquations(int b) const {
    return {equations.data() + block_begin[b], static_cast<size_t>(BlockSize(b))};
  }
  /// Variables of block b, parallel to BlockEquations(b).
  std::span<const int> BlockVariables(int b) const {
    return {variables.data() + block_begin[b], static_cast<size_t>(BlockSize(b))};
  }
};

/// Sorts a matched system into BLT form. Every equation must be matched; variables left unmatched
/// are treated as known inputs (e.g. states). Equation e depends on equation f when e contains the
/// variable matched to f. Tarjan, "Depth-first search and linear graph algorithms", SIAM J.
/// Comput. 1(2), 1972, run iteratively (no recursion, so chains of 1e6 equations are fine): O(E).
BltResult SortBlt(const BipartiteGraph& graph, const Matching& matching);

}  // namespace netdae::structure
