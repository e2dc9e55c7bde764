// solver/structure/graph.cc: construction and transposition of the bipartite incidence graph.
#include "solver/structure/graph.h"

#include <climits>

#include "core/base/error.h"

namespace netdae::structure {

BipartiteGraph::BipartiteGraph(int num_variables)
    : num_variables_(num_variables), last_eq_of_var_(num_variables, kUnmatched) {
  NETDAE_CHECK(num_variables >= 0);
}

BipartiteGraph::BipartiteGraph(int num_variables, const std::vector<std::vector<int>>& equations)
    : BipartiteGraph(num_variables) {
  size_t edges = 0;
  for (const auto& eq : equations) edges += eq.size();
  offsets_.reserve(equations.size() + 1);
  vars_.reserve(edges);
  for (const auto& eq : equations) AddEquation(std::span<const int>(eq));
}

int BipartiteGraph::AddVariable() {
  NETDAE_CHECK(num_variables_ < INT_MAX);
  last_eq_of_var_.push_back(kUnmatched);
  return num_variables_++;
}

int BipartiteGraph::AddEquation(std::span<const int> vars) {
  const int eq = NumEquations();
  NETDAE_CHECK(vars.size() <= static_cast<size_t>(INT_MAX) - vars_.size());
  for (const int v : vars) {
    NETDAE_CHECK(v >= 0 && v < num_variables_);
    // A repeated incidence would give one (eq, var) pair two edge ids and two "solvable" flags.
    NETDAE_CHECK(last_eq_of_var_[v] != eq);
    last_eq_of_var_[v] = eq;
    vars_.push_back(v);
  }
  offsets_.push_back(static_cast<int>(vars_.size()));
  return eq;
}

int BipartiteGraph::FindEdge(int eq, int var) const {
  for (int k = EdgeBegin(eq); k < EdgeEnd(eq); ++k) {
    if (vars_[k] == var) return k;
  }
  return kUnmatched;
}

VarIncidence BipartiteGraph::Transpose() const {
  VarIncidence t;
  t.offsets.assign(num_variables_ + 1, 0);
  for (const int v : vars_) ++t.offsets[v + 1];
  for (int v = 0; v < num_variables_; ++v) t.offsets[v + 1] += t.offsets[v];
  t.eqs.resize(vars_.size());
  t.edges.resize(vars_.size());
  std::vector<int> next(t.offsets.begin(), t.offsets.end() - 1);
  // Visiting equations in order leaves every variable's equation list ascending.
  for (int e = 0; e < NumEquations(); ++e) {
    for (int k = offsets_[e]; k < offsets_[e + 1]; ++k) {
      const int slot = next[vars_[k]]++;
      t.eqs[slot] = e;
      t.edges[slot] = k;
    }
  }
  return t;
}

}  // namespace netdae::structure
