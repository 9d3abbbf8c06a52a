// results.csv, summary.json, sweep.json (results.hpp).
#include "echorig/sweep/results.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

namespace echorig::sweep {
namespace {

using json = nlohmann::ordered_json;

// summary.json's number format (6 decimals, trailing zeros trimmed).
std::string num(double v) {
  if (!std::isfinite(v)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6f", v);
  std::string s(buf);
  const size_t dot = s.find('.');
  if (dot != std::string::npos)
    while (s.size() > dot + 2 && s.back() == '0') s.pop_back();
  return s == "-0.0" ? "0.0" : s;
}

const char* const kMetrics[] = {
    "success", "run_success", "finish_reason", "reached_target_area", "collisions",
    "sim_time_s", "path_length_m", "wall_distance_mean_m", "wall_distance_min_m",
    "wall_distance_max_m", "wall_distance_rms_error_m", "wall_distance_samples", "hit_x_m",
    "hit_y_m", "leave_x_m", "leave_y_m", "final_x_m", "final_y_m", "final_position_error_m",
    "ticks"};

std::string quote_cell(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::vector<std::string> split_csv_line(const std::string& line, bool& ok) {
  std::vector<std::string> out(1);
  bool quoted = false;
  ok = true;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') out.back() += '"', ++i;
      else if (c == '"') quoted = false;
      else out.back() += c;
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  ok = !quoted;
  return out;
}

}  // namespace

int Table::column(const std::string& name) const {
  for (size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return static_cast<int>(i);
  return -1;
}

const std::string& Table::cell(size_t row, const std::string& name) const {
  static const std::string empty;
  const int c = column(name);
  return c < 0 || static_cast<size_t>(c) >= rows[row].size() ? empty : rows[row][static_cast<size_t>(c)];
}

std::vector<std::string> result_columns(const std::vector<std::string>& varied_keys) {
  std::vector<std::string> h{"index", "case", "family", "seed"};
  h.insert(h.end(), varied_keys.begin(), varied_keys.end());
  for (const char* m : kMetrics) h.emplace_back(m);
  return h;
}

bool passes(const report::Summary& s, const Criteria& c) {
  if (!s.success) return false;
  const auto& w = s.wall_distance;
  if (c.wall_mean_within && (w.samples == 0 || std::fabs(w.mean - s.d) > *c.wall_mean_within))
    return false;
  if (c.wall_min_at_least && (w.samples == 0 || w.min < *c.wall_min_at_least)) return false;
  if (c.leave_y_above && (!s.leave_point || s.leave_point->y <= *c.leave_y_above)) return false;
  return true;
}

std::vector<std::string> result_row(const Case& c, const std::string& spec_name,
                                    const report::Summary& s, const Criteria& crit,
                                    const Scenario& sc) {
  std::vector<std::string> r{std::to_string(c.index), case_name(spec_name, c.index), c.family,
                             std::to_string(c.seed)};
  for (const auto& kv : c.varied) r.push_back(kv.second);
  const auto& w = s.wall_distance;
  const auto wd = [&](double v) { return w.samples > 0 ? num(v) : std::string(); };
  const auto px = [&](const std::optional<report::Point>& p, bool y) {
    return p ? num(y ? p->y : p->x) : std::string();
  };
  // From the final position as written (6 decimals), so the column follows
  // from the row itself and from summary.json alike.
  std::string err;
  if (s.final_position)
    err = num(std::hypot(std::strtod(num(s.final_position->x).c_str(), nullptr) - sc.target.center.x,
                         std::strtod(num(s.final_position->y).c_str(), nullptr) - sc.target.center.y));
  const std::vector<std::string> m{
      passes(s, crit) ? "1" : "0", s.success ? "1" : "0", s.finish_reason,
      s.reached_target_area ? "1" : "0", std::to_string(s.collisions), num(s.sim_time_s),
      num(s.path_length_m), wd(w.mean), wd(w.min), wd(w.max), wd(w.rms_error),
      std::to_string(w.samples), px(s.hit_point, false), px(s.hit_point, true),
      px(s.leave_point, false), px(s.leave_point, true), px(s.final_position, false),
      px(s.final_position, true), err, std::to_string(s.ticks)};
  r.insert(r.end(), m.begin(), m.end());
  return r;
}

void write_csv(std::ostream& os, const Table& t) {
  for (size_t i = 0; i < t.header.size(); ++i) os << (i ? "," : "") << quote_cell(t.header[i]);
  os << '\n';
  for (const auto& row : t.rows) {
    for (size_t i = 0; i < row.size(); ++i) os << (i ? "," : "") << quote_cell(row[i]);
    os << '\n';
  }
}

namespace {

// The inputs of `merge` are files a sweep wrote: a FIFO in their place would
// block the open for ever, a directory or a device is no output either.
void require_regular(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
    throw std::runtime_error(path + ": not a regular file (not a sweep output directory?)");
}

}  // namespace

Table read_csv(const std::string& path) {
  require_regular(path);
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  Table t;
  std::string line;
  int n = 0;
  bool ok = true;
  while (std::getline(in, line)) {
    ++n;
    std::vector<std::string> cells = split_csv_line(line, ok);
    if (!ok) throw std::runtime_error(path + ": line " + std::to_string(n) + ": unterminated quote");
    if (n == 1) {
      t.header = std::move(cells);
      if (t.header.empty() || t.header[0] != "index")
        throw std::runtime_error(path + ": not a sweep results.csv (no index column)");
      continue;
    }
    if (cells.size() != t.header.size())
      throw std::runtime_error(path + ": line " + std::to_string(n) + ": " +
                               std::to_string(cells.size()) + " cells, header has " +
                               std::to_string(t.header.size()));
    t.rows.push_back(std::move(cells));
  }
  if (n == 0) throw std::runtime_error(path + ": empty");
  return t;
}

Interval wilson95(int64_t k, int64_t n) {
  if (n <= 0) return {0.0, 1.0};
  const double z = 1.959963984540054, nn = static_cast<double>(n);
  const double p = static_cast<double>(k) / nn;
  const double den = 1.0 + z * z / nn;
  const double centre = (p + z * z / (2.0 * nn)) / den;
  const double half = z * std::sqrt(p * (1.0 - p) / nn + z * z / (4.0 * nn * nn)) / den;
  // The exact ends at k = 0 and k = n (rounding would leave 1e-17 there).
  return {k == 0 ? 0.0 : std::max(0.0, centre - half), k == n ? 1.0 : std::min(1.0, centre + half)};
}

void write_manifest(const std::string& path, const Manifest& m) {
  json j;
  j["sweep"] = m.sweep;
  j["spec"] = m.spec_path;
  j["digest"] = m.digest;
  j["cases"] = m.cases;
  j["shard"] = std::to_string(m.shard_k) + "/" + std::to_string(m.shard_n);
  j["completed"] = m.completed;
  j["complete"] = m.complete;
  j["interrupted"] = m.interrupted;
  j["varied"] = m.varied;
  std::ofstream f(path);
  f << j.dump(2) << "\n";
  if (!f) throw std::runtime_error(path + ": cannot write");
}

Manifest read_manifest(const std::string& path) {
  require_regular(path);
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open (not a sweep output directory?)");
  Manifest m;
  try {
    const json j = json::parse(in);
    m.sweep = j.at("sweep").get<std::string>();
    m.spec_path = j.at("spec").get<std::string>();
    m.digest = j.at("digest").get<std::string>();
    m.cases = j.at("cases").get<int64_t>();
    const std::string shard = j.at("shard").get<std::string>();
    if (std::sscanf(shard.c_str(), "%d/%d", &m.shard_k, &m.shard_n) != 2)
      throw std::runtime_error("bad shard \"" + shard + "\"");
    m.completed = j.at("completed").get<int64_t>();
    m.complete = j.at("complete").get<bool>();
    m.interrupted = j.at("interrupted").get<bool>();
    m.varied = j.at("varied").get<std::vector<std::string>>();
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  return m;
}

}  // namespace echorig::sweep
