// solver/batch/study.cc: the study file reader. It includes nlohmann-json like core/netlist does
// (the one other place): the study is a JSON file, and its errors are located the same way, by
// JSON Pointer and line:column (core/netlist/json_locations.h).
#include "solver/batch/study.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/model/component.h"
#include "core/netlist/json_locations.h"
#include "core/netlist/netlist.h"
#include "core/netlist/values.h"

namespace netdae::batch {

std::string FormatNumber(double v) {
  if (std::isnan(v)) return "nan";  // to_chars would print the sign bit ("-nan")
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

namespace {

using Json = nlohmann::ordered_json;
namespace fs = std::filesystem;

std::string Quote(const std::string& s) { return "'" + s + "'"; }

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

const std::vector<std::string> kTopKeys = {"$schema", "netdae_study", "name",       "description", "model",  "factors",
                                           "design",  "cases",        "experiment", "metrics",     "results"};
const std::vector<std::string> kFactorKeys = {"values", "range", "count",    "scale",      "distribution",
                                              "min",    "max",   "mean",     "sd",         "mu",
                                              "sigma",  "unit",  "baseline", "description"};
const std::vector<std::string> kDesignKeys = {"type", "samples", "seed"};
const std::vector<std::string> kDesignTypes = {"full_factorial", "one_at_a_time", "latin_hypercube", "cases"};
const std::vector<std::string> kCaseKeys = {"id", "description", "set", "experiment"};
const std::vector<std::string> kExperimentKeys = {"start", "stop", "interval", "times", "rtol", "atol", "max_step"};
const std::vector<std::string> kMetricKeys = {"expr", "from", "to", "unit", "description"};
const std::vector<std::string> kDistributions = {"uniform", "loguniform", "normal", "lognormal"};
const std::vector<std::string> kResultFormats = {"csv", "hdf5", "none"};

// Case ids name files: letters, digits, '_', '-' and '.', not starting with '.' or '-'.
bool IsCaseId(const std::string& id) {
  if (id.empty() || id.size() > 100 || id[0] == '.' || id[0] == '-') return false;
  return std::all_of(id.begin(), id.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' ||
           c == '.';
  });
}

class StudyReader {
 public:
  StudyReader(const std::string& text, const std::string& path, const units::UnitSystem& units)
      : text_(text), path_(path), units_(units) {}

  Study Read() {
    // The netlist reader's check gives located JSON syntax errors and refuses duplicate keys.
    loc_ = netlist::CheckJsonText(text_, path_);
    const Json root = Json::parse(text_);
    Study s;
    s.path = path_;
    s.text = text_;
    if (!root.is_object()) Fail("", "a study is a JSON object ({\"netdae_study\": 1, ...}), got " + KindOf(root));
    CheckKeys(root, "", kTopKeys, "a study");
    ReadVersion(root);
    if (root.contains("name")) s.name = String(root["name"], "/name", "a string");
    if (root.contains("description")) s.description = String(root["description"], "/description", "a string");
    ReadModel(root, s);
    if (root.contains("factors")) ReadFactors(root["factors"], s);
    ReadDesign(root, s);
    if (root.contains("cases")) ReadCases(root["cases"], s);
    if (root.contains("experiment")) s.experiment = ReadExperiment(root["experiment"], "/experiment");
    if (root.contains("metrics")) ReadMetrics(root["metrics"], s);
    if (root.contains("results")) {
      const std::string r = String(root["results"], "/results", "\"csv\", \"hdf5\" or \"none\"");
      if (r == "csv") {
        s.results = ResultFormat::kCsv;
      } else if (r == "hdf5") {
        s.results = ResultFormat::kHdf5;
      } else if (r == "none") {
        s.results = ResultFormat::kNone;
      } else {
        Fail("/results",
             "unknown result format " + Quote(r) + " (csv, hdf5 or none)" + model::DidYouMean(r, kResultFormats));
      }
    }
    CheckDesign(s);
    return s;
  }

 private:
  Location At(const std::string& ptr) const { return loc_.At(ptr); }
  [[noreturn]] void Fail(const std::string& ptr, const std::string& message) const { throw Error(message, At(ptr)); }

  void CheckKeys(const Json& obj, const std::string& ptr, const std::vector<std::string>& allowed,
                 const std::string& context) const {
    for (auto it = obj.begin(); it != obj.end(); ++it) {
      if (std::find(allowed.begin(), allowed.end(), it.key()) != allowed.end()) continue;
      Fail(ptr + "/" + netlist::EscapePointerToken(it.key()),
           "unknown key " + Quote(it.key()) + " in " + context + model::DidYouMean(it.key(), allowed));
    }
  }

  std::string String(const Json& j, const std::string& ptr, const std::string& what) const {
    if (!j.is_string()) Fail(ptr, "expected " + what + ", got " + KindOf(j));
    return j.get<std::string>();
  }

  double Number(const Json& j, const std::string& ptr, const std::string& what) const {
    if (!j.is_number()) Fail(ptr, "expected " + what + ", got " + KindOf(j));
    return j.get<double>();
  }

  long long Integer(const Json& j, const std::string& ptr, const std::string& what, long long min) const {
    if (!j.is_number_integer() || (j.is_number_unsigned() && j.get<uint64_t>() > INT64_MAX))
      Fail(ptr, "expected " + what + ", got " + (j.is_number() ? "a non-integer number" : KindOf(j)));
    const long long v = j.get<long long>();
    if (v < min) Fail(ptr, "expected " + what + " (at least " + std::to_string(min) + "), got " + std::to_string(v));
    return v;
  }

  void ReadVersion(const Json& root) const {
    if (!root.contains("netdae_study")) {
      Fail("", "missing \"netdae_study\": the study format version (write \"netdae_study\": " +
                   std::to_string(kStudyFormatVersion) + ")");
    }
    const Json& v = root["netdae_study"];
    if (!v.is_number_integer() || v.get<long long>() != kStudyFormatVersion) {
      Fail("/netdae_study", "unsupported study format " + v.dump() +
                                ": this netdae reads \"netdae_study\": " + std::to_string(kStudyFormatVersion));
    }
  }

  void ReadModel(const Json& root, Study& s) const {
    if (!root.contains("model")) Fail("", "missing \"model\": the base netlist, relative to the study file");
    const std::string m = String(root["model"], "/model", "the path of the base netlist");
    if (m.empty()) Fail("/model", "empty netlist path");
    s.model = (fs::path(path_).parent_path() / m).lexically_normal().string();
    s.model_where = At("/model");
    std::error_code ec;
    if (!fs::is_regular_file(s.model, ec)) {
      Fail("/model", "no netlist file " + Quote(s.model) + " (the path is relative to the study file)");
    }
  }

  // A time [s] or a dimensionless number: a JSON number, or a string "number unit".
  double Quantity(const Json& j, const std::string& ptr, const std::string& what, bool seconds) const {
    if (j.is_number()) return j.get<double>();
    if (!j.is_string()) {
      Fail(ptr, "expected " + what + (seconds ? " (a number of seconds or \"number unit\")" : " (a number)") +
                    ", got " + KindOf(j));
    }
    try {
      const units::Quantity q = units_.ParseQuantity(j.get<std::string>());
      if (q.unit == "1") return q.value_si;
      units_.CheckDimension(q.unit, seconds ? "s" : "1");
      return q.value_si;
    } catch (const Error& e) {
      Fail(ptr, what + ": " + e.message());
    }
  }

  ExperimentOverride ReadExperiment(const Json& j, const std::string& ptr) const {
    if (!j.is_object()) Fail(ptr, "expected an experiment object ({\"stop\": 10, ...}), got " + KindOf(j));
    CheckKeys(j, ptr, kExperimentKeys, "an experiment");
    ExperimentOverride e;
    e.where = At(ptr);
    auto time = [&](const char* key, std::optional<double>& out, bool seconds, bool positive) {
      if (!j.contains(key)) return;
      const std::string p = ptr + "/" + key;
      out = Quantity(j[key], p, std::string("\"") + key + "\"", seconds);
      if (positive && !(*out > 0)) Fail(p, std::string("\"") + key + "\" must be > 0, got " + FormatNumber(*out));
      if (!std::isfinite(*out)) Fail(p, std::string("\"") + key + "\" must be finite");
    };
    time("start", e.start, true, false);
    time("stop", e.stop, true, false);
    time("interval", e.interval, true, true);
    time("rtol", e.rtol, false, true);
    time("atol", e.atol, false, true);
    time("max_step", e.max_step, true, false);
    if (e.max_step && *e.max_step < 0) Fail(ptr + "/max_step", "\"max_step\" must be >= 0 (0: no limit)");
    if (e.start && e.stop && !(*e.stop > *e.start)) {
      Fail(ptr + "/stop",
           "\"stop\" (" + FormatNumber(*e.stop) + ") must be greater than \"start\" (" + FormatNumber(*e.start) + ")");
    }
    if (j.contains("times")) {
      if (e.interval) Fail(ptr + "/times", "give either \"interval\" or \"times\", not both");
      const Json& t = j["times"];
      if (!t.is_array() || t.empty())
        Fail(ptr + "/times", "expected a non-empty list of output times, got " + KindOf(t));
      std::vector<double> times;
      for (size_t i = 0; i < t.size(); ++i) {
        const std::string p = ptr + "/times/" + std::to_string(i);
        times.push_back(Quantity(t[i], p, "an output time", true));
        if (i > 0 && !(times[i] > times[i - 1])) Fail(p, "output times must be strictly increasing");
      }
      e.times = std::move(times);
    }
    return e;
  }

  // A parameter path as --set takes it: identifiers joined by dots.
  void CheckPath(const std::string& path, const std::string& ptr) const {
    size_t start = 0;
    for (;;) {
      const size_t dot = path.find('.', start);
      const std::string part = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
      if (!netlist::IsIdentifier(part)) {
        Fail(ptr, "factor path " + Quote(path) +
                      " is not a parameter path like \"J_fw\", \"fw.J\" or \"leg3.pump.D\" (names joined by dots)");
      }
      if (dot == std::string::npos) return;
      start = dot + 1;
    }
  }

  SetValue ReadSetValue(const Json& j, const std::string& ptr, const std::string& unit) const {
    SetValue v;
    v.where = At(ptr);
    if (j.is_number()) {
      const double x = j.get<double>();
      if (unit.empty()) {
        v.kind = SetValue::Kind::kNumber;
        v.number = x;
        v.text = v.display = FormatNumber(x);
      } else {
        v.kind = SetValue::Kind::kString;
        v.text = v.display = FormatNumber(x) + " " + unit;
      }
      return v;
    }
    if (j.is_string()) {
      v.kind = SetValue::Kind::kString;
      v.display = j.get<std::string>();
      // --set reads its text as JSON first: keep a string that would read as something else a string.
      const bool other = Json::accept(v.display) && !Json::parse(v.display).is_string();
      v.text = other ? Json(v.display).dump() : v.display;
      return v;
    }
    if (j.is_boolean() || j.is_array()) {
      v.kind = SetValue::Kind::kOther;
      v.text = v.display = j.dump();
      return v;
    }
    Fail(ptr, "expected a value (a number, \"number unit\", an expression, true/false, a list or a table), got " +
                  KindOf(j));
  }

  void ReadFactors(const Json& j, Study& s) const {
    if (!j.is_object()) Fail("/factors", "expected an object of parameter paths, got " + KindOf(j));
    for (auto it = j.begin(); it != j.end(); ++it) {
      const std::string ptr = "/factors/" + netlist::EscapePointerToken(it.key());
      CheckPath(it.key(), ptr);
      s.factors.push_back(ReadFactor(it.key(), it.value(), ptr));
    }
  }

  Factor ReadFactor(const std::string& path, const Json& j, const std::string& ptr) const {
    Factor f;
    f.path = path;
    f.where = At(ptr);
    if (j.is_array()) {
      if (j.empty()) Fail(ptr, "a factor needs at least one value");
      for (size_t i = 0; i < j.size(); ++i) f.levels.push_back(ReadSetValue(j[i], ptr + "/" + std::to_string(i), ""));
      return f;
    }
    if (!j.is_object()) {
      Fail(ptr,
           "expected a list of values or an object with \"values\", \"range\" or \"distribution\", got " + KindOf(j));
    }
    CheckKeys(j, ptr, kFactorKeys, "a factor");
    if (j.contains("unit")) {
      f.unit = String(j["unit"], ptr + "/unit", "a unit string");
      try {
        units_.ToSI(1.0, f.unit);
      } catch (const Error& e) {
        Fail(ptr + "/unit", e.message());
      }
    }
    const int forms = int(j.contains("values")) + int(j.contains("range")) + int(j.contains("distribution"));
    if (forms != 1) Fail(ptr, "a factor has exactly one of \"values\", \"range\" and \"distribution\"");
    auto only = [&](const std::vector<std::string>& allowed, const std::string& context) {
      std::vector<std::string> keys = allowed;
      for (const char* k : {"unit", "baseline", "description"}) keys.push_back(k);
      CheckKeys(j, ptr, keys, context);
    };
    if (j.contains("values")) {
      only({"values"}, "a factor with \"values\"");
      const Json& vs = j["values"];
      if (!vs.is_array() || vs.empty()) Fail(ptr + "/values", "expected a non-empty list of values, got " + KindOf(vs));
      for (size_t i = 0; i < vs.size(); ++i)
        f.levels.push_back(ReadSetValue(vs[i], ptr + "/values/" + std::to_string(i), f.unit));
    } else if (j.contains("range")) {
      only({"range", "count", "scale"}, "a factor with a \"range\"");
      ReadRange(j, ptr, f);
    } else {
      ReadDistribution(j, ptr, f);
    }
    if (j.contains("baseline")) f.baseline = ReadSetValue(j["baseline"], ptr + "/baseline", f.unit);
    return f;
  }

  void ReadRange(const Json& j, const std::string& ptr, Factor& f) const {
    const Json& r = j["range"];
    if (!r.is_array() || r.size() != 2 || !r[0].is_number() || !r[1].is_number())
      Fail(ptr + "/range", "expected [low, high] (two numbers, in the factor's \"unit\" if it has one)");
    const double lo = r[0].get<double>(), hi = r[1].get<double>();
    bool log = false;
    if (j.contains("scale")) {
      const std::string sc = String(j["scale"], ptr + "/scale", "\"linear\" or \"log\"");
      if (sc != "linear" && sc != "log") Fail(ptr + "/scale", "expected \"linear\" or \"log\", got " + Quote(sc));
      log = sc == "log";
    }
    if (log && !(lo > 0 && hi > 0)) Fail(ptr + "/range", "a log-scale range needs low and high > 0");
    if (!j.contains("count")) {
      // Without a count a range is a continuous uniform distribution (Latin hypercube only).
      if (!(hi > lo)) Fail(ptr + "/range", "a range needs high > low");
      f.distribution = log ? Distribution::kLogUniform : Distribution::kUniform;
      f.a = lo;
      f.b = hi;
      return;
    }
    const long long n = Integer(j["count"], ptr + "/count", "a number of levels", 1);
    if (n > 1'000'000) Fail(ptr + "/count", "more than 1000000 levels");
    for (long long i = 0; i < n; ++i) {
      const double frac = n == 1 ? 0.0 : static_cast<double>(i) / static_cast<double>(n - 1);
      double x = log ? std::exp(std::log(lo) + frac * (std::log(hi) - std::log(lo))) : lo + frac * (hi - lo);
      if (i == n - 1 && n > 1) x = hi;  // the end points exactly as written
      if (i == 0) x = lo;
      f.levels.push_back(ReadSetValue(Json(x), ptr + "/range", f.unit));
    }
  }

  void ReadDistribution(const Json& j, const std::string& ptr, Factor& f) const {
    const std::string d = String(j["distribution"], ptr + "/distribution", "a distribution name");
    std::vector<std::string> params;
    if (d == "uniform" || d == "loguniform") {
      f.distribution = d == "uniform" ? Distribution::kUniform : Distribution::kLogUniform;
      params = {"min", "max"};
    } else if (d == "normal") {
      f.distribution = Distribution::kNormal;
      params = {"mean", "sd"};
    } else if (d == "lognormal") {
      f.distribution = Distribution::kLogNormal;
      params = {"mu", "sigma"};
    } else {
      Fail(ptr + "/distribution", "unknown distribution " + Quote(d) + " (uniform, loguniform, normal, lognormal)" +
                                      model::DidYouMean(d, kDistributions));
    }
    std::vector<std::string> keys = params;
    keys.push_back("distribution");
    for (const char* k : {"unit", "baseline", "description"}) keys.push_back(k);
    CheckKeys(j, ptr, keys, "a " + d + " distribution");
    for (const std::string& p : params)
      if (!j.contains(p)) Fail(ptr, "a " + d + " distribution needs \"" + params[0] + "\" and \"" + params[1] + "\"");
    f.a = Number(j[params[0]], ptr + "/" + params[0], "a number");
    f.b = Number(j[params[1]], ptr + "/" + params[1], "a number");
    if (f.distribution == Distribution::kUniform && !(f.b > f.a)) Fail(ptr + "/max", "\"max\" must be > \"min\"");
    if (f.distribution == Distribution::kLogUniform && !(f.a > 0 && f.b > f.a))
      Fail(ptr + "/max", "a loguniform distribution needs 0 < \"min\" < \"max\"");
    if (f.distribution == Distribution::kNormal && !(f.b > 0)) Fail(ptr + "/sd", "\"sd\" must be > 0");
    if (f.distribution == Distribution::kLogNormal && !(f.b > 0)) Fail(ptr + "/sigma", "\"sigma\" must be > 0");
  }

  void ReadDesign(const Json& root, Study& s) const {
    s.design.type = s.factors.empty() ? DesignType::kCasesOnly : DesignType::kFullFactorial;
    if (!root.contains("design")) {
      s.design.where = At("");
      return;
    }
    const Json& d = root["design"];
    s.design.where = At("/design");
    std::string type;
    std::string type_ptr = "/design";
    if (d.is_string()) {
      type = d.get<std::string>();
    } else if (d.is_object()) {
      CheckKeys(d, "/design", kDesignKeys, "the design");
      if (!d.contains("type")) Fail("/design", "the design needs a \"type\" (" + JoinTypes() + ")");
      type_ptr = "/design/type";
      type = String(d["type"], type_ptr, "a design type");
    } else {
      Fail("/design", "expected a design type or an object {\"type\": ...}, got " + KindOf(d));
    }
    if (type == "full_factorial") {
      s.design.type = DesignType::kFullFactorial;
    } else if (type == "one_at_a_time") {
      s.design.type = DesignType::kOneAtATime;
    } else if (type == "latin_hypercube") {
      s.design.type = DesignType::kLatinHypercube;
    } else if (type == "cases") {
      s.design.type = DesignType::kCasesOnly;
    } else {
      Fail(type_ptr,
           "unknown design " + Quote(type) + " (" + JoinTypes() + ")" + model::DidYouMean(type, kDesignTypes));
    }
    const bool lhs = s.design.type == DesignType::kLatinHypercube;
    if (d.is_object()) {
      for (const char* k : {"samples", "seed"}) {
        if (d.contains(k) && !lhs)
          Fail(std::string("/design/") + k, std::string("\"") + k + "\" is for latin_hypercube designs");
      }
    }
    if (lhs) {
      if (!d.is_object() || !d.contains("samples"))
        Fail("/design", "a latin_hypercube design needs \"samples\" (the number of cases)");
      const long long n = Integer(d["samples"], "/design/samples", "a number of samples", 1);
      if (n > 10'000'000) Fail("/design/samples", "more than 10000000 samples");
      s.design.samples = static_cast<int>(n);
      if (d.contains("seed")) {
        const Json& seed = d["seed"];
        if (!seed.is_number_integer() ||
            (seed.is_number_integer() && !seed.is_number_unsigned() && seed.get<long long>() < 0))
          Fail("/design/seed",
               "expected a seed (an integer >= 0), got " + (seed.is_number() ? seed.dump() : KindOf(seed)));
        s.design.seed = seed.get<uint64_t>();
      }
    }
  }

  static std::string JoinTypes() { return "full_factorial, one_at_a_time, latin_hypercube or cases"; }

  void ReadCases(const Json& j, Study& s) const {
    if (!j.is_array()) Fail("/cases", "expected a list of cases, got " + KindOf(j));
    for (size_t i = 0; i < j.size(); ++i) {
      const std::string ptr = "/cases/" + std::to_string(i);
      const Json& c = j[i];
      if (!c.is_object()) Fail(ptr, "expected a case object ({\"id\": ..., \"set\": {...}}), got " + KindOf(c));
      CheckKeys(c, ptr, kCaseKeys, "a case");
      CaseDef d;
      d.where = At(ptr);
      if (c.contains("id")) {
        d.id = String(c["id"], ptr + "/id", "a case id");
        if (!IsCaseId(d.id)) {
          Fail(ptr + "/id",
               "case id " + Quote(d.id) +
                   " must be letters, digits, '_', '-' or '.' (it names files), not starting with '.' or '-'");
        }
      }
      if (c.contains("description")) d.description = String(c["description"], ptr + "/description", "a string");
      if (c.contains("set")) {
        const Json& set = c["set"];
        if (!set.is_object())
          Fail(ptr + "/set", "expected an object of parameter paths and values, got " + KindOf(set));
        for (auto it = set.begin(); it != set.end(); ++it) {
          const std::string p = ptr + "/set/" + netlist::EscapePointerToken(it.key());
          CheckPath(it.key(), p);
          d.sets.emplace_back(it.key(), ReadSetValue(it.value(), p, ""));
        }
      }
      if (c.contains("experiment")) d.experiment = ReadExperiment(c["experiment"], ptr + "/experiment");
      s.cases.push_back(std::move(d));
    }
  }

  void ReadMetrics(const Json& j, Study& s) const {
    if (!j.is_object()) Fail("/metrics", "expected an object of metric names and expressions, got " + KindOf(j));
    for (auto it = j.begin(); it != j.end(); ++it) {
      const std::string ptr = "/metrics/" + netlist::EscapePointerToken(it.key());
      if (!netlist::IsIdentifier(it.key())) {
        Fail(ptr, "metric name " + Quote(it.key()) + " is not a name (a letter or '_', then letters, digits or '_')");
      }
      MetricDef m;
      m.name = it.key();
      const Json& v = it.value();
      std::string expr_ptr = ptr;
      if (v.is_object()) {
        CheckKeys(v, ptr, kMetricKeys, "a metric");
        if (!v.contains("expr")) Fail(ptr, "a metric needs \"expr\", e.g. \"max(engine.tau) - min(engine.tau)\"");
        expr_ptr = ptr + "/expr";
        if (v.contains("from")) m.from = Quantity(v["from"], ptr + "/from", "\"from\"", true);
        if (v.contains("to")) m.to = Quantity(v["to"], ptr + "/to", "\"to\"", true);
        if (m.from && m.to && !(*m.to >= *m.from)) Fail(ptr + "/to", "\"to\" must not be before \"from\"");
        if (v.contains("unit")) m.unit = String(v["unit"], ptr + "/unit", "a unit label");
        if (v.contains("description")) m.description = String(v["description"], ptr + "/description", "a string");
      } else if (!v.is_string()) {
        Fail(ptr,
             "expected a metric expression or an object {\"expr\": ..., \"from\": ..., \"to\": ...}, got " + KindOf(v));
      }
      const Json& e = v.is_object() ? v["expr"] : v;
      const std::string text = String(e, expr_ptr, "a metric expression");
      m.where = At(expr_ptr);
      try {
        m.expr = MetricExpr::Parse(text);
      } catch (const Error& err) {
        const Location w = netlist::InnerLocation(m.where, loc_.Find(expr_ptr).plain_string, err.where().column);
        throw Error("in metric " + Quote(m.name) + " '" + text + "': " + err.message(), w);
      }
      s.metrics.push_back(std::move(m));
    }
  }

  // What the chosen design needs from the factors.
  void CheckDesign(const Study& s) const {
    switch (s.design.type) {
      case DesignType::kFullFactorial:
      case DesignType::kOneAtATime:
        for (const Factor& f : s.factors) {
          if (f.distribution == Distribution::kNone) continue;
          throw Error("factor " + Quote(f.path) +
                          " has a distribution (or a range without \"count\"), which has no levels "
                          "for a " +
                          std::string(s.design.type == DesignType::kOneAtATime ? "one_at_a_time" : "full_factorial") +
                          " design: give \"values\" or a \"range\" with a \"count\", or use a latin_hypercube design",
                      f.where);
        }
        break;
      case DesignType::kLatinHypercube:
        if (s.factors.empty()) Fail("/design", "a latin_hypercube design needs factors");
        break;
      case DesignType::kCasesOnly:
        if (!s.factors.empty()) {
          Fail("/factors",
               "the \"cases\" design runs only the written \"cases\": remove \"factors\" or choose "
               "another design");
        }
        break;
    }
    for (const Factor& f : s.factors) {
      if (f.baseline && s.design.type != DesignType::kOneAtATime)
        throw Error("factor " + Quote(f.path) + ": \"baseline\" is for one_at_a_time designs", f.baseline->where);
    }
    if (s.factors.empty() && s.cases.empty()) Fail("", "the study has no cases: give \"factors\" or \"cases\"");
  }

  const std::string& text_;
  const std::string& path_;
  const units::UnitSystem& units_;
  netlist::JsonLocations loc_;
};

}  // namespace

Study ReadStudyText(const std::string& text, const std::string& path, const units::UnitSystem& units) {
  return StudyReader(text, path, units).Read();
}

Study ReadStudy(const std::string& path, const units::UnitSystem& units) {
  return ReadStudyText(netlist::ReadTextFile(path, "study file"), path, units);
}

}  // namespace netdae::batch
