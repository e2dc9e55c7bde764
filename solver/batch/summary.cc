// solver/batch/summary.cc: atomic files (POSIX write, fsync, rename), the manifest, CSV rows and
// the merge of shard directories.
#include "solver/batch/summary.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "core/base/error.h"

namespace netdae::batch {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void IoFail(const std::string& what, const std::string& path) {
  throw std::runtime_error("cannot " + what + " '" + path + "': " + std::strerror(errno));
}

void SyncPath(const std::string& path, bool directory) {
  const int fd = ::open(path.c_str(), directory ? (O_RDONLY | O_DIRECTORY) : O_RDONLY);
  if (fd < 0) IoFail("open", path);
  // A directory fsync can fail on some file systems (EINVAL): the rename is still atomic there.
  if (::fsync(fd) != 0 && !directory) {
    ::close(fd);
    IoFail("flush", path);
  }
  ::close(fd);
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> out;
  std::string line;
  std::istringstream is(text);
  while (std::getline(is, line)) out.push_back(line);
  return out;
}

}  // namespace

std::string TempPathFor(const std::string& path) {
  const fs::path p(path);
  return (p.parent_path() / ("." + p.filename().string() + ".tmp" + std::to_string(::getpid()))).string();
}

void CommitFile(const std::string& temp, const std::string& path) {
  SyncPath(temp, false);
  if (std::rename(temp.c_str(), path.c_str()) != 0) IoFail("rename to", path);
  const std::string dir = fs::path(path).parent_path().string();
  SyncPath(dir.empty() ? "." : dir, true);
}

void WriteFileAtomic(const std::string& path, const std::string& content) {
  const std::string temp = TempPathFor(path);
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) IoFail("create", temp);
  size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      ::close(fd);
      IoFail("write", temp);
    }
    done += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0) {
    ::close(fd);
    IoFail("flush", temp);
  }
  ::close(fd);
  if (std::rename(temp.c_str(), path.c_str()) != 0) IoFail("rename to", path);
  const std::string dir = fs::path(path).parent_path().string();
  SyncPath(dir.empty() ? "." : dir, true);
}

std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += (c == '\n' || c == '\r') ? ' ' : c;
  }
  return out + "\"";
}

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cur += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cur += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.push_back(std::move(cur));
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(std::move(cur));
  return out;
}

std::string Fingerprint(const std::string& text) {
  uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : text) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string Manifest::Text() const {
  std::string s = "netdae batch manifest 1\nfingerprint " + fingerprint + "\ncases " + std::to_string(case_ids.size()) +
                  "\nheader " + header + "\n";
  for (const std::string& id : case_ids) s += id + "\n";
  return s;
}

std::optional<Manifest> Manifest::Parse(const std::string& text) {
  const std::vector<std::string> lines = Lines(text);
  if (lines.size() < 4 || lines[0] != "netdae batch manifest 1") return std::nullopt;
  auto field = [](const std::string& line, const std::string& key) -> std::optional<std::string> {
    if (line.rfind(key + " ", 0) != 0) return std::nullopt;
    return line.substr(key.size() + 1);
  };
  Manifest m;
  const auto fp = field(lines[1], "fingerprint"), n = field(lines[2], "cases"), h = field(lines[3], "header");
  if (!fp || !n || !h) return std::nullopt;
  m.fingerprint = *fp;
  m.header = *h;
  m.case_ids.assign(lines.begin() + 4, lines.end());
  if (std::to_string(m.case_ids.size()) != *n) return std::nullopt;  // cut short
  return m;
}

std::string ManifestPath(const std::string& dir) { return (fs::path(dir) / "batch.manifest").string(); }
std::string CasesDir(const std::string& dir) { return (fs::path(dir) / "cases").string(); }
std::string RowPath(const std::string& dir, const std::string& id) {
  return (fs::path(dir) / "cases" / (id + ".row")).string();
}
std::string SummaryPath(const std::string& dir) { return (fs::path(dir) / "summary.csv").string(); }
std::string ShardSummaryPath(const std::string& dir, int shard, int shards) {
  return (fs::path(dir) / ("summary-" + std::to_string(shard) + "-of-" + std::to_string(shards) + ".csv")).string();
}

namespace {

// Rows of every summary*.csv in `dir`, by case id (the first field; ids need no quoting).
std::map<std::string, std::string> SummaryRows(const std::string& dir, const std::string& header) {
  std::map<std::string, std::string> rows;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("summary", 0) != 0 || e.path().extension() != ".csv") continue;
    const std::vector<std::string> lines = Lines(ReadAll(e.path().string()));
    if (lines.empty() || lines[0] != header) {
      throw Error("'" + e.path().string() +
                  "' is not a summary of this study (its header differs from the manifest's)");
    }
    for (size_t i = 1; i < lines.size(); ++i) rows.emplace(lines[i].substr(0, lines[i].find(',')), lines[i]);
  }
  return rows;
}

}  // namespace

std::string FindRow(const std::string& dir, const std::string& id) {
  std::string row = ReadAll(RowPath(dir, id));
  while (!row.empty() && (row.back() == '\n' || row.back() == '\r')) row.pop_back();
  return row;
}

size_t CountFailures(const std::string& header, const std::vector<std::string>& rows) {
  const std::vector<std::string> names = SplitCsvLine(header);
  size_t col = names.size();
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == "status") col = i;
  size_t failed = 0;
  for (const std::string& r : rows) {
    const std::vector<std::string> f = SplitCsvLine(r);
    if (col < f.size() && f[col] != "ok") ++failed;
  }
  return failed;
}

MergeReport MergeRuns(const std::vector<std::string>& dirs, const std::string& out_dir) {
  if (dirs.empty()) throw Error("--merge needs at least one run directory");
  std::optional<Manifest> first;
  std::vector<std::map<std::string, std::string>> summary_rows;
  for (const std::string& d : dirs) {
    const std::string text = ReadAll(ManifestPath(d));
    std::optional<Manifest> m = Manifest::Parse(text);
    if (!m) throw Error("'" + d + "' is not a batch run directory (no readable " + ManifestPath(d) + ")");
    if (first && m->Text() != first->Text()) {
      throw Error("'" + d + "' holds the results of another study than '" + dirs[0] +
                  "' (or the study or its netlist changed in between)");
    }
    if (!first) first = std::move(m);
    summary_rows.push_back(SummaryRows(d, first->header));
  }
  std::vector<std::string> rows;
  std::vector<std::string> missing;
  for (const std::string& id : first->case_ids) {
    std::string row;
    for (size_t k = 0; k < dirs.size() && row.empty(); ++k) {
      row = FindRow(dirs[k], id);
      if (row.empty()) {
        auto it = summary_rows[k].find(id);
        if (it != summary_rows[k].end()) row = it->second;
      }
    }
    if (row.empty()) {
      missing.push_back(id);
    } else {
      rows.push_back(row);
    }
  }
  if (!missing.empty()) {
    std::string list;
    for (size_t i = 0; i < missing.size() && i < 10; ++i) list += (i ? ", " : "") + missing[i];
    if (missing.size() > 10) list += ", ...";
    throw IncompleteRun(std::to_string(missing.size()) + " of " + std::to_string(first->case_ids.size()) +
                        " cases have no result in the directories given: " + list +
                        " (run their shards, or resume them with --resume)");
  }
  const std::string out = out_dir.empty() ? dirs[0] : out_dir;
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw std::runtime_error("cannot create '" + out + "': " + ec.message());
  if (ReadAll(ManifestPath(out)).empty()) WriteFileAtomic(ManifestPath(out), first->Text());
  std::string text = first->header + "\n";
  for (const std::string& r : rows) text += r + "\n";
  MergeReport report;
  report.summary_path = SummaryPath(out);
  WriteFileAtomic(report.summary_path, text);
  report.cases = rows.size();
  report.failed = CountFailures(first->header, rows);
  return report;
}

}  // namespace netdae::batch
