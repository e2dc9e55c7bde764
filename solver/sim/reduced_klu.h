// solver/sim/reduced_klu.h: a direct linear solver for IDA that eliminates the derivative-chain
// rows (F_k = d(y_j) - y'_k, such as der(phi) = w) from the iteration matrix and factors the rest
// with SUNLinSol_KLU.
//
// Row k of such a chain has two entries, -cj at column k and a = d'(y_j) at column j, so its
// unknown is d_k = (b_k - a d_j) / (-cj) once d_j is known. Substituting that into the other rows (a Schur
// complement on a diagonal block, exact, no pivoting choice involved) leaves a system in the other
// unknowns whose column j gains column k's entries divided by cj. For a mechanical model, where
// every angle's row is such a link, the factored system is the speeds' alone: half the size, and
// with about half the factors' nonzeros for a torsional chain.
#pragma once

#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>

#include <cstdint>
#include <span>
#include <vector>

#include "solver/sim/dae_system.h"

namespace netdae::sim {

/// Which rows and columns a ReducedKlu solver eliminates, and how the reduced matrix is formed
/// from the full one. Depends only on the sparsity pattern; built once per problem.
struct ReductionPlan {
  int n = 0;       // full size
  int m = 0;       // reduced size (n - links.size())
  struct Link {
    int row = 0;           // eliminated row and column k (its pivot is entry (k, k))
    int other = 0;         // the kept column j of row k
    int64_t pivot_nz = 0;  // slot of (k, k) in the full pattern
    int64_t other_nz = 0;  // slot of (k, j)
  };
  std::vector<Link> links;
  std::vector<int> reduced_index;  // full index -> reduced index, -1 if eliminated
  std::vector<int> full_index;     // reduced index -> full index
  SparsityPattern pattern;         // the reduced matrix's pattern (m x m)
  // Reduced value[nz] = full[direct[nz]] (or 0 if direct[nz] < 0), then for each fill term
  // value[dst] -= full[src] * ratio[link], ratio = other entry / pivot of that link.
  std::vector<int64_t> direct;
  struct Term {
    int64_t dst = 0;  // reduced slot (fill) or reduced row (right-hand side)
    int64_t src = 0;  // full slot of (r, k)
    int link = 0;
  };
  std::vector<Term> fill;
  // Right-hand side: b_red[i] = b[full_index[i]] - sum full[src] / pivot * b[k], over the terms
  // with dst = i, sorted by dst; rhs_ptr and rhs_row (the link's row k) index them by reduced row.
  std::vector<Term> rhs;
  std::vector<int64_t> rhs_ptr;
  std::vector<int> rhs_row;

  /// Plans the elimination of the candidate rows that qualify: row k's pattern entries are exactly
  /// columns k and j != k, column j is not itself eliminated, and column k is nobody's kept column.
  /// Candidates are taken greedily in the order given. An empty plan (no links) means "don't".
  static ReductionPlan Make(const SparsityPattern& full, std::span<const int> candidates);
};

/// A SUNLinearSolver of type DIRECT for IDA: setup forms the reduced matrix from IDA's full one and
/// factors it with an inner SUNLinSol_KLU; solve eliminates, solves and back-substitutes. With a
/// plan that has no links, KLU factors IDA's matrix `full` itself. Either way KLU's analysis (its
/// fill-reducing order) is kept across IDA's re-initializations, since the pattern never changes:
/// after a restart the matrix is refactored with the pivot order it has, and analysed afresh only
/// if that fails. The caller owns the returned solver (SUNLinSolFree frees it all).
SUNLinearSolver MakeReducedKluSolver(ReductionPlan plan, SUNMatrix full, SUNContext ctx);

/// How many symbolic analyses a solver from MakeReducedKluSolver has made (-1 for another solver).
long KluAnalyses(SUNLinearSolver s);

}  // namespace netdae::sim
