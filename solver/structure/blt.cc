// solver/structure/blt.cc: iterative Tarjan strongly connected components over matched equations.
#include "solver/structure/blt.h"

#include <algorithm>

#include "core/base/error.h"

namespace netdae::structure {

BltResult SortBlt(const BipartiteGraph& graph, const Matching& matching) {
  const int n = graph.NumEquations();
  NETDAE_CHECK(matching.var_of_eq.size() == static_cast<size_t>(n));
  NETDAE_CHECK(matching.eq_of_var.size() == static_cast<size_t>(graph.NumVariables()));
  for (int e = 0; e < n; ++e) {
    const int v = matching.var_of_eq[e];
    NETDAE_CHECK(v != kUnmatched && matching.eq_of_var[v] == e);
  }

  BltResult out;
  out.block_begin.reserve(n + 1);
  out.block_begin.push_back(0);
  out.equations.reserve(n);
  out.variables.reserve(n);
  out.block_of_equation.assign(n, kUnmatched);

  constexpr int kUnvisited = -1;
  std::vector<int> index(n, kUnvisited);
  std::vector<int> low(n, 0);
  std::vector<int> pos(n, 0);
  std::vector<char> on_stack(n, 0);
  std::vector<int> scc_stack;   // Tarjan's stack of equations not yet assigned to a block
  std::vector<int> call_stack;  // replaces the recursion: equations whose edges are being scanned
  int next_index = 0;

  auto visit = [&](int e) {
    index[e] = low[e] = next_index++;
    pos[e] = graph.EdgeBegin(e);
    scc_stack.push_back(e);
    on_stack[e] = 1;
    call_stack.push_back(e);
  };

  for (int root = 0; root < n; ++root) {
    if (index[root] != kUnvisited) continue;
    visit(root);
    while (!call_stack.empty()) {
      const int e = call_stack.back();
      if (pos[e] < graph.EdgeEnd(e)) {
        const int w = matching.eq_of_var[graph.EdgeVar(pos[e]++)];
        if (w == kUnmatched || w == e) continue;  // a known input, or e's own output
        if (index[w] == kUnvisited) {
          visit(w);
        } else if (on_stack[w]) {
          low[e] = std::min(low[e], index[w]);
        }
        continue;
      }
      call_stack.pop_back();
      if (!call_stack.empty()) {
        const int parent = call_stack.back();
        low[parent] = std::min(low[parent], low[e]);
      }
      if (low[e] != index[e]) continue;
      // e roots a component; every component it depends on was emitted already.
      const int block = out.NumBlocks();
      int member;
      do {
        member = scc_stack.back();
        scc_stack.pop_back();
        on_stack[member] = 0;
        out.equations.push_back(member);
        out.variables.push_back(matching.var_of_eq[member]);
        out.block_of_equation[member] = block;
      } while (member != e);
      out.block_begin.push_back(static_cast<int>(out.equations.size()));
    }
  }
  return out;
}

}  // namespace netdae::structure
