// solver/batch/design.h: a study's case list (full factorial, one-at-a-time, Latin hypercube,
// explicit cases) and the small portable random number generator the sampling designs use.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "solver/batch/study.h"

namespace netdae::batch {

/// One case of a study: what it sets, on top of the base netlist, and its experiment overrides.
struct Case {
  std::string id;                                      // "c0001", or the id a written case gives
  std::vector<std::pair<std::string, SetValue>> sets;  // path -> value, in factor order
  ExperimentOverride experiment;                       // the case's own (over the study's)
};

/// The cases of `study` in their fixed order: the design's cases, then the written "cases".
/// Deterministic on every platform (see Xoshiro256). Throws netdae::Error for two cases with one id.
std::vector<Case> GenerateCases(const Study& study);

/// xoshiro256** seeded by splitmix64 (Blackman and Vigna): the same stream on every platform and
/// standard library, which std::mt19937 with std:: distributions does not promise.
class Xoshiro256 {
 public:
  explicit Xoshiro256(uint64_t seed);
  uint64_t Next();
  /// Uniform on [0, 1) with 53 random bits.
  double Uniform();
  /// Uniform integer in [0, n), without modulo bias (n > 0).
  uint64_t Below(uint64_t n);

 private:
  uint64_t s_[4];
};

/// The standard normal quantile (Acklam's rational approximation, relative error < 1.2e-9), built
/// from + - * / sqrt log only so that it gives the same bits wherever those are correctly rounded.
double NormalQuantile(double p);

}  // namespace netdae::batch
