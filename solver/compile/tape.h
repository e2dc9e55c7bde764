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

/// An instruction list and the tables it reads. Immutable once built; evaluation is const.
class Tape {
 public:
  explicit Tape(const sym::Context* tables = nullptr) : tables_(tables) {}
  void Push(const Instr& i) { code_.push_back(i); }
  size_t size() const { return code_.size(); }
  const std::vector<Instr>& code() const { return code_; }

  /// Runs every instruction on `w` in order.
  void Run(double* w) const;
  /// Runs with `k` tangents per slot: dw[slot * k + j] is d(slot)/d(seed j).
  void RunTangents(const double* w, double* dw, int k) const;

 private:
  std::vector<Instr> code_;
  const sym::Context* tables_;
};

/// Maps a sym operator to its tape operator; false for leaves and markers.
bool ToTapeOp(sym::Op op, TOp* out);

}  // namespace netdae::compile
