// wf_step cost on the emulated ATmega162 over closed-loop runs (not a test;
// the decision, wf_step_output, and the update after it apart;
// build it explicitly: --target control_cycles). For each named run the
// host core drives the World while the MCU steps the same inputs; prints
// min / median / max cycles overall and per step, and host == AVR mismatches.
//   control_cycles ELF [--per-tick] [--profile | --profile-tick N] [SCENARIO...]
// SCENARIO: a name of closed_loop.hpp, or a scenario file (FILE.yaml), either
// optionally with :area, :point or :line to set the goal (point: run until
// the core stops, the target radius the goal tolerance). Default: paper
// paper-point paper-line. --profile writes control_cycles.profile (cycles
// per instruction address; --profile-tick: of that tick only); --per-tick
// lists every tick's step and cycles.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "avr_core.hpp"
#include "closed_loop.hpp"
#include "echorig/scenario_io.hpp"

using namespace echorig;
using namespace echorig::testing;

namespace {
void print_stats(const char* what, std::vector<uint32_t> v) {
  if (v.empty()) return;
  std::sort(v.begin(), v.end());
  std::printf("  %-10s n %5zu  min %5u  median %5u  max %5u\n", what, v.size(), v.front(),
              v[v.size() / 2], v.back());
}

// "name[:goal]" or "file.yaml[:goal]" (see the header comment).
Scenario scenario_of(const std::string& spec) {
  std::string base = spec, goal;
  const size_t c = spec.rfind(':');
  if (c != std::string::npos) {
    base = spec.substr(0, c);
    goal = spec.substr(c + 1);
  }
  const bool file = base.size() > 5 && base.compare(base.size() - 5, 5, ".yaml") == 0;
  Scenario sc = file ? load_scenario_file(base) : named_scenario(base);
  if (goal == "area") {
    sc.controller.goal = Goal::Area;
  } else if (goal == "line") {
    sc.controller.goal = Goal::Line;
  } else if (goal == "point") {
    sc.controller.goal = Goal::Point;
    sc.target.radius = sc.controller.goal_tolerance;
    sc.sim.stop_at_target = false;
  } else if (!goal.empty()) {
    throw std::invalid_argument("unknown goal '" + goal + "' (area, point, line)");
  }
  return sc;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: control_cycles WFCORE_ELF [SCENARIO...]\n");
    return 2;
  }
  std::vector<std::string> names;
  bool profile = false;
  int64_t profile_tick = -1;
  bool per_tick = false;
  for (int i = 2; i < argc; ++i) {
    if (std::string(argv[i]) == "--per-tick") {
      per_tick = true;
    } else if (std::string(argv[i]) == "--profile") {
      profile = true;
    } else if (std::string(argv[i]) == "--profile-tick" && i + 1 < argc) {
      profile = true;
      profile_tick = std::atoll(argv[++i]);
    } else
      names.push_back(argv[i]);
  }
  std::map<uint32_t, uint64_t> pcs;
  if (names.empty()) names = {"paper", "paper-point", "paper-line"};
  int rc = 0;
  for (const auto& n : names) {
    std::string err;
    auto mcu = AvrCore::load(argv[1], &err);
    if (!mcu) {
      std::fprintf(stderr, "control_cycles: %s\n", err.c_str());
      return 1;
    }
    if (profile) mcu->set_profile(&pcs, profile_tick);
    Scenario sc;
    try {
      sc = scenario_of(n);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "control_cycles: %s: %s\n", n.c_str(), e.what());
      return 2;
    }
    const AvrLoopResult r = run_with_avr(sc, *mcu);
    if (!r.error.empty()) {
      std::fprintf(stderr, "control_cycles: %s: %s\n", n.c_str(), r.error.c_str());
      rc = 1;
      continue;
    }
    std::printf("%s: %lld ticks, reached %d, host/AVR mismatches %lld (first tick %lld)\n",
                n.c_str(), static_cast<long long>(r.ticks), r.reached ? 1 : 0,
                static_cast<long long>(r.mismatches), static_cast<long long>(r.first_mismatch));
    print_stats("all", r.cycles);
    print_stats("update (after the command)", r.update_cycles);
    std::map<int, std::vector<uint32_t>> by;
    for (size_t i = 0; i < r.cycles.size(); ++i) by[r.step[i]].push_back(r.cycles[i]);
    for (auto& [s, v] : by) print_stats(("step " + std::to_string(s)).c_str(), v);
    if (per_tick)
      for (size_t i = 0; i < r.cycles.size(); ++i)
        std::printf("  tick %5zu step %d cycles %5u update %5u\n", i, r.step[i], r.cycles[i],
                    r.update_cycles[i]);
    if (r.mismatches) rc = 1;
  }
  if (profile) {
    // "byte-address cycles" lines for avr-addr2line (scripts can sum by line)
    FILE* f = std::fopen("control_cycles.profile", "w");
    if (f) {
      for (auto& [pc, c] : pcs) std::fprintf(f, "0x%x %llu\n", pc, static_cast<unsigned long long>(c));
      std::fclose(f);
      std::printf("profile: control_cycles.profile\n");
    }
  }
  return rc;
}
