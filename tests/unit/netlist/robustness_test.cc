// tests/unit/netlist/robustness_test.cc: truncated and randomly damaged netlists either load or
// throw netdae::Error; nothing else escapes and nothing aborts.
#include <random>

#include "core/netlist/netlist.h"
#include "tests/unit/netlist/netlist_test_util.h"

namespace netdae::netlist {
namespace {

using testing::Fixture;

// Loads `text` and reports anything but success or a netdae::Error as a test failure.
void LoadsOrErrs(const std::string& text, const std::string& path) {
  try {
    testing::LoadText(text, path);
  } catch (const Error&) {
  } catch (const std::exception& e) {
    ADD_FAILURE() << "non-netdae exception '" << e.what() << "' for:\n" << text;
  }
}

TEST(NetlistRobustness, EveryTruncationIsAnErrorNotACrash) {
  const std::string path = Fixture("good/three_stages.json");
  const std::string text = ReadTextFile(path, "fixture");
  for (size_t n = 0; n < text.size(); n += 3) LoadsOrErrs(text.substr(0, n), path);
}

TEST(NetlistRobustness, RandomDamageIsAnErrorNotACrash) {
  std::mt19937 rng(20240607);
  const char kAlphabet[] = "{}[]\",:. 0123456789-eE+abJ_\\/tfnul";
  for (const char* name : {"good/flywheel.json", "good/custom_drag.json", "good/three_stages.json"}) {
    const std::string path = Fixture(name);
    const std::string text = ReadTextFile(path, "fixture");
    for (int trial = 0; trial < 300; ++trial) {
      std::string t = text;
      const int edits = 1 + static_cast<int>(rng() % 3);
      for (int k = 0; k < edits; ++k) {
        const size_t at = rng() % t.size();
        switch (rng() % 3) {
          case 0:
            t.erase(at, 1 + rng() % 4);
            break;
          case 1:
            t.insert(at, 1, kAlphabet[rng() % (sizeof kAlphabet - 1)]);
            break;
          default:
            t[at] = kAlphabet[rng() % (sizeof kAlphabet - 1)];
            break;
        }
      }
      LoadsOrErrs(t, path);
    }
  }
}

}  // namespace
}  // namespace netdae::netlist
