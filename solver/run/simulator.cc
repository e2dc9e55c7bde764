// solver/run/simulator.cc: the run loop. Between events relations hold their modes, so IDA sees a
// smooth DAE; at a root the modes are re-evaluated until none changes (event iteration), and IDA
// restarts from a consistent state.
#include "solver/run/simulator.h"

#include "solver/run/initializer.h"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <numeric>
#include <optional>
#include <sstream>

namespace netdae::run {

namespace {

double Seconds(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// The `count` residual rows with the largest |r| / scale, described.
std::string WorstEquations(compile::Instance& inst, double t, const std::vector<double>& y,
                           const std::vector<double>& yp, int count) {
  const compile::CompiledModel& m = inst.model();
  std::vector<double> r(m.Size());
  inst.Residual(t, y.data(), yp.data(), r.data());
  std::vector<int> order(m.Size());
  std::iota(order.begin(), order.end(), 0);
  auto mag = [&](int i) { return std::isfinite(r[i]) ? std::fabs(r[i]) : HUGE_VAL; };
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return mag(a) > mag(b); });
  std::ostringstream os;
  for (int k = 0; k < count && k < m.Size(); ++k) {
    const int i = order[k];
    os << "\n    " << m.DescribeRow(i) << "   residual " << r[i];
  }
  return os.str();
}

// Stands in for IDA when the sorted model has no unknowns (everything is explicit in time and the
// discrete state): advancing is evaluating, and a crossing is where a relation's value as written
// first disagrees with the mode it holds. Each step ends at tout, the stop time or max_step; where
// some relation disagrees at its end, bisection on time finds the earliest disagreement, and the
// step ends there as a root (at the first instant past the crossing, as IDA reports one). A
// relation that crosses twice within one step goes unseen, as it would in an IDA step.
class AlgebraicStepper {
 public:
  AlgebraicStepper(compile::Instance& inst, double t0, double max_step)
      : inst_(inst), t_(t0), max_step_(max_step), dir_(inst.NumRoots()) {}

  sim::AdvanceResult AdvanceTo(double tout) {
    sim::AdvanceResult r;
    // Like IDA_NORMAL with a stop time: tout is reached first when it is not beyond the stop time,
    // and a stop time already reached is reported by the next call.
    if (stop_set_ && t_ >= stop_) return Stop(r);
    const bool to_stop = stop_set_ && stop_ < tout;
    const double target = to_stop ? stop_ : tout;
    double lo = t_;
    while (lo < target) {
      double hi = max_step_ > 0 ? std::min(target, lo + max_step_) : target;
      if (hi <= lo) hi = target;
      if (inst_.ModeMismatches(hi, nullptr, nullptr, dir_.data()) > 0) {
        // Invariant: no disagreement at lo (or only one settled by a tie at lo), one at hi.
        const double tol = 1e-14 * std::max(1.0, std::fabs(hi));
        for (int k = 0; k < 200 && hi - lo > tol; ++k) {
          const double mid = lo + 0.5 * (hi - lo);
          if (mid <= lo || mid >= hi) break;
          if (inst_.ModeMismatches(mid, nullptr, nullptr, dir_.data()) > 0) hi = mid;
          else lo = mid;
        }
        inst_.ModeMismatches(hi, nullptr, nullptr, dir_.data());
        t_ = hi;
        r.status = sim::AdvanceStatus::kRootFound;
        r.t = hi;
        r.roots = dir_;
        r.flag_name = "root";
        return r;
      }
      lo = hi;
    }
    t_ = target;
    if (to_stop) return Stop(r);
    r.status = sim::AdvanceStatus::kReachedTout;
    r.t = tout;
    r.flag_name = "tout";
    return r;
  }

  void SetStopTime(double t) {
    stop_ = t;
    stop_set_ = true;
  }
  // After an event at t (the state is where the last root left it).
  void Restart(double t) { t_ = t; }

 private:
  sim::AdvanceResult Stop(sim::AdvanceResult& r) {
    t_ = stop_;
    stop_set_ = false;
    r.status = sim::AdvanceStatus::kReachedStopTime;
    r.t = stop_;
    r.flag_name = "stop time";
    return r;
  }

  compile::Instance& inst_;
  double t_;
  double max_step_;
  double stop_ = 0.0;
  bool stop_set_ = false;
  std::vector<int> dir_;
};

}  // namespace

std::vector<double> MemorySink::Column(const std::string& name) const {
  for (size_t j = 0; j < outputs_.size(); ++j) {
    if (outputs_[j].name != name) continue;
    std::vector<double> c;
    c.reserve(rows_.size());
    for (const auto& row : rows_) c.push_back(row[j]);
    return c;
  }
  throw Error("no output '" + name + "' was recorded");
}

std::vector<double> OutputTimes(const RunOptions& o) {
  if (!o.times.empty()) return o.times;
  const double span = o.stop - o.start;
  const double dt = o.interval > 0 ? o.interval : span / 500.0;
  std::vector<double> t;
  const long n = static_cast<long>(std::floor(span / dt + 1e-9));
  t.reserve(n + 2);
  for (long i = 0; i <= n; ++i) t.push_back(o.start + static_cast<double>(i) * dt);
  if (t.back() < o.stop - 1e-12 * std::max(1.0, std::fabs(o.stop))) t.push_back(o.stop);
  return t;
}

RunResult Simulate(std::shared_ptr<const compile::CompiledModel> model, const std::vector<double>& params,
                   const RunOptions& options, ResultSink& sink) {
  RunResult res;
  const auto t_begin = std::chrono::steady_clock::now();
  compile::Instance inst(model, params);
  const int n = model->Size();
  std::vector<double> y = model->start(), yp(n, 0.0), id(n, 0.0);
  for (int i = 0; i < model->NumStates(); ++i) id[i] = 1.0;

  sim::IntegratorOptions io;
  io.rtol = options.rtol;
  io.atol_per_variable.resize(n);
  for (int i = 0; i < n; ++i) io.atol_per_variable[i] = options.atol * model->nominal()[i];
  io.max_step = options.max_step;
  io.reduce_linear_system = options.reduce_linear_system;
  io.step_observer = options.step_observer;
  io.stop_time = options.stop;

  const std::vector<double> times = OutputTimes(options);
  const double t0 = options.start;

  sink.Begin(model->outputs());
  std::vector<double> out(model->outputs().size());
  auto emit = [&](double t) {
    inst.Observe(t, y.data(), yp.data(), out.data());
    sink.Row(t, out);
  };
  auto fail = [&](const std::string& what, double t) {
    std::ostringstream os;
    os << what << " at t = " << t << " s\n  equations with the largest residuals:"
       << WorstEquations(inst, t, y, yp, 10);
    res.ok = false;
    res.message = os.str();
    res.t_end = t;
    sink.End(false, res.message);
    return res;
  };

  // Initialization: modes and discrete equations from the start values, then the initial system,
  // until the modes settle.
  InitOptions init_options;
  init_options.t0 = t0;
  {
    InitReport rep = InitializeModes(inst, init_options, options.max_event_iterations);
    y = rep.y;
    yp = rep.yp;
    if (!rep.ok) {
      res.ok = false;
      res.message = "initialization failed at t = " + std::to_string(t0) + " s\n" + rep.Format();
      res.t_end = t0;
      sink.End(false, res.message);
      return res;
    }
    res.init_warnings = rep.warnings;
  }
  // A model with unknowns left goes to IDA; one without (everything explicit in time and the
  // discrete state) to a stepper that only evaluates, with the same event handling.
  std::optional<sim::Integrator> ida;
  AlgebraicStepper algebraic(inst, t0, options.max_step);
  if (n > 0) ida.emplace(inst, t0, y, yp, id, io);
  inst.UpdatePre(t0, y.data(), yp.data());
  inst.ArmWhenClauses(t0, y.data(), yp.data());
  inst.SetInitial(false);
  inst.OffsetTiedRoots(t0, y.data(), yp.data());
  const auto t_init = std::chrono::steady_clock::now();
  res.init_seconds = Seconds(t_begin, t_init);
  auto advance = [&](double tout) { return ida ? ida->AdvanceTo(tout, y.data(), yp.data()) : algebraic.AdvanceTo(tout); };
  auto set_stop_time = [&](double t) {
    if (ida) ida->SetStopTime(t);
    else algebraic.SetStopTime(t);
  };
  auto stats = [&]() { return ida ? ida->Stats() : sim::IntegratorStats{}; };

  // Sampled clauses: the next tick of each, hit exactly through IDA's stop time.
  const std::vector<std::pair<double, double>> samples = inst.SampleTimes();
  const auto& whens = model->when_clauses();
  std::vector<long> tick(whens.size(), 0);
  std::vector<double> next_sample(whens.size(), HUGE_VAL);
  for (size_t i = 0; i < whens.size(); ++i) {
    if (!whens[i].sampled) continue;
    if (!(samples[i].second > 0)) return fail("sample interval of '" + whens[i].text + "' must be > 0", t0);
    // First tick at or after t0.
    tick[i] = samples[i].first >= t0 ? 0 : static_cast<long>(std::ceil((t0 - samples[i].first) / samples[i].second - 1e-9));
    next_sample[i] = samples[i].first + static_cast<double>(tick[i]) * samples[i].second;
  }
  const double time_eps = 1e-12 * std::max(1.0, std::fabs(options.stop));
  auto arm_stop = [&]() {
    double t_next = options.stop;
    for (double ts : next_sample) t_next = std::min(t_next, ts);
    set_stop_time(t_next);
    return t_next;
  };
  // A restart at a sample tick that only changed held values (no crossing, no mode, no reinit) is
  // much like the one at the tick before: its first step is tried at the size the previous such
  // restart's first step was accepted at, a quarter larger if that one passed at once (doubling
  // instead takes as many steps but sits at the edge of the error test: on the ASV standing run
  // 660 error-test failures against 558, and twice the global error of IDA's own start, where
  // this has at most 1.6 times and in some unknowns less). IDA's own estimate,
  // 0.5 / ||y'||, is far smaller after a tick (ASV tripod: 3e-7 s, where carried sizes are
  // accepted at a median 1.8e-5 s), and each doubling up from it costs a step and, as c_j halves,
  // a Jacobian (10.6 steps and 7.6 Jacobians in the first 0.15 ms of a tick, now 5.6 and 2.8). The
  // error test still judges every step.
  double tick_initial_step = 0.0;
  bool last_restart_at_tick = false;
  // Event iteration at time t: modes, when-clauses and sampled ticks until nothing changes, then a
  // consistent restart. Returns false (after fail) when it does not settle.
  std::string event_error;
  auto handle_event = [&](double t, const std::vector<int>* roots, const std::vector<char>& due) -> bool {
    bool changed = false;
    bool only_held_values = roots == nullptr;  // no crossing, and (below) no mode change or reinit
    inst.SetKeepTies(roots != nullptr);
    struct Reset {
      compile::Instance& i;
      ~Reset() { i.SetKeepTies(false); }
    } reset{inst};
    const int n_discrete = static_cast<int>(model->discrete().size());
    std::vector<double> before(n_discrete);
    for (int d = 0; d < n_discrete; ++d) before[d] = inst.DiscreteValue(d);
    auto settle_error = [&](const std::string& what, int iterations) {
      std::string which;
      if (roots)
        for (size_t r = 0; r < roots->size(); ++r)
          if ((*roots)[r]) which += (which.empty() ? "'" : ", '") + model->relations()[r].text + "'";
      event_error = what + " did not settle after " + std::to_string(iterations) + " iterations" +
                    (which.empty() ? "" : " (chattering crossing " + which + ")");
      return false;
    };
    // A consistent restart at t for the modes as they are.
    auto restart = [&]() {
      if (!ida) return true;
      if (last_restart_at_tick) {
        const sim::Integrator::FirstStep first = ida->FirstStepTaken();
        if (first.size > 0) tick_initial_step = first.first_try ? 1.25 * first.size : first.size;
      }
      last_restart_at_tick = only_held_values;
      ida->Reinit(t, y, yp, only_held_values ? tick_initial_step : 0.0, /*same_equations=*/only_held_values);
      const double tnext = std::min(options.stop, t + 1e-6 * std::max(1.0, std::fabs(t)) + 1e-10);
      const sim::CalcIcResult ic = ida->CalcIC(tnext > t ? tnext : t + 1e-10, y.data(), yp.data());
      if (!ic.ok) event_error = "re-initialization after an event failed (" + ic.flag_name + ": " + ic.message + ")";
      return ic.ok;
    };
    // The fixed-point iteration below can cycle between modes that each give continuous values
    // selecting another (a clutch at lock-up: sliding forward gives sa below -tau0_max, hence
    // backward, which gives sa above tau0_max, hence forward), while a third is consistent
    // (locked). Then every combination of the relations that changed in the cycle is tried with a
    // consistent restart, fewest true first, and the first whose solution keeps all relations and
    // discrete equations as they are is taken.
    auto search_modes = [&](const std::vector<compile::Instance::EventState>& cycle) {
      std::vector<int> flipping;
      for (size_t i = 0; i < cycle.front().modes.size(); ++i)
        for (const auto& c : cycle)
          if (c.modes[i] != cycle.front().modes[i]) {
            flipping.push_back(static_cast<int>(i));
            break;
          }
      if (flipping.empty() || flipping.size() > 8) return false;
      const compile::Instance::EventState base = inst.SaveEventState();
      const std::vector<double> y0 = y, yp0 = yp;
      std::vector<unsigned> combos(1u << flipping.size());
      std::iota(combos.begin(), combos.end(), 0u);
      std::stable_sort(combos.begin(), combos.end(),
                       [](unsigned a, unsigned b) { return std::popcount(a) < std::popcount(b); });
      only_held_values = false;
      for (unsigned combo : combos) {
        inst.RestoreEventState(base);
        for (size_t b = 0; b < flipping.size(); ++b) inst.SetRelationMode(flipping[b], (combo >> b) & 1u);
        y = y0;
        yp = yp0;
        bool settled = false;
        for (int k = 0; k <= options.max_event_iterations && !settled; ++k)
          settled = inst.UpdateDiscrete(t, y.data(), yp.data()) == 0;
        if (!settled || !restart()) continue;
        if (inst.UpdateModes(t, y.data(), yp.data(), nullptr) == 0 && inst.UpdateDiscrete(t, y.data(), yp.data()) == 0)
          return true;
      }
      inst.RestoreEventState(base);
      y = y0;
      yp = yp0;
      return false;
    };
    // Modelica's event iteration. The inner loop solves the instant's mixed system with pre() held:
    // relations and discrete equations at the current continuous values, then the continuous
    // unknowns again for the new modes (a consistent restart), until neither changes; so a mode
    // machine never acts on a path variable computed for other modes (a clutch at its lock-up
    // instant reads sa as the locking torque, not as the sliding acceleration it was). The outer
    // loop then moves pre() to the solution and solves again, until the solution equals pre().
    bool first = true;
    for (int outer = 0;; ++outer) {
      inst.UpdatePre(t, y.data(), yp.data());
      int step_changes = 0;
      std::vector<compile::Instance::EventState> seen;
      for (int inner = 0;; ++inner) {
        int changes = 0;
        for (int k = 0;; ++k) {
          const int* directions = first && roots ? roots->data() : nullptr;
          int c = inst.UpdateModes(t, y.data(), yp.data(), directions);
          // Relations settle before any when-clause looks at them. (With no crossing directions
          // and no mode changed, another pass would read the same values: skipped.)
          for (int r = 0; r < options.max_event_iterations && (c > 0 || directions != nullptr); ++r) {
            const int more = inst.UpdateModes(t, y.data(), yp.data(), nullptr);
            if (more == 0) break;
            c += more;
          }
          if (c > 0) only_held_values = false;
          bool reinit = false;
          c += inst.FireWhenClauses(t, y.data(), yp.data(), first ? due : std::vector<char>{}, &reinit);
          if (reinit) only_held_values = false;
          first = false;
          if (c == 0) break;
          changes += c;
          if (k >= options.max_event_iterations) return settle_error("the discrete equations", k);
        }
        if (changes == 0) break;
        step_changes += changes;
        const compile::Instance::EventState now = inst.SaveEventState();
        const auto again = std::find(seen.begin(), seen.end(), now);
        if (again != seen.end()) {
          if (!search_modes({again, seen.end()})) return settle_error("the mixed system at the event", inner);
          break;
        }
        seen.push_back(now);
        if (inner >= options.max_event_iterations) return settle_error("the mixed system at the event", inner);
        if (!restart()) return false;
      }
      if (step_changes == 0) break;
      changed = true;
      if (outer >= options.max_event_iterations) return settle_error("event iteration", outer);
    }
    if (changed) {
      // The integrator restarts here: relations exactly at their crossing get a shifted root
      // function, so that IDA sees them leave.
      inst.OffsetTiedRoots(t, y.data(), yp.data());
      algebraic.Restart(t);
      ++res.events;
      res.event_times.push_back(t);
      std::vector<DiscreteChange>& log = res.event_changes.emplace_back();
      for (int d = 0; d < n_discrete; ++d)
        if (inst.DiscreteValue(d) != before[d]) log.push_back({d, before[d], inst.DiscreteValue(d)});
    }
    return true;
  };
  auto due_at = [&](double t) {
    std::vector<char> due(whens.size(), 0);
    for (size_t i = 0; i < whens.size(); ++i) {
      // Due: the tick is at t, or (a root located just past it) already behind t.
      if (whens[i].sampled && next_sample[i] <= t + time_eps * 10) {
        due[i] = 1;
        ++tick[i];
        next_sample[i] = samples[i].first + static_cast<double>(tick[i]) * samples[i].second;
      }
    }
    return due;
  };

  // Ticks due at the start time fire before the first output.
  {
    std::vector<char> due = due_at(t0);
    if (std::any_of(due.begin(), due.end(), [](char c) { return c; }) && !handle_event(t0, nullptr, due))
      return fail(event_error, t0);
  }
  emit(t0);
  double t_stop = arm_stop();
  // The start is always a row; explicit output times need not begin there.
  size_t k = 0;
  while (k < times.size() && times[k] <= t0 + time_eps) ++k;
  while (k < times.size()) {
    const double tout = times[k];
    const sim::AdvanceResult a = advance(tout);
    if (options.progress) options.progress(a.t);
    if (a.status == sim::AdvanceStatus::kFailed) {
      res.stats = stats();
      return fail("integration failed (" + a.flag_name + ": " + a.message + ")", a.t);
    }
    if (a.status == sim::AdvanceStatus::kRootFound) {
      // A crossing located at (or just past) a sample tick is one event with the tick.
      if (!handle_event(a.t, &a.roots, due_at(a.t))) return fail(event_error, a.t);
      t_stop = arm_stop();
      continue;
    }
    if (a.status == sim::AdvanceStatus::kReachedStopTime && a.t < options.stop - time_eps) {
      // A sample tick (possibly coinciding with an output time).
      const bool at_output = std::fabs(a.t - tout) <= time_eps * 10;
      if (at_output) emit(tout);  // the left limit at a tick that is also an output time
      std::vector<char> due = due_at(a.t);
      if (!handle_event(a.t, nullptr, due)) return fail(event_error, a.t);
      if (at_output) ++k;
      t_stop = arm_stop();
      continue;
    }
    (void)t_stop;
    emit(a.t);
    ++k;
    if (a.status == sim::AdvanceStatus::kReachedStopTime) break;
  }
  res.ok = true;
  res.t_end = options.stop;
  res.stats = stats();
  res.integrate_seconds = Seconds(t_init, std::chrono::steady_clock::now());
  sink.End(true, "");
  return res;
}

}  // namespace netdae::run
