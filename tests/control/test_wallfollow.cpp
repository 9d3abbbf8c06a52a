// Unit tests of the portable control core (wallfollow.c) on hand-made sensor
// sequences: Table 1, every branch of Eq. 8, the Step 2 end, Step 4, safety.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "echorig/control/wallfollow.h"

namespace {

constexpr uint16_t kNo = WF_NO_ECHO;

uint16_t cm(double c) { return static_cast<uint16_t>(std::lround(c * 60.0)); }  // echo us

wf_input_t input(uint16_t az_ddeg, uint16_t u1 = kNo, uint16_t u2 = kNo, uint16_t u3 = kNo,
                 uint16_t u4 = kNo, uint16_t u5 = kNo, uint16_t u6 = kNo) {
  wf_input_t in{};
  in.azimuth_ddeg = az_ddeg;
  in.echo_us[0] = u1;
  in.echo_us[1] = u2;
  in.echo_us[2] = u3;
  in.echo_us[3] = u4;
  in.echo_us[4] = u5;
  in.echo_us[5] = u6;
  return in;
}

// Forward model of the default servo curves of src/core (pulse -> rad/s),
// re-derived here from its knots, to check the inverse the core uses.
double forward_left(double pulse) {
  const double off[] = {4, 10, 20, 30, 50, 100, 150, 200};
  const double spd[] = {0, 0.6, 1.0, 1.5, 2.5, 4.4, 4.95, 5.03};
  const double o = std::fabs(pulse - 1500.0);
  double s = 5.03;
  if (o <= 4) s = 0;
  for (int i = 1; i < 8; ++i)
    if (o <= off[i]) {
      s = spd[i - 1] + (o - off[i - 1]) * (spd[i] - spd[i - 1]) / (off[i] - off[i - 1]);
      break;
    }
  return pulse >= 1500 ? s : -s;
}
double forward_right(double pulse) { return -forward_left(pulse); }

class Core : public ::testing::Test {
 protected:
  void SetUp() override {
    wf_params_default(&p);
    ASSERT_EQ(wf_params_check(&p), WF_OK);
    wf_init(&s, &p);
  }
  wf_output_t step(const wf_input_t& in) {
    wf_output_t o{};
    wf_step(&s, &p, &in, &o);
    return o;
  }
  // Drive the core into Step 3 with a plain U5 (U6) minimum sequence while the
  // heading turns away from the wall side; returns the azimuth reached.
  uint16_t to_follow(uint16_t az = 0) {
    const bool right = p.wall_side == WF_SIDE_RIGHT;
    auto side = [&](uint16_t az_, uint16_t v) {
      return right ? input(az_, kNo, kNo, kNo, kNo, v, kNo)
                   : input(az_, kNo, kNo, kNo, kNo, kNo, v);
    };
    wf_output_t o = step(input(az, cm(20), cm(20)));
    EXPECT_EQ(o.events & WF_EVENT_HIT, WF_EVENT_HIT);
    EXPECT_EQ(o.step, WF_STEP_ALIGN);
    const double seq[] = {-1, -1, 40, 30, 22, 17, 15, 16, 19, 24};
    for (double c : seq) {
      az = static_cast<uint16_t>((az + (right ? 3600 - 12 : 12)) % 3600);
      o = step(side(az, c < 0 ? kNo : cm(c)));
      if (s.step == WF_STEP_FOLLOW) break;
    }
    EXPECT_EQ(s.step, WF_STEP_FOLLOW);
    return az;
  }
  wf_params_t p{};
  wf_state_t s{};
};

// ---------------------------------------------------------------- Table 1

TEST_F(Core, Table1Step1StraightPulses) {
  p.scan_ddeg = 0;  // the paper: straight
  wf_init(&s, &p);
  const wf_output_t o = step(input(0));
  EXPECT_EQ(o.step, WF_STEP_TO_TARGET);
  EXPECT_EQ(o.events, 0);
  EXPECT_EQ(o.v1_mrad_s, 1000);
  EXPECT_EQ(o.v2_mrad_s, 0);
  // Table 1: 1.52 ms left, 1.48 ms right (ms to 2 decimals: +-5 us).
  EXPECT_NEAR(o.left_pulse_us, 1520, 5);
  EXPECT_NEAR(o.right_pulse_us, 1480, 5);
  // Both wheels really at 1 rad/s forward on the default servo curves.
  EXPECT_NEAR(forward_left(o.left_pulse_us), 1.0, 0.05);
  EXPECT_NEAR(forward_right(o.right_pulse_us), 1.0, 0.05);
}

TEST_F(Core, Table1Step2TurnPulses) {
  wf_output_t o = step(input(0, cm(20), cm(20)));
  EXPECT_EQ(o.left_pulse_us, 1500);  // Eq. 6: MR => Stop at H
  EXPECT_EQ(o.right_pulse_us, 1500);
  o = step(input(3590));
  EXPECT_EQ(o.step, WF_STEP_ALIGN);
  EXPECT_EQ(o.v1_mrad_s, 600);
  EXPECT_EQ(o.v2_mrad_s, 200);  // obstacle on the right: turn left (CCW)
  EXPECT_NEAR(o.left_pulse_us, 1510, 5);  // Table 1: 1.51 ms
  // Eq. 5: right wheel 0.6 + (2b/r) 0.2 = 1.24 rad/s (Table 1).
  EXPECT_NEAR(forward_left(o.left_pulse_us), 0.6, 0.05);
  EXPECT_NEAR(forward_right(o.right_pulse_us), 1.24, 0.05);
}

TEST_F(Core, Table1Step3PulsesOnTheBand) {
  const uint16_t az = to_follow();
  // On the band (U3 = U5 = d): e = 0, straight at v1 = 1.5.
  const wf_output_t o = step(input(az, kNo, kNo, cm(10), kNo, cm(10)));
  EXPECT_EQ(o.step, WF_STEP_FOLLOW);
  EXPECT_EQ(o.v1_mrad_s, 1500);
  EXPECT_EQ(o.e_k_mm, 0);
  EXPECT_NEAR(o.left_pulse_us, 1530, 5);  // Table 1: 1.53 ms
  EXPECT_NEAR(forward_left(o.left_pulse_us), 1.5, 0.05);
  EXPECT_NEAR(forward_right(o.right_pulse_us), 1.5, 0.05);
}

// ---------------------------------------------------------------- Eq. 8

struct Eq8Case {
  double u_rear_cm, u_front_cm;
  int e_mm;       // e_k as Eq. 8 defines it for that case
  int v2_mrad_s;  // obstacle on the right; gains in rad/s per cm
};

TEST_F(Core, Eq8EveryBranchRightSide) {
  // d = 10 cm. Case 1: both far -> right turn, kp1. Case 2: rear far, front
  // close -> left, kp2. Case 3: rear close, front far -> right, kp2.
  // Case 4: both close -> left, kp1. |e| = 1 cm: v2 = 0.5 or 0.2 rad/s.
  const Eq8Case cases[] = {{11, 12, -10, -500},
                           {11, 9, 10, 200},
                           {9, 11, -10, -200},
                           {9, 9, 10, 500}};
  for (const Eq8Case& c : cases) {
    SetUp();
    p.v2_limit_mrad_s = 1000;  // the unsaturated law
    const uint16_t az = to_follow();
    const wf_output_t o = step(input(az, kNo, kNo, cm(c.u_front_cm), kNo, cm(c.u_rear_cm)));
    EXPECT_EQ(o.step, WF_STEP_FOLLOW);
    EXPECT_EQ(o.e_k_mm, c.e_mm) << c.u_rear_cm << " " << c.u_front_cm;
    EXPECT_EQ(o.v2_mrad_s, c.v2_mrad_s) << c.u_rear_cm << " " << c.u_front_cm;
    // The turn really happens at the wheels: left turn = right wheel faster.
    const double dl = forward_left(o.left_pulse_us), dr = forward_right(o.right_pulse_us);
    if (c.v2_mrad_s > 0) {
      EXPECT_GT(dr, dl);
    } else {
      EXPECT_LT(dr, dl);
    }
  }
}

TEST_F(Core, Eq8EveryBranchLeftSideMirrored) {
  const Eq8Case cases[] = {{11, 12, -10, 500},
                           {11, 9, 10, -200},
                           {9, 11, -10, 200},
                           {9, 9, 10, -500}};
  for (const Eq8Case& c : cases) {
    SetUp();
    p.v2_limit_mrad_s = 1000;
    p.wall_side = WF_SIDE_LEFT;
    wf_init(&s, &p);
    const uint16_t az = to_follow();
    const wf_output_t o = step(input(az, kNo, kNo, kNo, cm(c.u_front_cm), kNo, cm(c.u_rear_cm)));
    EXPECT_EQ(o.step, WF_STEP_FOLLOW);
    EXPECT_EQ(o.e_k_mm, c.e_mm);
    EXPECT_EQ(o.v2_mrad_s, c.v2_mrad_s);
  }
}

TEST_F(Core, Eq8DerivativeAndSaturation) {
  p.v2_limit_mrad_s = 1000;
  const uint16_t az = to_follow();
  // Case 1, e = -1 cm then -1.5 cm: v2 = 0.5*-1.5 + 0.1*-0.5 = -0.8 rad/s.
  wf_output_t o = step(input(az, kNo, kNo, cm(12), kNo, cm(11)));
  EXPECT_EQ(o.v2_mrad_s, -500);
  o = step(input(az, kNo, kNo, cm(12), kNo, cm(11.5)));
  EXPECT_EQ(o.v2_mrad_s, -800);
  // Far from the wall: saturated at -v2_limit; no echo at U5 is "far" too.
  o = step(input(az, kNo, kNo, cm(30), kNo, cm(30)));
  EXPECT_EQ(o.v2_mrad_s, -p.v2_limit_mrad_s);
  o = step(input(az, kNo, kNo, cm(12), kNo, kNo));  // rear lost: limited turn
  EXPECT_EQ(o.e_k_mm, 100 - WF_FAR_MM);
  EXPECT_EQ(o.v2_mrad_s, -p.v2_limit_mrad_s / WF_BLIND_TURN_DIV);
  // The wall comes back: no derivative kick (de = 0), e = -0.5 cm.
  o = step(input(az, kNo, kNo, cm(12), kNo, cm(10.5)));
  EXPECT_EQ(o.e_k_mm, -5);
  EXPECT_EQ(o.v2_mrad_s, -250);
}

TEST_F(Core, Step3AngleGuardAndRearDropout) {
  p.v2_limit_mrad_s = 1000;
  p.blind_arc_mm = 0;  // the paper's blind turn (the arc: below)
  const uint16_t az = to_follow();
  // Both far (case 1, right turn) but the front is 3 cm closer than the rear:
  // already pointing into the wall, so no further right turn.
  wf_output_t o = step(input(az, kNo, kNo, cm(12), kNo, cm(15)));
  EXPECT_EQ(o.e_k_mm, -50);
  EXPECT_EQ(o.v2_mrad_s, 0);
  // Pointing away (front 3 cm farther) and close (case 3... here case 4 with
  // a left turn): no further turn away.
  o = step(input(az, kNo, kNo, cm(9.5), kNo, cm(6.5)));
  EXPECT_GT(o.e_k_mm, 0);
  EXPECT_EQ(o.v2_mrad_s, 0);
  // Parallel: Eq. 8 as written, saturated.
  o = step(input(az, kNo, kNo, cm(12), kNo, cm(12)));
  EXPECT_EQ(o.v2_mrad_s, -1000);
  // Rear lost (specular loss or behind a vertex), front seen: the angle is
  // unknown, the turn toward the wall is limited to v2_limit / DIV.
  o = step(input(az, kNo, kNo, cm(11.5), kNo, kNo));
  EXPECT_EQ(o.v2_mrad_s, -1000 / WF_BLIND_TURN_DIV);
  // ... but the turn away when the front is close is not limited (case 2).
  o = step(input(az, kNo, kNo, cm(8), kNo, kNo));
  EXPECT_EQ(o.v2_mrad_s, 1000);
  // Both lost (a vertex): Eq. 8 case 1, full turn toward the wall.
  o = step(input(az));
  EXPECT_EQ(o.v2_mrad_s, -1000);
}

// Both side sonars lost after following at 20 cm: the turn toward the wall
// is the circle of radius 20 cm + blind_arc (outer wheel at step3_v1), not
// v2_limit's tighter one; once the front guard hears something in that
// turn, no turn toward the wall until a side sonar echoes again.
TEST_F(Core, Step3BlindArcAndGuardHold) {
  ASSERT_GT(p.blind_arc_mm, 0u);
  ASSERT_GT(p.front_guard_mm, 0u);
  p.guard_turn_ddeg = 0;  // the tick hold (the heading stands still here)
  wf_init(&s, &p);
  const uint16_t az = to_follow();
  wf_output_t o = step(input(az, kNo, kNo, cm(20), kNo, cm(20)));
  EXPECT_EQ(o.v2_mrad_s, -p.v2_limit_mrad_s);  // far: saturated toward the wall
  const double R = s.prev_side_mm / 1000.0 + p.blind_arc_mm / 1000.0;
  const double arc = p.step3_v1_mrad_s * (p.wheel_radius_um / 1e6) / (R + p.half_track_um / 1e6);
  o = step(input(az));
  EXPECT_NEAR(o.v2_mrad_s, -arc, 2.0);
  EXPECT_GT(o.v2_mrad_s, -p.v2_limit_mrad_s);
  // the next face ahead (inside the guard, beyond back_mm): the guard's turn away
  o = step(input(az, cm(11), kNo));
  EXPECT_EQ(o.v1_mrad_s, 0);
  EXPECT_GT(o.v2_mrad_s, 0);
  for (int i = 0; i < 20 && o.v1_mrad_s == 0; ++i) o = step(input(az));
  EXPECT_EQ(o.v1_mrad_s, p.step3_v1_mrad_s);
  EXPECT_EQ(o.v2_mrad_s, 0);  // still blind: straight on, no turn back into it
  o = step(input(az, kNo, kNo, cm(20), kNo, cm(20)));
  EXPECT_EQ(o.v2_mrad_s, -p.v2_limit_mrad_s);  // echo again: Eq. 8
  o = step(input(az));
  EXPECT_LT(o.v2_mrad_s, 0);  // a new blind turn, without the hold
  // 0: the paper's blind turn at v2_limit.
  p.blind_arc_mm = 0;
  o = step(input(az));
  EXPECT_EQ(o.v2_mrad_s, -p.v2_limit_mrad_s);
}

TEST_F(Core, LeftSideIsTheMirrorImageAtTheWheels) {
  p.wall_side = WF_SIDE_LEFT;
  wf_init(&s, &p);
  step(input(0, cm(20), cm(20)));
  const wf_output_t o = step(input(10));
  EXPECT_EQ(o.step, WF_STEP_ALIGN);
  EXPECT_EQ(o.v2_mrad_s, -200);  // turn right (CW)
  // Mirror of Table 1's Step 2: right wheel 0.6, left wheel 1.24 rad/s.
  EXPECT_NEAR(forward_right(o.right_pulse_us), 0.6, 0.05);
  EXPECT_NEAR(forward_left(o.left_pulse_us), 1.24, 0.05);
}

TEST_F(Core, Eq8HugeGainsSaturateWithoutOverflow) {
  p.kp1_q16 = WF_GAIN_MAX_Q16;
  p.kd1_q16 = WF_GAIN_MAX_Q16;
  p.v2_limit_mrad_s = 10000;
  ASSERT_EQ(wf_params_check(&p), WF_OK);
  const uint16_t az = to_follow();
  wf_output_t o = step(input(az, kNo, kNo, kNo, kNo, kNo));  // e = d - 5 m
  EXPECT_EQ(o.v2_mrad_s, -10000);
  o = step(input(az, kNo, kNo, cm(1), kNo, cm(1)));  // case 4: left
  EXPECT_EQ(o.v2_mrad_s, 10000);
  EXPECT_GE(o.left_pulse_us, 1300);
  EXPECT_LE(o.right_pulse_us, 1700);
}

// ---------------------------------------------------------------- Step 2

// Feeds U5 samples (cm, < 0 = no echo) and returns the index of the sample at
// which Step 2 ended (-1 if it did not).
int align_end(Core& t, wf_state_t& s, const wf_params_t& p, const std::vector<double>& u5) {
  (void)t;
  uint16_t az = 0;
  for (size_t i = 0; i < u5.size(); ++i) {
    az = static_cast<uint16_t>((az + 3600 - 12) % 3600);
    wf_input_t in = input(az, kNo, kNo, kNo, kNo, u5[i] < 0 ? kNo : cm(u5[i]));
    wf_output_t o{};
    wf_step(&s, &p, &in, &o);
    if (o.step == WF_STEP_FOLLOW) {
      EXPECT_EQ(o.left_pulse_us, 1500);  // Eq. 7: MR => Stop
      EXPECT_EQ(o.right_pulse_us, 1500);
      return static_cast<int>(i);
    }
    EXPECT_EQ(o.step, WF_STEP_ALIGN);
    EXPECT_GT(o.v2_mrad_s, 0);
  }
  return -1;
}

TEST_F(Core, Step2EndsJustAfterTheMinimum) {
  step(input(0, cm(20), cm(20)));
  //                      0   1   2   3   4   5   6   7   8   9  10  11
  const std::vector<double> u5 = {-1, -1, 40, 35, 30, 26, 23, 21, 20, 20.5, 21.5, 23, 25, 28};
  const int end = align_end(*this, s, p, u5);
  // The minimum is sample 8 (20 cm): not before it, and within 3 samples.
  EXPECT_GT(end, 8);
  EXPECT_LE(end, 11);
}

TEST_F(Core, Step2IgnoresASingleNoisyDip) {
  step(input(0, cm(20), cm(20)));
  // A dip to 12 cm at sample 4 (noise), then the real minimum 20 cm at 9.
  const std::vector<double> u5 = {-1, 40, 35, 30, 12, 28, 25, 23, 21, 20, 20.5, 22, 24, 27};
  const int end = align_end(*this, s, p, u5);
  EXPECT_GT(end, 9);
  EXPECT_LE(end, 12);
}

TEST_F(Core, Step2IgnoresASingleNoisySpikeOrDropout) {
  step(input(0, cm(20), cm(20)));
  // A spike (35 cm) at 5 and a no-echo dropout at 8 on the way down.
  const std::vector<double> u5 = {40, 35, 30, 27, 25, 35, 23, 22, -1, 21, 20, 21, 22.5, 25};
  const int end = align_end(*this, s, p, u5);
  EXPECT_GT(end, 10);
  EXPECT_LE(end, 13);
}

TEST_F(Core, Step2LiteralNoiseFreeRiseIsEnough) {
  step(input(0, cm(20), cm(20)));
  // Eq. 7 on clean data: ends once the readings grow (the paper after one
  // rise; here after WF_ALIGN_RISE_TICKS over the filtered minimum).
  const std::vector<double> u5 = {30, 25, 22, 20, 22, 25, 30, 35};
  const int end = align_end(*this, s, p, u5);
  EXPECT_GT(end, 3);
  EXPECT_LE(end, 3 + 1 + WF_ALIGN_RISE_TICKS);
}

// ---------------------------------------------------------------- Step 4

TEST_F(Core, Step4FiresInTheWindowRightSide) {
  uint16_t az = to_follow();
  // Follow the wall while turning clockwise toward east; no leave until near
  // 90 deg (leave heading = target 0 + 90).
  int fired_at = -1;
  for (int a = az; a < 3600 + 900; a += 15) {
    const uint16_t z = static_cast<uint16_t>(a % 3600);
    const wf_output_t o = step(input(z, kNo, kNo, cm(10), kNo, cm(10)));
    if (o.events & WF_EVENT_LEAVE) {
      fired_at = z;
      EXPECT_EQ(o.step, WF_STEP_LEAVE);
      EXPECT_EQ(o.left_pulse_us, 1500);
      break;
    }
    EXPECT_EQ(o.step, WF_STEP_FOLLOW) << z;
  }
  ASSERT_GE(fired_at, 0);
  EXPECT_LE(std::abs(fired_at - 900), 20);
}

TEST_F(Core, Step4FiresOnACrossingRightSide) {
  uint16_t az = to_follow();
  (void)az;
  EXPECT_EQ(step(input(600, kNo, kNo, cm(10), kNo, cm(10))).step, WF_STEP_FOLLOW);
  const wf_output_t o = step(input(1200, kNo, kNo, cm(10), kNo, cm(10)));  // jumps 60 -> 120
  EXPECT_TRUE(o.events & WF_EVENT_LEAVE);
  EXPECT_EQ(o.step, WF_STEP_LEAVE);
}

TEST_F(Core, Step4DoesNotFireOnTheOppositeHeading) {
  to_follow();
  // 265 -> 275 deg crosses leave + 180, not the leave heading.
  EXPECT_EQ(step(input(2650, kNo, kNo, cm(10), kNo, cm(10))).step, WF_STEP_FOLLOW);
  const wf_output_t o = step(input(2750, kNo, kNo, cm(10), kNo, cm(10)));
  EXPECT_EQ(o.events & WF_EVENT_LEAVE, 0);
  EXPECT_EQ(o.step, WF_STEP_FOLLOW);
}

TEST_F(Core, Step4LeftSideWindowAndCrossing) {
  p.wall_side = WF_SIDE_LEFT;
  wf_init(&s, &p);
  to_follow();
  EXPECT_EQ(step(input(3000, kNo, kNo, kNo, cm(10), kNo, cm(10))).step, WF_STEP_FOLLOW);
  wf_output_t o = step(input(2400, kNo, kNo, kNo, cm(10), kNo, cm(10)));  // 300 -> 240 crosses 270
  EXPECT_TRUE(o.events & WF_EVENT_LEAVE);
  // Window: a fresh run that reaches 271 deg.
  wf_init(&s, &p);
  to_follow();
  EXPECT_EQ(step(input(2900, kNo, kNo, kNo, cm(10), kNo, cm(10))).step, WF_STEP_FOLLOW);
  o = step(input(2710, kNo, kNo, kNo, cm(10), kNo, cm(10)));
  EXPECT_TRUE(o.events & WF_EVENT_LEAVE);
}

TEST_F(Core, Step4TurnsTowardTheTargetThenDrivesAndRehits) {
  p.target_az_ddeg = 450;  // target heading 45 deg: leave heading 135
  wf_init(&s, &p);
  to_follow(450);
  wf_output_t o = step(input(1340, kNo, kNo, cm(10), kNo, cm(10)));
  ASSERT_TRUE(o.events & WF_EVENT_LEAVE);
  // Turn counter-clockwise (away from the obstacle on the right) at Step 2's
  // speeds until the heading is within the window of 45 deg.
  int az = 1340;
  int turning = 0;
  for (; turning < 200; ++turning) {
    o = step(input(static_cast<uint16_t>(az)));
    ASSERT_EQ(o.step, WF_STEP_LEAVE);
    if (o.v1_mrad_s != p.step2_v1_mrad_s) break;
    EXPECT_EQ(o.v2_mrad_s, p.step2_v2_mrad_s);
    az -= 12;
  }
  EXPECT_LT(turning, 200);
  EXPECT_LE(std::abs(az - 450), 20 + 12);
  EXPECT_EQ(o.v1_mrad_s, p.step1_v1_mrad_s);  // driving on
  // A new obstacle ahead: HIT again, back to Step 2.
  o = step(input(450, cm(20), cm(20)));
  EXPECT_TRUE(o.events & WF_EVENT_HIT);
  EXPECT_EQ(o.step, WF_STEP_ALIGN);
}

TEST_F(Core, HeadingHoldSteersBackTowardTheTarget) {
  p.scan_ddeg = 0;  // the paper's hold (the scan replaces it: below)
  wf_init(&s, &p);
  wf_output_t o = step(input(50));  // 5 deg east of target 0: turn left
  EXPECT_GT(o.v2_mrad_s, 0);
  o = step(input(3550));  // 5 deg west: turn right
  EXPECT_LT(o.v2_mrad_s, 0);
  o = step(input(5));  // inside the dead band: straight (Table 1)
  EXPECT_EQ(o.v2_mrad_s, 0);
  o = step(input(1800));  // way off: saturated at step2_v2
  EXPECT_EQ(std::abs(o.v2_mrad_s), p.step2_v2_mrad_s);
}

// ---------------------------------------------------------------- safety

bool is_stop(const wf_output_t& o) {
  return o.left_pulse_us == 1500 && o.right_pulse_us == 1500;
}

TEST_F(Core, NoEchoEverywhereInStep1NeverHitsOrTurns) {
  p.scan_ddeg = 0;  // the paper: straight
  wf_init(&s, &p);
  for (int k = 0; k < 500; ++k) {
    const wf_output_t o = step(input(0));
    ASSERT_EQ(o.step, WF_STEP_TO_TARGET);
    ASSERT_EQ(o.events, 0);
    ASSERT_EQ(o.v2_mrad_s, 0);
  }
}

// The scan (default): with nothing ahead the heading swings at step2_v2
// between target - scan and target + scan; it reverses only past the edge.
TEST_F(Core, ScanSwingsTheHeadingWithinItsAmplitudeWhileNothingIsAhead) {
  ASSERT_GT(p.scan_ddeg, 0u);
  const int amp = p.scan_ddeg;
  int az = 0, lo = 0, hi = 0, reversals = 0, last = 0;
  for (int k = 0; k < 2000; ++k) {
    const wf_output_t o = step(input(static_cast<uint16_t>((az + 3600) % 3600)));
    ASSERT_EQ(o.step, WF_STEP_TO_TARGET);
    ASSERT_EQ(std::abs(o.v2_mrad_s), p.step2_v2_mrad_s);
    if (last && o.v2_mrad_s != last) ++reversals;
    last = o.v2_mrad_s;
    az -= o.v2_mrad_s > 0 ? 7 : -7;  // a left turn (v2 > 0) lowers the azimuth
    lo = std::min(lo, az);
    hi = std::max(hi, az);
  }
  EXPECT_GT(reversals, 20);
  EXPECT_LE(hi, amp + 7);
  EXPECT_GE(lo, -amp - 7);
  EXPECT_GE(hi, amp);
  EXPECT_LE(lo, -amp);
}

// Something ahead within the gate: the heading hold, so that Eq. 6 meets it
// square; a single forward sonar within safe_D with the other one silent is
// a hit (a vertex only one beam hears), with the front guard on.
TEST_F(Core, ScanHoldsTheHeadingWithAnEchoAheadAndOneSilentBeamCanHit) {
  wf_output_t o = step(input(0, cm(40), kNo));
  EXPECT_EQ(o.v2_mrad_s, 0);  // on the heading: the hold's dead band
  o = step(input(50, cm(40), kNo));
  EXPECT_GT(o.v2_mrad_s, 0);
  EXPECT_LT(o.v2_mrad_s, p.step2_v2_mrad_s);  // the hold's gain, not the scan
  o = step(input(0, kNo, cm(20)));
  EXPECT_EQ(o.events & WF_EVENT_HIT, WF_EVENT_HIT);
  p.front_guard_mm = 0;  // the paper's Eq. 6: both beams
  wf_init(&s, &p);
  o = step(input(0, kNo, cm(20)));
  EXPECT_EQ(o.events, 0);
}

TEST_F(Core, NoEchoEverywhereInStep2TurnsBoundedThenStops) {
  p.align_fallback_ddeg = 0;  // the paper: no fallback to Step 3
  wf_init(&s, &p);
  step(input(0, cm(20), cm(20)));
  int az = 0;
  bool stopped = false;
  for (int k = 0; k < 400 && !stopped; ++k) {
    az = (az + 3600 - 12) % 3600;
    const wf_output_t o = step(input(static_cast<uint16_t>(az)));
    if (is_stop(o)) {
      stopped = true;
      EXPECT_EQ(o.step, WF_STEP_STOPPED);
    } else {
      EXPECT_EQ(o.step, WF_STEP_ALIGN);
      EXPECT_EQ(o.v2_mrad_s, p.step2_v2_mrad_s);
    }
  }
  EXPECT_TRUE(stopped);
  // It stays stopped whatever comes next.
  EXPECT_TRUE(is_stop(step(input(0, cm(20), cm(20), cm(10), cm(10), cm(10), cm(10)))));
}

TEST_F(Core, NoEchoEverywhereInStep3EndsInAStop) {
  // Compass stuck (robot not turning): stop after WF_LOST_MAX_TICKS (the
  // paper-side core: lost_leave off).
  p.lost_leave = 0;
  wf_init(&s, &p);
  int az = to_follow();
  int k = 0;
  for (; k < 1000; ++k) {
    const wf_output_t o = step(input(static_cast<uint16_t>(az)));
    if (is_stop(o)) {
      EXPECT_EQ(o.step, WF_STEP_STOPPED);
      break;
    }
    // Until then: Eq. 8 case 1 toward the lost wall, saturated.
    ASSERT_EQ(o.step, WF_STEP_FOLLOW);
    ASSERT_EQ(o.v2_mrad_s, -p.v2_limit_mrad_s);
  }
  EXPECT_EQ(k, static_cast<int>(WF_LOST_MAX_TICKS));
  EXPECT_TRUE(is_stop(step(input(static_cast<uint16_t>(az), kNo, kNo, cm(10), kNo, cm(10)))));
}

TEST_F(Core, LostWallInStep3GoesOnTowardTheTargetWithLostLeave) {
  // The default lost_leave: after WF_LOST_MAX_TICKS without a side echo the
  // robot leaves (one stop tick, LEAVE) and drives on toward the target at
  // once, without Step 4's turn away; an obstacle ahead is a hit again.
  ASSERT_NE(p.lost_leave, 0);
  const uint16_t az = to_follow(3000);  // Step 3 heading about 290 deg
  wf_output_t o{};
  for (uint32_t k = 0; k <= WF_LOST_MAX_TICKS; ++k) o = step(input(az));
  EXPECT_EQ(o.step, WF_STEP_LEAVE);
  EXPECT_TRUE(o.events & WF_EVENT_LEAVE);
  EXPECT_TRUE(is_stop(o));
  o = step(input(az));
  EXPECT_EQ(o.step, WF_STEP_LEAVE);
  EXPECT_EQ(o.v1_mrad_s, p.step1_v1_mrad_s);  // Step 1's drive, not Step 2's turn
  EXPECT_LT(o.v2_mrad_s, 0);  // toward target_az 0: right, the shorter way (not away)
  o = step(input(az, cm(20), cm(20)));
  EXPECT_TRUE(o.events & WF_EVENT_HIT);
  EXPECT_EQ(o.step, WF_STEP_ALIGN);
}

TEST_F(Core, NoEchoEverywhereInStep3SpinningEndsInStopOrLeave) {
  // Spinning toward the lost wall: either the heading passes the leave
  // heading (Step 4: turn to the target) or, with the leave heading far
  // off, the turn limit stops it. Never anything else.
  for (int dir = -1; dir <= 1; dir += 2) {
    SetUp();
    int az = to_follow();
    bool ended = false;
    for (int k = 0; k < 200 && !ended; ++k) {
      az = (az + 3600 + dir * 30) % 3600;
      const wf_output_t o = step(input(static_cast<uint16_t>(az)));
      if (is_stop(o)) {
        ended = true;
        EXPECT_TRUE(o.step == WF_STEP_STOPPED || (o.events & WF_EVENT_LEAVE)) << int(o.step);
      } else {
        ASSERT_EQ(o.step, WF_STEP_FOLLOW);
      }
    }
    EXPECT_TRUE(ended);
  }
}

TEST_F(Core, OutOfRangeInputsGiveASafeStopAndKeepTheState) {
  to_follow();
  const wf_state_t before = s;
  const wf_input_t bad[] = {input(3600), input(0xFFFF), input(100, 0), input(100, kNo, 30001),
                            input(100, kNo, kNo, kNo, kNo, 65534)};
  for (const wf_input_t& in : bad) {
    const wf_output_t o = step(in);
    EXPECT_TRUE(is_stop(o));
    EXPECT_EQ(o.step, WF_STEP_STOPPED);
    EXPECT_EQ(s.step, before.step);
    EXPECT_EQ(s.prev_az_ddeg, before.prev_az_ddeg);
  }
  // And it carries on afterwards.
  EXPECT_EQ(step(input(before.prev_az_ddeg, kNo, kNo, cm(10), kNo, cm(10))).step, WF_STEP_FOLLOW);
}

TEST_F(Core, NullPointersAreSafe) {
  wf_output_t o{};
  o.left_pulse_us = 1234;
  wf_input_t in = input(0);
  wf_step(nullptr, &p, &in, &o);
  EXPECT_TRUE(is_stop(o));
  o.left_pulse_us = 1234;
  wf_step(&s, nullptr, &in, &o);
  EXPECT_TRUE(is_stop(o));
  wf_step(&s, &p, &in, nullptr);  // must not crash
  EXPECT_NE(wf_params_check(nullptr), WF_OK);
}

// ---------------------------------------------------------------- params

TEST(CoreParams, CheckRejectsBadParams) {
  struct Bad {
    void (*mutate)(wf_params_t*);
    int code;
  };
  const Bad bad[] = {
      {[](wf_params_t* q) { q->wall_side = 2; }, WF_EPARAM_SIDE},
      {[](wf_params_t* q) { q->target_az_ddeg = 3600; }, WF_EPARAM_AZIMUTH},
      {[](wf_params_t* q) { q->leave_window_ddeg = 451; }, WF_EPARAM_AZIMUTH},
      {[](wf_params_t* q) { q->safe_D_mm = 0; }, WF_EPARAM_DISTANCE},
      {[](wf_params_t* q) { q->d_mm = 0; }, WF_EPARAM_DISTANCE},
      {[](wf_params_t* q) { q->echo_us_per_cm = 0; }, WF_EPARAM_DISTANCE},
      {[](wf_params_t* q) { q->kp1_q16 = -1; }, WF_EPARAM_GAIN},
      {[](wf_params_t* q) { q->kd2_q16 = WF_GAIN_MAX_Q16 + 1; }, WF_EPARAM_GAIN},
      {[](wf_params_t* q) { q->step1_v1_mrad_s = 0; }, WF_EPARAM_SPEED},
      {[](wf_params_t* q) { q->step2_v2_mrad_s = -200; }, WF_EPARAM_SPEED},
      {[](wf_params_t* q) { q->v2_limit_mrad_s = 10001; }, WF_EPARAM_SPEED},
      {[](wf_params_t* q) { q->wheel_radius_um = 0; }, WF_EPARAM_GEOMETRY},
      {[](wf_params_t* q) { q->half_track_um = 10; }, WF_EPARAM_GEOMETRY},
      {[](wf_params_t* q) { q->left.n = 1; }, WF_EPARAM_CURVE},
      {[](wf_params_t* q) { q->right.n = WF_CURVE_MAX + 1; }, WF_EPARAM_CURVE},
      {[](wf_params_t* q) { q->left.wheel_mrad_s[3] = q->left.wheel_mrad_s[2]; },
       WF_EPARAM_CURVE},
      {[](wf_params_t* q) { q->right.pulse_us[0] = 3000; }, WF_EPARAM_CURVE},
  };
  for (const Bad& b : bad) {
    wf_params_t q;
    wf_params_default(&q);
    b.mutate(&q);
    EXPECT_EQ(wf_params_check(&q), b.code);
    // A core initialised with them only ever stops.
    wf_state_t st;
    wf_init(&st, &q);
    wf_input_t in = input(0);
    wf_output_t o{};
    wf_step(&st, &q, &in, &o);
    EXPECT_TRUE(is_stop(o));
    EXPECT_EQ(o.step, WF_STEP_STOPPED);
  }
}

TEST(CoreParams, DefaultsAreThePapers) {
  wf_params_t q;
  wf_params_default(&q);
  EXPECT_EQ(q.kp1_q16, 32768);  // 0.5
  EXPECT_NEAR(q.kd1_q16 / 65536.0, 0.1, 1e-4);
  EXPECT_NEAR(q.kp2_q16 / 65536.0, 0.2, 1e-4);
  EXPECT_NEAR(q.kd2_q16 / 65536.0, 0.04, 1e-4);
  EXPECT_EQ(q.step1_v1_mrad_s, 1000);
  EXPECT_EQ(q.step2_v1_mrad_s, 600);
  EXPECT_EQ(q.step2_v2_mrad_s, 200);
  EXPECT_EQ(q.step3_v1_mrad_s, 1500);
  EXPECT_EQ(q.d_mm, 100);
  EXPECT_EQ(q.leave_window_ddeg, 20);
  EXPECT_EQ(q.echo_us_per_cm, 60);
  EXPECT_EQ(q.wheel_radius_um, 33000);
  EXPECT_EQ(q.half_track_um, 52850);
}

}  // namespace
