// The schema engine's non-template parts: message text, YAML scalar readers.
#include "schema.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <sstream>

namespace echorig::schema {

// ---------------------------------------------------------------- text
std::string excerpt(const std::string& s, size_t max) {
  std::string out;
  size_t i = 0;
  for (; i < s.size() && out.size() < max; ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02X", c);
      out += buf;
    } else {
      out += static_cast<char>(c);
    }
  }
  if (i < s.size()) {
    // Do not end inside a UTF-8 sequence.
    while (!out.empty() && (static_cast<unsigned char>(out.back()) & 0xC0u) == 0x80u)
      out.pop_back();
    if (!out.empty() && static_cast<unsigned char>(out.back()) >= 0xC0u) out.pop_back();
    out += "... (" + std::to_string(s.size()) + " bytes)";
  }
  return out;
}

std::string num(double v) {
  std::ostringstream o;
  o.precision(10);
  o << v;
  return o.str();
}

std::string yaml_double(double v) {
  char buf[64];
  const double a = v < 0 ? -v : v;
  if (v == 0.0 || (a >= 1e-5 && a < 1e15)) {
    for (int prec = 1; prec <= 20; ++prec) {
      std::snprintf(buf, sizeof buf, "%.*f", prec, v);
      if (std::strtod(buf, nullptr) == v) return buf;
    }
  }
  for (int prec = 1; prec <= 17; ++prec) {
    std::snprintf(buf, sizeof buf, "%.*g", prec, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  std::string s = buf;
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

std::string join(const std::vector<std::string>& v, const char* sep) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) {
    if (i) s += sep;
    s += v[i];
  }
  return s;
}

namespace {
size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t s = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, s});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}
}  // namespace

std::string suggestion(const std::string& word, const std::vector<std::string>& options) {
  if (word.size() > 64) return {};  // no typo of a real key is that long
  std::string best;
  size_t best_d = SIZE_MAX;
  for (const auto& o : options) {
    const size_t d = edit_distance(word, o);
    if (d < best_d) {
      best_d = d;
      best = o;
    }
  }
  return best_d <= std::max<size_t>(2, word.size() / 3) ? best : std::string();
}

// ---------------------------------------------------------------- Ctx
Ctx Ctx::key(const std::string& k) const { return {doc, sub(path, excerpt(k))}; }
Ctx Ctx::index(size_t i) const { return {doc, idx(path, i)}; }

void Ctx::fail(const YAML::Node& n, const std::string& problem) const {
  const YAML::Mark m = n.IsDefined() ? n.Mark() : YAML::Mark::null_mark();
  throw ScenarioError(doc->file, path, problem, m.line >= 0 ? m.line + 1 : -1,
                      m.column >= 0 ? m.column + 1 : -1);
}

void Ctx::note(const YAML::Node& n) const {
  if (!n.IsDefined()) return;
  doc->marks[path] = n.Mark();
  // Each value is noted about twice; aliases (*a) can repeat a subtree
  // without end, so the work is bounded here, not only the text.
  if (++doc->visits > 3 * ScenarioLimits::kMaxYamlNodes)
    fail(n, "too many YAML values once aliases are expanded: at most " +
                std::to_string(ScenarioLimits::kMaxYamlNodes));
}

// ---------------------------------------------------------------- scalars
const char* type_name(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null: return "nothing (null)";
    case YAML::NodeType::Scalar: return "a scalar";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a map";
    case YAML::NodeType::Undefined: break;
  }
  return "nothing";
}

namespace {

void require_scalar(const Ctx& c, const YAML::Node& n, const std::string& what) {
  c.note(n);
  if (n.IsNull()) c.fail(n, "missing value: expected " + what);
  if (!n.IsScalar()) c.fail(n, "expected " + what + ", got " + type_name(n));
}

// A quoted scalar ("0.4") or one tagged a string (!!str 0.4): text, not a
// number or a boolean.
bool is_quoted(const YAML::Node& n) {
  return n.Tag() == "!" || n.Tag() == "tag:yaml.org,2002:str";
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  return s;
}

bool decimal_chars(const std::string& s) {
  bool digit = false;
  for (char ch : s) {
    if (std::isdigit(static_cast<unsigned char>(ch)))
      digit = true;
    else if (!(ch == '+' || ch == '-' || ch == '.' || ch == 'e' || ch == 'E'))
      return false;
  }
  return digit;
}

}  // namespace

double read_double(const Ctx& c, const YAML::Node& n) {
  require_scalar(c, n, "a number");
  const std::string& s = n.Scalar();
  if (is_quoted(n)) c.fail(n, "expected a number, got the string \"" + excerpt(s) + "\"");
  static const std::set<std::string> nonfinite = {
      ".nan", "nan", ".inf", "+.inf", "-.inf", "inf", "+inf", "-inf",
      "infinity", "+infinity", "-infinity"};
  if (s.size() < 16 && nonfinite.count(lower(s)))
    c.fail(n, "must be a finite number, got " + s);
  // Decimal numbers only (no hex, no "1e" garbage, no trailing text).
  if (decimal_chars(s)) {
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (end == s.c_str() + s.size()) {
      if (errno == ERANGE) c.fail(n, "number out of range: " + excerpt(s));
      if (std::isfinite(v)) return v;
    }
  }
  c.fail(n, "expected a number, got \"" + excerpt(s) + "\"");
}

int64_t read_int64(const Ctx& c, const YAML::Node& n) {
  require_scalar(c, n, "an integer");
  const std::string& s = n.Scalar();
  if (is_quoted(n)) c.fail(n, "expected an integer, got the string \"" + excerpt(s) + "\"");
  size_t i = (!s.empty() && (s[0] == '-' || s[0] == '+')) ? 1 : 0;
  bool ok = i < s.size();
  for (size_t j = i; j < s.size(); ++j)
    if (!std::isdigit(static_cast<unsigned char>(s[j]))) ok = false;
  if (!ok) c.fail(n, "expected an integer, got \"" + excerpt(s) + "\"");
  errno = 0;
  const long long v = std::strtoll(s.c_str(), nullptr, 10);
  if (errno == ERANGE) c.fail(n, "integer out of range: " + excerpt(s));
  return static_cast<int64_t>(v);
}

uint64_t read_u64(const Ctx& c, const YAML::Node& n) {
  require_scalar(c, n, "a non-negative integer");
  const std::string& s = n.Scalar();
  bool ok = !s.empty() && !is_quoted(n);
  for (char ch : s)
    if (!std::isdigit(static_cast<unsigned char>(ch))) ok = false;
  if (!ok) c.fail(n, "expected a non-negative integer, got \"" + excerpt(s) + "\"");
  errno = 0;
  const unsigned long long v = std::strtoull(s.c_str(), nullptr, 10);
  if (errno == ERANGE) c.fail(n, "integer out of range: " + excerpt(s));
  return static_cast<uint64_t>(v);
}

bool read_bool(const Ctx& c, const YAML::Node& n) {
  require_scalar(c, n, "true or false");
  if (!is_quoted(n) && n.Scalar().size() < 8) {
    const std::string low = lower(n.Scalar());
    if (low == "true" || low == "yes" || low == "on") return true;
    if (low == "false" || low == "no" || low == "off") return false;
  }
  c.fail(n, "expected true or false, got \"" + excerpt(n.Scalar()) + "\"");
}

std::string read_string(const Ctx& c, const YAML::Node& n) {
  require_scalar(c, n, "a string");
  return n.Scalar();
}

size_t read_choice(const Ctx& c, const YAML::Node& n, const std::vector<std::string>& names) {
  require_scalar(c, n, "one of " + join(names));
  const std::string& s = n.Scalar();
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == s) return i;
  std::string msg = "unknown value \"" + excerpt(s) + "\", expected one of " + join(names);
  const std::string sug = suggestion(s, names);
  if (!sug.empty()) msg += " (did you mean \"" + sug + "\"?)";
  c.fail(n, msg);
}

void require_sequence(const Ctx& c, const YAML::Node& n, const std::string& what) {
  c.note(n);
  if (!n.IsSequence()) c.fail(n, "expected " + what + ", got " + type_name(n));
}

// ---------------------------------------------------------------- codecs
void Integer::read(const Ctx& c, const YAML::Node& n, int& v) const {
  const int64_t x = read_int64(c, n);
  if (x < INT_MIN || x > INT_MAX) c.fail(n, "integer out of range: " + excerpt(n.Scalar()));
  v = static_cast<int>(x);
}

std::string Label::flow(const std::string& v) const {
  std::string o = "\"";
  for (char ch : v) {
    const unsigned char u = static_cast<unsigned char>(ch);
    if (ch == '"' || ch == '\\') {
      o += '\\';
      o += ch;
    } else if (u < 0x20 || u == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", u);
      o += buf;
    } else {
      o += ch;
    }
  }
  return o + "\"";
}

void Label::check(const Checker& c, const std::string& path, const std::string& v) const {
  const auto bad = [&](const std::string& why) {
    c.fail(path, why + ": a name is a label of 1-64 letters, digits, '.', '_' or '-' "
                       "(it names the output folder), got \"" + excerpt(v) + "\"");
  };
  if (v.empty()) bad("is empty");
  if (v.size() > kMaxLength) bad("is too long");
  for (unsigned char ch : v)
    if (!((ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') ||
          ch == '.' || ch == '_' || ch == '-'))
      bad(ch == '/' ? "must not contain '/'" : "contains a character other than A-Z a-z 0-9 . _ -");
  if (v[0] == '.') bad("must not start with '.'");
  if (v.find("..") != std::string::npos) bad("must not contain \"..\"");
}

}  // namespace echorig::schema
