// solver/batch/summary.h: a batch run directory on disk: atomic files, the manifest that ties a
// directory to one study, per-case summary rows, summary.csv assembly, and merging shards.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/base/error.h"

namespace netdae::batch {

/// Cases of a study that no directory given to MergeRuns has a result for.
class IncompleteRun : public Error {
 public:
  using Error::Error;
};

/// Writes `content` to `path` through a temporary file in the same directory, flushed to disk and
/// then renamed over `path`, so that a reader (or a resumed run after a crash) sees all of it or
/// none. Throws std::runtime_error on an I/O failure.
void WriteFileAtomic(const std::string& path, const std::string& content);

/// Moves a finished temporary file to `path` the same way (fsync, rename, fsync the directory).
void CommitFile(const std::string& temp, const std::string& path);

/// The temporary name WriteFileAtomic uses for `path`: ".NAME.tmpPID" next to it. Files named so
/// are left behind only by a killed run; a resumed run removes those of its cases.
std::string TempPathFor(const std::string& path);

/// One CSV field, quoted when it holds a comma, a quote or a line break (RFC 4180).
std::string CsvField(const std::string& text);

/// Splits one CSV line (RFC 4180 quoting, no embedded line breaks) into fields.
std::vector<std::string> SplitCsvLine(const std::string& line);

/// What ties a run directory to one study: its fingerprint, the summary header and the case ids.
struct Manifest {
  std::string fingerprint;  // 16 hex digits over the study text and the base netlist text
  std::string header;       // summary.csv's first line
  std::vector<std::string> case_ids;
  /// The file's text ("netdae batch manifest 1" ...).
  std::string Text() const;
  /// Parses a manifest file's text; nullopt when it is not one.
  static std::optional<Manifest> Parse(const std::string& text);
};

/// 64-bit FNV-1a of `text`, as 16 hex digits.
std::string Fingerprint(const std::string& text);

/// Where things live in a run directory.
std::string ManifestPath(const std::string& dir);
std::string CasesDir(const std::string& dir);
std::string RowPath(const std::string& dir, const std::string& id);
std::string SummaryPath(const std::string& dir);
/// "DIR/summary-K-of-N.csv": the summary of one shard.
std::string ShardSummaryPath(const std::string& dir, int shard, int shards);

/// The summary row of case `id` from its row file in `dir` (without the line break); empty if none.
std::string FindRow(const std::string& dir, const std::string& id);

/// Result of MergeRuns.
struct MergeReport {
  size_t cases = 0;
  size_t failed = 0;  // rows whose status is not "ok"
  std::string summary_path;
};

/// Joins the rows of run directories `dirs` (shards of one study, or one shared directory) into
/// OUT/summary.csv, in case order; `out_dir` empty means the first of `dirs`. A case's row comes
/// from its row file, else from a summary*.csv line (a shard copied without its cases/ directory). Throws netdae::Error
/// when a directory is no run directory or the directories hold different studies, and
/// IncompleteRun when cases are missing.
MergeReport MergeRuns(const std::vector<std::string>& dirs, const std::string& out_dir);

/// How many of `rows` (summary lines under `header`) have a "status" other than "ok".
size_t CountFailures(const std::string& header, const std::vector<std::string>& rows);

}  // namespace netdae::batch
