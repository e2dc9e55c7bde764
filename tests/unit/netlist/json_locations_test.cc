// tests/unit/netlist/json_locations_test.cc: the JSON Pointer -> line:column scanner, byte offsets of
// parse errors, pointer escaping, and what the reader keeps of a file.
#include "core/netlist/json_locations.h"

#include <gtest/gtest.h>

#include "core/netlist/netlist.h"

namespace netdae::netlist {
namespace {

TEST(NetlistJsonLocations, EveryValueHasItsLineAndColumn) {
  const std::string text =
      "{\n"
      "  \"a\": 1,\n"
      "  \"b\": [true, {\"c\": \"x\\\"y\"}, [2, 3]],\n"
      "  \"w/e~\": \"\xC2\xB5m\", \"d\": null\n"
      "}\n";
  const JsonLocations loc = JsonLocations::Scan(text, "f.json");
  auto at = [&](const std::string& p) {
    const JsonPosition q = loc.Find(p);
    return std::to_string(q.line) + ":" + std::to_string(q.column);
  };
  EXPECT_EQ(at(""), "1:1");
  EXPECT_EQ(at("/a"), "2:8");
  EXPECT_EQ(at("/b"), "3:8");
  EXPECT_EQ(at("/b/0"), "3:9");
  EXPECT_EQ(at("/b/1"), "3:15");
  EXPECT_EQ(at("/b/1/c"), "3:21");
  EXPECT_EQ(at("/b/2"), "3:30");
  EXPECT_EQ(at("/b/2/1"), "3:34");
  EXPECT_EQ(at("/w~1e~0"), "4:11");
  // Columns count code points: the two-byte 'µ' is one column.
  EXPECT_EQ(at("/d"), "4:22");
  EXPECT_EQ(at("/nope"), "0:0");
  EXPECT_FALSE(loc.Find("/b/1/c").plain_string);
  EXPECT_TRUE(loc.Find("/w~1e~0").plain_string);
  const Location l = loc.At("/b/2");
  EXPECT_EQ(l.Format(), "f.json:3:30: /b/2");
}

TEST(NetlistJsonLocations, EscapedKeysAreDecodedLikeNlohmann) {
  const JsonLocations loc = JsonLocations::Scan("{\"\\u00b5\": {\"\\ud83d\\ude00\": 1}}", "f.json");
  EXPECT_EQ(loc.Find("/\xC2\xB5/\xF0\x9F\x98\x80").column, 29);
}

TEST(NetlistJsonLocations, DuplicateKeysAreRefused) {
  try {
    JsonLocations::Scan("{\"x\": {\"k\": 1,\n  \"k\": 2}}", "f.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(),
                 "f.json:2:3: /x/k: duplicate key 'k' (first given at line 1, column 8): names in an object must be "
                 "unique");
  }
}

TEST(NetlistJsonLocations, ByteOffsetsBecomeLineAndColumn) {
  const std::string text = "ab\n\xC2\xB5x\n";
  EXPECT_EQ(PositionOf(text, 0).column, 1);
  EXPECT_EQ(PositionOf(text, 3).line, 2);
  EXPECT_EQ(PositionOf(text, 5).column, 2);  // after the two-byte µ
  EXPECT_EQ(PositionOf(text, 99).line, 3);
  EXPECT_EQ(EscapePointerToken("a/b~c"), "a~1b~0c");
}

TEST(NetlistReader, KeepsValuesInFileOrderWithLocations) {
  const Netlist n = ReadNetlist(
      "{\"netdae\": 1, \"parameters\": {\"z\": 1, \"a\": \"2 m\"},\n"
      " \"components\": {\"J\": {\"type\": \"rotational.Inertia\", \"params\": {\"tab\": [[1, 2], [3, 4]]}}}}",
      "n.json");
  ASSERT_EQ(n.parameters.size(), 2u);
  EXPECT_EQ(n.parameters[0].name, "z");
  EXPECT_EQ(n.parameters[1].name, "a");
  EXPECT_EQ(n.parameters[1].value.where.Format(), "n.json:1:43: /parameters/a");
  EXPECT_TRUE(n.parameters[1].value.plain_string);
  ASSERT_EQ(n.components.size(), 1u);
  const auto* table = std::get_if<model::Table>(&n.components[0].params[0].value.data);
  ASSERT_NE(table, nullptr);
  EXPECT_EQ((*table)[1][0], 3);
  EXPECT_EQ(n.components[0].type_where.Format(), "n.json:2:31: /components/J/type");
}

TEST(NetlistReader, CommandLineValuesReadLikeJson) {
  EXPECT_EQ(*ParseValueText("0.74", {}).number(), 0.74);
  EXPECT_EQ(*ParseValueText("6.48 lbf*in*s^2", {}).string(), "6.48 lbf*in*s^2");
  EXPECT_EQ(std::get<bool>(ParseValueText("true", {}).data), true);
  EXPECT_EQ(std::get<std::vector<double>>(ParseValueText("[1, 2]", {}).data).size(), 2u);
  EXPECT_EQ(*ParseValueText("\"2*J\"", {}).string(), "2*J");
}

}  // namespace
}  // namespace netdae::netlist

namespace netdae::netlist {
namespace {

TEST(NetlistSchema, IsJsonAndDescribesEveryTopLevelKey) {
  const std::string path = std::string(NETDAE_SOURCE_DIR) + "/docs/netlist.schema.json";
  const JsonLocations schema = CheckJsonText(ReadTextFile(path, "schema"), path);
  for (const char* key : {"netdae", "name", "description", "include", "parameters", "components", "connections",
                          "subsystems", "initial", "experiment", "outputs"}) {
    EXPECT_GT(schema.Find(std::string("/properties/") + key).line, 0) << key;
  }
  for (const char* key : {"start", "stop", "interval", "times", "rtol", "atol", "max_step"})
    EXPECT_GT(schema.Find(std::string("/$defs/experiment/properties/") + key).line, 0) << key;
  for (const char* key : {"parameters", "ports", "variables", "equations"})
    EXPECT_GT(schema.Find(std::string("/$defs/component/then/properties/") + key).line, 0) << key;
  EXPECT_EQ(schema.Find("/$schema").line, 2);
}

}  // namespace
}  // namespace netdae::netlist
