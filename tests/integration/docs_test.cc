// tests/integration/docs_test.cc: docs/components.md is the output of `netdae components
// --markdown`; this keeps it current (regenerate with that command when the library changes).
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "components/register_all.h"
#include "tools/netdae/component_docs.h"

namespace netdae::testing {
namespace {

TEST(Docs, ComponentsMarkdownIsCurrent) {
  const model::Registry reg = components::MakeLibrary();
  std::vector<cli::ComponentDoc> docs;
  for (const auto& n : reg.Names()) docs.push_back(cli::DescribeType(reg, n));
  const std::string expected = cli::DocsToMarkdown(docs);
  std::ifstream f(std::string(NETDAE_SOURCE_DIR) + "/docs/components.md");
  std::stringstream ss;
  ss << f.rdbuf();
  EXPECT_TRUE(ss.str() == expected)
      << "docs/components.md is out of date: run `build/netdae components --markdown > docs/components.md`";
}

TEST(Docs, EveryComponentCitesItsSourceAndEquations) {
  const model::Registry reg = components::MakeLibrary();
  for (const auto& [name, t] : reg.types()) {
    EXPECT_FALSE(t.source.empty()) << name;
    EXPECT_FALSE(t.equations.empty()) << name;
    EXPECT_FALSE(t.doc.empty()) << name;
  }
}

}  // namespace
}  // namespace netdae::testing
