// End-to-end tests of the controller beyond the paper's one hexagon in open
// space: `echorig run` (the sim, the native controller and the logger as
// separate processes over LCM) on the scene files of scenarios/ - the paper
// hexagon, a circle and an octagon each inside a room whose walls stand
// 1.3-2 m from the obstacle, two obstacles one after another, a target east
// of the start, and a wide rotated box with the point goal. Each must reach
// its target without a collision and keep the wall-distance band of the
// paper's experiment (Step 3 mean within 2 cm of d, minimum at least 4 cm).
// Each test has its own LCM port (17870-17879) and its own temporary folder.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

#include "run_test_util.hpp"

namespace {

using namespace run_test;

struct Scene {
  const char* file;  // in scenarios/
  int port;
  int hits;          // obstacle encounters (Eq. 6) the run must show, at least
};

void PrintTo(const Scene& c, std::ostream* os) { *os << c.file; }

nlohmann::json run_scene(const Scene& c, const std::string& dir) {
  const std::string out = dir + "/out";
  const Result r = run_echorig(
      {"run", kScenarios + "/" + c.file, "--out", out, "--lcm-url", url_for(c.port)},
      dir + "/echorig.log");
  EXPECT_EQ(r.code, 0) << r.output;
  if (!exists(out + "/summary.json")) {
    ADD_FAILURE() << "no summary.json\n" << r.output;
    return {};
  }
  auto s = nlohmann::json::parse(slurp(out + "/summary.json"));
  s["echorig_output"] = r.output;
  return s;
}

// Reached, no collision, the band; returns the summary for further checks.
void expect_success_in_band(const nlohmann::json& s, const Scene& c) {
  ASSERT_FALSE(s.is_null());
  const std::string out = s["echorig_output"].get<std::string>();
  EXPECT_TRUE(s["reached_target_area"].get<bool>()) << out;
  EXPECT_EQ(s["collisions"].get<double>(), 0) << out;
  EXPECT_TRUE(s["success"].get<bool>()) << out;
  EXPECT_GE(s["hit_count"].get<double>(), c.hits) << out;
  const double d = s["d"].get<double>();
  const auto& w = s["wall_distance_m"];
  ASSERT_GT(w["samples"].get<double>(), 10) << out;
  EXPECT_NEAR(w["mean"].get<double>(), d, 0.02) << out;
  EXPECT_GE(w["min"].get<double>(), 0.04) << out;
}

class RunScene : public ::testing::TestWithParam<Scene> {};

TEST_P(RunScene, ReachesTheTargetWithoutCollisionWithinTheWallBand) {
  ScopedDir dir;
  const Scene c = GetParam();
  expect_success_in_band(run_scene(c, dir.path), c);
}

INSTANTIATE_TEST_SUITE_P(
    Scenes, RunScene,
    ::testing::Values(Scene{"room-hexagon.yaml", 17870, 1}, Scene{"room-circle.yaml", 17871, 1},
                      Scene{"room-octagon.yaml", 17872, 1},
                      // both obstacles are met and gone round
                      Scene{"two-obstacles.yaml", 17873, 2}),
    [](const ::testing::TestParamInfo<Scene>& i) {
      std::string n = i.param.file;
      n = n.substr(0, n.find('.'));
      for (auto& ch : n)
        if (ch == '-') ch = '_';
      return n;
    });

TEST(RunSceneEast, ATargetEastOfTheStartIsReachedPastTheFarSide) {
  ScopedDir dir;
  const Scene c{"target-east.yaml", 17874, 1};
  const nlohmann::json s = run_scene(c, dir.path);
  expect_success_in_band(s, c);
  if (s.is_null()) return;
  // H west of the hexagon (centre 0, 0), L on its far (east) half.
  EXPECT_LT(s["hit_point"][0].get<double>(), 0.0);
  EXPECT_GT(s["leave_point"][0].get<double>(), 0.0);
}

TEST(RunScenePoint, AWideRotatedBoxIsPassedAndTheRobotStopsWithin5cmOfThePoint) {
  ScopedDir dir;
  const Scene c{"box-point.yaml", 17875, 1};
  const nlohmann::json s = run_scene(c, dir.path);
  expect_success_in_band(s, c);
  if (s.is_null()) return;
  // The file runs on to sim.duration: where the robot is at the end is
  // where the controller stopped it by itself.
  EXPECT_EQ(s["finish_reason"].get<std::string>(), "duration");
  const double ex = s["final_position"][0].get<double>() - 0.3;
  const double ey = s["final_position"][1].get<double>() - 1.2;
  EXPECT_LE(std::hypot(ex, ey), 0.05) << s["echorig_output"].get<std::string>();
}

}  // namespace
