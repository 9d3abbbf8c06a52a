// Host tests of the firmware application (HIL mode) on the fake board.
#include <gtest/gtest.h>

#include <initializer_list>
#include <random>

#include "echorig/control/wallfollow.h"
#include "echorig/fw/fw_app.h"
#include "link_util.hpp"

using fwtest::Frame;
using fwtest::Link;

namespace {

class FwApp : public ::testing::Test {
 protected:
  void SetUp() override { fake::reset(); }
  void start(uint8_t cause = BOARD_RESET_POWER_ON) {
    fake::board().reset_cause = cause;
    fw_app_init(&app, HIL_BOARD_ATMEGA162);
  }
  // n main-loop passes, dt_us of fake time between them
  void run(int n = 1, uint32_t dt_us = 100) {
    for (int i = 0; i < n; ++i) {
      fw_app_poll(&app);
      fake::board().now_us += dt_us;
    }
  }
  static wf_input_t input(uint32_t tick, std::mt19937& rng) {
    wf_input_t in{};
    in.tick = tick;
    // echoes beyond the default front guard (0.12 m = 720 us), which would
    // make a hit of nearly every tick and soon the hit bound's safe stop
    std::uniform_int_distribution<int> echo(800, 25000), coin(0, 4), az(0, 3599);
    for (auto& e : in.echo_us) e = coin(rng) == 0 ? WF_NO_ECHO : static_cast<uint16_t>(echo(rng));
    in.azimuth_ddeg = static_cast<uint16_t>(az(rng));
    in.left_ticks = static_cast<int32_t>(tick * 3);
    in.right_ticks = static_cast<int32_t>(tick * 3 + 1);
    return in;
  }
  // Sends the PARAMS parts in order; each must be acknowledged, once, as
  // applied (call under ASSERT_NO_FATAL_FAILURE).
  void apply_params(const wf_params_t& p, const hil_link_params_t& lk,
                    std::initializer_list<uint8_t> parts) {
    for (uint8_t part : parts) {
      fwtest::send_params_part(&p, &lk, part);
      run(1);
      auto acks = fwtest::of_type(link.take(), HIL_T_ACK);
      ASSERT_EQ(acks.size(), 1u) << "part " << int(part);
      hil_ack_t a{};
      hil_frame_t f = acks[0].view();
      ASSERT_EQ(hil_unpack_ack(&f, &a), HIL_OK);
      EXPECT_EQ(a.part, part);
      ASSERT_EQ(a.code, HIL_OK) << "part " << int(part);
    }
  }
  hil_command_t exchange(const wf_input_t& in) {
    fwtest::send_sensor(in);
    run(2);
    auto cmds = fwtest::of_type(link.take(), HIL_T_COMMAND);
    EXPECT_EQ(cmds.size(), 1u) << "tick " << in.tick;
    hil_command_t c{};
    if (!cmds.empty()) {
      hil_frame_t f = cmds.back().view();
      EXPECT_EQ(hil_unpack_command(&f, &c), HIL_OK);
    }
    return c;
  }
  fw_app_t app{};
  Link link;
};

TEST_F(FwApp, BootIsSentFirstWithResetCauseAndServosStopped) {
  start(BOARD_RESET_WATCHDOG);
  auto frames = link.take();
  ASSERT_FALSE(frames.empty());
  ASSERT_EQ(frames.front().type, HIL_T_BOOT);
  hil_boot_t b{};
  hil_frame_t f = frames.front().view();
  ASSERT_EQ(hil_unpack_boot(&f, &b), HIL_OK);
  EXPECT_EQ(b.reset_cause, HIL_RESET_WATCHDOG);
  EXPECT_EQ(b.board, HIL_BOARD_ATMEGA162);
  EXPECT_EQ(b.protocol_version, HIL_PROTOCOL_VERSION);
  EXPECT_EQ(b.fw_major, FW_VERSION_MAJOR);
  EXPECT_EQ(b.flags & HIL_FLAG_PARAMS_SET, 0);
  EXPECT_EQ(b.stale_timeout_ms, FW_DEFAULT_PERIOD_MS * FW_DEFAULT_STALE_PERIODS);
  EXPECT_EQ(fake::board().servo_left, 1500);
  EXPECT_EQ(fake::board().servo_right, 1500);
  // still stopped while no SENSOR arrives, and the watchdog is kicked
  run(200, 1000);
  EXPECT_EQ(fake::board().servo_left, 1500);
  EXPECT_EQ(fake::board().servo_right, 1500);
  EXPECT_GE(fake::board().wdt_kicks, 200u);
}

TEST_F(FwApp, BootRepeatsUntilParamsAndAnswersHello) {
  start();
  link.take();
  run(25, 100000);  // 2.5 s
  auto boots = fwtest::of_type(link.take(), HIL_T_BOOT);
  EXPECT_GE(boots.size(), 2u);
  EXPECT_LE(boots.size(), 3u);
  fwtest::send_hello();
  run(1);
  EXPECT_EQ(fwtest::of_type(link.take(), HIL_T_BOOT).size(), 1u);
}

TEST_F(FwApp, SensorFramesGiveTheSameCommandsAsWfStep) {
  start();
  link.take();
  wf_params_t p;
  wf_params_default(&p);
  wf_state_t ref;
  wf_init(&ref, &p);
  std::mt19937 rng(7);
  int moving = 0;
  for (uint32_t k = 1; k <= 300; ++k) {
    wf_input_t in = input(k, rng);
    wf_output_t want;
    wf_step(&ref, &p, &in, &want);
    hil_command_t got = exchange(in);
    ASSERT_EQ(got.tick, k);
    ASSERT_EQ(got.out.left_pulse_us, want.left_pulse_us) << "tick " << k;
    ASSERT_EQ(got.out.right_pulse_us, want.right_pulse_us) << "tick " << k;
    ASSERT_EQ(got.out.step, want.step);
    ASSERT_EQ(got.out.events, want.events);
    ASSERT_EQ(got.out.e_k_mm, want.e_k_mm);
    ASSERT_EQ(got.out.v1_mrad_s, want.v1_mrad_s);
    ASSERT_EQ(got.out.v2_mrad_s, want.v2_mrad_s);
    ASSERT_EQ(fake::board().servo_left, want.left_pulse_us);
    ASSERT_EQ(fake::board().servo_right, want.right_pulse_us);
    EXPECT_EQ(got.flags & (HIL_FLAG_STALE | HIL_FLAG_REPEAT), 0);
    if (want.left_pulse_us != 1500 || want.right_pulse_us != 1500) ++moving;
  }
  EXPECT_GT(moving, 100);  // the comparison covered real motion
  EXPECT_EQ(app.st.steps, 300u);
}

// A pose goal: the firmware runs wf_step_output, answers, then
// wf_step_update (the dead reckoning the next decision reads). A firmware
// that skipped the update, or ran it before the decision, would answer
// with another pose than wf_step's.
TEST_F(FwApp, PoseGoalCommandsEqualWfStep) {
  start();
  link.take();
  wf_params_t p;
  wf_params_default(&p);
  p.goal = WF_GOAL_POINT;
  p.target_x_mm = 400;
  p.target_y_mm = 2500;
  hil_link_params_t lk{FW_DEFAULT_PERIOD_MS, FW_DEFAULT_STALE_PERIODS};
  ASSERT_NO_FATAL_FAILURE(apply_params(p, lk, {HIL_PARAMS_SCALARS, HIL_PARAMS_LEFT,
                                              HIL_PARAMS_RIGHT, HIL_PARAMS_EXT,
                                              HIL_PARAMS_APPLY}));
  wf_state_t ref, stale;  // stale: the decisions alone, never updated
  wf_init(&ref, &p);
  wf_init(&stale, &p);
  std::mt19937 rng(5);
  int differs_without_update = 0;
  for (uint32_t k = 1; k <= 200; ++k) {
    wf_input_t in = input(k, rng);
    in.azimuth_ddeg = static_cast<uint16_t>((k * 7) % 3600);  // a slow turn: the bearing matters
    for (auto& e : in.echo_us) e = WF_NO_ECHO;                // open floor: the approach
    wf_output_t want, alone;
    wf_step(&ref, &p, &in, &want);
    wf_step_output(&stale, &p, &in, &alone);
    hil_command_t got = exchange(in);
    ASSERT_EQ(got.out.left_pulse_us, want.left_pulse_us) << "tick " << k;
    ASSERT_EQ(got.out.right_pulse_us, want.right_pulse_us) << "tick " << k;
    ASSERT_EQ(got.out.step, want.step) << "tick " << k;
    ASSERT_EQ(got.out.events, want.events) << "tick " << k;
    ASSERT_EQ(got.out.v2_mrad_s, want.v2_mrad_s) << "tick " << k;
    if (alone.v2_mrad_s != want.v2_mrad_s || alone.left_pulse_us != want.left_pulse_us)
      ++differs_without_update;
  }
  EXPECT_GT(differs_without_update, 0);  // the update really mattered
}

TEST_F(FwApp, StaleSensorsStopAfterNPeriodsAndRecover) {
  start();
  std::mt19937 rng(3);
  wf_input_t in = input(1, rng);
  for (auto& e : in.echo_us) e = WF_NO_ECHO;  // open space: Step 1 drives
  in.azimuth_ddeg = 0;
  hil_command_t c = exchange(in);
  ASSERT_TRUE(c.out.left_pulse_us != 1500 || c.out.right_pulse_us != 1500);
  const uint16_t l = c.out.left_pulse_us, r = c.out.right_pulse_us;
  link.take();
  // just under 5 x 100 ms: still driving
  uint32_t timeout = fw_app_stale_timeout_us(&app);
  ASSERT_EQ(timeout, 500000u);
  run(48, 10000);  // ~480 ms since the frame
  EXPECT_EQ(fake::board().servo_left, l);
  EXPECT_EQ(fake::board().servo_right, r);
  EXPECT_TRUE(fwtest::of_type(link.take(), HIL_T_ERROR).empty());
  run(4, 10000);  // past 500 ms
  EXPECT_EQ(fake::board().servo_left, 1500);
  EXPECT_EQ(fake::board().servo_right, 1500);
  auto errs = fwtest::of_type(link.take(), HIL_T_ERROR);
  ASSERT_EQ(errs.size(), 1u);
  hil_error_t e{};
  hil_frame_t f = errs[0].view();
  ASSERT_EQ(hil_unpack_error(&f, &e), HIL_OK);
  EXPECT_EQ(e.code, HIL_E_STALE);
  EXPECT_EQ(app.st.stale_stops, 1);
  // stays stopped, one ERROR only
  run(100, 10000);
  EXPECT_EQ(fake::board().servo_left, 1500);
  EXPECT_TRUE(fwtest::of_type(link.take(), HIL_T_ERROR).empty());
  // frames return: driving again
  in.tick = 2;
  c = exchange(in);
  EXPECT_EQ(c.flags & HIL_FLAG_STALE, 0);
  EXPECT_NE(fake::board().servo_left, 1500);
  EXPECT_EQ(fake::board().servo_left, c.out.left_pulse_us);
}

TEST_F(FwApp, ParamsFrameIsAppliedAndLinkPartSetsTheStaleTimeout) {
  start();
  link.take();
  wf_params_t p;
  wf_params_default(&p);
  p.target_az_ddeg = 900;
  p.wall_side = WF_SIDE_LEFT;
  p.step1_v1_mrad_s = 700;
  p.d_mm = 150;
  hil_link_params_t lk{50, 3};
  ASSERT_NO_FATAL_FAILURE(apply_params(p, lk, {HIL_PARAMS_SCALARS, HIL_PARAMS_LEFT,
                                              HIL_PARAMS_RIGHT, HIL_PARAMS_LINK,
                                              HIL_PARAMS_APPLY}));
  EXPECT_EQ(fw_app_stale_timeout_us(&app), 150000u);
  wf_state_t ref;
  wf_init(&ref, &p);
  wf_params_t def;
  wf_params_default(&def);
  wf_state_t ref_def;
  wf_init(&ref_def, &def);
  std::mt19937 rng(11);
  int differs_from_default = 0;
  for (uint32_t k = 1; k <= 100; ++k) {
    wf_input_t in = input(k, rng);
    wf_output_t want, want_def;
    wf_step(&ref, &p, &in, &want);
    wf_step(&ref_def, &def, &in, &want_def);
    hil_command_t got = exchange(in);
    ASSERT_EQ(got.out.left_pulse_us, want.left_pulse_us) << k;
    ASSERT_EQ(got.out.right_pulse_us, want.right_pulse_us) << k;
    EXPECT_NE(got.flags & HIL_FLAG_PARAMS_SET, 0);
    if (want.left_pulse_us != want_def.left_pulse_us ||
        want.right_pulse_us != want_def.right_pulse_us)
      ++differs_from_default;
  }
  EXPECT_GT(differs_from_default, 0);  // the new params really mattered
  // new stale timeout: 3 x 50 ms
  link.take();
  run(16, 10000);
  EXPECT_EQ(fake::board().servo_left, 1500);
  EXPECT_EQ(fwtest::of_type(link.take(), HIL_T_ERROR).size(), 1u);
}

TEST_F(FwApp, BadParamsAreRefused) {
  start();
  link.take();
  wf_params_t p;
  wf_params_default(&p);
  // APPLY before all parts
  fwtest::send_params_part(&p, nullptr, HIL_PARAMS_SCALARS);
  fwtest::send_params_part(nullptr, nullptr, HIL_PARAMS_APPLY);
  run(1);
  auto acks = fwtest::of_type(link.take(), HIL_T_ACK);
  ASSERT_EQ(acks.size(), 2u);
  hil_ack_t a{};
  hil_frame_t f = acks[1].view();
  ASSERT_EQ(hil_unpack_ack(&f, &a), HIL_OK);
  EXPECT_EQ(a.code, HIL_E_PARAMS_INCOMPLETE);
  // while loading, SENSOR is answered with the stop output
  std::mt19937 rng(5);
  wf_input_t in = input(1, rng);
  hil_command_t c = exchange(in);
  EXPECT_EQ(c.out.left_pulse_us, 1500);
  EXPECT_EQ(c.out.step, WF_STEP_STOPPED);
  // invalid values: wf_params_check fails -> NAK, defaults back
  p.wall_side = 7;
  for (uint8_t part : {HIL_PARAMS_SCALARS, HIL_PARAMS_LEFT, HIL_PARAMS_RIGHT})
    fwtest::send_params_part(&p, nullptr, part);
  fwtest::send_params_part(nullptr, nullptr, HIL_PARAMS_APPLY);
  run(1);
  acks = fwtest::of_type(link.take(), HIL_T_ACK);
  ASSERT_EQ(acks.size(), 4u);
  f = acks[3].view();
  ASSERT_EQ(hil_unpack_ack(&f, &a), HIL_OK);
  EXPECT_EQ(a.code, HIL_E_PARAMS_INVALID);
  EXPECT_EQ(a.detail, WF_EPARAM_SIDE);
  wf_params_t def;
  wf_params_default(&def);
  EXPECT_EQ(app.params.wall_side, def.wall_side);
  // bad LINK values
  hil_link_params_t lk{5, 1};
  fwtest::send_params_part(nullptr, &lk, HIL_PARAMS_LINK);
  run(1);
  acks = fwtest::of_type(link.take(), HIL_T_ACK);
  if (!acks.empty()) {  // the codec may already refuse it (NAK either way)
    f = acks[0].view();
    ASSERT_EQ(hil_unpack_ack(&f, &a), HIL_OK);
    EXPECT_NE(a.code, HIL_OK);
  }
  EXPECT_EQ(fw_app_stale_timeout_us(&app), 500000u);
}

TEST_F(FwApp, RepeatedTickIsAnsweredWithoutSteppingAndOldTickIgnored) {
  start();
  std::mt19937 rng(9);
  wf_input_t in5 = input(5, rng);
  hil_command_t first = exchange(in5);
  hil_command_t again = exchange(in5);
  EXPECT_EQ(again.tick, 5u);
  EXPECT_NE(again.flags & HIL_FLAG_REPEAT, 0);
  EXPECT_EQ(again.out.left_pulse_us, first.out.left_pulse_us);
  EXPECT_EQ(app.st.steps, 1u);
  wf_input_t in3 = input(3, rng);
  fwtest::send_sensor(in3);
  run(1);
  auto frames = link.take();
  EXPECT_TRUE(fwtest::of_type(frames, HIL_T_COMMAND).empty());
  auto errs = fwtest::of_type(frames, HIL_T_ERROR);
  ASSERT_EQ(errs.size(), 1u);
  hil_error_t e{};
  hil_frame_t f = errs[0].view();
  ASSERT_EQ(hil_unpack_error(&f, &e), HIL_OK);
  EXPECT_EQ(e.code, HIL_E_TICK);
  EXPECT_EQ(app.st.steps, 1u);
}

TEST_F(FwApp, GarbageIsCountedAndTheLinkResyncs) {
  start();
  link.take();
  std::mt19937 rng(13);
  const uint8_t junk[] = {0x00, 0x13, 0x37, 0xFF, 0x02, 0x00, 0x05, 0x01, 0x02, 0x00};
  fwtest::push(junk, sizeof junk);
  // a corrupted SENSOR frame (one bit flipped)
  uint8_t buf[HIL_MAX_WIRE];
  wf_input_t bad = input(1, rng);
  size_t n = hil_encode_sensor(&bad, buf, sizeof buf);
  buf[n / 2] ^= 0x10;
  fwtest::push(buf, n);
  wf_input_t good = input(2, rng);
  hil_command_t c = exchange(good);
  EXPECT_EQ(c.tick, 2u);
  EXPECT_EQ(app.st.steps, 1u);
  uint32_t rejected = app.st.crc_errors + app.st.framing_errors + app.st.version_errors +
                      app.st.type_errors + app.st.length_errors;
  EXPECT_GE(rejected, 2u);
  // the STATUS heartbeat reports it
  run(11, 100000);
  auto st = fwtest::of_type(link.take(), HIL_T_STATUS);
  ASSERT_FALSE(st.empty());
  hil_status_t s{};
  hil_frame_t f = st.back().view();
  ASSERT_EQ(hil_unpack_status(&f, &s), HIL_OK);
  EXPECT_EQ(s.steps, 1u);
  EXPECT_EQ(s.last_tick, 2u);
  EXPECT_EQ(s.crc_errors + s.framing_errors + s.version_errors + s.type_errors + s.length_errors,
            rejected);
  EXPECT_GE(s.rx_frames, 1u);
  EXPECT_GE(s.tx_frames, 2u);
}

TEST_F(FwApp, RandomBytesNeverBreakTheLoop) {
  start();
  link.take();
  std::mt19937 rng(99);
  std::uniform_int_distribution<int> byte(0, 255), len(1, 80);
  wf_params_t p;
  wf_params_default(&p);
  wf_state_t ref;
  wf_init(&ref, &p);
  uint32_t tick = 1;
  for (int round = 0; round < 2000; ++round) {
    std::vector<uint8_t> junk(static_cast<size_t>(len(rng)));
    for (auto& b : junk) b = static_cast<uint8_t>(byte(rng));
    fwtest::push(junk.data(), junk.size());
    run(1);
    if (round % 20 == 0) {  // a good frame after the noise is still answered
      const uint8_t zero = 0;
      fwtest::push(&zero, 1);  // close whatever the noise left open
      wf_input_t in = input(tick, rng);
      wf_output_t want;
      wf_step(&ref, &p, &in, &want);
      hil_command_t c = exchange(in);
      ASSERT_EQ(c.tick, tick);
      ASSERT_EQ(c.out.left_pulse_us, want.left_pulse_us);
      ASSERT_EQ(c.out.right_pulse_us, want.right_pulse_us);
      ++tick;
    }
  }
  EXPECT_EQ(app.st.steps, tick - 1);
  EXPECT_GT(app.st.crc_errors + app.st.framing_errors + app.st.length_errors +
                app.st.type_errors + app.st.version_errors,
            100u);
}

TEST_F(FwApp, StatusHeartbeatAboutOncePerSecond) {
  start();
  link.take();
  run(50, 100000);  // 5 s
  auto st = fwtest::of_type(link.take(), HIL_T_STATUS);
  EXPECT_GE(st.size(), 4u);
  EXPECT_LE(st.size(), 5u);
  hil_status_t s{};
  hil_frame_t f = st.back().view();
  ASSERT_EQ(hil_unpack_status(&f, &s), HIL_OK);
  EXPECT_GE(s.uptime_ms, 4000u);
  EXPECT_LE(s.uptime_ms, 5100u);
}

TEST_F(FwApp, FramesInTheWrongDirectionAreRejected) {
  start();
  link.take();
  hil_command_t c{};
  c.tick = 1;
  wf_output_stop(&c.out);
  uint8_t buf[HIL_MAX_WIRE];
  size_t n = hil_encode_command(&c, buf, sizeof buf);
  fwtest::push(buf, n);
  run(1);
  auto errs = fwtest::of_type(link.take(), HIL_T_ERROR);
  ASSERT_EQ(errs.size(), 1u);
  hil_error_t e{};
  hil_frame_t f = errs[0].view();
  ASSERT_EQ(hil_unpack_error(&f, &e), HIL_OK);
  EXPECT_EQ(e.code, HIL_E_DIRECTION);
  EXPECT_EQ(e.detail, HIL_T_COMMAND);
}

TEST_F(FwApp, ReceiveOverrunIsReported) {
  start();
  link.take();
  fake::board().overruns = 3;
  run(1);
  auto errs = fwtest::of_type(link.take(), HIL_T_ERROR);
  ASSERT_EQ(errs.size(), 1u);
  EXPECT_EQ(app.st.overruns, 3);
}

}  // namespace
