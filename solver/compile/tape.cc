// solver/compile/tape.cc: the value and tangent interpreters. No allocation, no virtual calls; one
// switch per instruction, operands read from and results written to the work array in order.
#include "solver/compile/tape.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/sym/table.h"

namespace netdae::compile {

bool ToTapeOp(sym::Op op, TOp* out) {
  using sym::Op;
  switch (op) {
    case Op::kAdd: *out = TOp::kAdd; return true;
    case Op::kSub: *out = TOp::kSub; return true;
    case Op::kMul: *out = TOp::kMul; return true;
    case Op::kDiv: *out = TOp::kDiv; return true;
    case Op::kPow: *out = TOp::kPow; return true;
    case Op::kNeg: *out = TOp::kNeg; return true;
    case Op::kSin: *out = TOp::kSin; return true;
    case Op::kCos: *out = TOp::kCos; return true;
    case Op::kTan: *out = TOp::kTan; return true;
    case Op::kAsin: *out = TOp::kAsin; return true;
    case Op::kAcos: *out = TOp::kAcos; return true;
    case Op::kAtan: *out = TOp::kAtan; return true;
    case Op::kSinh: *out = TOp::kSinh; return true;
    case Op::kCosh: *out = TOp::kCosh; return true;
    case Op::kTanh: *out = TOp::kTanh; return true;
    case Op::kExp: *out = TOp::kExp; return true;
    case Op::kLog: *out = TOp::kLog; return true;
    case Op::kLog10: *out = TOp::kLog10; return true;
    case Op::kSqrt: *out = TOp::kSqrt; return true;
    case Op::kAbs: *out = TOp::kAbs; return true;
    case Op::kSign: *out = TOp::kSign; return true;
    case Op::kFloor: *out = TOp::kFloor; return true;
    case Op::kAtan2: *out = TOp::kAtan2; return true;
    case Op::kMin: *out = TOp::kMin; return true;
    case Op::kMax: *out = TOp::kMax; return true;
    case Op::kIf: *out = TOp::kIf; return true;
    case Op::kLt: *out = TOp::kLt; return true;
    case Op::kLe: *out = TOp::kLe; return true;
    case Op::kGt: *out = TOp::kGt; return true;
    case Op::kGe: *out = TOp::kGe; return true;
    case Op::kEq: *out = TOp::kEq; return true;
    case Op::kNe: *out = TOp::kNe; return true;
    case Op::kAnd: *out = TOp::kAnd; return true;
    case Op::kOr: *out = TOp::kOr; return true;
    case Op::kNot: *out = TOp::kNot; return true;
    case Op::kTable1D: *out = TOp::kTable1D; return true;
    case Op::kTable1DSlope: *out = TOp::kTable1DSlope; return true;
    case Op::kTable2D: *out = TOp::kTable2D; return true;
    case Op::kTable2DDu1: *out = TOp::kTable2DDu1; return true;
    case Op::kTable2DDu2: *out = TOp::kTable2DDu2; return true;
    default: return false;
  }
}

int Operands(const Instr& i, int out[3]) {
  switch (i.op) {
    case TOp::kIf:
      out[0] = i.a;
      out[1] = i.b;
      out[2] = i.c;
      return 3;
    case TOp::kCopy: case TOp::kNeg: case TOp::kSin: case TOp::kCos: case TOp::kTan: case TOp::kAsin:
    case TOp::kAcos: case TOp::kAtan: case TOp::kSinh: case TOp::kCosh: case TOp::kTanh: case TOp::kExp:
    case TOp::kLog: case TOp::kLog10: case TOp::kSqrt: case TOp::kAbs: case TOp::kSign: case TOp::kFloor:
    case TOp::kNot: case TOp::kTable1D: case TOp::kTable1DSlope:
      out[0] = i.a;
      return 1;
    default:
      out[0] = i.a;
      out[1] = i.b;
      return 2;
  }
}

namespace {

// One instruction's value (every operator; Run's loops inline the common ones).
inline double Eval(const Instr& i, const double* w, const sym::Context* tables) {
  const double a = w[i.a];
  double r;
  switch (i.op) {
    case TOp::kCopy: r = a; break;
    case TOp::kAdd: r = a + w[i.b]; break;
    case TOp::kSub: r = a - w[i.b]; break;
    case TOp::kMul: r = a * w[i.b]; break;
    case TOp::kDiv: r = a / w[i.b]; break;
    case TOp::kPow: {
      // The exponents of regularized roots and quadratic laws, without the general pow.
      const double b = w[i.b];
      if (b == 2.0) r = a * a;
      else if (b == 0.5) r = std::sqrt(a);
      else if (b == 0.25) r = std::sqrt(std::sqrt(a));
      else if (b == -0.25) r = 1.0 / std::sqrt(std::sqrt(a));
      else if (b == -0.5) r = 1.0 / std::sqrt(a);
      else if (b == 1.5) r = a * std::sqrt(a);
      else r = std::pow(a, b);
      break;
    }
    case TOp::kNeg: r = -a; break;
    case TOp::kSin: r = std::sin(a); break;
    case TOp::kCos: r = std::cos(a); break;
    case TOp::kTan: r = std::tan(a); break;
    case TOp::kAsin: r = std::asin(a); break;
    case TOp::kAcos: r = std::acos(a); break;
    case TOp::kAtan: r = std::atan(a); break;
    case TOp::kSinh: r = std::sinh(a); break;
    case TOp::kCosh: r = std::cosh(a); break;
    case TOp::kTanh: r = std::tanh(a); break;
    case TOp::kExp: r = std::exp(a); break;
    case TOp::kLog: r = std::log(a); break;
    case TOp::kLog10: r = std::log10(a); break;
    case TOp::kSqrt: r = std::sqrt(a); break;
    case TOp::kAbs: r = std::fabs(a); break;
    case TOp::kSign: r = a > 0 ? 1.0 : (a < 0 ? -1.0 : 0.0); break;
    case TOp::kFloor: r = std::floor(a); break;
    case TOp::kAtan2: r = std::atan2(a, w[i.b]); break;
    case TOp::kMin: r = std::fmin(a, w[i.b]); break;
    case TOp::kMax: r = std::fmax(a, w[i.b]); break;
    case TOp::kIf: r = a != 0.0 ? w[i.b] : w[i.c]; break;
    case TOp::kLt: r = a < w[i.b]; break;
    case TOp::kLe: r = a <= w[i.b]; break;
    case TOp::kGt: r = a > w[i.b]; break;
    case TOp::kGe: r = a >= w[i.b]; break;
    case TOp::kEq: r = a == w[i.b]; break;
    case TOp::kNe: r = a != w[i.b]; break;
    case TOp::kAnd: r = (a != 0.0) && (w[i.b] != 0.0); break;
    case TOp::kOr: r = (a != 0.0) || (w[i.b] != 0.0); break;
    case TOp::kNot: r = a == 0.0; break;
    case TOp::kTable1D: r = sym::Interp1(tables->GetTable1D(i.c), a); break;
    case TOp::kTable1DSlope: r = sym::Slope1(tables->GetTable1D(i.c), a); break;
    case TOp::kTable2D: r = sym::Interp2(tables->GetTable2D(i.c), a, w[i.b]); break;
    case TOp::kTable2DDu1: r = sym::Interp2Du1(tables->GetTable2D(i.c), a, w[i.b]); break;
    case TOp::kTable2DDu2: r = sym::Interp2Du2(tables->GetTable2D(i.c), a, w[i.b]); break;
    default: r = 0.0; break;
  }
  return r;
}

// Runs the instructions [i, e) with the value function f.
template <class F>
inline void Loop(const Instr* i, const Instr* e, double* w, F f) {
  for (; i != e; ++i) w[i->dst] = f(*i);
}

}  // namespace

void Tape::Push(const Instr& i) {
  const auto at = static_cast<uint32_t>(code_.size());
  code_.push_back(i);
  if (!spans_.empty() && spans_.back().op == i.op) ++spans_.back().end;
  else spans_.push_back({i.op, at, at + 1});
}

void Tape::Run(double* w) const {
  const Instr* code = code_.data();
  for (const Span& s : spans_) {
    const Instr* b = code + s.begin;
    const Instr* e = code + s.end;
    switch (s.op) {
      case TOp::kCopy: Loop(b, e, w, [w](const Instr& i) { return w[i.a]; }); break;
      case TOp::kAdd: Loop(b, e, w, [w](const Instr& i) { return w[i.a] + w[i.b]; }); break;
      case TOp::kSub: Loop(b, e, w, [w](const Instr& i) { return w[i.a] - w[i.b]; }); break;
      case TOp::kMul: Loop(b, e, w, [w](const Instr& i) { return w[i.a] * w[i.b]; }); break;
      case TOp::kDiv: Loop(b, e, w, [w](const Instr& i) { return w[i.a] / w[i.b]; }); break;
      case TOp::kNeg: Loop(b, e, w, [w](const Instr& i) { return -w[i.a]; }); break;
      case TOp::kAbs: Loop(b, e, w, [w](const Instr& i) { return std::fabs(w[i.a]); }); break;
      case TOp::kIf: Loop(b, e, w, [w](const Instr& i) { return w[i.a] != 0.0 ? w[i.b] : w[i.c]; }); break;
      default: Loop(b, e, w, [w, this](const Instr& i) { return Eval(i, w, tables_); }); break;
    }
  }
}

void Tape::Schedule() {
  const size_t n = code_.size();
  if (n < 2) return;
  int ops[3];
  int max_slot = 0;
  for (const Instr& i : code_) {
    max_slot = std::max(max_slot, i.dst);
    for (int k = Operands(i, ops); k-- > 0;) max_slot = std::max(max_slot, ops[k]);
  }
  std::vector<int32_t> writer(static_cast<size_t>(max_slot) + 1, -1);
  for (size_t j = 0; j < n; ++j) {
    int32_t& wj = writer[code_[j].dst];
    if (wj >= 0) return;  // a slot written twice: the order matters
    wj = static_cast<int32_t>(j);
  }
  // level[j]: 0 if nothing in j's block computes its operands, else one more than the deepest
  // instruction of the block that does.
  std::vector<int32_t> level(n, 0);
  std::vector<uint32_t> order(n);
  for (size_t b = 0; b < n; b += kScheduleBlock) {
    const size_t e = std::min(n, b + kScheduleBlock);
    for (size_t j = b; j < e; ++j) {
      int32_t lv = 0;
      for (int k = Operands(code_[j], ops); k-- > 0;) {
        const int32_t p = writer[ops[k]];
        if (p < 0) continue;
        if (static_cast<size_t>(p) >= j) return;  // read before or while it is written
        if (static_cast<size_t>(p) >= b) lv = std::max(lv, level[p] + 1);
      }
      level[j] = lv;
    }
    std::iota(order.begin() + b, order.begin() + e, static_cast<uint32_t>(b));
    std::stable_sort(order.begin() + b, order.begin() + e, [&](uint32_t x, uint32_t y) {
      return level[x] != level[y] ? level[x] < level[y] : code_[x].op < code_[y].op;
    });
  }
  std::vector<Instr> old;
  old.swap(code_);
  spans_.clear();
  code_.reserve(n);
  for (uint32_t j : order) Push(old[j]);
}

void Tape::RunTangents(const double* w, double* dw, int k) const {
  // Values in w are final (a value run came first); only tangents are written.
  for (const Instr& i : code_) {
    const double a = w[i.a];
    const double* da = dw + static_cast<ptrdiff_t>(i.a) * k;
    const double* db = dw + static_cast<ptrdiff_t>(i.b) * k;
    double* d = dw + static_cast<ptrdiff_t>(i.dst) * k;
    // d = fa * da + fb * db, the chain rule with the local partials fa, fb.
    double fa = 0.0, fb = 0.0;
    bool binary = false;
    switch (i.op) {
      case TOp::kCopy: fa = 1.0; break;
      case TOp::kAdd: fa = 1.0; fb = 1.0; binary = true; break;
      case TOp::kSub: fa = 1.0; fb = -1.0; binary = true; break;
      case TOp::kMul: fa = w[i.b]; fb = a; binary = true; break;
      case TOp::kDiv: {
        const double b = w[i.b];
        fa = 1.0 / b;
        fb = -a / (b * b);
        binary = true;
        break;
      }
      case TOp::kPow: {
        const double b = w[i.b], r = w[i.dst];
        fa = a != 0.0 && std::isfinite(r) ? b * r / a : b * std::pow(a, b - 1.0);
        // A constant exponent (the usual case) has no tangent: no log needed.
        bool constant_exponent = true;
        for (int j = 0; j < k && constant_exponent; ++j) constant_exponent = db[j] == 0.0;
        if (constant_exponent) break;
        fb = a > 0.0 ? r * std::log(a) : 0.0;
        binary = true;
        break;
      }
      case TOp::kNeg: fa = -1.0; break;
      case TOp::kSin: fa = std::cos(a); break;
      case TOp::kCos: fa = -std::sin(a); break;
      case TOp::kTan: {
        const double c = std::cos(a);
        fa = 1.0 / (c * c);
        break;
      }
      case TOp::kAsin: fa = 1.0 / std::sqrt(1.0 - a * a); break;
      case TOp::kAcos: fa = -1.0 / std::sqrt(1.0 - a * a); break;
      case TOp::kAtan: fa = 1.0 / (1.0 + a * a); break;
      case TOp::kSinh: fa = std::cosh(a); break;
      case TOp::kCosh: fa = std::sinh(a); break;
      case TOp::kTanh: fa = 1.0 - w[i.dst] * w[i.dst]; break;
      case TOp::kExp: fa = w[i.dst]; break;
      case TOp::kLog: fa = 1.0 / a; break;
      case TOp::kLog10: fa = 1.0 / (a * std::log(10.0)); break;
      case TOp::kSqrt: fa = w[i.dst] > 0.0 ? 0.5 / w[i.dst] : 0.0; break;
      case TOp::kAbs: fa = a > 0 ? 1.0 : (a < 0 ? -1.0 : 0.0); break;
      case TOp::kAtan2: {
        const double b = w[i.b];
        const double q = a * a + b * b;
        fa = b / q;
        fb = -a / q;
        binary = true;
        break;
      }
      case TOp::kMin:
        if (a < w[i.b]) fa = 1.0; else fb = 1.0;
        binary = true;
        break;
      case TOp::kMax:
        if (a > w[i.b]) fa = 1.0; else fb = 1.0;
        binary = true;
        break;
      case TOp::kIf: {
        const double* src = dw + static_cast<ptrdiff_t>(a != 0.0 ? i.b : i.c) * k;
        for (int j = 0; j < k; ++j) d[j] = src[j];
        continue;
      }
      case TOp::kTable1D: fa = sym::Slope1(tables_->GetTable1D(i.c), a); break;
      case TOp::kTable2D:
        fa = sym::Interp2Du1(tables_->GetTable2D(i.c), a, w[i.b]);
        fb = sym::Interp2Du2(tables_->GetTable2D(i.c), a, w[i.b]);
        binary = true;
        break;
      default:  // sign, floor, relations, logic, slopes: piecewise constant
        for (int j = 0; j < k; ++j) d[j] = 0.0;
        continue;
    }
    if (binary) {
      for (int j = 0; j < k; ++j) d[j] = fa * da[j] + fb * db[j];
    } else {
      for (int j = 0; j < k; ++j) d[j] = fa * da[j];
    }
  }
}

}  // namespace netdae::compile
