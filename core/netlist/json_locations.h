// core/netlist/json_locations.h: where every value of a JSON text starts (line:column by JSON
// Pointer), found by one scan of the raw text, and line:column of a byte offset for parse errors.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <unordered_map>

#include "core/base/error.h"

namespace netdae::netlist {

/// Where a value starts in the text. Lines and columns are 1-based; columns count code points.
struct JsonPosition {
  int line = 0;  // 0: unknown
  int column = 0;
  size_t offset = 0;          // byte offset of the value's first character
  bool plain_string = false;  // a string without escapes: its characters map 1:1 onto columns
};

/// The position of every value of one JSON text, by JSON Pointer ("" is the root value).
class JsonLocations {
 public:
  /// Deepest nesting the scanner accepts (a netlist needs about eight levels).
  static constexpr int kMaxDepth = 64;

  JsonLocations() = default;

  /// Scans `text`, which nlohmann-json has already accepted. Throws netdae::Error located in `file`
  /// for a key that appears twice in one object, or for nesting deeper than kMaxDepth.
  static JsonLocations Scan(std::string_view text, const std::string& file);

  /// The position of the value at `pointer`, or a zero position if there is none.
  JsonPosition Find(const std::string& pointer) const;
  /// A Location with this file, `pointer`, and the line and column of its value (when known).
  Location At(const std::string& pointer) const;
  /// The file named in every Location made here.
  const std::string& file() const { return file_; }

 private:
  std::string file_;
  std::unordered_map<std::string, JsonPosition> positions_;
};

/// Line and column (1-based, columns in code points) of byte `offset` of `text`.
JsonPosition PositionOf(std::string_view text, size_t offset);

/// One JSON Pointer reference token: '~' becomes "~0" and '/' becomes "~1" (RFC 6901).
std::string EscapePointerToken(std::string_view token);

}  // namespace netdae::netlist
