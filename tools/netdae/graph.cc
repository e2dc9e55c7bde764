// tools/netdae/graph.cc: `netdae graph MODEL.json -o OUT.dot|OUT.svg`: components as nodes coloured
// by domain, connection sets as edges (a junction dot for sets of three or more ports).
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

#include "tools/netdae/commands.h"
#include "tools/netdae/session.h"

namespace netdae::cli {

CLI::App* AddGraph(CLI::App& app, GraphArgs& args) {
  CLI::App* c = app.add_subcommand("graph", "Draw the netlist as a diagram (Graphviz).");
  c->add_option("model", args.model, "netlist (.json)")->required();
  c->add_option("-o,--output", args.output, "OUT.dot, or OUT.svg / OUT.png (runs Graphviz dot)")->required();
  c->footer("Example: netdae graph examples/two_inertias.json -o model.svg");
  return c;
}

namespace {

const char* Colour(model::Domain d) {
  switch (d) {
    case model::Domain::kRotational: return "#1f77b4";
    case model::Domain::kTranslational: return "#2ca02c";
    case model::Domain::kHydraulic: return "#d62728";
    default: return "#7f7f7f";
  }
}

std::string Quote(const std::string& s) { return "\"" + s + "\""; }

// Leaf components and, per leaf, the domain most of its ports are in.
void Collect(const model::Component& c, std::ostringstream& os, std::map<const sym::Node*, std::string>& owner) {
  for (const auto& ch : c.children()) {
    if (!ch->children().empty()) {
      os << "  subgraph " << Quote("cluster_" + ch->instance()) << " {\n    label=" << Quote(ch->instance() + " (" + ch->type() + ")")
         << ";\n    color=\"#bbbbbb\";\n";
      Collect(*ch, os, owner);
      os << "  }\n";
      continue;
    }
    std::map<model::Domain, int> count;
    for (const auto& p : ch->port_specs()) {
      ++count[p.domain];
      const model::Port* port = ch->FindPort(p.name);
      owner[port->across.node()] = ch->instance();
    }
    model::Domain main = model::Domain::kRealInput;
    int best = -1;
    for (const auto& [d, n] : count)
      if (model::IsPhysical(d) && n > best) {
        best = n;
        main = d;
      }
    os << "    " << Quote(ch->instance()) << " [label=" << Quote(ch->instance() + "\\n" + ch->type())
       << ", color=" << Quote(Colour(main)) << "];\n";
  }
}

void Edges(const model::Component& c, std::ostringstream& os, const std::map<const sym::Node*, std::string>& owner,
           int& junctions) {
  for (const auto& cs : c.connections()) {
    std::vector<std::pair<std::string, model::Domain>> ends;
    for (const auto& path : cs.ports) {
      // Resolve relative to c: walk children, last segment is the port.
      const model::Component* cur = &c;
      std::string rest = path;
      for (auto d = rest.find('.'); d != std::string::npos; d = rest.find('.')) {
        const model::Component* next = cur->FindChild(rest.substr(0, d));
        if (!next) break;
        cur = next;
        rest = rest.substr(d + 1);
      }
      const model::Port* p = cur->FindPort(rest);
      if (!p) continue;
      auto it = owner.find(p->across.node());
      ends.emplace_back(it != owner.end() ? it->second : cur->instance(), p->domain);
    }
    if (ends.size() < 2) continue;
    const char* colour = Colour(ends[0].second);
    if (ends.size() == 2) {
      os << "  " << Quote(ends[0].first) << " -- " << Quote(ends[1].first) << " [color=" << Quote(colour) << "];\n";
    } else {
      const std::string j = "junction" + std::to_string(junctions++);
      os << "  " << Quote(j) << " [shape=point, width=0.08, color=" << Quote(colour) << "];\n";
      for (const auto& e : ends) os << "  " << Quote(j) << " -- " << Quote(e.first) << " [color=" << Quote(colour) << "];\n";
    }
  }
  for (const auto& ch : c.children()) Edges(*ch, os, owner, junctions);
}

}  // namespace

int RunGraph(const GraphArgs& args) {
  const Library lib = Library::Load();
  const netlist::LoadedModel m = netlist::LoadModel(args.model, lib.registry, *lib.units);
  std::ostringstream os;
  os << "graph " << Quote(m.name.empty() ? "model" : m.name) << " {\n  graph [rankdir=LR, fontname=Helvetica];\n"
     << "  node [shape=box, style=rounded, fontname=Helvetica, fontsize=10];\n";
  std::map<const sym::Node*, std::string> owner;
  Collect(*m.root, os, owner);
  int junctions = 0;
  Edges(*m.root, os, owner, junctions);
  os << "}\n";
  const std::string& out = args.output;
  auto ends = [&](const std::string& ext) {
    return out.size() >= ext.size() && out.compare(out.size() - ext.size(), ext.size(), ext) == 0;
  };
  if (ends(".dot")) {
    std::ofstream f(out);
    if (!f) throw Error("cannot write '" + out + "'");
    f << os.str();
  } else if (ends(".svg") || ends(".png")) {
    const std::string dot_path = out + ".dot.tmp";
    {
      std::ofstream f(dot_path);
      if (!f) throw Error("cannot write '" + dot_path + "'");
      f << os.str();
    }
    const std::string cmd = std::string("dot -T") + (ends(".svg") ? "svg" : "png") + " -o '" + out + "' '" + dot_path + "'";
    const int rc = std::system(cmd.c_str());
    std::remove(dot_path.c_str());
    if (rc != 0) throw Error("Graphviz 'dot' failed to render '" + out + "' (is graphviz installed?)");
  } else {
    throw Error("graph output '" + out + "': the extension must be .dot, .svg or .png");
  }
  std::cerr << "netdae: diagram written to " << out << "\n";
  return kExitOk;
}

}  // namespace netdae::cli
