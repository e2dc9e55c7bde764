// tests/integration/fixed_starts_test.cc: fixed start values on variables that alias elimination
// joins: two that disagree are refused by the sorter (so `netdae check` sees them), naming both
// variables, their components and the netlist place; consistent ones are accepted.
#include <gtest/gtest.h>

#include "core/netlist/loader.h"
#include "solver/structure/sorter.h"
#include "tests/unit/netlist/netlist_test_util.h"

namespace netdae::testing {
namespace {

std::string Model(double phi2) {
  return R"({"netdae": 1, "components": {
  "J1": {"type": "rotational.Inertia", "start": {"phi": 1, "w": 0}},
  "J2": {"type": "rotational.Inertia", "start": {"phi": )" +
         std::to_string(phi2) + R"(}}},
 "connections": [["J1.flange_b", "J2.flange_a"]]})";
}

TEST(FixedStarts, ConflictingStartsOfConnectedVariablesAreRefusedByTheSorterNamingBoth) {
  const netlist::LoadedModel m = netlist::LoadModelFromString(Model(2.0), "starts.json", netlist::testing::Library(),
                                                              netlist::testing::Units());
  try {
    structure::Sort(m.flat);
    FAIL() << "the conflict was not found";
  } catch (const Error& e) {
    EXPECT_EQ(e.message(),
              "conflicting initial conditions: 'J2.phi' = 2 (fixed start of component 'J2') and 'J1.phi' = 1 (fixed "
              "start of component 'J1') cannot both hold: the connections make them one variable; remove one of "
              "them or make it a guess ({\"value\": ..., \"fixed\": false})");
    EXPECT_EQ(e.where().file, "starts.json");
    EXPECT_EQ(e.where().pointer, "/components/J1/start/phi");
  }
}

TEST(FixedStarts, ConsistentStartsOfConnectedVariablesAreAccepted) {
  const netlist::LoadedModel m = netlist::LoadModelFromString(Model(1.0), "starts.json", netlist::testing::Library(),
                                                              netlist::testing::Units());
  EXPECT_NO_THROW(structure::Sort(m.flat));
}

}  // namespace
}  // namespace netdae::testing
