// tools/netdae/check.cc: `netdae check MODEL.json [--blt]`: validate, sort and report the structure.
#include <iostream>

#include "solver/structure/sorter.h"
#include "tools/netdae/commands.h"
#include "tools/netdae/session.h"

namespace netdae::cli {

CLI::App* AddCheck(CLI::App& app, CheckArgs& args) {
  CLI::App* c = app.add_subcommand("check", "Validate a netlist and report its sorted structure.");
  c->add_option("model", args.model, "netlist (.json)")->required();
  c->add_flag("--blt", args.blt, "list the sorted blocks (variables, equation origin, explicit or torn)");
  c->add_option("--set", args.sets, "override a parameter: PATH=VALUE (repeatable)");
  c->footer("Example: netdae check examples/two_inertias.json --blt");
  return c;
}

int RunCheck(const CheckArgs& args) {
  const Library lib = Library::Load();
  netlist::LoadOptions lo;
  lo.sets = ParseSets(args.sets);
  const Session s = OpenSession(lib, args.model, lo, /*compile=*/false);
  PrintWarnings(s.loaded.warnings);
  const structure::ScheduleStats& st = s.schedule.stats;
  std::cout << "model: " << (s.loaded.name.empty() ? args.model : s.loaded.name) << "\n"
            << "components: " << s.loaded.flat.num_components << "\n"
            << "flat equations: " << st.flat_equations << "\n"
            << "flat variables: " << st.flat_variables << "\n"
            << "aliases removed: " << st.aliases_removed << "\n"
            << "explicit assignments: " << st.explicit_assignments << "\n"
            << "states: " << st.states << "\n"
            << "IDA algebraic variables: " << st.algebraic << "\n"
            << "index-reduction differentiations: " << st.differentiations << "\n"
            << "dummy derivatives: " << st.dummy_derivatives << "\n"
            << "algebraic blocks: " << st.algebraic_blocks << " (largest " << st.largest_block << ")\n";
  if (args.blt) {
    std::cout << "\nsorted blocks (evaluation order):\n";
    const auto& flat = s.loaded.flat;
    for (size_t b = 0; b < s.schedule.blocks.size(); ++b) {
      const structure::BlockInfo& info = s.schedule.blocks[b];
      std::cout << "  block " << b + 1 << (info.torn ? " [torn, " + std::to_string(info.tears.size()) + " tear]" : " [explicit]")
                << ": ";
      for (size_t i = 0; i < info.variables.size(); ++i)
        std::cout << (i ? ", " : "") << sym::ToString(sym::Expr(info.variables[i]));
      std::cout << "\n";
      for (int e : info.equations) std::cout << "      " << structure::DescribeEquation(flat, s.schedule, e) << "\n";
    }
  }
  return kExitOk;
}

}  // namespace netdae::cli
