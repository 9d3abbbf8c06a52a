// bench_enki: echorig in process beside Enki (Debian libenki-dev), measured
// in the same run so the ratio can be quoted (absolute figures drift from
// machine to machine).
//   BM_EnkiThymio2      one Enki Thymio2 in a 4 x 5 m walled world around a
//                       hexagon of 50 cm circumradius, physics every 5 ms
//                       (World::step(0.1, 20)), its 7 IR sensors read every
//                       0.1 s by a simple avoid-and-go controller; 82.6 s of
//                       simulated time per iteration (the paper run's length).
//   BM_EchorigInProcess the paper scenario in process: World (5 ms physics,
//                       six sonars pinged every 0.05 s) + the C control core
//                       every 0.1 s, until the target is reached (82.6 s),
//                       the same loop as bench_run's BM_InProcess; /0 with
//                       the ray sonar model, /1 with the echo model.
//   BM_Paired           one Enki run, one rays run, one echo run in turn per
//                       iteration; rays_x_enki / echo_x_enki are the CPU-time
//                       real-time-factor ratios, steadier under a drifting
//                       machine than the separate benchmarks'.
// Both report "real_time_factor" (simulated s per wall s) and
// "cpu_time_factor" (simulated s per CPU s of this thread: on a shared
// machine the wall clock also counts time spent waiting for a core); the
// program ends with the ratios echorig / Enki of both.
//
// `bench_enki --once=enki|rays|echo` runs exactly one of those runs and no
// benchmark, for instruction counts that do not drift with the machine:
//   valgrind --tool=callgrind --callgrind-out-file=/tmp/cg.%p
//     --toggle-collect='*run_once*' build/release/bench/core/bench_enki --once=rays
// (the total "Ir" is one run's instructions; the ratio Enki / echorig of
// two such counts is the repeatable form of the speed ratio).
#include <benchmark/benchmark.h>
#include <enki/PhysicalEngine.h>
#include <enki/robots/thymio2/Thymio2.h>

#include <time.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "echorig/control/core_io.hpp"
#include "echorig/control/wallfollow.h"
#include "echorig/world.hpp"

namespace {

constexpr double kSimSeconds = 82.6;
struct Factors {
  double wall = 0.0, cpu = 0.0;
};
Factors g_enki;
Factors g_echorig[2];

double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

Factors report(benchmark::State& st, double sim_s, double wall_s, double cpu_s) {
  const Factors f{sim_s / wall_s, sim_s / cpu_s};
  st.counters["real_time_factor"] = f.wall;
  st.counters["cpu_time_factor"] = f.cpu;
  return f;
}

Enki::PhysicalObject* make_hexagon(double cx, double cy, double r) {
  Enki::Polygon p;
  for (int i = 0; i < 6; ++i) {
    const double a = M_PI / 3.0 * i;
    p << Enki::Point(r * std::cos(a), r * std::sin(a));
  }
  auto* o = new Enki::PhysicalObject;  // the world owns it
  o->setCustomHull(Enki::PhysicalObject::Hull(Enki::PhysicalObject::Part(p, 20.0)), -1.0);
  o->pos = Enki::Point(cx, cy);
  return o;
}

// Avoid-and-go on the 5 front IR sensors: turn away from the stronger side.
void control_thymio(Enki::Thymio2& t) {
  const double l = t.infraredSensor0.getValue() + t.infraredSensor1.getValue();
  const double r = t.infraredSensor3.getValue() + t.infraredSensor4.getValue();
  const double f = t.infraredSensor2.getValue();
  const double base = 10.0;  // cm/s
  if (l + r + f > 1000.0) {
    const double turn = (l >= r) ? 1.0 : -1.0;
    t.leftSpeed = base * turn;
    t.rightSpeed = -base * turn;
  } else {
    t.leftSpeed = t.rightSpeed = base;
  }
}

// One Enki run; simulated seconds.
__attribute__((noinline)) double enki_run_once() {
  Enki::World world(400.0, 500.0);
  world.setRandomSeed(1);
  world.addObject(make_hexagon(200.0, 250.0, 50.0));
  auto* thymio = new Enki::Thymio2;
  thymio->pos = Enki::Point(200.0, 120.0);
  thymio->angle = M_PI / 2.0;
  world.addObject(thymio);
  const int periods = static_cast<int>(std::lround(kSimSeconds / 0.1));
  for (int k = 0; k < periods; ++k) {
    control_thymio(*thymio);
    world.step(0.1, 20);  // 20 physics steps of 5 ms, sensors once
  }
  benchmark::DoNotOptimize(thymio->pos.x);
  return periods * 0.1;
}

// One in-process echorig run of `sc`; simulated seconds.
__attribute__((noinline)) double echorig_run_once(const echorig::Scenario& sc) {
  echorig::World w(sc);
  const wf_params_t p = echorig::to_core_params(sc);
  wf_state_t s;
  wf_init(&s, &p);
  while (w.time_s() < sc.sim.duration && !(sc.sim.stop_at_target && w.target_reached())) {
    const wf_input_t in = echorig::to_core_input(w.sense());
    wf_output_t out;
    wf_step(&s, &p, &in, &out);
    w.set_command({out.left_pulse_us, out.right_pulse_us});
    w.advance_control_period();
  }
  return w.time_s();
}

echorig::Scenario paper_scenario(int model) {
  echorig::Scenario sc = echorig::default_scenario();
  sc.sonar.model = model == 0 ? echorig::SonarModel::Rays : echorig::SonarModel::Echo;
  return sc;
}

void BM_EnkiThymio2(benchmark::State& st) {
  double sim_s = 0.0, wall_s = 0.0, cpu_s = 0.0;
  for (auto _ : st) {
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = thread_cpu_s();
    sim_s += enki_run_once();
    wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    cpu_s += thread_cpu_s() - c0;
  }
  g_enki = report(st, sim_s, wall_s, cpu_s);
}
BENCHMARK(BM_EnkiThymio2)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();

void BM_EchorigInProcess(benchmark::State& st) {
  const int model = st.range(0) == 0 ? 0 : 1;
  const echorig::Scenario sc = paper_scenario(model);
  double sim_s = 0.0, wall_s = 0.0, cpu_s = 0.0;
  for (auto _ : st) {
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = thread_cpu_s();
    sim_s += echorig_run_once(sc);
    wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    cpu_s += thread_cpu_s() - c0;
  }
  g_echorig[model] = report(st, sim_s, wall_s, cpu_s);
  st.counters["sim_s_per_run"] = sim_s / static_cast<double>(st.iterations());
}
BENCHMARK(BM_EchorigInProcess)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();

// The three runs in turn, each iteration one of each: the machine's speed
// drifts within seconds, and alternating puts every drift on all three
// alike, so these ratios hold still where the separate benchmarks' do not.
double g_paired[2] = {0.0, 0.0};
void BM_Paired(benchmark::State& st) {
  const echorig::Scenario sc[2] = {paper_scenario(0), paper_scenario(1)};
  double sim[3] = {0.0, 0.0, 0.0}, cpu[3] = {0.0, 0.0, 0.0};
  for (auto _ : st) {
    for (int part = 0; part < 3; ++part) {
      const double c0 = thread_cpu_s();
      sim[part] += part == 0 ? enki_run_once() : echorig_run_once(sc[part - 1]);
      cpu[part] += thread_cpu_s() - c0;
    }
  }
  const double enki = sim[0] / cpu[0];
  for (int m = 0; m < 2; ++m) g_paired[m] = (sim[m + 1] / cpu[m + 1]) / enki;
  st.counters["rays_x_enki"] = g_paired[0];
  st.counters["echo_x_enki"] = g_paired[1];
}
BENCHMARK(BM_Paired)->Unit(benchmark::kMillisecond)->MinTime(4.0)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  if (argc == 2 && std::strncmp(argv[1], "--once=", 7) == 0) {
    const std::string what = argv[1] + 7;
    double sim_s = -1.0;
    if (what == "enki") sim_s = enki_run_once();
    if (what == "rays") sim_s = echorig_run_once(paper_scenario(0));
    if (what == "echo") sim_s = echorig_run_once(paper_scenario(1));
    if (sim_s < 0.0) {
      std::fprintf(stderr, "bench_enki: --once takes enki, rays or echo\n");
      return 2;
    }
    std::printf("%s: one run, %.2f simulated s\n", what.c_str(), sim_s);
    return 0;
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  const char* names[2] = {"rays", "echo"};
  for (int m = 0; m < 2; ++m) {
    if (g_enki.cpu > 0.0 && g_echorig[m].cpu > 0.0)
      std::printf("echorig in-process (%s sonar) / Enki: %.2f by CPU time (%.0fx vs %.0fx), "
                  "%.2f by wall time (%.0fx vs %.0fx)\n",
                  names[m], g_echorig[m].cpu / g_enki.cpu, g_echorig[m].cpu, g_enki.cpu,
                  g_echorig[m].wall / g_enki.wall, g_echorig[m].wall, g_enki.wall);
  }
  if (g_paired[0] > 0.0)
    std::printf("paired (runs in turn, CPU time): rays %.2f x Enki, echo %.2f x Enki\n",
                g_paired[0], g_paired[1]);
  return 0;
}
