// The one gate, as a property: every scenario the loader accepts builds a
// World that steps and the control core's parameters; everything else is a
// ScenarioError naming the file - never another exception, a crash or a hang.
// Inputs: seeded random mutations of the shipped scenarios, and every number
// of paper-hexagon.yaml (which lists every key) set to values at and beyond
// the bounds of the world and the control core.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "echorig/control/core_io.hpp"
#include "echorig/scenario_io.hpp"
#include "echorig/world.hpp"
#include "mutate.hpp"

using namespace echorig;
using namespace scenario_fuzz;

namespace {

constexpr uint64_t kSeed = 0x5eed2016ecu;
constexpr int kMutants = 20000;

enum class Outcome { Accepted, Refused, Failed };

// Loads `text`; an accepted scenario must give core params and run a World.
Outcome check_one(const std::string& text, const std::string& name) {
  try {
    const Scenario s = load_scenario_string(text, name);
    validate_scenario(s);  // what the loader returns is valid...
    const wf_params_t p = to_core_params(s);  // ...the control core takes it...
    EXPECT_EQ(wf_params_check(&p), WF_OK) << name;
    World w(s);  // ...and it runs
    for (int k = 0; k < 3; ++k) {
      w.set_command(ServoCommand{1600, 1400});
      w.advance_control_period();
      (void)w.sense();
      (void)w.state();
    }
    return Outcome::Accepted;
  } catch (const ScenarioError& e) {
    const std::string what = e.what();
    if (what.rfind(name + ": ", 0) == 0) return Outcome::Refused;
    ADD_FAILURE() << "message does not start with the file name: " << what;
  } catch (const std::exception& e) {
    ADD_FAILURE() << name << ": accepted by the loader, then: " << e.what() << "\n--- input:\n"
                  << printable(text);
  } catch (...) {
    ADD_FAILURE() << name << ": unexpected non-std exception\n--- input:\n" << printable(text);
  }
  return Outcome::Failed;
}

TEST(ScenarioFuzz, EveryAcceptedMutantBuildsAWorldAndCoreParams) {
  const auto seeds = shipped_scenarios(ECHORIG_SCENARIO_DIR);
  ASSERT_GE(seeds.size(), 5u) << "scenarios/ not found at " << ECHORIG_SCENARIO_DIR;
  std::mt19937_64 rng(kSeed);
  int loaded = 0, rejected = 0, failures = 0;
  for (int n = 0; n < kMutants && failures < 5; ++n) {
    const auto& base = seeds[static_cast<size_t>(n) % seeds.size()];
    const std::string text = make_mutant(base.second, rng);
    const Outcome o = check_one(text, "mutant-" + std::to_string(n) + "-of-" + base.first);
    loaded += o == Outcome::Accepted;
    rejected += o == Outcome::Refused;
    failures += o == Outcome::Failed;
  }
  std::printf("%d mutants of %zu scenarios: %d loaded and ran, %d rejected\n", kMutants,
              seeds.size(), loaded, rejected);
  // The mutations must exercise both outcomes, or the test proves nothing.
  EXPECT_GT(loaded, kMutants / 50) << "loaded " << loaded << ", rejected " << rejected;
  EXPECT_GT(rejected, kMutants / 4) << "loaded " << loaded << ", rejected " << rejected;
}

TEST(ScenarioFuzz, EveryKeyAtAndBeyondItsBoundsIsRunOrRefused) {
  const auto seeds = shipped_scenarios(ECHORIG_SCENARIO_DIR);
  std::string paper;
  for (const auto& s : seeds)
    if (s.first == "paper-hexagon.yaml") paper = s.second;
  ASSERT_FALSE(paper.empty());
  // Every "key: number" line of the reference file, each set to every value;
  // once as it is and once with the echo sonar model and the point goal, so
  // that the keys only they read are exercised too.
  std::string echo_point = paper;
  for (const auto& [from, to] : {std::pair<std::string, std::string>{"model: rays ", "model: echo "},
                                 {"goal: area ", "goal: point "}}) {
    const size_t at = echo_point.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    echo_point.replace(at, from.size(), to);
  }
  // The second pass covers the sections those two read (the point goal's
  // dead reckoning also reads the start, the target and the wheels).
  const auto read_by_echo_point = [](const std::string& top, const std::string& sub) {
    return top == "start" || top == "target" || top == "robot" || top == "controller" ||
           (top == "sensors" && sub == "sonar");
  };
  int tried = 0, loaded = 0, failures = 0;
  for (const bool second : {false, true}) {
    const auto lines = split_lines(second ? echo_point : paper);
    std::string top, sub;
    for (size_t i = 0; i < lines.size() && failures < 5; ++i) {
      const std::string& l = lines[i];
      if (!l.empty() && std::isalpha(static_cast<unsigned char>(l[0]))) top = l.substr(0, l.find(':'));
      if (l.size() > 2 && l[0] == ' ' && l[1] == ' ' && std::isalpha(static_cast<unsigned char>(l[2])))
        sub = l.substr(2, l.find(':') - 2);
      if (second && !read_by_echo_point(top, sub)) continue;
      const size_t colon = l.find(": ");
      if (l.find('#') < colon || colon == std::string::npos) continue;
      const size_t v = colon + 2;
      if (v >= l.size() || !(std::isdigit(static_cast<unsigned char>(l[v])) || l[v] == '-'))
        continue;
      const size_t end = l.find_first_of(" #", v);
      for (const std::string& value : nasty()) {
        auto changed = lines;
        changed[i] = l.substr(0, v) + value + (end == std::string::npos ? "" : l.substr(end));
        const Outcome o = check_one(join_lines(changed), "line-" + std::to_string(i + 1) + ".yaml");
        ++tried;
        loaded += o == Outcome::Accepted;
        failures += o == Outcome::Failed;
      }
    }
  }
  std::printf("%d single-value changes: %d loaded and ran\n", tried, loaded);
  EXPECT_GT(tried, 2 * 70 * 20);
  EXPECT_GT(loaded, tried / 10);
}

}  // namespace
