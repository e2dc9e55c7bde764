// core/base/error.h: netdae::Error, the one exception type for user mistakes, carrying where it came
// from (netlist file, JSON Pointer, line:column, component instance, equation origin).
#pragma once

#include <stdexcept>
#include <string>

namespace netdae {

/// Where a diagnostic points in what the user wrote. Every field is optional.
struct Location {
  std::string file{};          // netlist path as given
  std::string pointer{};       // JSON Pointer, e.g. /components/fw/params/J
  int line = 0;              // 1-based, 0 if unknown
  int column = 0;            // 1-based, 0 if unknown
  std::string component{};     // qualified instance name, e.g. leg3.pump
  std::string equation{};      // equation source text
  /// "file:line:col: /pointer" (only the parts that are known).
  std::string Format() const;
};

/// A user mistake: bad netlist, bad expression, bad model structure. The message says what was
/// expected; what() is the located, formatted message.
class Error : public std::runtime_error {
 public:
  explicit Error(std::string message, Location where = {});
  const std::string& message() const { return message_; }
  const Location& where() const { return where_; }
  /// A copy with more location filled in (fields already set are kept).
  Error WithLocation(const Location& outer) const;

 private:
  std::string message_;
  Location where_;
};

/// Aborts with the invariant's text: for broken internal invariants, never for user input.
[[noreturn]] void InternalError(const char* invariant, const char* file, int line);

}  // namespace netdae

#define NETDAE_CHECK(cond) \
  do {                     \
    if (!(cond)) ::netdae::InternalError(#cond, __FILE__, __LINE__); \
  } while (0)
