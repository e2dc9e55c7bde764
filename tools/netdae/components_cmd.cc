// tools/netdae/components_cmd.cc: `netdae components [TYPE] [--json|--markdown]`: the library with
// ports, parameters (units, defaults, ranges), variables and documentation. docs/components.md is
// this command's --markdown output.
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "components/register_all.h"
#include "tools/netdae/commands.h"
#include "tools/netdae/component_docs.h"

namespace netdae::cli {

CLI::App* AddComponents(CLI::App& app, ComponentsArgs& args) {
  CLI::App* c = app.add_subcommand("components", "List the component library, or document one type.");
  c->add_option("type", args.type, "a type name, e.g. rotational.Inertia (default: all)");
  auto* j = c->add_flag("--json", args.json, "machine-readable output");
  c->add_flag("--markdown", args.markdown, "Markdown (docs/components.md is generated this way)")->excludes(j);
  c->footer("Example: netdae components rotational.Inertia");
  return c;
}

int RunComponents(const ComponentsArgs& args) {
  const model::Registry reg = components::MakeLibrary();
  std::vector<std::string> names;
  if (args.type.empty()) {
    names = reg.Names();
  } else {
    if (!reg.Find(args.type))
      throw Error("unknown component type '" + args.type + "'" + model::DidYouMean(args.type, reg.Names()));
    names.push_back(args.type);
  }
  std::vector<ComponentDoc> docs;
  for (const auto& n : names) docs.push_back(DescribeType(reg, n));
  if (args.json) {
    std::cout << DocsToJson(docs) << "\n";
  } else if (args.markdown) {
    std::cout << DocsToMarkdown(docs);
  } else if (args.type.empty()) {
    std::string family;
    for (const auto& d : docs) {
      if (d.family != family) {
        family = d.family;
        std::cout << family << ":\n";
      }
      std::cout << "  " << d.type << std::string(d.type.size() < 36 ? 36 - d.type.size() : 1, ' ') << d.doc << "\n";
    }
  } else {
    std::cout << DocsToText(docs.front());
  }
  return kExitOk;
}

}  // namespace netdae::cli
