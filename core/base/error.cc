// core/base/error.cc: formatting of located diagnostics.
#include "core/base/error.h"

#include <cstdio>
#include <cstdlib>

namespace netdae {

std::string Location::Format() const {
  std::string out;
  if (!file.empty()) {
    out += file;
    if (line > 0) {
      out += ':';
      out += std::to_string(line);
      if (column > 0) {
        out += ':';
        out += std::to_string(column);
      }
    }
  }
  if (!pointer.empty()) {
    if (!out.empty()) out += ": ";
    out += pointer;
  }
  if (!component.empty()) {
    if (!out.empty()) out += ": ";
    out += "component '";
    out += component;
    out += '\'';
  }
  if (!equation.empty()) {
    if (!out.empty()) out += ": ";
    out += "equation '";
    out += equation;
    out += '\'';
  }
  return out;
}

namespace {
std::string Compose(const std::string& message, const Location& where) {
  const std::string loc = where.Format();
  return loc.empty() ? message : loc + ": " + message;
}
}  // namespace

Error::Error(std::string message, Location where)
    : std::runtime_error(Compose(message, where)), message_(std::move(message)), where_(std::move(where)) {}

Error Error::WithLocation(const Location& outer) const {
  Location w = where_;
  if (w.file.empty()) w.file = outer.file;
  if (w.pointer.empty()) w.pointer = outer.pointer;
  if (w.line == 0 && w.column == 0) {
    w.line = outer.line;
    w.column = outer.column;
  } else if (w.line == 0) {
    w.line = outer.line;  // a column within an expression keeps its own column
  }
  if (w.component.empty()) w.component = outer.component;
  if (w.equation.empty()) w.equation = outer.equation;
  return Error(message_, w);
}

void InternalError(const char* invariant, const char* file, int line) {
  std::fprintf(stderr, "netdae internal error: invariant '%s' failed at %s:%d\n", invariant, file, line);
  std::abort();
}

}  // namespace netdae
