// solver/structure/alias_elimination.h: removes equations a = b, a = -b, a = k*b + c and a = c
// (k, c constants or parameter expressions) by substitution; connection equations vanish this way.
#pragma once

#include <unordered_map>
#include <vector>

#include "core/flatten/flat_system.h"

namespace netdae::structure {

/// x = scale * root + offset, or x = offset when root is null (a variable fixed to a parameter
/// expression). scale and offset are constant in time.
struct AliasOf {
  const sym::Node* root = nullptr;
  sym::Expr scale = 1.0;
  sym::Expr offset = 0.0;
};

struct AliasResult {
  /// Equation indices into FlatSystem::equations that remain, with aliases substituted.
  std::vector<int> kept;
  std::vector<sym::Equation> equations;  // parallel to kept
  /// Every eliminated variable (kVar node) -> its expression in the kept variables.
  std::unordered_map<const sym::Node*, AliasOf> aliases;
  /// The substitution map (eliminated kVar node -> replacement expression), ready for Substitute.
  std::unordered_map<const sym::Node*, sym::Expr> substitution;
  int removed_equations = 0;
};

/// Eliminates aliases. The variable kept from a pair is the one more useful to keep: one that
/// appears under der(), then one with a fixed start, then a component's own variable over a port's.
AliasResult EliminateAliases(const flatten::FlatSystem& flat);

/// The expression of variable `v` (a kVar node) in kept variables: itself if not eliminated.
sym::Expr Resolve(const AliasResult& aliases, const sym::Node* v);

}  // namespace netdae::structure
