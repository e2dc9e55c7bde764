// solver/structure/dulmage_mendelsohn.cc: alternating-path reachability from the unmatched
// equations and from the unmatched variables of a maximum matching.
#include "solver/structure/dulmage_mendelsohn.h"

#include "core/base/error.h"

namespace netdae::structure {

DmDecomposition DulmageMendelsohn(const BipartiteGraph& graph, std::span<const uint8_t> unknown) {
  const int n_eq = graph.NumEquations();
  const int n_var = graph.NumVariables();
  NETDAE_CHECK(unknown.empty() || unknown.size() == static_cast<size_t>(n_var));
  auto is_unknown = [&](int v) { return unknown.empty() || unknown[v] != 0; };

  DmDecomposition dm;
  MatchingOptions options;
  options.allowed_variables = unknown;
  dm.matching = MaximumMatching(graph, options);
  const Matching& m = dm.matching;

  // Over-determined: BFS eq -(any edge)-> var -(matched)-> eq from the unmatched equations. The
  // matching is maximum, so every variable reached is matched.
  std::vector<char> eq_over(n_eq, 0), var_over(n_var, 0);
  std::vector<int> queue;
  for (int e = 0; e < n_eq; ++e) {
    if (m.var_of_eq[e] == kUnmatched) {
      eq_over[e] = 1;
      queue.push_back(e);
      dm.unmatched_equations.push_back(e);
    }
  }
  for (size_t head = 0; head < queue.size(); ++head) {
    for (const int v : graph.VarsOf(queue[head])) {
      if (!is_unknown(v) || var_over[v]) continue;
      var_over[v] = 1;
      const int next = m.eq_of_var[v];
      NETDAE_CHECK(next != kUnmatched);
      if (!eq_over[next]) {
        eq_over[next] = 1;
        queue.push_back(next);
      }
    }
  }

  // Under-determined: BFS var -(any edge)-> eq -(matched)-> var from the unmatched variables.
  const VarIncidence t = graph.Transpose();
  std::vector<char> eq_under(n_eq, 0), var_under(n_var, 0);
  queue.clear();
  for (int v = 0; v < n_var; ++v) {
    if (is_unknown(v) && m.eq_of_var[v] == kUnmatched) {
      var_under[v] = 1;
      queue.push_back(v);
      dm.unmatched_variables.push_back(v);
    }
  }
  for (size_t head = 0; head < queue.size(); ++head) {
    for (const int e : t.EqsOf(queue[head])) {
      if (eq_under[e]) continue;
      eq_under[e] = 1;
      const int next = m.var_of_eq[e];
      NETDAE_CHECK(next != kUnmatched);
      if (!var_under[next]) {
        var_under[next] = 1;
        queue.push_back(next);
      }
    }
  }

  for (int e = 0; e < n_eq; ++e) {
    // Disjointness is a theorem for maximum matchings; a violation means the matching is not.
    NETDAE_CHECK(!(eq_over[e] && eq_under[e]));
    if (eq_over[e]) {
      dm.over_equations.push_back(e);
    } else if (eq_under[e]) {
      dm.under_equations.push_back(e);
    } else {
      dm.well_equations.push_back(e);
    }
  }
  for (int v = 0; v < n_var; ++v) {
    if (!is_unknown(v)) continue;
    NETDAE_CHECK(!(var_over[v] && var_under[v]));
    if (var_over[v]) {
      dm.over_variables.push_back(v);
    } else if (var_under[v]) {
      dm.under_variables.push_back(v);
    } else {
      dm.well_variables.push_back(v);
    }
  }
  return dm;
}

}  // namespace netdae::structure
