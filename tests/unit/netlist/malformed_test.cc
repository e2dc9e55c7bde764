// tests/unit/netlist/malformed_test.cc: malformed netlists, each with the exact message it must give:
// file, line:column and JSON Pointer of the offending value, what was expected, and a suggestion for
// a misspelt name. Loading must throw netdae::Error, never crash.
#include <string>
#include <vector>

#include "tests/unit/netlist/netlist_test_util.h"

namespace netdae::netlist {
namespace {

using testing::Fixture;

struct Case {
  const char* name;
  std::string text;  // netlist text; empty: load `file` instead
  std::string expected;
  std::string file = "";
  std::vector<std::pair<std::string, std::string>> sets = {};
};

// Two inertias on a spring, to be broken in one place by each case.
std::string Base(const std::string& parameters, const std::string& components, const std::string& rest = "") {
  return "{\n"
         "  \"netdae\": 1,\n"
         "  \"parameters\": {" +
         parameters +
         "},\n"
         "  \"components\": {\n"
         "    \"J1\": {\"type\": \"rotational.Inertia\"},\n"
         "    \"J2\": {\"type\": \"rotational.Inertia\"},\n"
         "    \"s\": {\"type\": \"rotational.Spring\"}" +
         (components.empty() ? "" : ",\n    " + components) +
         "\n"
         "  },\n"
         "  \"connections\": [[\"J1.flange_b\", \"s.flange_a\"], [\"s.flange_b\", \"J2.flange_a\"]]" +
         rest +
         "\n"
         "}\n";
}

// `text` with the first `from` replaced by `to`.
std::string Sub(std::string text, const std::string& from, const std::string& to) {
  return text.replace(text.find(from), from.size(), to);
}

const std::vector<Case>& Cases() {
  static const std::vector<Case> cases = {
      // ---- JSON syntax ------------------------------------------------------------------------
      {"BadLiteral", "{\"netdae\": 1,\n  \"components\": tru}\n",
       "model.json:2:20: invalid JSON: syntax error while parsing value - invalid literal; last read: "
       "'\"components\": tru}'"},
      {"TrailingComma", "{\n  \"netdae\": 1,\n}\n",
       "model.json:3:1: invalid JSON: syntax error while parsing object key - unexpected '}'; expected string literal"},
      {"UnterminatedObject", "{\"netdae\": 1,\n \"name\": \"x\"",
       "model.json:2:13: invalid JSON: syntax error while parsing object - unexpected end of input; expected '}'"},
      {"EmptyFile", "",
       "model.json:1:1: invalid JSON: syntax error while parsing value - unexpected end of input; expected '[', '{', "
       "or a literal"},
      {"NumberOverflow", "{\"netdae\": 1,\n \"parameters\": {\"x\": 1e400}}",
       "model.json:2:22: invalid JSON: number overflow parsing '1e400'"},
      {"DuplicateComponentName",
       "{\n  \"netdae\": 1,\n  \"components\": {\n    \"J1\": {\"type\": \"rotational.Inertia\"},\n"
       "    \"J1\": {\"type\": \"rotational.Spring\"}\n  }\n}\n",
       "model.json:5:5: /components/J1: duplicate key 'J1' (first given at line 4, column 5): names in an object "
       "must be unique"},
      {"DuplicateTopLevelKey", "{\"netdae\": 1, \"name\": \"a\", \"name\": \"b\"}",
       "model.json:1:28: /name: duplicate key 'name' (first given at line 1, column 15): names in an object must be "
       "unique"},
      {"NotAnObject", "[1, 2]", "model.json:1:1: a netlist is a JSON object ({\"netdae\": 1, ...}), got a list"},
      {"TooDeep", "{\"netdae\": 1, \"x\": " + std::string(70, '[') + std::string(70, ']') + "}",
       "model.json:1:83: "
       "/x/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/"
       "0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0: JSON nested too deeply (more than 64 levels)"},

      // ---- version and top-level keys ---------------------------------------------------------
      {"MissingVersion", "{\"components\": {}}",
       "model.json:1:1: missing the format version: a netlist starts with {\"netdae\": 1, ...}"},
      {"UnsupportedVersion", "{\"netdae\": 2}",
       "model.json:1:12: /netdae: unsupported netlist format version 2 (this netdae reads format 1)"},
      {"VersionAsString", "{\"netdae\": \"1\"}",
       "model.json:1:12: /netdae: the format version must be the number 1, got a string"},
      {"MisspeltTopLevelKey", "{\"netdae\": 1,\n \"componets\": {}}",
       "model.json:2:15: /componets: unknown top-level key 'componets' (did you mean 'components'?)"},
      {"ComponentsAsList", "{\"netdae\": 1,\n \"components\": []}",
       "model.json:2:16: /components: expected an object of components (name -> {\"type\": ...}), got a list"},

      // ---- components -------------------------------------------------------------------------
      {"ComponentNotAnObject", Base("", "\"J3\": \"rotational.Inertia\""),
       "model.json:8:11: /components/J3: expected a component object {\"type\": ...}, got a string"},
      {"MissingType", Base("", "\"J3\": {\"params\": {\"J\": 1}}"),
       "model.json:8:11: /components/J3: component 'J3' has no \"type\""},
      {"TypeNotAString", Base("", "\"J3\": {\"type\": 5}"),
       "model.json:8:20: /components/J3/type: expected a component type name such as \"rotational.Inertia\", got a "
       "number"},
      {"MisspeltComponentKey", Base("", "\"J3\": {\"type\": \"rotational.Inertia\", \"parms\": {}}"),
       "model.json:8:51: /components/J3/parms: unknown key 'parms' in component 'J3' (did you mean 'params'?)"},
      {"EquationsKeyOnLibraryType", Base("", "\"J3\": {\"type\": \"rotational.Inertia\", \"equations\": []}"),
       "model.json:8:55: /components/J3/equations: key 'equations' belongs to components of type \"Equations\" (this "
       "one is 'rotational.Inertia')"},
      {"DottedComponentName", Base("", "\"J.3\": {\"type\": \"rotational.Inertia\"}"),
       "model.json:8:12: /components/J.3: component name 'J.3' is not a valid name (a letter or '_', then letters, "
       "digits or '_'; no dots)"},
      {"UnknownType", Base("", "\"J3\": {\"type\": \"rotational.Inertai\"}"),
       "model.json:8:20: /components/J3/type: unknown component type 'rotational.Inertai' (did you mean "
       "'rotational.Inertia'?)"},
      {"UnknownTypeShortName", Base("", "\"J3\": {\"type\": \"Inertia\"}"),
       "model.json:8:20: /components/J3/type: unknown component type 'Inertia' (did you mean 'rotational.Inertia'?)"},

      // ---- parameters -------------------------------------------------------------------------
      {"UnknownParameter", Base("", "\"J3\": {\"type\": \"rotational.Inertia\", \"params\": {\"JJ\": 1}}"),
       "model.json:8:59: /components/J3/params/JJ: component 'J3' (rotational.Inertia) has no parameter 'JJ' (did you "
       "mean 'J'?)"},
      {"ParameterAsList", Base("", "\"J3\": {\"type\": \"rotational.Inertia\", \"params\": {\"J\": [1, 2]}}"),
       "model.json:8:58: /components/J3/params/J: parameter 'J' of 'J3' (rotational.Inertia) must be a number, a "
       "number with a unit (\"3.24 lbf*in*s^2\") or an expression (\"2*J_fw\"), got a list of numbers"},
      {"WrongDimension", Base("", "\"J3\": {\"type\": \"rotational.Inertia\", \"params\": {\"J\": \"200 bar\"}}"),
       "model.json:8:58: /components/J3/params/J: parameter 'J' of 'J3' (rotational.Inertia): unit 'bar' does not "
       "match the expected unit 'kg*m^2' (m-1.kg.s-2 vs m2.kg)"},
      {"UnknownUnit", Base("\"P\": \"200 barr\"", ""),
       "model.json:3:23: /parameters/P: parameter 'P': unknown unit 'barr'"},
      {"NumberThenParameterName", Base("\"J_fw\": 2, \"J_b\": \"2 J_fw\"", ""),
       "model.json:3:36: /parameters/J_b: parameter 'J_b': unknown unit 'J_fw' ('J_fw' is a parameter: write "
       "'2*J_fw')"},
      {"ExpressionDoesNotParse", Base("\"J_fw\": 2, \"J_b\": \"2*J_fw +\"", ""),
       "model.json:3:45: /parameters/J_b: in expression '2*J_fw +': expected an expression but found end of "
       "expression"},
      {"ExpressionUnknownName", Base("\"J_fw\": 2, \"J_b\": \"2*J_fx\"", ""),
       "model.json:3:39: /parameters/J_b: in expression '2*J_fx': unknown parameter 'J_fx' (did you mean 'J_fw'?)"},
      {"ExpressionUnknownFunction", Base("\"J_b\": \"sine(2)\"", ""),
       "model.json:3:26: /parameters/J_b: in expression 'sine(2)': unknown function 'sine' (did you mean 'sin'?)"},
      {"ParameterCycle", Base("\"a\": \"2*b\", \"b\": \"c + 1\", \"c\": \"a\"", ""),
       "model.json:3:23: /parameters/a: parameters depend on each other in a cycle: a -> b -> c -> a"},
      {"ParameterOutOfRange", Base("", "\"J3\": {\"type\": \"rotational.Inertia\", \"params\": {\"J\": -1}}"),
       "model.json:8:58: /components/J3/params/J: parameter 'J' of 'J3' (rotational.Inertia) must be > 0, got -1"},
      {"ParameterOutOfRangeThroughExpression",
       Base("\"J0\": \"1 kg*m^2\"", "\"J3\": {\"type\": \"rotational.Inertia\", \"params\": {\"J\": \"J0 - 2\"}}"),
       "model.json:8:58: /components/J3/params/J: parameter 'J' of 'J3' (rotational.Inertia) must be > 0, got -1"},
      {"ParameterDependsOnTime", Base("\"a\": \"2*time\"", ""),
       "model.json:3:23: /parameters/a: in expression '2*time': a parameter is constant during a run and cannot "
       "depend on time"},
      {"ParameterAsBool", Base("\"a\": true", ""),
       "model.json:3:23: /parameters/a: parameter 'a' must be a number, a number with a unit (\"3.24 lbf*in*s^2\") or "
       "an expression (\"2*J_fw\"), got true/false"},
      {"ParameterNotFinite", Base("\"a\": 0, \"b\": \"1/a\"", ""),
       "model.json:3:31: /parameters/b: parameter 'b' evaluates to inf, not a finite number"},
      {"ExpressionWithWrongUnit",
       Base("\"P\": \"5 bar\"", "\"J3\": {\"type\": \"rotational.Inertia\", \"params\": {\"J\": \"2*P\"}}"),
       "model.json:8:58: /components/J3/params/J: parameter 'J' of 'J3' (rotational.Inertia): in expression '2*P': "
       "unit 'bar' does not match the expected unit 'kg*m^2' (m-1.kg.s-2 vs m2.kg)"},
      {"StructuralValueOfTheWrongKind", Base("", "\"v\": {\"type\": \"rotational.Speed\", \"params\": {\"exact\": 3}}"),
       "model.json:8:59: /components/v/params/exact: parameter 'exact' of 'v' (rotational.Speed) must "
       "be true or false"},
      {"ParameterNameIsAKeyword", Base("\"pi\": 3", ""),
       "model.json:3:24: /parameters/pi: 'pi' is a word of the expression syntax and cannot be a parameter name"},

      // ---- start values -----------------------------------------------------------------------
      {"UnknownStartVariable", Base("", "\"J3\": {\"type\": \"rotational.Inertia\", \"start\": {\"ww\": 1}}"),
       "model.json:8:58: /components/J3/start/ww: component 'J3' (rotational.Inertia) has no variable 'ww' (did you "
       "mean 'w'?)"},
      {"StartWithWrongUnit", Base("", "\"J3\": {\"type\": \"rotational.Inertia\", \"start\": {\"w\": \"3 m\"}}"),
       "model.json:8:57: /components/J3/start/w: start value of 'w' of 'J3': unit 'm' does not match the expected "
       "unit 'rad/s' (m vs s-1.rad)"},
      {"StartAsExpression", Base("", "\"J3\": {\"type\": \"rotational.Inertia\", \"start\": {\"w\": \"w0\"}}"),
       "model.json:8:57: /components/J3/start/w: start value of 'w' of 'J3' must be a number or a number with a "
       "unit, got 'w0' (a start value computed from parameters belongs in \"initial\")"},
      {"StartObjectWithoutValue",
       Base("", "\"J3\": {\"type\": \"rotational.Inertia\", \"start\": {\"w\": {\"fixed\": false}}}"),
       "model.json:8:57: /components/J3/start/w: a start value object needs \"value\" ({\"value\": 10, \"fixed\": "
       "false})"},
      {"StartFixedNotBool",
       Base("", "\"J3\": {\"type\": \"rotational.Inertia\", \"start\": {\"w\": {\"value\": 1, \"fixed\": \"no\"}}}"),
       "model.json:8:79: /components/J3/start/w/fixed: expected true or false, got a string"},

      // ---- connections ------------------------------------------------------------------------
      {"UnknownPort", Sub(Base("", ""), "\"s.flange_b\"", "\"s.flange_c\""),
       "model.json:9:51: /connections/1/0: connection to 's.flange_c': 's' (rotational.Spring) has no port "
       "'flange_c' (did you mean 'flange_a'?)"},
      {"UnknownComponentInConnection", Sub(Base("", ""), "\"s.flange_b\"", "\"t.flange_b\""),
       "model.json:9:51: /connections/1/0: connection to 't.flange_b': no component 't' (did you mean 's'?)"},
      {"CrossDomainConnection", Sub(Base("", "\"c\": {\"type\": \"signal.Constant\"}"), "\"s.flange_a\"", "\"c.y\""),
       "model.json:10:35: /connections/0/1: cannot connect 'J1.flange_b' (rotational) to 'c.y' (output): ports of "
       "different domains"},
      {"OnePortConnection",
       "{\"netdae\": 1,\n \"components\": {\"J\": {\"type\": \"rotational.Inertia\"}},\n \"connections\": "
       "[[\"J.flange_a\"]]}",
       "model.json:3:18: /connections/0: a connection set needs two or more ports, got 1"},
      {"ConnectionSetNotAList",
       "{\"netdae\": 1,\n \"components\": {\"J\": {\"type\": \"rotational.Inertia\"}},\n \"connections\": "
       "[\"J.flange_a\"]}",
       "model.json:3:18: /connections/0: expected a connection set (a list of port paths such as [\"J1.flange_b\", "
       "\"J2.flange_a\"]), got a string"},
      {"PortPathNotAString",
       "{\"netdae\": 1,\n \"components\": {\"J\": {\"type\": \"rotational.Inertia\"}},\n \"connections\": "
       "[[\"J.flange_a\", 3]]}",
       "model.json:3:33: /connections/0/1: expected a port path such as \"J1.flange_a\", got a number"},
      {"SamePortTwice",
       "{\"netdae\": 1,\n \"components\": {\"J\": {\"type\": \"rotational.Inertia\"}},\n \"connections\": "
       "[[\"J.flange_a\", \"J.flange_a\"]]}",
       "model.json:3:33: /connections/0/1: port 'J.flange_a' appears twice in this connection set"},
      {"ComponentWithoutPort",
       "{\"netdae\": 1,\n \"components\": {\"J\": {\"type\": \"rotational.Inertia\"}},\n \"connections\": "
       "[[\"J.flange_a\", \"J\"]]}",
       "model.json:3:33: /connections/0/1: connection to 'J': a port path is 'component.port' ('J' is a component with "
       "ports 'flange_a', 'flange_b')"},
      {"UnconnectedInput",
       "{\"netdae\": 1,\n \"components\": {\n  \"J\": {\"type\": \"rotational.Inertia\"},\n  \"t\": {\"type\": "
       "\"rotational.Torque\"}},\n \"connections\": [[\"t.flange\", \"J.flange_a\"]]}",
       "model.json:4:8: /components/t: component 't': input 't.tau' is not connected: connect it to exactly one "
       "output"},
      {"TwoOutputsOnOneInput",
       "{\"netdae\": 1,\n \"components\": {\"a\": {\"type\": \"signal.Constant\"}, \"b\": {\"type\": "
       "\"signal.Constant\"},\n  \"g\": {\"type\": \"signal.Gain\"}},\n \"connections\": [[\"a.y\", \"g.u\", "
       "\"b.y\"]]}",
       "model.json:4:18: /connections/0: signal connection connect(a.y, g.u, b.y) joins several outputs 'a.y', "
       "'b.y': an input takes exactly one source"},

      // ---- subsystems and includes ------------------------------------------------------------
      {"UnknownSubsystemParameter",
       "{\"netdae\": 1,\n \"include\": [\"../lib/stages.json\"],\n \"components\": {\"leg\": {\"type\": \"Stage\", "
       "\"params\": {\"Jx\": 1}}}}",
       Fixture("good/m.json") +
           ":3:59: /components/leg/params/Jx: subsystem 'Stage' has no parameter 'Jx' (did you mean 'J'?)",
       Fixture("good/m.json")},
      {"SubsystemContainsItself",
       "{\"netdae\": 1,\n \"subsystems\": {\n  \"A\": {\"components\": {\"b\": {\"type\": \"B\"}}},\n  \"B\": "
       "{\"components\": {\"a\": {\"type\": \"A\"}}}},\n \"components\": {\"x\": {\"type\": \"A\"}}}",
       "model.json:4:38: /subsystems/B/components/a/type: subsystem 'A' contains itself: A -> B -> A"},
      {"BadExportedPort",
       "{\"netdae\": 1,\n \"subsystems\": {\"S\": {\"components\": {\"J\": {\"type\": \"rotational.Inertia\"}},\n  "
       "\"ports\": {\"a\": \"J.flange_c\"}}},\n \"components\": {\"x\": {\"type\": \"S\"}}}",
       "model.json:3:18: /subsystems/S/ports/a: exported port 'a': component 'x.J' has no port 'flange_c' (did you "
       "mean 'flange_a'?)"},
      {"SubsystemParameterUnitMismatch",
       "{\"netdae\": 1,\n \"include\": [\"../lib/stages.json\"],\n \"components\": {\"leg\": {\"type\": \"Stage\", "
       "\"params\": {\"J\": \"2 N*m\"}}}}",
       Fixture("good/m.json") +
           ":3:58: /components/leg/params/J: parameter 'J' of 'leg' (Stage): unit 'N*m' does not match the expected "
           "unit 'kg*m^2' (m2.kg.s-2 vs m2.kg)",
       Fixture("good/m.json")},
      {"SubsystemParameterExpressionWithWrongUnit",
       "{\"netdae\": 1,\n \"include\": [\"../lib/stages.json\"],\n \"parameters\": {\"c0\": \"3 bar\"},\n "
       "\"components\": {\"leg\": {\"type\": \"Stage\", \"params\": {\"J\": 2, \"c\": \"c0\"}}}}",
       Fixture("good/m.json") + ":4:66: /components/leg/params/c: parameter 'c' of 'leg' (Stage): in expression 'c0': "
       "unit 'bar' does not match the expected unit 'N*m/rad' (m-1.kg.s-2 vs m2.kg.s-2.rad-1)",
       Fixture("good/m.json")},
      {"CyclicInclude", "",
       Fixture("bad/cycle_b.json") + ":3:15: /include/0: cyclic include: " + Fixture("bad/cycle_a.json") + " -> " +
           Fixture("bad/cycle_b.json") + " -> " + Fixture("bad/cycle_a.json"),
       Fixture("bad/includes_cycle.json")},
      {"MissingInclude", "",
       Fixture("bad/includes_missing.json") + ":3:37: /include/1: cannot read included file '" +
           Fixture("lib/no_such_library.json") + "': No such file or directory",
       Fixture("bad/includes_missing.json")},
      {"IncludedFileWithComponents", "",
       Fixture("bad/library_with_components.json") +
           ":4:17: /components: an included file holds only subsystems (and includes): 'components' is not allowed "
           "here (it is included from " +
           Fixture("bad/includes_model.json") + ")",
       Fixture("bad/includes_model.json")},
      {"SubsystemDefinedTwice", "",
       Fixture("lib/stages.json") + ":7:14: /subsystems/Stage: subsystem 'Stage' is defined twice (first at " +
           Fixture("bad/duplicate_subsystem.json") + ":5:14: /subsystems/Stage)",
       Fixture("bad/duplicate_subsystem.json")},

      // ---- initial ----------------------------------------------------------------------------
      {"InitialUnknownVariable", Base("", "", ",\n  \"initial\": {\"J1.ww\": 0}"),
       "model.json:10:24: /initial/J1.ww: in expression 'J1.ww': unknown variable or parameter 'J1.ww' (did you "
       "mean 'J1.w'?)"},
      {"InitialEquationDoesNotParse", Base("", "", ",\n  \"initial\": [\"der(J1.w) == 0\"]"),
       "model.json:10:30: /initial/0: in equation 'der(J1.w) == 0': expected '=' in equation but found end of "
       "equation ('==' compares; an equation is 'lhs = rhs')"},
      {"InitialWithWrongUnit", Base("", "", ",\n  \"initial\": {\"J1.w\": \"3 N\"}"),
       "model.json:10:23: /initial/J1.w: initial value of 'J1.w': unit 'N' does not match the expected unit 'rad/s' "
       "(m.kg.s-2 vs s-1.rad)"},

      // ---- experiment -------------------------------------------------------------------------
      {"StopBeforeStart", Base("", "", ",\n  \"experiment\": {\"start\": 2, \"stop\": 1}"),
       "model.json:10:38: /experiment/stop: \"stop\" (1) must be greater than \"start\" (2)"},
      {"ZeroInterval", Base("", "", ",\n  \"experiment\": {\"stop\": 1, \"interval\": 0}"),
       "model.json:10:41: /experiment/interval: \"interval\" must be > 0, got 0"},
      {"TimesNotIncreasing", Base("", "", ",\n  \"experiment\": {\"stop\": 1, \"times\": [0, 0.5, 0.5]}"),
       "model.json:10:47: /experiment/times/2: \"times\" must be strictly increasing: 0.5 follows 0.5"},
      {"TimeOutsideTheRun", Base("", "", ",\n  \"experiment\": {\"stop\": 1, \"times\": [0, 2]}"),
       "model.json:10:42: /experiment/times/1: output time 2 is outside [start, stop] = [0, 1]"},
      {"IntervalAndTimes", Base("", "", ",\n  \"experiment\": {\"interval\": 0.1, \"times\": [0, 1]}"),
       "model.json:10:44: /experiment/times: give either \"interval\" or \"times\", not both"},
      {"NegativeTolerance", Base("", "", ",\n  \"experiment\": {\"rtol\": -1e-6}"),
       "model.json:10:26: /experiment/rtol: \"rtol\" must be > 0, got -1e-06"},
      {"MisspeltExperimentKey", Base("", "", ",\n  \"experiment\": {\"stpo\": 10}"),
       "model.json:10:26: /experiment/stpo: unknown key 'stpo' in \"experiment\" (did you mean 'stop'?)"},
      {"StopWithWrongUnit", Base("", "", ",\n  \"experiment\": {\"stop\": \"10 m\"}"),
       "model.json:10:26: /experiment/stop: \"stop\": unit 'm' does not match the expected unit 's' (m vs s)"},
      {"ToleranceAsString", Base("", "", ",\n  \"experiment\": {\"atol\": \"small\"}"),
       "model.json:10:26: /experiment/atol: \"atol\" must be a number, got a string"},

      // ---- outputs ----------------------------------------------------------------------------
      {"UnknownOutput", Base("", "", ",\n  \"outputs\": [\"J1.w\", \"J2.ww\"]"),
       "model.json:10:23: /outputs/1: no variable 'J2.ww' to output (did you mean 'J2.w'?)"},
      {"DuplicateOutput", Base("", "", ",\n  \"outputs\": [\"J1.w\", \"J1.w\"]"),
       "model.json:10:23: /outputs/1: output 'J1.w' is listed twice"},
      {"OutputsNotAList", Base("", "", ",\n  \"outputs\": \"J1.w\""),
       "model.json:10:14: /outputs: expected a list of variable paths, got a string"},

      // ---- Equations components ---------------------------------------------------------------
      {"EquationsUnknownDomain",
       Base("", "\"d\": {\"type\": \"Equations\", \"ports\": {\"f\": \"rotatinal\"}, \"equations\": [\"f.tau = 0\"]}"),
       "model.json:8:47: /components/d/ports/f: unknown domain 'rotatinal' for port 'f' (did you mean "
       "'rotational'?); the domains are rotational, translational, hydraulic, input, output, boolean_input, "
       "boolean_output"},
      {"EquationsUnknownName",
       Base("",
            "\"d\": {\"type\": \"Equations\", \"ports\": {\"f\": \"rotational\"}, \"equations\": [\"f.tau = "
            "f.phy\"]}"),
       "model.json:8:85: /components/d/equations/0: in equation 'f.tau = f.phy': unknown name 'f.phy' (did you mean "
       "'f.phi'?)"},
      {"EquationsDoesNotParse",
       Base("", "\"d\": {\"type\": \"Equations\", \"variables\": [\"x\"], \"equations\": [\"der(x) = (1 + x\"]}"),
       "model.json:8:82: /components/d/equations/0: in equation 'der(x) = (1 + x': expected ')' but found end of "
       "equation"},
      {"EquationsNameTwice",
       Base("",
            "\"d\": {\"type\": \"Equations\", \"ports\": {\"u\": \"input\"}, \"variables\": [\"u\"], "
            "\"equations\": [\"u = 1\"]}"),
       "model.json:8:71: /components/d/variables/0: name 'u' is declared twice in this component (as a port and as "
       "a variable)"},
      {"EquationsWithoutEquations", Base("", "\"d\": {\"type\": \"Equations\", \"variables\": [\"x\"]}"),
       "model.json:8:10: /components/d: an Equations component needs at least one equation in "
       "\"equations\""},
      {"EquationsBadVariableUnit",
       Base("",
            "\"d\": {\"type\": \"Equations\", \"variables\": {\"x\": {\"unit\": \"furlongs/fortnite\"}}, "
            "\"equations\": [\"x = 1\"]}"),
       "model.json:8:60: /components/d/variables/x/unit: unit of variable 'x': unknown unit 'furlongs/fortnite'"},

      // ---- --set ------------------------------------------------------------------------------
      {"SetUnknownPath", Base("", ""), "--set J3.J=2: no parameter 'J3.J' (did you mean 'J1.J'?)", "", {{"J3.J", "2"}}},
      {"SetUnknownParameterOfAComponent",
       Base("", ""),
       "--set J1.JJ=2: component 'J1' (rotational.Inertia) has no parameter 'JJ' (did you mean 'J'?)",
       "",
       {{"J1.JJ", "2"}}},
      {"SetWithWrongUnit",
       Base("", ""),
       "--set J1.J=2 m: parameter 'J' of 'J1' (rotational.Inertia): unit 'm' does not match the expected unit "
       "'kg*m^2' (m vs m2.kg)",
       "",
       {{"J1.J", "2 m"}}},
      {"SetOutOfRange",
       Base("", ""),
       "--set J1.J=-0.5: parameter 'J' of 'J1' (rotational.Inertia) must be > 0, got -0.5",
       "",
       {{"J1.J", "-0.5"}}},
  };
  return cases;
}

// gtest prints the case by name instead of as raw bytes.
void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class NetlistMalformed : public ::testing::TestWithParam<Case> {};

TEST_P(NetlistMalformed, GivesTheExactLocatedMessage) {
  const Case& c = GetParam();
  LoadOptions options;
  options.sets = c.sets;
  try {
    if (c.text.empty() && !c.file.empty()) {
      LoadModel(c.file, testing::Library(), testing::Units(), options);
    } else {
      testing::LoadText(c.text, c.file.empty() ? "model.json" : c.file, options);
    }
    FAIL() << "loaded without an error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), c.expected);
  }
}

INSTANTIATE_TEST_SUITE_P(Netlist, NetlistMalformed, ::testing::ValuesIn(Cases()),
                         [](const ::testing::TestParamInfo<Case>& info) { return std::string(info.param.name); });

TEST(NetlistMalformedSuite, HasAtLeastFortyCases) { EXPECT_GE(Cases().size(), 40u); }

}  // namespace
}  // namespace netdae::netlist
