// solver/batch/design.cc: case generation for each design, xoshiro256** and the normal quantile.
#include "solver/batch/design.h"

#include <cmath>
#include <set>

#include "core/base/error.h"

namespace netdae::batch {

// ---- random numbers -----------------------------------------------------------------------------

namespace {

uint64_t SplitMix64(uint64_t& x) {
  uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

uint64_t Rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

}  // namespace

Xoshiro256::Xoshiro256(uint64_t seed) {
  uint64_t x = seed;
  for (uint64_t& s : s_) s = SplitMix64(x);
}

uint64_t Xoshiro256::Next() {
  const uint64_t result = Rotl(s_[1] * 5, 7) * 9;
  const uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = Rotl(s_[3], 45);
  return result;
}

double Xoshiro256::Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }

uint64_t Xoshiro256::Below(uint64_t n) {
  NETDAE_CHECK(n > 0);
  // Reject the top sliver that would make some residues more likely.
  const uint64_t limit = UINT64_MAX - UINT64_MAX % n;
  uint64_t x;
  do {
    x = Next();
  } while (x >= limit);
  return x % n;
}

double NormalQuantile(double p) {
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,  -2.759285104469687e+02,
                                 1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                                 6.680131188771972e+01, -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                                 -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                                 3.754408661907416e+00};
  static constexpr double kLow = 0.02425;
  if (!(p > 0.0)) return -INFINITY;
  if (!(p < 1.0)) return INFINITY;
  auto tail = [&](double q) {
    return (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
           ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  };
  if (p < kLow) return tail(std::sqrt(-2.0 * std::log(p)));
  if (p > 1.0 - kLow) return -tail(std::sqrt(-2.0 * std::log(1.0 - p)));
  const double q = p - 0.5, r = q * q;
  return (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
         (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
}

// ---- designs ------------------------------------------------------------------------------------

namespace {

// Generated cases are numbered c0001, c0002, ... wide enough that text order is case order.
std::string CaseId(size_t index, size_t total) {
  std::string n = std::to_string(index + 1);
  const size_t width = std::max<size_t>(4, std::to_string(total).size());
  return "c" + std::string(width > n.size() ? width - n.size() : 0, '0') + n;
}

// A sampled number as a level: SI as is, or "number unit" for the loader to convert.
SetValue SampledValue(const Factor& f, double v) {
  SetValue s;
  s.where = f.where;
  if (f.unit.empty()) {
    s.kind = SetValue::Kind::kNumber;
    s.number = v;
    s.text = s.display = FormatNumber(v);
  } else {
    s.kind = SetValue::Kind::kString;
    s.text = s.display = FormatNumber(v) + " " + f.unit;
  }
  return s;
}

std::vector<Case> FullFactorial(const Study& study) {
  std::vector<Case> out;
  if (study.factors.empty()) return out;
  size_t total = 1;
  for (const Factor& f : study.factors) {
    total *= f.levels.size();
    if (total > 10'000'000) throw Error("the full factorial design has more than 10000000 cases", study.design.where);
  }
  // The first factor varies slowest, like nested loops in the order the factors are written.
  std::vector<size_t> digit(study.factors.size(), 0);
  for (size_t k = 0; k < total; ++k) {
    Case c;
    for (size_t j = 0; j < study.factors.size(); ++j)
      c.sets.emplace_back(study.factors[j].path, study.factors[j].levels[digit[j]]);
    out.push_back(std::move(c));
    for (size_t j = study.factors.size(); j-- > 0;) {
      if (++digit[j] < study.factors[j].levels.size()) break;
      digit[j] = 0;
    }
  }
  return out;
}

std::vector<Case> OneAtATime(const Study& study) {
  std::vector<Case> out;
  if (study.factors.empty()) return out;
  Case baseline;
  for (const Factor& f : study.factors) {
    if (f.baseline) baseline.sets.emplace_back(f.path, *f.baseline);
  }
  out.push_back(std::move(baseline));
  for (size_t j = 0; j < study.factors.size(); ++j) {
    const Factor& f = study.factors[j];
    for (const SetValue& level : f.levels) {
      if (f.baseline && f.baseline->text == level.text) continue;  // that is the baseline case
      Case c;
      // Factor order in every case's sets, so that summaries read the same for every case.
      for (size_t k = 0; k < study.factors.size(); ++k) {
        if (k == j) {
          c.sets.emplace_back(f.path, level);
        } else if (study.factors[k].baseline) {
          c.sets.emplace_back(study.factors[k].path, *study.factors[k].baseline);
        }
      }
      out.push_back(std::move(c));
    }
  }
  return out;
}

std::vector<Case> LatinHypercube(const Study& study) {
  const size_t n = static_cast<size_t>(study.design.samples);
  std::vector<Case> out(n);
  Xoshiro256 rng(study.design.seed);
  for (const Factor& f : study.factors) {
    // One stratum of [0, 1) per sample, in a random order, and a random point inside each.
    std::vector<size_t> perm(n);
    for (size_t i = 0; i < n; ++i) perm[i] = i;
    for (size_t i = n; i > 1; --i) std::swap(perm[i - 1], perm[rng.Below(i)]);
    for (size_t i = 0; i < n; ++i) {
      // Strictly inside (0, 1): the quantile of a normal is finite.
      const double u = (static_cast<double>(perm[i]) + (rng.Uniform() + 0x1.0p-54)) / static_cast<double>(n);
      SetValue v;
      switch (f.distribution) {
        case Distribution::kNone: {
          size_t k = static_cast<size_t>(u * static_cast<double>(f.levels.size()));
          if (k >= f.levels.size()) k = f.levels.size() - 1;
          v = f.levels[k];
          break;
        }
        case Distribution::kUniform:
          v = SampledValue(f, f.a + u * (f.b - f.a));
          break;
        case Distribution::kLogUniform:
          v = SampledValue(f, std::exp(std::log(f.a) + u * (std::log(f.b) - std::log(f.a))));
          break;
        case Distribution::kNormal:
          v = SampledValue(f, f.a + f.b * NormalQuantile(u));
          break;
        case Distribution::kLogNormal:
          v = SampledValue(f, std::exp(f.a + f.b * NormalQuantile(u)));
          break;
      }
      out[i].sets.emplace_back(f.path, std::move(v));
    }
  }
  return out;
}

}  // namespace

std::vector<Case> GenerateCases(const Study& study) {
  std::vector<Case> cases;
  switch (study.design.type) {
    case DesignType::kFullFactorial:
      cases = FullFactorial(study);
      break;
    case DesignType::kOneAtATime:
      cases = OneAtATime(study);
      break;
    case DesignType::kLatinHypercube:
      cases = LatinHypercube(study);
      break;
    case DesignType::kCasesOnly:
      break;
  }
  const size_t generated = cases.size();
  for (const CaseDef& d : study.cases) cases.push_back(Case{d.id, d.sets, d.experiment});
  std::set<std::string> seen;
  for (size_t i = 0; i < cases.size(); ++i) {
    if (cases[i].id.empty()) cases[i].id = CaseId(i, cases.size());
  }
  for (size_t i = 0; i < cases.size(); ++i) {
    if (seen.insert(cases[i].id).second) continue;
    const Location where = i >= generated ? study.cases[i - generated].where : study.design.where;
    throw Error("two cases have the id '" + cases[i].id + "' (generated cases are numbered c0001, c0002, ...)", where);
  }
  return cases;
}

}  // namespace netdae::batch
