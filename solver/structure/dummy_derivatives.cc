// solver/structure/dummy_derivatives.cc: level-by-level greedy column selection by augmenting
// paths from candidate variables into each level's differentiated equations.
#include "solver/structure/dummy_derivatives.h"

#include <algorithm>

#include "core/base/error.h"

namespace netdae::structure {
namespace {

class Selector {
 public:
  Selector(const BipartiteGraph& g, std::span<const int> var_derivative,
           std::span<const int> equation_derivative, const DummyDerivativeOptions& options)
      : g_(g), var_derivative_(var_derivative), t_(g.Transpose()) {
    const int n_var = g.NumVariables();
    const int n_eq = g.NumEquations();
    NETDAE_CHECK(var_derivative.size() == static_cast<size_t>(n_var));
    NETDAE_CHECK(equation_derivative.size() == static_cast<size_t>(n_eq));
    NETDAE_CHECK(options.state_priority.size() <= static_cast<size_t>(n_var));
    derivative_of_.assign(n_var, kUnmatched);
    for (int v = 0; v < n_var; ++v) {
      const int d = var_derivative[v];
      if (d == kUnmatched) continue;
      NETDAE_CHECK(d >= 0 && d < n_var && derivative_of_[d] == kUnmatched);
      derivative_of_[d] = v;
    }
    derived_from_.assign(n_eq, kUnmatched);
    for (int e = 0; e < n_eq; ++e) {
      const int d = equation_derivative[e];
      if (d == kUnmatched) continue;
      NETDAE_CHECK(d >= 0 && d < n_eq && derived_from_[d] == kUnmatched);
      derived_from_[d] = e;
    }
    // One priority per derivative chain.
    priority_.assign(n_var, 0);
    auto given = [&](int v) {
      return static_cast<size_t>(v) < options.state_priority.size() ? options.state_priority[v] : 0;
    };
    for (int v = 0; v < n_var; ++v) {
      if (derivative_of_[v] != kUnmatched) continue;
      int lo = given(v), hi = given(v);
      for (int u = var_derivative[v]; u != kUnmatched; u = var_derivative[u]) {
        lo = std::min(lo, given(u));
        hi = std::max(hi, given(u));
      }
      const int p = lo < 0 ? lo : hi;
      for (int u = v; u != kUnmatched; u = var_derivative[u]) priority_[u] = p;
    }
    level_of_eq_.assign(n_eq, 0);
    dead_.assign(n_eq, 0);
    visit_.assign(n_eq, 0);
    match_of_eq_.assign(n_eq, kUnmatched);
    seen_stamp_.assign(n_var, 0);
    added_stamp_.assign(n_var, 0);
    r_.is_dummy.assign(n_var, 0);
    r_.is_state.assign(n_var, 0);
  }

  DummyDerivativeResult Run() {
    const int n_eq = g_.NumEquations();
    const int n_var = g_.NumVariables();
    // Level 1: the differentiated equations among the highest-order ones, and as candidates every
    // highest-derivative variable that is a derivative.
    std::vector<int> eqs, cands;
    std::vector<char> superseded(n_eq, 0);
    for (int e = 0; e < n_eq; ++e) {
      if (derived_from_[e] != kUnmatched) superseded[derived_from_[e]] = 1;
    }
    for (int e = 0; e < n_eq; ++e) {
      if (!superseded[e] && derived_from_[e] != kUnmatched) eqs.push_back(e);
    }
    for (int v = 0; v < n_var; ++v) {
      if (var_derivative_[v] == kUnmatched && derivative_of_[v] != kUnmatched) cands.push_back(v);
    }
    std::vector<int> chosen;
    while (!eqs.empty()) {
      SelectLevel(eqs, cands, chosen);
      for (const int v : chosen) r_.is_dummy[v] = 1;
      // One order down: the equations these were differentiated from, if derivatives themselves,
      // and the variables the dummies are derivatives of, if derivatives themselves (a dummy's
      // derivative must be a dummy too, so lower dummies come only from below chosen ones).
      std::vector<int> next_eqs, next_cands;
      for (const int e : eqs) {
        const int f = derived_from_[e];
        if (derived_from_[f] != kUnmatched) next_eqs.push_back(f);
      }
      for (const int v : chosen) {
        const int u = derivative_of_[v];
        if (derivative_of_[u] != kUnmatched) next_cands.push_back(u);
      }
      eqs = std::move(next_eqs);
      cands = std::move(next_cands);
    }
    for (int v = 0; v < n_var; ++v) {
      if (r_.is_dummy[v]) r_.dummy_derivatives.push_back(v);
      const int d = var_derivative_[v];
      r_.is_state[v] = d != kUnmatched && !r_.is_dummy[v] && !r_.is_dummy[d];
      if (r_.is_state[v]) r_.states.push_back(v);
    }
    std::sort(r_.deficient_equations.begin(), r_.deficient_equations.end());
    std::vector<uint8_t> unknown(n_var);
    for (int v = 0; v < n_var; ++v) unknown[v] = !r_.is_state[v];
    MatchingOptions mo;
    mo.allowed_variables = unknown;
    r_.matching = MaximumMatching(g_, mo);
    const int n_unknown = n_var - static_cast<int>(r_.states.size());
    if (r_.matching.size != n_eq || n_eq != n_unknown) r_.ok = false;
    return std::move(r_);
  }

 private:
  // Chooses up to |eqs| of `cands` that the equations can be matched to, lowest priority first.
  void SelectLevel(const std::vector<int>& eqs, const std::vector<int>& cands,
                   std::vector<int>& chosen) {
    ++level_;
    for (const int e : eqs) {
      level_of_eq_[e] = level_;
      match_of_eq_[e] = kUnmatched;
    }
    // Only candidates some equation of the level contains can be chosen; deduplicate on the way.
    for (const int e : eqs) {
      for (const int v : g_.VarsOf(e)) seen_stamp_[v] = level_;
    }
    std::vector<int> useful;
    for (const int v : cands) {
      if (seen_stamp_[v] == level_ && added_stamp_[v] != level_) {
        added_stamp_[v] = level_;
        useful.push_back(v);
      }
    }
    std::sort(useful.begin(), useful.end(), [&](int a, int b) {
      if (priority_[a] != priority_[b]) return priority_[a] < priority_[b];
      return a > b;
    });
    chosen.clear();
    for (const int v : useful) {
      if (chosen.size() == eqs.size()) break;
      if (Admit(v)) chosen.push_back(v);
    }
    if (chosen.size() < eqs.size()) {
      r_.ok = false;
      for (const int e : eqs) {
        if (match_of_eq_[e] == kUnmatched) r_.deficient_equations.push_back(e);
      }
    }
  }

  bool InLevel(int e) const { return level_of_eq_[e] == level_ && dead_[e] != level_; }

  // Augmenting path var -> equation of the level -> its matched var -> ... ending at a free
  // equation. A failed search's equations can never lie on a later augmenting path of this level
  // (all their alternating neighbours were visited and none is free), so they are marked dead:
  // the greedy then costs one search per candidate over the still-live part.
  bool Admit(int root) {
    ++attempt_;
    stack_.clear();
    via_.clear();
    pos_.clear();
    visited_.clear();
    auto enter = [&](int v) {
      stack_.push_back(v);
      via_.push_back(kUnmatched);
      pos_.push_back(0);
      for (const int e : t_.EqsOf(v)) {
        if (InLevel(e) && match_of_eq_[e] == kUnmatched) return e;
      }
      return static_cast<int>(kUnmatched);
    };
    int free_eq = enter(root);
    while (free_eq == kUnmatched && !stack_.empty()) {
      const int v = stack_.back();
      const auto eqs = t_.EqsOf(v);
      bool descended = false;
      while (pos_.back() < static_cast<int>(eqs.size())) {
        const int e = eqs[pos_.back()++];
        if (!InLevel(e) || visit_[e] == attempt_) continue;
        visit_[e] = attempt_;
        visited_.push_back(e);
        via_.back() = e;
        free_eq = enter(match_of_eq_[e]);
        descended = true;
        break;
      }
      if (!descended) {
        stack_.pop_back();
        via_.pop_back();
        pos_.pop_back();
      }
    }
    if (free_eq == kUnmatched) {
      for (const int e : visited_) dead_[e] = level_;
      return false;
    }
    const size_t top = stack_.size() - 1;
    for (size_t j = 0; j <= top; ++j) {
      const int e = j == top ? free_eq : via_[j];
      match_of_eq_[e] = stack_[j];
    }
    return true;
  }

  const BipartiteGraph& g_;
  std::span<const int> var_derivative_;
  VarIncidence t_;
  std::vector<int> derivative_of_, derived_from_, priority_;
  std::vector<int> level_of_eq_, dead_, visit_, match_of_eq_;
  std::vector<int> seen_stamp_, added_stamp_;
  std::vector<int> stack_, via_, pos_, visited_;
  int level_ = 0;
  int attempt_ = 0;
  DummyDerivativeResult r_;
};

}  // namespace

DummyDerivativeResult SelectDummyDerivatives(const BipartiteGraph& graph,
                                             std::span<const int> var_derivative,
                                             std::span<const int> equation_derivative,
                                             const DummyDerivativeOptions& options) {
  return Selector(graph, var_derivative, equation_derivative, options).Run();
}

DummyDerivativeResult SelectDummyDerivatives(const PantelidesResult& reduced,
                                             const DummyDerivativeOptions& options) {
  NETDAE_CHECK(reduced.ok());
  return SelectDummyDerivatives(reduced.graph, reduced.var_derivative, reduced.equation_derivative,
                                options);
}

}  // namespace netdae::structure
