// The cases of a sweep spec: generate params, case building, the checks at
// load time (spec.hpp).
#include <sys/stat.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "echorig/rng.hpp"
#include "echorig/scenario_io.hpp"
#include "echorig/sweep/generator.hpp"
#include "echorig/sweep/spec.hpp"
#include "spec_internal.hpp"

namespace echorig::sweep {

std::string case_name(const std::string& spec_name, int64_t index) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "-%05lld", static_cast<long long>(index));
  return spec_name + buf;
}

GenerateParams SweepSpec::Impl::parse_generate(const Where& w, const YAML::Node& n) {
  detail::check_keys(w, n, {"obstacles", "shapes", "radius", "vertices", "aspect", "distance",
                            "lateral", "clearance", "gap", "heading_jitter_deg", "room"});
  GenerateParams p;
  auto range = [&](const char* k, Range& r, double lo_min) {
    if (!n[k]) return;
    r = detail::read_range(w.sub(k), n[k]);
    if (r.lo < lo_min) detail::fail(w.sub(k), n[k], "must be >= " + fmt_g(lo_min));
  };
  auto number = [&](const char* k, double& v, double lo_min) {
    if (!n[k]) return;
    v = detail::read_number(w.sub(k), n[k]);
    if (v < lo_min) detail::fail(w.sub(k), n[k], "must be >= " + fmt_g(lo_min));
  };
  Range count{1, 3}, verts{3, 8};
  range("obstacles", count, 0);
  range("vertices", verts, 3);
  if (count.hi > 20) detail::fail(w.sub("obstacles"), n["obstacles"], "at most 20 obstacles");
  if (verts.hi > 32) detail::fail(w.sub("vertices"), n["vertices"], "at most 32 vertices");
  p.min_obstacles = static_cast<int>(count.lo);
  p.max_obstacles = static_cast<int>(count.hi);
  p.min_vertices = static_cast<int>(verts.lo);
  p.max_vertices = static_cast<int>(verts.hi);
  range("radius", p.radius, 0.01);
  range("aspect", p.aspect, 0.1);
  if (p.aspect.hi > 1.0) detail::fail(w.sub("aspect"), n["aspect"], "must be <= 1");
  range("distance", p.distance, 0.5);
  number("lateral", p.lateral, 0.0);
  number("clearance", p.clearance, 0.0);
  number("gap", p.gap, 0.0);
  number("heading_jitter_deg", p.heading_jitter_deg, 0.0);
  if (n["shapes"]) {
    const YAML::Node s = n["shapes"];
    if (!s.IsSequence() || s.size() == 0) detail::fail(w.sub("shapes"), s, "expected [polygon, circle]");
    p.polygons = p.circles = false;
    for (size_t i = 0; i < s.size(); ++i) {
      const std::string v = detail::read_text(w.sub("shapes").at(i), s[i]);
      if (v == "polygon") p.polygons = true;
      else if (v == "circle") p.circles = true;
      else detail::fail(w.sub("shapes").at(i), s[i], "expected polygon or circle");
    }
  }
  if (n["room"]) {
    const Where wr = w.sub("room");
    detail::check_keys(wr, n["room"], {"probability", "margin"});
    p.room_probability = 1.0;
    if (n["room"]["probability"])
      p.room_probability = detail::read_number(wr.sub("probability"), n["room"]["probability"]);
    if (p.room_probability < 0.0 || p.room_probability > 1.0)
      detail::fail(wr.sub("probability"), n["room"]["probability"], "must be in [0, 1]");
    if (n["room"]["margin"]) p.room_margin = detail::read_range(wr.sub("margin"), n["room"]["margin"]);
    if (p.room_margin.lo < 0.05) detail::fail(wr.sub("margin"), n["room"], "must be >= 0.05 m");
  }
  return p;
}

// ---------------------------------------------------------------- cases
void SweepSpec::Impl::apply_value(YAML::Node& root, const std::vector<PathPart>& key_path,
                                  const std::string& value, const Where& w, int line,
                                  const Family& fam) const {
  const std::string why =
      detail::set_at_path(root, key_path, YAML::Load(value), &fam.effective_yaml);
  if (!why.empty()) throw ScenarioError(w.file, w.key, why, line);
}

void SweepSpec::Impl::apply(YAML::Node& root, const Setting& s, const Family& fam) const {
  apply_value(root, s.path, s.value, s.where, s.line, fam);
}

Case SweepSpec::Impl::build(int64_t index, YAML::Node& root, bool draw_random) const {
  Case c;
  c.index = index;
  const int64_t nseeds = seeds.empty() ? 1 : static_cast<int64_t>(seeds.size());
  const int64_t seed_i = index % nseeds;
  int64_t rest = index / nseeds;
  const int64_t grid_i = rest % grid_size;
  const Family& fam = families[static_cast<size_t>(rest / grid_size)];
  c.family = fam.name;
  c.seed = seeds.empty() ? fam.base_seed : seeds[static_cast<size_t>(seed_i)];
  root = YAML::Load(fam.base_yaml);
  for (const Setting& s : set) apply(root, s, fam);
  for (const Setting& s : fam.set) apply(root, s, fam);
  // Grid digits: the first key varies slowest.
  std::vector<size_t> digit(grid.size());
  int64_t g = grid_i;
  for (size_t k = grid.size(); k-- > 0;) {
    digit[k] = static_cast<size_t>(g % static_cast<int64_t>(grid[k].values.size()));
    g /= static_cast<int64_t>(grid[k].values.size());
  }
  for (size_t k = 0; k < grid.size(); ++k) {
    apply_value(root, grid[k].path, grid[k].values[digit[k]], grid[k].where, grid[k].lines[digit[k]],
                fam);
    c.varied.emplace_back(grid[k].key, grid[k].labels[digit[k]]);
  }
  Rng rng(derive_stream_seed(derive_stream_seed(seed, static_cast<uint64_t>(index)), kStreamRandom));
  for (const RandomAxis& r : random) {
    if (!draw_random) break;
    const double u = rng.uniform();
    std::string v;
    if (!r.choices.empty()) {
      const size_t k = std::min(r.choices.size() - 1, static_cast<size_t>(u * static_cast<double>(r.choices.size())));
      v = r.choices[k];
    } else if (r.integer) {
      const double span = std::floor(r.range.hi) - std::floor(r.range.lo) + 1.0;
      v = std::to_string(static_cast<long long>(std::floor(r.range.lo) + std::floor(u * span)));
    } else {
      v = fmt_g(r.range.lo + (r.range.hi - r.range.lo) * u);
    }
    apply_value(root, r.path, v, r.where, r.line, fam);
    c.varied.emplace_back(r.key, v);
  }
  root["sim"]["seed"] = std::to_string(c.seed);
  root["sim"]["mode"] = "lockstep";
  root["name"] = case_name(name, index);
  return c;
}

namespace {

std::string num4(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.4f", v);
  std::string s(buf);
  while (s.size() > 1 && s.back() == '0' && s[s.size() - 2] != '.') s.pop_back();
  return s == "-0.0" ? "0.0" : s;
}

YAML::Node point(Vec2 p) {
  YAML::Node n(YAML::NodeType::Sequence);
  n.SetStyle(YAML::EmitterStyle::Flow);
  n.push_back(num4(p.x));
  n.push_back(num4(p.y));
  return n;
}

void write_layout(YAML::Node& root, const Layout& l) {
  root["start"] = YAML::Node(YAML::NodeType::Map);
  root["start"]["x"] = num4(l.start.x);
  root["start"]["y"] = num4(l.start.y);
  root["start"]["heading_deg"] = num4(l.start.heading_deg);
  if (!root["target"] || !root["target"].IsMap()) root["target"] = YAML::Node(YAML::NodeType::Map);
  root["target"]["x"] = num4(l.target.x);
  root["target"]["y"] = num4(l.target.y);
  root["controller"]["target_heading_deg"] = num4(l.target_azimuth_deg);
  YAML::Node obs(YAML::NodeType::Sequence);
  for (const Obstacle& o : l.obstacles) {
    YAML::Node n(YAML::NodeType::Map);
    if (o.type == ObstacleType::Circle) {
      n["type"] = "circle";
      n["center"] = point(o.center);
      n["radius"] = num4(o.radius);
    } else {
      n["type"] = "polygon";
      YAML::Node pts(YAML::NodeType::Sequence);
      for (const Vec2& p : o.points) pts.push_back(point(p));
      n["points"] = pts;
    }
    obs.push_back(n);
  }
  root["obstacles"] = obs;
  root.remove("arena");
  if (l.room) {
    root["arena"]["min"] = point(l.room->min);
    root["arena"]["max"] = point(l.room->max);
  }
}

// Block style for maps (and lists of maps), flow style for short lists of
// scalars such as points: the layout a person would write.
void set_styles(YAML::Node n) {
  if (n.IsMap()) {
    n.SetStyle(YAML::EmitterStyle::Block);
    for (auto kv : n) set_styles(kv.second);
  } else if (n.IsSequence()) {
    bool scalars = true;
    for (auto e : n) scalars = scalars && e.IsScalar();
    n.SetStyle(scalars ? YAML::EmitterStyle::Flow : YAML::EmitterStyle::Block);
    for (auto e : n) set_styles(e);
  }
}

std::string case_text(const std::string& spec_path, const Case& c, YAML::Node& root) {
  set_styles(root);
  return "# Case " + std::to_string(c.index) + " (family " + c.family + ", seed " +
         std::to_string(c.seed) + ") of the sweep " + spec_path +
         ", written by echorig sweep.\n# A standalone scenario: echorig run THIS_FILE\n" +
         detail::emit(root) + "\n";
}

}  // namespace

Case SweepSpec::Impl::finish(Case c, const YAML::Node& root_in, const Family& fam) const {
  YAML::Node root = root_in;
  const std::string source = case_name(name, c.index) + ".yaml";
  if (!fam.generate) {
    c.yaml = case_text(path, c, root);
    c.scenario = load_scenario_string(c.yaml, source);
    if (any_generated) {  // the same columns as the generated families
      c.varied.emplace_back("obstacles", std::to_string(c.scenario.obstacles.size()));
      c.varied.emplace_back("room", c.scenario.arena.enabled ? "1" : "0");
    }
    return c;
  }
  Rng rng(derive_stream_seed(derive_stream_seed(seed, static_cast<uint64_t>(c.index)), kStreamLayout));
  std::string last_error = "no layout fits the size ranges";
  for (int attempt = 0; attempt < kLayoutAttempts; ++attempt) {
    const std::optional<Layout> l = draw_layout(*fam.generate, fam.target_radius, fam.robot_radius, rng);
    if (!l) continue;
    write_layout(root, *l);
    const std::string text = case_text(path, c, root);
    try {
      c.scenario = load_scenario_string(text, source);
    } catch (const ScenarioError& e) {
      last_error = e.what();  // e.g. the start too close to a polygon edge: draw again
      continue;
    }
    c.yaml = text;
    c.varied.emplace_back("obstacles", std::to_string(l->obstacles.size()));
    c.varied.emplace_back("room", l->room ? "1" : "0");
    return c;
  }
  throw ScenarioError(fam.where.file, fam.where.key.empty() ? "generate" : fam.where.sub("generate").key,
                      "case " + std::to_string(c.index) + ": no valid layout in " +
                          std::to_string(kLayoutAttempts) + " draws (" + last_error + ")",
                      fam.line);
}

// Every family, every grid value and both ends of every random range go
// through the scenario loader once, so a bad value is reported at load time
// with its place in the spec.
void SweepSpec::Impl::check_cases() const {
  const int64_t nseeds = seeds.empty() ? 1 : static_cast<int64_t>(seeds.size());
  auto try_case = [&](int64_t index, const Where& w, int line, const std::vector<Setting>& extra) {
    YAML::Node root;
    Case c = build(index, root, false);
    const Family& fam = families[static_cast<size_t>(index / nseeds / grid_size)];
    for (const Setting& s : extra) apply(root, s, fam);
    try {
      finish(c, root, fam);
    } catch (const ScenarioError& e) {
      if (e.file() == path) throw;
      throw ScenarioError(path, w.key, "the scenario loader refuses case " + std::to_string(index) +
                                           ": " + e.key() + ": " + e.problem(), line);
    }
  };
  for (size_t f = 0; f < families.size(); ++f)
    try_case(static_cast<int64_t>(f) * grid_size * nseeds, families[f].where, families[f].line, {});
  int64_t stride = grid_size;
  for (const GridAxis& g : grid) {
    stride /= static_cast<int64_t>(g.values.size());
    for (size_t i = 0; i < g.values.size(); ++i)
      try_case(static_cast<int64_t>(i) * stride * nseeds, g.where.at(i), g.lines[i], {});
  }
  for (const RandomAxis& r : random) {
    std::vector<std::string> values = r.choices;
    if (values.empty())
      for (double v : {r.range.lo, r.range.hi})
        values.push_back(r.integer ? std::to_string(static_cast<long long>(v)) : fmt_g(v));
    for (const std::string& v : values) try_case(0, r.where, r.line, {Setting{r.key, r.path, v, r.where, r.line, -1}});
  }
}

// ---------------------------------------------------------------- public
SweepSpec SweepSpec::parse(const std::string& text, const std::string& path) {
  auto impl = std::make_shared<Impl>();
  impl->path = path;
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(path, "", "invalid YAML: " + e.msg, e.mark.line >= 0 ? e.mark.line + 1 : -1,
                        e.mark.column >= 0 ? e.mark.column + 1 : -1);
  }
  if (!root.IsMap()) throw ScenarioError(path, "", "a sweep spec is a map of keys (name, base, ...)");
  try {
    impl->parse(root, text);
    impl->check_cases();
  } catch (const YAML::Exception& e) {  // e.g. a key that is a list, not text
    throw ScenarioError(path, "", "unexpected YAML: " + e.msg, e.mark.line >= 0 ? e.mark.line + 1 : -1,
                        e.mark.column >= 0 ? e.mark.column + 1 : -1);
  }
  SweepSpec s;
  s.impl_ = impl;
  return s;
}

SweepSpec SweepSpec::load(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw ScenarioError(path, "", "cannot open the sweep spec");
  if (!S_ISREG(st.st_mode)) throw ScenarioError(path, "", "not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(path, "", "cannot open the sweep spec");
  // At most 1 MiB (+1 byte to notice more): a spec is a page of keys.
  constexpr size_t kMax = 1024 * 1024;
  std::string text(kMax + 1, '\0');
  in.read(&text[0], static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<size_t>(in.gcount()));
  if (text.size() > kMax) throw ScenarioError(path, "", "file too large (more than 1 MiB)");
  return parse(text, path);
}

const std::string& SweepSpec::name() const { return impl_->name; }
const std::string& SweepSpec::path() const { return impl_->path; }
int64_t SweepSpec::size() const { return impl_->size; }
const std::vector<std::string>& SweepSpec::varied_keys() const { return impl_->varied; }
const Criteria& SweepSpec::criteria() const { return impl_->criteria; }
const std::string& SweepSpec::digest() const { return impl_->digest; }

Case SweepSpec::make_case(int64_t index) const {
  if (index < 0 || index >= impl_->size)
    throw ScenarioError(impl_->path, "", "case index " + std::to_string(index) + " out of range 0.." +
                                             std::to_string(impl_->size - 1));
  YAML::Node root;
  Case c = impl_->build(index, root);
  const int64_t nseeds = impl_->seeds.empty() ? 1 : static_cast<int64_t>(impl_->seeds.size());
  return impl_->finish(std::move(c), root, impl_->families[static_cast<size_t>(index / nseeds / impl_->grid_size)]);
}

}  // namespace echorig::sweep
