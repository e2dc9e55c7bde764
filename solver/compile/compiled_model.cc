// solver/compile/compiled_model.cc: lowers a Schedule to tapes. Every DAG node gets one slot (so
// each common subexpression is computed once); parameter-only nodes go to a tape run once per
// run; the Jacobian's sparsity is found by propagating column sets through the main tape, and its
// columns are coloured so one tangent sweep gives every column.
#include "solver/compile/compiled_model.h"

#include "solver/structure/sorter.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <unordered_map>

namespace netdae::compile {

using sym::Node;
using sym::Op;

class Compiler {
 public:
  Compiler(CompiledModel& m, const flatten::FlatSystem& flat, const structure::Schedule& s)
      : m_(m), flat_(flat), s_(s), tables_(flat.ctx.get()) {}

  void Run(const std::vector<std::string>& outputs) {
    m_.ctx_ = flat_.ctx;
    m_.const_tape_ = Tape(tables_);
    m_.main_ = Tape(tables_);
    m_.output_tape_ = Tape(tables_);
    m_.event_tape_ = Tape(tables_);
    m_.n_ = static_cast<int>(s_.unknowns.size());
    m_.n_states_ = s_.num_states;
    m_.n_params_ = static_cast<int>(flat_.parameters.size());
    m_.time_slot_ = 0;
    m_.initial_slot_ = 1;
    m_.params_begin_ = 2;
    m_.y_begin_ = m_.params_begin_ + m_.n_params_;
    m_.yp_begin_ = m_.y_begin_ + m_.n_;
    next_ = m_.yp_begin_ + m_.n_;
    const_.resize(next_, 0);
    for (int i = 0; i < m_.n_params_; ++i) const_[m_.params_begin_ + i] = 1;

    // Discrete variables are inputs of the continuous system, changed only by when-clauses.
    for (size_t i = 0; i < flat_.variables.size(); ++i) {
      if (!flat_.variables[i].discrete) continue;
      const int sl = NewSlot(false);
      slot_[flat_.ctx->VariableExpr(static_cast<int>(i)).node()] = sl;
      m_.discrete_.push_back({static_cast<int>(i), sl, flat_.variables[i].start});
    }
    first_computed_ = next_;

    std::unordered_map<const Node*, bool> assigned;
    for (const auto& st : s_.statements)
      if (st.kind == structure::Statement::Kind::kAssign) assigned[st.target] = true;
    // A state's derivative may itself be a state (index reduction can keep s and der(s), the
    // chain's lower members, as states): it is then read from y, never from y'.
    for (int i = 0; i < m_.n_; ++i) slot_[s_.unknowns[i].node] = m_.y_begin_ + i;
    std::unordered_map<const Node*, int> unknown_row;
    for (int i = 0; i < m_.n_; ++i) unknown_row[s_.unknowns[i].node] = i;
    for (int i = 0; i < m_.n_; ++i) {
      const structure::Unknown& u = s_.unknowns[i];
      if (u.derivative && !assigned.count(u.derivative) && !unknown_row.count(u.derivative))
        slot_[u.derivative] = m_.yp_begin_ + i;
    }

    m_.residual_slot_.assign(m_.n_, -1);
    m_.row_equation_.assign(m_.n_, -1);
    derivative_row_.assign(m_.n_, 0);
    tape_ = &m_.main_;
    for (const auto& st : s_.statements) {
      switch (st.kind) {
        case structure::Statement::Kind::kAssign:
          slot_[st.target] = Emit(st.value);
          break;
        case structure::Statement::Kind::kStateResidual: {
          const int d = slot_.at(s_.unknowns[st.row].derivative);
          const int r = NewSlot(false);
          m_.main_.Push({TOp::kSub, r, d, m_.yp_begin_ + st.row, 0});
          m_.residual_slot_[st.row] = r;
          m_.row_equation_[st.row] = st.equation;
          derivative_row_[st.row] = 1;
          break;
        }
        case structure::Statement::Kind::kResidual:
          m_.residual_slot_[st.row] = Emit(st.value);
          m_.row_equation_[st.row] = st.equation;
          break;
      }
    }
    // No statement computes the derivative of a state whose derivative is another state: its row
    // is the chain link F = y[der(x)] - y'[x].
    for (int i = 0; i < m_.n_states_; ++i) {
      if (m_.residual_slot_[i] >= 0) continue;
      auto it = unknown_row.find(s_.unknowns[i].derivative);
      if (it == unknown_row.end()) continue;
      const int r = NewSlot(false);
      m_.main_.Push({TOp::kSub, r, m_.y_begin_ + it->second, m_.yp_begin_ + i, 0});
      m_.residual_slot_[i] = r;
      m_.chain_row_.push_back(i);
      derivative_row_[i] = 1;
    }
    for (int i = 0; i < m_.n_; ++i) NETDAE_CHECK(m_.residual_slot_[i] >= 0);

    EmitWhenClauses();
    UseTape(&m_.output_tape_, &post_slots_);
    EmitOutputs(outputs);
    for (const Node* p : pre_nodes_) {
      const int* found = FindSlot(p->args[0]);
      int src = found ? *found : -1;
      if (src < 0) {
        // v was eliminated as an alias: read it through its resolved expression.
        src = Emit(structure::Resolve(s_.aliases, p->args[0]));
      }
      m_.pre_source_slots_.push_back(src);
      const Node* v = p->args[0];
      const auto& fv = flat_.variables[v->index];
      m_.pre_start_.push_back(fv.has_start ? fv.start : 0.0);
    }
    // Outputs, pre() sources and initial equations share one tape run after the main tape, so a
    // node computed for one is valid for all.
    EmitInitEquations();
    m_.work_size_ = next_;
    EliminateDeadCode();
    SliceRootTape();
    StartValues();
    Sparsity();
    // Last: the analyses above read the tapes in emission order.
    m_.main_.Schedule();
    m_.roots_.Schedule();
    m_.output_tape_.Schedule();
  }

 private:
  // Slots of nodes computed by the main and constant tapes are valid everywhere; a side tape (the
  // event tape, the post tape) keeps its own, so no tape reads a slot another side tape computes.
  const int* FindSlot(const Node* n) const {
    if (side_) {
      auto it = side_->find(n);
      if (it != side_->end()) return &it->second;
    }
    auto it = slot_.find(n);
    return it == slot_.end() ? nullptr : &it->second;
  }
  int SlotOf(const Node* n) const {
    const int* s = FindSlot(n);
    NETDAE_CHECK(s != nullptr);
    return *s;
  }
  void StoreSlot(const Node* n, int s) {
    if (side_ && !const_[s] && !IsInput(s)) (*side_)[n] = s;
    else slot_[n] = s;
  }
  bool IsInput(int s) const { return s < first_computed_; }
  void UseTape(Tape* t, std::unordered_map<const Node*, int>* side) {
    tape_ = t;
    side_ = side;
  }

  int NewSlot(bool constant) {
    const_.push_back(constant ? 1 : 0);
    return next_++;
  }

  // Emits `root` and everything below it that has no slot yet; returns its slot.
  int Emit(const sym::Expr& root) {
    if (root.IsBare()) return ConstSlot(root.ConstantValue());
    struct Frame {
      const Node* n;
      bool no_event;
      bool expanded;
    };
    std::vector<Frame> stack{{root.node(), false, false}};
    while (!stack.empty()) {
      Frame f = stack.back();
      if (FindSlot(f.n)) {
        stack.pop_back();
        continue;
      }
      const Node* n = f.n;
      if (!f.expanded && n->nargs > 0 && n->op != Op::kPre && n->op != Op::kDer) {
        stack.back().expanded = true;
        const bool child_no_event = f.no_event || n->op == Op::kNoEvent || n->op == Op::kSmooth;
        for (int i = n->nargs - 1; i >= 0; --i)
          if (!FindSlot(n->args[i])) stack.push_back({n->args[i], child_no_event, false});
        continue;
      }
      stack.pop_back();
      StoreSlot(n, Lower(n, f.no_event));
    }
    return SlotOf(root.node());
  }

  int ConstSlot(double v) {
    const int s = NewSlot(true);
    m_.constants_.emplace_back(s, v);
    return s;
  }

  int Lower(const Node* n, bool no_event) {
    switch (n->op) {
      case Op::kConst: return ConstSlot(n->value);
      case Op::kParam: return m_.params_begin_ + n->index;
      case Op::kTime: return m_.time_slot_;
      case Op::kInitial: return m_.initial_slot_;
      case Op::kVar:
      case Op::kDer:
        // The sorter guarantees every unknown is assigned or is an input before it is read.
        InternalError(("unknown '" + sym::ToString(sym::Expr(n)) + "' read before it is computed").c_str(),
                      __FILE__, __LINE__);
      case Op::kPre: {
        const int s = NewSlot(false);
        m_.pre_slots_.push_back(s);
        pre_nodes_.push_back(n);
        return s;
      }
      case Op::kNoEvent:
      case Op::kSmooth:
        return SlotOf(n->args[0]);
      default: break;
    }
    const int a = n->nargs > 0 ? SlotOf(n->args[0]) : 0;
    const int b = n->nargs > 1 ? SlotOf(n->args[1]) : 0;
    const int c = n->op == Op::kIf ? SlotOf(n->args[2]) : n->index;
    bool constant = const_[a] && (n->nargs < 2 || const_[b]) && (n->op != Op::kIf || const_[c]);
    if (sym::IsRelation(n->op) && !no_event && !constant &&
        (n->op == Op::kLt || n->op == Op::kLe || n->op == Op::kGt || n->op == Op::kGe)) {
      EventRelation r;
      r.op = n->op;
      r.slot_a = a;
      r.slot_b = b;
      r.mode_slot = NewSlot(false);
      r.text = sym::ToString(sym::Expr(n));
      m_.relations_.push_back(r);
      return r.mode_slot;
    }
    TOp op;
    NETDAE_CHECK(ToTapeOp(n->op, &op));
    const int dst = NewSlot(constant);
    (constant ? m_.const_tape_ : *tape_).Push({op, dst, a, b, c});
    return dst;
  }

  void EmitOutputs(const std::vector<std::string>& names) {
    std::vector<int> vars;
    if (names.empty()) {
      std::vector<uint8_t> pick(flat_.variables.size(), 0);
      for (size_t i = 0; i < flat_.variables.size(); ++i) pick[i] = flat_.variables[i].output;
      for (const auto& u : s_.unknowns)
        if (u.differential() && u.node->op == Op::kVar) pick[u.node->index] = 1;
      for (size_t i = 0; i < pick.size(); ++i)
        if (pick[i]) vars.push_back(static_cast<int>(i));
    } else {
      for (const auto& name : names) {
        const int i = flat_.FindVariable(name);
        if (i < 0) throw Error("no variable '" + name + "' to record");
        vars.push_back(i);
      }
    }
    for (int i : vars) {
      const Node* v = flat_.ctx->VariableExpr(i).node();
      OutputSpec o;
      o.name = flat_.variables[i].name;
      o.unit = flat_.variables[i].unit;
      const int* found = FindSlot(v);
      o.slot = found ? *found : Emit(structure::Resolve(s_.aliases, v));
      m_.outputs_.push_back(o);
    }
  }

  // Fixed start values become equations var = start (through the alias of an eliminated
  // variable); the netlist's initial equations are added as written.
  void EmitInitEquations() {
    for (size_t i = 0; i < flat_.variables.size(); ++i) {
      const auto& fv = flat_.variables[i];
      // A discrete variable's fixed start is its pre() value at initialization, not an equation.
      if (!fv.fixed || !fv.has_start || fv.discrete) continue;
      const Node* v = flat_.ctx->VariableExpr(static_cast<int>(i)).node();
      const sym::Expr value = FindSlot(v) ? sym::Expr(v) : structure::Resolve(s_.aliases, v);
      InitEquation ie;
      ie.text = fv.name + " = " + sym::ToString(sym::Expr(fv.start)) + " (fixed start of " + fv.name + ")";
      ie.component = fv.component;
      ie.variable = static_cast<int>(i);
      ie.fixed_start = true;
      AddInitRow(ie, value - fv.start);
    }
    for (const auto& e : flat_.initial_equations) {
      InitEquation ie;
      ie.text = e.origin.text + " (initial equation)";
      ie.component = e.origin.component;
      const sym::Expr l = sym::Substitute(e.eq.Lhs(), s_.aliases.substitution);
      const sym::Expr r = sym::Substitute(e.eq.Rhs(), s_.aliases.substitution);
      AddInitRow(ie, l - r);
    }
  }

  void AddInitRow(InitEquation ie, const sym::Expr& residual) {
    std::vector<const Node*> unknowns;
    sym::CollectUnknowns(residual, unknowns);
    for (const Node* u : unknowns) {
      if (!FindSlot(u))
        throw Error("initial equation '" + ie.text + "' uses '" + sym::ToString(sym::Expr(u)) +
                        "', which the sorted model does not compute (only states, their derivatives and the model's "
                        "variables can appear)",
                    Location{.component = ie.component});
    }
    ie.slot = Emit(residual);
    ie.constant = const_[ie.slot] != 0;
    m_.init_equations_.push_back(ie);
  }

  // Conditions go in the main tape, so their relations have root functions IDA watches; the
  // assigned values and re-initializations in the event tape, run only at events.
  void EmitWhenClauses() {
    // Event expressions were written before alias elimination: read them through the aliases.
    auto A = [&](const sym::Expr& e) { return sym::Substitute(e, s_.aliases.substitution); };
    std::unordered_map<const Node*, int> state_row;
    for (int i = 0; i < m_.n_states_; ++i) state_row[s_.unknowns[i].node] = i;
    for (const auto& w : flat_.when_clauses) {
      CompiledWhen cw;
      cw.text = (w.origin.component.empty() ? "" : "'" + w.origin.component + "' (" + w.origin.type + "): ") + w.origin.text;
      cw.sampled = w.sampled;
      UseTape(&m_.main_, nullptr);
      if (w.sampled) {
        cw.start_slot = Emit(w.sample_start);
        cw.interval_slot = Emit(w.sample_interval);
        if (!const_[cw.start_slot] || !const_[cw.interval_slot])
          throw Error("sample(start, interval) must be parameter expressions", Location{.component = w.origin.component});
      } else {
        cw.condition_slot = Emit(A(w.condition));
      }
      UseTape(&m_.event_tape_, &event_slots_);
      for (const auto& [var, value] : w.assignments) {
        if (!var.Is(Op::kVar) || !flat_.variables[var.index()].discrete)
          throw Error("when-clause assigns '" + sym::ToString(var) + "', which is not a discrete variable",
                      Location{.component = w.origin.component});
        cw.assign.push_back({SlotOf(var.node()), Emit(A(value))});
      }
      for (const auto& [var, value] : w.reinits) {
        const sym::Expr target = var.Is(Op::kVar) ? structure::Resolve(s_.aliases, var.node()) : var;
        auto it = target.IsBare() ? state_row.end() : state_row.find(target.node());
        if (it == state_row.end())
          throw Error("reinit(" + sym::ToString(var) + ", ...): '" + sym::ToString(var) +
                          "' is not a state of the sorted model (only integrated variables can be re-initialized)",
                      Location{.component = w.origin.component});
        cw.reinit.push_back({it->second, Emit(A(value))});
      }
      m_.when_.push_back(std::move(cw));
    }
    UseTape(&m_.main_, nullptr);
    // Discrete equations: values in the main tape, so the relations in them generate events.
    for (const auto& d : flat_.discrete_equations) {
      if (!d.variable.Is(Op::kVar) || !flat_.variables[d.variable.index()].discrete)
        throw Error("discrete equation for '" + sym::ToString(d.variable) + "', which is not a discrete variable",
                    Location{.component = d.origin.component});
      m_.discrete_eqs_.push_back({SlotOf(d.variable.node()), Emit(A(d.value))});
    }
  }

  void StartValues() {
    // Start values may sit on an eliminated alias of the kept variable: x = k*r + c gives
    // r = (x - c)/k when k and c are plain numbers.
    std::unordered_map<const Node*, double> start;
    std::unordered_map<const Node*, bool> fixed;
    for (size_t i = 0; i < flat_.variables.size(); ++i) {
      const auto& fv = flat_.variables[i];
      if (!fv.has_start) continue;
      const Node* v = flat_.ctx->VariableExpr(static_cast<int>(i)).node();
      auto it = s_.aliases.aliases.find(v);
      if (it == s_.aliases.aliases.end()) {
        start[v] = fv.start;
        fixed[v] = fixed[v] || fv.fixed;
        continue;
      }
      const structure::AliasOf& a = it->second;
      if (!a.root || !a.scale.IsConstant() || !a.offset.IsConstant()) continue;
      if (!start.count(a.root) || (fv.fixed && !fixed[a.root])) {
        start[a.root] = (fv.start - a.offset.ConstantValue()) / a.scale.ConstantValue();
        fixed[a.root] = fixed[a.root] || fv.fixed;
      }
    }
    m_.start_.assign(m_.n_, 0.0);
    m_.nominal_.assign(m_.n_, 1.0);
    m_.fixed_.assign(m_.n_, 0);
    m_.unknown_names_.resize(m_.n_);
    for (int i = 0; i < m_.n_; ++i) {
      const Node* v = s_.unknowns[i].node;
      m_.unknown_names_[i] = sym::ToString(sym::Expr(v));
      auto it = start.find(v);
      if (it != start.end()) {
        m_.start_[i] = it->second;
        m_.fixed_[i] = fixed[v];
      }
      const Node* base = v;
      while (base->op == Op::kDer) base = base->args[0];
      if (v->op == Op::kVar) m_.nominal_[i] = std::fabs(flat_.variables[base->index].nominal);
      if (!(m_.nominal_[i] > 0)) m_.nominal_[i] = 1.0;
    }
  }

  // The instructions of `code` that the slots marked in `needed` depend on (a backward slice;
  // `needed` is extended with every slot the kept instructions read).
  static std::vector<uint8_t> BackwardSlice(const std::vector<Instr>& code, std::vector<uint8_t>& needed) {
    std::vector<uint8_t> keep(code.size(), 0);
    int ops[3];
    for (size_t j = code.size(); j-- > 0;) {
      if (!needed[code[j].dst]) continue;
      keep[j] = 1;
      for (int k = Operands(code[j], ops); k-- > 0;) needed[ops[k]] = 1;
    }
    return keep;
  }

  // The zero-crossing functions read only the operands of the relations: IDA evaluates them after
  // every step, and in a model whose events come from a gait or a clock that slice is a few
  // instructions out of thousands.
  void SliceRootTape() {
    std::vector<uint8_t> needed(m_.work_size_, 0);
    for (const auto& r : m_.relations_) needed[r.slot_a] = needed[r.slot_b] = 1;
    const auto& code = m_.main_.code();
    const std::vector<uint8_t> keep = BackwardSlice(code, needed);
    m_.roots_ = Tape(tables_);
    for (size_t j = 0; j < code.size(); ++j)
      if (keep[j]) m_.roots_.Push(code[j]);
  }

  // Main-tape instructions no residual, zero crossing or event needs (e.g. absolute angles that
  // only outputs read) move to the front of the post tape: residual evaluations skip them.
  void EliminateDeadCode() {
    std::vector<uint8_t> needed(m_.work_size_, 0);
    for (int s : m_.residual_slot_) needed[s] = 1;
    for (const auto& r : m_.relations_) needed[r.slot_a] = needed[r.slot_b] = 1;
    for (const auto& w : m_.when_)
      if (!w.sampled) needed[w.condition_slot] = 1;
    for (const auto& [slot, value] : m_.discrete_eqs_) needed[value] = 1;
    int ops[3];
    for (const Instr& i : m_.event_tape_.code())
      for (int k = Operands(i, ops); k-- > 0;) needed[ops[k]] = 1;
    const auto& code = m_.main_.code();
    const std::vector<uint8_t> keep = BackwardSlice(code, needed);
    Tape main(tables_), post(tables_);
    for (size_t j = 0; j < code.size(); ++j) (keep[j] ? main : post).Push(code[j]);
    for (const Instr& i : m_.output_tape_.code()) post.Push(i);
    m_.main_ = std::move(main);
    m_.output_tape_ = std::move(post);
  }

  void Sparsity() {
    // Column sets per slot over the main tape (inputs: y_i and y'_i are column i).
    std::vector<std::vector<int>> deps(m_.work_size_);
    for (int i = 0; i < m_.n_; ++i) {
      deps[m_.y_begin_ + i] = {i};
      deps[m_.yp_begin_ + i] = {m_.n_ + i};
    }
    auto merge = [&](std::vector<int>& out, const std::vector<int>& in) {
      if (in.empty()) return;
      std::vector<int> u;
      u.reserve(out.size() + in.size());
      std::set_union(out.begin(), out.end(), in.begin(), in.end(), std::back_inserter(u));
      out.swap(u);
    };
    std::vector<const Instr*> code;
    for (const Instr& ins : m_.main_.code()) code.push_back(&ins);
    for (const Instr& ins : m_.output_tape_.code()) code.push_back(&ins);
    // Column sets only for slots some residual or initial equation reads.
    std::vector<uint8_t> want(m_.work_size_, 0);
    for (int s : m_.residual_slot_) want[s] = 1;
    for (const auto& ie : m_.init_equations_) want[ie.slot] = 1;
    {
      int ops[3];
      for (size_t j = code.size(); j-- > 0;) {
        if (!want[code[j]->dst]) continue;
        for (int k = Operands(*code[j], ops); k-- > 0;) want[ops[k]] = 1;
      }
    }
    for (const Instr* insp : code) {
      const Instr& ins = *insp;
      if (!want[ins.dst]) continue;
      std::vector<int>& d = deps[ins.dst];
      switch (ins.op) {
        case TOp::kLt:
        case TOp::kLe:
        case TOp::kGt:
        case TOp::kGe:
        case TOp::kEq:
        case TOp::kNe:
        case TOp::kAnd:
        case TOp::kOr:
        case TOp::kNot:
        case TOp::kSign:
        case TOp::kFloor:
        case TOp::kTable1DSlope:
        case TOp::kTable2DDu1:
        case TOp::kTable2DDu2:
          break;
        case TOp::kIf:
          merge(d, deps[ins.b]);
          merge(d, deps[ins.c]);
          break;
        case TOp::kCopy:
        case TOp::kNeg:
        case TOp::kSin:
        case TOp::kCos:
        case TOp::kTan:
        case TOp::kAsin:
        case TOp::kAcos:
        case TOp::kAtan:
        case TOp::kSinh:
        case TOp::kCosh:
        case TOp::kTanh:
        case TOp::kExp:
        case TOp::kLog:
        case TOp::kLog10:
        case TOp::kSqrt:
        case TOp::kAbs:
        case TOp::kTable1D:
          merge(d, deps[ins.a]);
          break;
        default:
          merge(d, deps[ins.a]);
          merge(d, deps[ins.b]);
          break;
      }
    }
    // Rows and columns. The iteration matrix merges column j of y and of y'.
    m_.row_columns_.clear();
    for (int r = 0; r < m_.n_; ++r) m_.row_columns_.push_back(deps[m_.residual_slot_[r]]);
    for (const auto& ie : m_.init_equations_) m_.row_columns_.push_back(deps[ie.slot]);
    // A row F = d - y'_k whose d reads one other unknown y_j and nothing else of y or y' has the
    // entries 1 * d'(y_j) and exactly -cj: the linear solver can eliminate y_k with it.
    m_.link_rows_.clear();
    for (int r = 0; r < m_.n_; ++r) {
      const std::vector<int>& cols = m_.row_columns_[r];
      if (derivative_row_[r] && cols.size() == 2 && cols[0] < m_.n_ && cols[0] != r && cols[1] == m_.n_ + r)
        m_.link_rows_.push_back(r);
    }
    std::vector<std::vector<int>> cols_of_row(m_.n_);
    std::vector<std::vector<int>> rows_of_col(m_.n_);
    for (int r = 0; r < m_.n_; ++r) {
      for (int c : m_.row_columns_[r]) cols_of_row[r].push_back(c % m_.n_);
      std::sort(cols_of_row[r].begin(), cols_of_row[r].end());
      cols_of_row[r].erase(std::unique(cols_of_row[r].begin(), cols_of_row[r].end()), cols_of_row[r].end());
      for (int c : cols_of_row[r]) rows_of_col[c].push_back(r);
    }
    sim::SparsityPattern& p = m_.pattern_;
    p.n = m_.n_;
    p.colptr.assign(m_.n_ + 1, 0);
    p.rowind.clear();
    for (int c = 0; c < m_.n_; ++c) {
      for (int r : rows_of_col[c]) p.rowind.push_back(r);  // ascending: rows visited in order
      p.colptr[c + 1] = static_cast<int64_t>(p.rowind.size());
    }
    m_.column_color_ = GreedyColumnColouring(rows_of_col, cols_of_row, &m_.n_colors_);
    m_.jac_source_.resize(p.rowind.size());
    for (int c = 0; c < m_.n_; ++c)
      for (int64_t k = p.colptr[c]; k < p.colptr[c + 1]; ++k)
        m_.jac_source_[k] = static_cast<int64_t>(m_.residual_slot_[p.rowind[k]]) * m_.n_colors_ + m_.column_color_[c];
  }

  CompiledModel& m_;
  const flatten::FlatSystem& flat_;
  const structure::Schedule& s_;
  const sym::Context* tables_;
  std::unordered_map<const Node*, int> slot_;
  std::unordered_map<const Node*, int>* side_ = nullptr;
  std::unordered_map<const Node*, int> event_slots_, post_slots_;
  int first_computed_ = 0;
  std::vector<uint8_t> const_;  // per slot: constant during a run
  std::vector<const Node*> pre_nodes_;
  std::vector<char> derivative_row_;  // per row: F = d - y'[row] (an assigned or chained derivative)
  Tape* tape_ = nullptr;
  int next_ = 0;
};

std::shared_ptr<const CompiledModel> CompiledModel::Compile(const flatten::FlatSystem& flat,
                                                            const structure::Schedule& schedule,
                                                            const std::vector<std::string>& outputs) {
  std::shared_ptr<CompiledModel> m(new CompiledModel());
  m->schedule_ = schedule;
  for (size_t i = 0; i < schedule.equations.size(); ++i)
    m->equation_text_.push_back(structure::DescribeEquation(flat, schedule, static_cast<int>(i)));
  Compiler c(*m, flat, m->schedule_);
  c.Run(outputs);
  return m;
}

std::string CompiledModel::DescribeRow(int row) const {
  const int e = row_equation_[row];
  if (e < 0) {
    if (std::find(chain_row_.begin(), chain_row_.end(), row) != chain_row_.end())
      return "der(" + unknown_names_[row] + ") is the state der(" + unknown_names_[row] + ") (derivative chain)";
    return "residual of " + unknown_names_[row];
  }
  return equation_text_[e];
}

Instance::Instance(std::shared_ptr<const CompiledModel> model, const std::vector<double>& params)
    : model_(std::move(model)) {
  const CompiledModel& m = *model_;
  NETDAE_CHECK(static_cast<int>(params.size()) == m.n_params_);
  work_.assign(m.work_size_, 0.0);
  std::copy(params.begin(), params.end(), work_.begin() + m.params_begin_);
  for (const auto& [slot, v] : m.constants_) work_[slot] = v;
  m.const_tape_.Run(work_.data());
  for (const auto& d : m.discrete_) work_[d.slot] = d.start;
  for (size_t i = 0; i < m.pre_slots_.size(); ++i) work_[m.pre_slots_[i]] = m.pre_start_[i];
  condition_pre_.assign(m.when_.size(), 0);
  root_offset_.assign(m.relations_.size(), 0.0);
  tangents_.assign(static_cast<size_t>(m.work_size_) * m.n_colors_, 0.0);
}

std::vector<int> GreedyColumnColouring(const std::vector<std::vector<int>>& rows_of_col,
                                       const std::vector<std::vector<int>>& cols_of_row, int* n_colors) {
  std::vector<int> color(rows_of_col.size(), -1);
  std::vector<int> mark;  // mark[k] == c: colour k is taken by a neighbour of column c
  int used = 0;
  for (int c = 0; c < static_cast<int>(rows_of_col.size()); ++c) {
    for (int r : rows_of_col[c])
      for (int o : cols_of_row[r]) {
        const int oc = color[o];
        if (oc < 0) continue;
        if (static_cast<int>(mark.size()) <= oc) mark.resize(oc + 1, -1);
        mark[oc] = c;
      }
    int k = 0;
    while (k < static_cast<int>(mark.size()) && mark[k] == c) ++k;
    color[c] = k;
    used = std::max(used, k + 1);
  }
  *n_colors = std::max(used, 1);
  return color;
}

void Instance::Load(double t, const double* y, const double* yp) {
  const CompiledModel& m = *model_;
  work_[m.time_slot_] = t;
  if (m.n_ == 0) return;  // a purely algebraic model: y and yp may be null
  std::memcpy(work_.data() + m.y_begin_, y, sizeof(double) * m.n_);
  std::memcpy(work_.data() + m.yp_begin_, yp, sizeof(double) * m.n_);
}

int Instance::Residual(double t, const double* y, const double* yp, double* r) {
  Load(t, y, yp);
  model_->main_.Run(work_.data());
  // Non-finite entries are the integrator's to judge (IntegratorOptions::check_finite_residual),
  // so the hot path only copies.
  const auto& rs = model_->residual_slot_;
  for (int i = 0; i < model_->n_; ++i) r[i] = work_[rs[i]];
  return sim::kOk;
}

int Instance::Jacobian(double t, double cj, const double* y, const double* yp, double* values) {
  const CompiledModel& m = *model_;
  Load(t, y, yp);
  m.main_.Run(work_.data());
  const int k = m.n_colors_;
  for (int i = 0; i < m.n_; ++i) {
    double* dy = tangents_.data() + static_cast<size_t>(m.y_begin_ + i) * k;
    double* dyp = tangents_.data() + static_cast<size_t>(m.yp_begin_ + i) * k;
    std::fill(dy, dy + k, 0.0);
    std::fill(dyp, dyp + k, 0.0);
    dy[m.column_color_[i]] = 1.0;
    dyp[m.column_color_[i]] = cj;
  }
  m.main_.RunTangents(work_.data(), tangents_.data(), k);
  bool finite = true;
  for (size_t j = 0; j < m.jac_source_.size(); ++j) {
    values[j] = tangents_[m.jac_source_[j]];
    finite = finite && std::isfinite(values[j]);
  }
  return finite ? sim::kOk : sim::kRecoverable;
}

int Instance::Roots(double t, const double* y, const double* yp, double* g) {
  Load(t, y, yp);
  model_->roots_.Run(work_.data());
  const auto& rel = model_->relations_;
  for (size_t i = 0; i < rel.size(); ++i) g[i] = work_[rel[i].slot_a] - work_[rel[i].slot_b] + root_offset_[i];
  return sim::kOk;
}

namespace {

// A relation's value as written.
double RelationValue(Op op, double a, double b) {
  switch (op) {
    case Op::kLt: return a < b;
    case Op::kLe: return a <= b;
    case Op::kGt: return a > b;
    case Op::kGe: return a >= b;
    default: return 0.0;
  }
}

// Whether the relation's value is true on the side a - b > 0.
bool TrueAbove(Op op) { return op == Op::kGt || op == Op::kGe; }

}  // namespace

int Instance::ModeMismatches(double t, const double* y, const double* yp, int* dir) {
  Load(t, y, yp);
  model_->roots_.Run(work_.data());
  const auto& rel = model_->relations_;
  int count = 0;
  for (size_t i = 0; i < rel.size(); ++i) {
    const double v = RelationValue(rel[i].op, work_[rel[i].slot_a], work_[rel[i].slot_b]);
    dir[i] = 0;
    if (v == work_[rel[i].mode_slot]) continue;
    dir[i] = (v != 0.0) == TrueAbove(rel[i].op) ? 1 : -1;
    ++count;
  }
  return count;
}

int Instance::OffsetTiedRoots(double t, const double* y, const double* yp) {
  Load(t, y, yp);
  model_->roots_.Run(work_.data());
  const auto& rel = model_->relations_;
  int tied = 0;
  for (size_t i = 0; i < rel.size(); ++i) {
    const double a = work_[rel[i].slot_a], b = work_[rel[i].slot_b];
    root_offset_[i] = 0.0;
    if (a != b) continue;
    const bool above = (work_[rel[i].mode_slot] != 0.0) == TrueAbove(rel[i].op);
    root_offset_[i] = (above ? 1e-12 : -1e-12) * std::max(1.0, std::fabs(a));
    ++tied;
  }
  return tied;
}

int Instance::UpdateModes(double t, const double* y, const double* yp, const int* directions) {
  Load(t, y, yp);
  model_->main_.Run(work_.data());
  int changed = 0;
  const auto& rel = model_->relations_;
  for (size_t i = 0; i < rel.size(); ++i) {
    const double a = work_[rel[i].slot_a], b = work_[rel[i].slot_b];
    double v = RelationValue(rel[i].op, a, b);
    if (a == b) {
      if (directions && directions[i] != 0) {
        // Exactly at the crossing: the side it is moving to decides.
        const bool rising = directions[i] > 0;
        v = TrueAbove(rel[i].op) ? rising : !rising;
      } else if (keep_ties_) {
        continue;  // within an event, still exactly at the crossing: keep what the crossing decided
      }
    }
    double& mode = work_[rel[i].mode_slot];
    if (mode != v) {
      mode = v;
      ++changed;
    }
  }
  return changed;
}

void Instance::UpdatePre(double t, const double* y, const double* yp) {
  const auto& m = *model_;
  Load(t, y, yp);
  m.main_.Run(work_.data());
  m.output_tape_.Run(work_.data());
  for (size_t i = 0; i < m.pre_slots_.size(); ++i) work_[m.pre_slots_[i]] = work_[m.pre_source_slots_[i]];
}

void Instance::InitResiduals(double t, const double* y, const double* yp, double* r, double* g) {
  Load(t, y, yp);
  const CompiledModel& m = *model_;
  m.main_.Run(work_.data());
  m.output_tape_.Run(work_.data());
  for (int i = 0; i < m.n_; ++i) r[i] = work_[m.residual_slot_[i]];
  for (size_t k = 0; k < m.init_equations_.size(); ++k) g[k] = work_[m.init_equations_[k].slot];
}

void Instance::InitTangents(double t, const double* y, const double* yp, const std::vector<int>& color, int n_colors) {
  const CompiledModel& m = *model_;
  Load(t, y, yp);
  m.main_.Run(work_.data());
  m.output_tape_.Run(work_.data());
  const int k = std::max(n_colors, 1);
  if (init_colors_ != k) {
    init_tangents_.assign(static_cast<size_t>(m.work_size_) * k, 0.0);
    init_colors_ = k;
  }
  for (int j = 0; j < 2 * m.n_; ++j) {
    const int slot = j < m.n_ ? m.y_begin_ + j : m.yp_begin_ + (j - m.n_);
    double* d = init_tangents_.data() + static_cast<size_t>(slot) * k;
    std::fill(d, d + k, 0.0);
    if (color[j] >= 0) d[color[j]] = 1.0;
  }
  m.main_.RunTangents(work_.data(), init_tangents_.data(), k);
  m.output_tape_.RunTangents(work_.data(), init_tangents_.data(), k);
}

double Instance::RowTangent(int row, int color) const {
  const CompiledModel& m = *model_;
  const int slot = row < m.n_ ? m.residual_slot_[row] : m.init_equations_[row - m.n_].slot;
  return init_tangents_[static_cast<size_t>(slot) * init_colors_ + color];
}

void Instance::ArmWhenClauses(double t, const double* y, const double* yp) {
  Load(t, y, yp);
  model_->main_.Run(work_.data());
  const auto& w = model_->when_;
  for (size_t i = 0; i < w.size(); ++i)
    condition_pre_[i] = !w[i].sampled && work_[w[i].condition_slot] != 0.0;
}

int Instance::FireWhenClauses(double t, double* y, const double* yp, const std::vector<char>& due, bool* reinit) {
  const CompiledModel& m = *model_;
  Load(t, y, yp);
  m.main_.Run(work_.data());
  m.event_tape_.Run(work_.data());
  // Every clause sees the values from before this step: compute all, then write.
  std::vector<std::pair<int, double>> writes;
  std::vector<std::pair<int, double>> states;
  int fired = 0;
  for (size_t i = 0; i < m.when_.size(); ++i) {
    const CompiledWhen& w = m.when_[i];
    bool fire = false;
    if (w.sampled) {
      fire = i < due.size() && due[i];
    } else {
      const bool c = work_[w.condition_slot] != 0.0;
      fire = c && !condition_pre_[i];
      condition_pre_[i] = c;
    }
    if (!fire) continue;
    ++fired;
    for (const auto& [slot, value] : w.assign) writes.emplace_back(slot, work_[value]);
    for (const auto& [row, value] : w.reinit) states.emplace_back(row, work_[value]);
  }
  for (const auto& [slot, v] : writes) work_[slot] = v;
  for (const auto& [row, v] : states) y[row] = v;
  *reinit = !states.empty();
  // Discrete equations see the values from before this step too.
  return fired + ApplyDiscreteEquations();
}

int Instance::ApplyDiscreteEquations() {
  // All values are read before any is written: a value may be another discrete variable's slot.
  const auto& eqs = model_->discrete_eqs_;
  std::vector<double> vals(eqs.size());
  for (size_t i = 0; i < eqs.size(); ++i) vals[i] = work_[eqs[i].second];
  int changed = 0;
  for (size_t i = 0; i < eqs.size(); ++i) {
    if (work_[eqs[i].first] != vals[i]) {
      work_[eqs[i].first] = vals[i];
      ++changed;
    }
  }
  return changed;
}

int Instance::UpdateDiscrete(double t, const double* y, const double* yp) {
  Load(t, y, yp);
  model_->main_.Run(work_.data());
  return ApplyDiscreteEquations();
}

Instance::EventState Instance::SaveEventState() const {
  EventState s;
  for (const EventRelation& r : model_->relations_) s.modes.push_back(work_[r.mode_slot]);
  for (const DiscreteVar& d : model_->discrete_) s.discrete.push_back(work_[d.slot]);
  return s;
}

void Instance::RestoreEventState(const EventState& s) {
  const CompiledModel& m = *model_;
  for (size_t i = 0; i < m.relations_.size(); ++i) work_[m.relations_[i].mode_slot] = s.modes[i];
  for (size_t k = 0; k < m.discrete_.size(); ++k) work_[m.discrete_[k].slot] = s.discrete[k];
}

void Instance::SetRelationMode(int i, double value) { work_[model_->relations_[i].mode_slot] = value; }

std::vector<std::pair<double, double>> Instance::SampleTimes() const {
  std::vector<std::pair<double, double>> out;
  for (const auto& w : model_->when_)
    out.emplace_back(w.sampled ? work_[w.start_slot] : 0.0, w.sampled ? work_[w.interval_slot] : 0.0);
  return out;
}

double Instance::DiscreteValue(int k) const { return work_[model_->discrete_[k].slot]; }

void Instance::SetInitial(bool initial) { work_[model_->initial_slot_] = initial ? 1.0 : 0.0; }

void Instance::Observe(double t, const double* y, const double* yp, double* out) {
  Load(t, y, yp);
  model_->main_.Run(work_.data());
  model_->output_tape_.Run(work_.data());
  const auto& outs = model_->outputs_;
  for (size_t i = 0; i < outs.size(); ++i) out[i] = work_[outs[i].slot];
}

}  // namespace netdae::compile
