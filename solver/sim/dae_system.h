// solver/sim/dae_system.h: the interfaces the numerical engine integrates and solves. The compiler
// implements them from a sorted model; tests implement them by hand. Nothing here knows components.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace netdae::sim {

/// A square sparse pattern in compressed sparse column form (0-based), fixed for a problem's life.
struct SparsityPattern {
  int n = 0;
  std::vector<int64_t> colptr;  // size n + 1
  std::vector<int64_t> rowind;  // size nnz, rows sorted within each column
  int64_t nnz() const { return colptr.empty() ? 0 : colptr.back(); }
};

/// Return codes of the callbacks, as SUNDIALS reads them.
inline constexpr int kOk = 0;
inline constexpr int kRecoverable = 1;  // e.g. sqrt of a negative number: IDA retries a smaller step
inline constexpr int kFatal = -1;

/// F(t, y, y') = 0 with a sparse iteration matrix dF/dy + cj dF/dy'. Implementations must not
/// allocate or throw inside the callbacks; one instance is used by one thread at a time.
class DaeSystem {
 public:
  virtual ~DaeSystem() = default;
  virtual int Size() const = 0;
  virtual int Residual(double t, const double* y, const double* yp, double* r) = 0;
  /// Values of dF/dy + cj dF/dy' in Pattern()'s slot order.
  virtual int Jacobian(double t, double cj, const double* y, const double* yp, double* values) = 0;
  virtual const SparsityPattern& Pattern() const = 0;
  /// Zero-crossing functions g(t, y, y'); IDA locates their sign changes.
  virtual int NumRoots() const { return 0; }
  virtual int Roots(double /*t*/, const double* /*y*/, const double* /*yp*/, double* /*g*/) { return kOk; }
  /// Rows k whose residual is F_k = d(t, y_j) - y'_k for one other unknown j and nothing else (a
  /// derivative chain such as der(phi) = w). Their Jacobian row is d'(y_j) at column j and exactly
  /// -cj at column k, so the linear solver may eliminate y_k with them (see reduced_klu.h).
  virtual std::span<const int> LinkRows() const { return {}; }
};

/// G(x) = 0 with a sparse Jacobian: the shape of every initialization pass.
class NonlinearSystem {
 public:
  virtual ~NonlinearSystem() = default;
  virtual int Size() const = 0;
  virtual int Residual(const double* x, double* r) = 0;
  /// Values of dG/dx in Pattern()'s slot order.
  virtual int Jacobian(const double* x, double* values) = 0;
  virtual const SparsityPattern& Pattern() const = 0;
};

}  // namespace netdae::sim
