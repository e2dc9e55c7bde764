// solver/sim/sundials_raii.cc: factories for the owning SUNDIALS handles and the message capture.
#include "solver/sim/sundials_raii.h"

#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <string>

#include "core/base/error.h"
#include "solver/sim/fast_nvector.h"

namespace netdae::sim {

ContextPtr MakeContext() {
  SUNContext ctx = nullptr;
  if (SUNContext_Create(nullptr, &ctx) != 0 || ctx == nullptr) {
    throw Error("SUNDIALS: SUNContext_Create failed");
  }
  return ContextPtr(ctx);
}

NVectorPtr MakeSerialVector(sunindextype n, SUNContext ctx, bool fast_kernels) {
  NVectorPtr v(N_VNew_Serial(n, ctx));
  if (!v) throw Error("SUNDIALS: N_VNew_Serial failed for length " + std::to_string(n));
  if (fast_kernels) InstallFastKernels(v.get());
  return v;
}

MatrixPtr MakeSparseMatrix(sunindextype n, sunindextype nnz, SUNContext ctx) {
  MatrixPtr m(SUNSparseMatrix(n, n, nnz, CSC_MAT, ctx));
  if (!m) {
    throw Error("SUNDIALS: SUNSparseMatrix failed for n = " + std::to_string(n) +
                ", nnz = " + std::to_string(nnz));
  }
  return m;
}

LinearSolverPtr MakeKluSolver(N_Vector y, SUNMatrix a, SUNContext ctx) {
  LinearSolverPtr s(SUNLinSol_KLU(y, a, ctx));
  if (!s) throw Error("SUNDIALS: SUNLinSol_KLU failed (vector must be serial, matrix CSC square)");
  return s;
}

IdaMemoryPtr MakeIdaMemory(SUNContext ctx) {
  IdaMemoryPtr mem(IDACreate(ctx));
  if (!mem) throw Error("SUNDIALS: IDACreate failed");
  return mem;
}

KinMemoryPtr MakeKinMemory(SUNContext ctx) {
  KinMemoryPtr mem(KINCreate(ctx));
  if (!mem) throw Error("SUNDIALS: KINCreate failed");
  return mem;
}

void SolverMessages::Clear() {
  last_error_code = 0;
  last_error.clear();
  last_warning.clear();
  num_warnings = 0;
}

void CaptureSolverMessage(int error_code, const char* /*module*/, const char* function, char* msg,
                          void* data) noexcept {
  auto* messages = static_cast<SolverMessages*>(data);
  if (messages == nullptr) return;
  try {
    std::string text = function != nullptr ? function : "";
    if (msg != nullptr) {
      if (!text.empty()) text += ": ";
      text += msg;
    }
    if (error_code == IDA_WARNING) {  // KIN_WARNING has the same value
      ++messages->num_warnings;
      messages->last_warning = std::move(text);
    } else {
      messages->last_error_code = error_code;
      messages->last_error = std::move(text);
    }
  } catch (...) {
    // Out of memory while formatting: the return code still reports the failure.
  }
}

}  // namespace netdae::sim
