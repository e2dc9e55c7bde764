// tools/netdae/init.cc: `netdae init MODEL.json [--trace]`: initialization only, with its report.
#include <cmath>
#include <iomanip>
#include <iostream>

#include "solver/run/initializer.h"
#include "tools/netdae/commands.h"
#include "tools/netdae/session.h"

namespace netdae::cli {

CLI::App* AddInit(CLI::App& app, InitArgs& args) {
  CLI::App* c = app.add_subcommand("init", "Initialize a model (consistent values at the start time) and report.");
  c->add_option("model", args.model, "netlist (.json)")->required();
  c->add_flag("--trace", args.trace, "report every initialization pass: equations, unknowns, residuals");
  c->add_option("--set", args.sets, "override a parameter: PATH=VALUE (repeatable)");
  c->footer("Example: netdae init examples/two_inertias.json --trace");
  return c;
}

int RunInit(const InitArgs& args) {
  const Library lib = Library::Load();
  netlist::LoadOptions lo;
  lo.sets = ParseSets(args.sets);
  const Session s = OpenSession(lib, args.model, lo, /*compile=*/true);
  PrintWarnings(s.loaded.warnings);
  const run::RunOptions ro = RunOptionsOf(s.loaded.experiment);
  const run::InitReport rep = run::Initialize(s.compiled, s.loaded.parameter_values, ro);
  if (args.trace || !rep.ok) std::cout << rep.Format();
  if (!rep.ok) return kExitSimFailure;
  std::cout << "initialized at t = " << ro.start << " s:\n";
  const auto& names = s.compiled->unknown_names();
  for (size_t i = 0; i < names.size(); ++i) {
    std::cout << "  " << std::left << std::setw(32) << names[i] << " " << std::setprecision(10) << rep.y[i];
    if (i < static_cast<size_t>(s.compiled->NumStates()))
      std::cout << "   (der = " << rep.yp[i] << ")";
    std::cout << "\n";
  }
  return kExitOk;
}

}  // namespace netdae::cli
