// echorig-hil as a process over pseudo-terminals (label integration): the
// test is the sim (LCM) on one side and the firmware (fw_app on the fake
// board, FirmwarePeer) on the pty master on the other. Ticks relayed bit-exactly; the device
// missing at start, unplugged mid-run, an MCU reset; a 1 % faulty line.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <lcm/lcm-cpp.hpp>
#include <string>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wconversion"
#include <echorig/controller_status_t.hpp>
#include <echorig/hil_boot_t.hpp>
#include <echorig/hil_stats_t.hpp>
#pragma GCC diagnostic pop

#include "echorig/hil/adapter_core.hpp"
#include "echorig/control/core_io.hpp"
#include "lcm_bridge.hpp"
#include "echorig/scenario.hpp"
#include "../protocol/codec_helpers.hpp"
#include "pty_support.hpp"
#include "test_frames.hpp"

namespace lb = echorig::lcm_bridge;
using hiltest::Child;
using hiltest::FirmwarePeer;
using hiltest::FaultSpec;
using hiltest::PtyPair;
using hiltest::TempDir;

namespace {


// The sim's side of the bus, driven from the test thread.
struct Bus {
  lcm::LCM lcm;
  std::vector<echorig::wheel_cmd_t> cmds;
  std::vector<echorig::controller_status_t> status;
  std::vector<echorig::hil_stats_t> stats;
  std::vector<echorig::hil_boot_t> boots;

  explicit Bus(const std::string& url) : lcm(url) {
    lcm.subscribe(lb::kChannelWheelCmd, &Bus::on_cmd, this);
    lcm.subscribe(lb::kChannelControllerStatus, &Bus::on_status, this);
    lcm.subscribe(echorig::bridge::kChannelHilStats, &Bus::on_stats, this);
    lcm.subscribe(echorig::bridge::kChannelHilBoot, &Bus::on_boot, this);
  }
  void on_cmd(const lcm::ReceiveBuffer*, const std::string&, const echorig::wheel_cmd_t* m) {
    cmds.push_back(*m);
  }
  void on_status(const lcm::ReceiveBuffer*, const std::string&,
                 const echorig::controller_status_t* m) {
    status.push_back(*m);
  }
  void on_stats(const lcm::ReceiveBuffer*, const std::string&, const echorig::hil_stats_t* m) {
    if (!port.empty() && m->port != port) return;  // another test's adapter
    stats.push_back(*m);
  }
  std::string port;  // only HIL_STATS of the adapter on this device
  void on_boot(const lcm::ReceiveBuffer*, const std::string&, const echorig::hil_boot_t* m) {
    boots.push_back(*m);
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
  void spin(double s) {
    spin_until([] { return false; }, s);
  }
  bool running() const { return !stats.empty() && stats.back().state == "running"; }

  void publish_tick(const echorig::SensorFrame& f) {
    echorig::sonar_t s = lb::to_sonar_msg(f);
    echorig::compass_t c = lb::to_compass_msg(f);
    echorig::encoders_t e = lb::to_encoders_msg(f);
    lcm.publish(lb::kChannelSonar, &s);
    lcm.publish(lb::kChannelCompass, &c);
    lcm.publish(lb::kChannelEncoders, &e);
  }
  void publish_finished() {
    echorig::SimEvent ev;
    ev.type = echorig::SimEventType::RunFinished;
    ev.detail = "test";
    echorig::sim_event_t m = lb::to_sim_event_msg(ev);
    lcm.publish(lb::kChannelSimEvent, &m);
  }
  // Publish tick k and wait for its WHEEL_CMD; false on timeout.
  bool tick(int64_t k, double timeout_s = 2.0) {
    publish_tick(hiltest::frame(k));
    return spin_until([&] { return !cmds.empty() && cmds.back().tick == k; }, timeout_s);
  }
};

std::vector<std::string> adapter_argv(const std::string& port, const std::string& url,
                                      std::vector<std::string> extra = {}) {
  std::vector<std::string> v = {ECHORIG_HIL_EXE, "--port", port, "--baud", "115200",
                                "--lcm-url", url, "--stats-period", "0.1",
                                "--retry", "0.1"};
  v.insert(v.end(), extra.begin(), extra.end());
  return v;
}

std::vector<wf_output_t> expected_outputs(int64_t n) {
  wf_params_t p = echorig::to_core_params(echorig::default_scenario());
  wf_state_t st;
  wf_init(&st, &p);
  std::vector<wf_output_t> v;
  for (int64_t k = 0; k < n; ++k) {
    wf_input_t in = echorig::to_core_input(hiltest::frame(k));
    wf_output_t o;
    wf_step(&st, &p, &in, &o);
    v.push_back(o);
  }
  return v;
}

}  // namespace

TEST(HilAdapterPty, RelaysEveryTickBitExactlyAndExitsOnRunFinished) {
  TempDir dir;
  PtyPair pty;
  FirmwarePeer mcu(pty.master());
  const std::string url = hiltest::pick_lcm_url(0);
  Bus bus(url);
  bus.port = pty.slave_path();
  Child hil(adapter_argv(pty.slave_path(), url), dir.file("hil.log"));
  ASSERT_TRUE(bus.spin_until([&] { return bus.running(); }, 10.0)) << hil.log();
  ASSERT_FALSE(bus.boots.empty());
  EXPECT_EQ(bus.boots[0].fw_major, static_cast<int32_t>(FW_VERSION_MAJOR));

  const int64_t n = 100;
  std::vector<wf_output_t> want = expected_outputs(n);
  for (int64_t k = 0; k < n; ++k) {
    ASSERT_TRUE(bus.tick(k)) << "tick " << k << "\n" << hil.log();
    const echorig::wheel_cmd_t& c = bus.cmds.back();
    ASSERT_EQ(c.utime, hiltest::frame(k).utime);
    ASSERT_EQ(c.left_pulse_us, want[static_cast<size_t>(k)].left_pulse_us) << "tick " << k;
    ASSERT_EQ(c.right_pulse_us, want[static_cast<size_t>(k)].right_pulse_us) << "tick " << k;
  }
  mcu.with_mcu([&](hiltest::FirmwareMcu& m) {
    EXPECT_EQ(m.steps(), static_cast<uint32_t>(n));
    EXPECT_TRUE(hiltest::same(m.params(), echorig::to_core_params(echorig::default_scenario())));
  });
  bus.spin(0.25);
  EXPECT_EQ(bus.cmds.size(), static_cast<size_t>(n));
  EXPECT_EQ(bus.status.size(), static_cast<size_t>(n));
  const echorig::hil_stats_t& st = bus.stats.back();
  EXPECT_EQ(st.answered, n);
  EXPECT_EQ(st.no_answer, 0);
  EXPECT_EQ(st.resyncs, 0);
  // A retry (answer later than 30 ms on a loaded machine) is no sample.
  EXPECT_GE(st.latency_samples, n * 9 / 10);
  EXPECT_GT(st.latency_median_us, 0.0);
  EXPECT_LT(st.latency_median_us, 50000.0);

  bus.publish_finished();
  EXPECT_EQ(hil.wait(5.0), 0) << hil.log();
  EXPECT_NE(hil.log().find("RUN_FINISHED"), std::string::npos);
}

TEST(HilAdapterPty, SurvivesMissingDeviceUnplugAndMcuReset) {
  TempDir dir;
  const std::string link = dir.file("ttyHIL");  // stable name, like /dev/ttyUSB0
  const std::string url = hiltest::pick_lcm_url(1);
  Bus bus(url);
  bus.port = link;
  Child hil(adapter_argv(link, url), dir.file("hil.log"));

  // 1. The device is missing at start: the adapter waits and says so.
  bus.spin(0.6);
  ASSERT_TRUE(hil.running());
  EXPECT_NE(hil.log().find("cannot open"), std::string::npos) << hil.log();
  auto pty = std::make_unique<PtyPair>();
  ASSERT_EQ(::symlink(pty->slave_path().c_str(), link.c_str()), 0);
  auto mcu = std::make_unique<FirmwarePeer>(pty->master());
  ASSERT_TRUE(bus.spin_until([&] { return bus.running(); }, 10.0)) << hil.log();
  int64_t k = 0;
  for (; k < 10; ++k) ASSERT_TRUE(bus.tick(k)) << hil.log();

  // 2. Unplugged mid-run: the pty disappears, comes back later.
  mcu.reset();  // (unique_ptr::reset) the MCU is gone
  pty->close();
  ::unlink(link.c_str());
  ASSERT_TRUE(bus.spin_until([&] { return !bus.running(); }, 5.0));
  EXPECT_TRUE(hil.running());
  bus.publish_tick(hiltest::frame(k++));  // a tick while unplugged: not answered
  bus.spin(0.3);
  pty = std::make_unique<PtyPair>();
  ASSERT_EQ(::symlink(pty->slave_path().c_str(), link.c_str()), 0);
  mcu = std::make_unique<FirmwarePeer>(pty->master());  // powered up again
  ASSERT_TRUE(bus.spin_until([&] { return bus.running(); }, 10.0)) << hil.log();
  for (int i = 0; i < 10; ++i, ++k) ASSERT_TRUE(bus.tick(k)) << hil.log();

  // 3. The MCU resets (watchdog) mid-run and announces itself.
  size_t boots_before = bus.boots.size();
  bus.spin(1.2);  // let its uptime grow past the last STATUS
  mcu->reset(HIL_RESET_WATCHDOG);
  ASSERT_TRUE(bus.spin_until([&] { return bus.boots.size() > boots_before &&
                                          bus.boots.back().is_reset; }, 5.0))
      << hil.log();
  EXPECT_EQ(bus.boots.back().reset_cause_text, "watchdog");
  // Running again with the third parameter load (stats published after it).
  ASSERT_TRUE(bus.spin_until([&] { return bus.running() && bus.stats.back().params_loads >= 3; },
                             5.0));
  for (int i = 0; i < 10; ++i, ++k) ASSERT_TRUE(bus.tick(k)) << hil.log();
  mcu->with_mcu([&](hiltest::FirmwareMcu& m) {
    EXPECT_TRUE(m.params_set());
    EXPECT_TRUE(hiltest::same(m.params(), echorig::to_core_params(echorig::default_scenario())));
  });

  bus.spin(0.25);
  const echorig::hil_stats_t st = bus.stats.back();
  EXPECT_GE(st.reconnects, 1);
  EXPECT_GE(st.mcu_resets, 1);
  EXPECT_GE(st.params_loads, 3);
  EXPECT_EQ(st.answered, 30);

  hil.signal(SIGTERM);
  EXPECT_EQ(hil.wait(5.0), 0) << hil.log();
  const std::string log = hil.log();
  EXPECT_NE(log.find("cannot open"), std::string::npos) << log;
  EXPECT_NE(log.find("lost ("), std::string::npos) << log;
  EXPECT_NE(log.find("MCU reset (cause: watchdog"), std::string::npos) << log;
  ::unlink(link.c_str());
}

TEST(HilAdapterPty, OnePercentFaultyLineStillAnswersAndNeverForwardsGarbage) {
  TempDir dir;
  PtyPair pty;
  FaultSpec f;
  f.drop = 0.005;
  f.corrupt = 0.005;
  f.seed = 2026;
  FirmwarePeer mcu(pty.master(), f);
  const std::string url = hiltest::pick_lcm_url(2);
  Bus bus(url);
  bus.port = pty.slave_path();
  Child hil(adapter_argv(pty.slave_path(), url), dir.file("hil.log"));
  ASSERT_TRUE(bus.spin_until([&] { return bus.running(); }, 15.0)) << hil.log();

  const int64_t n = 300;
  int64_t answered = 0;
  for (int64_t k = 0; k < n; ++k) answered += bus.tick(k, 0.5);
  bus.spin(0.3);
  // Every WHEEL_CMD is exactly what the MCU computed for that tick.
  std::vector<wf_output_t> outs;
  std::vector<uint32_t> ticks;
  mcu.with_mcu([&](hiltest::FirmwareMcu& m) {
    outs = m.outputs;
    ticks = m.output_ticks;
  });
  for (const echorig::wheel_cmd_t& c : bus.cmds) {
    bool found = false;
    for (size_t i = 0; i < ticks.size(); ++i) {
      if (ticks[i] == static_cast<uint32_t>(c.tick)) {
        EXPECT_EQ(c.left_pulse_us, outs[i].left_pulse_us) << "tick " << c.tick;
        EXPECT_EQ(c.right_pulse_us, outs[i].right_pulse_us) << "tick " << c.tick;
        found = true;
      }
    }
    EXPECT_TRUE(found) << "WHEEL_CMD for tick " << c.tick << " the MCU never computed";
  }
  EXPECT_GE(answered, n * 99 / 100) << hil.log();
  EXPECT_GT(mcu.faults_injected(), 0u);
  const echorig::hil_stats_t& st = bus.stats.back();
  EXPECT_GT(st.crc_errors + st.framing_errors, 0);
  EXPECT_GT(st.retries, 0);
  EXPECT_EQ(st.answered, static_cast<int64_t>(bus.cmds.size()));
  std::printf("faulty line: %lld ticks, %lld answered, %llu faults injected, crc %lld, "
              "framing %lld, retries %lld, no answer %lld, latency median %.0f us p99 %.0f us\n",
              static_cast<long long>(n), static_cast<long long>(answered),
              static_cast<unsigned long long>(mcu.faults_injected()),
              static_cast<long long>(st.crc_errors), static_cast<long long>(st.framing_errors),
              static_cast<long long>(st.retries), static_cast<long long>(st.no_answer),
              st.latency_median_us, st.latency_p99_us);
  hil.signal(SIGINT);
  EXPECT_EQ(hil.wait(5.0), 0) << hil.log();
}
