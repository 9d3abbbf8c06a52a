// Private helpers of the spec reader: typed reads of YAML nodes that fail
// with ScenarioError naming the spec file, the key path and the line.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <string>
#include <vector>

#include "echorig/scenario_io.hpp"
#include "echorig/sweep/spec.hpp"

namespace echorig::sweep::detail {

struct Where {
  std::string file;
  std::string key;  // dotted path inside the spec
  Where sub(const std::string& k) const { return {file, key.empty() ? k : key + "." + k}; }
  Where at(size_t i) const { return {file, key + "[" + std::to_string(i) + "]"}; }
};

[[noreturn]] void fail(const Where& w, const YAML::Node& n, const std::string& problem);

// The keys of map `n` must be among `allowed`.
void check_keys(const Where& w, const YAML::Node& n, const std::vector<std::string>& allowed);
void require_map(const Where& w, const YAML::Node& n);
double read_number(const Where& w, const YAML::Node& n);
int64_t read_integer(const Where& w, const YAML::Node& n);
std::string read_text(const Where& w, const YAML::Node& n);
bool read_flag(const Where& w, const YAML::Node& n);
// [lo, hi] with lo <= hi (a single number means [v, v]).
Range read_range(const Where& w, const YAML::Node& n);
bool is_integer_scalar(const YAML::Node& n);

// A scenario key path "a.b[2].c" -> its parts ("[2]" kept as an index part).
struct PathPart {
  std::string key;
  int index = -1;  // >= 0: a sequence index
};
std::vector<PathPart> parse_key_path(const Where& w, const YAML::Node& at, const std::string& path);

// Sets `value` at `path` in `root` (maps are created on the way; a sequence
// index must exist). A list that `root` does not hold (the base leaves it at
// its default) is first copied from `defaults_yaml` (the base's values, every
// default written out) when given. Returns "" or what is wrong.
std::string set_at_path(YAML::Node& root, const std::vector<PathPart>& path,
                        const YAML::Node& value, const std::string* defaults_yaml = nullptr);

// YAML text of a node (for storing values as immutable text).
std::string emit(const YAML::Node& n);

// 64-bit FNV-1a as 16 hex digits.
std::string fnv1a_hex(const std::string& s);

}  // namespace echorig::sweep::detail
