// tools/netdae/component_docs.h: component metadata gathered from a prototype instance of each
// type, rendered as text, JSON or Markdown (docs/components.md).
#pragma once

#include <string>
#include <vector>

#include "core/model/registry.h"

namespace netdae::cli {

struct ComponentDoc {
  std::string type, family, doc, equations, source;
  std::vector<model::PortSpec> ports;
  std::vector<model::ParameterSpec> parameters;
  std::vector<model::VariableSpec> variables;  // the component's own (not its ports')
  std::vector<model::Component::StructuralSpec> structural;
};

/// Builds a prototype of `type` in a scratch context and reads its declarations.
ComponentDoc DescribeType(const model::Registry& registry, const std::string& type);
std::string DocsToText(const ComponentDoc& d);
std::string DocsToJson(const std::vector<ComponentDoc>& docs);
std::string DocsToMarkdown(const std::vector<ComponentDoc>& docs);

}  // namespace netdae::cli
