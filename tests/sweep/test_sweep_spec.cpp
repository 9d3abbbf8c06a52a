// Sweep specs: validation errors name the file, the key and the line; cases
// are deterministic; generated layouts always pass the scenario loader and
// keep start and target clear of every obstacle.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "echorig/geometry.hpp"
#include "echorig/scenario_io.hpp"
#include "echorig/sweep/generator.hpp"
#include "echorig/sweep/results.hpp"
#include "echorig/sweep/spec.hpp"

using namespace echorig;
using namespace echorig::sweep;

namespace {

// The error a spec text gives (empty if it loads).
std::string error_of(const std::string& text) {
  try {
    SweepSpec::parse(text, "spec.yaml");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

const char* kFamily =
    "name: fam\nseed: 7\nseeds: {first: 1, count: 60}\nfamilies:\n"
    "  - name: open\n    generate: {obstacles: [1, 3], radius: [0.2, 0.7]}\n"
    "  - name: room\n    generate: {obstacles: [1, 3], radius: [0.2, 0.7], room: {margin: [0.4, 1.0]}}\n";

}  // namespace

TEST(SweepSpec, UnknownTopLevelKeyNamesKeyAndLine) {
  const std::string e = error_of("name: x\nseeds: [1]\ngird: {a: [1]}\n");
  EXPECT_NE(e.find("spec.yaml: gird: unknown key"), std::string::npos) << e;
  EXPECT_NE(e.find("line 3"), std::string::npos) << e;
}

TEST(SweepSpec, GridValueTheLoaderRefusesIsReportedAtItsPlace) {
  const std::string e = error_of("name: x\ngrid:\n  controller.v2_limit: [0.25, -1]\n");
  EXPECT_NE(e.find("spec.yaml: grid.controller.v2_limit[1]:"), std::string::npos) << e;
  EXPECT_NE(e.find("controller.v2_limit"), std::string::npos) << e;
  EXPECT_NE(e.find("line 3"), std::string::npos) << e;
}

TEST(SweepSpec, UnknownScenarioKeyIsRefusedByTheLoader) {
  const std::string e = error_of("name: x\nset:\n  controller.v2_limt: 0.3\n");
  EXPECT_NE(e.find("v2_limt"), std::string::npos) << e;
  EXPECT_NE(e.find("spec.yaml"), std::string::npos) << e;
}

TEST(SweepSpec, OddYamlIsAnErrorNotACrash) {
  for (const char* text : {"? [1, 2]\n: 3\n", "grid:\n  ? [a]\n  : [1]\n", "set: 5\n", "seeds: abc\n",
                           "families: [1]\n", "random: {controller.d: {choice: []}}\n",
                           "name: [x]\n", "criteria: {leave_y_above: [1]}\n", "grid: {controller.d: 0.1}\n",
                           "seed: -x\n", "families: [{generate: {obstacles: [3, 1]}}]\n",
                           "families: [{generate: {room: {probability: 2}}}]\n", "\t: :\n"}) {
    const std::string e = error_of(text);
    EXPECT_NE(e.find("spec.yaml"), std::string::npos) << text << " -> " << e;
  }
  EXPECT_THROW(SweepSpec::load("/dev/zero"), ScenarioError);
  EXPECT_THROW(SweepSpec::load("/"), ScenarioError);
}

TEST(SweepSpec, BadSeedsRangeAndShapes) {
  EXPECT_NE(error_of("seeds: {first: 1}\n").find("seeds: needs count"), std::string::npos);
  EXPECT_NE(error_of("seeds: {count: 0}\n").find("seeds.count"), std::string::npos);
  EXPECT_NE(error_of("random: {sensors.sonar.noise_frac: [0.5, 0.1]}\n").find("min is greater"),
            std::string::npos);
  EXPECT_NE(error_of("families: [{generate: {shapes: [star]}}]\n").find("families[0].generate.shapes[0]"),
            std::string::npos);
  EXPECT_NE(error_of("name: a b\n").find("name:"), std::string::npos);
  EXPECT_NE(error_of("base: /nonexistent/x.yaml\n").find("base:"), std::string::npos);
  EXPECT_NE(error_of("[1, 2]\n").find("map"), std::string::npos);
  EXPECT_NE(error_of("grid:\n  obstacles[3].radius: [0.3]\n").find("does not exist"),
            std::string::npos);
  EXPECT_NE(error_of("criteria: {wall_mean_within: -0.01}\n").find("criteria.wall_mean_within"),
            std::string::npos);
}

// The built-in base (and a file that leaves `obstacles` at its default)
// holds the paper's hexagon: obstacles[0] is there to vary, as the README's
// key list says, and every other key of it keeps its default.
TEST(SweepSpec, KeyIntoADefaultListOfTheBaseStartsFromThatList) {
  const SweepSpec s = SweepSpec::parse(
      "name: r\ngrid:\n  obstacles[0].rotation_deg: [0, 30]\n", "r.yaml");
  ASSERT_EQ(s.size(), 2);
  const Scenario dflt = default_scenario();
  const Case c = s.make_case(1);
  ASSERT_EQ(c.scenario.obstacles.size(), 1u);
  EXPECT_EQ(c.scenario.obstacles[0].type, dflt.obstacles[0].type);
  EXPECT_DOUBLE_EQ(c.scenario.obstacles[0].radius, dflt.obstacles[0].radius);
  EXPECT_EQ(c.scenario.obstacles[0].sides, dflt.obstacles[0].sides);
  EXPECT_DOUBLE_EQ(c.scenario.obstacles[0].rotation_deg, 30.0);
  EXPECT_TRUE(scenarios_equal(load_scenario_string(c.yaml, "x.yaml"), c.scenario));
  // Still only the indices the default list has.
  EXPECT_NE(error_of("grid:\n  obstacles[1].radius: [0.3]\n").find("does not exist"),
            std::string::npos);
}

TEST(SweepSpec, CountsAndDecomposesCases) {
  const SweepSpec s = SweepSpec::parse(
      "name: g\nseeds: [5, 6, 7]\ngrid:\n  controller.v2_limit: [0.2, 0.25]\n"
      "  controller.d: [0.1, 0.12]\nrandom:\n  sensors.sonar.noise_frac: [0.0, 0.02]\n",
      "g.yaml");
  ASSERT_EQ(s.size(), 12);
  EXPECT_EQ(s.varied_keys(), (std::vector<std::string>{"controller.v2_limit", "controller.d",
                                                       "sensors.sonar.noise_frac"}));
  const Case c = s.make_case(10);  // grid index 3 (0.25, 0.12), seed index 1
  EXPECT_EQ(c.seed, 6u);
  EXPECT_EQ(c.varied[0].second, "0.25");
  EXPECT_EQ(c.varied[1].second, "0.12");
  EXPECT_DOUBLE_EQ(c.scenario.controller.v2_limit, 0.25);
  EXPECT_DOUBLE_EQ(c.scenario.controller.d, 0.12);
  EXPECT_EQ(c.scenario.sim.seed, 6u);
  const double nf = c.scenario.sonar.noise_frac;
  EXPECT_GE(nf, 0.0);
  EXPECT_LE(nf, 0.02);
  EXPECT_EQ(c.scenario.name, "g-00010");
  // The case file alone gives the same scenario.
  EXPECT_TRUE(scenarios_equal(load_scenario_string(c.yaml, "x.yaml"), c.scenario));
}

TEST(SweepSpec, RandomChoiceDrawsOnlyListedValuesAndChecksEach) {
  const SweepSpec s = SweepSpec::parse(
      "name: c\nseeds: {count: 40}\nrandom:\n  sim.control_period: {choice: [0.05, 0.1, 0.2]}\n", "c.yaml");
  std::set<double> seen;
  for (int64_t i = 0; i < s.size(); ++i) seen.insert(s.make_case(i).scenario.sim.control_period);
  EXPECT_EQ(seen, (std::set<double>{0.05, 0.1, 0.2}));
  const std::string e = error_of("random:\n  sim.control_period: {choice: [0.1, 0.0123]}\n");
  EXPECT_NE(e.find("random.sim.control_period"), std::string::npos) << e;
}

TEST(SweepSpec, CasesAreAPureFunctionOfSpecAndIndex) {
  const SweepSpec a = SweepSpec::parse(kFamily, "f.yaml");
  const SweepSpec b = SweepSpec::parse(kFamily, "f.yaml");
  for (int64_t i : {0, 17, 59, 60, 119}) {
    EXPECT_EQ(a.make_case(i).yaml, b.make_case(i).yaml) << i;
    EXPECT_EQ(a.make_case(i).yaml, a.make_case(i).yaml) << i;
  }
  EXPECT_NE(a.make_case(1).yaml, a.make_case(2).yaml);
  EXPECT_EQ(a.digest(), b.digest());
  const SweepSpec c = SweepSpec::parse(std::string(kFamily) + "# another seed\n", "f.yaml");
  EXPECT_NE(a.digest(), c.digest());
}

TEST(SweepGenerator, EveryCaseValidStartAndTargetClear) {
  const SweepSpec s = SweepSpec::parse(kFamily, "f.yaml");
  int rooms = 0, polygons = 0, circles = 0;
  for (int64_t i = 0; i < s.size(); ++i) {
    const Case c = s.make_case(i);
    const Scenario& sc = c.scenario;
    EXPECT_NO_THROW(validate_scenario(sc));
    EXPECT_NO_THROW(load_scenario_string(c.yaml, "case.yaml"));
    ASSERT_GE(sc.obstacles.size(), 1u);
    ASSERT_LE(sc.obstacles.size(), 3u);
    const Vec2 start{sc.start.x, sc.start.y};
    for (const Obstacle& o : sc.obstacles) {
      EXPECT_FALSE(point_inside_obstacle(start, o)) << i;
      EXPECT_FALSE(point_inside_obstacle(sc.target.center, o)) << i;
      EXPECT_GT(distance_to_obstacle(sc.target.center, o), sc.target.radius) << i;
      EXPECT_GT(robot_distance_to_obstacle(sc.start.x, sc.start.y, deg2rad(sc.start.heading_deg),
                                           sc.robot, o), 0.25) << i;
      if (o.type == ObstacleType::Polygon) {
        ++polygons;
        EXPECT_TRUE(polygon_is_convex(o.points)) << i;
      } else {
        ++circles;
        EXPECT_GE(o.radius, 0.2);
        EXPECT_LE(o.radius, 0.7);
      }
    }
    // The heading points at the target; the compass bearing matches it.
    const double bearing = std::atan2(sc.target.center.y - sc.start.y, sc.target.center.x - sc.start.x);
    EXPECT_NEAR(std::remainder(deg2rad(sc.start.heading_deg) - bearing, 2 * kPi), 0.0, 1e-3) << i;
    EXPECT_NEAR(std::remainder(deg2rad(90.0 - sc.controller.target_heading_deg) - bearing, 2 * kPi),
                0.0, 1e-3) << i;
    if (sc.arena.enabled) ++rooms;
    EXPECT_EQ(sc.arena.enabled, c.family == "room") << i;
  }
  EXPECT_EQ(rooms, 60);
  EXPECT_GT(polygons, 20);
  EXPECT_GT(circles, 20);
}

TEST(SweepGenerator, ConvexPolygonIsConvexForEveryVertexCount) {
  Rng rng(3);
  for (int n = 3; n <= 12; ++n)
    for (int k = 0; k < 50; ++k) {
      const auto pts = convex_polygon({0.3, -0.2}, 0.5, 0.6 + 0.4 * rng.uniform(), n, 360 * rng.uniform(), rng);
      ASSERT_EQ(pts.size(), static_cast<size_t>(n));
      EXPECT_TRUE(polygon_is_convex(pts));
      EXPECT_TRUE(polygon_is_simple(pts));
    }
}

TEST(SweepResults, WilsonIntervalKnownValues) {
  // 8 of 10: [0.4902, 0.9433] (Wilson 1927, z = 1.96).
  const Interval a = wilson95(8, 10);
  EXPECT_NEAR(a.lo, 0.4902, 1e-4);
  EXPECT_NEAR(a.hi, 0.9433, 1e-4);
  const Interval b = wilson95(0, 50);
  EXPECT_DOUBLE_EQ(b.lo, 0.0);
  EXPECT_NEAR(b.hi, 0.0713, 1e-4);
  const Interval c = wilson95(0, 0);
  EXPECT_EQ(c.lo, 0.0);
  EXPECT_EQ(c.hi, 1.0);
}

TEST(SweepResults, CsvRoundTripWithQuotes) {
  Table t;
  t.header = {"index", "case", "x"};
  t.rows = {{"0", "a", "1,2"}, {"1", "b", "say \"hi\""}};
  const std::string path = ::testing::TempDir() + "/sweep_rt.csv";
  {
    std::ofstream f(path);
    write_csv(f, t);
  }
  const Table u = read_csv(path);
  EXPECT_EQ(u.header, t.header);
  EXPECT_EQ(u.rows, t.rows);
  std::remove(path.c_str());
}

TEST(SweepSpecsShipped, EveryShippedSpecLoadsAndConvexFamilyCasesAreValid) {
  const std::string dir = std::string(ECHORIG_SOURCE_DIR) + "/scenarios/sweeps/";
  int specs = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".yaml") continue;
    EXPECT_NO_THROW(SweepSpec::load(e.path().string())) << e.path();
    ++specs;
  }
  EXPECT_GE(specs, 9);
  const SweepSpec s = SweepSpec::load(std::string(ECHORIG_SOURCE_DIR) + "/scenarios/sweeps/convex-family.yaml");
  ASSERT_EQ(s.size(), 1000);
  int rooms = 0;
  for (int64_t i = 0; i < s.size(); i += 7) {
    const Case c = s.make_case(i);
    EXPECT_EQ(c.scenario.arena.enabled, i >= 500) << i;
    rooms += c.scenario.arena.enabled ? 1 : 0;
    for (const Obstacle& o : c.scenario.obstacles) {
      EXPECT_FALSE(point_inside_obstacle({c.scenario.start.x, c.scenario.start.y}, o)) << i;
      EXPECT_GT(distance_to_obstacle(c.scenario.target.center, o), c.scenario.target.radius) << i;
    }
  }
  EXPECT_GT(rooms, 60);
}

// The point-goal family, the area-goal family and their echo-model variants
// are the same layouts and seeds (the generator draws with the base's 0.4 m
// target area; the point goal's 5 cm area is set on top), so their rates
// compare case for case.
TEST(SweepSpecsShipped, ConvexFamilyVariantsDrawTheSameLayouts) {
  const std::string dir = std::string(ECHORIG_SOURCE_DIR) + "/scenarios/sweeps/";
  const SweepSpec point = SweepSpec::load(dir + "convex-family.yaml");
  for (const char* other : {"convex-family-area", "convex-family-echo", "convex-family-area-echo",
                            "convex-family-line", "convex-family-line-echo"}) {
    const SweepSpec s = SweepSpec::load(dir + other + ".yaml");
    ASSERT_EQ(s.size(), point.size()) << other;
    for (int64_t i = 0; i < s.size(); i += 97) {
      const Scenario a = point.make_case(i).scenario, b = s.make_case(i).scenario;
      EXPECT_EQ(a.sim.seed, b.sim.seed) << other << " " << i;
      EXPECT_EQ(a.start.x, b.start.x) << other << " " << i;
      EXPECT_EQ(a.target.center.y, b.target.center.y) << other << " " << i;
      ASSERT_EQ(a.obstacles.size(), b.obstacles.size()) << other << " " << i;
      for (size_t k = 0; k < a.obstacles.size(); ++k)
        EXPECT_EQ(a.obstacles[k].center.x, b.obstacles[k].center.x) << other << " " << i;
    }
  }
  const Case c = point.make_case(3);
  EXPECT_EQ(c.scenario.controller.goal, Goal::Point);
  EXPECT_EQ(c.scenario.target.radius, 0.05);
  EXPECT_EQ(SweepSpec::load(dir + "convex-family-area.yaml").make_case(3).scenario.controller.goal,
            Goal::Area);
  EXPECT_EQ(SweepSpec::load(dir + "convex-family-line-echo.yaml").make_case(3).scenario.controller.goal,
            Goal::Line);
  EXPECT_EQ(SweepSpec::load(dir + "convex-family-echo.yaml").make_case(3).scenario.sonar.model,
            SonarModel::Echo);
}
