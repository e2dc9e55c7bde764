// components/signal/sequencer.cc: the operator-cycle sequencer (MODELS.md B4's truck-loading V-cycle,
// A1's gait generator): a discrete segment index advanced by when-clauses on per-segment exit
// conditions, with per-segment output values (optionally ramped) from a table.
#include <cctype>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "components/signal/parts.h"
#include "components/signal/tables.h"

namespace netdae::components {

namespace {

using model::Component;
using model::ComponentContext;
using model::Domain;
using sym::Expr;

std::vector<std::string> SplitNames(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s + ",") {
    if (c == ',') {
      size_t b = cur.find_first_not_of(" \t"), e = cur.find_last_not_of(" \t");
      out.push_back(b == std::string::npos ? "" : cur.substr(b, e - b + 1));
      cur.clear();
    } else {
      cur += c;
    }
  }
  return out;
}

bool IsIdentifier(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  return true;
}

class Sequencer final : public Component {
 public:
  static constexpr std::string_view kType = "signal.Sequencer";
  static constexpr std::string_view kDoc =
      "Operator-cycle sequencer: segment 1, 2, ..., N in order; segment k ends when its exit condition input "
      "exit<k> becomes true (> 0.5) while it is active (an exit already true on entry ends the segment at "
      "once). Outputs per segment come from a table. Structural parameters (JSON): "
      "\"table\": [[y1, y2, ...] per segment] (N rows, M columns); "
      "\"names\": \"gear, N_des, lift\" (optional output port names, default y1..yM); "
      "\"ramp_to\": a table like \"table\" and \"ramp_time\": [s per segment] (optional: outputs ramp linearly "
      "from the table row to the ramp_to row over ramp_time after entry; 0 steps at once); "
      "\"cyclic\": true (default; after segment N go to \"restart\", default 1, and count a cycle) or false "
      "(stay in N); \"ntrack\": K (default 0: inputs track1..trackK whose change since segment entry is output "
      "as dtrack1..dtrackK, e.g. distance driven in the segment). Other outputs: segment (index), elapsed (time "
      "in the segment), cycles (completed cycles).";
  static constexpr std::string_view kEquations =
      "when segment == k and exit<k> > 0.5 then segment := next(k); t_entry := time; track_entry_i := track_i; "
      "(k = N: cycles := cycles + 1); elapsed = time - t_entry; dtrack_i = track_i - track_entry_i; "
      "y_j = table[segment][j] (+ (ramp_to[segment][j] - table[segment][j])*min(elapsed/ramp_time[segment], 1))";
  static constexpr std::string_view kSource =
      "MODELS.md B1/B4 (operator CycleSequencer of the wheel-loader thesis: segments with exit conditions and "
      "per-segment commands) and A1 (gait CycleSequencer); part C (CycleSequencer)";
  explicit Sequencer(ComponentContext& ctx) : Component(ctx) {
    const model::Table table = GetTable("table", {{0.0}}, "per-segment output values: one row per segment");
    const std::string names_text = GetString("names", "", "comma-separated output names (default y1, y2, ...)");
    const model::Table ramp_to = GetTable("ramp_to", {}, "per-segment values the outputs ramp to (optional)");
    const std::vector<double> ramp_time = GetVector("ramp_time", {}, "per-segment ramp durations [s]");
    const bool cyclic = GetBool("cyclic", true, "true: after the last segment restart at 'restart'");
    const double restart = GetNumber("restart", 1, "segment entered after the last one when cyclic");
    const double ntrack = GetNumber("ntrack", 0, "number of tracked inputs track1..");

    if (table.empty() || table[0].empty()) signal::Fail(context(), "table", "needs at least one row with one value");
    const size_t n = table.size(), m = table[0].size();
    for (size_t k = 0; k < n; ++k) {
      if (table[k].size() != m)
        signal::Fail(context(), "table", "row " + std::to_string(k) + " has " + std::to_string(table[k].size()) +
                                             " values, row 0 has " + std::to_string(m));
      for (double v : table[k])
        if (!std::isfinite(v)) signal::Fail(context(), "table", "row " + std::to_string(k) + " is not finite");
    }
    const bool ramps = !ramp_to.empty() || !ramp_time.empty();
    if (ramps) {
      if (ramp_to.size() != n) signal::Fail(context(), "ramp_to", "needs one row per segment (" + std::to_string(n) + ")");
      for (size_t k = 0; k < n; ++k)
        if (ramp_to[k].size() != m) signal::Fail(context(), "ramp_to", "row " + std::to_string(k) + " needs " + std::to_string(m) + " values");
      if (ramp_time.size() != n) signal::Fail(context(), "ramp_time", "needs one duration per segment (" + std::to_string(n) + ")");
      for (double T : ramp_time)
        if (!(T >= 0.0)) signal::Fail(context(), "ramp_time", "durations must be >= 0");
    }
    if (restart != std::floor(restart) || restart < 1 || restart > static_cast<double>(n))
      signal::Fail(context(), "restart", "must be a segment number from 1 to " + std::to_string(n));
    if (ntrack != std::floor(ntrack) || ntrack < 0 || ntrack > 1000)
      signal::Fail(context(), "ntrack", "must be a whole number >= 0");
    std::vector<std::string> names;
    if (names_text.empty()) {
      for (size_t j = 1; j <= m; ++j) names.push_back("y" + std::to_string(j));
    } else {
      names = SplitNames(names_text);
      if (names.size() != m)
        signal::Fail(context(), "names", "gives " + std::to_string(names.size()) + " names for " + std::to_string(m) +
                                             " table columns");
    }
    std::set<std::string> taken{"segment", "elapsed", "cycles"};
    for (size_t k = 1; k <= n; ++k) taken.insert("exit" + std::to_string(k));
    for (int i = 1; i <= static_cast<int>(ntrack); ++i) {
      taken.insert("track" + std::to_string(i));
      taken.insert("dtrack" + std::to_string(i));
    }
    for (const auto& name : names) {
      if (!IsIdentifier(name)) signal::Fail(context(), "names", "'" + name + "' is not a valid port name");
      if (!taken.insert(name).second) signal::Fail(context(), "names", "'" + name + "' is used twice or clashes with a port");
    }

    const Expr seg = DeclareVariable("seg", "1", "active segment", {.start = 1.0, .discrete = true});
    const Expr t_entry = DeclareVariable("t_entry", "s", "time the active segment was entered",
                                         {.start = 0.0, .discrete = true});
    const Expr n_cycles = DeclareVariable("n_cycles", "1", "completed cycles", {.start = 0.0, .discrete = true});
    std::vector<const model::Port*> exits, tracks;
    for (size_t k = 1; k <= n; ++k)
      exits.push_back(&DeclarePort("exit" + std::to_string(k), Domain::kRealInput,
                                   "exit condition of segment " + std::to_string(k) + " (0/1)"));
    std::vector<Expr> track_entry;
    for (int i = 1; i <= static_cast<int>(ntrack); ++i) {
      tracks.push_back(&DeclarePort("track" + std::to_string(i), Domain::kRealInput, "tracked signal"));
      track_entry.push_back(DeclareVariable("track_entry" + std::to_string(i), "1",
                                            "track" + std::to_string(i) + " when the segment was entered",
                                            {.start = 0.0, .discrete = true}));
    }
    const auto& segment = DeclarePort("segment", Domain::kRealOutput, "active segment (1..N)");
    const auto& elapsed = DeclarePort("elapsed", Domain::kRealOutput, "time in the active segment [s]");
    const auto& cycles = DeclarePort("cycles", Domain::kRealOutput, "completed cycles");
    AddEquation(segment.across == seg);
    AddEquation(elapsed.across == time() - t_entry);
    AddEquation(cycles.across == n_cycles);
    for (size_t i = 0; i < tracks.size(); ++i) {
      const auto& d = DeclarePort("dtrack" + std::to_string(i + 1), Domain::kRealOutput,
                                  "change of track" + std::to_string(i + 1) + " since segment entry");
      AddEquation(d.across == tracks[i]->across - track_entry[i]);
    }

    for (size_t k = 1; k <= n; ++k) {
      if (k == n && !cyclic) break;
      const double next = k < n ? static_cast<double>(k + 1) : restart;
      std::vector<std::pair<Expr, Expr>> assign{{seg, next}, {t_entry, time()}};
      for (size_t i = 0; i < tracks.size(); ++i) assign.emplace_back(track_entry[i], tracks[i]->across);
      if (k == n) assign.emplace_back(n_cycles, n_cycles + 1.0);
      AddWhen(sym::And(sym::Equal(seg, static_cast<double>(k)), exits[k - 1]->across > 0.5), std::move(assign), {},
              "when segment == " + std::to_string(k) + " and exit" + std::to_string(k) + " then segment := " +
                  std::to_string(static_cast<int>(next)));
    }

    // Per-segment values as a switch on the (integer) segment index: exact table values, no interpolation.
    auto per_segment = [&](auto value_of) {
      Expr e = value_of(n - 1);
      for (size_t k = n - 1; k-- > 0;) e = sym::IfThenElse(sym::Equal(seg, static_cast<double>(k + 1)), value_of(k), e);
      return e;
    };
    Expr fraction;
    if (ramps) {
      const Expr T = per_segment([&](size_t k) { return Expr(ramp_time[k]); });
      fraction = sym::min((time() - t_entry) / sym::max(T, 1e-12), 1.0);
    }
    for (size_t j = 0; j < m; ++j) {
      const auto& y = DeclarePort(names[j], Domain::kRealOutput, "column " + std::to_string(j + 1) + " of the table");
      const Expr v0 = per_segment([&](size_t k) { return Expr(table[k][j]); });
      if (!ramps) {
        AddEquation(y.across == v0);
      } else {
        const Expr v1 = per_segment([&](size_t k) { return Expr(ramp_to[k][j]); });
        AddEquation(y.across == v0 + (v1 - v0) * fraction);
      }
    }
  }
};

}  // namespace

void RegisterSignalSequencer(model::Registry& r) { r.Add<Sequencer>(); }

}  // namespace netdae::components
