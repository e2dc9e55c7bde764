// bench/batch_throughput.cc: batch throughput: a 40-case study on -j 2 against -j 1, and sharing
// the compiled model against rebuilding (load, sort, compile) it for every case.
//
// Usage: batch_throughput [CASES] [INERTIAS]   (defaults 40 and 30)
// The model is a generated chain of INERTIAS inertias and springs (big enough that building it
// costs something); the study sweeps the first inertia and the spring stiffness.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "solver/batch/runner.h"
#include "solver/batch/study.h"
#include "tools/netdae/session.h"

namespace {

namespace fs = std::filesystem;
using namespace netdae;

std::string ChainNetlist(int n) {
  std::ostringstream os;
  os << "{\"netdae\": 1, \"name\": \"chain of " << n << " inertias\", \"parameters\": {\"c\": \"1e4 N*m/rad\"},\n"
     << "\"components\": {\n";
  for (int i = 0; i < n; ++i) {
    os << "  \"J" << i << "\": {\"type\": \"rotational.Inertia\", \"params\": {\"J\": " << (1.0 + 0.01 * i) << "}"
       << (i == 0 ? ", \"start\": {\"phi\": 0, \"w\": 10}" : ", \"start\": {\"phi\": 0, \"w\": 0}") << "},\n";
  }
  for (int i = 0; i + 1 < n; ++i)
    os << "  \"s" << i << "\": {\"type\": \"rotational.SpringDamper\", \"params\": {\"c\": \"c\", \"d\": 2}}"
       << (i + 2 < n ? "," : "") << "\n";
  os << "},\n\"connections\": [\n";
  for (int i = 0; i + 1 < n; ++i) {
    os << "  [\"J" << i << ".flange_b\", \"s" << i << ".flange_a\"], [\"s" << i << ".flange_b\", \"J" << i + 1
       << ".flange_a\"]" << (i + 2 < n ? "," : "") << "\n";
  }
  os << "],\n\"experiment\": {\"stop\": 1, \"interval\": 0.01, \"rtol\": 1e-6},\n\"outputs\": [\"J0.w\", \"J" << n - 1
     << ".w\"]}\n";
  return os.str();
}

std::string Study(int cases, int n) {
  // cases = 8 levels of J0.J times cases/8 levels of c (rounded up to a multiple of 8).
  const int c_levels = (cases + 7) / 8;
  std::ostringstream os;
  os << "{\"netdae_study\": 1, \"model\": \"chain.json\", \"results\": \"none\",\n"
     << " \"factors\": {\"J0.J\": {\"range\": [0.5, 2], \"count\": 8},"
     << " \"c\": {\"range\": [5e3, 2e4], \"count\": " << c_levels << "}},\n"
     << " \"metrics\": {\"w_end\": \"final(J" << n - 1 << ".w)\", \"w_peak\": \"max(J" << n - 1 << ".w)\"}}\n";
  return os.str();
}

std::string Strip(const std::string& path) {
  // The summary without its timing columns (the last four).
  std::ifstream in(path);
  std::string line, out;
  while (std::getline(in, line)) {
    for (int k = 0; k < 4; ++k) line = line.substr(0, line.rfind(','));
    const auto model = line.find(",shared,") != std::string::npos ? line.find(",shared,") : line.find(",rebuilt,");
    if (model != std::string::npos) line.erase(model, line.find(',', model + 1) - model);
    out += line + "\n";
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const int cases = argc > 1 ? std::atoi(argv[1]) : 40;
  const int inertias = argc > 2 ? std::atoi(argv[2]) : 30;
  const fs::path dir = fs::temp_directory_path() / "netdae_batch_bench";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "chain.json") << ChainNetlist(inertias);
  std::ofstream(dir / "study.json") << Study(cases, inertias);

  const cli::Library lib = cli::Library::Load();
  const batch::Study study = batch::ReadStudy((dir / "study.json").string(), *lib.units);
  const batch::ModelLoader loader = [&](const std::vector<std::pair<std::string, std::string>>& sets) {
    netlist::LoadOptions lo;
    lo.sets = sets;
    cli::Session s = cli::OpenSession(lib, study.model, lo, /*compile=*/false);
    batch::SortedModel m;
    m.options = cli::RunOptionsOf(s.loaded.experiment);
    m.loaded = std::move(s.loaded);
    m.schedule = std::move(s.schedule);
    return m;
  };
  auto run = [&](const std::string& name, int jobs, bool rebuild) {
    batch::BatchOptions o;
    o.out_dir = (dir / name).string();
    o.jobs = jobs;
    o.rebuild_each = rebuild;
    const auto t0 = std::chrono::steady_clock::now();
    const batch::BatchReport r = batch::RunStudy(study, loader, *lib.units, o);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("  %-28s %3zu cases (%zu failed) in %7.3f s: %7.2f cases/s (base build %.3f s)\n", name.c_str(), r.ran,
                r.failed, s, double(r.ran) / s, r.base_build_seconds);
    return s;
  };
  std::printf("batch throughput: chain of %d inertias, %d cases, %u hardware threads\n", inertias,
              8 * ((cases + 7) / 8), std::thread::hardware_concurrency());
  const double j1 = run("shared_j1", 1, false);
  const double j2 = run("shared_j2", 2, false);
  const double rebuild = run("rebuild_each_j1", 1, true);
  std::printf("-j 2 vs -j 1: %.2fx the throughput\n", j1 / j2);
  std::printf("sharing the compiled model vs rebuilding each case (-j 1): %.2fx faster (%.1f ms saved per case)\n",
              rebuild / j1, 1e3 * (rebuild - j1) / (8 * ((cases + 7) / 8)));
  const bool same =
      Strip((dir / "shared_j1/summary.csv").string()) == Strip((dir / "shared_j2/summary.csv").string()) &&
      Strip((dir / "shared_j1/summary.csv").string()) == Strip((dir / "rebuild_each_j1/summary.csv").string());
  std::printf("summaries identical apart from timings and the model column: %s\n", same ? "yes" : "NO");
  return same ? 0 : 1;
}
