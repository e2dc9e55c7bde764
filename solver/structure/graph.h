// solver/structure/graph.h: the bipartite equation/variable incidence graph every structural
// algorithm works on, stored equation-major (CSR) so per-edge data can be addressed by edge id.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <span>
#include <vector>

namespace netdae::structure {

/// Marks an equation or variable that a matching pairs with nothing (and "no such index" in links).
inline constexpr int kUnmatched = -1;

/// The variable -> equations transpose of a BipartiteGraph. edges[k] is the edge id of the
/// incidence (eqs[k], v), so per-edge flags indexed by edge id stay addressable from this side.
struct VarIncidence {
  std::vector<int> offsets;  // size NumVariables() + 1
  std::vector<int> eqs;      // equations of v: eqs[offsets[v] .. offsets[v + 1]), ascending
  std::vector<int> edges;    // parallel to eqs

  /// Equations that contain `var`, ascending.
  std::span<const int> EqsOf(int var) const {
    return {eqs.data() + offsets[var], static_cast<size_t>(offsets[var + 1] - offsets[var])};
  }
  /// Edge ids parallel to EqsOf(var).
  std::span<const int> EdgesOf(int var) const {
    return {edges.data() + offsets[var], static_cast<size_t>(offsets[var + 1] - offsets[var])};
  }
};

/// Equations (rows) x variables (columns) incidence. Equation e's edges have the ids
/// EdgeBegin(e) .. EdgeEnd(e) - 1, in the order its variables were given; callers keep per-edge
/// data (e.g. "solvable" flags) in arrays of size NumEdges() indexed by those ids. Equations and
/// variables are only ever appended, so ids stay stable while Pantelides grows the graph.
class BipartiteGraph {
 public:
  BipartiteGraph() = default;
  /// A graph with `num_variables` variables and no equations.
  explicit BipartiteGraph(int num_variables);
  /// A graph whose equation e contains the variables equations[e].
  BipartiteGraph(int num_variables, const std::vector<std::vector<int>>& equations);

  /// Appends a variable that no equation contains yet; returns its index.
  int AddVariable();
  /// Appends an equation containing `vars` (each in range, none twice); returns its index.
  int AddEquation(std::span<const int> vars);
  /// Brace-list form of AddEquation, for hand-built graphs.
  int AddEquation(std::initializer_list<int> vars) {
    return AddEquation(std::span<const int>(vars.begin(), vars.size()));
  }

  /// Number of equations (rows).
  int NumEquations() const { return static_cast<int>(offsets_.size()) - 1; }
  /// Number of variables (columns).
  int NumVariables() const { return num_variables_; }
  /// Number of incidences; edge ids run over [0, NumEdges()).
  int NumEdges() const { return static_cast<int>(vars_.size()); }
  /// Variables of equation `eq`, in the order given.
  std::span<const int> VarsOf(int eq) const {
    return {vars_.data() + offsets_[eq], static_cast<size_t>(offsets_[eq + 1] - offsets_[eq])};
  }
  /// Id of equation `eq`'s first edge.
  int EdgeBegin(int eq) const { return offsets_[eq]; }
  /// One past the id of equation `eq`'s last edge.
  int EdgeEnd(int eq) const { return offsets_[eq + 1]; }
  /// The variable an edge points to.
  int EdgeVar(int edge) const { return vars_[edge]; }
  /// Edge id of (eq, var), or kUnmatched when eq does not contain var (a scan of eq's edges).
  int FindEdge(int eq, int var) const;
  /// Builds the variable -> equations transpose (O(edges)); rebuild it after the graph grows.
  VarIncidence Transpose() const;

 private:
  int num_variables_ = 0;
  std::vector<int> offsets_{0};
  std::vector<int> vars_;
  // Last equation that listed each variable: makes the duplicate check O(1) per edge.
  std::vector<int> last_eq_of_var_;
};

}  // namespace netdae::structure
