// YAML scenario files -> Scenario: the file and text checks, then the
// schema's rows (scenario_schema.cpp) read the tree, then validation.
#include <yaml-cpp/depthguard.h>  // YAML::DeepRecursion (not in yaml.h)
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <utility>

#include "echorig/scenario_io.hpp"
#include "schema.hpp"

namespace echorig {

namespace {

// Messages are one line that no embedded NUL cuts short: control bytes in
// the file name are escaped (key and problem are escaped where they are made).
std::string format_message(const std::string& file, const std::string& key,
                           const std::string& problem, int line, int column) {
  std::string m = schema::excerpt(file, 4096) + ": ";
  if (!key.empty()) m += key + ": ";
  m += problem;
  if (line > 0) {
    m += " (line " + std::to_string(line);
    if (column > 0) m += ", column " + std::to_string(column);
    m += ")";
  }
  return m;
}

}  // namespace

ScenarioError::ScenarioError(std::string file, std::string key, std::string problem,
                             int line, int column)
    : std::runtime_error(format_message(file, key, problem, line, column)),
      file_(std::move(file)),
      key_(std::move(key)),
      problem_(std::move(problem)),
      line_(line),
      column_(column) {}

namespace {

using schema::Ctx;
using schema::Doc;
using schema::excerpt;

// Line and column (1-based) of byte `pos` in `text`.
std::pair<int, int> line_col(const std::string& text, size_t pos) {
  int line = 1, col = 1;
  for (size_t i = 0; i < pos && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return {line, col};
}

// Length of the valid UTF-8 sequence starting at text[i], or 0 if invalid
// (overlong forms, surrogates and code points above U+10FFFF are invalid).
size_t utf8_sequence(const std::string& text, size_t i) {
  const auto b = [&](size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char c = b(i);
  if (c < 0x80) return 1;
  size_t n = 0;
  uint32_t cp = 0;
  if (c >= 0xC2 && c <= 0xDF) {
    n = 2;
    cp = c & 0x1Fu;
  } else if (c >= 0xE0 && c <= 0xEF) {
    n = 3;
    cp = c & 0x0Fu;
  } else if (c >= 0xF0 && c <= 0xF4) {
    n = 4;
    cp = c & 0x07u;
  } else {
    return 0;
  }
  if (i + n > text.size()) return 0;
  for (size_t k = 1; k < n; ++k) {
    if ((b(i + k) & 0xC0u) != 0x80u) return 0;
    cp = (cp << 6) | (b(i + k) & 0x3Fu);
  }
  if ((n == 3 && cp < 0x800) || (n == 4 && (cp < 0x10000 || cp > 0x10FFFF))) return 0;
  if (cp >= 0xD800 && cp <= 0xDFFF) return 0;
  return n;
}

// A scenario file is UTF-8 text: refuse binary data (NUL and other control
// bytes) and other encodings up front, with the position, instead of letting
// the YAML parser produce a confusing message or garbage strings.
void check_text(const std::string& text, const std::string& source_name) {
  size_t i = 0;
  if (text.compare(0, 3, "\xEF\xBB\xBF") == 0) i = 3;  // UTF-8 byte order mark
  while (i < text.size()) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if ((c < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7f) {
      const auto lc = line_col(text, i);
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02X", c);
      throw ScenarioError(source_name, "",
                          std::string("not a text file: control byte ") + hex +
                              (c == 0 ? " (NUL)" : "") + " - is this a binary file?",
                          lc.first, lc.second);
    }
    const size_t n = utf8_sequence(text, i);
    if (n == 0) {
      const auto lc = line_col(text, i);
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02X", c);
      throw ScenarioError(source_name, "",
                          std::string("not UTF-8 text: invalid byte ") + hex +
                              " (save the file as UTF-8)",
                          lc.first, lc.second);
    }
    i += n;
  }
}

// Records where each YAML document starts and counts its values, so that a
// document too big to hold is refused before YAML::Load builds its tree.
class DocumentScan : public YAML::EventHandler {
 public:
  struct TooBig {
    YAML::Mark mark;
  };
  YAML::Mark start;
  size_t nodes = 0;
  void OnDocumentStart(const YAML::Mark& mark) override { start = mark; }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& m, YAML::anchor_t) override { count(m); }
  void OnAlias(const YAML::Mark& m, YAML::anchor_t) override { count(m); }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                const std::string&) override {
    count(m);
  }
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    count(m);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    count(m);
  }
  void OnMapEnd() override {}

 private:
  void count(const YAML::Mark& m) {
    if (++nodes > ScenarioLimits::kMaxYamlNodes) throw TooBig{m};
  }
};

int line_of(const YAML::Mark& m) { return m.line >= 0 ? m.line + 1 : -1; }
int column_of(const YAML::Mark& m) { return m.column >= 0 ? m.column + 1 : -1; }

// A scenario file holds one YAML document of at most kMaxYamlNodes values.
// Scanned with the event parser rather than YAML::LoadAll: on some invalid
// input (e.g. a line starting with ',' after a block) yaml-cpp 0.7 returns a
// null document again and again without consuming anything, and LoadAll then
// loops forever while allocating (fixed upstream in yaml-cpp PR #1319). A
// second "document" that starts where the first one did is that stuck parser.
void check_documents(const std::string& yaml, const std::string& source_name) {
  std::istringstream in(yaml);
  YAML::Parser parser(in);
  DocumentScan first, next;
  try {
    if (!parser.HandleNextDocument(first)) return;  // no document at all
  } catch (const DocumentScan::TooBig& big) {
    throw ScenarioError(source_name, "",
                        "too many YAML values: at most " +
                            std::to_string(ScenarioLimits::kMaxYamlNodes) +
                            " (numbers, lists and maps together)",
                        line_of(big.mark), column_of(big.mark));
  }
  try {
    if (!parser.HandleNextDocument(next)) return;  // exactly one
  } catch (const DocumentScan::TooBig&) {
  }
  const YAML::Mark& m = next.start;
  const bool marker = m.pos >= 0 && yaml.compare(static_cast<size_t>(m.pos), 3, "---") == 0;
  if (next.start.pos == first.start.pos || !marker)
    throw ScenarioError(source_name, "",
                        "invalid YAML: the parser cannot continue here (a stray ',', an "
                        "unbalanced quote or bracket?)",
                        line_of(m), column_of(m));
  throw ScenarioError(source_name, "",
                      "more than one YAML document (\"---\"): a scenario file holds one",
                      line_of(m), column_of(m));
}

// Finds the YAML position of a key path or of its nearest recorded parent.
const YAML::Mark* find_mark(const Doc& doc, std::string key) {
  while (true) {
    auto it = doc.marks.find(key);
    if (it != doc.marks.end()) return &it->second;
    if (key.empty()) return nullptr;
    const size_t cut = key.find_last_of(".[");
    key = cut == std::string::npos ? std::string() : key.substr(0, cut);
  }
}

YAML::Node parse_yaml(const std::string& yaml, const std::string& source_name) {
  if (yaml.size() > ScenarioLimits::kMaxFileBytes)
    throw ScenarioError(source_name, "", "too large: more than " +
                                             std::to_string(ScenarioLimits::kMaxFileBytes) +
                                             " bytes");
  check_text(yaml, source_name);
  try {
    check_documents(yaml, source_name);
    return YAML::Load(yaml);
  } catch (const YAML::DeepRecursion& e) {
    throw ScenarioError(source_name, "",
                        "invalid YAML: lists or maps nested too deeply (" +
                            std::to_string(e.depth()) + " levels)",
                        line_of(e.mark), column_of(e.mark));
  } catch (const YAML::Exception& e) {
    throw ScenarioError(source_name, "", "invalid YAML: " + excerpt(e.msg, 200),
                        line_of(e.mark), column_of(e.mark));
  }
}

// Text -> validated Scenario. `name` is the name when the text has none.
Scenario load_text(const std::string& yaml, const std::string& source_name,
                   const std::string& name) {
  const YAML::Node root = parse_yaml(yaml, source_name);
  Doc doc;
  doc.file = source_name;
  Scenario s;
  s.name = name;
  s.source = source_name;
  if (root.IsDefined() && !root.IsNull())  // an empty document is the default
    schema::scenario_table().read(Ctx{&doc, ""}, root, s);
  fill_defaults(s);
  try {
    validate_scenario(s);
  } catch (const ScenarioError& e) {
    const YAML::Mark* mk = find_mark(doc, e.key());
    if (mk && mk->line >= 0 && e.line() < 0)
      throw ScenarioError(e.file(), e.key(), e.problem(), mk->line + 1, mk->column + 1);
    throw;
  }
  return s;
}

std::string read_file_bounded(const std::string& path) {
  if (path.empty()) throw ScenarioError(path, "", "empty file name");
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    throw ScenarioError(path, "", std::string("cannot open the file: ") + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) throw ScenarioError(path, "", "is a directory, not a scenario file");
  // Opening a FIFO waits for a writer (for ever, if none comes), and a
  // device such as /dev/zero never ends: only regular files are read.
  if (!S_ISREG(st.st_mode))
    throw ScenarioError(path, "", "not a regular file (a FIFO, a socket or a device), not a "
                                  "scenario file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(path, "", "cannot open the file for reading");
  // Read at most the limit (+1 to notice more): a huge file by mistake, or
  // one that grows while it is read, must not exhaust memory.
  std::string text;
  char buf[65536];
  while (text.size() <= ScenarioLimits::kMaxFileBytes &&
         in.read(buf, sizeof buf).gcount() > 0)
    text.append(buf, static_cast<size_t>(in.gcount()));
  if (in.bad()) throw ScenarioError(path, "", "error while reading the file");
  if (text.size() > ScenarioLimits::kMaxFileBytes)
    throw ScenarioError(path, "", "file too large: more than " +
                                      std::to_string(ScenarioLimits::kMaxFileBytes / 1024) +
                                      " KiB (is this a scenario file?)");
  return text;
}

}  // namespace

std::string scenario_name_from_path(const std::string& path) {
  std::string stem = path.substr(path.find_last_of('/') == std::string::npos
                                     ? 0
                                     : path.find_last_of('/') + 1);
  const size_t dot = stem.find_last_of('.');
  if (dot != std::string::npos && dot > 0) stem.erase(dot);
  std::string out;
  for (unsigned char ch : stem) {
    const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') ||
                    (ch >= '0' && ch <= '9') || ch == '.' || ch == '_' || ch == '-';
    out += ok ? static_cast<char>(ch) : '_';
  }
  while (!out.empty() && out[0] == '.') out.erase(0, 1);
  for (size_t p = out.find(".."); p != std::string::npos; p = out.find(".."))
    out.replace(p, 2, "_");
  if (out.size() > schema::Label::kMaxLength) out.resize(schema::Label::kMaxLength);
  return out.empty() ? std::string("scenario") : out;
}

Scenario load_scenario_string(const std::string& yaml, const std::string& source_name) {
  return load_text(yaml, source_name, Scenario{}.name);
}

Scenario load_scenario_file(const std::string& path) {
  const std::string text = read_file_bounded(path);
  if (text.find_first_not_of(" \t\r\n") == std::string::npos)
    throw ScenarioError(path, "", "the file is empty (write at least one key, e.g. \"name:\"; "
                                  "run without a file for the built-in scenario)");
  return load_text(text, path, scenario_name_from_path(path));
}

}  // namespace echorig
