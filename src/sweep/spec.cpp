// The sweep spec and its cases (spec.hpp).
#include "echorig/sweep/spec.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "echorig/geometry.hpp"
#include "echorig/rng.hpp"
#include "echorig/scenario_io.hpp"
#include "echorig/sweep/generator.hpp"
#include "spec_internal.hpp"

namespace echorig::sweep {

using detail::PathPart;
using detail::Where;

namespace {

std::string read_file_text(const Where& w, const YAML::Node& at, const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) detail::fail(w, at, "cannot read \"" + path + "\"");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string dir_of(const std::string& path) {
  const size_t cut = path.find_last_of('/');
  return cut == std::string::npos ? std::string() : path.substr(0, cut + 1);
}

std::string stem_of(const std::string& path) {
  std::string s = path.substr(path.find_last_of('/') + 1);
  const size_t dot = s.find_last_of('.');
  return dot == std::string::npos || dot == 0 ? s : s.substr(0, dot);
}

int line_of(const YAML::Node& n) { return n.Mark().line >= 0 ? n.Mark().line + 1 : -1; }

}  // namespace

// ---------------------------------------------------------------- parsing
void SweepSpec::Impl::parse(const YAML::Node& root, const std::string& text) {
  const Where w{path, ""};
  detail::check_keys(w, root, {"name", "description", "base", "seed", "seeds", "families", "set",
                               "grid", "random", "criteria"});
  name = root["name"] ? detail::read_text(w.sub("name"), root["name"]) : stem_of(path);
  for (char ch : name)
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '-' || ch == '_' || ch == '.'))
      detail::fail(w.sub("name"), root["name"], "use only letters, digits, '-', '_' and '.'");
  if (root["seed"]) seed = static_cast<uint64_t>(detail::read_integer(w.sub("seed"), root["seed"]));
  if (root["seeds"]) parse_seeds(w.sub("seeds"), root["seeds"]);
  if (root["set"]) set = parse_set(w.sub("set"), root["set"]);
  if (root["grid"]) parse_grid(w.sub("grid"), root["grid"]);
  if (root["random"]) parse_random(w.sub("random"), root["random"]);
  if (root["criteria"]) parse_criteria(w.sub("criteria"), root["criteria"]);
  digest = text;
  parse_families(w.sub("families"), root["families"], root["base"]);
  digest = detail::fnv1a_hex(digest);
  bool generated = false;
  for (const auto& f : families) generated = generated || f.generate.has_value();
  for (const auto& g : grid) varied.push_back(g.key);
  for (const auto& r : random) varied.push_back(r.key);
  any_generated = generated;
  if (generated) {
    varied.push_back("obstacles");
    varied.push_back("room");
  }
  const int64_t nseeds = seeds.empty() ? 1 : static_cast<int64_t>(seeds.size());
  size = static_cast<int64_t>(families.size()) * grid_size * nseeds;
  if (size > 10000000) detail::fail(w, root, "more than 10,000,000 cases");
}

void SweepSpec::Impl::parse_seeds(const Where& w, const YAML::Node& n) {
  if (n.IsSequence()) {
    if (n.size() == 0) detail::fail(w, n, "empty list of seeds");
    for (size_t i = 0; i < n.size(); ++i) {
      const int64_t v = detail::read_integer(w.at(i), n[i]);
      if (v < 0) detail::fail(w.at(i), n[i], "seeds are >= 0");
      seeds.push_back(static_cast<uint64_t>(v));
    }
    return;
  }
  detail::check_keys(w, n, {"first", "count"});
  if (!n["count"]) detail::fail(w, n, "needs count (and optionally first, default 1)");
  const int64_t first = n["first"] ? detail::read_integer(w.sub("first"), n["first"]) : 1;
  const int64_t count = detail::read_integer(w.sub("count"), n["count"]);
  if (first < 0) detail::fail(w.sub("first"), n["first"], "seeds are >= 0");
  if (count < 1 || count > 10000000) detail::fail(w.sub("count"), n["count"], "must be 1..10000000");
  for (int64_t i = 0; i < count; ++i) seeds.push_back(static_cast<uint64_t>(first + i));
}

std::string SweepSpec::Impl::load_base(const Where& w, const YAML::Node& n, Family& f) {
  Scenario sc;
  std::string text = "{}";
  if (n && !(n.IsScalar() && n.Scalar() == "builtin")) {
    const std::string rel = detail::read_text(w, n);
    const std::string file = !rel.empty() && rel[0] == '/' ? rel : dir_of(path) + rel;
    try {
      sc = load_scenario_file(file);
    } catch (const ScenarioError& e) {
      detail::fail(w, n, std::string("base scenario refused: ") + e.what());
    }
    text = read_file_text(w, n, file);
    if (text.find_first_not_of(" \t\r\n") == std::string::npos) text = "{}";
    digest += "\n--base " + rel + "\n" + text;
  } else {
    sc = default_scenario();
  }
  f.target_radius = sc.target.radius;
  f.robot_radius = 0.5 * std::hypot(sc.robot.length, sc.robot.width) + std::fabs(sc.robot.axle_offset);
  f.base_seed = sc.sim.seed;
  f.effective_yaml = scenario_to_yaml(sc);
  const YAML::Node root = YAML::Load(text);
  if (!root.IsMap()) detail::fail(w, n, "the base scenario is not a map of keys");
  return text;
}

Family SweepSpec::Impl::parse_family(const Where& w, const YAML::Node& n, const YAML::Node& base) {
  Family f;
  f.where = w;
  f.line = line_of(n);
  detail::check_keys(w, n, {"name", "base", "set", "generate"});
  const YAML::Node b = n["base"] ? n["base"] : base;
  f.base_yaml = load_base(n["base"] ? w.sub("base") : Where{path, "base"}, b, f);
  if (n["name"]) {
    f.name = detail::read_text(w.sub("name"), n["name"]);
  } else {
    f.name = b ? stem_of(b.Scalar()) : "builtin";
  }
  if (n["set"]) f.set = parse_set(w.sub("set"), n["set"]);
  if (n["generate"]) f.generate = parse_generate(w.sub("generate"), n["generate"]);
  return f;
}

void SweepSpec::Impl::parse_families(const Where& w, const YAML::Node& n, const YAML::Node& base) {
  if (!n) {
    families.push_back(parse_family(Where{path, ""}, YAML::Node(YAML::NodeType::Map), base));
    if (!base) families.back().name = "builtin";
    return;
  }
  if (!n.IsSequence() || n.size() == 0) detail::fail(w, n, "expected a non-empty list of families");
  for (size_t i = 0; i < n.size(); ++i) {
    families.push_back(parse_family(w.at(i), n[i], base));
    for (size_t j = 0; j + 1 < families.size(); ++j)
      if (families[j].name == families.back().name)
        detail::fail(w.at(i).sub("name"), n[i], "family \"" + families.back().name + "\" twice");
  }
}

std::vector<Setting> SweepSpec::Impl::parse_set(const Where& w, const YAML::Node& n) {
  detail::require_map(w, n);
  std::vector<Setting> out;
  for (const auto& kv : n) {
    Setting s;
    s.key = kv.first.as<std::string>();
    s.where = w.sub(s.key);
    s.path = detail::parse_key_path(s.where, kv.first, s.key);
    s.value = detail::emit(kv.second);
    s.line = line_of(kv.second);
    s.column = kv.second.Mark().column + 1;
    out.push_back(s);
  }
  return out;
}

void SweepSpec::Impl::parse_grid(const Where& w, const YAML::Node& n) {
  detail::require_map(w, n);
  for (const auto& kv : n) {
    GridAxis g;
    g.key = kv.first.as<std::string>();
    g.where = w.sub(g.key);
    g.path = detail::parse_key_path(g.where, kv.first, g.key);
    if (!kv.second.IsSequence() || kv.second.size() == 0)
      detail::fail(g.where, kv.second, "expected a non-empty list of values");
    for (size_t i = 0; i < kv.second.size(); ++i) {
      const YAML::Node v = kv.second[i];
      g.values.push_back(detail::emit(v));
      g.labels.push_back(v.IsScalar() ? v.Scalar() : "#" + std::to_string(i));
      g.lines.push_back(line_of(v));
    }
    grid_size *= static_cast<int64_t>(g.values.size());
    if (grid_size > 10000000) detail::fail(g.where, kv.second, "grid larger than 10,000,000");
    grid.push_back(g);
  }
}

void SweepSpec::Impl::parse_random(const Where& w, const YAML::Node& n) {
  detail::require_map(w, n);
  for (const auto& kv : n) {
    RandomAxis r;
    r.key = kv.first.as<std::string>();
    r.where = w.sub(r.key);
    r.path = detail::parse_key_path(r.where, kv.first, r.key);
    r.line = line_of(kv.second);
    if (kv.second.IsMap()) {
      detail::check_keys(r.where, kv.second, {"choice"});
      const YAML::Node c = kv.second["choice"];
      if (!c.IsSequence() || c.size() == 0) detail::fail(r.where.sub("choice"), c, "expected a non-empty list");
      for (size_t i = 0; i < c.size(); ++i) r.choices.push_back(detail::read_text(r.where.sub("choice").at(i), c[i]));
      random.push_back(r);
      continue;
    }
    r.range = detail::read_range(r.where, kv.second);
    r.integer = kv.second.IsSequence() && detail::is_integer_scalar(kv.second[0]) &&
                detail::is_integer_scalar(kv.second[1]);
    r.line = line_of(kv.second);
    random.push_back(r);
  }
}

void SweepSpec::Impl::parse_criteria(const Where& w, const YAML::Node& n) {
  detail::check_keys(w, n, {"wall_mean_within", "wall_min_at_least", "leave_y_above"});
  if (n["wall_mean_within"])
    criteria.wall_mean_within = detail::read_number(w.sub("wall_mean_within"), n["wall_mean_within"]);
  // A negative tolerance no case can meet: every case would fail quietly.
  if (criteria.wall_mean_within && *criteria.wall_mean_within < 0.0)
    detail::fail(w.sub("wall_mean_within"), n["wall_mean_within"],
                 "must be >= 0 m (|mean wall distance - d| is never negative)");
  if (n["wall_min_at_least"])
    criteria.wall_min_at_least =
        detail::read_number(w.sub("wall_min_at_least"), n["wall_min_at_least"]);
  if (n["leave_y_above"])
    criteria.leave_y_above = detail::read_number(w.sub("leave_y_above"), n["leave_y_above"]);
}

}  // namespace echorig::sweep
