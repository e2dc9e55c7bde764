// solver/results/writers.h: result files. CSV streams rows as they come (a time column, one
// column per output, units in the header); HDF5 writes a dataset per variable with the model's
// name, parameters and solver statistics as attributes. The file type follows the extension.
#pragma once

#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "solver/run/simulator.h"

namespace netdae::results {

/// Metadata stored with a result (HDF5 attributes; a CSV keeps only completeness).
struct RunInfo {
  std::string model_name;
  std::vector<std::pair<std::string, double>> parameters;
  std::map<std::string, double> stats;  // steps, residual evaluations, ...
};

/// Streams CSV. A run that fails part-way ends the file with a line "# incomplete: <reason>".
class CsvWriter final : public run::ResultSink {
 public:
  /// Opens `path` for writing; throws netdae::Error if it cannot.
  explicit CsvWriter(const std::string& path);
  ~CsvWriter() override;
  void Begin(const std::vector<compile::OutputSpec>& outputs) override;
  void Row(double t, const std::vector<double>& values) override;
  void End(bool complete, const std::string& message) override;

 private:
  std::string path_;
  std::FILE* f_ = nullptr;
};

/// Collects the run, then writes HDF5 at End: /time, one dataset per output named by its path
/// (with a "unit" attribute), and root attributes model, complete, message, parameters, stats.
class Hdf5Writer final : public run::ResultSink {
 public:
  Hdf5Writer(const std::string& path, RunInfo info);
  void Begin(const std::vector<compile::OutputSpec>& outputs) override;
  void Row(double t, const std::vector<double>& values) override;
  void End(bool complete, const std::string& message) override;
  /// Statistics known only after the run (added before End).
  void SetStats(std::map<std::string, double> stats) { info_.stats = std::move(stats); }

 private:
  std::string path_;
  RunInfo info_;
  std::vector<compile::OutputSpec> outputs_;
  std::vector<double> times_;
  std::vector<std::vector<double>> columns_;
};

/// A writer for `path` chosen by its extension (.csv, .h5/.hdf5); throws netdae::Error otherwise.
std::unique_ptr<run::ResultSink> OpenWriter(const std::string& path, const RunInfo& info);

}  // namespace netdae::results
