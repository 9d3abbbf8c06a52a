// echorig run benchmark, as ratios measured in one run:
//  - BM_InProcess: the paper scenario in one loop (World + wf_step), no
//    transport (real_time_factor);
//  - BM_SweepCase: the same scenario as one `echorig sweep` case (the loop
//    plus the message values, the ground-truth distance and the recorder
//    that make its row equal `echorig run`'s); its real_time_factor over
//    BM_InProcess's is a sweep's per-core fraction of the in-process rate;
//  - BM_LcmPattern: two trivial processes exchanging exactly the sim's
//    per-tick messages in lockstep (4 out with the real sizes, 2 back), the
//    transport's bound (ticks_per_s);
//  - BM_CrossProcess: echorig-sim + echorig-controller (ticks_per_s: its
//    fraction of BM_LcmPattern is the sim's and controller's own share);
//  - BM_EchorigRun: the whole `echorig run` (start-up, recording, shut-down,
//    reports); x_in_process = its wall time over the in-process compute of
//    the same scenario measured right before it.
//
// Cross-process cases use LCM ports 17890-17899 (the run engineer's range).
#include <benchmark/benchmark.h>
#include <lcm/lcm-cpp.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "echorig/control/core_io.hpp"
#include "echorig/control/wallfollow.h"
#include "echorig/run/supervisor.hpp"
#include "echorig/scenario.hpp"
#include "echorig/scenario_io.hpp"
#include "echorig/sweep/run_case.hpp"
#include "echorig/world.hpp"

// lcm-gen's code is not -Wconversion clean.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wsign-conversion"
#include <echorig/compass_t.hpp>
#include <echorig/controller_status_t.hpp>
#include <echorig/encoders_t.hpp>
#include <echorig/robot_state_t.hpp>
#include <echorig/sonar_t.hpp>
#include <echorig/wheel_cmd_t.hpp>
#pragma GCC diagnostic pop

namespace {

std::string scenario_path() {
  if (const char* e = std::getenv("ECHORIG_BENCH_SCENARIO"); e && *e) return e;
  return std::string(ECHORIG_SOURCE_DIR_STR) + "/scenarios/paper-hexagon.yaml";
}

echorig::Scenario load() { return echorig::load_scenario_file(scenario_path()); }

double secs_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// One in-process run of `sc`: ticks and simulated seconds.
int64_t run_in_process(const echorig::Scenario& sc, double& sim_s) {
  int64_t ticks = 0;
  echorig::World w(sc);
  const wf_params_t p = echorig::to_core_params(sc);
  wf_state_t s;
  wf_init(&s, &p);
  while (w.time_s() < sc.sim.duration && !(sc.sim.stop_at_target && w.target_reached())) {
    const echorig::SensorFrame f = w.sense();
    const wf_input_t in = echorig::to_core_input(f);
    wf_output_t out;
    wf_step(&s, &p, &in, &out);
    w.set_command({out.left_pulse_us, out.right_pulse_us});
    w.advance_control_period();
    ++ticks;
  }
  sim_s += w.time_s();
  return ticks;
}

// ---- in process: World + wf_step, no transport
void BM_InProcess(benchmark::State& st) {
  const auto sc = load();
  double sim_s = 0.0, wall_s = 0.0;
  int64_t ticks = 0;
  for (auto _ : st) {
    const auto t0 = std::chrono::steady_clock::now();
    ticks += run_in_process(sc, sim_s);
    wall_s += secs_since(t0);
  }
  st.counters["ticks_per_s"] = static_cast<double>(ticks) / wall_s;
  st.counters["real_time_factor"] = sim_s / wall_s;
  st.counters["sim_s_per_run"] = sim_s / static_cast<double>(st.iterations());
}
BENCHMARK(BM_InProcess)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();

// ---- one sweep case of the same scenario, in process
void BM_SweepCase(benchmark::State& st) {
  const auto sc = load();
  double sim_s = 0.0, wall_s = 0.0;
  for (auto _ : st) {
    const auto t0 = std::chrono::steady_clock::now();
    const echorig::sweep::CaseRun r = echorig::sweep::run_case(sc, false);
    wall_s += secs_since(t0);
    sim_s += r.summary.sim_time_s;
    benchmark::DoNotOptimize(r);
  }
  st.counters["real_time_factor"] = sim_s / wall_s;
}
BENCHMARK(BM_SweepCase)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();

size_t count_lines(const std::string& path) {
  std::ifstream in(path);
  size_t n = 0;
  std::string l;
  while (std::getline(in, l)) ++n;
  return n;
}

std::string tmpdir() {
  char tmpl[] = "/tmp/echorig-bench-run-XXXXXX";
  const char* d = mkdtemp(tmpl);
  if (!d) throw std::runtime_error("mkdtemp failed");
  return d;
}

// ---- across processes: echorig-sim + echorig-controller over LCM, lockstep.
// Timed from the sim's start to its exit (the controller is already
// subscribed); ticks counted from the sim's --state-csv.
void BM_CrossProcess(benchmark::State& st) {
  const std::string url = "udpm://239.255.76.67:17890?ttl=0";
  const auto sc = load();
  double sim_s = 0.0, wall_s = 0.0;
  double ticks = 0.0;
  for (auto _ : st) {
    const std::string dir = tmpdir();
    echorig::run::Supervisor sup;
    sup.spawn({"controller", {ECHORIG_CONTROLLER_BIN, scenario_path(), "--lcm-url", url, "--quiet"},
               dir + "/controller.log", {}});
    for (int i = 0; i < 500 && !echorig::run::process_has_udp_port(sup.pid("controller"), 17890); ++i) {
      usleep(5000);
    }
    usleep(30000);
    const auto t0 = std::chrono::steady_clock::now();
    sup.spawn({"sim", {ECHORIG_SIM_BIN, scenario_path(), "--lcm-url", url, "--mode", "lockstep",
                       "--state-csv", dir + "/state.csv", "--quiet"},
               dir + "/sim.log", {}});
    if (!sup.wait_exit("sim", 120.0)) {
      st.SkipWithError("sim did not finish within 120 s");
      break;
    }
    wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const size_t rows = count_lines(dir + "/state.csv");
    const double n = rows > 1 ? static_cast<double>(rows - 1) : 0.0;
    ticks += n;
    sim_s += n * sc.sim.control_period;
    sup.stop_all(2.0);
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
  if (wall_s > 0) {
    st.counters["ticks_per_s"] = ticks / wall_s;
    st.counters["real_time_factor"] = sim_s / wall_s;
  }
}
BENCHMARK(BM_CrossProcess)->Unit(benchmark::kMillisecond)->Iterations(5)->UseRealTime();

// ---- the sim's per-tick message pattern between two trivial processes
// The payloads: the encoded sizes of the real messages.
template <class Msg>
std::string payload() {
  Msg m{};
  std::string b(static_cast<size_t>(m.getEncodedSize()), '\0');
  m.encode(&b[0], 0, static_cast<int>(b.size()));
  return b;
}

struct PatternSide {
  int64_t got = 0;  // messages handled on the subscribed channels
  void on(const lcm::ReceiveBuffer*, const std::string&) { ++got; }
};

// The controller's side: after the three sensor messages of a tick, the
// two answers. Runs in the forked child until the parent's STOP.
[[noreturn]] void pattern_controller(const std::string& url) {
  lcm::LCM lcm(url);
  PatternSide in, stop;
  for (const char* ch : {"SONAR", "COMPASS", "ENCODERS"}) {
    lcm.subscribe(ch, &PatternSide::on, &in)->setQueueCapacity(1000);
  }
  lcm.subscribe("PATTERN_STOP", &PatternSide::on, &stop);
  const std::string cmd = payload<echorig::wheel_cmd_t>();
  const std::string status = payload<echorig::controller_status_t>();
  int64_t answered = 0;
  while (stop.got == 0) {
    // Forked before the parent's LCM exists: say so until it talks.
    if (in.got == 0) lcm.publish("PATTERN_READY", "", 0);
    if (lcm.handleTimeout(in.got == 0 ? 5 : 100) < 0) break;
    while (in.got >= 3 * (answered + 1)) {
      lcm.publish("WHEEL_CMD", cmd.data(), static_cast<unsigned>(cmd.size()));
      lcm.publish("CONTROLLER_STATUS", status.data(), static_cast<unsigned>(status.size()));
      ++answered;
    }
  }
  ::_exit(0);
}

void BM_LcmPattern(benchmark::State& st) {
  const std::string url = "udpm://239.255.76.67:17892?ttl=0";
  const auto sc = load();
  double sim_s = 0.0;
  const int64_t ticks_per_run = run_in_process(sc, sim_s) + 1;  // as many as the sim's
  const std::string sonar = payload<echorig::sonar_t>(), compass = payload<echorig::compass_t>(),
                    enc = payload<echorig::encoders_t>(), state = payload<echorig::robot_state_t>();
  double wall_s = 0.0, ticks = 0.0;
  for (auto _ : st) {
    // fork() first: the child must not inherit LCM's threads and locks.
    const pid_t pid = ::fork();
    if (pid == 0) pattern_controller(url);
    lcm::LCM lcm(url);
    PatternSide cmds, ready;
    lcm.subscribe("WHEEL_CMD", &PatternSide::on, &cmds)->setQueueCapacity(1000);
    lcm.subscribe("PATTERN_READY", &PatternSide::on, &ready);
    while (ready.got == 0) lcm.handleTimeout(100);
    const auto t0 = std::chrono::steady_clock::now();
    for (int64_t k = 0; k < ticks_per_run; ++k) {
      lcm.publish("ROBOT_STATE", state.data(), static_cast<unsigned>(state.size()));
      lcm.publish("SONAR", sonar.data(), static_cast<unsigned>(sonar.size()));
      lcm.publish("COMPASS", compass.data(), static_cast<unsigned>(compass.size()));
      lcm.publish("ENCODERS", enc.data(), static_cast<unsigned>(enc.size()));
      while (cmds.got < k + 1) lcm.handleTimeout(1000);
    }
    wall_s += secs_since(t0);
    ticks += static_cast<double>(ticks_per_run);
    lcm.publish("PATTERN_STOP", "", 0);
    int status = 0;
    ::waitpid(pid, &status, 0);
  }
  if (wall_s > 0) st.counters["ticks_per_s"] = ticks / wall_s;
}
BENCHMARK(BM_LcmPattern)->Unit(benchmark::kMillisecond)->Iterations(5)->UseRealTime();

// ---- the whole `echorig run` (start-up, recording, shut-down, reports)
void BM_EchorigRun(benchmark::State& st) {
  const auto sc = load();
  double wall_s = 0.0, sim_s = 0.0, rtf_sum = 0.0, in_process_s = 0.0;
  for (auto _ : st) {
    st.PauseTiming();
    double ignored = 0.0;
    const auto c0 = std::chrono::steady_clock::now();
    run_in_process(sc, ignored);  // the reference, measured next to the run
    in_process_s += secs_since(c0);
    const std::string dir = tmpdir();
    st.ResumeTiming();
    echorig::run::Supervisor sup;
    const auto t0 = std::chrono::steady_clock::now();
    sup.spawn({"echorig", {ECHORIG_RUN_BIN, "run", scenario_path(), "--out", dir, "--lcm-url",
                           "udpm://239.255.76.67:17891?ttl=0", "--quiet"},
               dir + "/echorig.log", {}});
    if (!sup.wait_exit("echorig", 180.0)) {
      st.SkipWithError("echorig run did not finish within 180 s");
      break;
    }
    wall_s += secs_since(t0);
    const size_t rows = count_lines(dir + "/trajectory.csv");
    sim_s += (rows > 1 ? static_cast<double>(rows - 1) : 0.0) * sc.sim.control_period;
    // echorig's own figure: sim time over the sim process's running time.
    std::ifstream in(dir + "/summary.json");
    const auto j = nlohmann::json::parse(in, nullptr, false);
    if (j.is_object() && j["real_time_factor"].is_number()) {
      rtf_sum += j["real_time_factor"].get<double>();
    }
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
  if (wall_s > 0) st.counters["real_time_factor_incl_startup"] = sim_s / wall_s;
  st.counters["real_time_factor_sim_phase"] = rtf_sum / static_cast<double>(st.iterations());
  if (in_process_s > 0) st.counters["x_in_process"] = wall_s / in_process_s;
}
BENCHMARK(BM_EchorigRun)->Unit(benchmark::kMillisecond)->Iterations(10)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
