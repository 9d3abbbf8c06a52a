// Private: the parsed spec shared by spec.cpp (parsing) and spec_cases.cpp
// (building cases).
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "echorig/sweep/spec.hpp"
#include "spec_yaml.hpp"

namespace echorig::sweep {

using detail::PathPart;
using detail::Where;

// A scenario key and a value, both kept as text (the spec is immutable and
// shared by worker threads; each case parses its own copy).
struct Setting {
  std::string key;
  std::vector<PathPart> path;
  std::string value;  // YAML text
  Where where;        // in the spec, for messages
  int line = -1, column = -1;
};

struct Family {
  std::string name;
  std::string base_yaml;  // YAML text of the base scenario ("{}" = built-in)
  // Every value of the base, defaults written out: a key path into a list
  // the base leaves at its default (obstacles[0]... of the built-in) starts
  // from that default list.
  std::string effective_yaml;
  double target_radius = 0.4, robot_radius = 0.1;
  uint64_t base_seed = 1;
  std::vector<Setting> set;
  std::optional<GenerateParams> generate;
  Where where;
  int line = -1;
};

struct GridAxis {
  std::string key;
  std::vector<PathPart> path;
  std::vector<std::string> values;  // YAML text
  std::vector<std::string> labels;  // as written in results.csv
  std::vector<int> lines;
  Where where;
};

struct RandomAxis {
  std::string key;
  std::vector<PathPart> path;
  Range range;
  bool integer = false;
  std::vector<std::string> choices;  // {choice: [...]}: one of these (scalars)
  Where where;
  int line = -1;
};

constexpr uint64_t kStreamRandom = 1, kStreamLayout = 2;
constexpr int kLayoutAttempts = 200;

inline std::string fmt_g(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}


struct SweepSpec::Impl {
  std::string path, name, digest;
  uint64_t seed = 1;
  std::vector<uint64_t> seeds;  // empty: each family's base seed
  std::vector<Family> families;
  std::vector<Setting> set;
  std::vector<GridAxis> grid;
  std::vector<RandomAxis> random;
  Criteria criteria;
  std::vector<std::string> varied;
  bool any_generated = false;  // some family generates layouts
  int64_t grid_size = 1;
  int64_t size = 0;

  void parse(const YAML::Node& root, const std::string& text);
  void parse_seeds(const Where& w, const YAML::Node& n);
  void parse_families(const Where& w, const YAML::Node& n, const YAML::Node& base);
  Family parse_family(const Where& w, const YAML::Node& n, const YAML::Node& base);
  std::string load_base(const Where& w, const YAML::Node& n, Family& f);
  std::vector<Setting> parse_set(const Where& w, const YAML::Node& n);
  void parse_grid(const Where& w, const YAML::Node& n);
  void parse_random(const Where& w, const YAML::Node& n);
  void parse_criteria(const Where& w, const YAML::Node& n);
  GenerateParams parse_generate(const Where& w, const YAML::Node& n);
  void check_cases() const;

  // The case's scenario YAML (no layout yet) and its varied values.
  // draw_random false: the random keys keep the base value (load-time checks).
  Case build(int64_t index, YAML::Node& root, bool draw_random = true) const;
  void apply(YAML::Node& root, const Setting& s, const Family& fam) const;
  void apply_value(YAML::Node& root, const std::vector<PathPart>& key_path, const std::string& value,
                   const Where& w, int line, const Family& fam) const;
  Case finish(Case c, const YAML::Node& root, const Family& fam) const;
};

}  // namespace echorig::sweep
