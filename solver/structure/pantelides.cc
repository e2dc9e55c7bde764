// solver/structure/pantelides.cc: Pantelides' loop on a growing graph, with stamp-based colouring
// so that a search costs what it visits, never O(N).
#include "solver/structure/pantelides.h"

#include <algorithm>

#include "core/base/error.h"
#include "solver/structure/dulmage_mendelsohn.h"

namespace netdae::structure {
namespace {

class PantelidesRun {
 public:
  PantelidesRun(const BipartiteGraph& graph, std::span<const int> var_derivative,
                const PantelidesOptions& options)
      : options_(options) {
    const int n_var = graph.NumVariables();
    NETDAE_CHECK(var_derivative.size() == static_cast<size_t>(n_var));
    NETDAE_CHECK(options.differentiable.empty() ||
                 options.differentiable.size() == static_cast<size_t>(n_var));
    NETDAE_CHECK(options.max_order >= 0);
    r_.graph = graph;
    r_.num_original_equations = graph.NumEquations();
    r_.num_original_variables = n_var;
    r_.var_derivative.assign(var_derivative.begin(), var_derivative.end());
    r_.derivative_of.assign(n_var, kUnmatched);
    for (int v = 0; v < n_var; ++v) {
      const int d = var_derivative[v];
      if (d == kUnmatched) continue;
      NETDAE_CHECK(d >= 0 && d < n_var && d != v);
      NETDAE_CHECK(r_.derivative_of[d] == kUnmatched);  // one variable per derivative
      r_.derivative_of[d] = v;
    }
    // Base variable and order of each variable, walking up each chain from its bottom.
    base_.assign(n_var, kUnmatched);
    r_.variable_order.assign(n_var, 0);
    for (int v = 0; v < n_var; ++v) {
      if (r_.derivative_of[v] != kUnmatched) continue;
      int order = 0;
      for (int u = v; u != kUnmatched; u = r_.var_derivative[u]) {
        base_[u] = v;
        r_.variable_order[u] = order++;
      }
    }
    for (int v = 0; v < n_var; ++v) NETDAE_CHECK(base_[v] != kUnmatched);  // no derivative cycles
    if (options.differentiable.empty()) {
      differentiable_.assign(n_var, 1);
    } else {
      differentiable_.assign(options.differentiable.begin(), options.differentiable.end());
      for (int v = 0; v < n_var; ++v) {
        NETDAE_CHECK(differentiable_[v] || r_.var_derivative[v] == kUnmatched);
      }
    }
    const int n_eq = graph.NumEquations();
    r_.equation_derivative.assign(n_eq, kUnmatched);
    r_.derived_from.assign(n_eq, kUnmatched);
    r_.equation_order.assign(n_eq, 0);
    eq_stamp_.assign(n_eq, 0);
    pos_.assign(n_eq, 0);
    var_stamp_.assign(n_var, 0);
    dedup_stamp_.assign(n_var, 0);
  }

  PantelidesResult Run() {
    if (!FamiliesBalanced()) return std::move(r_);
    {
      std::vector<uint8_t> highest(r_.graph.NumVariables());
      for (int v = 0; v < r_.graph.NumVariables(); ++v) highest[v] = IsHighest(v);
      MatchingOptions mo;
      mo.allowed_variables = highest;
      r_.matching = MaximumMatching(r_.graph, mo);
    }
    Matching& m = r_.matching;
    std::vector<int> work;
    for (int e = 0; e < r_.graph.NumEquations(); ++e) {
      if (m.var_of_eq[e] == kUnmatched) work.push_back(e);
    }
    // `work` grows when a differentiation orphans an equation (see Differentiate).
    for (size_t i = 0; i < work.size(); ++i) {
      int e = work[i];
      while (r_.equation_derivative[e] != kUnmatched) e = r_.equation_derivative[e];
      if (m.var_of_eq[e] != kUnmatched) continue;
      while (!AugmentFrom(e)) {
        if (!Differentiate(work)) return Finish();
        e = r_.equation_derivative[e];
      }
    }
    return Finish();
  }

 private:
  bool IsHighest(int v) const { return r_.var_derivative[v] == kUnmatched; }

  // Collapsing each derivative chain into its base variable gives the system whose perfect
  // matchability is exactly "Pantelides terminates"; its DM parts name the culprits otherwise.
  bool FamiliesBalanced() {
    const int n_var = r_.graph.NumVariables();
    BipartiteGraph family(n_var);
    std::vector<int> row;
    std::vector<int> seen(n_var, kUnmatched);
    for (int e = 0; e < r_.graph.NumEquations(); ++e) {
      row.clear();
      for (const int v : r_.graph.VarsOf(e)) {
        const int b = base_[v];
        if (seen[b] != e) {
          seen[b] = e;
          row.push_back(b);
        }
      }
      family.AddEquation(row);
    }
    std::vector<uint8_t> is_base(n_var);
    for (int v = 0; v < n_var; ++v) is_base[v] = r_.derivative_of[v] == kUnmatched;
    DmDecomposition dm = DulmageMendelsohn(family, is_base);
    if (dm.IsWellDetermined()) return true;
    r_.status = PantelidesStatus::kStructurallySingular;
    r_.singular_equations = std::move(dm.over_equations);
    r_.singular_variables = std::move(dm.under_variables);
    r_.matching = Matching(r_.graph.NumEquations(), n_var);
    return false;
  }

  // A free highest-derivative variable of e, or kUnmatched. Checking all of e's variables before
  // descending keeps typical searches short (Duff's look-ahead).
  int FreeVariableOf(int e) const {
    for (const int v : r_.graph.VarsOf(e)) {
      if (IsHighest(v) && r_.matching.eq_of_var[v] == kUnmatched) return v;
    }
    return kUnmatched;
  }

  // Depth-first augmenting-path search from the unmatched equation `root`, iterative. On failure
  // colored_eqs_ / colored_vars_ hold the visited subset, which has one more equation than
  // highest-derivative variables.
  bool AugmentFrom(int root) {
    ++stamp_;
    colored_eqs_.clear();
    colored_vars_.clear();
    stack_.clear();
    via_.clear();
    auto enter = [&](int e) {
      eq_stamp_[e] = stamp_;
      pos_[e] = r_.graph.EdgeBegin(e);
      colored_eqs_.push_back(e);
      stack_.push_back(e);
      via_.push_back(kUnmatched);
      return FreeVariableOf(e);
    };
    int free_var = enter(root);
    while (free_var == kUnmatched && !stack_.empty()) {
      const int e = stack_.back();
      bool descended = false;
      while (pos_[e] < r_.graph.EdgeEnd(e)) {
        const int v = r_.graph.EdgeVar(pos_[e]++);
        if (!IsHighest(v) || var_stamp_[v] == stamp_) continue;
        var_stamp_[v] = stamp_;
        colored_vars_.push_back(v);
        const int next = r_.matching.eq_of_var[v];
        NETDAE_CHECK(next != kUnmatched);  // the look-ahead saw every free variable of e
        if (eq_stamp_[next] == stamp_) continue;
        via_.back() = v;
        free_var = enter(next);
        descended = true;
        break;
      }
      if (!descended) {
        stack_.pop_back();
        via_.pop_back();
      }
    }
    if (free_var == kUnmatched) return false;
    Matching& m = r_.matching;
    const size_t top = stack_.size() - 1;
    for (size_t j = 0; j <= top; ++j) {
      const int v = j == top ? free_var : via_[j];
      m.var_of_eq[stack_[j]] = v;
      m.eq_of_var[v] = stack_[j];
    }
    ++m.size;
    return true;
  }

  int NewVariable(int of) {
    const int dv = r_.graph.AddVariable();
    r_.var_derivative.push_back(kUnmatched);
    r_.derivative_of.push_back(of);
    r_.variable_order.push_back(r_.variable_order[of] + 1);
    r_.var_derivative[of] = dv;
    base_.push_back(base_[of]);
    differentiable_.push_back(1);
    r_.matching.eq_of_var.push_back(kUnmatched);
    var_stamp_.push_back(0);
    dedup_stamp_.push_back(0);
    return dv;
  }

  // Differentiates the colored subset of the last failed search and hands the matching of each
  // colored variable's equation to the derivatives of both. Returns false (status set) when
  // differentiating cannot help or would exceed max_order.
  bool Differentiate(std::vector<int>& work) {
    bool progress = false;
    for (const int e : colored_eqs_) {
      for (const int v : r_.graph.VarsOf(e)) progress = progress || differentiable_[v];
    }
    const bool too_high = std::any_of(colored_eqs_.begin(), colored_eqs_.end(), [&](int e) {
      return r_.equation_order[e] + 1 > options_.max_order;
    });
    if (!progress || too_high) {
      // Without a differentiable variable the derivative equations would repeat the same deficit.
      r_.status =
          progress ? PantelidesStatus::kIndexTooHigh : PantelidesStatus::kStructurallySingular;
      r_.singular_equations = colored_eqs_;
      r_.singular_variables = colored_vars_;
      std::sort(r_.singular_equations.begin(), r_.singular_equations.end());
      std::sort(r_.singular_variables.begin(), r_.singular_variables.end());
      return false;
    }
    for (const int e : colored_eqs_) {
      row_.assign(r_.graph.VarsOf(e).begin(), r_.graph.VarsOf(e).end());
      ++dedup_counter_;
      derived_row_.clear();
      auto add = [&](int v) {
        if (dedup_stamp_[v] == dedup_counter_) return;
        dedup_stamp_[v] = dedup_counter_;
        derived_row_.push_back(v);
      };
      for (const int v : row_) {
        add(v);
        if (!differentiable_[v]) continue;
        add(r_.var_derivative[v] != kUnmatched ? r_.var_derivative[v] : NewVariable(v));
      }
      const int de = r_.graph.AddEquation(derived_row_);
      r_.equation_derivative.push_back(kUnmatched);
      r_.derived_from.push_back(e);
      r_.equation_order.push_back(r_.equation_order[e] + 1);
      r_.equation_derivative[e] = de;
      r_.matching.var_of_eq.push_back(kUnmatched);
      eq_stamp_.push_back(0);
      pos_.push_back(0);
      ++r_.num_differentiations;
    }
    Matching& m = r_.matching;
    for (const int v : colored_vars_) {
      const int e = m.eq_of_var[v];
      m.var_of_eq[e] = kUnmatched;
      m.eq_of_var[v] = kUnmatched;
      if (differentiable_[v]) {
        const int dv = r_.var_derivative[v];
        const int de = r_.equation_derivative[e];
        m.var_of_eq[de] = dv;
        m.eq_of_var[dv] = de;
      } else {
        // v stays a highest derivative but its equation is now superseded: d/dt e needs a match.
        --m.size;
        work.push_back(r_.equation_derivative[e]);
      }
    }
    return true;
  }

  PantelidesResult Finish() {
    Matching& m = r_.matching;
    m.size = 0;
    for (const int v : m.var_of_eq) m.size += v != kUnmatched;
    r_.max_equation_order = 0;
    for (const int o : r_.equation_order) {
      r_.max_equation_order = std::max(r_.max_equation_order, o);
    }
    bool algebraic = false;
    for (int v = 0; v < r_.graph.NumVariables(); ++v) {
      algebraic = algebraic || (IsHighest(v) && r_.variable_order[v] == 0);
    }
    r_.structural_index = r_.max_equation_order + (algebraic ? 1 : 0);
    if (r_.ok()) NETDAE_CHECK(m.size == r_.graph.NumEquations() - r_.num_differentiations);
    return std::move(r_);
  }

  const PantelidesOptions& options_;
  PantelidesResult r_;
  std::vector<int> base_;
  std::vector<uint8_t> differentiable_;
  // Search state, indexed by equation / variable; stamps avoid clearing per search.
  std::vector<int> eq_stamp_, var_stamp_, pos_, stack_, via_;
  std::vector<int> colored_eqs_, colored_vars_;
  int stamp_ = 0;
  std::vector<int> dedup_stamp_, row_, derived_row_;
  int dedup_counter_ = 0;
};

}  // namespace

PantelidesResult Pantelides(const BipartiteGraph& graph, std::span<const int> var_derivative,
                            const PantelidesOptions& options) {
  return PantelidesRun(graph, var_derivative, options).Run();
}

}  // namespace netdae::structure
