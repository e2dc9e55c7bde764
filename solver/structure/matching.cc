// solver/structure/matching.cc: Hopcroft-Karp with a greedy start and an iterative layered DFS.
#include "solver/structure/matching.h"

#include <climits>

#include "core/base/error.h"

namespace netdae::structure {
namespace {

constexpr int kInfinity = INT_MAX;

class Matcher {
 public:
  Matcher(const BipartiteGraph& g, const MatchingOptions& o) : g_(g), o_(o) {
    NETDAE_CHECK(o.allowed_equations.empty() ||
                 o.allowed_equations.size() == static_cast<size_t>(g.NumEquations()));
    NETDAE_CHECK(o.allowed_variables.empty() ||
                 o.allowed_variables.size() == static_cast<size_t>(g.NumVariables()));
    NETDAE_CHECK(o.allowed_edges.empty() ||
                 o.allowed_edges.size() == static_cast<size_t>(g.NumEdges()));
  }

  Matching Run() {
    m_ = Matching(g_.NumEquations(), g_.NumVariables());
    if (o_.initial != nullptr) CopyInitial(*o_.initial);
    if (o_.greedy_start) Greedy();
    dist_.resize(g_.NumEquations());
    pos_.resize(g_.NumEquations());
    while (Layer()) Augment();
    return std::move(m_);
  }

 private:
  bool EqAllowed(int e) const { return o_.allowed_equations.empty() || o_.allowed_equations[e]; }
  bool EdgeAllowed(int k) const {
    return (o_.allowed_edges.empty() || o_.allowed_edges[k]) &&
           (o_.allowed_variables.empty() || o_.allowed_variables[g_.EdgeVar(k)]);
  }

  void Pair(int e, int v) {
    m_.var_of_eq[e] = v;
    m_.eq_of_var[v] = e;
  }

  void CopyInitial(const Matching& init) {
    NETDAE_CHECK(init.var_of_eq.size() == m_.var_of_eq.size());
    NETDAE_CHECK(init.eq_of_var.size() == m_.eq_of_var.size());
    for (int e = 0; e < g_.NumEquations(); ++e) {
      const int v = init.var_of_eq[e];
      if (v == kUnmatched) continue;
      NETDAE_CHECK(v >= 0 && v < g_.NumVariables() && init.eq_of_var[v] == e);
      const int k = g_.FindEdge(e, v);
      NETDAE_CHECK(k != kUnmatched && EqAllowed(e) && EdgeAllowed(k));
      Pair(e, v);
      ++m_.size;
    }
  }

  void Greedy() {
    for (int e = 0; e < g_.NumEquations(); ++e) {
      if (m_.var_of_eq[e] != kUnmatched || !EqAllowed(e)) continue;
      for (int k = g_.EdgeBegin(e); k < g_.EdgeEnd(e); ++k) {
        const int v = g_.EdgeVar(k);
        if (m_.eq_of_var[v] == kUnmatched && EdgeAllowed(k)) {
          Pair(e, v);
          ++m_.size;
          break;
        }
      }
    }
  }

  // BFS from every free equation over alternating paths; true when some free variable is reachable.
  // Layers stop at the first one that touches a free variable, so the DFS finds shortest paths
  // only.
  bool Layer() {
    queue_.clear();
    roots_.clear();
    for (int e = 0; e < g_.NumEquations(); ++e) {
      if (m_.var_of_eq[e] == kUnmatched && EqAllowed(e)) {
        dist_[e] = 0;
        queue_.push_back(e);
        roots_.push_back(e);
      } else {
        dist_[e] = kInfinity;
      }
    }
    shortest_ = kInfinity;
    for (size_t head = 0; head < queue_.size(); ++head) {
      const int e = queue_[head];
      if (dist_[e] >= shortest_) break;
      for (int k = g_.EdgeBegin(e); k < g_.EdgeEnd(e); ++k) {
        if (!EdgeAllowed(k)) continue;
        const int next = m_.eq_of_var[g_.EdgeVar(k)];
        if (next == kUnmatched) {
          shortest_ = dist_[e];
        } else if (dist_[next] == kInfinity) {
          dist_[next] = dist_[e] + 1;
          queue_.push_back(next);
        }
      }
    }
    return shortest_ != kInfinity;
  }

  // One phase: vertex-disjoint shortest augmenting paths from every root. pos_[e] only moves
  // forward within a phase, so the phase costs O(E); dead and used equations get dist_ = infinity.
  void Augment() {
    for (int e = 0; e < g_.NumEquations(); ++e) pos_[e] = g_.EdgeBegin(e);
    for (const int root : roots_) {
      if (dist_[root] != 0) continue;
      stack_.assign(1, root);
      while (!stack_.empty()) {
        const int e = stack_.back();
        bool descended = false;
        bool augmented = false;
        for (; pos_[e] < g_.EdgeEnd(e); ++pos_[e]) {
          const int k = pos_[e];
          if (!EdgeAllowed(k)) continue;
          const int next = m_.eq_of_var[g_.EdgeVar(k)];
          if (next == kUnmatched) {
            // pos_ of every equation on the stack points at the variable it goes through.
            for (const int path_eq : stack_) {
              Pair(path_eq, g_.EdgeVar(pos_[path_eq]));
              dist_[path_eq] = kInfinity;
            }
            ++m_.size;
            augmented = true;
            break;
          }
          if (dist_[e] < shortest_ && dist_[next] == dist_[e] + 1) {
            stack_.push_back(next);
            descended = true;
            break;
          }
        }
        if (augmented) break;
        if (descended) continue;
        dist_[e] = kInfinity;
        stack_.pop_back();
        if (!stack_.empty()) ++pos_[stack_.back()];
      }
    }
  }

  const BipartiteGraph& g_;
  const MatchingOptions& o_;
  Matching m_;
  std::vector<int> dist_, pos_, queue_, roots_, stack_;
  int shortest_ = kInfinity;
};

}  // namespace

Matching MaximumMatching(const BipartiteGraph& graph, const MatchingOptions& options) {
  return Matcher(graph, options).Run();
}

}  // namespace netdae::structure
