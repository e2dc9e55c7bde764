// core/netlist/netlist.cc: the JSON side of netlist format 1: nlohmann-json parsing, checks of the
// shape and JSON types of every value, and the copy into netlist.h's structs with locations.
#include "core/netlist/netlist.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace netdae::netlist {

namespace {

using Json = nlohmann::ordered_json;

std::string KindOf(const Json& j) {
  switch (j.type()) {
    case Json::value_t::object:
      return "an object";
    case Json::value_t::array:
      return "a list";
    case Json::value_t::string:
      return "a string";
    case Json::value_t::boolean:
      return "true/false";
    case Json::value_t::null:
      return "null";
    default:
      return "a number";
  }
}

std::string Quote(const std::string& s) { return "'" + s + "'"; }

const std::vector<std::string> kTopKeys = {"$schema",    "netdae",     "name",       "description",
                                           "include",    "parameters", "components", "connections",
                                           "subsystems", "initial",    "experiment", "outputs"};
const std::vector<std::string> kComponentKeys = {"type", "description", "params", "start"};
const std::vector<std::string> kEquationsKeys = {"parameters", "ports", "variables", "equations"};
const std::vector<std::string> kSubsystemKeys = {"description", "parameters", "components", "connections", "ports"};
const std::vector<std::string> kExperimentKeys = {"start", "stop", "interval", "times", "rtol", "atol", "max_step"};
const std::vector<std::string> kStartKeys = {"value", "fixed"};
const std::vector<std::string> kVariableKeys = {"unit", "start", "fixed", "description"};

class Reader {
 public:
  Reader(std::string_view text, const std::string& file) : text_(text), file_(file) {}

  JsonLocations Check() {
    Parse();
    return JsonLocations::Scan(text_, file_);
  }

  Netlist Read() {
    Json root = Parse();
    Netlist n;
    n.file = file_;
    n.locations = JsonLocations::Scan(text_, file_);
    loc_ = &n.locations;
    if (!root.is_object()) Fail("", "a netlist is a JSON object ({\"netdae\": 1, ...}), got " + KindOf(root));
    for (auto it = root.begin(); it != root.end(); ++it) {
      const std::string ptr = "/" + EscapePointerToken(it.key());
      if (std::find(kTopKeys.begin(), kTopKeys.end(), it.key()) == kTopKeys.end())
        Fail(ptr, "unknown top-level key " + Quote(it.key()) + model::DidYouMean(it.key(), kTopKeys));
      n.keys.emplace_back(it.key(), At(ptr));
    }
    ReadVersion(root);
    if (root.contains("name")) n.name = String(root["name"], "/name", "a string");
    if (root.contains("description")) n.description = String(root["description"], "/description", "a string");
    if (root.contains("include")) ReadIncludes(root["include"], n.includes);
    if (root.contains("parameters")) ReadParameters(root["parameters"], "/parameters", n.parameters);
    if (root.contains("components")) ReadComponents(root["components"], "/components", n.components);
    if (root.contains("connections")) ReadConnections(root["connections"], "/connections", n.connections);
    if (root.contains("subsystems")) ReadSubsystems(root["subsystems"], n.subsystems);
    if (root.contains("initial")) ReadInitial(root["initial"], n.initial);
    if (root.contains("experiment")) ReadExperiment(root["experiment"], n.experiment);
    if (root.contains("outputs")) {
      n.has_outputs = true;
      const Json& o = root["outputs"];
      if (!o.is_array()) Fail("/outputs", "expected a list of variable paths, got " + KindOf(o));
      for (size_t i = 0; i < o.size(); ++i) {
        const std::string ptr = "/outputs/" + std::to_string(i);
        n.outputs.push_back({String(o[i], ptr, "a variable path such as \"J1.w\""), At(ptr)});
      }
    }
    return n;
  }

 private:
  Json Parse() {
    try {
      return Json::parse(text_.begin(), text_.end());
    } catch (const Json::parse_error& e) {
      // nlohmann's byte is 1-based and points at the last character it read.
      const size_t offset = e.byte > 0 ? e.byte - 1 : 0;
      const JsonPosition p = PositionOf(text_, offset);
      std::string what = e.what();
      const auto col = what.find("column ");
      const auto colon = col == std::string::npos ? std::string::npos : what.find(": ", col);
      if (colon != std::string::npos) what = what.substr(colon + 2);
      throw Error("invalid JSON: " + what, Location{file_, "", p.line, p.column});
    } catch (const Json::exception& e) {
      // Number overflow ("1e400") carries no position, but it quotes the literal: find it.
      std::string what = e.what();
      const auto bracket = what.find("] ");
      if (bracket != std::string::npos) what = what.substr(bracket + 2);
      Location where{file_, "", 0, 0};
      const auto q1 = what.find('\''), q2 = what.rfind('\'');
      if (q1 != std::string::npos && q2 > q1) {
        const auto at = text_.find(what.substr(q1 + 1, q2 - q1 - 1));
        if (at != std::string_view::npos) {
          const JsonPosition p = PositionOf(text_, at);
          where.line = p.line;
          where.column = p.column;
        }
      }
      throw Error("invalid JSON: " + what, where);
    }
  }

  Location At(const std::string& ptr) const { return loc_->At(ptr); }

  [[noreturn]] void Fail(const std::string& ptr, const std::string& message) const { throw Error(message, At(ptr)); }

  void ExpectObject(const Json& j, const std::string& ptr, const std::string& what) const {
    if (!j.is_object()) Fail(ptr, "expected " + what + ", got " + KindOf(j));
  }

  void CheckKeys(const Json& obj, const std::string& ptr, const std::vector<std::string>& allowed,
                 const std::string& context) const {
    for (auto it = obj.begin(); it != obj.end(); ++it) {
      if (std::find(allowed.begin(), allowed.end(), it.key()) != allowed.end()) continue;
      Fail(ptr + "/" + EscapePointerToken(it.key()),
           "unknown key " + Quote(it.key()) + " in " + context + model::DidYouMean(it.key(), allowed));
    }
  }

  std::string String(const Json& j, const std::string& ptr, const std::string& what) const {
    if (!j.is_string()) Fail(ptr, "expected " + what + ", got " + KindOf(j));
    return j.get<std::string>();
  }

  bool Bool(const Json& j, const std::string& ptr) const {
    if (!j.is_boolean()) Fail(ptr, "expected true or false, got " + KindOf(j));
    return j.get<bool>();
  }

  void Name(const std::string& name, const std::string& ptr, const std::string& what) const {
    if (IsIdentifier(name)) return;
    if (name.empty()) Fail(ptr, "empty " + what + " name");
    if (!IsIdentifier(name + "_")) {
      Fail(ptr, what + " name " + Quote(name) +
                    " is not a valid name (a letter or '_', then letters, digits or '_'; no dots)");
    }
    Fail(ptr, Quote(name) + " is a word of the expression syntax and cannot be a " + what + " name");
  }

  Value ReadValue(const Json& j, const std::string& ptr, const std::string& what) const {
    Value v;
    v.where = At(ptr);
    switch (j.type()) {
      case Json::value_t::boolean:
        v.data = j.get<bool>();
        return v;
      case Json::value_t::string:
        v.data = j.get<std::string>();
        v.plain_string = loc_->Find(ptr).plain_string;
        return v;
      case Json::value_t::number_integer:
      case Json::value_t::number_unsigned:
      case Json::value_t::number_float:
        v.data = j.get<double>();
        return v;
      case Json::value_t::array:
        break;
      default:
        Fail(ptr, "expected " + what + ", got " + KindOf(j));
    }
    if (j.empty() || !j[0].is_array()) {
      std::vector<double> xs;
      for (size_t i = 0; i < j.size(); ++i) {
        if (!j[i].is_number())
          Fail(ptr + "/" + std::to_string(i), "expected a number in this list, got " + KindOf(j[i]));
        xs.push_back(j[i].get<double>());
      }
      v.data = std::move(xs);
      return v;
    }
    model::Table t;
    for (size_t i = 0; i < j.size(); ++i) {
      const std::string row_ptr = ptr + "/" + std::to_string(i);
      if (!j[i].is_array()) Fail(row_ptr, "expected a table row (a list of numbers), got " + KindOf(j[i]));
      std::vector<double> row;
      for (size_t k = 0; k < j[i].size(); ++k) {
        if (!j[i][k].is_number())
          Fail(row_ptr + "/" + std::to_string(k), "expected a number in this table row, got " + KindOf(j[i][k]));
        row.push_back(j[i][k].get<double>());
      }
      t.push_back(std::move(row));
    }
    v.data = std::move(t);
    return v;
  }

  void ReadVersion(const Json& root) const {
    if (!root.contains("netdae")) Fail("", "missing the format version: a netlist starts with {\"netdae\": 1, ...}");
    const Json& v = root["netdae"];
    if (!v.is_number()) Fail("/netdae", "the format version must be the number 1, got " + KindOf(v));
    const double d = v.get<double>();
    if (d != kFormatVersion) {
      std::ostringstream os;
      os << d;
      Fail("/netdae", "unsupported netlist format version " + os.str() + " (this netdae reads format 1)");
    }
  }

  void ReadIncludes(const Json& j, std::vector<IncludeDef>& out) const {
    if (!j.is_array())
      Fail("/include", "expected a list of file paths (\"include\": [\"lib.json\"]), got " + KindOf(j));
    for (size_t i = 0; i < j.size(); ++i) {
      const std::string ptr = "/include/" + std::to_string(i);
      out.push_back({String(j[i], ptr, "a file path"), At(ptr)});
      if (out.back().path.empty()) Fail(ptr, "empty include path");
    }
  }

  void ReadParameters(const Json& j, const std::string& ptr, std::vector<ParameterDef>& out) const {
    ExpectObject(j, ptr, "an object of parameters (name -> value)");
    for (auto it = j.begin(); it != j.end(); ++it) {
      const std::string p = ptr + "/" + EscapePointerToken(it.key());
      Name(it.key(), p, "parameter");
      out.push_back({it.key(), ReadValue(it.value(), p, "a number, a number with a unit or an expression")});
    }
  }

  void ReadParams(const Json& j, const std::string& ptr, std::vector<ParameterDef>& out) const {
    ExpectObject(j, ptr, "an object of parameter values (name -> value)");
    for (auto it = j.begin(); it != j.end(); ++it) {
      const std::string p = ptr + "/" + EscapePointerToken(it.key());
      out.push_back({it.key(), ReadValue(it.value(), p, "a number, a string, true/false, a list or a table")});
    }
  }

  void ReadStarts(const Json& j, const std::string& ptr, std::vector<StartDef>& out) const {
    ExpectObject(j, ptr, "an object of start values (variable -> value)");
    for (auto it = j.begin(); it != j.end(); ++it) {
      const std::string p = ptr + "/" + EscapePointerToken(it.key());
      StartDef s;
      s.variable = it.key();
      s.where = At(p);
      if (it.value().is_object()) {
        CheckKeys(it.value(), p, kStartKeys, "start value " + Quote(it.key()));
        if (!it.value().contains("value"))
          Fail(p, "a start value object needs \"value\" ({\"value\": 10, \"fixed\": false})");
        s.value = ReadValue(it.value()["value"], p + "/value", "a number or a number with a unit");
        if (it.value().contains("fixed")) s.fixed = Bool(it.value()["fixed"], p + "/fixed");
      } else {
        s.value = ReadValue(it.value(), p, "a number, a number with a unit, or {\"value\": ..., \"fixed\": ...}");
      }
      out.push_back(std::move(s));
    }
  }

  void ReadEquationsBody(const Json& j, const std::string& ptr, EquationsDef& def) const {
    if (j.contains("parameters")) ReadParameters(j["parameters"], ptr + "/parameters", def.parameters);
    if (j.contains("ports")) {
      const std::string pp = ptr + "/ports";
      ExpectObject(j["ports"], pp, "an object of ports (name -> domain)");
      for (auto it = j["ports"].begin(); it != j["ports"].end(); ++it) {
        const std::string p = pp + "/" + EscapePointerToken(it.key());
        Name(it.key(), p, "port");
        def.ports.push_back({it.key(), String(it.value(), p, "a domain name such as \"rotational\""), At(p)});
      }
    }
    if (j.contains("variables")) {
      const std::string vp = ptr + "/variables";
      const Json& vars = j["variables"];
      if (vars.is_array()) {
        for (size_t i = 0; i < vars.size(); ++i) {
          const std::string p = vp + "/" + std::to_string(i);
          VariableDef v;
          v.name = String(vars[i], p, "a variable name");
          Name(v.name, p, "variable");
          v.where = At(p);
          def.variables.push_back(std::move(v));
        }
      } else if (vars.is_object()) {
        for (auto it = vars.begin(); it != vars.end(); ++it) {
          const std::string p = vp + "/" + EscapePointerToken(it.key());
          Name(it.key(), p, "variable");
          VariableDef v;
          v.name = it.key();
          v.where = At(p);
          ExpectObject(it.value(), p, "an object {\"unit\": ..., \"start\": ..., \"fixed\": ...}");
          CheckKeys(it.value(), p, kVariableKeys, "variable " + Quote(it.key()));
          const Json& o = it.value();
          if (o.contains("unit")) {
            v.unit = String(o["unit"], p + "/unit", "a unit string");
            v.unit_where = At(p + "/unit");
          }
          if (o.contains("start")) v.start = ReadValue(o["start"], p + "/start", "a number or a number with a unit");
          if (o.contains("fixed")) v.fixed = Bool(o["fixed"], p + "/fixed");
          if (o.contains("description")) v.description = String(o["description"], p + "/description", "a string");
          def.variables.push_back(std::move(v));
        }
      } else {
        Fail(vp, "expected a list of variable names or an object (name -> {\"unit\", \"start\", \"fixed\"}), got " +
                     KindOf(vars));
      }
    }
    if (j.contains("equations")) {
      const std::string ep = ptr + "/equations";
      const Json& eqs = j["equations"];
      if (!eqs.is_array()) Fail(ep, "expected a list of equation strings (\"lhs = rhs\"), got " + KindOf(eqs));
      for (size_t i = 0; i < eqs.size(); ++i) {
        const std::string p = ep + "/" + std::to_string(i);
        def.equations.push_back(
            {String(eqs[i], p, "an equation string (\"lhs = rhs\")"), At(p), loc_->Find(p).plain_string});
      }
    }
  }

  void ReadComponents(const Json& j, const std::string& ptr, std::vector<ComponentDef>& out) const {
    ExpectObject(j, ptr, "an object of components (name -> {\"type\": ...})");
    for (auto it = j.begin(); it != j.end(); ++it) {
      const std::string p = ptr + "/" + EscapePointerToken(it.key());
      Name(it.key(), p, "component");
      const Json& c = it.value();
      ExpectObject(c, p, "a component object {\"type\": ...}");
      ComponentDef d;
      d.name = it.key();
      d.where = At(p);
      if (!c.contains("type")) Fail(p, "component " + Quote(d.name) + " has no \"type\"");
      d.type = String(c["type"], p + "/type", "a component type name such as \"rotational.Inertia\"");
      d.type_where = At(p + "/type");
      const bool custom = d.type == "Equations";
      for (auto k = c.begin(); k != c.end(); ++k) {
        const std::string& key = k.key();
        if (std::find(kComponentKeys.begin(), kComponentKeys.end(), key) != kComponentKeys.end()) continue;
        const bool custom_key = std::find(kEquationsKeys.begin(), kEquationsKeys.end(), key) != kEquationsKeys.end();
        if (custom_key && custom) continue;
        const std::string kp = p + "/" + EscapePointerToken(key);
        if (custom_key)
          Fail(kp, "key " + Quote(key) + " belongs to components of type \"Equations\" (this one is " + Quote(d.type) +
                       ")");
        std::vector<std::string> allowed = kComponentKeys;
        if (custom) allowed.insert(allowed.end(), kEquationsKeys.begin(), kEquationsKeys.end());
        Fail(kp, "unknown key " + Quote(key) + " in component " + Quote(d.name) + model::DidYouMean(key, allowed));
      }
      if (c.contains("description")) d.description = String(c["description"], p + "/description", "a string");
      if (c.contains("params")) ReadParams(c["params"], p + "/params", d.params);
      if (c.contains("start")) ReadStarts(c["start"], p + "/start", d.starts);
      if (custom) {
        d.custom.emplace();
        ReadEquationsBody(c, p, *d.custom);
      }
      out.push_back(std::move(d));
    }
  }

  void ReadConnections(const Json& j, const std::string& ptr, std::vector<ConnectionDef>& out) const {
    if (!j.is_array()) Fail(ptr, "expected a list of connection sets (each a list of port paths), got " + KindOf(j));
    for (size_t i = 0; i < j.size(); ++i) {
      const std::string p = ptr + "/" + std::to_string(i);
      const Json& set = j[i];
      if (!set.is_array())
        Fail(p, "expected a connection set (a list of port paths such as [\"J1.flange_b\", \"J2.flange_a\"]), got " +
                    KindOf(set));
      ConnectionDef c;
      c.where = At(p);
      for (size_t k = 0; k < set.size(); ++k) {
        const std::string pk = p + "/" + std::to_string(k);
        c.ports.push_back(String(set[k], pk, "a port path such as \"J1.flange_a\""));
        c.port_where.push_back(At(pk));
      }
      out.push_back(std::move(c));
    }
  }

  void ReadSubsystems(const Json& j, std::vector<SubsystemDef>& out) const {
    ExpectObject(j, "/subsystems", "an object of subsystem definitions (name -> {...})");
    for (auto it = j.begin(); it != j.end(); ++it) {
      const std::string p = "/subsystems/" + EscapePointerToken(it.key());
      Name(it.key(), p, "subsystem");
      const Json& s = it.value();
      ExpectObject(s, p, "a subsystem object {\"components\": ..., \"connections\": ..., \"ports\": ...}");
      CheckKeys(s, p, kSubsystemKeys, "subsystem " + Quote(it.key()));
      SubsystemDef d;
      d.name = it.key();
      d.where = At(p);
      if (s.contains("description")) d.description = String(s["description"], p + "/description", "a string");
      if (s.contains("parameters")) ReadParameters(s["parameters"], p + "/parameters", d.parameters);
      if (s.contains("components")) ReadComponents(s["components"], p + "/components", d.components);
      if (s.contains("connections")) ReadConnections(s["connections"], p + "/connections", d.connections);
      if (s.contains("ports")) {
        const std::string pp = p + "/ports";
        ExpectObject(s["ports"], pp, "an object of ports (exported name -> inner port path)");
        for (auto k = s["ports"].begin(); k != s["ports"].end(); ++k) {
          const std::string pk = pp + "/" + EscapePointerToken(k.key());
          Name(k.key(), pk, "port");
          d.ports.push_back({k.key(), String(k.value(), pk, "an inner port path such as \"J.flange_a\""), At(pk)});
        }
      }
      out.push_back(std::move(d));
    }
  }

  void ReadInitial(const Json& j, std::vector<InitialDef>& out) const {
    if (j.is_object()) {
      for (auto it = j.begin(); it != j.end(); ++it) {
        const std::string p = "/initial/" + EscapePointerToken(it.key());
        InitialDef d;
        d.lhs = it.key();
        d.where = At(p);
        d.value = ReadValue(it.value(), p, "a number, a number with a unit or an expression");
        out.push_back(std::move(d));
      }
      return;
    }
    if (!j.is_array())
      Fail("/initial",
           "expected an object (\"J1.w\": \"100 rpm\") or a list of equations (\"der(J1.w) = 0\"), got " + KindOf(j));
    for (size_t i = 0; i < j.size(); ++i) {
      const std::string p = "/initial/" + std::to_string(i);
      InitialDef d;
      d.is_equation = true;
      d.where = At(p);
      d.equation = {String(j[i], p, "an equation string (\"lhs = rhs\")"), At(p), loc_->Find(p).plain_string};
      out.push_back(std::move(d));
    }
  }

  void ReadExperiment(const Json& j, ExperimentDef& e) const {
    ExpectObject(j, "/experiment", "an object {\"start\", \"stop\", \"interval\" or \"times\", ...}");
    CheckKeys(j, "/experiment", kExperimentKeys, "\"experiment\"");
    e.present = true;
    e.where = At("/experiment");
    auto get = [&](const char* key, std::optional<Value>& slot) {
      if (j.contains(key)) slot = ReadValue(j[key], std::string("/experiment/") + key, "a number");
    };
    get("start", e.start);
    get("stop", e.stop);
    get("interval", e.interval);
    get("times", e.times);
    get("rtol", e.rtol);
    get("atol", e.atol);
    get("max_step", e.max_step);
  }

  std::string_view text_;
  std::string file_;
  const JsonLocations* loc_ = nullptr;
};

}  // namespace

std::string Value::KindName() const {
  switch (data.index()) {
    case 0:
      return "a number";
    case 1:
      return "true/false";
    case 2:
      return "a string";
    case 3:
      return "a list of numbers";
    default:
      return "a table";
  }
}

model::StructuralValue Value::Structural() const {
  return std::visit([](const auto& x) { return model::StructuralValue(x); }, data);
}

bool IsIdentifier(std::string_view name) {
  if (name.empty()) return false;
  auto start = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; };
  if (!start(name[0])) return false;
  for (char c : name)
    if (!start(c) && !(c >= '0' && c <= '9')) return false;
  static constexpr std::string_view kReserved[] = {"if",  "then", "elseif", "else", "and",  "or",
                                                   "not", "time", "pi",     "true", "false"};
  return std::find(std::begin(kReserved), std::end(kReserved), name) == std::end(kReserved);
}

Value ParseValueText(const std::string& text, const Location& where) {
  Value v;
  v.where = where;
  v.data = text;
  Json j;
  try {
    j = Json::parse(text);
  } catch (const Json::exception&) {
    return v;  // not JSON: a unit string or an expression
  }
  auto numbers = [&](const Json& list) {
    std::vector<double> xs;
    for (const Json& x : list) {
      if (!x.is_number()) throw Error("expected a list of numbers or a table (a list of rows of numbers)", where);
      xs.push_back(x.get<double>());
    }
    return xs;
  };
  if (j.is_number()) {
    v.data = j.get<double>();
  } else if (j.is_boolean()) {
    v.data = j.get<bool>();
  } else if (j.is_string()) {
    v.data = j.get<std::string>();
  } else if (j.is_array()) {
    if (j.empty() || !j[0].is_array()) {
      v.data = numbers(j);
    } else {
      model::Table t;
      for (const Json& row : j) {
        if (!row.is_array()) throw Error("expected a list of numbers or a table (a list of rows of numbers)", where);
        t.push_back(numbers(row));
      }
      v.data = std::move(t);
    }
  }
  return v;
}

Netlist ReadNetlist(std::string_view text, const std::string& file) { return Reader(text, file).Read(); }

JsonLocations CheckJsonText(std::string_view text, const std::string& file) { return Reader(text, file).Check(); }

std::string ReadTextFile(const std::string& path, const std::string& what, const Location& where) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot read " + what + " '" + path + "': " + std::strerror(errno), where);
  std::ostringstream os;
  os << in.rdbuf();
  if (in.bad()) throw Error("cannot read " + what + " '" + path + "': " + std::strerror(errno), where);
  return os.str();
}

Netlist ReadNetlistFile(const std::string& path) { return ReadNetlist(ReadTextFile(path, "netlist file"), path); }

}  // namespace netdae::netlist
