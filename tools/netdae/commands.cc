// tools/netdae/commands.cc: builds the CLI11 application and dispatches to the subcommands.
#include "tools/netdae/commands.h"

#include <iostream>

#include "core/base/error.h"
#include "core/netlist/loader.h"
#include "tools/netdae/session.h"

namespace netdae::cli {

std::vector<std::pair<std::string, std::string>> ParseSets(const std::vector<std::string>& sets) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& s : sets) out.push_back(netlist::ParseSetArgument(s));
  return out;
}

int Main(int argc, char** argv) {
  CLI::App app{"netdae: acausal DAE component models from JSON netlists, sorted symbolically and "
               "integrated with SUNDIALS IDA and KLU.\n"};
  app.set_version_flag("--version", std::string("netdae ") + NETDAE_VERSION);
  app.require_subcommand(1);
  app.footer(
      "Examples:\n"
      "  netdae check examples/two_inertias.json --blt\n"
      "  netdae run examples/two_inertias.json -o out.csv --stats\n"
      "  netdae init examples/two_inertias.json --trace\n"
      "  netdae components rotational.Inertia\n"
      "  netdae graph examples/two_inertias.json -o model.svg\n"
      "  netdae batch study.json -o runs/study -j 8\n"
      "Exit status: 0 success, 1 simulation or initialization failure, 2 bad input or usage.");
  CheckArgs check;
  RunArgs run;
  InitArgs init;
  ComponentsArgs components;
  GraphArgs graph;
  BatchArgs batch;
  CLI::App* c_check = AddCheck(app, check);
  CLI::App* c_run = AddRun(app, run);
  CLI::App* c_init = AddInit(app, init);
  CLI::App* c_components = AddComponents(app, components);
  CLI::App* c_graph = AddGraph(app, graph);
  CLI::App* c_batch = AddBatch(app, batch);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? kExitOk : kExitBadInput;
  }
  try {
    if (c_check->parsed()) return RunCheck(check);
    if (c_run->parsed()) return RunRun(run);
    if (c_init->parsed()) return RunInit(init);
    if (c_components->parsed()) return RunComponents(components);
    if (c_graph->parsed()) return RunGraph(graph);
    if (c_batch->parsed()) return RunBatch(batch);
  } catch (const Error& e) {
    PrintError(e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    PrintError(e.what());
    return kExitBadInput;
  }
  return kExitBadInput;
}

}  // namespace netdae::cli
