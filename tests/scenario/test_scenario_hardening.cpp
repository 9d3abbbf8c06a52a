// Regression tests of scenario inputs that got through the loader or broke
// its messages: values the Box2D world or the control core cannot take,
// names that escape the output folder, a missing name, NUL bytes and huge
// values in messages, and inputs too big to parse.
#include <gtest/gtest.h>

#include <stdlib.h>
#include <unistd.h>

#include <cstring>
#include <fstream>
#include <string>

#include "echorig/scenario_io.hpp"

using namespace echorig;

namespace {

const char* kFile = "hard.yaml";

// Loading must fail naming `key` (exactly) and the line; returns what().
std::string refused(const std::string& yaml, const std::string& key, int line = 0) {
  SCOPED_TRACE(yaml.substr(0, 200));
  try {
    load_scenario_string(yaml, kFile);
    ADD_FAILURE() << "accepted; expected a ScenarioError for " << key;
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind(std::string(kFile) + ": ", 0), 0u) << e.what();
    if (line > 0) {
      EXPECT_EQ(e.line(), line) << e.what();
      EXPECT_GT(e.column(), 0) << e.what();
    }
    return e.what();
  }
  return {};
}

struct TempDir {
  std::string path;
  TempDir() {
    char t[] = "/tmp/echorig-scenario-hard-XXXXXX";
    path = mkdtemp(t) ? t : "";
  }
  ~TempDir() {
    if (!path.empty()) std::system(("rm -rf '" + path + "'").c_str());
  }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(path + "/" + name, std::ios::binary) << text;
    return path + "/" + name;
  }
};

}  // namespace

// ---------------------------------------------------------------- one gate
TEST(ScenarioGate, HeadingThatAbortsBox2DIsRefusedWithItsLine) {
  refused("name: x\nstart:\n  heading_deg: 1e41\n", "start.heading_deg", 3);
  EXPECT_NO_THROW(load_scenario_string("start: {heading_deg: -270}\n", kFile));
}

TEST(ScenarioGate, ValuesTheControlCoreCannotHoldAreRefusedByTheLoader) {
  refused("controller:\n  step1_v1: -1e9\n", "controller.step1_v1", 2);
  refused("servos:\n  left:\n    curve: [[1300, -5], [1700, 1e308]]\n",
          "servos.left.curve[1][1]", 3);
  refused("controller: {step1_v2: 0.01}\n", "controller.step1_v2", 1);
  refused("controller: {leave_window_deg: 90}\n", "controller.leave_window_deg", 1);
  refused("controller: {kd2: 100.5}\n", "controller.kd2", 1);
  refused("robot: {wheel_radius: 0.07}\n", "robot.wheel_radius", 1);
  refused("robot: {track: 0.2}\n", "robot.track", 1);
  refused("sensors: {sonar: {us_per_cm: 1001}}\n", "sensors.sonar.us_per_cm", 1);
  // Pulses that round to the same microsecond, speeds flat to 1 mrad/s.
  refused("servos: {right: {curve: [[1500.2, 0], [1500.6, 1]]}}\n", "servos.right.curve[1]", 1);
  refused("servos: {right: {curve: [[1400, 0.0001], [1600, 0.0002]]}}\n", "servos.right.curve",
          1);
}

TEST(ScenarioGate, BeyondThePaperAndEchoKeysLoadWithinTheCoresRanges) {
  const Scenario s = load_scenario_string(
      "controller: {goal: point, gate_margin: -1, max_hits: 0, turn_v2: 0.5}\n"
      "sensors: {sonar: {model: echo, beam_deg: 40, crosstalk: false, edge_range_m: 0}}\n",
      kFile);
  EXPECT_EQ(s.controller.goal, Goal::Point);
  EXPECT_EQ(s.controller.gate_margin, -1.0);
  EXPECT_EQ(s.controller.max_hits, 0);
  EXPECT_EQ(s.sonar.model, SonarModel::Echo);
  EXPECT_EQ(s.sonar.beam_deg, 40.0);
  EXPECT_FALSE(s.sonar.crosstalk);
  EXPECT_TRUE(scenarios_equal(s, load_scenario_string(scenario_to_yaml(s), kFile)));
  refused("controller: {goal: points}\n", "controller.goal", 1);
  refused("controller: {max_hits: 256}\n", "controller.max_hits", 1);
  refused("controller: {align_fallback_deg: 180.1}\n", "controller.align_fallback_deg", 1);
  refused("controller: {goal_tolerance: 0}\n", "controller.goal_tolerance", 1);
  refused("controller: {turn_v2: 0}\n", "controller.turn_v2", 1);
  refused("sensors: {sonar: {model: sonar}}\n", "sensors.sonar.model", 1);
  refused("sensors: {sonar: {beam_deg: 0}}\n", "sensors.sonar.beam_deg", 1);
  refused("sensors: {sonar: {specular_max_deg: 91}}\n", "sensors.sonar.specular_max_deg", 1);
  // Cross-key: the core holds safe_D + gate_margin in uint16 mm <= 4000.
  refused("controller: {safe_D: 3.9, gate_margin: 0.2}\n", "controller.gate_margin", 1);
  EXPECT_NO_THROW(load_scenario_string("controller: {safe_D: 3.9, gate_margin: -0.5}\n", kFile));
  // The point goal's dead reckoning: target within 16 m, a half tick in range.
  const std::string far = "obstacles: []\ntarget: {x: 0, y: 16.5}\n";
  EXPECT_NO_THROW(load_scenario_string(far, kFile));
  refused(far + "controller: {goal: point}\n", "target");
  const std::string coarse = "robot: {encoder_ticks_per_rev: 1}\n";
  EXPECT_NO_THROW(load_scenario_string(coarse, kFile));
  refused(coarse + "controller: {goal: point}\n", "robot.encoder_ticks_per_rev");
}

// ---------------------------------------------------------------- names
TEST(ScenarioName, NamesThatEscapeTheOutputFolderAreRefused) {
  for (const char* bad : {"../../escaped", "/tmp/abs", "..", ".hidden", "a/b", "a..b", "a b"}) {
    const std::string what = refused(std::string("name: \"") + bad + "\"\n", "name", 1);
    EXPECT_NE(what.find("label"), std::string::npos) << what;
  }
  EXPECT_EQ(load_scenario_string("name: v1.2_hex-30\n", kFile).name, "v1.2_hex-30");
}

TEST(ScenarioName, AFileWithoutANameTakesItsStem) {
  TempDir d;
  EXPECT_EQ(load_scenario_file(d.write("walls-2.yaml", "obstacles: []\n")).name, "walls-2");
  EXPECT_EQ(load_scenario_file(d.write("my walls!.yaml", "obstacles: []\n")).name, "my_walls_");
  EXPECT_EQ(load_scenario_file(d.write("..odd.yml", "obstacles: []\n")).name, "odd");
  EXPECT_EQ(load_scenario_file(d.write("named.yaml", "name: other\n")).name, "other");
  EXPECT_EQ(scenario_name_from_path("/a/b/c.d.yaml"), "c.d");
  EXPECT_EQ(scenario_name_from_path("noext"), "noext");
  EXPECT_EQ(scenario_name_from_path("/x/.yaml"), "yaml");
  EXPECT_EQ(scenario_name_from_path(""), "scenario");
}

// ---------------------------------------------------------------- messages
TEST(ScenarioMessages, AnEmbeddedNulDoesNotCutTheMessageShort) {
  for (const std::string& yaml : {std::string("sim: {mode: \"fast\\0later\"}\n"),
                                  std::string("\"ke\\0y\": 1\n"),
                                  std::string("name: \"a\\0b\"\n")}) {
    try {
      load_scenario_string(yaml, kFile);
      ADD_FAILURE() << "accepted " << yaml;
    } catch (const ScenarioError& e) {
      const std::string what = e.what();
      EXPECT_EQ(std::strlen(e.what()), what.size()) << "a NUL inside the message";
      EXPECT_NE(what.find("\\x00"), std::string::npos) << what;
      EXPECT_NE(what.find("(line 1"), std::string::npos) << what;  // the end is there
    }
  }
}

TEST(ScenarioMessages, HugeNumbersKeysAndStringsAreCut) {
  const std::string big(200000, '7');
  for (const std::string& yaml :
       {"start: {x: " + big + "}\n", "start: {x: 1e" + big + "}\n", "sim: {seed: " + big + "}\n",
        "robot: {encoder_ticks_per_rev: " + big + "}\n", "sim: {mode: " + big + "}\n",
        "? k" + big + "\n: 1\n", "name: " + big + "\n", "robot: {mass: 0." + big + "x}\n"}) {
    try {
      load_scenario_string(yaml, kFile);
      ADD_FAILURE() << "accepted";
    } catch (const ScenarioError& e) {
      EXPECT_LT(std::strlen(e.what()), 600u) << std::string(e.what()).substr(0, 600);
      EXPECT_NE(std::string(e.what()).find("..."), std::string::npos) << e.what();
    }
  }
}

// ---------------------------------------------------------------- limits
TEST(ScenarioLimits, TooManyObstaclesOrPointsAreRefused) {
  std::string many = "obstacles:\n";
  for (size_t i = 0; i <= ScenarioLimits::kMaxObstacles; ++i)
    many += "  - {type: circle, center: [" + std::to_string(5 + i % 30) + ", 5], radius: 0.1}\n";
  EXPECT_NE(refused(many, "obstacles", 2).find("at most 1000"), std::string::npos);

  std::string wall = "obstacles: [{type: wall, points: [";
  for (size_t i = 0; i <= ScenarioLimits::kMaxPointsPerObstacle; ++i)
    wall += (i ? ", [" : "[") + std::to_string(2 + 0.01 * static_cast<double>(i)) + ", 3]";
  EXPECT_NE(refused(wall + "]}]\n", "obstacles[0].points", 1).find("at most 1000"),
            std::string::npos);

  std::string sides = "obstacles:\n";
  for (int i = 0; i < 11; ++i)
    sides += "  - {type: regular_polygon, center: [" + std::to_string(3 * i + 5) +
             ", 9], radius: 1, sides: 1000}\n";
  EXPECT_NE(refused(sides, "obstacles", 2).find("too many vertices"), std::string::npos);
}

TEST(ScenarioLimits, TooManyYamlValuesAreRefusedBeforeTheTreeIsBuilt) {
  std::string flat = "obstacles: [{type: wall, points: [";
  while (flat.size() < ScenarioLimits::kMaxFileBytes - 16) flat += "[0,0],";
  const std::string what = refused(flat + "[1,1]]}]\n", "", 1);
  EXPECT_NE(what.find("too many YAML values"), std::string::npos) << what.substr(0, 300);
  // Aliases repeat a subtree without growing the text.
  std::string bomb = "a: &a [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n";
  for (char c = 'b'; c <= 'h'; ++c) {
    const char p = static_cast<char>(c - 1);
    bomb += std::string(1, c) + ": &" + c + " [*" + p + ", *" + p + ", *" + p + ", *" + p +
            ", *" + p + ", *" + p + ", *" + p + ", *" + p + ", *" + p + ", *" + p + "]\n";
  }
  bomb += "sensors: {sonar: {groups: [*h]}}\n";
  try {
    load_scenario_string(bomb, kFile);
    ADD_FAILURE() << "accepted";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(std::string(kFile) + ": ", 0), 0u) << e.what();
  }
}

TEST(ScenarioLimits, AHundredThousandCircleFileIsRefusedAsTooLarge) {
  TempDir d;
  std::string text = "name: circles\nobstacles:\n";
  for (int i = 0; i < 100000; ++i) text += "  - {type: circle, center: [5, 5], radius: 0.1}\n";
  const std::string path = d.write("circles.yaml", text);
  try {
    load_scenario_file(path);
    ADD_FAILURE() << "accepted";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(std::string(e.what()).find("file too large"), std::string::npos) << e.what();
  }
}
