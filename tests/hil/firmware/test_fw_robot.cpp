// Robot mode (ECHORIG_FW_ROBOT=1) of the firmware application on the fake
// board: SRF05 schedule on the board's trigger/echo hooks, compass bytes on
// the second UART, one wf_step per control period with COMMAND telemetry.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "echorig/control/wallfollow.h"
#include "echorig/fw/fw_app.h"
#include "link_util.hpp"
#include "nmea_util.hpp"

namespace {

using fwtest::nmea;

void compass(const std::string& s) {
  for (char c : s) fake::board().compass.push_back(static_cast<uint8_t>(c));
}

class FwRobot : public ::testing::Test {
 protected:
  void SetUp() override {
    fake::reset();
    fake::board().now_us = 5000;
    const uint32_t w[6] = {6000, 5400, 1800, 0, 2400, 0};  // 0 = no object
    for (int i = 0; i < 6; ++i) fake::board().echo_width_us[i] = w[i];
    fake::board().enc_left = 120;
    fake::board().enc_right = 118;
    fw_app_init(&app, HIL_BOARD_ATMEGA162);
  }
  // main loop for dur_us, 200 us per pass; a compass sentence every 100 ms
  void run(uint32_t dur_us, bool with_compass) {
    uint32_t end = fake::board().now_us + dur_us;
    while (fake::board().now_us < end) {
      if (with_compass && fake::board().now_us >= next_compass) {
        compass(nmea("HCHDG,12.5,,,,"));
        next_compass = fake::board().now_us + 100000;
      }
      fw_app_poll(&app);
      fake::board().now_us += 200;
    }
  }
  fw_app_t app{};
  fwtest::Link link;
  uint32_t next_compass = 0;
};

TEST_F(FwRobot, StartsStoppedUntilTheCompassTalks) {
  auto boot = link.take();
  ASSERT_FALSE(boot.empty());
  ASSERT_EQ(boot[0].type, HIL_T_BOOT);
  hil_boot_t b{};
  hil_frame_t f = boot[0].view();
  ASSERT_EQ(hil_unpack_boot(&f, &b), HIL_OK);
  EXPECT_NE(b.flags & HIL_FLAG_ROBOT_MODE, 0);
  run(500000, false);
  EXPECT_EQ(fake::board().servo_left, 1500);
  EXPECT_EQ(fake::board().servo_right, 1500);
  EXPECT_TRUE(fwtest::of_type(link.take(), HIL_T_COMMAND).empty());
  // the sonars are pinged all the same
  EXPECT_GE(fake::board().triggers.size(), 9u);
}

TEST_F(FwRobot, StepsOncePerPeriodOnItsOwnSensors) {
  run(200000, false);  // sonar readings settle first
  link.take();
  run(2000000, true);
  auto cmds = fwtest::of_type(link.take(), HIL_T_COMMAND);
  ASSERT_GE(cmds.size(), 19u);
  ASSERT_LE(cmds.size(), 21u);
  wf_params_t p;
  wf_params_default(&p);
  wf_state_t ref;
  wf_init(&ref, &p);
  for (const auto& fr : cmds) {
    hil_command_t c{};
    hil_frame_t f = fr.view();
    ASSERT_EQ(hil_unpack_command(&f, &c), HIL_OK);
    wf_input_t in{};
    in.tick = c.tick;
    const uint16_t want_echo[6] = {6000, 5400, 1800, WF_NO_ECHO, 2400, WF_NO_ECHO};
    for (int i = 0; i < 6; ++i) in.echo_us[i] = want_echo[i];
    in.azimuth_ddeg = 125;
    in.left_ticks = 120;
    in.right_ticks = 118;
    wf_output_t want;
    wf_step(&ref, &p, &in, &want);
    EXPECT_EQ(c.out.left_pulse_us, want.left_pulse_us) << c.tick;
    EXPECT_EQ(c.out.right_pulse_us, want.right_pulse_us) << c.tick;
    EXPECT_EQ(c.out.step, want.step) << c.tick;
    EXPECT_NE(c.flags & HIL_FLAG_ROBOT_MODE, 0);
  }
  // the SRF05 limit held throughout: one ping per 50 ms per sensor; the
  // groups are disjoint and the next one fires after the last one's window
  const auto& tr = fake::board().triggers;
  for (int b = 0; b < 6; ++b) {
    const uint32_t* last = nullptr;
    int pings = 0;
    for (const auto& t : tr) {
      if (!(t.mask & (1u << b))) continue;
      if (last) {
        EXPECT_GE(t.t_us - *last, 50000u) << "U" << b + 1;
      }
      last = &t.t_us;
      ++pings;
    }
    EXPECT_GE(pings, 19) << "U" << b + 1;  // once per 100 ms control period
  }
  for (size_t i = 1; i < tr.size(); ++i) {
    EXPECT_GE(tr[i].t_us - tr[i - 1].t_us, FW_SONAR_MIN_GAP_US);
    EXPECT_EQ(tr[i].mask & tr[i - 1].mask, 0);
  }
}

TEST_F(FwRobot, CompassSilenceStopsTheRobot) {
  run(200000, false);
  run(1000000, true);
  EXPECT_FALSE(fwtest::of_type(link.take(), HIL_T_COMMAND).empty());
  run(400000, false);  // < 5 periods of silence: still running
  EXPECT_TRUE(fwtest::of_type(link.take(), HIL_T_ERROR).empty());
  run(300000, false);
  EXPECT_EQ(fake::board().servo_left, 1500);
  EXPECT_EQ(fake::board().servo_right, 1500);
  EXPECT_EQ(fwtest::of_type(link.take(), HIL_T_ERROR).size(), 1u);
  EXPECT_NE(app.stale, 0);
}

}  // namespace
