// solver/run/simulator.cc: the run loop. Between events relations hold their modes, so IDA sees a
// smooth DAE; at a root the modes are re-evaluated until none changes (event iteration), and IDA
// restarts from a consistent state.
#include "solver/run/simulator.h"

#include "solver/run/initializer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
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
  io.stop_time = options.stop;

  const std::vector<double> times = OutputTimes(options);
  const double t0 = options.start;
  const double tout1 = times.size() > 1 ? times[1] : options.stop;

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

  // Initialization: modes from the start values, then the initial system, until the modes settle.
  inst.SetInitial(true);
  inst.UpdateModes(t0, y.data(), yp.data(), nullptr);
  InitOptions init_options;
  init_options.t0 = t0;
  for (int iter = 0;; ++iter) {
    InitReport rep = Initialize(inst, init_options);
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
    const int modes = inst.UpdateModes(t0, y.data(), yp.data(), nullptr);
    const int discrete = inst.UpdateDiscrete(t0, y.data(), yp.data());
    if (modes == 0 && discrete == 0) break;
    if (iter >= options.max_event_iterations) return fail("initial event iteration did not settle", t0);
  }
  (void)tout1;
  if (n == 0) {
    // Nothing to integrate (a purely algebraic model): evaluate at the output times, with the
    // relations and discrete equations settled at each.
    inst.SetInitial(false);
    for (double t : times) {
      for (int iter = 0; iter < options.max_event_iterations; ++iter) {
        const int c = inst.UpdateModes(t, y.data(), yp.data(), nullptr) + inst.UpdateDiscrete(t, y.data(), yp.data());
        if (c == 0) break;
      }
      emit(t);
      if (options.progress) options.progress(t);
    }
    res.ok = true;
    res.t_end = options.stop;
    res.init_seconds = Seconds(t_begin, std::chrono::steady_clock::now());
    sink.End(true, "");
    return res;
  }
  sim::Integrator ida(inst, t0, y, yp, id, io);
  inst.UpdatePre(t0, y.data(), yp.data());
  inst.ArmWhenClauses(t0, y.data(), yp.data());
  inst.SetInitial(false);
  const auto t_init = std::chrono::steady_clock::now();
  res.init_seconds = Seconds(t_begin, t_init);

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
    ida.SetStopTime(t_next);
    return t_next;
  };
  // Event iteration at time t: modes, when-clauses and sampled ticks until nothing changes, then a
  // consistent restart. Returns false (after fail) when it does not settle.
  std::string event_error;
  auto handle_event = [&](double t, const std::vector<int>* roots, const std::vector<char>& due) -> bool {
    bool changed = false;
    inst.SetKeepTies(roots != nullptr);
    struct Reset {
      compile::Instance& i;
      ~Reset() { i.SetKeepTies(false); }
    } reset{inst};
    for (int iter = 0;; ++iter) {
      inst.UpdatePre(t, y.data(), yp.data());
      int modes = inst.UpdateModes(t, y.data(), yp.data(), iter == 0 && roots ? roots->data() : nullptr);
      // Relations settle before any when-clause looks at them.
      for (int k = 0; k < options.max_event_iterations; ++k) {
        const int more = inst.UpdateModes(t, y.data(), yp.data(), nullptr);
        if (more == 0) break;
        modes += more;
      }
      bool reinit = false;
      const int fired = inst.FireWhenClauses(t, y.data(), yp.data(), iter == 0 ? due : std::vector<char>{}, &reinit);
      if (modes == 0 && fired == 0) break;
      changed = true;
      if (iter >= options.max_event_iterations) {
        std::string which;
        if (roots)
          for (size_t r = 0; r < roots->size(); ++r)
            if ((*roots)[r]) which += (which.empty() ? "'" : ", '") + model->relations()[r].text + "'";
        event_error = "event iteration did not settle after " + std::to_string(iter) + " iterations" +
                      (which.empty() ? "" : " (chattering crossing " + which + ")");
        return false;
      }
      ida.Reinit(t, y, yp);
      const double tnext = std::min(options.stop, t + 1e-6 * std::max(1.0, std::fabs(t)) + 1e-10);
      const sim::CalcIcResult ic = ida.CalcIC(tnext > t ? tnext : t + 1e-10, y.data(), yp.data());
      if (!ic.ok) {
        event_error = "re-initialization after an event failed (" + ic.flag_name + ": " + ic.message + ")";
        return false;
      }
    }
    if (changed) {
      ++res.events;
      res.event_times.push_back(t);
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
  size_t k = 1;
  while (k < times.size()) {
    const double tout = times[k];
    const sim::AdvanceResult a = ida.AdvanceTo(tout, y.data(), yp.data());
    if (options.progress) options.progress(a.t);
    if (a.status == sim::AdvanceStatus::kFailed) {
      res.stats = ida.Stats();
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
  res.stats = ida.Stats();
  res.integrate_seconds = Seconds(t_init, std::chrono::steady_clock::now());
  sink.End(true, "");
  return res;
}

}  // namespace netdae::run
