// solver/run/initializer.cc: the initial system as rows (the DAE residuals, then the extra initial
// equations, then start values chosen for states nothing else fixes) over columns (y_j, then y'_j
// of the states). Each solve picks a square subset by maximum matching and hands it to KINSOL.
#include "solver/run/initializer.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <set>
#include <sstream>

#include "solver/sim/nonlinear_solver.h"
#include "solver/structure/graph.h"
#include "solver/structure/matching.h"

namespace netdae::run {

namespace {

using compile::CompiledModel;
using compile::Instance;

// The whole initial system with its current iterate.
class InitialSystem {
 public:
  InitialSystem(Instance& inst, double t0) : inst_(inst), m_(inst.model()), t0_(t0) {
    n_ = m_.Size();
    ns_ = m_.NumStates();
    y_ = m_.start();
    yp_.assign(n_, 0.0);
    // Rows: DAE residuals, then the non-constant initial equations.
    for (int r = 0; r < n_; ++r) AddRow(r, -1, m_.DescribeRow(r));
    for (size_t k = 0; k < m_.init_equations().size(); ++k) {
      const auto& ie = m_.init_equations()[k];
      if (ie.constant) {
        constant_init_.push_back(static_cast<int>(k));
        continue;
      }
      AddRow(n_ + static_cast<int>(k), -1, ie.text);
    }
    r_.resize(n_);
    g_.resize(m_.init_equations().size());
  }

  int NumColumns() const { return n_ + ns_; }
  int NumRows() const { return static_cast<int>(rows_.size()); }
  int n() const { return n_; }
  int ns() const { return ns_; }

  // A row: model row index (< n: DAE, >= n: initial equation), or a start-value row for column c.
  struct Row {
    int model_row;
    int start_column;
    std::string text;
    std::vector<int> columns;
  };
  const Row& row(int i) const { return rows_[i]; }

  void AddStartRow(int column, const std::string& text) { AddRow(-1, column, text); }

  std::string ColumnName(int c) const {
    return c < n_ ? m_.unknown_names()[c] : "der(" + m_.unknown_names()[c - n_] + ")";
  }
  double ColumnNominal(int c) const { return m_.nominal()[c < n_ ? c : c - n_]; }
  double RowScale(int i) const {
    const Row& r = rows_[i];
    if (r.start_column >= 0) return 1.0 / ColumnNominal(r.start_column);
    if (r.model_row >= 0 && r.model_row < n_) return 1.0 / m_.nominal()[r.model_row];
    return 1.0;
  }
  double& Value(int c) { return c < n_ ? y_[c] : yp_[c - n_]; }

  // Evaluates every row at the current iterate.
  void Evaluate(std::vector<double>& out) {
    inst_.InitResiduals(t0_, y_.data(), yp_.data(), r_.data(), g_.data());
    out.resize(rows_.size());
    for (size_t i = 0; i < rows_.size(); ++i) out[i] = RowValue(static_cast<int>(i));
  }
  double RowValue(int i) const {
    const Row& r = rows_[i];
    if (r.start_column >= 0) {
      const int c = r.start_column;
      return (c < n_ ? y_[c] : yp_[c - n_]) - start_[i];
    }
    return r.model_row < n_ ? r_[r.model_row] : g_[r.model_row - n_];
  }
  // d row / d column for the listed columns, by coloured tangent sweeps.
  void Tangents(const std::vector<int>& color, int n_colors) {
    // Columns are y_0..y_{n-1} then y'_0..y'_{ns-1}, a prefix of the model's 2n tangent columns.
    std::vector<int> full(2 * n_, -1);
    for (int c = 0; c < NumColumns(); ++c) full[c] = color[c];
    inst_.InitTangents(t0_, y_.data(), yp_.data(), full, n_colors);
  }
  double RowTangent(int i, int c, int col_color) const {
    const Row& r = rows_[i];
    if (r.start_column >= 0) return r.start_column == c ? 1.0 : 0.0;
    return inst_.RowTangent(r.model_row, col_color);
  }
  void SetStart(int row, double v) { start_[row] = v; }

  const std::vector<double>& y() const { return y_; }
  const std::vector<double>& yp() const { return yp_; }
  const std::vector<int>& constant_init() const { return constant_init_; }
  const CompiledModel& model() const { return m_; }
  Instance& instance() { return inst_; }
  double t0() const { return t0_; }

 private:
  void AddRow(int model_row, int start_column, const std::string& text) {
    Row r{model_row, start_column, text, {}};
    if (start_column >= 0) {
      r.columns = {start_column};
    } else {
      for (int c : m_.RowColumns(model_row)) {
        // y'_j of an algebraic unknown never appears in F; only states' derivatives are columns.
        if (c < n_ || c - n_ < ns_) r.columns.push_back(c);
      }
      std::sort(r.columns.begin(), r.columns.end());
    }
    rows_.push_back(std::move(r));
    start_.push_back(0.0);
  }

  Instance& inst_;
  const CompiledModel& m_;
  double t0_;
  int n_ = 0, ns_ = 0;
  std::vector<double> y_, yp_, r_, g_;
  std::vector<Row> rows_;
  std::vector<double> start_;
  std::vector<int> constant_init_;
};

// A square subset of the initial system as a KINSOL problem, optionally blended into the homotopy
// H(x) = lambda * G(x) + (1 - lambda) * (x - x0) / nominal.
class SubSystem final : public sim::NonlinearSystem {
 public:
  SubSystem(InitialSystem& sys, std::vector<int> rows, std::vector<int> cols)
      : sys_(sys), rows_(std::move(rows)), cols_(std::move(cols)) {
    local_col_.assign(sys.NumColumns(), -1);
    for (size_t j = 0; j < cols_.size(); ++j) local_col_[cols_[j]] = static_cast<int>(j);
    // Pattern (CSC) and greedy colouring of the local columns.
    std::vector<std::vector<int>> rows_of_col(cols_.size());
    std::vector<std::vector<int>> cols_of_row(rows_.size());
    for (size_t i = 0; i < rows_.size(); ++i) {
      for (int c : sys.row(rows_[i]).columns) {
        const int lc = local_col_[c];
        if (lc < 0) continue;
        rows_of_col[lc].push_back(static_cast<int>(i));
        cols_of_row[i].push_back(lc);
      }
    }
    for (size_t j = 0; j < cols_.size(); ++j) {
      // The homotopy's identity term needs the diagonal.
      auto& rc = rows_of_col[j];
      if (std::find(rc.begin(), rc.end(), static_cast<int>(j)) == rc.end()) rc.push_back(static_cast<int>(j));
      std::sort(rc.begin(), rc.end());
    }
    pattern_.n = static_cast<int>(cols_.size());
    pattern_.colptr.assign(cols_.size() + 1, 0);
    for (size_t j = 0; j < cols_.size(); ++j) {
      for (int i : rows_of_col[j]) pattern_.rowind.push_back(i);
      pattern_.colptr[j + 1] = static_cast<int64_t>(pattern_.rowind.size());
    }
    color_.assign(sys.NumColumns(), -1);
    const std::vector<int> local_color = compile::GreedyColumnColouring(rows_of_col, cols_of_row, &n_colors_);
    for (size_t j = 0; j < cols_.size(); ++j) color_[cols_[j]] = local_color[j];
    x0_.resize(cols_.size());
    for (size_t j = 0; j < cols_.size(); ++j) x0_[j] = sys.Value(cols_[j]);
  }

  int Size() const override { return static_cast<int>(cols_.size()); }
  const sim::SparsityPattern& Pattern() const override { return pattern_; }
  void SetLambda(double l) { lambda_ = l; }

  int Residual(const double* x, double* r) override {
    Scatter(x);
    sys_.Evaluate(all_);
    bool finite = true;
    for (size_t i = 0; i < rows_.size(); ++i) {
      double v = all_[rows_[i]];
      if (lambda_ < 1.0) v = lambda_ * v + (1.0 - lambda_) * (x[i] - x0_[i]) / sys_.ColumnNominal(cols_[i]);
      r[i] = v;
      finite = finite && std::isfinite(v);
    }
    return finite ? sim::kOk : sim::kRecoverable;
  }

  int Jacobian(const double* x, double* values) override {
    Scatter(x);
    sys_.Tangents(color_, n_colors_);
    for (int j = 0; j < pattern_.n; ++j) {
      for (int64_t k = pattern_.colptr[j]; k < pattern_.colptr[j + 1]; ++k) {
        const int i = static_cast<int>(pattern_.rowind[k]);
        // Only structural entries have a meaningful colour sum; the diagonal added for the
        // homotopy may not be one.
        const int c = cols_[j];
        const auto& rc = sys_.row(rows_[i]).columns;
        const double v0 = std::binary_search(rc.begin(), rc.end(), c) ? sys_.RowTangent(rows_[i], c, color_[c]) : 0.0;
        double v = v0;
        if (lambda_ < 1.0) v = lambda_ * v + (i == j ? (1.0 - lambda_) / sys_.ColumnNominal(c) : 0.0);
        values[k] = v;
      }
    }
    return sim::kOk;
  }

  void Scatter(const double* x) {
    for (size_t j = 0; j < cols_.size(); ++j) sys_.Value(cols_[j]) = x[j];
  }
  std::vector<double> Gather() {
    std::vector<double> x(cols_.size());
    for (size_t j = 0; j < cols_.size(); ++j) x[j] = sys_.Value(cols_[j]);
    return x;
  }
  std::vector<double> RowScales() const {
    std::vector<double> s(rows_.size());
    for (size_t i = 0; i < rows_.size(); ++i) s[i] = sys_.RowScale(rows_[i]);
    return s;
  }
  std::vector<double> ColumnScales() const {
    std::vector<double> s(cols_.size());
    for (size_t j = 0; j < cols_.size(); ++j) s[j] = 1.0 / sys_.ColumnNominal(cols_[j]);
    return s;
  }

 private:
  InitialSystem& sys_;
  std::vector<int> rows_, cols_;
  std::vector<int> local_col_;
  sim::SparsityPattern pattern_;
  std::vector<int> color_;
  int n_colors_ = 1;
  std::vector<double> x0_;
  std::vector<double> all_;
  double lambda_ = 1.0;
};

// A maximum matching of `rows` to the columns they contain; returns the matched rows and columns.
// Columns earlier in `preference` are matched first where there is a choice.
void SquareSubset(InitialSystem& sys, const std::vector<int>& rows, std::vector<int>& out_rows,
                  std::vector<int>& out_cols, std::vector<int>* unmatched_rows = nullptr,
                  std::vector<int>* unmatched_cols = nullptr) {
  std::vector<std::vector<int>> inc;
  inc.reserve(rows.size());
  for (int r : rows) {
    std::vector<int> cols = sys.row(r).columns;
    // Prefer derivatives and algebraic unknowns over states in the greedy start, so that states
    // keep their start values where the choice is free.
    std::stable_sort(cols.begin(), cols.end(), [&](int a, int b) {
      auto rank = [&](int c) { return c >= sys.n() ? 0 : (c >= sys.ns() ? 1 : 2); };
      return rank(a) < rank(b);
    });
    inc.push_back(cols);
  }
  structure::BipartiteGraph g(sys.NumColumns());
  for (const auto& cols : inc) g.AddEquation(std::span<const int>(cols.data(), cols.size()));
  const structure::Matching m = structure::MaximumMatching(g);
  out_rows.clear();
  out_cols.clear();
  for (size_t i = 0; i < rows.size(); ++i) {
    if (m.var_of_eq[i] != structure::kUnmatched) {
      out_rows.push_back(rows[i]);
      out_cols.push_back(m.var_of_eq[i]);
    } else if (unmatched_rows) {
      unmatched_rows->push_back(rows[i]);
    }
  }
  if (unmatched_cols) {
    std::set<int> appearing;
    for (const auto& cols : inc) appearing.insert(cols.begin(), cols.end());
    for (int c = 0; c < sys.NumColumns(); ++c)
      if (m.eq_of_var[c] == structure::kUnmatched) unmatched_cols->push_back(c);
  }
}

InitPass SolvePass(InitialSystem& sys, const std::string& name, const std::vector<int>& rows, long max_iter,
                   double lambda = 1.0) {
  InitPass p;
  p.name = name;
  std::vector<int> r, c;
  SquareSubset(sys, rows, r, c);
  for (int i : r) p.equations.push_back(sys.row(i).text);
  for (int j : c) p.unknowns.push_back(sys.ColumnName(j));
  if (r.empty()) {
    p.converged = true;
    p.flag = "nothing to solve";
    return p;
  }
  SubSystem sub(sys, r, c);
  sub.SetLambda(lambda);
  sim::NonlinearOptions no;
  no.max_iterations = max_iter;
  no.f_scale = sub.RowScales();
  no.x_scale = sub.ColumnScales();
  no.fnorm_tol = 1e-10;
  std::vector<double> x = sub.Gather();
  const sim::SolveResult s = sim::Solve(sub, x.data(), no);
  sub.Scatter(x.data());
  p.iterations = s.iterations;
  p.norm_before = s.initial_max_norm;
  p.norm_after = s.final_max_norm;
  p.converged = s.converged;
  p.flag = s.flag_name;
  return p;
}

// Max-norm of the scaled residuals of all rows.
double ScaledNorm(InitialSystem& sys, std::vector<double>* values = nullptr) {
  std::vector<double> v;
  sys.Evaluate(v);
  double worst = 0.0;
  for (int i = 0; i < sys.NumRows(); ++i) {
    const double s = std::fabs(v[i] * sys.RowScale(i));
    worst = std::max(worst, std::isfinite(s) ? s : HUGE_VAL);
  }
  if (values) *values = v;
  return worst;
}

std::string FailureAnalysis(InitialSystem& sys) {
  std::vector<double> v;
  ScaledNorm(sys, &v);
  std::vector<int> order(sys.NumRows());
  std::iota(order.begin(), order.end(), 0);
  auto mag = [&](int i) {
    const double s = std::fabs(v[i] * sys.RowScale(i));
    return std::isfinite(s) ? s : HUGE_VAL;
  };
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return mag(a) > mag(b); });
  std::ostringstream os;
  os << "the ten equations with the largest scaled residuals:\n";
  std::map<int, double> suspects;  // column -> score
  for (int k = 0; k < 10 && k < sys.NumRows(); ++k) {
    const int i = order[k];
    if (mag(i) == 0.0) break;
    os << "  " << sys.row(i).text << "   residual " << v[i] << " (scaled " << mag(i) << ")\n";
    for (int c : sys.row(i).columns) suspects[c] += mag(i);
  }
  // Unknowns that moved far from their start values in the worst equations are the likely culprits.
  const auto& m = sys.model();
  std::vector<std::pair<double, int>> ranked;
  for (const auto& [c, score] : suspects) {
    const double start = c < sys.n() ? m.start()[c] : 0.0;
    const double moved = std::fabs(sys.Value(c) - start) / sys.ColumnNominal(c);
    ranked.emplace_back(score * (1.0 + moved), c);
  }
  std::sort(ranked.rbegin(), ranked.rend());
  if (!ranked.empty()) os << "variables most likely to need a better start value:\n";
  for (size_t k = 0; k < ranked.size() && k < 10; ++k) {
    const int c = ranked[k].second;
    os << "  " << sys.ColumnName(c) << " (now " << sys.Value(c);
    if (c < sys.n()) os << ", start " << m.start()[c];
    os << ")\n";
  }
  return os.str();
}

}  // namespace

std::string InitReport::Format() const {
  std::ostringstream os;
  for (const auto& p : passes) {
    os << "initialization " << p.name << ": " << p.equations.size() << " equations, " << p.unknowns.size()
       << " unknowns, " << p.iterations << " iterations, scaled residual " << p.norm_before << " -> " << p.norm_after
       << (p.converged ? " (converged)" : " (not converged: " + p.flag + ")") << "\n";
    const size_t show = 12;
    os << "  equations:";
    for (size_t i = 0; i < p.equations.size() && i < show; ++i) os << "\n    " << p.equations[i];
    if (p.equations.size() > show) os << "\n    ... (" << p.equations.size() << " in all)";
    os << "\n  unknowns:";
    for (size_t i = 0; i < p.unknowns.size() && i < 3 * show; ++i) os << (i ? ", " : " ") << p.unknowns[i];
    if (p.unknowns.size() > 3 * show) os << ", ... (" << p.unknowns.size() << " in all)";
    os << "\n";
  }
  for (const auto& w : warnings) os << "warning: " << w << "\n";
  if (!ok) os << "initialization failed\n" << failure;
  return os.str();
}

InitReport Initialize(compile::Instance& inst, const InitOptions& options) {
  InitReport rep;
  InitialSystem sys(inst, options.t0);
  const CompiledModel& m = inst.model();

  // Complete the system: states that nothing fixes start at their start values.
  std::vector<int> all(sys.NumRows());
  std::iota(all.begin(), all.end(), 0);
  std::vector<int> r, c, unmatched_rows, unmatched_cols;
  SquareSubset(sys, all, r, c, &unmatched_rows, &unmatched_cols);
  std::vector<std::string> guessed;
  for (int col : unmatched_cols) {
    const int row = sys.NumRows();
    sys.AddStartRow(col, sys.ColumnName(col) + " = start value (not fixed; nothing else determines it)");
    sys.SetStart(row, col < sys.n() ? m.start()[col] : 0.0);
    guessed.push_back(sys.ColumnName(col));
  }
  if (!guessed.empty()) {
    std::string list;
    for (size_t i = 0; i < guessed.size() && i < 10; ++i) list += (i ? ", " : "") + guessed[i];
    if (guessed.size() > 10) list += ", ... (" + std::to_string(guessed.size()) + " in all)";
    rep.warnings.push_back("the initial conditions are not fully specified: using the start values of " + list);
  }
  all.resize(sys.NumRows());
  std::iota(all.begin(), all.end(), 0);
  // Over-determined rows (more initial equations than freedom): solved without them, checked after.
  std::vector<int> redundant = unmatched_rows;

  bool ok = false;
  if (!options.force_passes) {
    rep.passes.push_back(SolvePass(sys, "full", all, options.max_iterations));
    ok = rep.passes.back().converged;
  }
  if (!ok) {
    // Dynasty's passes: derivative unknowns only, then mixed, then integrated only, then all.
    std::vector<int> p1, p2, p3;
    for (int i = 0; i < sys.NumRows(); ++i) {
      bool has_d = false, has_i = false;
      for (int col : sys.row(i).columns) (col >= sys.n() ? has_d : has_i) = true;
      if (has_d && !has_i) p1.push_back(i);
      else if (has_d && has_i) p2.push_back(i);
      else if (has_i) p3.push_back(i);
    }
    std::vector<int> acc = p1;
    rep.passes.push_back(SolvePass(sys, "pass 1 (equations with only derivative unknowns)", acc, options.max_iterations));
    acc.insert(acc.end(), p2.begin(), p2.end());
    rep.passes.push_back(
        SolvePass(sys, "pass 2 (+ equations with derivative and integrated unknowns)", acc, options.max_iterations));
    acc.insert(acc.end(), p3.begin(), p3.end());
    rep.passes.push_back(SolvePass(sys, "pass 3 (+ equations with only integrated unknowns)", acc, options.max_iterations));
    rep.passes.push_back(SolvePass(sys, "pass 4 (all equations)", all, options.max_iterations));
    ok = rep.passes.back().converged;
  }
  if (!ok) {
    // Homotopy from the current iterate: lambda from 0 to 1.
    double lambda = 0.0, step = 0.2;
    while (lambda < 1.0 && step > 1e-3) {
      const double next = std::min(1.0, lambda + step);
      std::vector<double> saved_y = sys.y(), saved_yp = sys.yp();
      InitPass p = SolvePass(sys, "homotopy lambda = " + std::to_string(next).substr(0, 5), all, options.max_iterations, next);
      const bool conv = p.converged;
      rep.passes.push_back(std::move(p));
      if (conv) {
        lambda = next;
        step = std::min(0.5, step * 1.5);
      } else {
        for (int col = 0; col < sys.NumColumns(); ++col) sys.Value(col) = col < sys.n() ? saved_y[col] : saved_yp[col - sys.n()];
        step /= 2;
      }
    }
    ok = lambda >= 1.0;
  }
  // Constant initial equations and over-determined rows must hold at the solution.
  std::vector<double> v;
  sys.Evaluate(v);
  // Who asked for an initial equation, and the other initial equations sharing an unknown with
  // row i (through the aliases they are written in): what a redundant or conflicting row is
  // measured against.
  auto who = [&](int row) {
    const int mr = sys.row(row).model_row;
    if (mr < sys.n()) return std::string();
    const std::string& c = m.init_equations()[mr - sys.n()].component;
    return c.empty() ? std::string() : " (component '" + c + "')";
  };
  auto others_of = [&](int i, bool solved_only) {
    std::string others;
    const auto& mine = sys.row(i).columns;
    for (int j = 0; j < sys.NumRows(); ++j) {
      if (j == i || sys.row(j).model_row < sys.n()) continue;
      if (solved_only && std::find(redundant.begin(), redundant.end(), j) != redundant.end()) continue;
      const auto& theirs = sys.row(j).columns;
      bool shared = false;
      for (int c : mine) shared = shared || std::binary_search(theirs.begin(), theirs.end(), c);
      if (shared) others += (others.empty() ? "'" : ", '") + sys.row(j).text + "'" + who(j);
    }
    return others;
  };
  for (int i : redundant) {
    const double s = std::fabs(v[i] * sys.RowScale(i));
    const bool consistent = s <= 1e-6;
    // A consistent row follows from the solved ones; a conflict is named against all others.
    const std::string others = others_of(i, consistent);
    if (consistent) {
      rep.warnings.push_back("redundant initial conditions: '" + sys.row(i).text + "'" + who(i) + " follows from " +
                             (others.empty() ? "the other initial conditions" : others) +
                             "; it is consistent and ignored");
    } else {
      ok = false;
      rep.failure += "over-determined initial conditions: '" + sys.row(i).text + "'" + who(i) +
                     (others.empty() ? " conflicts with the other initial equations"
                                     : " contradicts " + others + "; remove one of them or make it a guess "
                                                                   "({\"value\": ..., \"fixed\": false})") +
                     " (residual " + std::to_string(v[i]) + ")\n";
    }
  }
  {
    std::vector<double> rr(m.Size()), gg(m.init_equations().size());
    inst.InitResiduals(options.t0, sys.y().data(), sys.yp().data(), rr.data(), gg.data());
    for (int k : sys.constant_init()) {
      if (std::fabs(gg[k]) > 1e-9 * std::max(1.0, std::fabs(gg[k]))) {
        ok = false;
        rep.failure += "initial equation '" + m.init_equations()[k].text + "' cannot hold: it involves no unknown "
                       "and its residual is " + std::to_string(gg[k]) + "\n";
      }
    }
  }
  rep.ok = ok;
  rep.y = sys.y();
  rep.yp = sys.yp();
  if (!ok) rep.failure += FailureAnalysis(sys);
  return rep;
}

InitReport InitializeModes(compile::Instance& inst, const InitOptions& options, int max_event_iterations) {
  const CompiledModel& m = inst.model();
  const double t0 = options.t0;
  inst.SetInitial(true);
  std::vector<double> y = m.start(), yp(m.Size(), 0.0);
  // Modes and discrete variables at the start values: the discrete equations hold at
  // initialization too, so their start values are only the pre() values they read.
  for (int k = 0; k <= max_event_iterations; ++k)
    if (inst.UpdateModes(t0, y.data(), yp.data(), nullptr) + inst.UpdateDiscrete(t0, y.data(), yp.data()) == 0) break;
  InitReport all;
  for (int iter = 0;; ++iter) {
    InitReport rep = Initialize(inst, options);
    if (iter > 0)
      for (auto& p : rep.passes) p.name = "re-initialization " + std::to_string(iter) + ": " + p.name;
    all.passes.insert(all.passes.end(), rep.passes.begin(), rep.passes.end());
    all.warnings = rep.warnings;
    all.y = rep.y;
    all.yp = rep.yp;
    all.failure = rep.failure;
    all.ok = rep.ok;
    if (!rep.ok) return all;
    const int modes = inst.UpdateModes(t0, all.y.data(), all.yp.data(), nullptr);
    const int discrete = inst.UpdateDiscrete(t0, all.y.data(), all.yp.data());
    if (modes == 0 && discrete == 0) return all;
    if (iter >= max_event_iterations) {
      all.ok = false;
      all.failure = "the modes and discrete variables did not settle after " + std::to_string(iter + 1) +
                    " initializations (each solution changes a relation or a discrete equation)\n";
      return all;
    }
  }
}

InitReport Initialize(std::shared_ptr<const compile::CompiledModel> model, const std::vector<double>& params,
                      const RunOptions& run_options) {
  compile::Instance inst(std::move(model), params);
  InitOptions o;
  o.t0 = run_options.start;
  return InitializeModes(inst, o, run_options.max_event_iterations);
}

}  // namespace netdae::run
