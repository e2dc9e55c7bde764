// solver/batch/runner.cc: planning (which case runs on which model), the worker pool, one case's
// run and its files, and the run directory's manifest, resume and summaries.
//
// Threads: the base model is loaded, sorted and compiled on the calling thread before any worker
// starts, and is then only read (the CompiledModel is immutable; a case reads the FlatSystem's
// parameter bindings and never builds expressions). Every worker makes its own Instance and
// SUNDIALS objects inside run::Simulate. A rebuilt structure is built by the first worker that
// needs it, under that structure's own mutex, into its own sym::Context; the loader holds no
// global state (UDUNITS, the one process-wide library, is locked inside units::UnitSystem), so
// different structures build in parallel. HDF5 may be built without thread safety: writing an
// HDF5 result takes a process-wide lock of this runner.
#include "solver/batch/runner.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <thread>

#include "core/flatten/parameters.h"
#include "core/model/component.h"
#include "core/netlist/netlist.h"
#include "core/netlist/values.h"
#include "solver/batch/summary.h"
#include "solver/compile/compiled_model.h"
#include "solver/results/writers.h"

namespace netdae::batch {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using Sets = std::vector<std::pair<std::string, std::string>>;

constexpr const char* kExperimentPrefix = "experiment.";

double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string Quote(const std::string& s) { return "'" + s + "'"; }

std::string FirstLine(const std::string& s) { return s.substr(0, s.find('\n')); }

std::string Seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6f", s);
  return buf;
}

// A model that cases run on: compiled once, shared read-only by every worker.
struct Model {
  SortedModel sorted;
  std::shared_ptr<const compile::CompiledModel> compiled;
  // The parameters and, per component, one equation that names its type: what
  // EvaluateParameters and CheckParameterRanges (and their messages) read, cheap to copy per case.
  flatten::FlatSystem param_flat;
};

// Compiles with the netlist's outputs plus the variables the metrics read.
std::shared_ptr<const compile::CompiledModel> CompileFor(const SortedModel& m, const std::vector<std::string>& needed) {
  auto c = compile::CompiledModel::Compile(m.loaded.flat, m.schedule, m.loaded.outputs);
  std::vector<std::string> names;
  for (const auto& o : c->outputs()) names.push_back(o.name);
  bool missing = false;
  for (const std::string& n : needed) {
    if (std::find(names.begin(), names.end(), n) != names.end()) continue;
    names.push_back(n);
    missing = true;
  }
  return missing ? compile::CompiledModel::Compile(m.loaded.flat, m.schedule, names) : c;
}

// Compiles a sorted model for the cases.
std::shared_ptr<const Model> FinishModel(SortedModel sorted, const std::vector<std::string>& needed) {
  auto m = std::make_shared<Model>();
  m->sorted = std::move(sorted);
  m->compiled = CompileFor(m->sorted, needed);
  const flatten::FlatSystem& flat = m->sorted.loaded.flat;
  m->param_flat.ctx = flat.ctx;
  m->param_flat.parameters = flat.parameters;
  std::set<std::string> seen;
  for (const flatten::FlatEquation& e : flat.equations) {
    if (!e.origin.component.empty() && !e.origin.type.empty() && seen.insert(e.origin.component).second)
      m->param_flat.equations.push_back(e);
  }
  return m;
}

std::shared_ptr<const Model> BuildModel(const ModelLoader& loader, const Sets& sets,
                                        const std::vector<std::string>& needed) {
  return FinishModel(loader(sets), needed);
}

// A parameter value applied to a compiled model's parameter vector, parsed once while planning.
struct FastSet {
  std::string path;
  int base_index = -1;
  double si = 0.0;
  Location where;  // as the loader locates a --set value, so that messages read the same
};

struct PlannedCase {
  size_t index = 0;  // in the study's case list
  const Case* c = nullptr;
  std::vector<FastSet> fast;
  Sets structural;  // --set values that need a rebuild
  Sets all;         // every value as --set (rebuild_each)
  std::string key;  // the structure: empty for the base model
  ExperimentOverride experiment;
  std::vector<std::string> factor_cells;
};

// A rebuilt structure, built once by the first case that needs it.
struct StructureEntry {
  Sets sets;
  std::mutex mutex;
  bool built = false;
  std::shared_ptr<const Model> model;
  std::string error;
  size_t remaining = 0;  // cases of this run still to use it: the model is dropped at zero
};

void Merge(ExperimentOverride& into, const ExperimentOverride& from) {
  if (from.start) into.start = from.start;
  if (from.stop) into.stop = from.stop;
  if (from.interval) {
    into.interval = from.interval;
    into.times.reset();
  }
  if (from.times) {
    into.times = from.times;
    into.interval.reset();
  }
  if (from.rtol) into.rtol = from.rtol;
  if (from.atol) into.atol = from.atol;
  if (from.max_step) into.max_step = from.max_step;
}

// An override of one experiment setting ("stop", "rtol", ...).
ExperimentOverride ExperimentSetting(const std::string& key, double value) {
  ExperimentOverride e;
  if (key == "start") e.start = value;
  if (key == "stop") e.stop = value;
  if (key == "interval") e.interval = value;
  if (key == "rtol") e.rtol = value;
  if (key == "atol") e.atol = value;
  if (key == "max_step") e.max_step = value;
  return e;
}

run::RunOptions ApplyExperiment(run::RunOptions o, const ExperimentOverride& e) {
  if (e.start) o.start = *e.start;
  if (e.stop) o.stop = *e.stop;
  if (e.interval) {
    o.interval = *e.interval;
    o.times.clear();
  }
  if (e.times) {
    o.times = *e.times;
    o.interval = 0.0;
  }
  if (e.rtol) o.rtol = *e.rtol;
  if (e.atol) o.atol = *e.atol;
  if (e.max_step) o.max_step = *e.max_step;
  if (!(o.stop > o.start)) {
    throw Error("the experiment's stop (" + FormatNumber(o.stop) + " s) must be after its start (" +
                FormatNumber(o.start) + " s)");
  }
  if (!o.times.empty()) {
    std::vector<double> kept;
    for (double t : o.times)
      if (t >= o.start && t <= o.stop) kept.push_back(t);
    if (kept.empty()) throw Error("no output time lies within the experiment's start and stop");
    o.times = std::move(kept);
  }
  return o;
}

// Forwards rows to the metrics' memory and to the result file, whose End waits until the run's
// statistics are known (an HDF5 file stores them).
class TeeSink final : public run::ResultSink {
 public:
  TeeSink(run::MemorySink& memory, run::ResultSink* file) : memory_(memory), file_(file) {}
  void Begin(const std::vector<compile::OutputSpec>& outputs) override {
    memory_.Begin(outputs);
    if (file_) file_->Begin(outputs);
  }
  void Row(double t, const std::vector<double>& values) override {
    memory_.Row(t, values);
    if (file_) file_->Row(t, values);
  }
  void End(bool complete, const std::string& message) override {
    memory_.End(complete, message);
    complete_ = complete;
    message_ = message;
  }
  bool complete() const { return complete_; }
  const std::string& message() const { return message_; }

 private:
  run::MemorySink& memory_;
  run::ResultSink* file_;
  bool complete_ = false;
  std::string message_;
};

std::map<std::string, double> StatsMap(const run::RunResult& r) {
  const auto& s = r.stats;
  return {{"steps", double(s.steps)},
          {"residual_evals", double(s.residual_evals)},
          {"jacobian_evals", double(s.jacobian_evals)},
          {"nonlinear_iterations", double(s.nonlinear_iterations)},
          {"nonlinear_conv_failures", double(s.nonlinear_conv_failures)},
          {"error_test_failures", double(s.error_test_failures)},
          {"events", double(r.events)},
          {"init_seconds", r.init_seconds},
          {"integrate_seconds", r.integrate_seconds}};
}

const char* const kStatColumns[] = {"steps",
                                    "residual_evals",
                                    "jacobian_evals",
                                    "nonlinear_iterations",
                                    "nonlinear_conv_failures",
                                    "error_test_failures",
                                    "events",
                                    "t_end"};
const char* const kTimeColumns[] = {"build_time_s", "init_time_s", "integrate_time_s", "wall_time_s"};

class Runner {
 public:
  Runner(const Study& study, const ModelLoader& loader, const units::UnitSystem& units, const BatchOptions& options)
      : study_(study), loader_(loader), units_(units), opt_(options) {}

  BatchReport Run() {
    if (opt_.shards < 1 || opt_.shard < 1 || opt_.shard > opt_.shards)
      throw Error("--shard K/N needs 1 <= K <= N, got " + std::to_string(opt_.shard) + "/" +
                  std::to_string(opt_.shards));
    cases_ = GenerateCases(study_);
    report_.cases = cases_.size();
    for (const MetricDef& m : study_.metrics)
      for (const std::string& n : m.expr.names())
        if (std::find(needed_.begin(), needed_.end(), n) == needed_.end()) needed_.push_back(n);
    const auto t0 = Clock::now();
    SortedModel base = loader_({});
    CheckMetricNames(base.loaded.flat);
    base_ = FinishModel(std::move(base), needed_);
    report_.base_build_seconds = Since(t0);
    PlanColumns();
    for (size_t i = 0; i < cases_.size(); ++i) planned_.push_back(Plan(i));
    header_ = Header();
    PrepareDirectory();
    RunPending();
    WriteSummary();
    return report_;
  }

 private:
  // ---- planning ---------------------------------------------------------------------------------

  const flatten::FlatSystem& BaseFlat() const { return base_->sorted.loaded.flat; }

  void CheckMetricNames(const flatten::FlatSystem& flat) const {
    for (const MetricDef& m : study_.metrics) {
      for (const std::string& n : m.expr.names()) {
        if (flat.FindVariable(n) >= 0) continue;
        std::vector<std::string> names;
        for (const auto& v : flat.variables) names.push_back(v.name);
        throw Error("metric " + Quote(m.name) + ": the model has no variable " + Quote(n) + model::DidYouMean(n, names),
                    m.where);
      }
    }
  }

  // Every path a factor or a written case sets, checked against the base model.
  void PlanColumns() {
    auto add = [&](const std::string& path, const Location& where) {
      if (std::find(columns_.begin(), columns_.end(), path) != columns_.end()) return;
      CheckPath(path, where);
      columns_.push_back(path);
    };
    for (const Factor& f : study_.factors) add(f.path, f.where);
    for (const CaseDef& c : study_.cases)
      for (const auto& [path, value] : c.sets) add(path, value.where);
  }

  void CheckPath(const std::string& path, const Location& where) const {
    const flatten::FlatSystem& flat = BaseFlat();
    if (path.rfind(kExperimentPrefix, 0) == 0) {
      for (const auto& p : flat.parameters) {
        if (p.name.rfind(kExperimentPrefix, 0) == 0) {
          throw Error("factor " + Quote(path) +
                          " is ambiguous: the model has a component 'experiment', and "
                          "'experiment.' paths set the experiment in a study",
                      where);
        }
      }
      const std::string key = path.substr(std::string(kExperimentPrefix).size());
      static const std::vector<std::string> kKeys = {"start", "stop", "interval", "rtol", "atol", "max_step"};
      if (std::find(kKeys.begin(), kKeys.end(), key) == kKeys.end()) {
        throw Error("no experiment setting " + Quote(key) + " (start, stop, interval, rtol, atol, max_step)" +
                        model::DidYouMean(key, kKeys),
                    where);
      }
      return;
    }
    if (flat.FindParameter(path) >= 0) return;
    // A structural value: a setting some component's constructor reads.
    const auto dot = path.rfind('.');
    std::vector<std::string> names;
    for (const auto& p : flat.parameters) names.push_back(p.name);
    if (dot != std::string::npos) {
      const model::Component* c = base_->sorted.loaded.root.get();
      std::string rest = path.substr(0, dot);
      while (c && !rest.empty()) {
        const auto d = rest.find('.');
        c = c->FindChild(rest.substr(0, d));
        rest = d == std::string::npos ? "" : rest.substr(d + 1);
      }
      if (c) {
        const std::string key = path.substr(dot + 1);
        for (const auto& s : c->structural_specs())
          if (s.name == key) return;
        for (const auto& s : c->structural_specs()) names.push_back(c->instance() + "." + s.name);
      }
    }
    throw Error("the model has no parameter or structural value " + Quote(path) + model::DidYouMean(path, names),
                where);
  }

  // The SI value of an "experiment.KEY" factor value.
  double ExperimentValue(const std::string& key, const SetValue& v) const {
    const bool time = key != "rtol" && key != "atol";
    if (v.kind == SetValue::Kind::kNumber) return v.number;
    if (v.kind == SetValue::Kind::kString) {
      try {
        const units::Quantity q = units_.ParseQuantity(v.display);
        if (q.unit != "1") units_.CheckDimension(q.unit, time ? "s" : "1");
        return q.value_si;
      } catch (const Error& e) {
        throw Error("experiment " + Quote(key) + ": " + e.message(), v.where);
      }
    }
    throw Error("experiment " + Quote(key) + " must be a number" + (time ? " of seconds" : ""), v.where);
  }

  // The value as a plain number for parameter `index`, or nothing when only the loader can read it
  // (an expression). A value the parameter can never take (a wrong unit) is a study error.
  std::optional<FastSet> TryFast(int index, const std::string& path, const SetValue& v) const {
    if (v.kind == SetValue::Kind::kOther) return std::nullopt;
    if (v.kind == SetValue::Kind::kString && !netlist::IsQuantityText(units_, v.display)) return std::nullopt;
    const flatten::FlatSystem& flat = BaseFlat();
    FastSet f;
    f.path = path;
    f.base_index = index;
    f.where = Location{"--set " + path + "=" + v.text};
    netlist::Scalar s;
    try {
      const netlist::Value value = netlist::ParseValueText(v.text, f.where);
      const netlist::Scope no_names;
      s = netlist::ParseScalar(value, *flat.ctx, units_, no_names, flat.parameters[index].unit,
                               flatten::DescribeParameter(flat, index));
    } catch (const Error& e) {
      throw Error(e.message(), v.where);
    }
    if (!s.value.IsConstant()) return std::nullopt;
    f.si = s.value.ConstantValue();
    return f;
  }

  PlannedCase Plan(size_t i) {
    PlannedCase p;
    p.index = i;
    p.c = &cases_[i];
    p.experiment = study_.experiment;
    p.factor_cells.assign(columns_.size(), "");
    const flatten::FlatSystem& flat = BaseFlat();
    for (const auto& [path, value] : p.c->sets) {
      const size_t col = std::find(columns_.begin(), columns_.end(), path) - columns_.begin();
      std::string& cell = p.factor_cells[col];
      if (path.rfind(kExperimentPrefix, 0) == 0) {
        const std::string key = path.substr(std::string(kExperimentPrefix).size());
        const double x = ExperimentValue(key, value);
        Merge(p.experiment, ExperimentSetting(key, x));
        cell = FormatNumber(x);
        continue;
      }
      p.all.emplace_back(path, value.text);
      const int index = flat.FindParameter(path);
      std::optional<FastSet> f = index >= 0 ? TryFast(index, path, value) : std::nullopt;
      if (f) {
        cell = FormatNumber(f->si);
        p.fast.push_back(std::move(*f));
      } else {
        cell = value.display;
        p.structural.emplace_back(path, value.text);
      }
    }
    Merge(p.experiment, p.c->experiment);
    for (const auto& [path, text] : p.structural) p.key += path + "=" + text + "\n";
    return p;
  }

  std::string Header() const {
    std::vector<std::string> cells = {"case"};
    const flatten::FlatSystem& flat = BaseFlat();
    for (const std::string& path : columns_) {
      std::string unit;
      if (path.rfind(kExperimentPrefix, 0) == 0) {
        if (path != "experiment.rtol" && path != "experiment.atol") unit = "s";
      } else if (const int i = flat.FindParameter(path); i >= 0) {
        unit = flat.parameters[i].unit;
      }
      cells.push_back(unit.empty() || unit == "1" ? path : path + " [" + unit + "]");
    }
    for (const MetricDef& m : study_.metrics) cells.push_back(m.unit.empty() ? m.name : m.name + " [" + m.unit + "]");
    for (const char* c : {"status", "error", "model"}) cells.push_back(c);
    for (const char* c : kStatColumns) cells.push_back(c);
    for (const char* c : kTimeColumns) cells.push_back(c);
    std::string line;
    for (size_t k = 0; k < cells.size(); ++k) line += (k ? "," : "") + CsvField(cells[k]);
    return line;
  }

  // ---- the run directory ------------------------------------------------------------------------

  void PrepareDirectory() {
    const std::string& dir = opt_.out_dir;
    std::error_code ec;
    fs::create_directories(CasesDir(dir), ec);
    if (ec) throw std::runtime_error("cannot create '" + CasesDir(dir) + "': " + ec.message());
    Manifest m;
    m.fingerprint = Fingerprint(study_.text + std::string(1, '\0') +
                                netlist::ReadTextFile(study_.model, "netlist file", study_.model_where));
    m.header = header_;
    for (const Case& c : cases_) m.case_ids.push_back(c.id);
    const std::string existing =
        fs::exists(ManifestPath(dir)) ? netlist::ReadTextFile(ManifestPath(dir), "manifest") : std::string();
    if (!existing.empty()) {
      if (existing != m.Text()) {
        throw Error("'" + dir +
                    "' holds the results of another study, or this study or its netlist changed since "
                    "that run started: use another output directory");
      }
    } else {
      WriteFileAtomic(ManifestPath(dir), m.Text());
    }
    std::vector<size_t> done;
    for (size_t i = 0; i < cases_.size(); ++i) {
      if (i % static_cast<size_t>(opt_.shards) != static_cast<size_t>(opt_.shard - 1)) continue;
      ++report_.selected;
      if (fs::exists(RowPath(dir, cases_[i].id))) {
        done.push_back(i);
      } else {
        pending_.push_back(i);
      }
    }
    if (!done.empty() && !opt_.resume) {
      throw Error("'" + dir + "' already holds the results of " + std::to_string(done.size()) + " of these " +
                  std::to_string(report_.selected) +
                  " cases: add --resume to run only the others, or choose another output directory");
    }
    report_.skipped = done.size();
    // Temporary files of the cases about to run are left from a killed run: remove them.
    std::set<std::string> ids;
    for (size_t i : pending_) ids.insert(cases_[i].id);
    for (const auto& e : fs::directory_iterator(CasesDir(dir), ec)) {
      const std::string name = e.path().filename().string();
      const auto tmp = name.rfind(".tmp");
      if (name.empty() || name[0] != '.' || tmp == std::string::npos) continue;
      const std::string final_name = name.substr(1, tmp - 1);
      const std::string id = final_name.substr(0, final_name.rfind('.'));
      if (ids.count(id)) fs::remove(e.path(), ec);
    }
  }

  // ---- workers ----------------------------------------------------------------------------------

  void RunPending() {
    for (size_t i : pending_) {
      const PlannedCase& p = planned_[i];
      if (p.key.empty() || opt_.rebuild_each) continue;
      auto& e = structures_[p.key];
      if (!e) {
        e = std::make_unique<StructureEntry>();
        e->sets = p.structural;
      }
      ++e->remaining;
    }
    outcomes_.resize(pending_.size());
    size_t jobs = opt_.jobs > 0 ? static_cast<size_t>(opt_.jobs) : std::max(1u, std::thread::hardware_concurrency());
    jobs = std::max<size_t>(1, std::min(jobs, pending_.size()));
    progress_.total = pending_.size();
    const auto t0 = Clock::now();
    std::vector<std::thread> threads;
    for (size_t k = 0; k < jobs && !pending_.empty(); ++k) threads.emplace_back([this] { Work(); });
    {
      std::unique_lock<std::mutex> lock(mutex_);
      for (;;) {
        const bool finished =
            cv_.wait_for(lock, std::chrono::milliseconds(200), [&] { return workers_done_ == threads.size(); });
        progress_.elapsed = Since(t0);
        progress_.eta = progress_.done > 0
                            ? progress_.elapsed / double(progress_.done) * double(progress_.total - progress_.done)
                            : -1.0;
        if (opt_.progress) opt_.progress(progress_);
        if (finished) break;
      }
    }
    for (std::thread& t : threads) t.join();
    if (!fatal_.empty()) throw std::runtime_error(fatal_);
    for (size_t k = 0; k < pending_.size(); ++k) {
      const Outcome& o = outcomes_[k];
      ++report_.ran;
      (o.shared ? report_.shared : report_.rebuilt) += 1;
      if (o.status == "ok") {
        ++report_.ok;
      } else {
        ++report_.failed;
        report_.failures.push_back({cases_[pending_[k]].id, o.status, o.message});
      }
    }
    for (const auto& [key, e] : structures_) report_.structures += e->built ? 1 : 0;
  }

  struct Outcome {
    std::string status = "ok";
    std::string message;  // full text
    bool shared = true;
  };

  void Work() {
    for (;;) {
      const size_t k = next_.fetch_add(1);
      if (k >= pending_.size() || stop_.load()) break;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        ++progress_.running;
      }
      try {
        outcomes_[k] = Execute(planned_[pending_[k]]);
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(mutex_);
        if (fatal_.empty()) fatal_ = std::string("case ") + cases_[pending_[k]].id + ": " + e.what();
        stop_ = true;
      }
      std::lock_guard<std::mutex> lock(mutex_);
      --progress_.running;
      ++progress_.done;
      if (outcomes_[k].status != "ok") ++progress_.failed;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    ++workers_done_;
    cv_.notify_all();
  }

  std::shared_ptr<const Model> StructureModel(const PlannedCase& p, std::string& error) {
    StructureEntry& e = *structures_.at(p.key);
    std::lock_guard<std::mutex> lock(e.mutex);
    if (!e.built) {
      e.built = true;
      try {
        e.model = BuildModel(loader_, e.sets, needed_);
      } catch (const std::exception& err) {  // netdae::Error above all; anything else is this case's too
        e.error = err.what();
      }
    }
    error = e.error;
    std::shared_ptr<const Model> m = e.model;
    if (--e.remaining == 0) e.model = nullptr;  // the last case of this structure holds the only reference
    return m;
  }

  // One case, start to finish: its model, parameters, run, metrics, result file and summary row.
  Outcome Execute(const PlannedCase& p) {
    const auto t0 = Clock::now();
    Outcome o;
    const std::string& id = p.c->id;
    std::vector<std::string> metric_cells(study_.metrics.size());
    run::RunResult r;
    bool simulated = false;
    double build_seconds = 0.0;
    const std::string dir = CasesDir(opt_.out_dir);
    auto fail = [&](const char* status, const std::string& message) {
      if (o.status != "ok") return;
      o.status = status;
      o.message = message;
    };

    // The model.
    std::shared_ptr<const Model> model;
    if (opt_.rebuild_each) {
      o.shared = false;
      try {
        model = BuildModel(loader_, p.all, needed_);
      } catch (const std::exception& e) {
        fail("build_error", e.what());
      }
    } else if (p.key.empty()) {
      model = base_;
    } else {
      o.shared = false;
      std::string error;
      model = StructureModel(p, error);
      if (!model) fail("build_error", error);
    }
    build_seconds = p.key.empty() && !opt_.rebuild_each ? 0.0 : Since(t0);

    // Its parameter values: the planned numbers put in place of the bindings, then evaluated.
    std::vector<double> params;
    run::RunOptions options;
    if (model) {
      if (opt_.rebuild_each || p.fast.empty()) {
        params = model->sorted.loaded.parameter_values;
      } else {
        flatten::FlatSystem flat = model->param_flat;
        try {
          for (const FastSet& f : p.fast) {
            const int i = model == base_ ? f.base_index : flat.FindParameter(f.path);
            if (i < 0) throw Error("no parameter " + Quote(f.path) + " in this case's model", f.where);
            flat.parameters[i].binding = sym::Expr(f.si);
            flat.parameters[i].where = f.where;
          }
          params = flatten::EvaluateParameters(flat);
          flatten::CheckParameterRanges(flat, params);
        } catch (const Error& e) {
          fail("parameter_error", e.what());
        }
      }
      try {
        options = ApplyExperiment(model->sorted.options, p.experiment);
      } catch (const Error& e) {
        fail("parameter_error", e.what());
      }
    }

    // The run, streamed to a temporary result file and kept in memory for the metrics.
    std::string result_path;
    if (o.status == "ok") {
      run::MemorySink memory;
      std::unique_ptr<run::ResultSink> file;
      results::Hdf5Writer* h5 = nullptr;
      std::string temp;
      if (study_.results == ResultFormat::kCsv) {
        result_path = (fs::path(dir) / (id + ".csv")).string();
        temp = TempPathFor(result_path);
        file = std::make_unique<results::CsvWriter>(temp);
      } else if (study_.results == ResultFormat::kHdf5) {
        result_path = (fs::path(dir) / (id + ".h5")).string();
        temp = TempPathFor(result_path);
        results::RunInfo info;
        info.model_name = model->sorted.loaded.name;
        const auto& fp = model->sorted.loaded.flat.parameters;
        for (size_t i = 0; i < fp.size() && i < params.size(); ++i) info.parameters.emplace_back(fp[i].name, params[i]);
        auto w = std::make_unique<results::Hdf5Writer>(temp, std::move(info));
        h5 = w.get();
        file = std::move(w);
      }
      TeeSink tee(memory, file.get());
      try {
        r = run::Simulate(model->compiled, params, options, tee);
        simulated = true;
        if (!r.ok) fail("sim_error", r.message);
      } catch (const std::exception& e) {
        fail("sim_error", e.what());
      }
      if (file) {
        // A run that threw never ended its results: the file says why it stops where it does.
        const std::string why = tee.message().empty() ? o.message : tee.message();
        if (h5) {
          h5->SetStats(StatsMap(r));
          std::lock_guard<std::mutex> lock(Hdf5Mutex());
          file->End(tee.complete(), why);
        } else {
          file->End(tee.complete(), why);
        }
        file.reset();
        CommitFile(temp, result_path);
      }
      if (o.status == "ok") Metrics(memory, metric_cells, fail);
    }

    // The files that record it: the log of a failure, then the row (which marks the case done).
    if (o.status != "ok") WriteFileAtomic((fs::path(dir) / (id + ".log")).string(), o.message + "\n");
    std::vector<std::string> cells = {id};
    for (const std::string& c : p.factor_cells) cells.push_back(c);
    for (const std::string& c : metric_cells) cells.push_back(c);
    cells.push_back(o.status);
    cells.push_back(FirstLine(o.message));
    cells.push_back(opt_.rebuild_each || !p.key.empty() ? "rebuilt" : "shared");
    if (simulated) {
      const auto& s = r.stats;
      for (long v : {s.steps, s.residual_evals, s.jacobian_evals, s.nonlinear_iterations, s.nonlinear_conv_failures,
                     s.error_test_failures, r.events})
        cells.push_back(std::to_string(v));
      cells.push_back(FormatNumber(r.t_end));
    } else {
      for (size_t k = 0; k < std::size(kStatColumns); ++k) cells.push_back("");
    }
    cells.push_back(Seconds(build_seconds));
    cells.push_back(simulated ? Seconds(r.init_seconds) : "");
    cells.push_back(simulated ? Seconds(r.integrate_seconds) : "");
    cells.push_back(Seconds(Since(t0)));
    std::string row;
    for (size_t k = 0; k < cells.size(); ++k) row += (k ? "," : "") + CsvField(cells[k]);
    WriteFileAtomic(RowPath(opt_.out_dir, id), row + "\n");
    return o;
  }

  template <class Fail>
  void Metrics(const run::MemorySink& memory, std::vector<std::string>& cells, Fail& fail) const {
    std::map<std::string, std::vector<double>> columns;
    for (const std::string& n : needed_) {
      try {
        columns[n] = memory.Column(n);
      } catch (const std::exception&) {
        // Not recorded (a rebuilt structure without that variable): the metric reports it.
      }
    }
    const MetricExpr::ColumnLookup lookup = [&columns](const std::string& name) -> const std::vector<double>* {
      auto it = columns.find(name);
      return it == columns.end() ? nullptr : &it->second;
    };
    for (size_t k = 0; k < study_.metrics.size(); ++k) {
      const MetricDef& m = study_.metrics[k];
      try {
        const double v = m.expr.Evaluate(memory.times(), lookup, m.from.value_or(-INFINITY), m.to.value_or(INFINITY));
        cells[k] = FormatNumber(v);
      } catch (const Error& e) {
        fail("metric_error", "metric " + Quote(m.name) + ": " + e.message());
      }
    }
  }

  static std::mutex& Hdf5Mutex() {
    // HDF5 keeps process-wide state (and Debian's may be built without its thread-safe option),
    // so this one lock is process-wide too, like the UDUNITS lock in core/units.
    static std::mutex m;
    return m;
  }

  // ---- summary ----------------------------------------------------------------------------------

  void WriteSummary() {
    const bool sharded = opt_.shards > 1;
    std::vector<std::string> rows;
    for (size_t i = 0; i < cases_.size(); ++i) {
      if (sharded && i % static_cast<size_t>(opt_.shards) != static_cast<size_t>(opt_.shard - 1)) continue;
      const std::string row = FindRow(opt_.out_dir, cases_[i].id);
      if (row.empty()) throw std::runtime_error("case " + cases_[i].id + " has no summary row in " + opt_.out_dir);
      rows.push_back(row);
    }
    std::string text = header_ + "\n";
    for (const std::string& r : rows) text += r + "\n";
    report_.summary_path =
        sharded ? ShardSummaryPath(opt_.out_dir, opt_.shard, opt_.shards) : SummaryPath(opt_.out_dir);
    WriteFileAtomic(report_.summary_path, text);
    report_.failed_in_summary = CountFailures(header_, rows);
  }

  const Study& study_;
  const ModelLoader& loader_;
  const units::UnitSystem& units_;
  const BatchOptions& opt_;

  std::vector<Case> cases_;
  std::vector<std::string> needed_;   // output variables the metrics read
  std::vector<std::string> columns_;  // factor columns: paths
  std::vector<PlannedCase> planned_;
  std::string header_;
  std::shared_ptr<const Model> base_;
  std::map<std::string, std::unique_ptr<StructureEntry>> structures_;  // complete before the workers start
  std::vector<size_t> pending_;                                        // case indices this run executes
  std::vector<Outcome> outcomes_;                                      // per pending case

  std::atomic<size_t> next_{0};
  std::atomic<bool> stop_{false};
  std::mutex mutex_;  // progress_, workers_done_, fatal_
  std::condition_variable cv_;
  BatchProgress progress_;
  size_t workers_done_ = 0;
  std::string fatal_;
  BatchReport report_;
};

}  // namespace

BatchReport RunStudy(const Study& study, const ModelLoader& loader, const units::UnitSystem& units,
                     const BatchOptions& options) {
  return Runner(study, loader, units, options).Run();
}

}  // namespace netdae::batch
