// solver/sim/csc_matrix.h: checks a SparsityPattern and writes it into a SUNDIALS CSC matrix, the
// glue between DaeSystem / NonlinearSystem patterns and the KLU solver.
#pragma once

#include <sundials/sundials_matrix.h>

#include <string>

#include "solver/sim/dae_system.h"

namespace netdae::sim {

/// Empty if pattern is a valid n x n CSC pattern (colptr of size n + 1 from 0, non-decreasing,
/// rows in range and strictly increasing within each column), else what is wrong with it.
std::string CheckPattern(const SparsityPattern& pattern, int n);

/// Rewrites a's column pointers and row indices from pattern (a must be CSC with room for
/// pattern.nnz() entries). Called before every Jacobian fill: SUNDIALS' linear solver setup zeroes
/// the whole matrix, index arrays included.
void WritePattern(const SparsityPattern& pattern, SUNMatrix a) noexcept;

}  // namespace netdae::sim
