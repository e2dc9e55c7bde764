// solver/compile/tape.h: a flat instruction tape over a work array, evaluated by one switch loop
// (values) or with a vector of forward-mode tangents per slot (Jacobian columns by colour).
#pragma once

#include <cstdint>
#include <vector>

#include "core/sym/expr.h"

namespace netdae::compile {

/// Tape operators: the arithmetic and functions of sym::Op, plus a copy.
enum class TOp : uint8_t {
  kCopy,
  kAdd,
  kSub,
  kMul,
  kDiv,
  kPow,
  kNeg,
  kSin,
  kCos,
  kTan,
  kAsin,
  kAcos,
  kAtan,
  kSinh,
  kCosh,
  kTanh,
  kExp,
  kLog,
  kLog10,
  kSqrt,
  kAbs,
  kSign,
  kFloor,
  kAtan2,
  kMin,
  kMax,
  kIf,
  kLt,
  kLe,
  kGt,
  kGe,
  kEq,
  kNe,
  kAnd,
  kOr,
  kNot,
  kTable1D,
  kTable1DSlope,
  kTable2D,
  kTable2DDu1,
  kTable2DDu2,
};

struct Instr {
  TOp op;
  int32_t dst;
  int32_t a;
  int32_t b;
  int32_t c;    // third operand (if) or table id
};

/// Slots an instruction reads (table ids in c are not slots): writes them to out, returns how many.
int Operands(const Instr& i, int out[3]);

/// An instruction list and the tables it reads. Immutable once built; evaluation is const.
///
/// The interpreter dispatches once per span (a run of consecutive instructions with one operator),
/// not once per instruction: inside a span it is a plain loop the branch predictor follows.
/// Schedule() makes spans long by grouping independent instructions of one operator together.
class Tape {
 public:
  explicit Tape(const sym::Context* tables = nullptr) : tables_(tables) {}
  void Push(const Instr& i);
  size_t size() const { return code_.size(); }
  const std::vector<Instr>& code() const { return code_; }
  /// How many spans Run dispatches (equal to size() when no two neighbours share an operator).
  size_t NumSpans() const { return spans_.size(); }

  /// Reorders the instructions into dependency levels, block by block (blocks of kScheduleBlock
  /// instructions in the original order, so the work array is swept in order), and within a level
  /// by operator. Every instruction still follows the instructions whose results it reads, so
  /// Run computes the same values. A tape that writes a slot twice or reads a slot before (or
  /// while) writing it keeps its order.
  void Schedule();
  static constexpr size_t kScheduleBlock = 1024;

  /// Runs every instruction on `w` in order.
  void Run(double* w) const;
  /// Runs with `k` tangents per slot: dw[slot * k + j] is d(slot)/d(seed j).
  void RunTangents(const double* w, double* dw, int k) const;

 private:
  struct Span {
    TOp op;
    uint32_t begin, end;
  };
  std::vector<Instr> code_;
  std::vector<Span> spans_;
  const sym::Context* tables_;
};

/// Maps a sym operator to its tape operator; false for leaves and markers.
bool ToTapeOp(sym::Op op, TOp* out);

}  // namespace netdae::compile
