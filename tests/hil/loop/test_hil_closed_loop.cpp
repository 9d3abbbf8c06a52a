// Closed loop, the whole rig: `echorig run --controller firmware` (the sim,
// echorig-hil --lockstep and echorig-avr --speed lockstep running the real
// ATmega162 ELF) against `echorig run` with the native controller.
//  - On the paper scenario the firmware's trajectory.csv equals the native
//    one byte for byte.
//  - Stopping the emulator alone, and later the whole controller side
//    (adapter and emulator), with SIGSTOP for 2 s each in the middle of a
//    run changes nothing: the run completes and its trajectory.csv equals an
//    unstalled run's, with no SENSOR re-sent. In lockstep no wall-clock
//    timeout may change a result.
//
// LCM ports 17960-17969 (the loop range).
#include <dirent.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "../hil_skip.hpp"
#include <lcm/lcm-cpp.hpp>

#include "loop_support.hpp"

namespace {

using namespace echorig::loop;

const std::string kEchorig = ECHORIG_RUN_EXE;
const std::string kElf = ECHORIG_FW_ELF;

struct RunResult {
  int code = -1;
  std::string out;  // the output directory
  std::string log;  // echorig's own stdout + stderr
};

std::vector<std::string> run_args(const std::string& out, int port,
                                  const std::vector<std::string>& extra) {
  std::vector<std::string> a{kEchorig, "run", "--out", out, "--lcm-url", url_for_port(port),
                             "--quiet"};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

RunResult finish(Proc& p, const std::string& out, double timeout_s) {
  RunResult r;
  r.out = out;
  if (p.wait_exit(timeout_s)) r.code = p.exit_code();
  r.log = p.describe(4000) + slurp(out + "/hil.log") + slurp(out + "/avr.log");
  return r;
}

RunResult run_echorig(const std::string& dir, const std::string& name, int port,
                      const std::vector<std::string>& extra) {
  const std::string out = dir + "/" + name;
  Proc p("echorig run " + name, run_args(out, port, extra), dir + "/" + name + ".log");
  return finish(p, out, 150.0);
}

// The process ids of the running `prog` children whose command line names
// `needle` (the run's own output directory: no other run's processes).
std::vector<pid_t> pids_of(const std::string& prog, const std::string& needle) {
  std::vector<pid_t> v;
  DIR* d = opendir("/proc");
  if (!d) return v;
  while (dirent* e = readdir(d)) {
    const pid_t pid = static_cast<pid_t>(atoi(e->d_name));
    if (pid <= 0) continue;
    std::string cmd = slurp("/proc/" + std::string(e->d_name) + "/cmdline");
    for (char& c : cmd)
      if (c == '\0') c = ' ';
    const std::string argv0 = cmd.substr(0, cmd.find(' '));
    const bool is_prog = argv0.size() >= prog.size() &&
                         argv0.compare(argv0.size() - prog.size(), prog.size(), prog) == 0;
    if (is_prog && cmd.find(needle) != std::string::npos) v.push_back(pid);
  }
  closedir(d);
  return v;
}

// Waits (wall, bounded) until a WHEEL_CMD with tick >= `tick` is seen on `url`.
bool wait_for_tick(lcm::LCM& lcm, int64_t tick, double timeout_s) {
  int64_t seen = -1;
  struct Sub {
    int64_t* seen;
    void on(const lcm::ReceiveBuffer* rb, const std::string&) {
      if (auto c = decode_cmd(std::vector<uint8_t>(static_cast<const uint8_t*>(rb->data),
                                                   static_cast<const uint8_t*>(rb->data) +
                                                       rb->data_size)))
        *seen = std::max(*seen, c->tick);
    }
  } sub{&seen};
  lcm::Subscription* s = lcm.subscribe("WHEEL_CMD", &Sub::on, &sub);
  const auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
  while (seen < tick && Clock::now() < end) lcm.handleTimeout(50);
  lcm.unsubscribe(s);
  return seen >= tick;
}

bool firmware_missing() { return kElf.empty() || access(kElf.c_str(), R_OK) != 0; }

TEST(HilClosedLoop, FirmwareTrajectoryEqualsNativeByteForByte) {
  if (firmware_missing()) ECHORIG_HIL_SKIP("firmware ELF not built (" << kElf << ")");
  const TempDir tmp("echorig-closed-loop");
  const std::string& dir = tmp.path();
  ASSERT_FALSE(dir.empty());
  const RunResult native = run_echorig(dir, "native", 17960, {});
  ASSERT_EQ(native.code, 0) << native.log;
  const RunResult fw = run_echorig(dir, "firmware", 17961, {"--controller", "firmware"});
  ASSERT_EQ(fw.code, 0) << fw.log;
  const std::string a = slurp(native.out + "/trajectory.csv");
  const std::string b = slurp(fw.out + "/trajectory.csv");
  ASSERT_GT(a.size(), 10000u) << "native trajectory too short";
  EXPECT_TRUE(a == b) << "trajectory.csv differs: native " << a.size() << " bytes, firmware "
                      << b.size() << " bytes";
  EXPECT_NE(slurp(fw.out + "/hil.log").find("lockstep"), std::string::npos)
      << "the adapter did not run in lockstep";
}

TEST(HilClosedLoop, StallingTheControllerSideChangesNothing) {
  if (firmware_missing()) ECHORIG_HIL_SKIP("firmware ELF not built (" << kElf << ")");
  const TempDir tmp("echorig-stall");
  const std::string& dir = tmp.path();
  ASSERT_FALSE(dir.empty());
  // The sim's own lockstep command timeout (1 s by default) would still
  // act on the wall clock: long enough here that it cannot.
  const std::string scenario = dir + "/paper-patient-sim.yaml";
  std::ofstream(scenario) << "sim:\n  command_timeout_s: 60\n";
  const std::vector<std::string> fw{scenario, "--controller", "firmware", "--stall-timeout",
                                    "60"};
  const RunResult ref = run_echorig(dir, "unstalled", 17962, fw);
  ASSERT_EQ(ref.code, 0) << ref.log;

  const std::string out = dir + "/stalled";
  const int port = 17963;
  lcm::LCM lcm(url_for_port(port));
  ASSERT_TRUE(lcm.good());
  Proc run("echorig run stalled", run_args(out, port, fw), dir + "/stalled.log");
  ASSERT_TRUE(run.started());
  ASSERT_TRUE(wait_for_tick(lcm, 10, 120.0)) << "the run never started\n"
                                             << finish(run, out, 1.0).log;
  const std::vector<pid_t> hil = pids_of("echorig-hil", out);
  const std::vector<pid_t> avr = pids_of("echorig-avr", out);
  ASSERT_EQ(hil.size(), 1u) << "echorig-hil of this run not found";
  ASSERT_EQ(avr.size(), 1u) << "echorig-avr of this run not found";
  // First the emulator alone (its adapter keeps running and must keep
  // waiting), then the whole controller side, each for 2 s.
  const std::vector<std::pair<int64_t, std::vector<pid_t>>> stalls = {
      {200, {avr[0]}}, {450, {hil[0], avr[0]}}};
  for (const auto& [tick, pids] : stalls) {
    ASSERT_TRUE(wait_for_tick(lcm, tick, 120.0)) << "the run never reached tick " << tick << "\n"
                                                 << finish(run, out, 1.0).log;
    for (pid_t p : pids) ASSERT_EQ(kill(p, SIGSTOP), 0);
    std::this_thread::sleep_for(std::chrono::seconds(2));
    for (pid_t p : pids) EXPECT_EQ(kill(p, SIGCONT), 0);
  }
  const RunResult stalled = finish(run, out, 150.0);
  ASSERT_EQ(stalled.code, 0) << stalled.log;
  const std::string a = slurp(ref.out + "/trajectory.csv");
  const std::string b = slurp(stalled.out + "/trajectory.csv");
  ASSERT_GT(a.size(), 10000u);
  EXPECT_TRUE(a == b) << "the stalled run's trajectory differs (" << b.size() << " vs "
                      << a.size() << " bytes)";
  const std::string hil_log = slurp(out + "/hil.log");
  EXPECT_NE(hil_log.find("0 unanswered, 0 retries"), std::string::npos) << hil_log;
}

}  // namespace
