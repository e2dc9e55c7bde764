// core/netlist/json_locations.cc: a single-pass, explicit-stack scanner that records where every
// value of a JSON text starts, by JSON Pointer.
#include "core/netlist/json_locations.h"

#include <cstdint>
#include <vector>

namespace netdae::netlist {

namespace {

// Runs only on text nlohmann-json has accepted, so it checks no grammar; but it never reads out of
// bounds whatever the text, and an explicit stack keeps deep nesting off the call stack.
class Scanner {
 public:
  Scanner(std::string_view text, const std::string& file) : text_(text), file_(file) {}

  std::unordered_map<std::string, JsonPosition> Run() {
    // nlohmann-json skips a UTF-8 byte order mark; so do we, without counting it as a column.
    if (text_.substr(0, 3) == "\xEF\xBB\xBF") pos_ = 3;
    SkipSpace();
    Value("");
    while (!frames_.empty() && pos_ < text_.size()) {
      SkipSpace();
      if (pos_ >= text_.size()) break;
      const char c = text_[pos_];
      Frame& f = frames_.back();
      if (c == '}' || c == ']') {
        Advance();
        frames_.pop_back();
        continue;
      }
      if (c == ',') {
        Advance();
        SkipSpace();
      }
      if (f.object) {
        if (pos_ >= text_.size() || text_[pos_] != '"') break;  // not JSON: stop recording
        const JsonPosition key_at = Here();
        std::string key = ReadString();
        SkipSpace();
        if (pos_ < text_.size() && text_[pos_] == ':') Advance();
        SkipSpace();
        std::string pointer = f.pointer + "/" + EscapePointerToken(key);
        const auto [it, fresh] = f.keys.emplace(key, key_at);
        if (!fresh) {
          const JsonPosition first = it->second;
          Location where{file_, pointer, key_at.line, key_at.column};
          throw Error("duplicate key '" + key + "' (first given at line " + std::to_string(first.line) + ", column " +
                          std::to_string(first.column) + "): names in an object must be unique",
                      where);
        }
        Value(std::move(pointer));
      } else {
        Value(f.pointer + "/" + std::to_string(f.count++));
      }
    }
    return std::move(positions_);
  }

 private:
  struct Frame {
    bool object;
    std::string pointer;
    size_t count = 0;
    std::unordered_map<std::string, JsonPosition> keys;  // key -> where the key is written
  };

  JsonPosition Here() const { return {line_, column_, pos_, false}; }

  void Advance() {
    const unsigned char b = static_cast<unsigned char>(text_[pos_++]);
    if (b == '\n') {
      ++line_;
      column_ = 1;
    } else if ((b & 0xC0) != 0x80) {
      ++column_;
    }
  }

  void SkipSpace() {
    while (pos_ < text_.size() &&
           (text_[pos_] == ' ' || text_[pos_] == '\t' || text_[pos_] == '\n' || text_[pos_] == '\r'))
      Advance();
  }

  // Records the value starting here; containers are pushed, scalars skipped.
  void Value(std::string pointer) {
    if (pos_ >= text_.size()) return;
    JsonPosition at = Here();
    const char c = text_[pos_];
    if (c == '{' || c == '[') {
      if (static_cast<int>(frames_.size()) >= JsonLocations::kMaxDepth) {
        throw Error("JSON nested too deeply (more than " + std::to_string(JsonLocations::kMaxDepth) + " levels)",
                    Location{file_, pointer, at.line, at.column});
      }
      positions_[pointer] = at;
      Advance();
      frames_.push_back({c == '{', std::move(pointer), 0, {}});
      return;
    }
    if (c == '"') {
      bool escaped = false;
      ReadString(&escaped);
      at.plain_string = !escaped;
      positions_[pointer] = at;
      return;
    }
    positions_[pointer] = at;
    while (pos_ < text_.size()) {
      const char d = text_[pos_];
      if (d == ',' || d == '}' || d == ']' || d == ' ' || d == '\t' || d == '\n' || d == '\r') break;
      Advance();
    }
  }

  void AppendUtf8(std::string& out, uint32_t cp) {
    if (cp < 0x80) {
      out += static_cast<char>(cp);
    } else if (cp < 0x800) {
      out += static_cast<char>(0xC0 | (cp >> 6));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
      out += static_cast<char>(0xE0 | (cp >> 12));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else {
      out += static_cast<char>(0xF0 | (cp >> 18));
      out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    }
  }

  uint32_t Hex4() {
    uint32_t v = 0;
    for (int i = 0; i < 4 && pos_ < text_.size(); ++i) {
      const char h = text_[pos_];
      v <<= 4;
      if (h >= '0' && h <= '9')
        v |= static_cast<uint32_t>(h - '0');
      else if (h >= 'a' && h <= 'f')
        v |= static_cast<uint32_t>(h - 'a' + 10);
      else if (h >= 'A' && h <= 'F')
        v |= static_cast<uint32_t>(h - 'A' + 10);
      Advance();
    }
    return v;
  }

  // Reads a string starting at its opening quote and returns it decoded (keys must compare and
  // appear in pointers exactly as nlohmann-json decodes them).
  std::string ReadString(bool* escaped = nullptr) {
    std::string out;
    Advance();  // opening quote
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (c == '"') {
        Advance();
        break;
      }
      if (c != '\\') {
        out += c;
        Advance();
        continue;
      }
      if (escaped) *escaped = true;
      Advance();
      if (pos_ >= text_.size()) break;
      const char e = text_[pos_];
      Advance();
      switch (e) {
        case 'b':
          out += '\b';
          break;
        case 'f':
          out += '\f';
          break;
        case 'n':
          out += '\n';
          break;
        case 'r':
          out += '\r';
          break;
        case 't':
          out += '\t';
          break;
        case 'u': {
          uint32_t cp = Hex4();
          if (cp >= 0xD800 && cp < 0xDC00 && pos_ + 1 < text_.size() && text_[pos_] == '\\' && text_[pos_ + 1] == 'u') {
            Advance();
            Advance();
            const uint32_t lo = Hex4();
            cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
          }
          AppendUtf8(out, cp);
          break;
        }
        default:
          out += e;
          break;  // \" \\ \/
      }
    }
    return out;
  }

  std::string_view text_;
  const std::string& file_;
  size_t pos_ = 0;
  int line_ = 1;
  int column_ = 1;
  std::vector<Frame> frames_;
  std::unordered_map<std::string, JsonPosition> positions_;
};

}  // namespace

JsonLocations JsonLocations::Scan(std::string_view text, const std::string& file) {
  JsonLocations out;
  out.file_ = file;
  out.positions_ = Scanner(text, file).Run();
  return out;
}

JsonPosition JsonLocations::Find(const std::string& pointer) const {
  auto it = positions_.find(pointer);
  return it == positions_.end() ? JsonPosition{} : it->second;
}

Location JsonLocations::At(const std::string& pointer) const {
  const JsonPosition p = Find(pointer);
  return Location{file_, pointer, p.line, p.column};
}

JsonPosition PositionOf(std::string_view text, size_t offset) {
  JsonPosition p{1, 1, offset, false};
  const size_t end = offset < text.size() ? offset : text.size();
  const size_t bom = text.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0;
  for (size_t i = bom; i < end; ++i) {
    const unsigned char b = static_cast<unsigned char>(text[i]);
    if (b == '\n') {
      ++p.line;
      p.column = 1;
    } else if ((b & 0xC0) != 0x80) {
      ++p.column;
    }
  }
  return p;
}

std::string EscapePointerToken(std::string_view token) {
  std::string out;
  out.reserve(token.size());
  for (char c : token) {
    if (c == '~')
      out += "~0";
    else if (c == '/')
      out += "~1";
    else
      out += c;
  }
  return out;
}

}  // namespace netdae::netlist
