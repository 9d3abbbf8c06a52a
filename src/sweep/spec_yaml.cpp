// Typed YAML reads for the spec (spec_yaml.hpp).
#include "spec_yaml.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace echorig::sweep::detail {

void fail(const Where& w, const YAML::Node& n, const std::string& problem) {
  int line = -1, col = -1;
  if (n.IsDefined() && n.Mark().line >= 0) {
    line = n.Mark().line + 1;
    col = n.Mark().column + 1;
  }
  throw ScenarioError(w.file, w.key, problem, line, col);
}

void require_map(const Where& w, const YAML::Node& n) {
  if (!n.IsMap()) fail(w, n, "expected a map (key: value lines)");
}

void check_keys(const Where& w, const YAML::Node& n, const std::vector<std::string>& allowed) {
  require_map(w, n);
  for (const auto& kv : n) {
    const std::string k = kv.first.as<std::string>();
    bool ok = false;
    for (const auto& a : allowed) ok = ok || a == k;
    if (!ok) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      fail(w.sub(k), kv.first, "unknown key (expected one of: " + list + ")");
    }
  }
}

double read_number(const Where& w, const YAML::Node& n) {
  if (!n.IsScalar()) fail(w, n, "expected a number");
  const std::string s = n.Scalar();
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end == s.c_str() || *end != '\0' || !std::isfinite(v))
    fail(w, n, "expected a finite number, got \"" + s + "\"");
  return v;
}

bool is_integer_scalar(const YAML::Node& n) {
  if (!n.IsScalar() || n.Scalar().empty()) return false;
  const std::string& s = n.Scalar();
  for (size_t i = 0; i < s.size(); ++i)
    if (!(std::isdigit(static_cast<unsigned char>(s[i])) || (i == 0 && s[i] == '-'))) return false;
  return s != "-" && s.size() < 19;
}

int64_t read_integer(const Where& w, const YAML::Node& n) {
  if (!is_integer_scalar(n))
    fail(w, n, "expected an integer, got \"" + (n.IsScalar() ? n.Scalar() : "a list or map") + "\"");
  return std::strtoll(n.Scalar().c_str(), nullptr, 10);
}

std::string read_text(const Where& w, const YAML::Node& n) {
  if (!n.IsScalar() || n.Scalar().empty()) fail(w, n, "expected a non-empty text");
  return n.Scalar();
}

bool read_flag(const Where& w, const YAML::Node& n) {
  if (n.IsScalar() && (n.Scalar() == "true" || n.Scalar() == "false")) return n.Scalar() == "true";
  fail(w, n, "expected true or false");
}

Range read_range(const Where& w, const YAML::Node& n) {
  if (n.IsScalar()) {
    const double v = read_number(w, n);
    return {v, v};
  }
  if (!n.IsSequence() || n.size() != 2) fail(w, n, "expected [min, max]");
  Range r{read_number(w.at(0), n[0]), read_number(w.at(1), n[1])};
  if (r.lo > r.hi) fail(w, n, "min is greater than max");
  return r;
}

std::vector<PathPart> parse_key_path(const Where& w, const YAML::Node& at, const std::string& path) {
  std::vector<PathPart> out;
  size_t i = 0;
  while (i < path.size()) {
    size_t j = i;
    while (j < path.size() && path[j] != '.' && path[j] != '[') ++j;
    if (j == i) fail(w, at, "bad scenario key \"" + path + "\" (empty part)");
    out.push_back({path.substr(i, j - i), -1});
    while (j < path.size() && path[j] == '[') {
      const size_t close = path.find(']', j);
      const std::string num = close == std::string::npos ? "" : path.substr(j + 1, close - j - 1);
      if (num.empty() || num.find_first_not_of("0123456789") != std::string::npos || num.size() > 6)
        fail(w, at, "bad index in scenario key \"" + path + "\"");
      out.push_back({"", std::atoi(num.c_str())});
      j = close + 1;
    }
    if (j < path.size() && path[j] != '.') fail(w, at, "bad scenario key \"" + path + "\"");
    i = j + 1;
    if (j + 1 == path.size()) fail(w, at, "bad scenario key \"" + path + "\" (ends with '.')");
  }
  if (out.empty()) fail(w, at, "empty scenario key");
  return out;
}

namespace {

// The node at path[0..end) of the YAML text `text`, or an undefined node.
YAML::Node node_at(const std::string& text, const std::vector<PathPart>& path, size_t end) {
  YAML::Node cur = YAML::Load(text);
  for (size_t i = 0; i < end && cur; ++i) {
    const PathPart& p = path[i];
    if (p.index >= 0) {
      if (!cur.IsSequence() || static_cast<size_t>(p.index) >= cur.size()) return YAML::Node();
      YAML::Node next = cur[static_cast<size_t>(p.index)];
      cur.reset(next);
    } else {
      if (!cur.IsMap() || !cur[p.key]) return YAML::Node();
      YAML::Node next = cur[p.key];
      cur.reset(next);
    }
  }
  return cur;
}

}  // namespace

std::string set_at_path(YAML::Node& root, const std::vector<PathPart>& path,
                        const YAML::Node& value, const std::string* defaults_yaml) {
  YAML::Node cur;
  cur.reset(root);
  for (size_t i = 0; i < path.size(); ++i) {
    const bool last = i + 1 == path.size();
    const PathPart& p = path[i];
    if (p.index >= 0) {
      if (!cur.IsSequence() || static_cast<size_t>(p.index) >= cur.size())
        return "index [" + std::to_string(p.index) + "] does not exist in the base scenario";
      if (last) {
        cur[static_cast<size_t>(p.index)] = value;
        return "";
      }
      YAML::Node next = cur[static_cast<size_t>(p.index)];
      cur.reset(next);
      continue;
    }
    if (!cur.IsMap() && !cur.IsNull()) return "\"" + p.key + "\" is set inside a non-map value";
    if (last) {
      cur[p.key] = value;
      return "";
    }
    if (!cur[p.key] || cur[p.key].IsNull()) {
      const YAML::Node dflt = path[i + 1].index >= 0 && defaults_yaml
                                  ? node_at(*defaults_yaml, path, i + 1)
                                  : YAML::Node();
      cur[p.key] = dflt && dflt.IsSequence() ? YAML::Clone(dflt)
                                             : YAML::Node(YAML::NodeType::Map);
    }
    YAML::Node next = cur[p.key];
    cur.reset(next);
  }
  return "";
}

std::string emit(const YAML::Node& n) {
  YAML::Emitter e;
  e << n;
  return e.c_str();
}

std::string fnv1a_hex(const std::string& s) {
  uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  char buf[24];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace echorig::sweep::detail
