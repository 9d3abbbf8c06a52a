// Scenario files: parsing, defaults, round trip, and every validation error.
#include <gtest/gtest.h>

#include <dirent.h>
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "echorig/scenario_io.hpp"

using namespace echorig;

namespace {

const char* kFile = "test.yaml";

Scenario load(const std::string& yaml) { return load_scenario_string(yaml, kFile); }

// Loading `yaml` must fail; the error must name the file, `key` (exactly, as
// ScenarioError::key()) and contain `fragment` in its message.
void expect_error(const std::string& yaml, const std::string& key, const std::string& fragment) {
  SCOPED_TRACE(yaml);
  try {
    load(yaml);
    ADD_FAILURE() << "expected a ScenarioError for key " << key;
  } catch (const ScenarioError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.key(), key) << what;
    EXPECT_EQ(e.file(), kFile) << what;
    EXPECT_EQ(what.rfind(std::string(kFile) + ": ", 0), 0u) << what;
    if (!key.empty()) {
      EXPECT_NE(what.find(key + ": "), std::string::npos) << what;
    }
    EXPECT_NE(what.find(fragment), std::string::npos) << "message: " << what;
  }
}

std::vector<std::string> scenario_files() {
  std::vector<std::string> out;
  DIR* d = opendir(ECHORIG_SCENARIO_DIR);
  if (!d) return out;
  while (dirent* e = readdir(d)) {
    const std::string n = e->d_name;
    if (n.size() > 5 && n.substr(n.size() - 5) == ".yaml")
      out.push_back(std::string(ECHORIG_SCENARIO_DIR) + "/" + n);
  }
  closedir(d);
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

// ---------------------------------------------------------------- defaults
TEST(ScenarioLoad, EmptyDocumentIsTheBuiltInDefault) {
  const Scenario s = load("");
  EXPECT_TRUE(scenarios_equal(s, default_scenario()));
  EXPECT_EQ(s.source, kFile);
  const Scenario c = load("# only a comment\n");
  EXPECT_TRUE(scenarios_equal(c, default_scenario()));
}

TEST(ScenarioLoad, OmittedKeysKeepTheirDefaults) {
  const Scenario s = load(
      "robot: {width: 0.14}\n"
      "sim: {seed: 42}\n"
      "controller: {wall_side: left}\n");
  Scenario expected;
  expected.robot.width = 0.14;
  expected.sim.seed = 42;
  expected.controller.wall_side = WallSide::Left;
  fill_defaults(expected);  // mounts follow the changed robot width
  EXPECT_TRUE(scenarios_equal(s, expected));
  EXPECT_FALSE(scenarios_equal(s, default_scenario()));
  EXPECT_EQ(s.sim.seed, 42u);
  EXPECT_EQ(s.controller.wall_side, WallSide::Left);
  EXPECT_DOUBLE_EQ(s.robot.length, RobotConfig{}.length);
}

TEST(ScenarioLoad, EveryKeyIsRead) {
  const Scenario s = load(R"(
name: every-key
start: {x: 0.1, y: -1.2, heading_deg: 80}
target: {x: 0.2, y: 1.4, radius: 0.3}
obstacles:
  - {type: regular_polygon, center: [0.05, 0.1], radius: 0.45, sides: 5, rotation_deg: 12}
  - {type: polygon, points: [[1, 1], [1.5, 1], [1.5, 1.5]]}
  - {type: circle, center: [-1, 0.5], radius: 0.2}
  - {type: wall, points: [[-1.5, -1], [-1.5, 1]]}
arena: {min: [-2, -2], max: [2, 2]}
robot: {wheel_radius: 0.03, track: 0.11, length: 0.16, width: 0.13, axle_offset: 0.01,
        mass: 0.7, encoder_ticks_per_rev: 64}
sensors:
  sonar:
    mounts:
      - {x: 0.08, y: 0.03, yaw_deg: 0}
      - {x: 0.08, y: -0.03, yaw_deg: 0}
      - {x: 0.04, y: -0.065, yaw_deg: -90}
      - {x: 0.04, y: 0.065, yaw_deg: 90}
      - {x: -0.04, y: -0.065, yaw_deg: -90}
      - {x: -0.04, y: 0.065, yaw_deg: 90}
    cone_deg: 25
    rays: 5
    max_incidence_deg: 20
    us_per_cm: 58
    min_echo_us: 120
    max_echo_us: 24000
    noise_frac: 0.02
    groups: [[0, 1], [2, 3], [4, 5]]
    ping_interval_s: 0.06
    model: echo
    beam_deg: 50
    specular_max_deg: 25
    plane_range_m: 3.5
    corner_gain: 0.8
    corner_tolerance_deg: 20
    edge_range_m: 0.7
    edge_visibility_deg: 45
    echo_delay_us: 650
    crosstalk: false
  compass: {resolution_deg: 0.5, noise_deg: 0.2, bias_deg: 1.5, hard_iron_deg: 2,
            hard_iron_phase_deg: 30, rate_hz: 5}
servos:
  left: {curve: [[1300, -5], [1500, 0], [1700, 5]], time_constant_s: 0.1,
         min_pulse_us: 1350, max_pulse_us: 1650}
  right: {curve: [[1300, 5], [1500, 0], [1700, -5]]}
controller: {target_heading_deg: 10, wall_side: left, safe_D: 0.3, d: 0.12, kp1: 0.6,
             kd1: 0.2, kp2: 0.3, kd2: 0.05, step1_v1: 1.1, step1_v2: 0, step2_v1: 0.5,
             step2_v2: 0.25, step3_v1: 1.4, v2_limit: 0.9, leave_window_deg: 3,
             sensor_timeout_s: 0.7, gate_margin: 0.15, align_fallback_deg: 120,
             blind_v2: 0.2, front_guard: 0.1, max_hits: 4, goal: point,
             goal_tolerance: 0.03, turn_v2: 0.5}
sim: {physics_dt: 0.002, control_period: 0.2, duration: 60, seed: 7, mode: realtime,
      command_timeout_s: 0.5, stop_at_target: false}
)");
  EXPECT_EQ(s.name, "every-key");
  EXPECT_DOUBLE_EQ(s.start.x, 0.1);
  EXPECT_DOUBLE_EQ(s.start.heading_deg, 80);
  EXPECT_DOUBLE_EQ(s.target.radius, 0.3);
  ASSERT_EQ(s.obstacles.size(), 4u);
  EXPECT_EQ(s.obstacles[0].type, ObstacleType::RegularPolygon);
  EXPECT_EQ(s.obstacles[0].sides, 5);
  EXPECT_DOUBLE_EQ(s.obstacles[0].rotation_deg, 12);
  EXPECT_DOUBLE_EQ(s.obstacles[0].center.y, 0.1);
  EXPECT_EQ(s.obstacles[1].type, ObstacleType::Polygon);
  ASSERT_EQ(s.obstacles[1].points.size(), 3u);
  EXPECT_DOUBLE_EQ(s.obstacles[1].points[2].y, 1.5);
  EXPECT_EQ(s.obstacles[2].type, ObstacleType::Circle);
  EXPECT_DOUBLE_EQ(s.obstacles[2].radius, 0.2);
  EXPECT_EQ(s.obstacles[3].type, ObstacleType::Wall);
  EXPECT_TRUE(s.arena.enabled);
  EXPECT_DOUBLE_EQ(s.arena.max.y, 2);
  EXPECT_DOUBLE_EQ(s.robot.axle_offset, 0.01);
  EXPECT_EQ(s.robot.encoder_ticks_per_rev, 64);
  ASSERT_EQ(s.sonar.mounts.size(), 6u);
  EXPECT_DOUBLE_EQ(s.sonar.mounts[2].yaw_deg, -90);
  EXPECT_EQ(s.sonar.rays, 5);
  EXPECT_DOUBLE_EQ(s.sonar.us_per_cm, 58);
  ASSERT_EQ(s.sonar.groups.size(), 3u);
  EXPECT_EQ(s.sonar.groups[2], (std::vector<int>{4, 5}));
  EXPECT_DOUBLE_EQ(s.compass.hard_iron_phase_deg, 30);
  ASSERT_EQ(s.left_servo.curve.size(), 3u);
  EXPECT_DOUBLE_EQ(s.left_servo.curve[2].wheel_rad_s, 5);
  EXPECT_DOUBLE_EQ(s.left_servo.min_pulse_us, 1350);
  EXPECT_DOUBLE_EQ(s.right_servo.curve[0].wheel_rad_s, 5);
  EXPECT_EQ(s.controller.wall_side, WallSide::Left);
  EXPECT_DOUBLE_EQ(s.controller.sensor_timeout_s, 0.7);
  EXPECT_DOUBLE_EQ(s.controller.step2_v2, 0.25);
  EXPECT_EQ(s.sonar.model, SonarModel::Echo);
  EXPECT_DOUBLE_EQ(s.sonar.beam_deg, 50);
  EXPECT_DOUBLE_EQ(s.sonar.specular_max_deg, 25);
  EXPECT_DOUBLE_EQ(s.sonar.plane_range_m, 3.5);
  EXPECT_DOUBLE_EQ(s.sonar.corner_gain, 0.8);
  EXPECT_DOUBLE_EQ(s.sonar.corner_tolerance_deg, 20);
  EXPECT_DOUBLE_EQ(s.sonar.edge_range_m, 0.7);
  EXPECT_DOUBLE_EQ(s.sonar.edge_visibility_deg, 45);
  EXPECT_DOUBLE_EQ(s.sonar.echo_delay_us, 650);
  EXPECT_FALSE(s.sonar.crosstalk);
  EXPECT_DOUBLE_EQ(s.controller.gate_margin, 0.15);
  EXPECT_DOUBLE_EQ(s.controller.align_fallback_deg, 120);
  EXPECT_DOUBLE_EQ(s.controller.blind_v2, 0.2);
  EXPECT_DOUBLE_EQ(s.controller.front_guard, 0.1);
  EXPECT_EQ(s.controller.max_hits, 4);
  EXPECT_EQ(s.controller.goal, Goal::Point);
  EXPECT_DOUBLE_EQ(s.controller.goal_tolerance, 0.03);
  EXPECT_DOUBLE_EQ(s.controller.turn_v2, 0.5);
  EXPECT_EQ(s.sim.mode, SimMode::Realtime);
  EXPECT_EQ(s.sim.seed, 7u);
  EXPECT_FALSE(s.sim.stop_at_target);
  EXPECT_DOUBLE_EQ(s.sim.command_timeout_s, 0.5);

  // And the YAML dump of it reads back equal.
  const Scenario back = load_scenario_string(scenario_to_yaml(s), "dump.yaml");
  EXPECT_TRUE(scenarios_equal(s, back)) << scenario_to_yaml(s);
}

TEST(ScenarioLoad, EmptyObstacleListMeansNoObstacles) {
  EXPECT_TRUE(load("obstacles: []\n").obstacles.empty());
  EXPECT_TRUE(load("obstacles:\n").obstacles.empty());
}

TEST(ScenarioLoad, ArenaPresenceEnablesIt) {
  EXPECT_FALSE(load("").arena.enabled);
  const Scenario s = load("arena: {min: [-3, -3], max: [3, 3]}\n");
  EXPECT_TRUE(s.arena.enabled);
  EXPECT_DOUBLE_EQ(s.arena.min.x, -3);
  EXPECT_FALSE(load("arena: {enabled: false}\n").arena.enabled);
}

TEST(ScenarioYaml, DefaultRoundTrips) {
  const Scenario d = default_scenario();
  const std::string text = scenario_to_yaml(d);
  const Scenario back = load_scenario_string(text, "dump.yaml");
  EXPECT_TRUE(scenarios_equal(d, back)) << text;
  // Writing it again gives the same text (apart from the source comment).
  Scenario b2 = back;
  b2.source = d.source;
  EXPECT_EQ(scenario_to_yaml(b2), text);
}

TEST(ScenarioYaml, AwkwardDoublesRoundTripExactly) {
  Scenario s = default_scenario();
  s.start.x = 0.1 + 0.2;  // 0.30000000000000004
  s.start.y = -1.0 - 1.0 / 3.0;
  s.sim.duration = 1e-3 * 123456789.0;
  s.name = "awkward-doubles_1.0";
  const Scenario back = load_scenario_string(scenario_to_yaml(s), "dump.yaml");
  EXPECT_TRUE(scenarios_equal(s, back)) << scenario_to_yaml(s);
  EXPECT_EQ(back.start.x, 0.1 + 0.2);
  EXPECT_EQ(back.name, s.name);
}

TEST(ScenarioEquality, DetectsDifferences) {
  const Scenario a = default_scenario();
  Scenario b = a;
  EXPECT_TRUE(scenarios_equal(a, b));
  b.sonar.groups = {{0, 1, 2}, {3, 4, 5}};
  EXPECT_FALSE(scenarios_equal(a, b));
  b = a;
  b.obstacles[0].sides = 5;
  EXPECT_FALSE(scenarios_equal(a, b));
  b = a;
  b.right_servo.curve[3].wheel_rad_s += 1e-9;
  EXPECT_FALSE(scenarios_equal(a, b));
  b = a;
  b.source = "elsewhere";  // not compared
  EXPECT_TRUE(scenarios_equal(a, b));
}

// ---------------------------------------------------------------- files
TEST(ScenarioFiles, PaperHexagonEqualsTheBuiltInDefault) {
  const Scenario s = load_scenario_file(std::string(ECHORIG_SCENARIO_DIR) + "/paper-hexagon.yaml");
  EXPECT_TRUE(scenarios_equal(s, default_scenario())) << scenario_to_yaml(s);
}

TEST(ScenarioFiles, EveryShippedFileValidatesAndRoundTrips) {
  const std::vector<std::string> files = scenario_files();
  ASSERT_GE(files.size(), 14u) << "scenarios/ directory: " << ECHORIG_SCENARIO_DIR;
  for (const std::string& f : files) {
    SCOPED_TRACE(f);
    Scenario s;
    try {
      s = load_scenario_file(f);
    } catch (const ScenarioError& e) {
      ADD_FAILURE() << e.what();
      continue;
    }
    EXPECT_EQ(s.source, f);
    EXPECT_FALSE(s.name.empty());
    const Scenario back = load_scenario_string(scenario_to_yaml(s), "dump.yaml");
    EXPECT_TRUE(scenarios_equal(s, back));
  }
}

TEST(ScenarioFiles, NamedScenariosHaveTheirDistinguishingFeature) {
  const std::string dir = ECHORIG_SCENARIO_DIR;
  const Scenario d = default_scenario();
  EXPECT_EQ(load_scenario_file(dir + "/hexagon-left.yaml").controller.wall_side, WallSide::Left);
  const Scenario rot = load_scenario_file(dir + "/hexagon-rot30.yaml");
  ASSERT_EQ(rot.obstacles.size(), 1u);
  EXPECT_DOUBLE_EQ(rot.obstacles[0].rotation_deg, 30.0);
  EXPECT_DOUBLE_EQ(load_scenario_file(dir + "/paper-ts2.yaml").sim.control_period, 2.0);
  EXPECT_TRUE(load_scenario_file(dir + "/clear-path.yaml").obstacles.empty());
  const Scenario off = load_scenario_file(dir + "/offset-start.yaml");
  EXPECT_NEAR(std::fabs(off.start.x - d.start.x), 0.15, 0.051);
  EXPECT_EQ(load_scenario_file(dir + "/circle.yaml").obstacles.at(0).type, ObstacleType::Circle);
  EXPECT_TRUE(load_scenario_file(dir + "/example-arena.yaml").arena.enabled);
  EXPECT_EQ(load_scenario_file(dir + "/example-wall.yaml").obstacles.at(0).type,
            ObstacleType::Wall);
}

TEST(ScenarioFiles, MissingFileIsAnError) {
  try {
    load_scenario_file("/nonexistent/dir/none.yaml");
    FAIL() << "expected ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/none.yaml"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  }
}

// ---------------------------------------------------------------- errors
TEST(ScenarioErrors, InvalidYamlSyntax) {
  expect_error("start: {x: 1, y: [\n", "", "invalid YAML");
}

TEST(ScenarioErrors, OneDocumentOnly) {
  expect_error("name: a\n---\nname: b\n", "", "more than one YAML document");
  EXPECT_EQ(load("---\nname: a\n").name, "a");
}

TEST(ScenarioErrors, TopLevelMustBeAMap) {
  expect_error("- 1\n- 2\n", "", "expected a map");
}

TEST(ScenarioErrors, UnknownKeyWithSuggestion) {
  expect_error("obstacle: []\n", "obstacle", "unknown key (did you mean \"obstacles\"?)");
  expect_error("robot: {wheel_radious: 0.03}\n", "robot.wheel_radious",
               "did you mean \"wheel_radius\"");
  expect_error("sim: {physics_dt: 0.005, contol_period: 0.1}\n", "sim.contol_period",
               "did you mean \"control_period\"");
  expect_error("sensors: {sonar: {cone: 30}}\n", "sensors.sonar.cone", "unknown key");
  expect_error("zzzzzzzzzz: 1\n", "zzzzzzzzzz", "unknown key; allowed keys:");
}

TEST(ScenarioErrors, KeyNotUsedByTheObstacleType) {
  expect_error("obstacles: [{type: circle, center: [0, 0], radius: 0.3, sides: 6}]\n",
               "obstacles[0].sides", "unknown key for an obstacle of type circle");
}

TEST(ScenarioErrors, UnknownObstacleTypeAndMissingType) {
  expect_error("obstacles: [{type: cirle, center: [0, 0], radius: 0.3}]\n", "obstacles[0].type",
               "did you mean \"circle\"");
  expect_error("obstacles: [{center: [0, 0], radius: 0.3}]\n", "obstacles[0]",
               "missing key \"type\"");
  expect_error("obstacles: [{type: polygon}]\n", "obstacles[0]", "missing key \"points\"");
}

TEST(ScenarioErrors, DuplicateKey) {
  expect_error("robot: {width: 0.1, width: 0.2}\n", "robot.width", "duplicate key");
}

TEST(ScenarioErrors, WrongType) {
  expect_error("obstacles: [{type: circle, center: [0, 0], radius: abc}]\n",
               "obstacles[0].radius", "expected a number");
  expect_error("obstacles: [{type: circle, center: [0, 0], radius: [1, 2]}]\n",
               "obstacles[0].radius", "expected a number, got a list");
  expect_error("target: {radius: \"0.4\"}\n", "target.radius", "got the string");
  expect_error("target: {radius: !!str 0.4}\n", "target.radius", "got the string");
  expect_error("sim: {seed: !!str 7}\n", "sim.seed", "non-negative integer");
  expect_error("sim: {stop_at_target: !!str true}\n", "sim.stop_at_target", "expected true or false");
  expect_error("start: 5\n", "start", "expected a map");
  expect_error("robot: {encoder_ticks_per_rev: 32.5}\n", "robot.encoder_ticks_per_rev",
               "expected an integer");
  expect_error("sim: {stop_at_target: maybe}\n", "sim.stop_at_target", "expected true or false");
  expect_error("sim: {seed: -3}\n", "sim.seed", "non-negative integer");
  expect_error("obstacles: {type: circle}\n", "obstacles", "expected a list of obstacles");
  expect_error("obstacles: [{type: circle, center: [0, 0, 1], radius: 0.3}]\n",
               "obstacles[0].center", "2 numbers, got 3");
  expect_error("obstacles: [{type: circle, center: [0, x], radius: 0.3}]\n",
               "obstacles[0].center[1]", "expected a number");
  expect_error("start: {x: }\n", "start.x", "missing value");
  expect_error("sim: {mode: fast}\n", "sim.mode", "expected one of lockstep, realtime");
  expect_error("controller: {wall_side: rigth}\n", "controller.wall_side",
               "did you mean \"right\"");
}

TEST(ScenarioErrors, NotFinite) {
  expect_error("obstacles: [{type: circle, center: [0, 0], radius: .nan}]\n",
               "obstacles[0].radius", "finite");
  expect_error("start: {x: .inf}\n", "start.x", "finite");
  expect_error("start: {heading_deg: -.inf}\n", "start.heading_deg", "finite");
  expect_error("sim: {duration: nan}\n", "sim.duration", "finite");
  expect_error("sim: {duration: 1e999}\n", "sim.duration", "out of range");
}

TEST(ScenarioErrors, NegativeOrZeroRadius) {
  expect_error("obstacles: [{type: circle, center: [0, 0], radius: -0.5}]\n",
               "obstacles[0].radius", "must be in [0.001, 1000] m, got -0.5");
  expect_error("obstacles: [{type: regular_polygon, center: [0, 0], radius: 0}]\n",
               "obstacles[0].radius", "must be in [0.001, 1000] m, got 0");
  expect_error("target: {radius: -1}\n", "target.radius", "must be in (0, 1000] m, got -1");
}

TEST(ScenarioErrors, TooFewPoints) {
  expect_error("obstacles: [{type: polygon, points: [[0, 0], [1, 0]]}]\n",
               "obstacles[0].points", "at least 3 points, got 2");
  expect_error("obstacles: [{type: wall, points: [[0, 0.5]]}]\n", "obstacles[0].points",
               "at least 2 points, got 1");
}

TEST(ScenarioErrors, SelfIntersectingPolygon) {
  // A bow tie: edges (0,0)-(1,1) and (1,0)-(0,1) cross.
  expect_error("obstacles: [{type: polygon, points: [[0, 0], [1, 1], [1, 0], [0, 1]]}]\n",
               "obstacles[0].points", "not simple");
  // Repeating the first point at the end is a zero-length edge.
  expect_error(
      "obstacles: [{type: polygon, points: [[0, 0], [1, 0], [1, 1], [0, 0]]}]\n",
      "obstacles[0].points[3]", "closer than 1 mm");
  // Collinear points: zero area.
  expect_error("obstacles: [{type: polygon, points: [[0, 0], [1, 0], [2, 0]]}]\n",
               "obstacles[0].points", "not simple");
}

TEST(ScenarioErrors, ZeroLengthWallSegment) {
  expect_error("obstacles: [{type: wall, points: [[0, 1], [1, 1], [1, 1]]}]\n",
               "obstacles[0].points[2]", "closer than 1 mm");
}

TEST(ScenarioErrors, TooFewSides) {
  expect_error("obstacles: [{type: regular_polygon, center: [0, 0], radius: 0.5, sides: 2}]\n",
               "obstacles[0].sides", "must be in [3, 1000], got 2");
}

TEST(ScenarioErrors, StartInsideObstacle) {
  expect_error("start: {x: 0, y: 0, heading_deg: 90}\n", "start", "inside or touching obstacles[0]");
}

TEST(ScenarioErrors, StartFootprintTouchingObstacle) {
  // Hexagon (rotation 0): flat south side at y = -0.5*cos(30 deg) = -0.4330 m.
  // The robot centre at y = -0.50 is outside the hexagon, but its front
  // (0.075 m ahead) reaches y = -0.425: the footprint overlaps.
  expect_error("start: {x: 0, y: -0.50, heading_deg: 90}\n", "start",
               "inside or touching obstacles[0]");
  // A little further back it is clear.
  EXPECT_NO_THROW(load("start: {x: 0, y: -0.52, heading_deg: 90}\n"));
  // Sideways: a robot facing east whose side (0.06 m) reaches a wall at y = 0.05.
  expect_error(
      "obstacles: [{type: wall, points: [[-1, 0.05], [1, 0.05]]}]\n"
      "start: {x: 0, y: 0, heading_deg: 0}\n",
      "start", "inside or touching obstacles[0]");
}

TEST(ScenarioErrors, TargetInsideObstacle) {
  expect_error("target: {x: 0.1, y: 0.1, radius: 0.3}\n", "target", "inside obstacles[0]");
  expect_error("obstacles: [{type: circle, center: [0, 1.5], radius: 0.2}]\n", "target",
               "inside obstacles[0]");
}

TEST(ScenarioErrors, StartOrTargetOutsideArena) {
  expect_error("arena: {min: [-1, -1], max: [1, 2]}\n", "start", "outside the arena");
  expect_error("arena: {min: [-1, -1.35], max: [1, 2]}\n", "start", "arena boundary");
  expect_error("arena: {min: [-1, -2], max: [1, 1]}\n", "target", "outside the arena");
  expect_error("arena: {min: [1, -2], max: [-1, 2]}\n", "arena.max", "greater than arena.min");
}

TEST(ScenarioErrors, ServoCurveNotMonotone) {
  expect_error("servos: {left: {curve: [[1300, -5], [1500, 0], [1600, 3], [1700, 2]]}}\n",
               "servos.left.curve[3]", "not monotone");
  expect_error("servos: {right: {curve: [[1300, 5], [1500, 5]]}}\n", "servos.right.curve",
               "flat");
  expect_error("servos: {left: {curve: [[1500, 0]]}}\n", "servos.left.curve",
               "at least 2 points");
}

TEST(ScenarioErrors, ServoCurveUnsorted) {
  expect_error("servos: {left: {curve: [[1300, -5], [1700, 5], [1500, 0]]}}\n",
               "servos.left.curve[2]", "strictly increasing");
  expect_error("servos: {left: {curve: [[1500, 0], [1500, 1]]}}\n", "servos.left.curve[1]",
               "strictly increasing");
  expect_error("servos: {left: {curve: [[1300, -5], [1500]]}}\n", "servos.left.curve[1]",
               "expected a pair");
}

TEST(ScenarioErrors, ServoPulseRange) {
  expect_error("servos: {left: {min_pulse_us: 1600}}\n", "servos.left.min_pulse_us",
               "must be in [500, 1500]");
  expect_error("servos: {right: {time_constant_s: -0.1}}\n", "servos.right.time_constant_s",
               "must be in [0, 100] s");
}

TEST(ScenarioErrors, PhysicsStepVersusControlPeriod) {
  expect_error("sim: {physics_dt: 0.08, control_period: 0.05}\n", "sim.physics_dt",
               "must be <= control_period");
  expect_error("sim: {physics_dt: 0.003, control_period: 0.1}\n", "sim.control_period",
               "whole multiple of physics_dt");
  EXPECT_NO_THROW(load("sim: {physics_dt: 0.001, control_period: 0.1}\n"));
  EXPECT_NO_THROW(load("sim: {physics_dt: 0.1, control_period: 0.1}\n"));
  expect_error("sim: {physics_dt: 0}\n", "sim.physics_dt", "must be in (0, 0.1] s, got 0");
  expect_error("sim: {duration: -5}\n", "sim.duration", "must be in (0, 1000000] s, got -5");
  expect_error("sim: {command_timeout_s: 0}\n", "sim.command_timeout_s", "must be > 0 s");
}

TEST(ScenarioErrors, SonarSection) {
  expect_error("sensors: {sonar: {mounts: [{x: 0, y: 0, yaw_deg: 0}]}}\n",
               "sensors.sonar.mounts", "exactly 6");
  expect_error("sensors: {sonar: {groups: [[0, 1, 2], [3, 4, 6]]}}\n",
               "sensors.sonar.groups[1][2]", "must be in [0, 5], got 6");
  expect_error("sensors: {sonar: {groups: [[0, 1, 2], [2, 3, 4, 5]]}}\n",
               "sensors.sonar.groups[1][0]", "two groups");
  expect_error("sensors: {sonar: {groups: [[0, 1, 2], [3, 4]]}}\n", "sensors.sonar.groups",
               "U6) is in no firing group");
  expect_error("sensors: {sonar: {rays: 0}}\n", "sensors.sonar.rays", "must be in [1, 1000]");
  expect_error("sensors: {sonar: {max_echo_us: 30000}}\n", "sensors.sonar.max_echo_us",
               "must be in (0, 30000) us");
  expect_error("sensors: {sonar: {min_echo_us: 26000}}\n", "sensors.sonar.max_echo_us",
               "must be > min_echo_us");
  expect_error("sensors: {sonar: {max_incidence_deg: 95}}\n",
               "sensors.sonar.max_incidence_deg", "must be in (0, 90]");
  expect_error("sensors: {compass: {rate_hz: 0}}\n", "sensors.compass.rate_hz",
               "must be in [1e-06, 1000000] Hz, got 0");
}

TEST(ScenarioErrors, RobotAndController) {
  expect_error("robot: {track: -0.1}\n", "robot.track", "must be in [0.002, 0.131] m");
  expect_error("robot: {encoder_ticks_per_rev: 0}\n", "robot.encoder_ticks_per_rev",
               "must be in [1, 100000], got 0");
  expect_error("robot: {axle_offset: 0.2}\n", "robot.axle_offset", "within the body");
  expect_error("controller: {d: 0}\n", "controller.d", "must be in [0.001, 2] m, got 0");
  expect_error("controller: {kp1: -1}\n", "controller.kp1", "must be in [0, 100], got -1");
}

TEST(ScenarioErrors, MessageNamesTheLine) {
  try {
    load("name: x\nobstacles:\n  - {type: circle, center: [0, 0], radius: -2}\n");
    FAIL() << "expected ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.line(), 3) << e.what();
    EXPECT_NE(std::string(e.what()).find("(line 3"), std::string::npos) << e.what();
  }
}

TEST(ScenarioValidate, CodeBuiltScenariosAreCheckedToo) {
  Scenario s = default_scenario();
  EXPECT_NO_THROW(validate_scenario(s));
  s.source = "mine";
  s.obstacles[0].radius = std::numeric_limits<double>::quiet_NaN();
  try {
    validate_scenario(s);
    FAIL() << "expected ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.key(), "obstacles[0].radius");
    EXPECT_EQ(std::string(e.what()).rfind("mine: obstacles[0].radius: ", 0), 0u) << e.what();
  }
  s = default_scenario();
  s.sonar.mounts.pop_back();
  EXPECT_THROW(validate_scenario(s), ScenarioError);
}

// ---------------------------------------------------------------- robustness
TEST(ScenarioErrors, BinaryAndNonUtf8TextIsRefusedWithThePosition) {
  expect_error(std::string("name: x\0y\n", 10), "", "NUL");
  expect_error("name: x\n\x01\n", "", "control byte 0x01");
  expect_error("name: \"\xff\xfe\"\n", "", "not UTF-8");
  expect_error("name: \"\xc3\"\n", "", "not UTF-8");       // truncated sequence
  expect_error("name: \"\xed\xa0\x80\"\n", "", "not UTF-8");  // a surrogate
  // UTF-8 text is fine (in comments; a name is a plain label).
  EXPECT_EQ(load("# h\xc3\xa9xagone \xe2\x80\x93 30\xc2\xb0\nname: x\n").name, "x");
  try {
    load("name: x\nsim:\n  seed: \x7f\n");
    FAIL() << "expected ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.line(), 3) << e.what();
    EXPECT_EQ(e.column(), 9) << e.what();
  }
}

TEST(ScenarioErrors, InputsThatHangOrConfuseYamlCppAreClearErrors) {
  // yaml-cpp 0.7's LoadAll loops forever (allocating) on these.
  expect_error(",\n", "", "parser cannot continue");
  expect_error("# c\n, y]\nobstacles:\n  - type: wall \"\n", "", "parser cannot continue");
  expect_error(std::string(5000, '['), "", "nested too deeply");
  expect_error("name: a\n---\nname: b\n", "", "more than one YAML document");
}

TEST(ScenarioErrors, NameIsALabel) {
  expect_error("name: \"a\\tb\"\n", "name", "contains a character other than");
  expect_error("name: \"a\\nb\"\n", "name", "contains a character other than");
  expect_error("name: \"h\xc3\xa9xagone\"\n", "name", "contains a character other than");
  expect_error("name: \"\"\n", "name", "is empty");
  expect_error("name: " + std::string(65, 'a') + "\n", "name", "is too long");
  EXPECT_EQ(load("name: " + std::string(64, 'a') + "\n").name, std::string(64, 'a'));
  EXPECT_EQ(load("name: A-z_0.9\n").name, "A-z_0.9");
}

TEST(ScenarioErrors, MagnitudesTheWorldCannotModel) {
  expect_error("start: {x: 1e300}\n", "start.x", "must be in [-1000, 1000] m, got 1e+300");
  expect_error("obstacles: [{type: circle, center: [1e7, 0], radius: 1}]\n",
               "obstacles[0].center[0]", "must be in [-1000, 1000] m");
  expect_error("obstacles: [{type: circle, center: [0, 5], radius: 1e-9}]\n",
               "obstacles[0].radius", "must be in [0.001, 1000] m");
  expect_error("obstacles: [{type: regular_polygon, center: [0, 5], radius: 0.1, sides: 1000}]\n",
               "obstacles[0].radius", "shorter than 1 mm");
  expect_error("obstacles: [{type: wall, points: [[0, 5], [2e6, 5]]}]\n",
               "obstacles[0].points[1][0]", "must be in [-1000, 1000] m");
  expect_error("arena: {min: [-1e30, -1e30], max: [1e30, 1e30]}\n", "arena.min[0]",
               "must be in [-1000, 1000] m");
  expect_error("robot: {length: 1e-300, width: 1e-300, axle_offset: 0}\n", "robot.length",
               "must be in [0.01, 10] m");
  expect_error("robot: {mass: 1e300}\n", "robot.mass", "must be in [0.001, 10000] kg");
  expect_error("sensors: {sonar: {mounts: [{x: 1e300}, {}, {}, {}, {}, {}]}}\n",
               "sensors.sonar.mounts[0].x", "must be in [-10, 10] m");
  expect_error("sensors: {sonar: {us_per_cm: 1e-300}}\n", "sensors.sonar.us_per_cm",
               "must be in [1, 1000]");
  expect_error("sensors: {sonar: {ping_interval_s: 1e-300}}\n", "sensors.sonar.ping_interval_s",
               "must be in [0.001, 1000000] s");
  expect_error("sensors: {compass: {rate_hz: 1e-300}}\n", "sensors.compass.rate_hz",
               "must be in [1e-06, 1000000] Hz");
  expect_error("sim: {physics_dt: 1, control_period: 10}\n", "sim.physics_dt",
               "must be in (0, 0.1] s");
  expect_error("sim: {command_timeout_s: 1e300}\n", "sim.command_timeout_s",
               "must be in [-3600, 3600] s");
  expect_error("controller: {sensor_timeout_s: 1e300}\n", "controller.sensor_timeout_s",
               "must be in (0, 3600] s");
}

TEST(ScenarioFile, EmptyDirectoryHugeAndMissingFilesAreErrors) {
  char tmpl[] = "/tmp/echorig-scenario-test-XXXXXX";
  ASSERT_NE(mkdtemp(tmpl), nullptr);
  const std::string dir = tmpl;
  auto expect_file_error = [](const std::string& path, const std::string& fragment) {
    try {
      load_scenario_file(path);
      ADD_FAILURE() << "expected a ScenarioError for " << path;
    } catch (const ScenarioError& e) {
      EXPECT_EQ(e.file(), path);
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  std::ofstream(dir + "/empty.yaml").close();
  std::ofstream(dir + "/blank.yaml") << "\n  \n\t\n";
  expect_file_error(dir + "/empty.yaml", "the file is empty");
  expect_file_error(dir + "/blank.yaml", "the file is empty");
  expect_file_error(dir, "is a directory");
  expect_file_error(dir + "/missing.yaml", "cannot open the file");
  {
    std::ofstream big(dir + "/big.yaml");
    const std::string line = "# " + std::string(1021, 'x') + "\n";
    for (int i = 0; i < 16 * 1024 + 1; ++i) big << line;
  }
  expect_file_error(dir + "/big.yaml", "file too large");
  if (FILE* z = std::fopen("/dev/zero", "rb")) {  // a device without end
    std::fclose(z);
    expect_file_error("/dev/zero", "not a regular file");
  }
  // A FIFO without a writer: refused at once, not waited on for ever (the
  // loader would block in open()).
  ASSERT_EQ(::mkfifo((dir + "/pipe.yaml").c_str(), 0600), 0);
  expect_file_error(dir + "/pipe.yaml", "not a regular file");
  // A file with only comments is deliberate: the built-in default, named
  // after the file.
  std::ofstream(dir + "/comments.yaml") << "# defaults only\n";
  Scenario named = default_scenario();
  named.name = "comments";
  EXPECT_TRUE(scenarios_equal(load_scenario_file(dir + "/comments.yaml"), named));
  std::system(("rm -rf '" + dir + "'").c_str());
}
