// tests/integration/batch_test.cc: batch studies end to end: metrics, designs, study-file errors,
// the analytic answers of a full factorial, failing cases, a killed run resumed, -j and shards.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "solver/batch/design.h"
#include "solver/batch/metrics.h"
#include "solver/batch/runner.h"
#include "solver/batch/study.h"
#include "solver/batch/summary.h"
#include "tools/netdae/session.h"

extern char** environ;

namespace netdae::testing {
namespace {

namespace fs = std::filesystem;

std::string Data(const std::string& name) { return std::string(NETDAE_SOURCE_DIR) + "/tests/data/batch/" + name; }

// A fresh, empty directory for one test.
std::string FreshDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "netdae_batch_test" / name;
  fs::remove_all(dir);
  fs::create_directories(dir.parent_path());
  return dir.string();
}

struct CommandResult {
  int status = -1;
  std::string out;  // stdout and stderr together
};

CommandResult RunNetdae(const std::string& args) {
  const std::string cmd = std::string(NETDAE_BINARY) + " " + args + " 2>&1";
  CommandResult r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

// A summary.csv: header names and rows of fields.
struct Summary {
  std::vector<std::string> names;
  std::vector<std::vector<std::string>> rows;
  size_t Col(const std::string& prefix) const {
    for (size_t j = 0; j < names.size(); ++j)
      if (names[j] == prefix || names[j].rfind(prefix + " [", 0) == 0) return j;
    ADD_FAILURE() << "no column " << prefix;
    return 0;
  }
  double Num(size_t row, const std::string& col) const { return std::stod(rows[row][Col(col)]); }
  const std::string& Str(size_t row, const std::string& col) const { return rows[row][Col(col)]; }
};

Summary ReadSummary(const std::string& path) {
  Summary s;
  std::istringstream in(ReadFile(path));
  std::string line;
  if (std::getline(in, line)) s.names = batch::SplitCsvLine(line);
  while (std::getline(in, line)) s.rows.push_back(batch::SplitCsvLine(line));
  return s;
}

// The summary's text without the columns that differ from run to run (timings), and optionally
// more columns by name.
std::string WithoutTimings(const std::string& path, const std::set<std::string>& also = {}) {
  std::istringstream in(ReadFile(path));
  std::string line, out;
  std::vector<bool> keep;
  bool header = true;
  while (std::getline(in, line)) {
    const std::vector<std::string> f = batch::SplitCsvLine(line);
    if (header) {
      for (const std::string& n : f) {
        const bool timing = n.size() > 7 && n.compare(n.size() - 7, 7, "_time_s") == 0;
        keep.push_back(!timing && !also.count(n));
      }
      header = false;
    }
    for (size_t j = 0; j < f.size(); ++j)
      if (j < keep.size() && keep[j]) out += batch::CsvField(f[j]) + ",";
    out += "\n";
  }
  return out;
}

size_t CountRowFiles(const std::string& dir) {
  size_t n = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(fs::path(dir) / "cases", ec))
    if (e.path().extension() == ".row") ++n;
  return n;
}

// The library and a loader as `netdae batch` builds them, for studies run in-process.
struct InProcess {
  cli::Library lib = cli::Library::Load();
  batch::ModelLoader Loader(const batch::Study& study) const {
    return [this, &study](const std::vector<std::pair<std::string, std::string>>& sets) {
      netlist::LoadOptions lo;
      lo.sets = sets;
      cli::Session s = cli::OpenSession(lib, study.model, lo, /*compile=*/false);
      batch::SortedModel m;
      m.options = cli::RunOptionsOf(s.loaded.experiment);
      m.loaded = std::move(s.loaded);
      m.schedule = std::move(s.schedule);
      return m;
    };
  }
};

// ---- metrics ------------------------------------------------------------------------------------

double Eval(const std::string& expr, double from = -INFINITY, double to = INFINITY) {
  // x = t on t = 0, 0.5, ..., 4; y = (t - 2)^2.
  static const std::vector<double> t = {0, 0.5, 1, 1.5, 2, 2.5, 3, 3.5, 4};
  static const std::vector<double> x = t;
  static const std::vector<double> y = [] {
    std::vector<double> v;
    for (double ti : t) v.push_back((ti - 2) * (ti - 2));
    return v;
  }();
  const batch::MetricExpr m = batch::MetricExpr::Parse(expr);
  return m.Evaluate(
      t,
      [](const std::string& n) -> const std::vector<double>* {
        if (n == "a.x") return &x;
        if (n == "a.y") return &y;
        return nullptr;
      },
      from, to);
}

TEST(BatchMetrics, AggregatesOverTheWholeRunAndAWindow) {
  EXPECT_DOUBLE_EQ(Eval("max(a.x) - min(a.x)"), 4.0);
  EXPECT_DOUBLE_EQ(Eval("max(a.x)", 1, 2.9), 2.5);
  EXPECT_DOUBLE_EQ(Eval("final(a.x)"), 4.0);
  EXPECT_DOUBLE_EQ(Eval("initial(a.x)", 1.2, 4), 1.5);
  EXPECT_DOUBLE_EQ(Eval("integral(a.x)"), 8.0);  // trapezoids are exact on a line
  EXPECT_DOUBLE_EQ(Eval("mean(a.x)"), 2.0);
  EXPECT_DOUBLE_EQ(Eval("mean(a.x)", 1, 3), 2.0);
  EXPECT_NEAR(Eval("rms(a.x - 2)"), std::sqrt(1.375), 1e-12);  // trapezoidal mean of (t-2)^2 over [0, 4]
  EXPECT_DOUBLE_EQ(Eval("min(a.y)"), 0.0);
  EXPECT_DOUBLE_EQ(Eval("max(abs(a.x - 3))"), 3.0);
  EXPECT_DOUBLE_EQ(Eval("max(max(a.x, 1.7)) + 2^2^0 * -1"), 2.0);  // pointwise max inside; 2^(2^0) = 2
  EXPECT_DOUBLE_EQ(Eval("at(a.x, 1.25)"), 1.25);
  EXPECT_DOUBLE_EQ(Eval("mean(time)"), 2.0);
  EXPECT_DOUBLE_EQ(Eval("max(a.x - mean(a.x))"), 2.0);  // aggregates nest
}

TEST(BatchMetrics, FirstTimeInterpolatesARelationAndIsNanWhenItNeverHolds) {
  EXPECT_DOUBLE_EQ(Eval("first_time(a.x > 1.2)"), 1.2);  // between the samples at 1 and 1.5
  EXPECT_DOUBLE_EQ(Eval("first_time(a.x >= 0)"), 0.0);
  EXPECT_DOUBLE_EQ(Eval("first_time(a.x > 1.2 and a.y < 5)"), 1.5);  // not a relation: the sample
  // y = (t - 2)^2 is 1 at t = 1 and 0.25 at t = 1.5: y - 0.5 crosses zero 2/3 of the way.
  EXPECT_NEAR(Eval("first_time(a.y < 0.5)"), 4.0 / 3.0, 1e-12);
  EXPECT_TRUE(std::isnan(Eval("first_time(a.x > 10)")));
  EXPECT_DOUBLE_EQ(Eval("first_time(a.x > 1.2)", 2, 4), 2.0);  // holds at the window's start
}

TEST(BatchMetrics, MistakesAreReportedWithTheirColumn) {
  auto error = [](const std::string& text) -> std::pair<int, std::string> {
    try {
      batch::MetricExpr::Parse(text);
    } catch (const Error& e) {
      return {e.where().column, e.message()};
    }
    return {0, ""};
  };
  EXPECT_EQ(error("a.x").second.find("time series") != std::string::npos, true);
  auto [col, msg] = error("max(a.x) + foo(a.x)");
  EXPECT_EQ(col, 12);
  EXPECT_NE(msg.find("unknown function 'foo'"), std::string::npos) << msg;
  std::tie(col, msg) = error("max(a.x) -");
  EXPECT_EQ(col, 11);
  std::tie(col, msg) = error("mean(a.x, a.y)");
  EXPECT_NE(msg.find("takes 1 argument"), std::string::npos) << msg;
  std::tie(col, msg) = error("first_time(a.x < 1 < 2)");
  EXPECT_NE(msg.find("do not chain"), std::string::npos) << msg;
  EXPECT_EQ(batch::MetricExpr::Parse("max(engine.tau) - min(engine.tau)").names(),
            std::vector<std::string>({"engine.tau"}));
  // A window without samples is an error at evaluation.
  EXPECT_THROW(Eval("max(a.x)", 5, 6), Error);
}

// ---- designs ------------------------------------------------------------------------------------

TEST(BatchDesign, XoshiroMatchesTheReferenceStream) {
  // xoshiro256** seeded by splitmix64(42), as the reference C code gives it.
  batch::Xoshiro256 rng(42);
  EXPECT_EQ(rng.Next(), 0x15780b2e0c2ec716ULL);
  EXPECT_EQ(rng.Next(), 0x6104d9866d113a7eULL);
  EXPECT_EQ(rng.Next(), 0xae17533239e499a1ULL);
  EXPECT_NEAR(batch::NormalQuantile(0.975), 1.959963984540054, 1e-8);
  EXPECT_NEAR(batch::NormalQuantile(0.01), -2.326347874040841, 1e-8);
  EXPECT_DOUBLE_EQ(batch::NormalQuantile(0.5), 0.0);
}

batch::Study StudyFromText(const std::string& text, const units::UnitSystem& units) {
  return batch::ReadStudyText(text, Data("in_memory.json"), units);
}

TEST(BatchDesign, LatinHypercubePutsOneSampleInEveryStratumAndRepeatsWithItsSeed) {
  const auto units = units::UnitSystem::Load();
  const std::string text = R"({"netdae_study": 1, "model": "two_inertias.json",
    "factors": {"J1.J": {"range": [1, 3]}, "c": {"distribution": "normal", "mean": 100, "sd": 5, "unit": "N*m/rad"},
                "J2.J": [1, 2, 3, 4]},
    "design": {"type": "latin_hypercube", "samples": 8, "seed": 7}})";
  const auto cases = batch::GenerateCases(StudyFromText(text, *units));
  ASSERT_EQ(cases.size(), 8u);
  EXPECT_EQ(cases[0].id, "c0001");
  std::set<int> strata;
  std::map<std::string, int> levels;
  for (const auto& c : cases) {
    ASSERT_EQ(c.sets.size(), 3u);
    EXPECT_EQ(c.sets[0].first, "J1.J");
    strata.insert(static_cast<int>((c.sets[0].second.number - 1.0) / 2.0 * 8));
    EXPECT_NE(c.sets[1].second.text.find(" N*m/rad"), std::string::npos);
    ++levels[c.sets[2].second.text];
  }
  EXPECT_EQ(strata.size(), 8u);                                    // each eighth of [1, 3] exactly once
  for (const auto& [level, n] : levels) EXPECT_EQ(n, 2) << level;  // 8 samples over 4 levels
  const auto again = batch::GenerateCases(StudyFromText(text, *units));
  for (size_t i = 0; i < cases.size(); ++i) EXPECT_EQ(again[i].sets[1].second.text, cases[i].sets[1].second.text);
}

TEST(BatchDesign, OneAtATimeVariesEachFactorAroundTheBaseline) {
  const auto units = units::UnitSystem::Load();
  const auto cases = batch::GenerateCases(StudyFromText(R"({"netdae_study": 1, "model": "two_inertias.json",
    "factors": {"J1.J": {"values": [1, 2, 3], "baseline": 2}, "c": {"values": [50, 150]}},
    "design": "one_at_a_time",
    "cases": [{"id": "extra", "set": {"J2.J": 5}}]})",
                                                        *units));
  // baseline, J1.J = 1, 3 (2 is the baseline), c = 50, 150, then the written case.
  ASSERT_EQ(cases.size(), 6u);
  EXPECT_EQ(cases[0].sets.size(), 1u);
  EXPECT_EQ(cases[1].sets[0].second.text, "1");
  EXPECT_EQ(cases[2].sets[0].second.text, "3");
  EXPECT_EQ(cases[3].sets[0].second.text, "2");
  EXPECT_EQ(cases[3].sets[1].second.text, "50");
  EXPECT_EQ(cases[5].id, "extra");
}

// ---- study files --------------------------------------------------------------------------------

TEST(BatchStudy, MistakesNameTheirJsonPointer) {
  const auto units = units::UnitSystem::Load();
  auto message = [&](const std::string& text) -> std::string {
    try {
      StudyFromText(text, *units);
    } catch (const Error& e) {
      return e.what();
    }
    return "(no error)";
  };
  const std::string head = R"({"netdae_study": 1, "model": "two_inertias.json", )";
  EXPECT_NE(message(R"({"model": "two_inertias.json", "cases": [{}]})").find("missing \"netdae_study\""),
            std::string::npos);
  EXPECT_NE(message(head + R"("factor": {}})")
                .find("/factor: unknown key 'factor' in a study (did you mean "
                      "'factors'?)"),
            std::string::npos)
      << message(head + R"("factor": {}})");
  EXPECT_NE(message(head + R"("factors": {"J1.J": {"range": [1, 2], "cont": 3}}})").find("/factors/J1.J/cont"),
            std::string::npos);
  EXPECT_NE(message(head + R"("factors": {"J1.J": {"values": [1, {}]}}})").find("/factors/J1.J/values/1"),
            std::string::npos);
  EXPECT_NE(message(head + R"("factors": {"J1.J": {"range": [1, 2]}}})").find("latin_hypercube"), std::string::npos);
  EXPECT_NE(message(head + R"("factors": {"J1.J": [1]}, "design": {"type": "latin_hypercub"}})")
                .find("/design/type: unknown design 'latin_hypercub'"),
            std::string::npos);
  const std::string m = message(head + R"("cases": [{"id": "a"}], "metrics": {"m": "max(J1.w) +"}})");
  EXPECT_NE(m.find("/metrics/m: in metric 'm'"), std::string::npos) << m;
  EXPECT_NE(m.find(":1:"), std::string::npos) << m;  // line:column of the expression
  EXPECT_NE(message(head + R"("cases": [{"id": "a b"}]})").find("/cases/0/id"), std::string::npos);
  EXPECT_NE(message(R"({"netdae_study": 1, "model": "nowhere.json", "cases": [{}]})").find("/model: no netlist"),
            std::string::npos);
  EXPECT_NE(message(head + R"("cases": [{}], "experiment": {"stop": "2 kg"}})").find("/experiment/stop"),
            std::string::npos);
}

TEST(BatchStudy, PathsAndMetricsAreCheckedAgainstTheModelWithExitStatus2) {
  const std::string dir = FreshDir("bad_paths");
  fs::create_directories(dir);
  const std::string study = dir + "/study.json";
  std::ofstream(study) << R"({"netdae_study": 1, "model": ")" << Data("two_inertias.json")
                       << R"(", "factors": {"J1.JJ": [1, 2]}})";
  CommandResult r = RunNetdae("batch " + study + " -o " + dir + "/out -q");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("/factors/J1.JJ: the model has no parameter or structural value 'J1.JJ' (did you mean "
                       "'J1.J'?)"),
            std::string::npos)
      << r.out;
  std::ofstream(study) << R"({"netdae_study": 1, "model": ")" << Data("two_inertias.json")
                       << R"(", "factors": {"J1.J": ["1 bar"]}})";
  r = RunNetdae("batch " + study + " -o " + dir + "/out -q");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("/factors/J1.J/0: parameter 'J' of 'J1' (rotational.Inertia): unit 'bar' does not match"),
            std::string::npos)
      << r.out;
  std::ofstream(study) << R"({"netdae_study": 1, "model": ")" << Data("two_inertias.json")
                       << R"j(", "cases": [{}], "metrics": {"m": "max(J3.w)"}})j";
  r = RunNetdae("batch " + study + " -o " + dir + "/out -q");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("/metrics/m: metric 'm': the model has no variable 'J3.w'"), std::string::npos) << r.out;
}

// ---- runs ---------------------------------------------------------------------------------------

TEST(BatchRun, FullFactorialMatchesTheAnalyticAnswerInEveryRow) {
  const std::string dir = FreshDir("factorial");
  const CommandResult r = RunNetdae("batch " + Data("factorial.json") + " -o " + dir + " -j 2");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("9 cases: 9 run; 0 failed"), std::string::npos) << r.out;
  const Summary s = ReadSummary(dir + "/summary.csv");
  ASSERT_EQ(s.rows.size(), 9u);
  const double J2 = 2.0;
  std::set<std::pair<double, double>> seen;
  for (size_t i = 0; i < s.rows.size(); ++i) {
    EXPECT_EQ(s.Str(i, "status"), "ok") << s.Str(i, "error");
    EXPECT_EQ(s.Str(i, "model"), "shared");
    const double J1 = s.Num(i, "J1.J"), c = s.Num(i, "c");
    seen.insert({J1, c});
    const double omega = std::sqrt(c * (J1 + J2) / (J1 * J2));
    EXPECT_NEAR(s.Num(i, "omega") / omega, 1.0, 1e-5) << "J1 " << J1 << " c " << c;
    EXPECT_NEAR(s.Num(i, "w2_peak"), 2 * J1 / (J1 + J2), 2e-4 * 2 * J1 / (J1 + J2));
    EXPECT_NEAR(s.Num(i, "phi_swing") * omega / 2.0, 1.0, 2e-4);
    EXPECT_NEAR(s.Num(i, "w1_final"), (J1 + J2 * std::cos(omega * 1.0)) / (J1 + J2), 1e-5);
    EXPECT_GT(s.Num(i, "steps"), 10);
    EXPECT_TRUE(fs::exists(dir + "/cases/" + s.Str(i, "case") + ".csv"));
  }
  // The first factor varies slowest; c's range ends exactly at its end points.
  EXPECT_EQ(s.Str(0, "case"), "c0001");
  EXPECT_EQ(s.Num(0, "J1.J"), 0.5);
  EXPECT_EQ(s.Num(1, "c"), 250.0);
  EXPECT_EQ(s.Num(2, "c"), 400.0);
  EXPECT_EQ(s.Num(8, "J1.J"), 2.0);
  EXPECT_EQ(seen.size(), 9u);
  EXPECT_EQ(s.names[s.Col("omega")], "omega [rad/s]");
  EXPECT_EQ(s.names[s.Col("J1.J")], "J1.J [kg*m^2]");
  // No temporary file is left behind.
  for (const auto& e : fs::directory_iterator(dir + "/cases"))
    EXPECT_NE(e.path().filename().string()[0], '.') << e.path();
}

TEST(BatchRun, FailingCasesAreRecordedAndTheOthersComplete) {
  const std::string dir = FreshDir("failing");
  CommandResult r = RunNetdae("batch " + Data("failing.json") + " -o " + dir + " -j 2");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("netdae: case negative_inertia failed (parameter_error): --set J1.J=-1: parameter 'J' of "
                       "'J1' (rotational.Inertia) must be > 0, got -1"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("6 cases: 6 run; 3 failed"), std::string::npos) << r.out;
  const Summary s = ReadSummary(dir + "/summary.csv");
  ASSERT_EQ(s.rows.size(), 6u);
  std::map<std::string, size_t> row;
  for (size_t i = 0; i < s.rows.size(); ++i) row[s.Str(i, "case")] = i;
  EXPECT_EQ(s.Str(row["good_a"], "status"), "ok");
  EXPECT_EQ(s.Str(row["good_b"], "status"), "ok");
  EXPECT_EQ(s.Str(row["good_c"], "status"), "ok");
  EXPECT_EQ(s.Str(row["negative_inertia"], "status"), "parameter_error");
  EXPECT_EQ(s.Str(row["infinite_stiffness"], "status"), "build_error");
  EXPECT_NE(s.Str(row["infinite_stiffness"], "error").find("evaluates to inf"), std::string::npos);
  EXPECT_EQ(s.Str(row["too_short"], "status"), "metric_error");
  EXPECT_NE(s.Str(row["too_short"], "error").find("no recorded sample in the window"), std::string::npos);
  EXPECT_NEAR(s.Num(row["good_b"], "w2_peak"), 2 * 2.0 / 4.0, 1e-3);
  EXPECT_EQ(s.Num(row["good_c"], "t_end"), 0.5);
  EXPECT_EQ(s.Num(row["good_c"], "c"), 300);
  EXPECT_EQ(s.Str(row["infinite_stiffness"], "c"), "1/0");  // not a number: as written
  EXPECT_TRUE(fs::exists(dir + "/cases/negative_inertia.log"));
  EXPECT_FALSE(fs::exists(dir + "/cases/negative_inertia.csv"));
  EXPECT_TRUE(fs::exists(dir + "/cases/too_short.csv"));  // it ran; only its metric failed
  // Resuming a finished run runs nothing; --strict turns the recorded failures into status 1.
  const std::string before = WithoutTimings(dir + "/summary.csv");
  r = RunNetdae("batch " + Data("failing.json") + " -o " + dir + " --resume --strict");
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("0 run, 6 already done; 3 failed"), std::string::npos) << r.out;
  EXPECT_EQ(WithoutTimings(dir + "/summary.csv"), before);
  // Without --resume the directory is refused.
  r = RunNetdae("batch " + Data("failing.json") + " -o " + dir);
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("add --resume"), std::string::npos) << r.out;
  // And another study's directory is refused too.
  r = RunNetdae("batch " + Data("factorial.json") + " -o " + dir + " --resume");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("holds the results of another study"), std::string::npos) << r.out;
}

TEST(BatchRun, ResultsDoNotDependOnTheNumberOfJobs) {
  const std::string one = FreshDir("jobs1"), two = FreshDir("jobs2");
  ASSERT_EQ(RunNetdae("batch " + Data("factorial.json") + " -o " + one + " -j 1 -q").status, 0);
  ASSERT_EQ(RunNetdae("batch " + Data("factorial.json") + " -o " + two + " -j 2 -q").status, 0);
  EXPECT_EQ(WithoutTimings(one + "/summary.csv"), WithoutTimings(two + "/summary.csv"));
  EXPECT_EQ(ReadFile(one + "/cases/c0005.csv"), ReadFile(two + "/cases/c0005.csv"));
}

TEST(BatchRun, ShardsMergeToTheUnshardedSummary) {
  const std::string whole = FreshDir("whole"), shared = FreshDir("shards_shared");
  ASSERT_EQ(RunNetdae("batch " + Data("factorial.json") + " -o " + whole + " -q").status, 0);
  // Three shards writing into one directory (a shared file system), merged in place.
  for (int k = 1; k <= 3; ++k) {
    const CommandResult r =
        RunNetdae("batch " + Data("factorial.json") + " -o " + shared + " --shard " + std::to_string(k) + "/3 -j 1");
    ASSERT_EQ(r.status, 0) << r.out;
    EXPECT_NE(r.out.find("3 cases in shard " + std::to_string(k) + "/3 (of 9)"), std::string::npos) << r.out;
    EXPECT_TRUE(fs::exists(shared + "/summary-" + std::to_string(k) + "-of-3.csv"));
  }
  EXPECT_FALSE(fs::exists(shared + "/summary.csv"));
  CommandResult r = RunNetdae("batch --merge " + shared);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(WithoutTimings(shared + "/summary.csv"), WithoutTimings(whole + "/summary.csv"));

  // Two shards in their own directories, one of them copied without its cases/ (summary only).
  const std::string a = FreshDir("shard_a"), b = FreshDir("shard_b"), merged = FreshDir("merged");
  ASSERT_EQ(RunNetdae("batch " + Data("factorial.json") + " -o " + a + " --shard 1/2 -q").status, 0);
  r = RunNetdae("batch --merge " + a + " -o " + merged);
  EXPECT_EQ(r.status, 1) << r.out;  // shard 2 is missing
  EXPECT_NE(r.out.find("4 of 9 cases have no result"), std::string::npos) << r.out;
  ASSERT_EQ(RunNetdae("batch " + Data("factorial.json") + " -o " + b + " --shard 2/2 -q").status, 0);
  fs::remove_all(b + "/cases");
  r = RunNetdae("batch --merge " + a + " " + b + " -o " + merged);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(WithoutTimings(merged + "/summary.csv"), WithoutTimings(whole + "/summary.csv"));
  // Directories of different studies do not merge.
  const std::string other = FreshDir("other_study");
  ASSERT_EQ(RunNetdae("batch " + Data("failing.json") + " -o " + other + " -q").status, 0);
  r = RunNetdae("batch --merge " + a + " " + other + " -o " + merged);
  EXPECT_EQ(r.status, 2) << r.out;
}

TEST(BatchRun, AKilledRunResumesToTheIdenticalSummary) {
  const std::string reference = FreshDir("long_reference"), dir = FreshDir("long_killed");
  ASSERT_EQ(RunNetdae("batch " + Data("long.json") + " -o " + reference + " -j 2 -q").status, 0);

  // Start the command as a child and kill it (SIGKILL: no chance to clean up) once some cases are done.
  const std::string study = Data("long.json");
  std::vector<std::string> args = {NETDAE_BINARY, "batch", study, "-o", dir, "-j", "1", "-q"};
  std::vector<char*> argv;
  for (std::string& s : args) argv.push_back(s.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, NETDAE_BINARY, &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  bool exited = false;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (CountRowFiles(dir) < 3 && std::chrono::steady_clock::now() < deadline) {
    int st = 0;
    if (waitpid(pid, &st, WNOHANG) == pid) {
      exited = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ASSERT_FALSE(exited) << "the run finished before it could be killed: make tests/data/batch/long.json longer";
  kill(pid, SIGKILL);
  int st = 0;
  waitpid(pid, &st, 0);
  const size_t done = CountRowFiles(dir);
  EXPECT_GE(done, 3u);
  EXPECT_LT(done, 16u);
  EXPECT_FALSE(fs::exists(dir + "/summary.csv"));

  const CommandResult r = RunNetdae("batch " + study + " -o " + dir + " -j 2 --resume");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find(std::to_string(done) + " already done"), std::string::npos) << r.out;
  EXPECT_EQ(WithoutTimings(dir + "/summary.csv"), WithoutTimings(reference + "/summary.csv"));
  for (const auto& e : fs::directory_iterator(dir + "/cases"))
    EXPECT_NE(e.path().filename().string()[0], '.') << "left over: " << e.path();
  EXPECT_EQ(ReadFile(dir + "/cases/c0016.csv"), ReadFile(reference + "/cases/c0016.csv"));
}

TEST(BatchRun, SharingTheCompiledModelGivesWhatRebuildingEachCaseGives) {
  const std::string shared = FreshDir("reuse_shared"), rebuilt = FreshDir("reuse_rebuilt");
  ASSERT_EQ(RunNetdae("batch " + Data("factorial.json") + " -o " + shared + " -q").status, 0);
  ASSERT_EQ(RunNetdae("batch " + Data("factorial.json") + " -o " + rebuilt + " -q --rebuild-each").status, 0);
  EXPECT_EQ(ReadSummary(rebuilt + "/summary.csv").Str(0, "model"), "rebuilt");
  EXPECT_EQ(WithoutTimings(shared + "/summary.csv", {"model"}), WithoutTimings(rebuilt + "/summary.csv", {"model"}));
}

TEST(BatchRun, OneAtATimeWithTheExperimentAsAFactor) {
  const std::string dir = FreshDir("oat");
  const CommandResult r = RunNetdae("batch " + Data("oat_experiment.json") + " -o " + dir + " -q -j 2");
  ASSERT_EQ(r.status, 0) << r.out;
  const Summary s = ReadSummary(dir + "/summary.csv");
  ASSERT_EQ(s.rows.size(), 4u);  // the baseline, J1.J = 2, stop = 0.2 s, stop = 0.4 s
  EXPECT_EQ(s.names[s.Col("experiment.stop")], "experiment.stop [s]");
  const double expected[][3] = {{1, 0.3, 0.3}, {2, 0.3, 0.3}, {1, 0.2, 0.2}, {1, 0.4, 0.4}};
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(s.Num(i, "J1.J"), expected[i][0]) << i;
    EXPECT_EQ(s.Num(i, "experiment.stop"), expected[i][1]) << i;
    EXPECT_NEAR(s.Num(i, "t_last"), expected[i][2], 1e-12) << i;
    // J2.w = J1/(J1+J2) (1 - cos(omega t)) at t = 0.1 s.
    const double J1 = expected[i][0], omega = std::sqrt(100 * (J1 + 2) / (J1 * 2));
    EXPECT_NEAR(s.Num(i, "w2_at"), J1 / (J1 + 2) * (1 - std::cos(omega * 0.1)), 1e-6) << i;
  }
}

TEST(BatchRun, StructuralFactorsAreRebuiltOncePerStructure) {
  InProcess p;
  const batch::Study study = batch::ReadStudy(Data("structural.json"), *p.lib.units);
  batch::BatchOptions o;
  o.out_dir = FreshDir("structural");
  o.jobs = 2;
  const batch::BatchReport r = batch::RunStudy(study, p.Loader(study), *p.lib.units, o);
  EXPECT_EQ(r.ran, 6u);
  EXPECT_EQ(r.failed, 0u) << (r.failures.empty() ? "" : r.failures[0].message);
  EXPECT_EQ(r.structures, 2u);  // exact and filtered, each built once for its three inertias
  EXPECT_EQ(r.rebuilt, 6u);
  const Summary s = ReadSummary(r.summary_path);
  ASSERT_EQ(s.rows.size(), 6u);
  for (size_t i = 0; i < s.rows.size(); ++i) {
    EXPECT_EQ(s.Str(i, "model"), "rebuilt");
    // w = 2 sin(pi t) rad/s, so the torque into J is J * 2 pi cos(pi t): amplitude 2 pi J.
    const double J = s.Num(i, "J.J");
    const double expected = 2 * M_PI * J;
    const double tol = s.Str(i, "speed.exact") == "true" ? 1e-4 : 2e-2;  // the filter lags a little
    EXPECT_NEAR(s.Num(i, "tau_amplitude") / expected, 1.0, tol) << "case " << s.Str(i, "case");
    EXPECT_TRUE(fs::exists(o.out_dir + "/cases/" + s.Str(i, "case") + ".h5"));
  }
}

}  // namespace
}  // namespace netdae::testing
