// tools/netdae/commands.cc: builds the CLI11 application and dispatches to the subcommands.
#include "tools/netdae/commands.h"

#include <CLI/CLI.hpp>
#include <iostream>

namespace netdae::cli {

int Main(int argc, char** argv) {
  CLI::App app{"netdae: acausal DAE component models from JSON netlists"};
  app.set_version_flag("--version", std::string("netdae ") + NETDAE_VERSION);
  app.require_subcommand(0, 1);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? kExitOk : kExitBadInput;
  }
  if (app.get_subcommands().empty()) {
    std::cout << app.help();
  }
  return kExitOk;
}

}  // namespace netdae::cli
