// bench_core: figures for the README (run: build/.../bench/core/bench_core).
//   BM_PhysicsStep        one World::step() of the default scenario with the
//                         sonar pings disabled (ping interval 1e9 s): servo
//                         lag + kinematics + motion (free flight while the
//                         robot is clear of every obstacle).
//   BM_PhysicsStepInContact  the same with the robot pressed against a wall:
//                         a full b2World::Step with an active contact.
//   BM_SonarScanPlusStep  one physics step plus one full 6-sensor scan
//                         (6 x 7 Box2D ray casts) per iteration; /0 the ray
//                         model, /1 the echo model (all six fired together,
//                         cross-talk on). Subtract BM_PhysicsStep for the
//                         cost of one scan.
//   BM_SonarScan          one 6-sensor scan alone (no physics step) at the
//                         start pose; /0 rays, /1 echo; counter ns_per_scan.
//   BM_RealTimeFactor     the default scenario, fixed straight command, full
//                         control loop (advance_control_period + sense +
//                         state + take_events); counter "rtf" = simulated
//                         seconds per wall second.
#include <benchmark/benchmark.h>

#include <memory>

#include "echorig/geometry.hpp"
#include "echorig/sonar_echo.hpp"
#include "echorig/world.hpp"

using namespace echorig;

static void BM_PhysicsStep(benchmark::State& st) {
  Scenario s = default_scenario();
  s.sonar.ping_interval_s = 1.0e9;
  s.compass.rate_hz = 1.0e-9;
  auto w = std::make_unique<World>(s);
  w->set_command({1520, 1480});
  for (auto _ : st) {
    w->step();
    if (w->utime() > 20000000) {  // keep the robot clear of the hexagon
      st.PauseTiming();
      w = std::make_unique<World>(s);
      w->set_command({1520, 1480});
      st.ResumeTiming();
    }
  }
  st.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(st.iterations()),
                                                  benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PhysicsStep);

// The robot pressed against a wall: every step is a full b2World::Step with
// an active polygon-edge contact (no free flight possible).
static void BM_PhysicsStepInContact(benchmark::State& st) {
  Scenario s = default_scenario();
  s.obstacles.clear();
  Obstacle w;
  w.type = ObstacleType::Wall;
  w.points = {{-1.0, -1.2}, {1.0, -1.2}};  // 2.5 cm ahead of the robot
  s.obstacles.push_back(w);
  s.sonar.ping_interval_s = 1.0e9;
  s.compass.rate_hz = 1.0e-9;
  World world(s);
  world.set_command({1700, 1300});
  for (int i = 0; i < 400; ++i) world.step();  // drive into it
  for (auto _ : st) world.step();
  if (!world.state().in_contact) st.SkipWithError("robot not in contact");
  st.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(st.iterations()),
                                                  benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PhysicsStepInContact);

// Steps with a ping every step, minus the step cost, is the scan cost; to
// measure the scan alone we make every step ping all six sensors.
static void BM_SonarScanPlusStep(benchmark::State& st) {
  Scenario s = default_scenario();
  s.sonar.model = st.range(0) == 0 ? SonarModel::Rays : SonarModel::Echo;
  s.sonar.ping_interval_s = s.sim.physics_dt;  // one full scan per step
  s.compass.rate_hz = 1.0e-9;
  World w(s);
  for (auto _ : st) w.step();  // robot stays still: identical scans
  st.counters["scans_per_s"] = benchmark::Counter(static_cast<double>(st.iterations()),
                                                  benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SonarScanPlusStep)->Arg(0)->Arg(1);

// One 6-sensor scan alone, no physics step, at the default start pose
// (0.8 m short of the hexagon's flat side). /0: the ray model through
// World::ping_now (6 x 7 ray casts); /1: the echo model as the world's
// ping schedule runs it (all six fired together, cross-talk on, the beam
// overlaps and scratch kept between pings). Counter ns_per_scan.
static void BM_SonarScan(benchmark::State& st) {
  Scenario s = default_scenario();
  const std::vector<int> all{0, 1, 2, 3, 4, 5};
  const double th = deg2rad(s.start.heading_deg);
  double sink = 0.0;
  if (st.range(0) == 0) {
    World w(s);
    for (auto _ : st) sink += w.ping_now(all)[2].range_m;
  } else {
    s.sonar.model = SonarModel::Echo;
    const SonarEcho echo(s.sonar, make_sonar_scene(s.obstacles, s.arena));
    std::vector<SonarEcho::View> views;
    for (const SonarMount& m : s.sonar.mounts)
      views.push_back(SonarEcho::view(sonar_world_pose(m, s.start.x, s.start.y, th)));
    const std::vector<char> meet = echo.beams_meet(views);
    EchoScratch scratch;
    std::vector<double> ranges;
    for (auto _ : st) {
      echo.group_ranges(views, scratch, ranges, &meet);
      sink += ranges[2];
    }
  }
  benchmark::DoNotOptimize(sink);
  st.counters["ns_per_scan"] = benchmark::Counter(
      static_cast<double>(st.iterations()) * 1e-9,
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_SonarScan)->Arg(0)->Arg(1);

static void BM_RealTimeFactor(benchmark::State& st) {
  const Scenario s = default_scenario();
  auto w = std::make_unique<World>(s);
  w->set_command({1520, 1480});
  int64_t sim_us = 0;
  double sink = 0.0;
  for (auto _ : st) {
    w->advance_control_period();
    const SensorFrame f = w->sense();
    const RobotState r = w->state();
    sink += f.azimuth_deg + r.x;
    benchmark::DoNotOptimize(w->take_events());
    sim_us += static_cast<int64_t>(s.sim.control_period * 1e6);
    if (w->utime() > 20000000) {  // 20 s, then restart (robot stays clear)
      st.PauseTiming();
      w = std::make_unique<World>(s);
      w->set_command({1520, 1480});
      st.ResumeTiming();
    }
  }
  benchmark::DoNotOptimize(sink);
  st.counters["rtf"] = benchmark::Counter(static_cast<double>(sim_us) * 1e-6,
                                          benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RealTimeFactor);

BENCHMARK_MAIN();
