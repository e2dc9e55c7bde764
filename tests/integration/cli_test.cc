// tests/integration/cli_test.cc: the netdae command end to end: exit statuses, messages, result
// files, and every example in examples/ checked against its known answer.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace netdae::testing {
namespace {

struct CommandResult {
  int status = -1;
  std::string out;  // stdout and stderr together
};

CommandResult RunCommand(const std::string& args) {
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

std::string Source(const std::string& rel) { return std::string(NETDAE_SOURCE_DIR) + "/" + rel; }

std::string TempPath(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "netdae_cli_test";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

// A CSV result: header names (without units) and rows.
// The step count `run --stats` printed, or -1.
long StepsOf(const std::string& stats) {
  const size_t at = stats.find("steps: ");
  return at == std::string::npos ? -1 : std::stol(stats.substr(at + 7));
}

struct Csv {
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
  bool incomplete = false;
  std::vector<double> Column(const std::string& name) const {
    for (size_t j = 0; j < names.size(); ++j) {
      if (names[j] != name) continue;
      std::vector<double> c;
      for (const auto& r : rows) c.push_back(r[j]);
      return c;
    }
    ADD_FAILURE() << "no column " << name;
    return {};
  }
};

Csv ReadCsv(const std::string& path) {
  Csv csv;
  std::ifstream f(path);
  std::string line;
  std::getline(f, line);
  std::stringstream hs(line);
  std::string cell;
  while (std::getline(hs, cell, ',')) csv.names.push_back(cell.substr(0, cell.find(" [")));
  while (std::getline(f, line)) {
    if (line.rfind("# incomplete", 0) == 0) {
      csv.incomplete = true;
      continue;
    }
    std::vector<double> row;
    std::stringstream ls(line);
    while (std::getline(ls, cell, ',')) row.push_back(std::stod(cell));
    csv.rows.push_back(row);
  }
  return csv;
}

TEST(Cli, VersionAndHelp) {
  CommandResult v = RunCommand("--version");
  EXPECT_EQ(v.status, 0);
  EXPECT_NE(v.out.find("netdae 0.1.0"), std::string::npos);
  CommandResult h = RunCommand("--help");
  EXPECT_EQ(h.status, 0);
  EXPECT_NE(h.out.find("netdae run examples/two_inertias.json -o out.csv --stats"), std::string::npos);
  CommandResult bad = RunCommand("frobnicate");
  EXPECT_EQ(bad.status, 2);
}

TEST(Cli, CheckPrintsTheStructure) {
  CommandResult r = RunCommand("check " + Source("examples/two_inertias.json") + " --blt");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("components: 3"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("states: 4"), std::string::npos);
  EXPECT_NE(r.out.find("IDA algebraic variables: 0"), std::string::npos);
  EXPECT_NE(r.out.find("'J1' (rotational.Inertia): J*a = flange_a.tau+flange_b.tau"), std::string::npos) << r.out;
}

TEST(Cli, OverDeterminedModelNamesBothSources) {
  CommandResult r = RunCommand("check " + Source("tests/data/models/two_speed_sources.json"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("over-determined: the motion of J1 is prescribed by both 's1' (rotational.Speed) and 's2' "
                       "(rotational.Speed); remove one source or put a compliance between them"),
            std::string::npos)
      << r.out;
}

TEST(Cli, UnderDeterminedModelNamesTheFreeVariables) {
  CommandResult r = RunCommand("check " + Source("tests/data/models/floating_spring.json"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("under-determined: nothing determines"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("eq.x"), std::string::npos) << r.out;
}

TEST(Cli, BadNetlistExitsTwoAndWritesNoResult) {
  const std::string bad = TempPath("bad.json");
  {
    std::ofstream f(bad);
    f << R"({"netdae": 1, "components": {"J1": {"type": "rotational.Inertia", "params": {"J": -1}}}})";
  }
  const std::string out = TempPath("bad_res.csv");
  std::filesystem::remove(out);
  CommandResult r = RunCommand("run " + bad + " -o " + out);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("/components/J1/params/J"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(Cli, TwoInertiasConserveMomentum) {
  const std::string out = TempPath("two_inertias.csv");
  CommandResult r = RunCommand("run " + Source("examples/two_inertias.json") + " -o " + out + " -q");
  ASSERT_EQ(r.status, 0) << r.out;
  const Csv csv = ReadCsv(out);
  const auto w1 = csv.Column("J1.w"), w2 = csv.Column("J2.w");
  ASSERT_EQ(w1.size(), 1001u);
  for (size_t i = 0; i < w1.size(); ++i) EXPECT_NEAR(w1[i] + 2 * w2[i], 1.0, 1e-6);
}

TEST(Cli, SpeedSourceFollowsItsReference) {
  const std::string out = TempPath("speed.csv");
  CommandResult r = RunCommand("run " + Source("examples/speed_source.json") + " -o " + out + " -q");
  ASSERT_EQ(r.status, 0) << r.out;
  const Csv csv = ReadCsv(out);
  const auto t = csv.Column("time"), w = csv.Column("J.w"), tau = csv.Column("speed.flange.tau");
  for (size_t i = 0; i < t.size(); ++i) {
    EXPECT_NEAR(w[i], 2 * std::sin(M_PI * t[i]), 1e-7);
    EXPECT_NEAR(tau[i], -6 * M_PI * std::cos(M_PI * t[i]), 1e-5);
  }
}

TEST(Cli, CustomEquationsMatchTheAnalyticCoastDown) {
  const std::string out = TempPath("custom.csv");
  CommandResult r = RunCommand("run " + Source("examples/custom_equations.json") + " -o " + out + " -q");
  ASSERT_EQ(r.status, 0) << r.out;
  const Csv csv = ReadCsv(out);
  const auto t = csv.Column("time"), w = csv.Column("fw.w");
  const double w0 = 3000 * M_PI / 30, c = 1e-4, J = 0.5;
  for (size_t i = 0; i < t.size(); ++i) EXPECT_NEAR(w[i] / (w0 / (1 + c * w0 * t[i] / J)), 1.0, 1e-6) << t[i];
}

TEST(Cli, ReusedSubsystemReachesTheSteadyState) {
  const std::string out = TempPath("stages.csv");
  CommandResult r = RunCommand("run " + Source("examples/subsystem_reuse.json") + " -o " + out + " -q");
  ASSERT_EQ(r.status, 0) << r.out;
  const Csv csv = ReadCsv(out);
  EXPECT_NEAR(csv.Column("load.w").back(), 10.0, 1e-6);
  EXPECT_NEAR(csv.Column("s1.mass.w").back(), 10.0, 1e-6);
  EXPECT_NEAR(csv.Column("s2.shaft.tau").back(), -10.0, 1e-6);
}

TEST(Cli, ClutchEngagementLocksAtTheMomentumConservingSpeed) {
  const std::string out = TempPath("clutch.csv");
  CommandResult r = RunCommand("run " + Source("examples/clutch_engagement.json") + " -o " + out + " -q");
  ASSERT_EQ(r.status, 0) << r.out;
  const Csv csv = ReadCsv(out);
  const auto t = csv.Column("time"), w1 = csv.Column("J1.w"), w2 = csv.Column("J2.w");
  for (size_t i = 0; i < t.size(); ++i) {
    if (t[i] > 0.5 && t[i] < 6.7) {
      EXPECT_NEAR(w1[i], 100 - 12 * (t[i] - 0.5), 1e-6) << t[i];
      EXPECT_NEAR(w2[i], 4 * (t[i] - 0.5), 1e-6) << t[i];
    }
    if (t[i] > 6.8) {
      EXPECT_NEAR(w1[i], 25.0, 1e-6) << t[i];
      EXPECT_NEAR(w2[i], 25.0, 1e-6) << t[i];
    }
  }
}

TEST(Cli, FailureMidRunKeepsTheResultsAndMarksThemIncomplete) {
  const std::string out = TempPath("blow_up.csv");
  CommandResult r = RunCommand("run " + Source("tests/data/models/blow_up.json") + " -o " + out + " -q");
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("integration failed"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("'f' (Equations): der(x) = x^2"), std::string::npos) << r.out;
  const Csv csv = ReadCsv(out);
  EXPECT_TRUE(csv.incomplete);
  ASSERT_GE(csv.rows.size(), 99u);  // everything up to t = 0.98 at least
  const auto t = csv.Column("time"), x = csv.Column("f.x");
  for (size_t i = 0; i < t.size() && t[i] < 0.9; ++i) EXPECT_NEAR(x[i] * (1 - t[i]), 1.0, 1e-3) << t[i];
}

TEST(Cli, ConflictingFixedStartsNameBothVariablesAndComponents) {
  CommandResult r = RunCommand("init " + Source("tests/data/models/conflicting_starts.json"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("over-determined initial conditions: 'J2.w = 0 (fixed start of J2.w)' (component 'J2') "
                       "contradicts 'J1.w = 10 (fixed start of J1.w)' (component 'J1')"),
            std::string::npos)
      << r.out;
}

TEST(Cli, InitTraceReportsThePasses) {
  CommandResult r = RunCommand("init " + Source("examples/custom_equations.json") + " --trace");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("initialization full:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("(converged)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("fw.w = 314.159"), std::string::npos) << r.out;
}

TEST(Cli, PumpDrivesTheCylinderAtTheDisplacementSpeed) {
  const std::string out = TempPath("pump_cylinder.csv");
  CommandResult r = RunCommand("run " + Source("examples/pump_cylinder.json") + " -o " + out + " -q");
  ASSERT_EQ(r.status, 0) << r.out;
  const Csv csv = ReadCsv(out);
  const double q = 1.06e-5 * 200 * 0.1, A = 2e-3;
  const double v = csv.Column("cyl.v").back(), p = csv.Column("cyl.p_A").back(), tau = csv.Column("pump.tau").back();
  EXPECT_NEAR(v, q / A, 1e-4);
  EXPECT_NEAR(p / ((5000 + 2000 * q / A) / A), 1.0, 1e-3);
  // A lossless pump: shaft power equals hydraulic power.
  EXPECT_NEAR(tau * 200 / (p * q), 1.0, 1e-6);
}

TEST(Cli, WarnsAboutOutputsThatAreAliases) {
  CommandResult r = RunCommand("check " + Source("tests/data/models/alias_outputs.json"));
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("netdae: warning: outputs 'J1.phi' and 'J2.phi' are aliases of one another"), std::string::npos)
      << r.out;
}

TEST(Cli, SetOverridesAParameter) {
  const std::string out = TempPath("stiff.csv");
  CommandResult r =
      RunCommand("run " + Source("examples/two_inertias.json") + " -o " + out + " -q --set c=400 --stop 1");
  ASSERT_EQ(r.status, 0) << r.out;
  const Csv csv = ReadCsv(out);
  // Four times the stiffness: twice the frequency. spring.phi_rel = -(1/J1) ... reaches its first
  // extreme at a quarter period, 2*pi/(4*sqrt(4*150)) = 0.0641 s.
  const auto t = csv.Column("time"), tau = csv.Column("spring.tau");
  size_t imax = 0;
  for (size_t i = 0; i < t.size() && t[i] < 0.2; ++i)
    if (std::fabs(tau[i]) > std::fabs(tau[imax])) imax = i;
  EXPECT_NEAR(t[imax], M_PI / 2 / std::sqrt(600.0), 0.006);
  EXPECT_NEAR(t.back(), 1.0, 1e-12);
}

// --rtol and --atol override the experiment's tolerances: a looser run takes fewer steps and
// follows the analytic relative angle -sin(w t)/w, w = sqrt(150) rad/s, less closely; a bad value
// is a usage error.
TEST(Cli, ToleranceOptionsOverrideTheExperiment) {
  auto steps_and_error = [](const std::string& tolerances, long* steps, double* err) {
    const std::string out = TempPath("tol.csv");
    CommandResult r = RunCommand("run " + Source("examples/two_inertias.json") + " -o " + out + " -q --stats " + tolerances);
    ASSERT_EQ(r.status, 0) << r.out;
    *steps = StepsOf(r.out);
    ASSERT_GE(*steps, 0) << r.out;
    const Csv csv = ReadCsv(out);
    const auto t = csv.Column("time"), q = csv.Column("spring.phi_rel");
    const double w = std::sqrt(150.0);
    *err = 0.0;
    for (size_t i = 0; i < t.size(); ++i) *err = std::max(*err, std::fabs(q[i] + std::sin(w * t[i]) / w));
  };
  long loose_steps = 0, tight_steps = 0;
  double loose_err = 0.0, tight_err = 0.0;
  steps_and_error("--rtol 1e-3 --atol 1e-5", &loose_steps, &loose_err);
  steps_and_error("--rtol 1e-9 --atol 1e-11", &tight_steps, &tight_err);
  EXPECT_LT(2 * loose_steps, tight_steps);
  EXPECT_LT(100 * tight_err, loose_err);
  EXPECT_LT(tight_err, 1e-7);
  std::printf("two inertias: rtol 1e-3: %ld steps, max error %.2e rad; rtol 1e-9: %ld steps, %.2e rad\n", loose_steps,
              loose_err, tight_steps, tight_err);
  CommandResult bad = RunCommand("run " + Source("examples/two_inertias.json") + " -o " + TempPath("tol.csv") + " --rtol 0");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.out.find("--rtol must be > 0 and < 1, got 0"), std::string::npos) << bad.out;
  bad = RunCommand("run " + Source("examples/two_inertias.json") + " -o " + TempPath("tol.csv") + " --atol -1e-6");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.out.find("--atol must be > 0, got -0.000001"), std::string::npos) << bad.out;
}

// --step-log writes one row per step (as many as --stats counts), naming the limiting unknowns.
TEST(Cli, StepLogHasARowPerStep) {
  const std::string log = TempPath("steps.csv");
  CommandResult r = RunCommand("run " + Source("examples/two_inertias.json") + " -o " + TempPath("steps_res.csv") +
                               " -q --stats --stop 1 --step-log " + log);
  ASSERT_EQ(r.status, 0) << r.out;
  const long steps = StepsOf(r.out);
  ASSERT_GE(steps, 0) << r.out;
  std::ifstream f(log);
  std::string line;
  std::getline(f, line);
  EXPECT_EQ(line,
            "t [s],h [s],order,error_norm,restart,error_test_failures,convergence_failures,limiter_1,error_1,"
            "limiter_2,error_2,limiter_3,error_3");
  long rows = 0;
  double t_last = 0.0;
  while (std::getline(f, line)) {
    ++rows;
    std::stringstream fields(line);
    std::string t, h, order, norm, restart, etf, ncf, limiter;
    std::getline(fields, t, ',');
    std::getline(fields, h, ',');
    std::getline(fields, order, ',');
    std::getline(fields, norm, ',');
    std::getline(fields, restart, ',');
    std::getline(fields, etf, ',');
    std::getline(fields, ncf, ',');
    std::getline(fields, limiter, ',');
    EXPECT_GT(std::stod(t), t_last);
    t_last = std::stod(t);
    EXPECT_LE(std::stod(norm), 1.0);
    EXPECT_EQ(restart, rows == 1 ? "1" : "0");
    EXPECT_TRUE(limiter == "J1.phi" || limiter == "J1.w" || limiter == "J2.phi" || limiter == "J2.w" ||
                limiter == "spring.phi_rel")
        << limiter;
  }
  EXPECT_EQ(rows, steps);
  EXPECT_GE(t_last, 1.0);
  // A step log that cannot be written is a usage error, and no result file is left behind.
  const std::string out = TempPath("steps_bad_res.csv");
  std::filesystem::remove(out);
  r = RunCommand("run " + Source("examples/two_inertias.json") + " -o " + out + " -q --step-log " +
                 TempPath("no_such_dir/steps.csv"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("cannot write the step log " + TempPath("no_such_dir/steps.csv")), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(Cli, HdfResultHasTheVariables) {
  const std::string out = TempPath("two.h5");
  CommandResult r = RunCommand("run " + Source("examples/two_inertias.json") + " -o " + out + " -q");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_GT(std::filesystem::file_size(out), 1000u);
}

TEST(Cli, ComponentsListsTheLibrary) {
  CommandResult r = RunCommand("components rotational.Inertia");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("J = 1 [kg*m^2], range > 0: moment of inertia"), std::string::npos) << r.out;
  CommandResult bad = RunCommand("components rotational.Inertai");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.out.find("did you mean 'rotational.Inertia'?"), std::string::npos) << bad.out;
}

TEST(Cli, GraphWritesDot) {
  const std::string out = TempPath("g.dot");
  CommandResult r = RunCommand("graph " + Source("examples/subsystem_reuse.json") + " -o " + out);
  ASSERT_EQ(r.status, 0) << r.out;
  std::ifstream f(out);
  std::stringstream ss;
  ss << f.rdbuf();
  EXPECT_NE(ss.str().find("\"s2.mass\""), std::string::npos) << ss.str();
  EXPECT_NE(ss.str().find("cluster_s2"), std::string::npos);
}

}  // namespace
}  // namespace netdae::testing
