// solver/structure/tearing.cc: causalization with tearing on a block-local copy of the incidence,
// driven by work queues so every rule application costs the edges it touches.
#include "solver/structure/tearing.h"

#include <algorithm>
#include <queue>

#include "core/base/error.h"

namespace netdae::structure {
namespace {

// Ties on the occurrence count are broken among at most this many candidates: enough to find a
// tear that frees an equation, bounded so a block of identical degrees stays O(E log N).
constexpr int kTieCandidates = 8;

struct LocalEdge {
  int other;      // local variable (from an equation) or local equation (from a variable)
  bool solvable;
};

class Tearer {
 public:
  Tearer(const BipartiteGraph& g, std::span<const int> eqs, std::span<const int> vars,
         std::span<const uint8_t> solvable)
      : eqs_(eqs), vars_(vars), n_(static_cast<int>(eqs.size())) {
    NETDAE_CHECK(eqs.size() == vars.size());
    NETDAE_CHECK(solvable.size() == static_cast<size_t>(g.NumEdges()));
    // Global -> local variable index by binary search: no O(NumVariables) scratch per block.
    std::vector<std::pair<int, int>> var_index(n_);
    for (int j = 0; j < n_; ++j) var_index[j] = {vars[j], j};
    std::sort(var_index.begin(), var_index.end());
    for (int j = 1; j < n_; ++j) NETDAE_CHECK(var_index[j - 1].first != var_index[j].first);
    auto local_var = [&](int v) {
      auto it = std::lower_bound(var_index.begin(), var_index.end(), std::pair<int, int>{v, -1});
      return it != var_index.end() && it->first == v ? it->second : -1;
    };
    eq_off_.assign(n_ + 1, 0);
    std::vector<int> var_degree(n_, 0);
    for (int i = 0; i < n_; ++i) {
      for (int k = g.EdgeBegin(eqs[i]); k < g.EdgeEnd(eqs[i]); ++k) {
        const int j = local_var(g.EdgeVar(k));
        if (j < 0) continue;
        eq_edges_.push_back({j, solvable[k] != 0});
        ++var_degree[j];
      }
      eq_off_[i + 1] = static_cast<int>(eq_edges_.size());
    }
    var_off_.assign(n_ + 1, 0);
    for (int j = 0; j < n_; ++j) var_off_[j + 1] = var_off_[j] + var_degree[j];
    var_edges_.resize(eq_edges_.size());
    std::vector<int> next(var_off_.begin(), var_off_.end() - 1);
    for (int i = 0; i < n_; ++i) {
      for (int k = eq_off_[i]; k < eq_off_[i + 1]; ++k) {
        var_edges_[next[eq_edges_[k].other]++] = {i, eq_edges_[k].solvable};
      }
    }
  }

  TearingResult Run() {
    eq_alive_.assign(n_, 1);
    var_unknown_.assign(n_, 1);
    eq_unknowns_.assign(n_, 0);
    var_count_.assign(n_, 0);
    var_solvable_count_.assign(n_, 0);
    for (int i = 0; i < n_; ++i) eq_unknowns_[i] = eq_off_[i + 1] - eq_off_[i];
    for (int j = 0; j < n_; ++j) {
      var_count_[j] = var_off_[j + 1] - var_off_[j];
      for (int k = var_off_[j]; k < var_off_[j + 1]; ++k) {
        var_solvable_count_[j] += var_edges_[k].solvable;
      }
    }
    for (int i = 0; i < n_; ++i) {
      if (eq_unknowns_[i] <= 1) forward_.push_back(i);
    }
    for (int j = 0; j < n_; ++j) {
      if (var_count_[j] == 1) backward_.push_back(j);
      if (var_solvable_count_[j] == 0) forced_.push_back(j);
      heap_.push({var_count_[j], -j});
    }
    int unknowns_left = n_;
    while (true) {
      if (!forward_.empty()) {
        const int i = forward_.back();
        forward_.pop_back();
        if (!eq_alive_[i]) continue;
        if (eq_unknowns_[i] == 0) {
          residuals_.push_back(i);
          RemoveEquation(i);
        } else if (eq_unknowns_[i] == 1) {
          for (int k = eq_off_[i]; k < eq_off_[i + 1]; ++k) {
            const LocalEdge& edge = eq_edges_[k];
            if (!var_unknown_[edge.other]) continue;
            if (edge.solvable) {
              front_.push_back({i, edge.other});
              RemoveEquation(i);
              RemoveVariable(edge.other);
              --unknowns_left;
            }
            break;
          }
        }
        continue;
      }
      if (!backward_.empty()) {
        const int j = backward_.back();
        backward_.pop_back();
        if (!var_unknown_[j] || var_count_[j] != 1) continue;
        for (int k = var_off_[j]; k < var_off_[j + 1]; ++k) {
          const LocalEdge& edge = var_edges_[k];
          if (!eq_alive_[edge.other]) continue;
          if (edge.solvable) {
            // Nothing left needs j, so this equation can go after everything it reads.
            back_.push_back({edge.other, j});
            RemoveEquation(edge.other);
            RemoveVariable(j);
            --unknowns_left;
          }
          break;
        }
        continue;
      }
      if (!forced_.empty()) {
        const int j = forced_.back();
        forced_.pop_back();
        if (!var_unknown_[j] || var_solvable_count_[j] != 0) continue;
        Tear(j);
        --unknowns_left;
        continue;
      }
      if (unknowns_left == 0) break;
      Tear(PickTear());
      --unknowns_left;
    }
    for (int i = 0; i < n_; ++i) NETDAE_CHECK(!eq_alive_[i]);

    TearingResult out;
    out.assignments.reserve(front_.size() + back_.size());
    for (const auto& [i, j] : front_) out.assignments.push_back({eqs_[i], vars_[j]});
    for (auto it = back_.rbegin(); it != back_.rend(); ++it) {
      out.assignments.push_back({eqs_[it->first], vars_[it->second]});
    }
    for (const int j : tears_) out.tear_variables.push_back(vars_[j]);
    for (const int i : residuals_) out.residual_equations.push_back(eqs_[i]);
    std::sort(out.tear_variables.begin(), out.tear_variables.end());
    std::sort(out.residual_equations.begin(), out.residual_equations.end());
    NETDAE_CHECK(out.tear_variables.size() == out.residual_equations.size());
    return out;
  }

 private:
  void RemoveEquation(int i) {
    eq_alive_[i] = 0;
    for (int k = eq_off_[i]; k < eq_off_[i + 1]; ++k) {
      const int j = eq_edges_[k].other;
      if (!var_unknown_[j]) continue;
      if (--var_count_[j] == 1) backward_.push_back(j);
      if (eq_edges_[k].solvable && --var_solvable_count_[j] == 0) forced_.push_back(j);
    }
  }

  void RemoveVariable(int j) {
    var_unknown_[j] = 0;
    for (int k = var_off_[j]; k < var_off_[j + 1]; ++k) {
      const int i = var_edges_[k].other;
      if (eq_alive_[i] && --eq_unknowns_[i] <= 1) forward_.push_back(i);
    }
  }

  void Tear(int j) {
    tears_.push_back(j);
    RemoveVariable(j);
  }

  // The unknown in the most remaining equations; the heap holds (count, -index) with stale
  // entries refreshed on the way, since counts only decrease.
  int PickTear() {
    std::vector<int> tied;
    int best_count = -1;
    while (!heap_.empty() && static_cast<int>(tied.size()) < kTieCandidates) {
      const auto [count, neg_j] = heap_.top();
      const int j = -neg_j;
      if (!var_unknown_[j]) {
        heap_.pop();
        continue;
      }
      if (count != var_count_[j]) {
        heap_.pop();
        heap_.push({var_count_[j], neg_j});
        continue;
      }
      if (best_count >= 0 && count < best_count) break;
      heap_.pop();
      best_count = count;
      tied.push_back(j);
    }
    NETDAE_CHECK(!tied.empty());
    int best = tied[0];
    int best_score = -1;
    for (const int j : tied) {
      int score = 0;
      for (int k = var_off_[j]; k < var_off_[j + 1]; ++k) {
        const int i = var_edges_[k].other;
        score += eq_alive_[i] && eq_unknowns_[i] == 2;
      }
      if (score > best_score || (score == best_score && j < best)) {
        best = j;
        best_score = score;
      }
    }
    for (const int j : tied) {
      if (j != best) heap_.push({var_count_[j], -j});
    }
    return best;
  }

  std::span<const int> eqs_, vars_;
  int n_;
  std::vector<int> eq_off_, var_off_;
  std::vector<LocalEdge> eq_edges_, var_edges_;
  std::vector<uint8_t> eq_alive_, var_unknown_;
  std::vector<int> eq_unknowns_, var_count_, var_solvable_count_;
  std::vector<int> forward_, backward_, forced_;
  std::priority_queue<std::pair<int, int>> heap_;
  std::vector<std::pair<int, int>> front_, back_;
  std::vector<int> tears_, residuals_;
};

}  // namespace

TearingResult TearBlock(const BipartiteGraph& graph, std::span<const int> block_equations,
                        std::span<const int> block_variables,
                        std::span<const uint8_t> solvable_edge) {
  return Tearer(graph, block_equations, block_variables, solvable_edge).Run();
}

}  // namespace netdae::structure
