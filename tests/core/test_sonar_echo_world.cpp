// The echo model inside the World and the closed loop: cross-talk between
// sensors fired together, a vertex facing the robot in Step 1, and the
// paper scenario with either model.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "echorig/control/core_io.hpp"
#include "echorig/control/wallfollow.h"
#include "echorig/geometry.hpp"
#include "echorig/sonar_echo.hpp"
#include "echorig/world.hpp"

using namespace echorig;

namespace {

struct LoopResult {
  bool collided = false;
  bool reached = false;
  int64_t ticks = 0;
  double step1_end_clearance = -1.0;  // robot <-> obstacle when Step 1 ended (m)
  double step1_end_front_range = -1.0;  // min(U1, U2) reading then (m)
  double first_front_range = -1.0;  // min(U1, U2) at the first Step-1 echo of either (m)
};

LoopResult run_loop(const Scenario& sc, double max_s) {
  World w(sc);
  const wf_params_t p = to_core_params(w.scenario());
  wf_state_t s;
  wf_init(&s, &p);
  LoopResult r;
  uint8_t last_step = WF_STEP_TO_TARGET;
  while (w.time_s() < max_s && !w.target_reached()) {
    const SensorFrame f = w.sense();
    const wf_input_t in = to_core_input(f);
    wf_output_t out;
    wf_step(&s, &p, &in, &out);
    const bool front_echo = f.sonar[0].echo || f.sonar[1].echo;
    if (last_step == WF_STEP_TO_TARGET && front_echo && r.first_front_range < 0) {
      const double u1 = f.sonar[0].echo ? f.sonar[0].range_m : 1e9;
      const double u2 = f.sonar[1].echo ? f.sonar[1].range_m : 1e9;
      r.first_front_range = std::min(u1, u2);
    }
    if (last_step == WF_STEP_TO_TARGET && out.step != WF_STEP_TO_TARGET && r.step1_end_clearance < 0) {
      r.step1_end_clearance = w.obstacle_distance();
      const double u1 = f.sonar[0].echo ? f.sonar[0].range_m : 1e9;
      const double u2 = f.sonar[1].echo ? f.sonar[1].range_m : 1e9;
      r.step1_end_front_range = std::min(u1, u2);
    }
    last_step = out.step;
    w.set_command({out.left_pulse_us, out.right_pulse_us});
    w.advance_control_period();
    for (const SimEvent& e : w.take_events())
      if (e.type == SimEventType::Collision) r.collided = true;
    ++r.ticks;
  }
  r.reached = w.target_reached();
  return r;
}

// The paper scenario with a convex obstacle whose vertex faces the start.
Scenario vertex_first(int sides, SonarModel model) {
  Scenario s = default_scenario();
  s.obstacles[0].sides = sides;
  s.obstacles[0].rotation_deg = -90.0;  // vertex 0 points south, at the robot
  s.sonar.model = model;
  s.controller.scan_deg = 0.0;  // the paper's straight Step 1: what the beams see head-on
  return s;
}

}  // namespace

TEST(SonarEchoWorld, AllSixAtOnceHearEachOtherNextToAWallGroupsDoNot) {
  // Robot at the origin heading east, a wall on its right 15 deg from
  // parallel, closing in toward the front: U5 (rear right) is 0.3 m from it.
  Scenario s = default_scenario();
  s.obstacles.clear();
  s.start = {0.0, 0.0, 0.0};
  s.target.center = {50.0, 50.0};
  s.sonar.model = SonarModel::Echo;
  s.sonar.noise_frac = 0.0;
  fill_defaults(s);
  const SonarMount u5 = s.sonar.mounts[4];
  const double psi = deg2rad(15.0);
  const Vec2 n{-std::sin(psi), std::cos(psi)}, d{std::cos(psi), std::sin(psi)};
  const Vec2 p0 = Vec2{u5.x, u5.y} - 0.3 * n;
  Obstacle wall;
  wall.type = ObstacleType::Wall;
  wall.points = {p0 - 3.0 * d, p0 + 3.0 * d};
  s.obstacles.push_back(wall);

  s.sonar.groups = {{0, 1, 2, 3, 4, 5}};  // all six at once
  const SensorFrame all = World(s).sense();
  s.sonar.groups = sonar_crosstalk_free_groups();
  const SensorFrame grouped = World(s).sense();  // ping 0 fires U1 and U5
  ASSERT_TRUE(grouped.sonar[4].echo);
  ASSERT_TRUE(all.sonar[4].echo);
  EXPECT_NEAR(grouped.sonar[4].range_m, 0.3, 1e-3);  // its own echo
  // U3's ping through the wall (hand-computed in test_sonar_echo): 0.2916.
  EXPECT_NEAR(all.sonar[4].range_m, 0.2916, 1e-3);
  EXPECT_LT(all.sonar[4].range_m, grouped.sonar[4].range_m - 0.005);
}

TEST(SonarEchoWorld, RaysMissAVertexAheadTheEchoModelStopsInTime) {
  for (int sides : {3, 4}) {
    const LoopResult rays = run_loop(vertex_first(sides, SonarModel::Rays), 120.0);
    EXPECT_TRUE(rays.collided) << sides << " sides: the ray model hears the vertex";
    EXPECT_LT(rays.step1_end_clearance, 0.0) << sides << " sides: rays left Step 1";

    // The start 0.7 m farther south than the paper's: the sensors then begin
    // 1.43 m from the vertex, beyond where it can be heard.
    Scenario far = vertex_first(sides, SonarModel::Echo);
    far.start.y = -2.0;
    const LoopResult echo = run_loop(far, 150.0);
    EXPECT_FALSE(echo.collided) << sides << " sides";
    ASSERT_GT(echo.step1_end_clearance, 0.0) << sides << " sides: Step 1 never ended";
    // The vertex is first heard where its diffraction echo reaches the
    // threshold: edge_range_m (1 m) on axis, times sqrt(D(a)) for U1/U2's
    // 3 cm offset (a = 1.7 deg: D = 0.997), within the 1 % noise - far
    // beyond safe_D, with 75 cm of Step 1 (23 s at 3.3 cm/s) left to stop.
    EXPECT_GT(echo.first_front_range, 0.95) << sides << " sides";
    EXPECT_LT(echo.first_front_range, 1.02) << sides << " sides";
    // Step 1 ends when U1 or U2 reads below safe_D = 0.25 m; the vertex was
    // then that far from the sensors, with room to turn.
    EXPECT_LT(echo.step1_end_front_range, 0.25) << sides << " sides";
    EXPECT_GT(echo.step1_end_front_range, 0.15) << sides << " sides";
    std::printf("vertex-first, %d sides: first heard by U1/U2 at %.3f m; Step 1 ended with "
                "U1/U2 at %.3f m, body %.3f m from the vertex; collided %d, reached %d\n",
                sides, echo.first_front_range, echo.step1_end_front_range,
                echo.step1_end_clearance, echo.collided, echo.reached);
  }
}

TEST(SonarEchoWorld, PaperScenarioReachesTheTargetWithEitherModel) {
  for (SonarModel m : {SonarModel::Rays, SonarModel::Echo}) {
    Scenario s = default_scenario();
    s.sonar.model = m;
    const LoopResult r = run_loop(s, 300.0);
    EXPECT_TRUE(r.reached) << (m == SonarModel::Echo ? "echo" : "rays");
    EXPECT_FALSE(r.collided) << (m == SonarModel::Echo ? "echo" : "rays");
    std::printf("paper scenario, %s model: reached %d in %lld ticks, collided %d\n",
                m == SonarModel::Echo ? "echo" : "rays", r.reached,
                static_cast<long long>(r.ticks), r.collided);
  }
}
