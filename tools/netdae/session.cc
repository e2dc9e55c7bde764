// tools/netdae/session.cc: netlist -> loaded -> sorted -> compiled, timed.
#include "tools/netdae/session.h"

#include <chrono>
#include <iostream>
#include <map>

#include "components/register_all.h"
#include "solver/structure/sorter.h"

namespace netdae::cli {

namespace {
double Since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

Library Library::Load() {
  Library lib;
  components::RegisterAll(lib.registry);
  lib.units = units::UnitSystem::Load();
  return lib;
}

Session OpenSession(const Library& lib, const std::string& path, const netlist::LoadOptions& options, bool compile) {
  Session s;
  auto t0 = std::chrono::steady_clock::now();
  s.loaded = netlist::LoadModel(path, lib.registry, *lib.units, options);
  s.load_seconds = Since(t0);
  t0 = std::chrono::steady_clock::now();
  try {
    s.schedule = structure::Sort(s.loaded.flat);
  } catch (const Error& e) {
    throw e.WithLocation(Location{.file = path});
  }
  s.sort_seconds = Since(t0);
  // Recorded outputs that the sorter found to be the same variable (up to scale and offset).
  {
    std::map<const sym::Node*, std::string> first;
    for (const auto& name : s.loaded.outputs) {
      const sym::Expr v = s.loaded.ctx->FindVariable(name);
      if (v.IsBare()) continue;
      const sym::Expr r = structure::Resolve(s.schedule.aliases, v.node());
      std::vector<const sym::Node*> u;
      sym::CollectUnknowns(r, u);
      if (u.size() != 1) continue;
      auto [it, fresh] = first.emplace(u[0], name);
      if (!fresh)
        s.loaded.warnings.push_back("outputs '" + it->second + "' and '" + name +
                                    "' are aliases of one another (the same variable up to sign, scale or offset)");
    }
  }
  if (compile) {
    t0 = std::chrono::steady_clock::now();
    s.compiled = compile::CompiledModel::Compile(s.loaded.flat, s.schedule, s.loaded.outputs);
    s.compile_seconds = Since(t0);
  }
  return s;
}

run::RunOptions RunOptionsOf(const netlist::Experiment& e) {
  run::RunOptions o;
  o.start = e.start;
  o.stop = e.stop;
  o.interval = e.interval;
  o.times = e.times;
  o.rtol = e.rtol;
  o.atol = e.atol;
  o.max_step = e.max_step;
  return o;
}

void PrintError(const std::string& what) { std::cerr << "netdae: error: " << what << "\n"; }

void PrintWarnings(const std::vector<std::string>& warnings) {
  for (const auto& w : warnings) std::cerr << "netdae: warning: " << w << "\n";
}

}  // namespace netdae::cli
