// solver/structure/schedule.h: what the sorter hands to the compiler: IDA's unknowns and the
// ordered statements (explicit assignments and residuals) that evaluate F(t, y, y').
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/sym/expr.h"
#include "solver/structure/alias_elimination.h"

namespace netdae::structure {

/// One component of IDA's y. A state's derivative node is read from (or checked against) y'.
struct Unknown {
  const sym::Node* node = nullptr;        // kVar (or kDer for a derivative kept as state)
  const sym::Node* derivative = nullptr;  // der(node) for a state; null for an algebraic unknown
  bool differential() const { return derivative != nullptr; }
};

/// One statement of the evaluation sequence, run in order.
struct Statement {
  enum class Kind {
    kAssign,         // slot(target) = value
    kStateResidual,  // F[row] = slot(derivative of unknown row) - y'[row]: an assigned derivative
    kResidual,       // F[row] = value (a torn equation's residual)
  };
  Kind kind = Kind::kAssign;
  const sym::Node* target = nullptr;  // kAssign
  sym::Expr value;                    // kAssign, kResidual
  int row = -1;                       // kStateResidual, kResidual
  int equation = -1;                  // index into Schedule::equations (origin), -1 if none
};

/// An equation of the sorted system with where it came from.
struct SortedEquation {
  sym::Equation eq;
  int flat_index = -1;       // index into FlatSystem::equations, or -1 for a derivative
  int derived_from = -1;     // index into Schedule::equations of the equation differentiated
  int differentiations = 0;  // how many times the flat equation was differentiated
};

/// Counts for `netdae check`.
struct ScheduleStats {
  int flat_equations = 0;
  int flat_variables = 0;
  int aliases_removed = 0;
  int explicit_assignments = 0;
  int states = 0;
  int algebraic = 0;  // IDA algebraic unknowns (tear variables)
  int differentiations = 0;
  int dummy_derivatives = 0;
  int algebraic_blocks = 0;  // torn blocks
  int largest_block = 0;
};

/// A block of the BLT for `netdae check --blt`.
struct BlockInfo {
  std::vector<const sym::Node*> variables;
  std::vector<int> equations;  // into Schedule::equations
  bool torn = false;
  std::vector<const sym::Node*> tears;
};

struct Schedule {
  std::shared_ptr<sym::Context> ctx;
  std::vector<Unknown> unknowns;  // IDA's y: states first, then algebraic unknowns
  std::vector<Statement> statements;
  std::vector<SortedEquation> equations;
  AliasResult aliases;
  std::vector<BlockInfo> blocks;
  ScheduleStats stats;
  int num_states = 0;
};

}  // namespace netdae::structure
