// solver/batch/study.h: a batch study file (docs/batch.md) read into plain structs: the base
// netlist, factors, design, explicit cases, experiment overrides, metrics, every value located.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/base/error.h"
#include "core/units/units.h"
#include "solver/batch/metrics.h"

namespace netdae::batch {

/// The study format version this reader understands ("netdae_study": 1).
inline constexpr int kStudyFormatVersion = 1;

/// A value a factor level or an explicit case gives a parameter path, kept as the text a
/// `--set PATH=TEXT` would carry so that a rebuilt case reads it exactly as the loader does.
struct SetValue {
  enum class Kind { kNumber, kString, kOther };
  Kind kind = Kind::kNumber;
  std::string text;     // for --set: "0.74", "3 kg*m^2", "true", "[[0,1],[1,2]]"
  std::string display;  // for the summary when no SI number is known: the string's contents, or compact JSON
  double number = 0.0;  // kNumber: the value (SI)
  Location where;       // where the study wrote it (for a range or a sample: the factor)
};

/// A sampling distribution of a factor (Latin hypercube designs only).
enum class Distribution { kNone, kUniform, kLogUniform, kNormal, kLogNormal };

/// A factor: a parameter path (as for --set) and its levels or distribution.
struct Factor {
  std::string path;
  std::vector<SetValue> levels;  // "values", or the points of a "range" (empty for a distribution)
  Distribution distribution = Distribution::kNone;
  double a = 0.0, b = 0.0;           // uniform/loguniform: min, max; normal: mean, sd; lognormal: mu, sigma (of ln x)
  std::string unit;                  // unit of numbers made from a range or a distribution; empty: SI
  std::optional<SetValue> baseline;  // one-at-a-time designs; absent: the netlist's own value
  Location where;
};

/// Experiment settings a study or a case overrides (SI). Unset fields keep the netlist's.
struct ExperimentOverride {
  std::optional<double> start, stop, interval, rtol, atol, max_step;
  std::optional<std::vector<double>> times;
  Location where;
  bool Empty() const { return !start && !stop && !interval && !rtol && !atol && !max_step && !times; }
};

/// A case written out in "cases".
struct CaseDef {
  std::string id;  // empty: numbered like the generated cases
  std::string description;
  std::vector<std::pair<std::string, SetValue>> sets;  // path -> value, in file order
  ExperimentOverride experiment;
  Location where;
};

enum class DesignType { kFullFactorial, kOneAtATime, kLatinHypercube, kCasesOnly };

struct Design {
  DesignType type = DesignType::kFullFactorial;
  int samples = 0;    // Latin hypercube
  uint64_t seed = 0;  // Latin hypercube
  Location where;
};

/// A metric: an expression over the recorded results, over a time window.
struct MetricDef {
  std::string name;
  std::string description;
  std::string unit;  // a label for the summary header only
  MetricExpr expr;
  std::optional<double> from, to;  // window [s]; absent: the whole run
  Location where;                  // the metric's expression
};

enum class ResultFormat { kCsv, kHdf5, kNone };

/// One study file.
struct Study {
  std::string path;  // the study file as given
  std::string name;
  std::string description;
  std::string model;  // the base netlist, resolved relative to the study file
  Location model_where;
  std::vector<Factor> factors;
  Design design;
  std::vector<CaseDef> cases;
  ExperimentOverride experiment;  // for every case
  std::vector<MetricDef> metrics;
  ResultFormat results = ResultFormat::kCsv;
  std::string text;  // the study file's text (part of the run directory's fingerprint)
};

/// Reads a study file. Throws netdae::Error located by file, JSON Pointer and line:column for every
/// mistake the file alone shows (paths and metric names are checked against the model later).
Study ReadStudy(const std::string& path, const units::UnitSystem& units);

/// ReadStudy on text in memory; `path` names it in messages and anchors the relative model path.
Study ReadStudyText(const std::string& text, const std::string& path, const units::UnitSystem& units);

/// Shortest text that reads back as `v` ("0.1", "1e-07", "nan").
std::string FormatNumber(double v);

}  // namespace netdae::batch
