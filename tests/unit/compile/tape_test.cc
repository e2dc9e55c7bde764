// tests/unit/compile/tape_test.cc: Tape::Schedule reorders an instruction list into dependency
// levels grouped by operator (fewer dispatches) without changing any value, and leaves alone the
// tapes whose order matters (a slot written twice, a slot read before it is written).
#include "solver/compile/tape.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace netdae::compile {
namespace {

constexpr int kInputs = 12;

// A random single-assignment tape over kInputs input slots: each instruction reads earlier
// slots and writes a fresh one.
Tape RandomTape(int n, unsigned seed) {
  std::mt19937 rng(seed);
  const TOp ops[] = {TOp::kAdd, TOp::kSub, TOp::kMul, TOp::kDiv, TOp::kSin, TOp::kAbs,
                     TOp::kIf,  TOp::kLt,  TOp::kPow, TOp::kNeg, TOp::kCopy, TOp::kMax};
  Tape t;
  for (int k = 0; k < n; ++k) {
    const int avail = kInputs + k;
    std::uniform_int_distribution<int> pick(0, avail - 1);
    const TOp op = ops[rng() % (sizeof(ops) / sizeof(ops[0]))];
    t.Push({op, avail, pick(rng), pick(rng), pick(rng)});
  }
  return t;
}

std::vector<double> RunOn(const Tape& t, int slots) {
  std::vector<double> w(slots, 0.0);
  for (int i = 0; i < kInputs; ++i) w[i] = 0.3 + 0.17 * i - (i % 3) * 0.9;
  t.Run(w.data());
  return w;
}

TEST(Tape, ScheduleKeepsEveryValueAndOrdersByDependency) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const int n = 3000;  // three schedule blocks
    const Tape original = RandomTape(n, seed);
    Tape scheduled = original;
    scheduled.Schedule();
    ASSERT_EQ(scheduled.size(), original.size());
    EXPECT_LT(scheduled.NumSpans(), original.NumSpans() / 3) << "seed " << seed;
    // Every operand is an input or written by an earlier instruction.
    std::vector<char> written(kInputs + n, 0);
    for (int i = 0; i < kInputs; ++i) written[i] = 1;
    int ops[3];
    for (const Instr& i : scheduled.code()) {
      for (int k = Operands(i, ops); k-- > 0;) ASSERT_TRUE(written[ops[k]]) << "slot " << ops[k];
      written[i.dst] = 1;
    }
    const std::vector<double> a = RunOn(original, kInputs + n), b = RunOn(scheduled, kInputs + n);
    for (int s = 0; s < kInputs + n; ++s) {
      if (std::isnan(a[s])) EXPECT_TRUE(std::isnan(b[s])) << "slot " << s;
      else EXPECT_EQ(a[s], b[s]) << "slot " << s;  // same operations on the same operands: bitwise
    }
  }
}

TEST(Tape, IndependentChainsBecomeOneSpanPerLevelAndOperator) {
  // 100 copies of (x*y) - z, interleaved by copy: 200 spans before, 2 after.
  Tape t;
  for (int k = 0; k < 100; ++k) {
    t.Push({TOp::kMul, kInputs + 2 * k, k % kInputs, (k + 1) % kInputs, 0});
    t.Push({TOp::kSub, kInputs + 2 * k + 1, kInputs + 2 * k, (k + 2) % kInputs, 0});
  }
  EXPECT_EQ(t.NumSpans(), 200u);
  Tape s = t;
  s.Schedule();
  EXPECT_EQ(s.NumSpans(), 2u);
  EXPECT_EQ(RunOn(s, kInputs + 200), RunOn(t, kInputs + 200));
}

TEST(Tape, KeepsTheOrderOfATapeThatWritesASlotTwice) {
  Tape t;
  t.Push({TOp::kAdd, 20, 0, 1, 0});
  t.Push({TOp::kMul, 21, 20, 2, 0});  // reads the first value of slot 20
  t.Push({TOp::kSub, 20, 3, 4, 0});   // writes slot 20 again
  t.Push({TOp::kMul, 22, 5, 6, 0});
  Tape s = t;
  s.Schedule();
  ASSERT_EQ(s.size(), t.size());
  for (size_t k = 0; k < t.size(); ++k) EXPECT_EQ(s.code()[k].dst, t.code()[k].dst) << k;
  EXPECT_EQ(RunOn(s, 23), RunOn(t, 23));
}

TEST(Tape, KeepsTheOrderOfATapeThatReadsASlotBeforeWritingIt) {
  Tape t;
  t.Push({TOp::kMul, 21, 20, 2, 0});  // slot 20 holds last evaluation's value here
  t.Push({TOp::kAdd, 22, 0, 1, 0});
  t.Push({TOp::kSub, 20, 3, 4, 0});
  Tape s = t;
  s.Schedule();
  for (size_t k = 0; k < t.size(); ++k) EXPECT_EQ(s.code()[k].dst, t.code()[k].dst) << k;
}

}  // namespace
}  // namespace netdae::compile
