// solver/sim/sundials_raii.h: owning handles for every SUNDIALS object netdae creates (context,
// serial vectors, sparse matrix, KLU solver, IDA and KINSOL memory), and the message capture.
#pragma once

#include <ida/ida.h>
#include <kinsol/kinsol.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nvector.h>
#include <sundials/sundials_types.h>

#include <memory>
#include <string>
#include <type_traits>

namespace netdae::sim {

struct ContextDeleter {
  void operator()(SUNContext ctx) const noexcept { SUNContext_Free(&ctx); }
};
struct NVectorDeleter {
  void operator()(N_Vector v) const noexcept { N_VDestroy(v); }
};
struct MatrixDeleter {
  void operator()(SUNMatrix m) const noexcept { SUNMatDestroy(m); }
};
struct LinearSolverDeleter {
  void operator()(SUNLinearSolver s) const noexcept { SUNLinSolFree(s); }
};
struct IdaMemoryDeleter {
  void operator()(void* mem) const noexcept { IDAFree(&mem); }
};
struct KinMemoryDeleter {
  void operator()(void* mem) const noexcept { KINFree(&mem); }
};

// The SUNDIALS handle types are pointers to opaque structs; the unique_ptrs own the pointee.
// Destroy in reverse order of creation: solver memory, linear solver, matrix, vectors, context
// (declare members in creation order and C++ does this).
using ContextPtr = std::unique_ptr<std::remove_pointer_t<SUNContext>, ContextDeleter>;
using NVectorPtr = std::unique_ptr<std::remove_pointer_t<N_Vector>, NVectorDeleter>;
using MatrixPtr = std::unique_ptr<std::remove_pointer_t<SUNMatrix>, MatrixDeleter>;
using LinearSolverPtr =
    std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, LinearSolverDeleter>;
using IdaMemoryPtr = std::unique_ptr<void, IdaMemoryDeleter>;
using KinMemoryPtr = std::unique_ptr<void, KinMemoryDeleter>;

// Factories throw netdae::Error when SUNDIALS returns nothing (out of memory, bad sizes), so a
// handle that exists is always valid.

/// A fresh SUNDIALS context (one per solver instance: contexts are not shared between threads).
ContextPtr MakeContext();
/// A serial vector of length n made by N_VNew_Serial; optionally with netdae's fast kernels.
NVectorPtr MakeSerialVector(sunindextype n, SUNContext ctx, bool fast_kernels = false);
/// An n x n compressed-sparse-column matrix with room for nnz entries.
MatrixPtr MakeSparseMatrix(sunindextype n, sunindextype nnz, SUNContext ctx);
/// A KLU direct solver for matrix a, with vectors shaped like y.
LinearSolverPtr MakeKluSolver(N_Vector y, SUNMatrix a, SUNContext ctx);
/// Empty IDA memory (IDAInit still to be called).
IdaMemoryPtr MakeIdaMemory(SUNContext ctx);
/// Empty KINSOL memory (KINInit still to be called).
KinMemoryPtr MakeKinMemory(SUNContext ctx);

/// The last error and warning a SUNDIALS solver reported. Installed as the solver's error handler
/// so nothing is printed to stderr; the owner turns the text into its own diagnostics.
struct SolverMessages {
  int last_error_code = 0;
  std::string last_error;    // "IDASolve: At t = ..., the corrector convergence failed ..."
  std::string last_warning;  // warnings (code IDA_WARNING / KIN_WARNING) are kept apart
  long num_warnings = 0;
  void Clear();
};

/// The C error handler for IDASetErrHandlerFn and KINSetErrHandlerFn; data is a SolverMessages*.
/// Never throws (a failed string allocation just loses the text).
void CaptureSolverMessage(int error_code, const char* module, const char* function, char* msg,
                          void* data) noexcept;

}  // namespace netdae::sim
