// solver/sim/fast_nvector.h: optimized kernels for SUNDIALS' serial N_Vector, installed into the
// ops table of a vector made by N_VNew_Serial (Debian's SUNDIALS 6.4.1 is built without
// optimization).
#pragma once

#include <sundials/sundials_nvector.h>

namespace netdae::sim {

/// How the reductions (dot product, norms) add up their terms.
enum class ReductionOrder {
  /// SUNDIALS' own left-to-right order: every kernel is bitwise identical to the stock one, so an
  /// integration takes exactly the steps it takes with the stock kernels (for comparing with them).
  kSequential,
  /// Four interleaved partial sums: the reductions themselves run up to 4x faster on long vectors;
  /// results differ from SUNDIALS' by rounding (a few ulps of the sum), so step sequences differ.
  /// The integrator's default: with the residual scheduled into spans the sequential norms were
  /// 4 % of a 1000-inertia chain's run, three times what the blocked ones cost.
  kBlocked,
};

/// Replaces the arithmetic kernels in v's ops table (v must be a serial vector from N_VNew_Serial
/// or N_VMake_Serial). Data layout and N_VGetArrayPointer are untouched, so KLU and the sparse
/// matrix work unchanged. N_VClone copies the ops table, so every vector IDA or KINSOL clones from
/// v (install before IDAInit / KINInit) gets the kernels too. Also sets the fused and vector-array
/// operations, which the stock serial vector leaves disabled.
///
/// The element-wise kernels compute exactly what SUNDIALS' do, including its special cases (for
/// example N_VLinearSum with a == b computes a * (x + y)); see ReductionOrder for the reductions.
void InstallFastKernels(N_Vector v, ReductionOrder order = ReductionOrder::kSequential);

/// True if v's ops table holds netdae's kernels (of either reduction order).
bool HasFastKernels(N_Vector v);

}  // namespace netdae::sim
