// solver/sim/reduced_klu.cc: the derivative-chain elimination plan and the SUNLinearSolver that
// applies it around SUNLinSol_KLU.
#include "solver/sim/reduced_klu.h"

#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/base/error.h"
#include "solver/sim/csc_matrix.h"
#include "solver/sim/sundials_raii.h"

namespace netdae::sim {

ReductionPlan ReductionPlan::Make(const SparsityPattern& full, std::span<const int> candidates) {
  ReductionPlan p;
  const int n = full.n;
  p.n = p.m = n;
  // Row k's entries, for the candidates only: (column, slot).
  std::vector<int> count(n, 0);
  for (int64_t nz = 0; nz < full.nnz(); ++nz) ++count[full.rowind[nz]];
  std::vector<char> is_candidate(n, 0);
  for (int k : candidates) {
    if (k >= 0 && k < n && count[k] == 2) is_candidate[k] = 1;
  }
  std::vector<std::pair<int, int64_t>> entries(2 * static_cast<size_t>(n), {-1, -1});
  std::vector<int> filled(n, 0);
  for (int c = 0; c < n; ++c) {
    for (int64_t nz = full.colptr[c]; nz < full.colptr[c + 1]; ++nz) {
      const int r = static_cast<int>(full.rowind[nz]);
      if (is_candidate[r]) entries[2 * static_cast<size_t>(r) + filled[r]++] = {c, nz};
    }
  }

  std::vector<char> eliminated(n, 0), kept(n, 0);
  for (int k : candidates) {
    if (k < 0 || k >= n || !is_candidate[k] || eliminated[k] || kept[k]) continue;
    auto a = entries[2 * static_cast<size_t>(k)], b = entries[2 * static_cast<size_t>(k) + 1];
    if (b.first == k) std::swap(a, b);
    if (a.first != k || b.first == k) continue;  // no pivot on the diagonal
    const int j = b.first;
    if (eliminated[j]) continue;
    eliminated[k] = 1;
    kept[j] = 1;
    p.links.push_back({k, j, a.second, b.second});
  }
  if (p.links.empty()) return p;

  p.m = n - static_cast<int>(p.links.size());
  p.reduced_index.assign(n, -1);
  p.full_index.reserve(p.m);
  for (int i = 0; i < n; ++i) {
    if (eliminated[i]) continue;
    p.reduced_index[i] = static_cast<int>(p.full_index.size());
    p.full_index.push_back(i);
  }
  std::vector<std::vector<int>> links_into(n);  // kept column j -> links whose other column is j
  for (int l = 0; l < static_cast<int>(p.links.size()); ++l) links_into[p.links[l].other].push_back(l);

  // Column by column: rows of column c itself plus the rows of every eliminated column folded
  // into it. slot_of[row] maps a reduced row to its slot in the column being built.
  p.pattern.n = p.m;
  p.pattern.colptr.assign(p.m + 1, 0);
  std::vector<int64_t> slot_of(p.m, -1);
  std::vector<int> rows;
  for (int cr = 0; cr < p.m; ++cr) {
    const int c = p.full_index[cr];
    rows.clear();
    for (int64_t nz = full.colptr[c]; nz < full.colptr[c + 1]; ++nz) {
      const int r = p.reduced_index[full.rowind[nz]];
      if (r >= 0) rows.push_back(r);
    }
    for (int l : links_into[c]) {
      const int k = p.links[l].row;
      for (int64_t nz = full.colptr[k]; nz < full.colptr[k + 1]; ++nz) {
        if (full.rowind[nz] == k) continue;
        const int r = p.reduced_index[full.rowind[nz]];
        NETDAE_CHECK(r >= 0);  // an eliminated row's only entries are its pivot and a kept column
        rows.push_back(r);
      }
    }
    std::sort(rows.begin(), rows.end());
    rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
    const int64_t begin = p.pattern.colptr[cr];
    for (size_t i = 0; i < rows.size(); ++i) {
      slot_of[rows[i]] = begin + static_cast<int64_t>(i);
      p.pattern.rowind.push_back(rows[i]);
      p.direct.push_back(-1);
    }
    p.pattern.colptr[cr + 1] = begin + static_cast<int64_t>(rows.size());
    for (int64_t nz = full.colptr[c]; nz < full.colptr[c + 1]; ++nz) {
      const int r = p.reduced_index[full.rowind[nz]];
      if (r >= 0) p.direct[slot_of[r]] = nz;
    }
    for (int l : links_into[c]) {
      const int k = p.links[l].row;
      for (int64_t nz = full.colptr[k]; nz < full.colptr[k + 1]; ++nz) {
        if (full.rowind[nz] == k) continue;
        p.fill.push_back({slot_of[p.reduced_index[full.rowind[nz]]], nz, l});
      }
    }
  }
  for (int l = 0; l < static_cast<int>(p.links.size()); ++l) {
    const int k = p.links[l].row;
    for (int64_t nz = full.colptr[k]; nz < full.colptr[k + 1]; ++nz) {
      if (full.rowind[nz] == k) continue;
      p.rhs.push_back({p.reduced_index[full.rowind[nz]], nz, l});
    }
  }
  std::sort(p.rhs.begin(), p.rhs.end(),
            [](const Term& a, const Term& b) { return a.dst != b.dst ? a.dst < b.dst : a.src < b.src; });
  p.rhs_ptr.assign(p.m + 1, 0);
  p.rhs_row.clear();
  for (const Term& t : p.rhs) {
    ++p.rhs_ptr[t.dst + 1];
    p.rhs_row.push_back(p.links[t.link].row);
  }
  for (int i = 0; i < p.m; ++i) p.rhs_ptr[i + 1] += p.rhs_ptr[i];
  return p;
}

namespace {

struct ReducedKlu {
  ReductionPlan plan;
  NVectorPtr xr, br;
  MatrixPtr a_red;  // null when the plan eliminates nothing: KLU factors IDA's matrix itself
  LinearSolverPtr inner;
  bool factored = false;  // the inner solver holds an analysis and a factorization
  long analyses = 0;      // symbolic analyses so far (first factorization and recoveries)
  std::vector<double> inv_pivot, ratio;  // per link
  std::vector<double> rhs_coef;          // per right-hand-side term, set at each setup
};

ReducedKlu* Content(SUNLinearSolver s) { return static_cast<ReducedKlu*>(s->content); }

SUNLinearSolver_Type GetType(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
SUNLinearSolver_ID GetId(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }

// IDA initializes its linear solver again at every IDAReInit, and SUNLinSol_KLU then forgets its
// analysis: at every event, KLU would order and factor afresh although the pattern is fixed. So
// the inner solver is initialized once; after a restart Setup refactors with the pivot order it
// has, as it does between restarts, and only if that fails starts over with a fresh analysis.
int Initialize(SUNLinearSolver s) {
  ReducedKlu& r = *Content(s);
  return r.factored ? SUNLS_SUCCESS : SUNLinSolInitialize(r.inner.get());
}

int SetupInner(ReducedKlu& r, SUNMatrix m) {
  const bool refactor = r.factored;
  if (!refactor) ++r.analyses;
  int rc = SUNLinSolSetup(r.inner.get(), m);
  if (rc != SUNLS_SUCCESS && refactor) {
    // The old pivot order met a zero pivot (or SUNLinSol_KLU's condition check failed): analyse
    // and factor this matrix from scratch.
    ++r.analyses;
    rc = SUNLinSolInitialize(r.inner.get());
    if (rc == SUNLS_SUCCESS) rc = SUNLinSolSetup(r.inner.get(), m);
  }
  r.factored = rc == SUNLS_SUCCESS;
  return rc;
}

int Setup(SUNLinearSolver s, SUNMatrix a) {
  ReducedKlu& r = *Content(s);
  const ReductionPlan& p = r.plan;
  if (!r.a_red) return SetupInner(r, a);
  const double* full = SM_DATA_S(a);
  for (size_t l = 0; l < p.links.size(); ++l) {
    const double pivot = full[p.links[l].pivot_nz];
    if (pivot == 0.0 || !std::isfinite(pivot)) return SUNLS_PACKAGE_FAIL_REC;
    r.inv_pivot[l] = 1.0 / pivot;
    r.ratio[l] = full[p.links[l].other_nz] * r.inv_pivot[l];
  }
  double* red = SM_DATA_S(r.a_red.get());
  const size_t nnz = p.direct.size();
  for (size_t i = 0; i < nnz; ++i) red[i] = p.direct[i] >= 0 ? full[p.direct[i]] : 0.0;
  for (size_t i = 0; i < p.fill.size(); ++i) {
    const ReductionPlan::Term& t = p.fill[i];
    red[t.dst] -= full[t.src] * r.ratio[t.link];
  }
  for (size_t i = 0; i < p.rhs.size(); ++i) {
    const ReductionPlan::Term& t = p.rhs[i];
    r.rhs_coef[i] = full[t.src] * r.inv_pivot[t.link];
  }
  return SetupInner(r, r.a_red.get());
}

int Solve(SUNLinearSolver s, SUNMatrix a, N_Vector x, N_Vector b, sunrealtype tol) {
  ReducedKlu& r = *Content(s);
  const ReductionPlan& p = r.plan;
  if (!r.a_red) return SUNLinSolSolve(r.inner.get(), a, x, b, tol);
  // x may be b itself. The kept and the eliminated indices are disjoint, so b's eliminated entries
  // are still there to read after x's kept ones are written.
  const double* bb = NV_DATA_S(b);
  double* xx = NV_DATA_S(x);
  double* br = NV_DATA_S(r.br.get());
  const int64_t* ptr = p.rhs_ptr.data();
  const int* src_row = p.rhs_row.data();
  const double* coef = r.rhs_coef.data();
  for (int i = 0; i < p.m; ++i) {
    double acc = bb[p.full_index[i]];
    for (int64_t t = ptr[i]; t < ptr[i + 1]; ++t) acc -= coef[t] * bb[src_row[t]];
    br[i] = acc;
  }
  const int rc = SUNLinSolSolve(r.inner.get(), r.a_red.get(), r.xr.get(), r.br.get(), tol);
  if (rc != SUNLS_SUCCESS) return rc;
  const double* xr = NV_DATA_S(r.xr.get());
  for (int i = 0; i < p.m; ++i) xx[p.full_index[i]] = xr[i];
  const size_t n_links = p.links.size();
  for (size_t l = 0; l < n_links; ++l) {
    const ReductionPlan::Link& k = p.links[l];
    xx[k.row] = bb[k.row] * r.inv_pivot[l] - r.ratio[l] * xx[k.other];
  }
  return SUNLS_SUCCESS;
}

sunindextype LastFlag(SUNLinearSolver s) { return SUNLinSolLastFlag(Content(s)->inner.get()); }

int Space(SUNLinearSolver s, long* lenrw, long* leniw) {
  const ReducedKlu& r = *Content(s);
  long rw = 0, iw = 0;
  SUNLinSolSpace(r.inner.get(), &rw, &iw);
  const ReductionPlan& p = r.plan;
  rw += static_cast<long>(3 * p.links.size() + p.rhs.size() + p.direct.size());
  iw += static_cast<long>(4 * p.links.size() + 3 * (p.fill.size() + p.rhs.size()) + p.direct.size() +
                          2 * p.n);
  *lenrw = rw;
  *leniw = iw;
  return SUNLS_SUCCESS;
}

int Free(SUNLinearSolver s) {
  if (s == nullptr) return SUNLS_SUCCESS;
  delete Content(s);
  s->content = nullptr;
  SUNLinSolFreeEmpty(s);
  return SUNLS_SUCCESS;
}

}  // namespace

long KluAnalyses(SUNLinearSolver s) {
  return s != nullptr && s->ops->setup == Setup ? Content(s)->analyses : -1;
}

SUNLinearSolver MakeReducedKluSolver(ReductionPlan plan, SUNMatrix full, SUNContext ctx) {
  auto content = std::make_unique<ReducedKlu>();
  ReducedKlu& r = *content;
  r.plan = std::move(plan);
  const ReductionPlan& p = r.plan;
  r.xr = MakeSerialVector(p.m, ctx);
  if (p.links.empty()) {
    r.inner = MakeKluSolver(r.xr.get(), full, ctx);
  } else {
    r.br = MakeSerialVector(p.m, ctx);
    r.a_red = MakeSparseMatrix(p.m, std::max<int64_t>(p.pattern.nnz(), 1), ctx);
    WritePattern(p.pattern, r.a_red.get());
    r.inner = MakeKluSolver(r.xr.get(), r.a_red.get(), ctx);
  }
  r.inv_pivot.assign(p.links.size(), 0.0);
  r.ratio.assign(p.links.size(), 0.0);
  r.rhs_coef.assign(p.rhs.size(), 0.0);

  SUNLinearSolver s = SUNLinSolNewEmpty(ctx);
  if (s == nullptr) throw Error("SUNDIALS: SUNLinSolNewEmpty failed");
  s->ops->gettype = GetType;
  s->ops->getid = GetId;
  s->ops->initialize = Initialize;
  s->ops->setup = Setup;
  s->ops->solve = Solve;
  s->ops->lastflag = LastFlag;
  s->ops->space = Space;
  s->ops->free = Free;
  s->content = content.release();
  return s;
}

}  // namespace netdae::sim
