// solver/compile/compiled_model.h: a sorted model compiled to tapes with its Jacobian sparsity and
// column colouring (shared, immutable), and the per-run Instance that IDA evaluates.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/flatten/flat_system.h"
#include "solver/compile/tape.h"
#include "solver/sim/dae_system.h"
#include "solver/structure/schedule.h"

namespace netdae::compile {

/// A relation that generates events: its value is held between events (a mode slot) and the
/// zero-crossing function g = a - b tells IDA where it may change.
struct EventRelation {
  sym::Op op;       // < <= > >= (== and <> hold their value and never cross)
  int slot_a = -1;  // operands' slots
  int slot_b = -1;
  int mode_slot = -1;
  std::string text;  // printed relation, for diagnostics
};

/// A recorded output: a variable of the flat system, by name.
struct OutputSpec {
  std::string name;
  std::string unit;
  int slot = -1;
};

/// An equation of the initial system beyond the DAE: a fixed start value or a netlist "initial"
/// equation. Its residual is evaluated after the main tape.
struct InitEquation {
  std::string text;       // "J1.w = 10 (fixed start of J1.w)", "der(fw.w) = 0 (initial equation)"
  std::string component;  // who asked for it
  int variable = -1;      // flat variable index for a fixed start, else -1
  bool fixed_start = false;
  int slot = -1;          // residual slot
  bool constant = false;  // no unknown in it: only checked, never solved for
};

/// A compiled when-clause.
struct CompiledWhen {
  std::string text;
  bool sampled = false;
  int condition_slot = -1;                    // main tape
  int start_slot = -1, interval_slot = -1;    // constant slots (sampled)
  std::vector<std::pair<int, int>> assign;    // discrete slot <- value slot (event tape)
  std::vector<std::pair<int, int>> reinit;    // state row <- value slot (event tape)
};

/// A discrete variable: its slot and start value.
struct DiscreteVar {
  int variable = -1;  // flat index
  int slot = -1;
  double start = 0.0;
};

/// Everything needed to evaluate a model, immutable and shareable between threads.
class CompiledModel {
 public:
  /// Compiles a schedule. `outputs` are variable names of `flat` (empty: the default set).
  static std::shared_ptr<const CompiledModel> Compile(const flatten::FlatSystem& flat,
                                                      const structure::Schedule& schedule,
                                                      const std::vector<std::string>& outputs);

  int Size() const { return n_; }
  int NumStates() const { return n_states_; }
  const sim::SparsityPattern& Pattern() const { return pattern_; }
  int NumColors() const { return n_colors_; }
  const std::vector<EventRelation>& relations() const { return relations_; }
  const std::vector<CompiledWhen>& when_clauses() const { return when_; }
  const std::vector<DiscreteVar>& discrete() const { return discrete_; }
  const std::vector<OutputSpec>& outputs() const { return outputs_; }
  /// Names of IDA's unknowns (y), e.g. "J1.phi", "der(J1.w)".
  const std::vector<std::string>& unknown_names() const { return unknown_names_; }
  /// Start values (SI) and nominal values of IDA's unknowns, from the netlist and components.
  const std::vector<double>& start() const { return start_; }
  const std::vector<double>& nominal() const { return nominal_; }
  const std::vector<uint8_t>& fixed() const { return fixed_; }
  size_t TapeSize() const { return main_.size(); }
  const structure::Schedule& schedule() const { return schedule_; }
  /// The schedule equation each residual row comes from (-1 if none), for diagnostics.
  const std::vector<int>& row_equation() const { return row_equation_; }
  /// Description of each schedule equation with its origin ("'s1' (rotational.Speed): w = w_ref").
  const std::vector<std::string>& equation_text() const { return equation_text_; }
  /// "'J1' (rotational.Inertia): J*a = flange_a.tau + flange_b.tau" for residual row `row`.
  std::string DescribeRow(int row) const;
  /// The initial system's extra equations.
  const std::vector<InitEquation>& init_equations() const { return init_equations_; }
  /// Unknown columns (y and y' separately: y_j is j, y'_j is n + j) of residual row r, and of
  /// initial equation k (row n + k), ascending.
  const std::vector<int>& RowColumns(int row) const { return row_columns_[row]; }
  int NumRows() const { return static_cast<int>(row_columns_.size()); }

 private:
  friend class Instance;
  friend class Compiler;
  CompiledModel() = default;

  std::shared_ptr<sym::Context> ctx_;
  structure::Schedule schedule_;
  int n_ = 0;
  int n_states_ = 0;
  int n_params_ = 0;
  int work_size_ = 0;
  // Work array layout.
  int time_slot_ = 0;
  int initial_slot_ = 1;
  int params_begin_ = 2;
  int y_begin_ = 0;
  int yp_begin_ = 0;
  std::vector<int> pre_slots_, pre_source_slots_;  // pre(v) slot and the slot of v
  Tape const_tape_;  // parameter-only nodes, once per run
  Tape main_;        // assignments and residuals, every evaluation
  Tape roots_;       // the slice of main_ that the zero-crossing functions read
  Tape output_tape_;  // outputs, pre() sources and initial equations, after the main tape
  Tape event_tape_;   // when-clause values, at events only
  std::vector<CompiledWhen> when_;
  std::vector<std::pair<int, int>> discrete_eqs_;  // discrete slot <- value slot (main tape)
  std::vector<double> pre_start_;                  // initial pre() value per pre slot
  std::vector<DiscreteVar> discrete_;
  std::vector<std::pair<int, double>> constants_;  // slot, value
  std::vector<int> residual_slot_;                 // per row
  std::vector<int> row_equation_;
  std::vector<int> chain_row_;  // state rows whose derivative is itself a state (F = y[der] - y')
  std::vector<int> link_rows_;  // rows F = d(y_j) - y'[row] (see sim::DaeSystem::LinkRows)
  std::vector<EventRelation> relations_;
  std::vector<OutputSpec> outputs_;
  sim::SparsityPattern pattern_;
  std::vector<int> column_color_;
  int n_colors_ = 0;
  std::vector<int64_t> jac_source_;  // per nonzero: index into the tangent array
  std::vector<std::string> unknown_names_;
  std::vector<double> start_, nominal_;
  std::vector<uint8_t> fixed_;
  std::vector<std::string> equation_text_;
  std::vector<InitEquation> init_equations_;
  std::vector<std::vector<int>> row_columns_;
};

/// One run's evaluation state: work arrays, parameter values, modes. Implements sim::DaeSystem.
class Instance final : public sim::DaeSystem {
 public:
  /// `params` holds every parameter's SI value, indexed as FlatSystem::parameters.
  Instance(std::shared_ptr<const CompiledModel> model, const std::vector<double>& params);

  int Size() const override { return model_->n_; }
  int Residual(double t, const double* y, const double* yp, double* r) override;
  int Jacobian(double t, double cj, const double* y, const double* yp, double* values) override;
  const sim::SparsityPattern& Pattern() const override { return model_->pattern_; }
  int NumRoots() const override { return static_cast<int>(model_->relations_.size()); }
  int Roots(double t, const double* y, const double* yp, double* g) override;
  std::span<const int> LinkRows() const override { return model_->link_rows_; }

  /// Evaluates every relation's value at (t, y, yp) into its mode; returns how many changed.
  /// `directions` (may be null) are IDA's root directions: a crossing in that direction decides
  /// a relation whose operands are exactly equal.
  int UpdateModes(double t, const double* y, const double* yp, const int* directions);
  /// Compares every relation's value at (t, y, yp), as written, with its mode (the value it holds
  /// since the last event); returns how many differ. dir (size NumRoots()) gets 0 where they agree,
  /// else the direction the zero-crossing function a - b moved to give the new value (+1 rising,
  /// -1 falling), as IDA would report it. Runs only the zero-crossing slice of the tape.
  int ModeMismatches(double t, const double* y, const double* yp, int* dir);
  /// IDA ignores a zero-crossing function that is exactly zero where it (re)starts until it moves
  /// away, and then takes the side it moved to as the old one: a relation sitting exactly at its
  /// crossing would never change. So the root function of each relation whose operands are exactly
  /// equal at (t, y, yp) is shifted a little to the side its mode stands for (by 1e-12 max(1, |a|)),
  /// and crosses as soon as the operands part the other way; the others are unshifted. Call at every
  /// (re)start of the integrator. Returns how many relations are tied.
  int OffsetTiedRoots(double t, const double* y, const double* yp);
  /// Within an event iteration, a relation whose operands are exactly equal keeps its mode (the
  /// crossing direction decided it); outside events it is evaluated as written.
  void SetKeepTies(bool keep) { keep_ties_ = keep; }
  /// Copies every v into pre(v) (left limits, at the start of each event iteration).
  void UpdatePre(double t, const double* y, const double* yp);
  /// Remembers every when-condition's value without firing (after initialization).
  void ArmWhenClauses(double t, const double* y, const double* yp);
  /// One event-iteration step: fires the clauses whose condition became true and the sampled ones
  /// marked in `due` (per when-clause, may be empty); writes re-initialized states into y. Returns
  /// how many clauses fired; *reinit is set when a state was re-initialized.
  int FireWhenClauses(double t, double* y, const double* yp, const std::vector<char>& due, bool* reinit);
  /// Re-evaluates the discrete equations (v := value) at (t, y, yp); returns how many changed.
  int UpdateDiscrete(double t, const double* y, const double* yp);
  /// The relations' modes and the discrete variables' values, so that an event iteration can try
  /// modes and go back.
  struct EventState {
    std::vector<double> modes, discrete;
    bool operator==(const EventState&) const = default;
  };
  EventState SaveEventState() const;
  void RestoreEventState(const EventState& s);
  /// Holds relation i at `value` (0 or 1) until the next UpdateModes.
  void SetRelationMode(int i, double value);
  /// (start, interval) of each sampled clause (0, 0 for the others), in this run's parameters.
  std::vector<std::pair<double, double>> SampleTimes() const;
  /// Current value of discrete variable k (as in model().discrete()).
  double DiscreteValue(int k) const;
  /// Sets whether initial() is 1.
  void SetInitial(bool initial);
  /// Evaluates the outputs at (t, y, yp) into `out` (size outputs().size()).
  void Observe(double t, const double* y, const double* yp, double* out);
  /// Residuals of the DAE (r, size n) and of the initial equations (g, size init_equations()).
  void InitResiduals(double t, const double* y, const double* yp, double* r, double* g);
  /// Tangent sweep for the initial system: column j < n seeds y_j, n <= j < 2n seeds y'_{j-n},
  /// with colour color[j] (-1: not seeded). Afterwards RowTangent(row, c) is d(row)/d(colour c).
  void InitTangents(double t, const double* y, const double* yp, const std::vector<int>& color, int n_colors);
  double RowTangent(int row, int color) const;
  /// Every residual's value (after Residual), for diagnostics.
  const CompiledModel& model() const { return *model_; }

 private:
  void Load(double t, const double* y, const double* yp);
  int ApplyDiscreteEquations();
  std::shared_ptr<const CompiledModel> model_;
  std::vector<double> work_;
  std::vector<double> tangents_;
  std::vector<double> init_tangents_;
  int init_colors_ = 0;
  std::vector<char> condition_pre_;
  std::vector<double> root_offset_;  // per relation, added to a - b (OffsetTiedRoots)
  bool keep_ties_ = false;
};

/// Greedy distance-2 colouring of a sparse pattern's columns: two columns that share a row get
/// different colours, so one tangent sweep per colour gives every column of the Jacobian.
/// rows_of_col[c] lists the rows column c touches, cols_of_row[r] the columns of row r. Returns the
/// colour of each column; *n_colors (at least 1) is how many were used.
std::vector<int> GreedyColumnColouring(const std::vector<std::vector<int>>& rows_of_col,
                                       const std::vector<std::vector<int>>& cols_of_row, int* n_colors);

}  // namespace netdae::compile
