// Unit tests of echorig-hil's link logic (AdapterCore) against the real
// firmware (fw_app on the fake board, firmware_mcu.hpp), in virtual time:
// bring-up and parameter loading, tick relay, retries, lost answers, MCU
// resets, garbage on the line, reconnects, rejected parameters, statistics.
#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <functional>
#include <limits>
#include <string>

#include "../protocol/codec_helpers.hpp"
#include "echorig/control/core_io.hpp"
#include "echorig/hil/adapter_core.hpp"
#include "echorig/fw/fw_app.h"
#include "firmware_mcu.hpp"
#include "test_frames.hpp"

using echorig::SensorFrame;
using echorig::hil::AdapterConfig;
using echorig::hil::AdapterCore;
using echorig::hil::LinkState;
using echorig::hil::LogLine;
using hiltest::FirmwareMcu;
using hiltest::frame;

namespace {

echorig::Scenario test_scenario() {
  echorig::Scenario s = echorig::default_scenario();
  s.controller.target_heading_deg = 123.4;  // differs from wf_params_default
  s.controller.d = 0.12;
  return s;
}

AdapterConfig test_config() {
  AdapterConfig c;
  c.params = echorig::to_core_params(test_scenario());
  c.link = hil_link_params_t{100, 5};
  c.port = "/dev/fake";
  c.baud = 115200;
  return c;
}

// AdapterCore <-> the firmware with a one-way delay, in virtual
// microseconds. The firmware runs a main-loop pass every 100 us step; its
// power-on BOOT is not on the line (the adapter had not opened the port).
struct Harness {
  AdapterCore core;
  FirmwareMcu mcu;
  int64_t now = 0;
  int64_t delay_us = 1000;  // each direction
  bool mcu_alive = true;     // false: powered off (hears, says and does nothing)
  std::function<void(std::vector<uint8_t>&)> pc_to_mcu, mcu_to_pc;  // manglers
  std::deque<std::pair<int64_t, std::vector<uint8_t>>> to_mcu, to_pc;

  std::vector<echorig::bridge::WheelCommand> cmds;
  std::vector<echorig::bridge::ControllerStatus> status;
  std::vector<echorig::bridge::HilBoot> boots;
  std::vector<echorig::bridge::HilStatus> statuses;
  std::vector<echorig::bridge::HilError> errors;
  std::vector<LogLine> logs;
  std::vector<std::vector<uint8_t>> pc_sent;  // every chunk the core wrote

  explicit Harness(AdapterConfig c = test_config()) : core(std::move(c)) {}

  void collect() {
    echorig::hil::Outbox o = core.take_outbox();
    cmds.insert(cmds.end(), o.wheel_cmds.begin(), o.wheel_cmds.end());
    status.insert(status.end(), o.controller_status.begin(), o.controller_status.end());
    boots.insert(boots.end(), o.boots.begin(), o.boots.end());
    statuses.insert(statuses.end(), o.statuses.begin(), o.statuses.end());
    errors.insert(errors.end(), o.errors.begin(), o.errors.end());
    logs.insert(logs.end(), o.logs.begin(), o.logs.end());
  }

  void step() {
    std::vector<uint8_t> tx = core.take_tx();
    if (!tx.empty()) {
      pc_sent.push_back(tx);
      if (pc_to_mcu) pc_to_mcu(tx);
      to_mcu.emplace_back(now + delay_us, tx);
    }
    while (!to_mcu.empty() && to_mcu.front().first <= now) {
      std::vector<uint8_t> b = std::move(to_mcu.front().second);
      to_mcu.pop_front();
      if (mcu_alive) mcu_sent(mcu.feed(mcu_clock(), b.data(), b.size()));
    }
    if (mcu_alive) mcu_sent(mcu.poll(mcu_clock()));
    while (!to_pc.empty() && to_pc.front().first <= now) {
      std::vector<uint8_t> b = std::move(to_pc.front().second);
      to_pc.pop_front();
      core.on_serial_bytes(b.data(), b.size(), now);
    }
    if (now >= core.next_deadline_us()) core.on_timer(now);
    collect();
  }

  // Run for `us` of virtual time in 100 us steps.
  void run(int64_t us) {
    int64_t end = now + us;
    while (now < end) {
      step();
      now += 100;
    }
    step();
  }

  uint32_t mcu_clock() const { return static_cast<uint32_t>(now); }
  void mcu_sent(std::vector<uint8_t> r) {
    if (r.empty()) return;
    if (mcu_to_pc) mcu_to_pc(r);
    to_pc.emplace_back(now + delay_us, std::move(r));
  }
  // Bytes on the MCU -> PC line that the firmware did not send (garbage).
  void mcu_says(const std::vector<uint8_t>& b) { to_pc.emplace_back(now + delay_us, b); }
  // The MCU resets now (its BOOT goes on the line unless lose_boot).
  void reset_mcu(uint8_t cause, bool lose_boot = false) {
    std::vector<uint8_t> boot = mcu.reset(cause, mcu_clock());
    if (!lose_boot) mcu_sent(std::move(boot));
  }

  bool logged(const std::string& needle) const {
    for (const LogLine& l : logs) {
      if (l.text.find(needle) != std::string::npos) return true;
    }
    return false;
  }
  int count_logs(const std::string& needle) const {
    int n = 0;
    for (const LogLine& l : logs) n += l.text.find(needle) != std::string::npos;
    return n;
  }

  void bring_up() {
    core.on_connected(now);
    run(20000 + 14 * delay_us);  // HELLO, BOOT, 6 x (PARAMS, ACK)
    ASSERT_EQ(core.state(), LinkState::Running);
  }
};

// The outputs the control core gives for ticks 0..n-1 with these params.
std::vector<wf_output_t> expected_outputs(const wf_params_t& p, int64_t n) {
  wf_state_t st;
  wf_init(&st, &p);
  std::vector<wf_output_t> v;
  for (int64_t k = 0; k < n; ++k) {
    wf_input_t in = echorig::to_core_input(frame(k));
    wf_output_t o;
    wf_step(&st, &p, &in, &o);
    v.push_back(o);
  }
  return v;
}

}  // namespace

TEST(HilAdapterCore, BringUpLoadsScenarioParamsAndRelaysEveryTick) {
  Harness h;
  h.core.on_connected(0);
  EXPECT_EQ(h.core.state(), LinkState::WaitBoot);
  h.run(30000);
  ASSERT_EQ(h.core.state(), LinkState::Running);
  EXPECT_EQ(h.mcu.hellos, 1u);
  EXPECT_EQ(h.mcu.params_applied, 1u);
  EXPECT_TRUE(hiltest::same(h.mcu.params(), test_config().params));
  EXPECT_EQ(h.mcu.link().period_ms, 100);
  EXPECT_EQ(h.mcu.link().stale_periods, 5);
  ASSERT_EQ(h.boots.size(), 1u);
  EXPECT_EQ(h.boots[0].fw_major, static_cast<int32_t>(FW_VERSION_MAJOR));
  EXPECT_EQ(h.boots[0].board, HIL_BOARD_POSIX);
  EXPECT_EQ(h.boots[0].reset_cause_text, "power-on");
  EXPECT_FALSE(h.boots[0].is_reset);
  EXPECT_TRUE(h.logged("link up"));

  const int64_t n = 60;
  std::vector<wf_output_t> want = expected_outputs(test_config().params, n);
  for (int64_t k = 0; k < n; ++k) {
    h.core.on_sensor_frame(frame(k), h.now);
    h.run(5000);
    ASSERT_EQ(h.cmds.size(), static_cast<size_t>(k + 1)) << "tick " << k;
    const echorig::bridge::WheelCommand& c = h.cmds.back();
    EXPECT_EQ(c.tick, k);
    EXPECT_EQ(c.utime, frame(k).utime);
    EXPECT_EQ(c.cmd.left_pulse_us, want[static_cast<size_t>(k)].left_pulse_us) << "tick " << k;
    EXPECT_EQ(c.cmd.right_pulse_us, want[static_cast<size_t>(k)].right_pulse_us) << "tick " << k;
    const echorig::bridge::ControllerStatus& s = h.status.back();
    EXPECT_EQ(s.tick, k);
    EXPECT_EQ(s.step, want[static_cast<size_t>(k)].step);
    EXPECT_EQ(s.events, want[static_cast<size_t>(k)].events);
    EXPECT_FLOAT_EQ(static_cast<float>(s.e_k_m), static_cast<float>(want[static_cast<size_t>(k)].e_k_mm) / 1000.0f);
    EXPECT_FALSE(s.sensors_stale);
  }
  echorig::bridge::HilStats st = h.core.stats();
  EXPECT_EQ(st.state, "running");
  EXPECT_EQ(st.sensor_ticks, n);
  EXPECT_EQ(st.answered, n);
  EXPECT_EQ(st.tx_sensor, n);
  EXPECT_EQ(st.rx_command, n);
  EXPECT_EQ(st.retries, 0);
  EXPECT_EQ(st.no_answer, 0);
  EXPECT_EQ(st.resyncs, 0);
  EXPECT_EQ(st.params_loads, 1);
  EXPECT_EQ(st.tx_params, 6);  // SCALARS, LEFT, RIGHT, LINK, EXT, APPLY
  EXPECT_EQ(st.rx_ack, 6);
  EXPECT_EQ(st.latency_samples, n);
  // 1 ms each way in 100 us steps: every round trip is 2.0-2.1 ms.
  EXPECT_GE(st.latency_median_us, 2000.0);
  EXPECT_LE(st.latency_max_us, 2100.0);
  EXPECT_EQ(h.mcu.steps(), static_cast<uint32_t>(n));
  // Wire bytes PC -> MCU per tick: exactly one SENSOR frame.
  EXPECT_EQ(h.pc_sent.back().size(), HIL_WIRE_LEN(HIL_LEN_SENSOR));
}

TEST(HilAdapterCore, HelloRepeatsUntilTheMcuBootsAndTicksWaitMeanwhile) {
  Harness h;
  h.mcu_alive = false;
  h.core.on_connected(0);
  h.run(3500000);
  EXPECT_EQ(h.core.state(), LinkState::WaitBoot);
  int hellos = 0;
  for (const auto& c : h.pc_sent) hellos += c.size() == HIL_WIRE_LEN(0);
  EXPECT_EQ(hellos, 4);  // t = 0, 1, 2, 3 s
  EXPECT_EQ(h.count_logs("waiting for BOOT"), 1);
  h.core.on_sensor_frame(frame(0), h.now);
  h.core.on_sensor_frame(frame(1), h.now);
  h.run(1000);
  EXPECT_EQ(h.core.stats().not_ready, 2);
  EXPECT_EQ(h.count_logs("link not up"), 1);
  EXPECT_TRUE(h.cmds.empty());
  h.mcu_alive = true;  // power on: its BOOT starts the loading
  h.reset_mcu(HIL_RESET_POWER_ON);
  h.run(1100000);
  EXPECT_EQ(h.core.state(), LinkState::Running);
  h.core.on_sensor_frame(frame(2), h.now);
  h.run(5000);
  ASSERT_EQ(h.cmds.size(), 1u);
  EXPECT_EQ(h.cmds[0].tick, 2);
}

TEST(HilAdapterCore, NoAnswerIsRetriedThenGivenUpWithALogLine) {
  Harness h;
  h.bring_up();
  h.mcu.lose_sensors = true;
  const int64_t timeout = h.core.answer_timeout_us();
  EXPECT_EQ(timeout, 30000);  // 4 x 4.95 ms < 30 ms floor at 115200
  const int retries = h.core.sensor_retries();
  EXPECT_EQ(retries, 7);      // 2.5 x 100 ms / 30 ms - 1
  h.core.on_sensor_frame(frame(0), h.now);
  h.run((retries + 1) * timeout + 5000);
  EXPECT_TRUE(h.cmds.empty());
  EXPECT_EQ(h.mcu.sensors, static_cast<uint32_t>(retries + 1));  // first try + retries
  EXPECT_EQ(h.mcu.steps(), 0u);
  echorig::bridge::HilStats st = h.core.stats();
  EXPECT_EQ(st.retries, retries);
  EXPECT_EQ(st.no_answer, 1);
  EXPECT_TRUE(h.logged("tick 0: no COMMAND from the MCU"));
  h.mcu.lose_sensors = false;
  h.core.on_sensor_frame(frame(1), h.now);
  h.run(5000);
  ASSERT_EQ(h.cmds.size(), 1u);
  EXPECT_EQ(h.cmds[0].tick, 1);
}

TEST(HilAdapterCore, LostCommandIsRecoveredByARepeatWithoutASecondStep) {
  Harness h;
  h.bring_up();
  int drop = 1;
  h.mcu_to_pc = [&](std::vector<uint8_t>& b) {
    if (drop-- > 0) b.clear();  // the first COMMAND never arrives
  };
  h.core.on_sensor_frame(frame(0), h.now);
  h.run(h.core.answer_timeout_us() + 5000);
  ASSERT_EQ(h.cmds.size(), 1u);
  std::vector<wf_output_t> want = expected_outputs(test_config().params, 1);
  EXPECT_EQ(h.cmds[0].cmd.left_pulse_us, want[0].left_pulse_us);
  EXPECT_EQ(h.mcu.steps(), 1u);
  EXPECT_EQ(h.mcu.repeats, 1u);
  echorig::bridge::HilStats st = h.core.stats();
  EXPECT_EQ(st.retries, 1);
  EXPECT_EQ(st.answered, 1);
  EXPECT_EQ(st.latency_samples, 0);  // retried ticks are not latency samples
}

TEST(HilAdapterCore, McuResetMidRunIsLoggedAndParamsAreReloaded) {
  Harness h;
  h.bring_up();
  for (int64_t k = 0; k < 5; ++k) {
    h.core.on_sensor_frame(frame(k), h.now);
    h.run(5000);
  }
  h.run(2000000);  // MCU uptime grows; its STATUS heartbeats tell the adapter
  ASSERT_EQ(h.statuses.size(), 2u);  // one a second
  EXPECT_GE(h.statuses.back().uptime_ms, 2000);
  EXPECT_TRUE(h.statuses.back().flags & HIL_FLAG_PARAMS_SET);
  EXPECT_TRUE(h.statuses.back().flags & HIL_FLAG_STALE);  // no ticks for 2 s
  EXPECT_TRUE(h.logged("MCU error: stale"));
  h.reset_mcu(HIL_RESET_WATCHDOG);
  h.run(30000);
  EXPECT_EQ(h.core.state(), LinkState::Running);
  ASSERT_EQ(h.boots.size(), 2u);
  EXPECT_TRUE(h.boots[1].is_reset);
  EXPECT_EQ(h.boots[1].reset_cause, HIL_RESET_WATCHDOG);
  EXPECT_EQ(h.boots[1].reset_cause_text, "watchdog");
  EXPECT_TRUE(h.logged("MCU reset (cause: watchdog"));
  EXPECT_EQ(h.mcu.params_applied, 2u);
  EXPECT_TRUE(hiltest::same(h.mcu.params(), test_config().params));
  echorig::bridge::HilStats st = h.core.stats();
  EXPECT_EQ(st.mcu_resets, 1);
  EXPECT_EQ(st.params_loads, 2);
  h.core.on_sensor_frame(frame(5), h.now);
  h.run(5000);
  EXPECT_EQ(h.cmds.back().tick, 5);
}

TEST(HilAdapterCore, ResetWhoseBootWasLostIsCaughtByTheMissingParamsFlag) {
  Harness h;
  h.bring_up();
  h.core.on_sensor_frame(frame(0), h.now);
  h.run(5000);
  h.reset_mcu(HIL_RESET_BROWN_OUT, /*lose_boot=*/true);
  h.core.on_sensor_frame(frame(1), h.now);
  h.run(30000);
  EXPECT_TRUE(h.logged("without our parameters"));
  EXPECT_EQ(h.cmds.size(), 1u) << "an answer computed with the MCU's defaults was forwarded";
  EXPECT_EQ(h.core.state(), LinkState::Running);
  EXPECT_EQ(h.mcu.params_applied, 2u);
  EXPECT_TRUE(h.mcu.params_set());
}

TEST(HilAdapterCore, GarbageAndTruncatedFramesAreCountedAndLoggedAtMostOncePerSecond) {
  Harness h;
  h.bring_up();
  hiltest::Rng rng(5);
  int64_t k = 0;
  for (int i = 0; i < 40; ++i) {  // 4 s
    std::vector<uint8_t> junk;
    for (int j = 0; j < 30; ++j) junk.push_back(rng.byte());
    junk.push_back(0);
    std::vector<uint8_t> trunc = hiltest::status_frame_bytes(static_cast<uint32_t>(h.now / 1000));
    trunc.resize(trunc.size() / 2);  // a truncated STATUS
    trunc.push_back(0);
    h.mcu_says(junk);
    h.mcu_says(trunc);
    h.core.on_sensor_frame(frame(k++), h.now);
    h.run(100000);
  }
  echorig::bridge::HilStats st = h.core.stats();
  EXPECT_EQ(st.answered, 40);
  EXPECT_GT(st.crc_errors + st.framing_errors, 40);
  EXPECT_EQ(st.resyncs, st.crc_errors + st.framing_errors + st.version_errors +
                            st.type_errors + st.length_errors);
  int lines = h.count_logs("bad frame");
  EXPECT_GE(lines, 3);
  EXPECT_LE(lines, 5);
}

TEST(HilAdapterCore, ReconnectToAnMcuThatKeptRunningNeedsNoReload) {
  Harness h;
  h.bring_up();
  h.core.on_sensor_frame(frame(0), h.now);
  h.run(5000);
  h.core.on_disconnected(h.now, "Input/output error");
  h.collect();
  EXPECT_EQ(h.core.state(), LinkState::Disconnected);
  EXPECT_TRUE(h.logged("lost (Input/output error): reconnecting"));
  h.core.on_sensor_frame(frame(1), h.now);  // ticks while unplugged: not sent
  h.run(500000);
  h.core.on_connected(h.now);
  h.run(20000);
  EXPECT_EQ(h.core.state(), LinkState::Running);
  EXPECT_EQ(h.mcu.params_applied, 1u);
  EXPECT_TRUE(h.logged("kept its parameters"));
  echorig::bridge::HilStats st = h.core.stats();
  EXPECT_EQ(st.reconnects, 1);
  EXPECT_EQ(st.not_ready, 1);
  h.core.on_sensor_frame(frame(2), h.now);
  h.run(5000);
  EXPECT_EQ(h.cmds.back().tick, 2);
}

TEST(HilAdapterCore, RejectedParamsAreLoggedAndRetriedNotRun) {
  AdapterConfig c = test_config();
  c.params.wall_side = 7;  // wf_params_check fails on the MCU
  Harness h(c);
  h.core.on_connected(0);
  h.run(30000);
  EXPECT_NE(h.core.state(), LinkState::Running);
  EXPECT_TRUE(h.logged("MCU rejected PARAMS part 5: params-invalid"));
  h.run(1100000);
  EXPECT_GE(h.count_logs("MCU rejected"), 2);  // retried after the HELLO period
  EXPECT_EQ(h.mcu.params_applied, 0u);
}

TEST(HilAdapterCore, UnexpectedFrameTypesFromTheMcuAreCounted) {
  Harness h;
  h.bring_up();
  uint8_t w[HIL_MAX_WIRE];
  wf_input_t in = echorig::to_core_input(frame(0));
  size_t n = hil_encode_sensor(&in, w, sizeof w);  // SENSOR is PC -> MCU only
  h.mcu_says(std::vector<uint8_t>(w, w + n));
  ::hil_error_t e{HIL_E_STALE, 5, 17};
  n = hil_encode_error(&e, w, sizeof w);
  h.mcu_says(std::vector<uint8_t>(w, w + n));
  h.run(5000);
  EXPECT_EQ(h.core.stats().unexpected, 1);
  ASSERT_EQ(h.errors.size(), 1u);
  EXPECT_EQ(h.errors[0].text, "stale");
  EXPECT_EQ(h.errors[0].tick, 17);
  EXPECT_TRUE(h.logged("MCU error: stale"));
}

TEST(HilAdapterCore, LatencySummaryAndNames) {
  std::vector<int64_t> v;
  for (int i = 1; i <= 200; ++i) v.push_back(i * 10);
  echorig::hil::LatencySummary s = echorig::hil::summarize_latency(v);
  EXPECT_EQ(s.samples, 200);
  EXPECT_DOUBLE_EQ(s.median_us, 1005.0);
  EXPECT_DOUBLE_EQ(s.p99_us, 1980.0);
  EXPECT_DOUBLE_EQ(s.max_us, 2000.0);
  EXPECT_EQ(echorig::hil::summarize_latency({}).samples, 0);
  EXPECT_EQ(echorig::hil::reset_cause_text(0), "unknown");
  EXPECT_EQ(echorig::hil::reset_cause_text(HIL_RESET_POWER_ON | HIL_RESET_BROWN_OUT),
            "power-on+brown-out");
  EXPECT_EQ(echorig::hil::wire_time_us(57, 115200), 4947);
  EXPECT_STREQ(echorig::hil::hil_error_text(HIL_E_CRC), "crc");
}

TEST(HilAdapterCore, SupersededTickStillPublishedWhenItsAnswerComesInTime) {
  // Real-time mode with a sim catching up: tick 1 arrives 5 ms after tick 0,
  // before tick 0's answer (20 ms round trip). Both answers are published;
  // nothing is counted as lost.
  Harness h;
  h.delay_us = 10000;
  h.bring_up();
  h.core.on_sensor_frame(frame(0), h.now);
  h.run(5000);
  h.core.on_sensor_frame(frame(1), h.now);
  h.run(60000);
  ASSERT_EQ(h.cmds.size(), 2u);
  EXPECT_EQ(h.cmds[0].tick, 0);
  EXPECT_EQ(h.cmds[1].tick, 1);
  echorig::bridge::HilStats st = h.core.stats();
  EXPECT_EQ(st.answered, 2);
  EXPECT_EQ(st.no_answer, 0);
  EXPECT_EQ(st.retries, 0);
  // A superseded tick the MCU never answers is given up (once) after the
  // answer timeout, while the newest tick is still answered.
  h.mcu.lose_sensors = true;
  h.core.on_sensor_frame(frame(2), h.now);
  h.run(15000);  // tick 2 was lost on the line (10 ms)
  h.mcu.lose_sensors = false;
  h.core.on_sensor_frame(frame(3), h.now);
  h.run(100000);
  ASSERT_EQ(h.cmds.size(), 3u);
  EXPECT_EQ(h.cmds[2].tick, 3);
  st = h.core.stats();
  EXPECT_EQ(st.no_answer, 1);
  EXPECT_TRUE(h.logged("tick 2: no COMMAND"));
}

// Lockstep (the device is an emulated board whose time advances only with
// the frames sent to it): a tick that comes before the link is up is sent
// when it is up; a slow answer is waited for (no re-send, nothing given up,
// no deadline at all); a tick the MCU lost to a reset is sent again after
// the reload, so the sim still gets exactly that tick's answer.
TEST(HilAdapterCore, LockstepWaitsForEveryAnswerInEmulatedTimeOnly) {
  AdapterConfig cfg = test_config();
  cfg.lockstep = true;
  Harness h(cfg);
  h.core.on_connected(h.now);
  h.core.on_sensor_frame(frame(0), h.now);  // the link is not up yet
  h.run(20000 + 12 * h.delay_us);
  ASSERT_EQ(h.core.state(), LinkState::Running);
  h.run(5000);
  ASSERT_EQ(h.cmds.size(), 1u) << "the tick held during bring-up was not sent";
  EXPECT_EQ(h.cmds[0].tick, 0);

  h.delay_us = 3000000;  // a host stalled for seconds
  h.core.on_sensor_frame(frame(1), h.now);
  h.run(1000);
  EXPECT_EQ(h.core.next_deadline_us(), std::numeric_limits<int64_t>::max());
  h.run(7000000);
  ASSERT_EQ(h.cmds.size(), 2u);
  EXPECT_EQ(h.cmds[1].tick, 1);
  echorig::bridge::HilStats st = h.core.stats();
  EXPECT_EQ(st.retries, 0);
  EXPECT_EQ(st.no_answer, 0);
  EXPECT_EQ(st.tx_sensor, 2);

  h.delay_us = 1000;
  h.run(3100000);  // what is still on the stalled line arrives
  h.reset_mcu(HIL_RESET_WATCHDOG);  // SENSOR 2 meets an MCU back at its defaults
  h.core.on_sensor_frame(frame(2), h.now);
  h.run(50000);
  EXPECT_EQ(h.core.state(), LinkState::Running);
  ASSERT_EQ(h.cmds.size(), 3u) << "the tick lost to the reset was not sent again";
  EXPECT_EQ(h.cmds[2].tick, 2);
  // Computed with the scenario's parameters on a fresh run (APPLY restarts
  // the controller), never with the defaults the MCU woke up with.
  const wf_params_t p = test_config().params;
  wf_state_t fresh;
  wf_init(&fresh, &p);
  const wf_input_t in = echorig::to_core_input(frame(2));
  wf_output_t want;
  wf_step(&fresh, &p, &in, &want);
  EXPECT_EQ(h.cmds[2].cmd.left_pulse_us, want.left_pulse_us);
  EXPECT_EQ(h.cmds[2].cmd.right_pulse_us, want.right_pulse_us);
  st = h.core.stats();
  EXPECT_EQ(st.no_answer, 0);
  EXPECT_EQ(st.params_loads, 2);
}
