// End to end over serial links (label integration): echorig-sim (lockstep,
// the paper scenario) + echorig-hil + echorig-fw-host (the firmware's host
// build) as three separate processes. The adapter and the firmware each open
// the slave of their own pty; the test relays bytes between the two masters
// (the "cable"), optionally corrupting and dropping 1 % of them (seeded).
// The run must reach the target without a collision, and HIL_STATS must
// count the line errors.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <cstdlib>
#include <lcm/lcm-cpp.hpp>
#include <string>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wconversion"
#include <echorig/controller_status_t.hpp>
#include <echorig/hil_boot_t.hpp>
#include <echorig/hil_stats_t.hpp>
#pragma GCC diagnostic pop

#include "echorig/hil/adapter_core.hpp"
#include "lcm_bridge.hpp"
#include "pty_support.hpp"

namespace lb = echorig::lcm_bridge;
using hiltest::Child;
using hiltest::FaultRelay;
using hiltest::FaultSpec;
using hiltest::PtyPair;
using hiltest::TempDir;

namespace {

struct Watch {
  lcm::LCM lcm;
  std::vector<echorig::sim_event_t> events;
  std::vector<echorig::hil_stats_t> stats;
  int64_t wheel_cmds = 0;
  explicit Watch(const std::string& url) : lcm(url) {
    lcm.subscribe(lb::kChannelSimEvent, &Watch::on_event, this);
    lcm.subscribe(echorig::bridge::kChannelHilStats, &Watch::on_stats, this);
    lcm.subscribe(lb::kChannelWheelCmd, &Watch::on_cmd, this);
  }
  void on_event(const lcm::ReceiveBuffer*, const std::string&, const echorig::sim_event_t* m) {
    events.push_back(*m);
  }
  void on_stats(const lcm::ReceiveBuffer*, const std::string&, const echorig::hil_stats_t* m) {
    if (!port.empty() && m->port != port) return;  // another test's adapter
    stats.push_back(*m);
  }
  std::string port;  // only HIL_STATS of the adapter on this device
  void on_cmd(const lcm::ReceiveBuffer*, const std::string&, const echorig::wheel_cmd_t*) {
    ++wheel_cmds;
  }
  template <class Pred>
  bool spin_until(Pred p, double timeout_s) {
    auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (!p()) {
      if (std::chrono::steady_clock::now() >= end) return false;
      lcm.handleTimeout(10);
    }
    return true;
  }
  int count(int8_t type) const {
    int n = 0;
    for (const auto& e : events) n += e.type == type;
    return n;
  }
  std::string finish_detail() const {
    for (const auto& e : events) {
      if (e.type == echorig::sim_event_t::RUN_FINISHED) return e.detail;
    }
    return "";
  }
};

struct Result {
  echorig::hil_stats_t stats;
  int collisions = 0;
  int timeouts = 0;
  std::string detail;
  uint64_t dropped = 0, corrupted = 0, relayed = 0;
};

// One complete run; fills r. Fatal gtest failures on any process problem.
void run_e2e(int slot, FaultSpec faults, Result& r, const std::vector<std::string>& sim_extra = {}) {
  const std::string url = hiltest::pick_lcm_url(slot);
  TempDir dir;
  PtyPair cable_pc, cable_mcu;
  FaultRelay relay(cable_pc.master(), cable_mcu.master(), faults);
  Watch w(url);
  w.port = cable_pc.slave_path();
  std::vector<std::string> fw_argv = {ECHORIG_FW_HOST_EXE, "--port", cable_mcu.slave_path(),
                                      "--baud", "115200"};
  if (std::getenv("ECHORIG_TEST_VERBOSE")) fw_argv.push_back("--verbose");
  Child fw(fw_argv, dir.file("fw.log"));
  Child hil({ECHORIG_HIL_EXE, "--port", cable_pc.slave_path(), "--baud", "115200", "--lcm-url",
             url, "--stats-period", "0.2"},
            dir.file("hil.log"));
  ASSERT_TRUE(w.spin_until([&] { return !w.stats.empty() && w.stats.back().state == "running"; },
                           20.0))
      << "adapter log:\n" << hil.log() << "\nfirmware log:\n" << fw.log();

  std::vector<std::string> sim_argv = {ECHORIG_SIM_EXE, "--lcm-url", url, "--mode", "lockstep",
                                       "--quiet"};
  sim_argv.insert(sim_argv.end(), sim_extra.begin(), sim_extra.end());
  Child sim(sim_argv, dir.file("sim.log"));
  // The sim ends the run (target reached or duration) and exits 0; the
  // adapter follows on RUN_FINISHED.
  bool done = w.spin_until([&] { return !sim.running(); }, 240.0);
  ASSERT_TRUE(done) << "sim did not finish\nsim log:\n" << sim.log() << "\nadapter log:\n"
                    << hil.log();
  EXPECT_EQ(sim.wait(1.0), 0) << sim.log();
  int hil_rc = -1;
  w.spin_until([&] { return !hil.running(); }, 10.0);
  hil_rc = hil.wait(0.1);
  EXPECT_EQ(hil_rc, 0) << hil.log();
  w.spin_until([] { return false; }, 0.3);  // the adapter's last HIL_STATS
  fw.signal(SIGTERM);
  EXPECT_EQ(fw.wait(5.0), 0) << fw.log();
  relay.stop();

  ASSERT_FALSE(w.stats.empty());
  r.stats = w.stats.back();
  r.collisions = w.count(echorig::sim_event_t::COLLISION);
  r.timeouts = w.count(echorig::sim_event_t::COMMAND_TIMEOUT);
  r.detail = w.finish_detail();
  r.dropped = relay.dropped();
  r.corrupted = relay.corrupted();
  r.relayed = relay.bytes();
  std::printf("e2e: finish '%s', %lld ticks answered, %lld unanswered, %lld retries, "
              "%d collisions, %d command timeouts; line: %llu bytes, %llu dropped, %llu "
              "corrupted; adapter saw crc %lld framing %lld; round trip median %.0f us "
              "p99 %.0f us max %.0f us\n",
              r.detail.c_str(), static_cast<long long>(r.stats.answered),
              static_cast<long long>(r.stats.no_answer), static_cast<long long>(r.stats.retries),
              r.collisions, r.timeouts, static_cast<unsigned long long>(r.relayed),
              static_cast<unsigned long long>(r.dropped),
              static_cast<unsigned long long>(r.corrupted),
              static_cast<long long>(r.stats.crc_errors),
              static_cast<long long>(r.stats.framing_errors), r.stats.latency_median_us,
              r.stats.latency_p99_us, r.stats.latency_max_us);
  if (r.detail != "target" || std::getenv("ECHORIG_TEST_VERBOSE")) {
    std::printf("sim log:\n%s\nadapter log:\n%s\nfirmware log:\n%s\n", sim.log().c_str(),
                hil.log().c_str(), fw.log().c_str());
  }
}

}  // namespace

TEST(HilEndToEnd, SimAdapterAndHostFirmwareCompleteThePaperScenario) {
  Result r;
  run_e2e(3, FaultSpec{}, r);
  if (HasFatalFailure()) return;
  EXPECT_EQ(r.detail, "target");
  EXPECT_EQ(r.collisions, 0);
  EXPECT_EQ(r.timeouts, 0);
  EXPECT_GT(r.stats.answered, 50);
  // Not asserted: HIL_STATS.no_answer. The host firmware is a real-time
  // device to the adapter, whose retries of a SENSOR are paced by the wall
  // clock; a host loaded enough to starve the firmware process for 2.5
  // control periods makes it give a tick up. The lockstep sim then re-sends
  // that tick and waits, so the run's outcome, asserted above, does not
  // depend on it.
  EXPECT_EQ(r.stats.resyncs, 0);
  EXPECT_EQ(r.stats.params_loads, 1);
}

TEST(HilEndToEnd, OnePercentByteFaultsOnTheCableRunStillCompletes) {
  Result r;
  FaultSpec f;
  f.drop = 0.005;     // 0.5 % of bytes dropped
  f.corrupt = 0.005;  // 0.5 % corrupted: 1 % faulty bytes in all
  f.seed = 162;
  run_e2e(4, f, r);
  if (HasFatalFailure()) return;
  EXPECT_EQ(r.detail, "target");
  EXPECT_EQ(r.collisions, 0);
  EXPECT_GT(r.dropped + r.corrupted, 0u);
  EXPECT_GT(r.stats.crc_errors + r.stats.framing_errors, 0);
  EXPECT_GT(r.stats.retries, 0);
  EXPECT_GT(r.stats.answered, 50);
}

TEST(HilEndToEnd, RealtimeModeRunsAndAnswersTicks) {
  // The sim paced to the wall clock (100 ms ticks) for 6 simulated seconds:
  // the adapter relays in real-time mode too. How many ticks make it in
  // time depends on the host's load (a tick superseded by the next one is
  // given up by design), so only a loose share is asserted; the figures are
  // printed, not timed.
  Result r;
  run_e2e(5, FaultSpec{}, r, {"--mode", "realtime", "--duration", "6"});
  if (HasFatalFailure()) return;
  EXPECT_EQ(r.detail, "duration");
  EXPECT_EQ(r.collisions, 0);
  EXPECT_GE(r.stats.answered, 40);
  std::printf("realtime: %lld answered, %lld unanswered, %lld command timeouts, p99 %.0f us\n",
              static_cast<long long>(r.stats.answered), static_cast<long long>(r.stats.no_answer),
              static_cast<long long>(r.timeouts), r.stats.latency_p99_us);
}

TEST(HilEndToEnd, PacedAt115200BaudTheRoundTripIncludesTheWireTime) {
  // The cable paced like a real 115200 8N1 line: each tick then costs at
  // least the wire time of SENSOR + COMMAND (57 bytes = 4.95 ms). The
  // measured round trip is printed (a figure for the docs, not a timed
  // assertion); the lower bound proves the pacing is real.
  Result r;
  FaultSpec f;
  f.baud = 115200;
  run_e2e(6, f, r);
  if (HasFatalFailure()) return;
  EXPECT_EQ(r.detail, "target");
  EXPECT_EQ(r.collisions, 0);
  const double wire_us = static_cast<double>(echorig::hil::wire_time_us(
      HIL_WIRE_LEN(HIL_LEN_SENSOR) + HIL_WIRE_LEN(HIL_LEN_COMMAND), 115200));
  EXPECT_GE(r.stats.latency_median_us, wire_us);
  std::printf("paced 115200: wire time per tick %.0f us, round trip median %.0f us "
              "(%.2fx wire), p99 %.0f us\n",
              wire_us, r.stats.latency_median_us, r.stats.latency_median_us / wire_us,
              r.stats.latency_p99_us);
}
