// solver/batch/runner.h: runs a study's cases on worker threads into a run directory: the base
// model sorted and compiled once and shared, structural variants rebuilt once each, one result
// file and one summary row per case written atomically, resume and shards.
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "core/netlist/loader.h"
#include "core/units/units.h"
#include "solver/batch/design.h"
#include "solver/batch/study.h"
#include "solver/run/simulator.h"
#include "solver/structure/schedule.h"

namespace netdae::batch {

/// A netlist loaded and sorted, with its experiment as run options.
struct SortedModel {
  netlist::LoadedModel loaded;
  structure::Schedule schedule;
  run::RunOptions options;
};

/// Loads the study's base netlist with `--set` overrides and sorts it. Called from several worker
/// threads at once (each call builds its own model), so it must hold no shared mutable state.
using ModelLoader = std::function<SortedModel(const std::vector<std::pair<std::string, std::string>>& sets)>;

/// How far a run has got (for a progress display).
struct BatchProgress {
  size_t total = 0;  // cases this run executes (not those a resume skips)
  size_t done = 0;   // finished, failed ones included
  size_t failed = 0;
  size_t running = 0;
  double elapsed = 0;  // s
  double eta = -1;     // s left, or -1 while unknown
};

struct BatchOptions {
  std::string out_dir;
  int jobs = 0;  // worker threads; 0: the hardware's
  bool resume = false;
  int shard = 1, shards = 1;  // run the shard-th (1-based) of `shards` slices: cases i with i % shards == shard - 1
  /// Load, sort and compile every case from the netlist with all its values as --set overrides
  /// instead of sharing compiled models (to check the reuse, and to measure what it saves).
  bool rebuild_each = false;
  /// Called from the calling thread about five times a second, and once at the end.
  std::function<void(const BatchProgress&)> progress;
};

/// A case that failed, as its summary row says.
struct CaseFailure {
  std::string id;
  std::string status;   // parameter_error, build_error, sim_error, metric_error
  std::string message;  // first line
};

struct BatchReport {
  size_t cases = 0;                    // in the study
  size_t selected = 0;                 // in this shard
  size_t skipped = 0;                  // found done by --resume
  size_t ran = 0, ok = 0, failed = 0;  // this run
  size_t failed_in_summary = 0;        // failed rows in the summary written (skipped cases too)
  size_t shared = 0, rebuilt = 0;      // this run's cases on the shared model / on a rebuilt one
  size_t structures = 0;               // distinct rebuilt structures this run built
  std::vector<CaseFailure> failures;   // this run's, in case order
  std::string summary_path;
  double base_build_seconds = 0;  // load, sort and compile of the base netlist
};

/// Runs `study` into options.out_dir (docs/batch.md). Throws netdae::Error for a study that does
/// not fit its model (an unknown factor path or metric variable, at its JSON Pointer), for a base
/// netlist that does not load, for a directory that holds another study, and for finished cases
/// found there without `resume`; std::runtime_error when a file cannot be written. A case that
/// fails is recorded in its row and does not stop the others.
BatchReport RunStudy(const Study& study, const ModelLoader& loader, const units::UnitSystem& units,
                     const BatchOptions& options);

}  // namespace netdae::batch
