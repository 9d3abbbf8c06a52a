// Unit tests of the control core's behaviour beyond the paper (wallfollow.h:
// side gate, Step 2 fallback, front guard, hit bound, point goal), each next
// to its "paper" setting, on hand-made sensor sequences.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "echorig/control/wallfollow.h"

namespace {

constexpr uint16_t kNo = WF_NO_ECHO;

uint16_t cm(double c) { return static_cast<uint16_t>(std::lround(c * 60.0)); }  // echo us

wf_input_t input(uint16_t az, uint16_t u1 = kNo, uint16_t u2 = kNo, uint16_t u3 = kNo,
                 uint16_t u5 = kNo) {
  wf_input_t in{};
  in.azimuth_ddeg = az;
  for (uint16_t& e : in.echo_us) e = kNo;
  in.echo_us[WF_U1] = u1;
  in.echo_us[WF_U2] = u2;
  in.echo_us[WF_U3] = u3;
  in.echo_us[WF_U5] = u5;
  return in;
}

class Beyond : public ::testing::Test {
 protected:
  void SetUp() override { wf_params_default(&p); }
  void init() {
    ASSERT_EQ(wf_params_check(&p), WF_OK);
    wf_init(&s, &p);
  }
  wf_output_t step(const wf_input_t& in) {
    wf_output_t o{};
    wf_step(&s, &p, &in, &o);
    return o;
  }
  // Hit, then turn (12 ddeg a tick) with U5 reading `far_cm` (a room wall)
  // for `ticks` ticks; the step after that.
  int align_seeing(double far_cm, int ticks) {
    step(input(0, cm(20), cm(20)));
    uint16_t az = 0;
    for (int k = 0; k < ticks && s.step == WF_STEP_ALIGN; ++k) {
      az = static_cast<uint16_t>((az + 3600 - 12) % 3600);
      const double wobble[] = {0.0, 6.0, 12.0, 12.0};  // two rises in a row
      step(input(az, kNo, kNo, kNo, cm(far_cm + wobble[k % 4])));
    }
    return s.step;
  }
  wf_params_t p{};
  wf_state_t s{};
};

// A room wall 1.5 m away, seen by U5 while Step 2 turns with ups and downs
// like a real wall: beyond the gate it cannot make Eq. 7's "minimum".
TEST_F(Beyond, GateKeepsAFarWallFromEndingStep2) {
  init();
  EXPECT_EQ(align_seeing(150, 60), WF_STEP_ALIGN);
  p.gate_mm = 0;  // the paper: the wall's dip ends Step 2
  init();
  EXPECT_EQ(align_seeing(150, 60), WF_STEP_FOLLOW);
}

TEST_F(Beyond, Step2FallsBackToStep3AfterTheFallbackTurn) {
  init();
  step(input(0, cm(20), cm(20)));
  uint16_t az = 0;
  int ticks = 0;
  while (s.step == WF_STEP_ALIGN && ticks < 400) {
    az = static_cast<uint16_t>((az + 3600 - 12) % 3600);
    step(input(az));
    ++ticks;
  }
  EXPECT_EQ(s.step, WF_STEP_FOLLOW);
  EXPECT_NEAR(ticks * 12, p.align_fallback_ddeg, 12 * 2);
}

// Step 3 with the wall lost (the paper turns toward it at v2_limit): an edge
// 10 cm ahead turns the robot on the spot away from the wall side instead.
TEST_F(Beyond, FrontGuardTurnsOnTheSpotAwayFromTheWall) {
  for (uint8_t side : {WF_SIDE_RIGHT, WF_SIDE_LEFT}) {
    p.wall_side = side;
    init();
    s.step = WF_STEP_FOLLOW;
    const wf_output_t far = step(input(1800));  // far from either leave heading
    EXPECT_EQ(far.v2_mrad_s, side == WF_SIDE_RIGHT ? -p.v2_limit_mrad_s : p.v2_limit_mrad_s);
    const wf_output_t o = step(input(1800, cm(10), kNo));
    EXPECT_EQ(o.step, WF_STEP_FOLLOW);
    EXPECT_EQ(o.v1_mrad_s, 0);
    EXPECT_EQ(o.v2_mrad_s, side == WF_SIDE_RIGHT ? p.turn_v2_mrad_s : -p.turn_v2_mrad_s);
    // both wheels turn, in opposite directions (pulses on either side of 1500
    // for the left servo; the mirrored right servo shows the same side)
    EXPECT_NE(o.left_pulse_us, 1500);
    EXPECT_EQ(o.left_pulse_us, o.right_pulse_us);
    p.front_guard_mm = 0;  // the paper: Eq. 8 only
    init();
    s.step = WF_STEP_FOLLOW;
    EXPECT_EQ(step(input(1800, cm(10), kNo)).v1_mrad_s, p.step3_v1_mrad_s);
    wf_params_default(&p);
  }
}

TEST_F(Beyond, MaxHitsEndsInASafeStop) {
  p.max_hits = 2;
  init();
  int hits = 0;
  bool limit = false;
  for (int k = 0; k < 40 && !limit; ++k) {
    // alternate: obstacle ahead (a hit from Step 1 or Step 4), then force
    // the core back to Step 4's drive-on as if it had left the obstacle
    const wf_output_t o = step(input(0, cm(20), cm(20)));
    if (o.events & WF_EVENT_HIT) ++hits;
    limit = (o.events & WF_EVENT_LIMIT) != 0;
    if (limit) break;
    s.step = WF_STEP_LEAVE;
    s.flags |= 0x04u;  // WF_F_DRIVE: the 90-degree turn is done
  }
  EXPECT_TRUE(limit);
  EXPECT_EQ(hits, 2);
  EXPECT_EQ(s.step, WF_STEP_STOPPED);
  const wf_output_t o = step(input(0));
  EXPECT_EQ(o.left_pulse_us, 1500);
  EXPECT_EQ(o.right_pulse_us, 1500);
}

// Point goal on a straight line north: the encoders advance both wheels
// equally, the estimate follows them, and the core stops within tolerance
// (with the ramp down to step2_v1 on the way in).
TEST_F(Beyond, PointGoalDrivesToThePointAndStops) {
  p.goal = WF_GOAL_POINT;
  p.target_x_mm = 0;
  p.target_y_mm = 1000;
  init();
  const double half_tick_mm = p.half_tick_q10 / 1024.0;
  int32_t ticks = 0;
  int k = 0;
  bool arrived = false;
  int16_t last_v1 = 0;
  for (; k < 2000 && !arrived; ++k) {
    wf_input_t in = input(0);
    in.left_ticks = in.right_ticks = ticks;
    const wf_output_t o = step(in);
    arrived = (o.events & WF_EVENT_ARRIVED) != 0;
    if (!arrived) {
      last_v1 = o.v1_mrad_s;
      EXPECT_EQ(o.step, WF_STEP_TO_TARGET);
      ticks += 1;  // one tick per wheel per control tick: 2 half ticks
    }
  }
  ASSERT_TRUE(arrived);
  EXPECT_EQ(s.step, WF_STEP_STOPPED);
  const double travelled = 2.0 * ticks * half_tick_mm;
  EXPECT_NEAR(travelled, 1000.0, p.tolerance_mm + 2.0 * half_tick_mm);
  EXPECT_LE(last_v1, p.step2_v1_mrad_s + 50);  // slow at the end
  EXPECT_NEAR(s.y_q10 / 1024.0, travelled, 1.0);
  EXPECT_NEAR(s.x_q10 / 1024.0, 0.0, 1.0);
}

// The target behind: turn on the spot (v1 = 0) toward it, the shorter way.
TEST_F(Beyond, PointGoalTurnsOnTheSpotTowardATargetBehind) {
  p.goal = WF_GOAL_POINT;
  p.target_x_mm = 300;   // east
  p.target_y_mm = -500;  // and south: bearing ~149 deg, clockwise of north
  init();
  wf_output_t o = step(input(0));
  EXPECT_EQ(o.v1_mrad_s, 0);
  EXPECT_LT(o.v2_mrad_s, 0);  // clockwise = right turn
  o = step(input(1400));      // heading 140 deg: within 45 deg, drive
  EXPECT_GT(o.v1_mrad_s, 0);
}

// Dead reckoning along a circle-free L path: north 0.5 m, then east.
TEST_F(Beyond, PoseEstimateFollowsHeadingAndEncoders) {
  p.goal = WF_GOAL_POINT;
  p.target_x_mm = 15000;
  p.target_y_mm = 15000;
  init();
  int32_t t = 0;
  const double half = p.half_tick_q10 / 1024.0;
  for (int k = 0; k < 100; ++k) {
    wf_input_t in = input(0);
    in.left_ticks = in.right_ticks = t;
    step(in);
    ++t;
  }
  const double north = s.y_q10 / 1024.0;
  for (int k = 0; k < 100; ++k) {
    wf_input_t in = input(900);
    in.left_ticks = in.right_ticks = t;
    step(in);
    ++t;
  }
  EXPECT_NEAR(north, 99 * 2 * half, 1.0);
  // the first eastward increment is taken at the mean heading (45 deg)
  EXPECT_NEAR(s.x_q10 / 1024.0, 99 * 2 * half + 2 * half * std::sqrt(0.5), 1.5);
  EXPECT_NEAR(s.y_q10 / 1024.0 - north, 2 * half * std::sqrt(0.5), 1.5);
}

TEST_F(Beyond, ChecksTheNewParameters) {
  p.goal = 3;
  EXPECT_EQ(wf_params_check(&p), WF_EPARAM_GOAL);
  wf_params_default(&p);
  p.goal = WF_GOAL_POINT;
  p.tolerance_mm = 0;
  EXPECT_EQ(wf_params_check(&p), WF_EPARAM_GOAL);
  wf_params_default(&p);
  p.gate_mm = 4001;
  EXPECT_EQ(wf_params_check(&p), WF_EPARAM_DISTANCE);
  wf_params_default(&p);
  p.turn_v2_mrad_s = 0;
  EXPECT_EQ(wf_params_check(&p), WF_EPARAM_SPEED);
  wf_params_default(&p);
  p.guard_turn_ddeg = 1801;
  EXPECT_EQ(wf_params_check(&p), WF_EPARAM_AZIMUTH);
}

}  // namespace

namespace {

// Step 1: an edge only U1 hears (met off the axis) is a hit within the front
// guard; the paper (front_guard 0) waits for both beams. (U2 hears something
// far here: one beam within safe_D with the other silent is a hit too, see
// test_wallfollow's scan tests.)
TEST_F(Beyond, OneForwardSonarWithinTheFrontGuardIsAHit) {
  init();
  EXPECT_EQ(step(input(0, cm(20), cm(60))).step, WF_STEP_TO_TARGET);  // beyond the guard
  const wf_output_t o = step(input(0, cm(10), cm(60)));
  EXPECT_EQ(o.step, WF_STEP_ALIGN);
  EXPECT_TRUE(o.events & WF_EVENT_HIT);
  p.front_guard_mm = 0;
  init();
  EXPECT_EQ(step(input(0, cm(10), kNo)).step, WF_STEP_TO_TARGET);
  EXPECT_EQ(step(input(0, cm(10), cm(10))).step, WF_STEP_ALIGN);
}

// Step 3: the front guard's turn on the spot goes on for WF_GUARD_HOLD_TICKS
// after U1/U2 fall silent (a steep face's echo comes and goes), then Eq. 8
// (guard_turn 0: the tick hold alone).
TEST_F(Beyond, FrontGuardTurnHoldsPastTheLastEcho) {
  p.guard_turn_ddeg = 0;
  init();
  s.step = WF_STEP_FOLLOW;
  EXPECT_EQ(step(input(1800, cm(10), kNo)).v1_mrad_s, 0);
  for (unsigned k = 0; k < WF_GUARD_HOLD_TICKS; ++k) {
    const wf_output_t o = step(input(1800));
    EXPECT_EQ(o.v1_mrad_s, 0) << k;
    EXPECT_EQ(o.v2_mrad_s, p.turn_v2_mrad_s) << k;
  }
  EXPECT_EQ(step(input(1800)).v1_mrad_s, p.step3_v1_mrad_s);
}

// Step 3: with something ahead nearer than the face beside (U3 silent here),
// the guard's turn goes on until the heading has turned guard_turn_ddeg
// since U1/U2 last heard it, past the tick hold; with U3 nearer than U1
// (the followed face's own vertex heard beside) only the tick hold.
TEST_F(Beyond, FrontGuardTurnGoesOnForGuardTurn) {
  ASSERT_GT(p.guard_turn_ddeg, 23u * (WF_GUARD_HOLD_TICKS + 2u));
  init();
  s.step = WF_STEP_FOLLOW;
  uint16_t az = 1800;
  EXPECT_EQ(step(input(az, cm(10), kNo)).v1_mrad_s, 0);
  int turned = 0, ticks = 0;
  for (; ticks < 200; ++ticks) {
    az = static_cast<uint16_t>(az - 23);  // 2.3 deg a tick, to the left
    const wf_output_t o = step(input(az));
    if (o.v1_mrad_s != 0) break;
    EXPECT_EQ(o.v2_mrad_s, p.turn_v2_mrad_s) << ticks;
    turned += 23;
  }
  EXPECT_GT(ticks, static_cast<int>(WF_GUARD_HOLD_TICKS));
  EXPECT_GE(turned + 23, static_cast<int>(p.guard_turn_ddeg));  // turned this far, then Eq. 8
  EXPECT_LT(turned, static_cast<int>(p.guard_turn_ddeg));
  // the face beside nearer than the edge ahead: the tick hold alone
  init();
  s.step = WF_STEP_FOLLOW;
  az = 1800;
  EXPECT_EQ(step(input(az, cm(11), kNo, cm(10), cm(10))).v1_mrad_s, 0);
  for (unsigned k = 0; k < WF_GUARD_HOLD_TICKS; ++k) {
    az = static_cast<uint16_t>(az - 23);
    EXPECT_EQ(step(input(az, kNo, kNo, cm(10), cm(10))).v1_mrad_s, 0) << k;
  }
  az = static_cast<uint16_t>(az - 23);
  EXPECT_EQ(step(input(az, kNo, kNo, cm(10), cm(10))).v1_mrad_s, p.step3_v1_mrad_s);
  // 0: the tick hold alone
  p.guard_turn_ddeg = 0;
  init();
  s.step = WF_STEP_FOLLOW;
  step(input(1800, cm(10), kNo));
  for (unsigned k = 0; k < WF_GUARD_HOLD_TICKS; ++k) step(input(1800));
  EXPECT_EQ(step(input(1800)).v1_mrad_s, p.step3_v1_mrad_s);
}

// Steps 1 and 4's drive on: U3 (the wall side) closer than side_guard is a
// hit; U4 closer swings the scan away from it (to the right); 0: neither.
TEST_F(Beyond, SideGuardHitsOnTheWallSideAndSwingsAwayFromTheOther) {
  ASSERT_GT(p.side_guard_mm, 0u);
  ASSERT_GT(p.scan_ddeg, 0u);
  const uint16_t close = static_cast<uint16_t>(cm(p.side_guard_mm / 10.0 - 1.0));
  init();
  EXPECT_EQ(step(input(0, kNo, kNo, cm(p.side_guard_mm / 10.0 + 1.0))).step, WF_STEP_TO_TARGET);
  wf_output_t o = step(input(0, kNo, kNo, close));
  EXPECT_EQ(o.step, WF_STEP_ALIGN);
  EXPECT_TRUE(o.events & WF_EVENT_HIT);
  init();
  wf_input_t in = input(0);
  in.echo_us[WF_U4] = close;
  for (int k = 0; k < 3; ++k) {
    o = step(in);
    EXPECT_EQ(o.step, WF_STEP_TO_TARGET);
    EXPECT_EQ(o.v2_mrad_s, -p.step2_v2_mrad_s) << k;  // right, away from U4's face
  }
  p.side_guard_mm = 0;
  init();
  EXPECT_EQ(step(input(0, kNo, kNo, close)).step, WF_STEP_TO_TARGET);
}

// Steps 1 and 4's scan: the wall side's front side sonar (U3) closer than
// scan_side_mm but not within side_guard swings the scan away from it (to
// the left), past the heading's limit while it hears the face; silent
// again, the heading's swing goes on. scan_side_mm 0: the heading's swing
// alone. Mirrored with the obstacle on the left (U4, to the right).
TEST_F(Beyond, AFaceWithinScanSideOnTheWallSideSwingsTheScanAway) {
  ASSERT_GT(p.scan_ddeg, 0u);
  ASSERT_LT(p.side_guard_mm, 100u);
  ASSERT_GT(p.scan_side_mm, 100u);
  const uint16_t near = cm(10);  // beyond the side guard, within scan_side
  for (uint16_t side : {uint16_t{WF_DEFAULT_SCAN_SIDE_MM}, uint16_t{0}}) {
    p.scan_side_mm = side;
    init();
    // 25 deg left of the goal heading: past the scan's limit, a swing right
    wf_output_t o = step(input(3350));
    ASSERT_EQ(o.step, WF_STEP_TO_TARGET);
    EXPECT_EQ(o.v2_mrad_s, -p.step2_v2_mrad_s) << side;
    for (int k = 0; k < 3; ++k) {
      o = step(input(3350, kNo, kNo, near));
      EXPECT_EQ(o.step, WF_STEP_TO_TARGET) << side << " tick " << k;
      EXPECT_EQ(o.v2_mrad_s, side ? p.step2_v2_mrad_s : -p.step2_v2_mrad_s) << side << " " << k;
    }
    EXPECT_EQ(step(input(3350)).v2_mrad_s, -p.step2_v2_mrad_s) << side;
  }
  p.wall_side = WF_SIDE_LEFT;
  p.scan_side_mm = WF_DEFAULT_SCAN_SIDE_MM;
  init();
  EXPECT_EQ(step(input(250)).v2_mrad_s, p.step2_v2_mrad_s);  // 25 deg right: a swing left
  wf_input_t in = input(250);
  in.echo_us[WF_U4] = near;
  const wf_output_t o = step(in);
  EXPECT_EQ(o.step, WF_STEP_TO_TARGET);
  EXPECT_EQ(o.v2_mrad_s, -p.step2_v2_mrad_s);
}

// Area goal, Step 4's turn toward the target: the obstacle just left, still
// ahead of both beams, is a new hit (paper: the turn goes on blind).
TEST_F(Beyond, AreaStep4TurnHearsEq6) {
  for (uint16_t guard : {uint16_t{WF_DEFAULT_FRONT_GUARD_MM}, uint16_t{0}}) {
    p.front_guard_mm = guard;
    init();
    s.step = WF_STEP_LEAVE;
    const wf_output_t o = step(input(900, cm(20), cm(20)));
    EXPECT_EQ(o.step, guard ? WF_STEP_ALIGN : WF_STEP_LEAVE) << guard;
  }
}

// Step 4's turn toward the target with nothing ahead: with leave_spin on
// the spot at turn_v2 (v1 0), else Step 2's forward arc (Table 1's step2
// speeds); the same turn direction either way.
TEST_F(Beyond, Step4TurnsOnTheSpotWithLeaveSpin) {
  for (uint8_t spin : {uint8_t{1}, uint8_t{0}}) {
    p.leave_spin = spin;
    init();
    s.step = WF_STEP_LEAVE;
    const wf_output_t o = step(input(900));
    EXPECT_EQ(o.step, WF_STEP_LEAVE) << int{spin};
    EXPECT_EQ(o.v1_mrad_s, spin ? 0 : p.step2_v1_mrad_s) << int{spin};
    EXPECT_EQ(o.v2_mrad_s, spin ? p.turn_v2_mrad_s : p.step2_v2_mrad_s) << int{spin};
    if (spin) {  // the default curves are mirror images: one pulse turns the
                 // wheels opposite ways, about the axle centre
      EXPECT_EQ(o.left_pulse_us, o.right_pulse_us);
      EXPECT_NE(o.left_pulse_us, WF_STOP_PULSE_US);
    }
  }
}

// Step 4's turn past 180 deg without reaching the goal heading (north,
// turning left from just left of it: the long way round): with lost_leave
// the drive on toward the target (the heading hold), else the safe stop.
TEST_F(Beyond, Step4TurnPastHalfACircleDrivesOnWithLostLeave) {
  for (uint8_t lost : {uint8_t{1}, uint8_t{0}}) {
    p.lost_leave = lost;
    init();
    s.step = WF_STEP_LEAVE;
    uint16_t az = 3550;  // 5 deg left of north; the turn goes left (away)
    wf_output_t o{};
    for (int k = 0; k < 200 && s.step == WF_STEP_LEAVE && !(s.flags & 0x04u); ++k) {
      o = step(input(az));
      az = static_cast<uint16_t>((az + 3600 - 20) % 3600);  // 2 deg a tick, left
    }
    EXPECT_EQ(s.step, lost ? WF_STEP_LEAVE : WF_STEP_STOPPED) << int{lost};
    if (lost) {  // driving on: the next tick is the heading hold / scan forward
      o = step(input(az));
      EXPECT_EQ(o.step, WF_STEP_LEAVE);
      EXPECT_EQ(o.v1_mrad_s, p.step1_v1_mrad_s);
    }
  }
}

// Step 2 after a hit by one beam at 9 cm (a vertex heard late, inside the
// front guard): with align_spin the turn is on the spot at turn_v2 until
// guard_turn_ddeg of turning, then Step 2's forward arc; with align_spin 0
// (the paper) the arc from the first tick. A hit at Eq. 6's distance
// (both beams at 24 cm) keeps the arc either way.
TEST_F(Beyond, Step2SpinsAfterAHitWithinAlignSpin) {
  for (uint16_t spin : {uint16_t{WF_DEFAULT_ALIGN_SPIN_MM}, uint16_t{0}}) {
    p.align_spin_mm = spin;
    init();
    ASSERT_EQ(step(input(0, cm(9))).step, WF_STEP_ALIGN);
    uint16_t az = 0;
    wf_output_t o{};
    int spun = 0;
    for (int k = 0; k < 60 && s.step == WF_STEP_ALIGN; ++k) {  // U1/U2 silent now
      o = step(input(az));
      if (o.v1_mrad_s == 0) {
        ++spun;
        EXPECT_EQ(o.v2_mrad_s, p.turn_v2_mrad_s);
      } else {
        EXPECT_EQ(o.v1_mrad_s, p.step2_v1_mrad_s);
        EXPECT_GE(s.turned_ddeg, spin ? p.guard_turn_ddeg : 0u);
      }
      az = static_cast<uint16_t>((az + 3600 - 20) % 3600);  // 2 deg a tick, left
    }
    // turned 0, 20, .., 440 ddeg: 23 ticks on the spot
    EXPECT_EQ(spun, spin ? (p.guard_turn_ddeg + 19) / 20 : 0) << spin;
  }
  init();
  ASSERT_EQ(step(input(0, cm(24), cm(24))).step, WF_STEP_ALIGN);
  EXPECT_EQ(step(input(0)).v1_mrad_s, p.step2_v1_mrad_s);
}

// A turn on the spot with U1 closer than back_mm (8 cm, after a hit at
// 9 cm) drives straight back at step2_v1 instead; at 11 cm (inside the
// front guard, beyond back_mm) the turn on the spot again. back_mm 0: the
// turn throughout.
TEST_F(Beyond, ATurnOnTheSpotBacksOffWithinBackMm) {
  for (uint16_t back : {uint16_t{WF_DEFAULT_BACK_MM}, uint16_t{0}}) {
    p.back_mm = back;
    init();
    ASSERT_EQ(step(input(0, cm(9))).step, WF_STEP_ALIGN);
    wf_output_t o = step(input(0, cm(8)));
    EXPECT_EQ(o.step, WF_STEP_ALIGN);
    EXPECT_EQ(o.v1_mrad_s, back ? -p.step2_v1_mrad_s : 0) << back;
    EXPECT_EQ(o.v2_mrad_s, back ? 0 : p.turn_v2_mrad_s) << back;
    if (back) {  // mirror-image curves: both wheels back at the same speed
      EXPECT_EQ(o.left_pulse_us + o.right_pulse_us, 2 * WF_STOP_PULSE_US);
      EXPECT_LT(o.left_pulse_us, WF_STOP_PULSE_US);
    }
    o = step(input(0, cm(11)));
    EXPECT_EQ(o.v1_mrad_s, 0) << back;
    EXPECT_EQ(o.v2_mrad_s, p.turn_v2_mrad_s) << back;
  }
}

// Step 2's turn away from the obstacle (on the right: a left turn) with the
// front side sonar on the other side (U4) closer than side_spin_mm: on the
// spot from then on for the rest of the turn, U4 silent again or not (the
// arc's forward motion would carry the body into the face on the left);
// before it, and with side_spin_mm 0 throughout, Step 2's arc. A face on
// the wall side (U3) at the same range changes nothing.
TEST_F(Beyond, AFaceCloseOnTheOtherSideMakesTheTurnOneOnTheSpot) {
  for (uint16_t spin : {uint16_t{WF_DEFAULT_SIDE_SPIN_MM}, uint16_t{0}}) {
    p.side_spin_mm = spin;
    init();
    ASSERT_EQ(step(input(0, cm(20), cm(20))).step, WF_STEP_ALIGN);
    wf_input_t in = input(3590, kNo, kNo, cm(8));
    wf_output_t o = step(in);  // the wall side: the arc
    EXPECT_EQ(o.v1_mrad_s, p.step2_v1_mrad_s) << spin;
    EXPECT_EQ(o.v2_mrad_s, p.step2_v2_mrad_s) << spin;
    in = input(3580);
    in.echo_us[WF_U4] = cm(8);
    for (int k = 0; k < 3; ++k) {  // U4 at 8 cm, then silent
      o = step(in);
      ASSERT_EQ(o.step, WF_STEP_ALIGN);
      EXPECT_EQ(o.v1_mrad_s, spin ? 0 : p.step2_v1_mrad_s) << spin << " tick " << k;
      EXPECT_EQ(o.v2_mrad_s, spin ? p.turn_v2_mrad_s : p.step2_v2_mrad_s) << spin;
      in = input(static_cast<uint16_t>(3570 - 10 * k));
    }
  }
  // mirrored: the obstacle on the left, U3 the other side's
  p.wall_side = WF_SIDE_LEFT;
  p.side_spin_mm = WF_DEFAULT_SIDE_SPIN_MM;
  init();
  ASSERT_EQ(step(input(0, cm(20), cm(20))).step, WF_STEP_ALIGN);
  const wf_output_t o = step(input(10, kNo, kNo, cm(8)));
  EXPECT_EQ(o.v1_mrad_s, 0);
  EXPECT_EQ(o.v2_mrad_s, -p.turn_v2_mrad_s);
}

// The line goal: the area goal's target heading (north), the pose from the
// encoders; Step 3 ends where the line from H north is crossed again
// farther on, not at the paper's leave heading.
TEST_F(Beyond, LineGoalLeavesOnTheLineFromHAlongTheHeading) {
  p.goal = WF_GOAL_LINE;
  p.half_tick_q10 = 1024;  // a half tick = 1 mm
  init();
  EXPECT_EQ(s.target_y_mm, WF_LINE_FAR_MM);
  EXPECT_EQ(s.target_x_mm, 0);
  int32_t ticks = 0;  // cumulative, both wheels
  auto drive = [&](uint16_t az, int mm, uint16_t u1 = kNo) {
    const uint16_t side = s.step == WF_STEP_FOLLOW ? cm(10) : kNo;  // the wall
    wf_input_t in = input(az, u1, u1, side, side);
    ticks += mm;  // mm ticks each: 2 mm mm of travel
    in.left_ticks = in.right_ticks = ticks;
    return step(in);
  };
  drive(0, 0);
  drive(0, 50);
  EXPECT_TRUE(drive(0, 50, cm(20)).events & WF_EVENT_HIT);  // H at y = 0.2 m
  s.step = WF_STEP_FOLLOW;  // (Step 2 skipped: only the leave rule is tested)
  drive(2700, 0);
  EXPECT_EQ(drive(2700, 50).step, WF_STEP_FOLLOW);  // 0.1 m west, off the line
  EXPECT_EQ(drive(900, 0).step, WF_STEP_FOLLOW);    // the leave heading: not for this goal
  drive(0, 0);
  EXPECT_EQ(drive(0, 150).step, WF_STEP_FOLLOW);  // 0.3 m north, beside the line
  drive(900, 0);
  // 0.15 m east: across it 0.3 m on; the decision sees the pose through the
  // previous tick, so the leave comes on the tick after the crossing
  EXPECT_EQ(drive(900, 75).step, WF_STEP_FOLLOW);
  const wf_output_t o = drive(900, 0);
  EXPECT_EQ(o.step, WF_STEP_LEAVE);
  EXPECT_TRUE(o.events & WF_EVENT_LEAVE);
}

// An obstacle hit at its flank: Step 3 goes round it without ever meeting
// the H-T line again (here: turning on the spot west of the line). Bug2
// follows on for good; with loop_leave, once the net turn is a whole circle,
// the robot leaves where T lies square to the heading on the side away from
// the obstacle (the obstacle on the right: heading = bearing of T + 90 deg).
TEST_F(Beyond, PointGoalLeavesAfterAWholeTurnWithoutTheLine) {
  for (int loop = 0; loop <= 1; ++loop) {
    SetUp();
    p.goal = WF_GOAL_POINT;  // T (0, 2.8 m) from the start
    p.half_tick_q10 = 1024;  // a half tick = 1 mm
    p.loop_leave = static_cast<uint8_t>(loop);
    init();
    int32_t ticks = 0;
    auto drive = [&](uint16_t az, int mm) {
      const uint16_t side = s.step == WF_STEP_FOLLOW ? cm(10) : kNo;
      wf_input_t in = input(az, kNo, kNo, side, side);
      ticks += mm;
      in.left_ticks = in.right_ticks = ticks;
      return step(in);
    };
    drive(0, 0);
    drive(0, 50);
    wf_input_t hit = input(0, cm(20), cm(20));
    hit.left_ticks = hit.right_ticks = ticks;
    ASSERT_TRUE(step(hit).events & WF_EVENT_HIT);  // H at y = 0.1 m
    s.step = WF_STEP_FOLLOW;  // (Step 2 skipped: only the leave rule is tested)
    drive(2700, 0);
    EXPECT_EQ(drive(2700, 50).step, WF_STEP_FOLLOW);  // 0.1 m west of the line
    // Turn clockwise on the spot, 10 deg a tick from west: the leave heading
    // (about 92 deg) is first passed at tick 19 (190 deg turned), then at
    // tick 55 (550 deg); only the second may leave, and only with loop_leave.
    int az = 2700, left_at = -1;
    for (int k = 1; k <= 60 && left_at < 0; ++k) {
      az = (az + 100) % 3600;
      const wf_output_t o = drive(static_cast<uint16_t>(az), 0);
      if (o.events & WF_EVENT_LEAVE) left_at = k;
      else ASSERT_EQ(o.step, WF_STEP_FOLLOW) << k;
    }
    if (loop) {
      EXPECT_EQ(left_at, 19 + 36);
    } else {
      EXPECT_EQ(left_at, -1);
    }
  }
}

}  // namespace
