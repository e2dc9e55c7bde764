// solver/sim/csc_matrix.cc: pattern validation and copying into SUNDIALS sparse matrices.
#include "solver/sim/csc_matrix.h"

#include <sunmatrix/sunmatrix_sparse.h>

#include <algorithm>
#include <cstdint>
#include <type_traits>

namespace netdae::sim {

static_assert(std::is_same_v<sunindextype, int64_t>,
              "SparsityPattern stores int64_t indices; SUNDIALS must be built with 64-bit indices "
              "for WritePattern's straight copy");

std::string CheckPattern(const SparsityPattern& pattern, int n) {
  if (pattern.n != n) {
    return "pattern is " + std::to_string(pattern.n) + " x " + std::to_string(pattern.n) +
           " but the system has " + std::to_string(n) + " unknowns";
  }
  if (pattern.colptr.size() != static_cast<size_t>(n) + 1) {
    return "colptr has " + std::to_string(pattern.colptr.size()) + " entries, expected " +
           std::to_string(n + 1);
  }
  if (pattern.colptr[0] != 0) return "colptr[0] is not 0";
  const int64_t nnz = pattern.colptr.back();
  if (nnz < 1) return "pattern has no entries";
  if (pattern.rowind.size() != static_cast<size_t>(nnz)) {
    return "rowind has " + std::to_string(pattern.rowind.size()) + " entries but colptr[n] is " +
           std::to_string(nnz);
  }
  for (int j = 0; j < n; ++j) {
    const int64_t begin = pattern.colptr[j];
    const int64_t end = pattern.colptr[j + 1];
    if (end < begin) return "colptr decreases at column " + std::to_string(j);
    for (int64_t p = begin; p < end; ++p) {
      const int64_t row = pattern.rowind[p];
      if (row < 0 || row >= n) {
        return "row index " + std::to_string(row) + " out of range in column " + std::to_string(j);
      }
      if (p > begin && row <= pattern.rowind[p - 1]) {
        return "rows not strictly increasing in column " + std::to_string(j);
      }
    }
  }
  return {};
}

void WritePattern(const SparsityPattern& pattern, SUNMatrix a) noexcept {
  std::copy(pattern.colptr.begin(), pattern.colptr.end(), SM_INDEXPTRS_S(a));
  std::copy(pattern.rowind.begin(), pattern.rowind.end(), SM_INDEXVALS_S(a));
}

}  // namespace netdae::sim
