// tools/netdae/batch.cc: `netdae batch STUDY.json -o DIR [-j N] [--resume] [--shard K/N]` and
// `netdae batch --merge DIR... [-o OUT]`: runs a study (docs/batch.md) with a progress bar.
#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <mutex>

#include "solver/batch/runner.h"
#include "solver/batch/study.h"
#include "solver/batch/summary.h"
#include "tools/netdae/commands.h"
#include "tools/netdae/session.h"

namespace netdae::cli {

CLI::App* AddBatch(CLI::App& app, BatchArgs& args) {
  CLI::App* c = app.add_subcommand("batch", "Run a study: many cases of one netlist, in parallel (docs/batch.md).");
  c->add_option("inputs", args.inputs, "the study (.json); with --merge, the run directories")->required();
  c->add_option("-o,--output", args.output, "run directory (with --merge: where summary.csv goes)");
  c->add_option("-j,--jobs", args.jobs, "worker threads (default: the hardware's)")->check(CLI::NonNegativeNumber);
  c->add_flag("--resume", args.resume, "continue an interrupted run in DIR, skipping the finished cases");
  c->add_option("--shard", args.shard, "run only the K-th of N slices of the cases (K = 1..N), e.g. 3/8");
  c->add_flag("--merge", args.merge, "join the summaries of run directories (shards) into one summary.csv");
  c->add_flag("--strict", args.strict, "exit with status 1 when a case failed");
  c->add_flag("--rebuild-each", args.rebuild_each,
              "load, sort and compile every case from the netlist (slower; to check that sharing is exact)");
  c->add_flag("-q,--quiet", args.quiet, "no progress bar and no summary line");
  c->footer(
      "Examples:\n"
      "  netdae batch study.json -o runs/study -j 8\n"
      "  netdae batch study.json -o runs/study --resume\n"
      "  netdae batch study.json -o runs/study --shard 3/8   (then: netdae batch --merge runs/study)\n"
      "Exit status: 0 the study ran (failed cases are listed in the summary and on standard error),\n"
      "1 a case failed with --strict, a file could not be written, or --merge found cases missing,\n"
      "2 a bad study file, netlist, directory or usage.");
  return c;
}

namespace {

std::string Clock(double s) {
  const long t = static_cast<long>(s + 0.5);
  char buf[32];
  if (t >= 3600) {
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%ld:%02ld", t / 60, t % 60);
  }
  return buf;
}

// The progress bar: redrawn in place on a terminal, never written anywhere else.
class ProgressBar {
 public:
  explicit ProgressBar(bool enabled) : enabled_(enabled && isatty(2)) {}
  void Update(const batch::BatchProgress& p) {
    if (!enabled_ || p.total == 0) return;
    constexpr int kWidth = 24;
    const int filled = static_cast<int>(kWidth * double(p.done) / double(p.total));
    std::string bar(filled, '#');
    bar += std::string(kWidth - filled, '.');
    std::fprintf(stderr, "\r[%s] %zu/%zu done, %zu failed, %zu running, ETA %s   ", bar.c_str(), p.done, p.total,
                 p.failed, p.running, p.eta < 0 ? "?" : Clock(p.eta).c_str());
    std::fflush(stderr);
    shown_ = true;
  }
  void Clear() {
    if (shown_) std::fprintf(stderr, "\r%90s\r", "");
    shown_ = false;
  }

 private:
  bool enabled_;
  bool shown_ = false;
};

bool ParseShard(const std::string& s, int& k, int& n) {
  const auto slash = s.find('/');
  if (slash == std::string::npos) return false;
  try {
    size_t a = 0, b = 0;
    k = std::stoi(s.substr(0, slash), &a);
    n = std::stoi(s.substr(slash + 1), &b);
    return a == slash && b == s.size() - slash - 1 && n >= 1 && k >= 1 && k <= n;
  } catch (const std::exception&) {
    return false;
  }
}

int Merge(const BatchArgs& args) {
  batch::MergeReport r;
  try {
    r = batch::MergeRuns(args.inputs, args.output);
  } catch (const batch::IncompleteRun& e) {
    PrintError(e.what());
    return kExitSimFailure;
  }
  if (!args.quiet) {
    std::cerr << "netdae: merged " << r.cases << " cases (" << r.failed << " failed) into " << r.summary_path << "\n";
  }
  return kExitOk;
}

}  // namespace

int RunBatch(const BatchArgs& args) {
  if (args.merge) {
    if (args.resume || !args.shard.empty()) throw Error("--merge takes run directories only (no --resume or --shard)");
    return Merge(args);
  }
  if (args.inputs.size() != 1) throw Error("batch runs one study file (give several directories only with --merge)");
  if (args.output.empty()) throw Error("batch needs -o DIR, the run directory");
  batch::BatchOptions o;
  o.out_dir = args.output;
  o.jobs = args.jobs;
  o.resume = args.resume;
  o.rebuild_each = args.rebuild_each;
  if (!args.shard.empty() && !ParseShard(args.shard, o.shard, o.shards))
    throw Error("--shard expects K/N with 1 <= K <= N, got '" + args.shard + "'");

  const Library lib = Library::Load();
  const batch::Study study = batch::ReadStudy(args.inputs[0], *lib.units);
  std::once_flag warned;
  const batch::ModelLoader loader = [&](const std::vector<std::pair<std::string, std::string>>& sets) {
    netlist::LoadOptions lo;
    lo.sets = sets;
    Session s = OpenSession(lib, study.model, lo, /*compile=*/false);
    if (sets.empty()) std::call_once(warned, [&] { PrintWarnings(s.loaded.warnings); });
    batch::SortedModel m;
    m.options = RunOptionsOf(s.loaded.experiment);
    m.loaded = std::move(s.loaded);
    m.schedule = std::move(s.schedule);
    return m;
  };
  ProgressBar bar(!args.quiet);
  o.progress = [&bar](const batch::BatchProgress& p) { bar.Update(p); };
  batch::BatchReport r;
  try {
    r = batch::RunStudy(study, loader, *lib.units, o);
  } catch (const Error&) {
    bar.Clear();
    throw;  // a bad study, netlist or directory: status 2
  } catch (const std::exception& e) {
    bar.Clear();
    PrintError(e.what());
    return kExitSimFailure;
  }
  bar.Clear();
  constexpr size_t kListed = 20;
  for (size_t i = 0; i < r.failures.size() && i < kListed; ++i) {
    const auto& f = r.failures[i];
    std::cerr << "netdae: case " << f.id << " failed (" << f.status
              << "): " << f.message.substr(0, f.message.find('\n')) << "\n";
  }
  if (r.failures.size() > kListed) std::cerr << "netdae: ... and " << r.failures.size() - kListed << " more\n";
  if (!args.quiet) {
    std::cerr << "netdae: " << r.selected << " cases";
    if (o.shards > 1) std::cerr << " in shard " << o.shard << "/" << o.shards << " (of " << r.cases << ")";
    std::cerr << ": " << r.ran << " run";
    if (r.skipped) std::cerr << ", " << r.skipped << " already done";
    std::cerr << "; " << r.failed_in_summary << " failed; summary in " << r.summary_path << "\n";
  }
  return args.strict && r.failed_in_summary > 0 ? kExitSimFailure : kExitOk;
}

}  // namespace netdae::cli
