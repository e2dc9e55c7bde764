// bench/sorter_scale.cc: how the front end scales: a chain of N rotational.Inertia joined by
// rotational.SpringDamper, built through the C++ component API, timed per stage (build the
// component tree, flatten, structure::Sort, compile) for N = 1e3, 1e4, 1e5 (issue 3 item 6).
//
// A benchmark, not a test: `sorter_scale --help` for the options; docs/performance.md has results.
// Each N runs in a forked child process, so its peak RSS (getrusage) is its own and not the
// high-water mark of a larger N run before it, and a time limit can stop it. A stage's time is the
// median over the repetitions, in wall and CPU time (the machine is shared). The growth exponent
// of each stage is the least-squares slope of log(time) against log(N) over the sizes measured.
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "components/register_all.h"
#include "core/flatten/flat_system.h"
#include "solver/compile/compiled_model.h"
#include "solver/structure/sorter.h"

namespace {

using netdae::model::Component;
using netdae::model::ComponentContext;

class Root final : public Component {
 public:
  explicit Root(ComponentContext& ctx) : Component(ctx) {}
};

/// `nodes` consecutive inertias of the chain and the spring-dampers between them, plus (if `link`)
/// the spring-damper to the next group: ports a (first inertia) and b (last inertia, or the link's
/// far flange). Only for --group, which keeps every component's list of children short.
class Group final : public Component {
 public:
  Group(ComponentContext& ctx, const netdae::model::Registry& lib, long nodes, bool link) : Component(ctx) {
    for (long i = 1; i <= nodes; ++i) {
      AddChild(lib, "J" + std::to_string(i), "rotational.Inertia");
      if (i < nodes || link) AddChild(lib, "S" + std::to_string(i), "rotational.SpringDamper");
    }
    for (long i = 1; i < nodes; ++i) {
      const std::string s = "S" + std::to_string(i);
      Connect({"J" + std::to_string(i) + ".flange_b", s + ".flange_a"});
      Connect({s + ".flange_b", "J" + std::to_string(i + 1) + ".flange_a"});
    }
    ExportPort("a", "J1.flange_a");
    if (link) {
      const std::string s = "S" + std::to_string(nodes);
      Connect({"J" + std::to_string(nodes) + ".flange_b", s + ".flange_a"});
      ExportPort("b", s + ".flange_b");
    }
  }
};

// A stage's wall time and the CPU time of this (single-threaded) process: on a shared machine the
// wall time includes waiting for a core, the CPU time does not.
struct Clock {
  std::chrono::steady_clock::time_point wall;
  double cpu;
};

double CpuNow() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

Clock Now() { return {std::chrono::steady_clock::now(), CpuNow()}; }

struct Lap {
  double wall = 0, cpu = 0;
};

Lap Since(const Clock& t0) {
  return {std::chrono::duration<double>(std::chrono::steady_clock::now() - t0.wall).count(), CpuNow() - t0.cpu};
}

constexpr int kStages = 4;  // build, flatten, sort, compile
const char* const kStageNames[kStages] = {"build", "flatten", "sort", "compile"};

/// What a child reports for one N (plain data through a pipe). It writes the row again after
/// every stage, so a child killed by the time limit still reports the stages it finished.
struct Row {
  long n = 0;
  int reps = 0;
  int stages_done = 0;     // of the current repetition (kStages when all are done)
  Lap stage[kStages];      // medians over the repetitions finished so far
  long equations = 0, variables = 0, aliases = 0, states = 0, algebraic = 0, assignments = 0;
  long ida_size = 0, jac_nnz = 0, colors = 0, tape = 0;
  long max_rss_kb = 0;
  int ok = 0;           // all repetitions finished
  int compiled = 0;     // the compile stage ran
  int timed_out = 0;    // set by the parent
  char error[256] = {};
};

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

/// The child's side: the stage times of all repetitions, and the pipe to report through.
struct Reporter {
  int fd = -1;
  Row row;
  std::vector<Lap> laps[kStages];

  void Lapped(int stage, const Lap& lap) {
    laps[stage].push_back(lap);
    row.stages_done = stage + 1;
    for (int k = 0; k < kStages; ++k) {
      std::vector<double> w, c;
      for (const Lap& l : laps[k]) w.push_back(l.wall), c.push_back(l.cpu);
      row.stage[k] = {Median(w), Median(c)};
    }
    Send();
  }
  void Send() {
    if (fd < 0) return;  // --no-fork: the row is read directly
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    row.max_rss_kb = ru.ru_maxrss;
    const char* p = reinterpret_cast<const char*>(&row);
    size_t left = sizeof row;
    while (left > 0) {
      const ssize_t w = write(fd, p, left);
      if (w <= 0) _exit(1);
      p += w;
      left -= static_cast<size_t>(w);
    }
  }
};

/// One repetition: a fresh symbol context, component tree, flat system, schedule and tapes.
void RunOnce(long n, long group, bool compile, Reporter& rep) {
  auto ctx = std::make_shared<netdae::sym::Context>();
  const netdae::model::Registry lib = netdae::components::MakeLibrary();
  ComponentContext root_ctx{*ctx, "", "model"};

  Clock t0 = Now();
  Root root{root_ctx};
  if (group > 0) {
    const long groups = (n + group - 1) / group;
    for (long g = 1; g <= groups; ++g) {
      const std::string name = "G" + std::to_string(g);
      ComponentContext cc(*ctx, root_ctx.Qualify(name), "Group");
      root.AdoptChild(std::make_unique<Group>(cc, lib, std::min(group, n - (g - 1) * group), g < groups));
      if (g > 1) root.Connect({"G" + std::to_string(g - 1) + ".b", name + ".a"});
    }
  } else {
    for (long i = 1; i <= n; ++i) {
      root.AddChild(lib, "J" + std::to_string(i), "rotational.Inertia");
      if (i < n) root.AddChild(lib, "S" + std::to_string(i), "rotational.SpringDamper");
    }
    for (long i = 1; i < n; ++i) {
      const std::string s = "S" + std::to_string(i);
      root.Connect({"J" + std::to_string(i) + ".flange_b", s + ".flange_a"});
      root.Connect({s + ".flange_b", "J" + std::to_string(i + 1) + ".flange_a"});
    }
  }
  rep.Lapped(0, Since(t0));

  t0 = Now();
  const netdae::flatten::FlatSystem flat = netdae::flatten::Flatten(ctx, root, {});
  rep.Lapped(1, Since(t0));

  t0 = Now();
  const netdae::structure::Schedule schedule = netdae::structure::Sort(flat);
  rep.Lapped(2, Since(t0));
  const auto& st = schedule.stats;
  Row& row = rep.row;
  row.equations = st.flat_equations;
  row.variables = st.flat_variables;
  row.aliases = st.aliases_removed;
  row.states = st.states;
  row.algebraic = st.algebraic;
  row.assignments = st.explicit_assignments;

  if (compile) {
    t0 = Now();
    const auto compiled = netdae::compile::CompiledModel::Compile(flat, schedule, {group > 0 ? "G1.J1.w" : "J1.w"});
    const Lap lap = Since(t0);
    row.compiled = 1;
    row.ida_size = compiled->Size();
    row.jac_nnz = static_cast<long>(compiled->Pattern().nnz());
    row.colors = compiled->NumColors();
    row.tape = static_cast<long>(compiled->TapeSize());
    rep.Lapped(3, lap);
  }
  // The component tree, flat system, schedule and context are destroyed here, outside the timing.
}

/// All repetitions of one N; a failure is recorded in the row.
void RunReps(long n, long group, int reps, bool compile, Reporter& rep) {
  rep.row.n = n;
  rep.row.reps = reps;
  try {
    for (int r = 0; r < reps; ++r) RunOnce(n, group, compile, rep);
    rep.row.ok = 1;
  } catch (const std::exception& e) {
    std::snprintf(rep.row.error, sizeof rep.row.error, "%s", e.what());
  }
}

/// Runs one N in this process (for heap profilers, which do not follow a fork): no time limit,
/// and the peak RSS is the process's high-water mark so far.
Row RunHere(long n, long group, int reps, bool compile) {
  Reporter rep;
  RunReps(n, group, reps, compile, rep);
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  rep.row.max_rss_kb = ru.ru_maxrss;
  return rep.row;
}

/// Runs one N in a child process (killed after `timeout` s of wall time) and returns its row.
Row RunChild(long n, long group, int reps, bool compile, int timeout) {
  int fd[2];
  if (pipe(fd) != 0) {
    std::perror("pipe");
    std::exit(1);
  }
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid < 0) {
    std::perror("fork");
    std::exit(1);
  }
  if (pid == 0) {
    close(fd[0]);
    if (timeout > 0) alarm(static_cast<unsigned>(timeout));  // SIGALRM ends the child
    Reporter rep;
    rep.fd = fd[1];
    RunReps(n, group, reps, compile, rep);
    rep.Send();
    close(fd[1]);
    _exit(0);
  }
  close(fd[1]);
  Row row, last;
  bool any = false;
  while (true) {
    size_t got = 0;
    while (got < sizeof row) {
      const ssize_t r = read(fd[0], reinterpret_cast<char*>(&row) + got, sizeof row - got);
      if (r <= 0) break;
      got += static_cast<size_t>(r);
    }
    if (got != sizeof row) break;
    last = row;
    any = true;
  }
  close(fd[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (!any) {
    last = Row{};
    last.n = n;
  }
  if (WIFSIGNALED(status) && WTERMSIG(status) == SIGALRM) {
    last.timed_out = 1;
    last.ok = 0;
  } else if (!last.ok && last.error[0] == 0) {
    std::snprintf(last.error, sizeof last.error, "child ended with status %d", status);
  }
  return last;
}

/// Least-squares slope of log(y) against log(x).
double Slope(const std::vector<double>& x, const std::vector<double>& y) {
  const size_t m = x.size();
  if (m < 2) return NAN;
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (size_t i = 0; i < m; ++i) {
    const double lx = std::log(x[i]), ly = std::log(std::max(y[i], 1e-9));
    sx += lx;
    sy += ly;
    sxx += lx * lx;
    sxy += lx * ly;
  }
  return (m * sxy - sx * sy) / (m * sxx - sx * sx);
}

void PrintSlope(const char* name, const std::vector<Row>& rows, int stage_or_sum) {
  // stage_or_sum: a stage index, or -1 for flatten + sort.
  std::vector<double> x, w, c;
  for (const Row& r : rows) {
    const bool have = stage_or_sum < 0 ? r.stages_done >= 3 || r.ok : r.ok || r.stages_done > stage_or_sum;
    if (!have || (stage_or_sum == 3 && !r.compiled)) continue;
    x.push_back(static_cast<double>(r.n));
    if (stage_or_sum < 0) {
      w.push_back(r.stage[1].wall + r.stage[2].wall);
      c.push_back(r.stage[1].cpu + r.stage[2].cpu);
    } else {
      w.push_back(r.stage[stage_or_sum].wall);
      c.push_back(r.stage[stage_or_sum].cpu);
    }
  }
  if (x.size() < 2) {
    std::printf("  %-13s (fewer than two sizes measured)\n", name);
    return;
  }
  std::printf("  %-13s wall %6.3f   cpu %6.3f   (N = %.0f..%.0f)\n", name, Slope(x, w), Slope(x, c), x.front(),
              x.back());
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<long> ns;
  bool compile = true;
  long compile_max = 20000;
  int reps_override = 0;
  long group = 0;
  int timeout = 180;
  bool fork_each = true;
  for (int a = 1; a < argc; ++a) {
    const std::string s = argv[a];
    auto next = [&]() -> const char* {
      if (a + 1 >= argc) {
        std::fprintf(stderr, "sorter_scale: %s needs a value\n", s.c_str());
        std::exit(2);
      }
      return argv[++a];
    };
    if (s == "--no-compile") {
      compile = false;
    } else if (s == "--compile-max") {
      compile_max = std::atol(next());
    } else if (s == "--no-fork") {
      fork_each = false;
    } else if (s == "--group") {
      group = std::atol(next());
    } else if (s == "--reps") {
      reps_override = std::atoi(next());
    } else if (s == "--timeout") {
      timeout = std::atoi(next());
    } else if (s == "-h" || s == "--help") {
      std::printf(
          "usage: sorter_scale [--no-compile] [--compile-max N] [--reps R] [--timeout S] [--no-fork] [--group G] [N ...]\n"
          "  N ...           chain sizes (default: 1000 10000 100000)\n"
          "  --compile-max N compile only chains of at most N nodes (default 20000; see docs/performance.md:\n"
          "                  the compiler's sparsity analysis needs memory quadratic in N on this chain)\n"
          "  --no-compile    time build, flatten and sort only\n"
          "  --reps R        repetitions per N (default: 5 for N <= 1e3, 3 for N <= 1e4, 1 above)\n"
          "  --timeout S     wall-time limit per N in s (default 180; 0: none); the stages done are reported\n"
          "  --no-fork       run every N in this process (for heap profilers such as heaptrack, which\n"
          "                  do not follow a fork): no time limit, RSS is the high-water mark so far\n"
          "  --group G       build the same chain as subsystems of G nodes each (a diagnostic: then no\n"
          "                  component has more than 2G children)\n");
      return 0;
    } else {
      const long n = std::atol(s.c_str());
      if (n < 2) {
        std::fprintf(stderr, "sorter_scale: N must be an integer >= 2, got '%s'\n", s.c_str());
        return 2;
      }
      ns.push_back(n);
    }
  }
  if (ns.empty()) ns = {1000, 10000, 100000};

  std::printf("chain of N rotational.Inertia joined by N-1 rotational.SpringDamper (C++ component API)");
  if (group > 0) std::printf(", built as subsystems of %ld nodes", group);
  std::printf("\neach N in a fresh child process (limit %d s); a stage's time is the median of `reps` repetitions;\n",
              timeout);
  std::printf("wall = elapsed, cpu = CPU time of the process; RSS = peak resident set of that process\n\n");
  std::printf("%8s %4s | %8s %8s %8s %8s %8s | %8s %8s %8s %8s %8s | %7s %7s %7s %6s %4s %8s\n", "N", "reps",
              "build", "flatten", "sort", "fl+sort", "compile", "build", "flatten", "sort", "fl+sort", "compile",
              "flat_eq", "aliases", "assign", "states", "alg", "RSS_MB");
  std::printf("%8s %4s | %44s | %44s |\n", "", "", "wall s", "cpu s");
  std::vector<Row> rows;
  auto cell = [](const Row& r, int k, bool cpu) -> std::string {
    char buf[32];
    const bool done = r.ok ? (k < 3 || r.compiled) : r.stages_done > k;
    if (!done) return (k == 3 && r.ok) ? "-" : (r.stages_done == k ? ">limit" : "");
    std::snprintf(buf, sizeof buf, "%.3f", cpu ? r.stage[k].cpu : r.stage[k].wall);
    return buf;
  };
  auto sum = [](const Row& r, bool cpu) -> std::string {
    char buf[32];
    if (!(r.ok || r.stages_done >= 3)) return r.stages_done >= 1 ? ">limit" : "";
    std::snprintf(buf, sizeof buf, "%.3f", cpu ? r.stage[1].cpu + r.stage[2].cpu : r.stage[1].wall + r.stage[2].wall);
    return buf;
  };
  for (long n : ns) {
    const int reps = reps_override > 0 ? reps_override : (n <= 1000 ? 5 : n <= 10000 ? 3 : 1);
    const bool compile_n = compile && n <= compile_max;
    const Row r = fork_each ? RunChild(n, group, reps, compile_n, timeout) : RunHere(n, group, reps, compile_n);
    std::printf("%8ld %4d | %8s %8s %8s %8s %8s | %8s %8s %8s %8s %8s | ", r.n, reps, cell(r, 0, false).c_str(),
                cell(r, 1, false).c_str(), cell(r, 2, false).c_str(), sum(r, false).c_str(), cell(r, 3, false).c_str(),
                cell(r, 0, true).c_str(), cell(r, 1, true).c_str(), cell(r, 2, true).c_str(), sum(r, true).c_str(),
                cell(r, 3, true).c_str());
    if (r.ok || r.stages_done >= 3)
      std::printf("%7ld %7ld %7ld %6ld %4ld %8.1f\n", r.equations, r.aliases, r.assignments, r.states, r.algebraic,
                  r.max_rss_kb / 1024.0);
    else
      std::printf("%44s %8.1f\n", "", r.max_rss_kb / 1024.0);
    if (r.timed_out)
      std::printf("         ^ stopped by the %d s limit during %s (peak RSS up to the last finished stage)\n", timeout,
                  kStageNames[std::min(r.stages_done, kStages - 1)]);
    else if (!r.ok)
      std::printf("         ^ failed: %s\n", r.error);
    std::fflush(stdout);
    rows.push_back(r);
  }

  bool any_compiled = false;
  for (const Row& r : rows) any_compiled |= r.compiled != 0;
  if (any_compiled) {
    std::printf("\ncompiled: %8s %8s %10s %8s %10s\n", "N", "IDA n", "Jac nnz", "colours", "tape");
    for (const Row& r : rows)
      if (r.compiled)
        std::printf("          %8ld %8ld %10ld %8ld %10ld\n", r.n, r.ida_size, r.jac_nnz, r.colors, r.tape);
  }
  std::printf("\ngrowth exponent p (time ~ N^p, least-squares slope of log time vs log N, over the sizes measured):\n");
  PrintSlope("build", rows, 0);
  PrintSlope("flatten", rows, 1);
  PrintSlope("sort", rows, 2);
  PrintSlope("flatten+sort", rows, -1);
  if (any_compiled) PrintSlope("compile", rows, 3);
  const Row& last = rows.back();
  if (last.ok || last.stages_done >= 3)
    std::printf("at N = %ld: flatten + sort %.3f s wall (%.3f s cpu), peak RSS %.1f MB (target: well under 10 s and 4 GB)\n",
                last.n, last.stage[1].wall + last.stage[2].wall, last.stage[1].cpu + last.stage[2].cpu,
                last.max_rss_kb / 1024.0);
  else
    std::printf("at N = %ld: flatten + sort did not finish within %d s (target: well under 10 s)\n", last.n, timeout);
  bool all_ok = true;
  for (const Row& r : rows) all_ok &= r.ok != 0;
  return all_ok ? 0 : 1;
}
