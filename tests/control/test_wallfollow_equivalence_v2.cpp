// The control core after the cycle-budget rework (src/control/wallfollow.c)
// against the core just before it (tests/control/reference/wallfollow_v2.c,
// run as wf_ref2_*), with every feature beyond the paper in play (point
// goal, gate, front guard, align fallback, blind turn, hit bound): every
// output and every byte of the state must be bit-identical, for random and
// edge inputs, params and states, and tick by tick in the closed-loop
// scenarios of both goal modes with the project's defaults. The point goal's
// decision now sees the pose through the previous tick (wf_step_output
// before wf_step_update): it is compared on inputs without wheel travel
// (where the reference's pose is that pose too), and its dead reckoning on
// any input. The reference's
// sine and bearing are the current core's tables computed the plain way
// (they replaced its polynomials; test_wallfollow_arith.cpp holds them to
// the true functions).
#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <random>

#include "closed_loop.hpp"
#include "echorig/control/core_io.hpp"
#include "echorig/control/wallfollow.h"
#include "echorig/world.hpp"
#include "reference/wallfollow_ref2.h"

namespace {

static_assert(sizeof(wf_state_t) == 104, "wf_state_t has no padding to compare");
// The state the reference knows: all but what wf_init derives or clears
// for the servo curves and the blind arc (slopes, last lookups, the
// numerator), which the reference never reads or writes (the outputs show
// that they hold), and the split's: the azimuth change and the target view
// wf_step_update leaves for the next decision.
constexpr size_t kRefState = offsetof(wf_state_t, slope_q16);
static_assert(kRefState + sizeof(wf_state_t::slope_q16) + sizeof(wf_state_t::memo_w) +
                      sizeof(wf_state_t::memo_pulse) + sizeof(wf_state_t::daz_ddeg) +
                      sizeof(wf_state_t::arc_num) + sizeof(wf_state_t::goal_bearing_ddeg) +
                      sizeof(wf_state_t::goal_near_q2) ==
                  sizeof(wf_state_t),
              "slopes, memo and numerator last");
static_assert(sizeof(wf_output_t) == 12, "wf_output_t has no padding to compare");

using Rng = std::mt19937_64;

int64_t uni(Rng& g, int64_t lo, int64_t hi) {
  return std::uniform_int_distribution<int64_t>(lo, hi)(g);
}

// lo..hi, with the edges (and their neighbours) often.
int64_t pick(Rng& g, int64_t lo, int64_t hi) {
  switch (uni(g, 0, 7)) {
    case 0: return lo;
    case 1: return hi;
    case 2: return lo + 1 <= hi ? lo + 1 : lo;
    case 3: return hi - 1 >= lo ? hi - 1 : hi;
    default: return uni(g, lo, hi);
  }
}

void random_curve(Rng& g, wf_curve_t& c) {
  const int n = static_cast<int>(uni(g, 2, WF_CURVE_MAX));
  c = wf_curve_t{};
  c.n = static_cast<uint8_t>(n);
  int64_t lo = -32768, hi = 32767;
  const int mode = static_cast<int>(uni(g, 0, 2));
  if (mode == 1) {
    lo = uni(g, -6000, 0);
    hi = uni(g, lo + n, 6000);
  }
  if (mode == 2) {  // dense knots: short segments
    lo = pick(g, -32768, 32767 - n);
    hi = uni(g, lo + n, std::min<int64_t>(32767, lo + n + uni(g, 0, 200)));
  }
  int64_t prev = pick(g, lo, hi - n + 1);
  for (int i = 0; i < n; ++i) {
    const int64_t left = n - 1 - i;
    const int64_t w = i == 0 ? prev : uni(g, prev + 1, hi - left);
    c.wheel_mrad_s[i] = static_cast<int16_t>(w);
    prev = w;
    c.pulse_us[i] = static_cast<uint16_t>(pick(g, 500, 2500));
  }
}

int32_t random_gain(Rng& g) {
  if (uni(g, 0, 1)) return static_cast<int32_t>(pick(g, 0, WF_GAIN_MAX_Q16));
  const int64_t unit = int64_t{1} << uni(g, 6, 16);
  return static_cast<int32_t>(unit * uni(g, 0, WF_GAIN_MAX_Q16 / unit));
}

// Params that pass wf_params_check, the features beyond the paper included.
wf_params_t random_params(Rng& g) {
  wf_params_t p;
  wf_params_default(&p);
  if (uni(g, 0, 1)) p.goal = WF_GOAL_POINT;
  if (uni(g, 0, 4) == 0) return p;
  p.target_az_ddeg = static_cast<uint16_t>(pick(g, 0, 3599));
  p.wall_side = static_cast<uint8_t>(uni(g, 0, 1));
  p.echo_us_per_cm = static_cast<uint16_t>(uni(g, 0, 1) ? pick(g, 1, 1000) : uni(g, 50, 70));
  p.safe_D_mm = static_cast<uint16_t>(pick(g, 1, 4000));
  p.d_mm = static_cast<uint16_t>(pick(g, 1, 2000));
  p.kp1_q16 = random_gain(g);
  p.kd1_q16 = random_gain(g);
  p.kp2_q16 = random_gain(g);
  p.kd2_q16 = random_gain(g);
  p.step1_v1_mrad_s = static_cast<int16_t>(pick(g, 1, 10000));
  p.step2_v1_mrad_s = static_cast<int16_t>(pick(g, 0, 10000));
  p.step2_v2_mrad_s = static_cast<int16_t>(pick(g, 1, 10000));
  p.step3_v1_mrad_s = static_cast<int16_t>(pick(g, 1, 10000));
  p.v2_limit_mrad_s = static_cast<int16_t>(pick(g, 1, 10000));
  p.leave_window_ddeg = static_cast<uint16_t>(pick(g, 0, 450));
  p.wheel_radius_um = static_cast<uint16_t>(uni(g, 0, 1) ? pick(g, 1000, 65535) : uni(g, 30000, 36000));
  p.half_track_um = static_cast<uint16_t>(uni(g, 0, 1) ? pick(g, 1000, 65535) : uni(g, 48000, 56000));
  if (uni(g, 0, 1)) random_curve(g, p.left);
  if (uni(g, 0, 1)) random_curve(g, p.right);
  p.gate_mm = static_cast<uint16_t>(uni(g, 0, 2) ? pick(g, 0, 4000) : 0);
  p.align_fallback_ddeg = static_cast<uint16_t>(pick(g, 0, 1800));
  p.blind_v2_mrad_s = static_cast<uint16_t>(uni(g, 0, 1) ? pick(g, 0, 10000) : 0);
  p.front_guard_mm = static_cast<uint16_t>(uni(g, 0, 2) ? pick(g, 0, 4000) : 0);
  p.max_hits = static_cast<uint8_t>(pick(g, 0, 255));
  p.target_x_mm = static_cast<int16_t>(pick(g, -WF_POINT_MAX_MM, WF_POINT_MAX_MM));
  p.target_y_mm = static_cast<int16_t>(pick(g, -WF_POINT_MAX_MM, WF_POINT_MAX_MM));
  p.tolerance_mm = static_cast<uint16_t>(pick(g, 1, 2000));
  p.half_tick_q10 = static_cast<uint16_t>(uni(g, 0, 1) ? pick(g, 1, 65535) : uni(g, 2000, 5000));
  p.turn_v2_mrad_s = static_cast<int16_t>(pick(g, 1, 10000));
  p.scan_ddeg = static_cast<uint16_t>(uni(g, 0, 1) ? pick(g, 0, 900) : 0);
  p.blind_arc_mm = static_cast<uint16_t>(uni(g, 0, 1) ? pick(g, 0, 1000) : 0);
  p.guard_turn_ddeg = static_cast<uint16_t>(uni(g, 0, 1) ? pick(g, 0, 1800) : 0);
  p.lost_leave = static_cast<uint8_t>(uni(g, 0, 1));  // a switch: 0 or 1 (checked)
  p.loop_leave = static_cast<uint8_t>(uni(g, 0, 1));  // a switch: 0 or 1 (checked)
  p.side_guard_mm = static_cast<uint16_t>(uni(g, 0, 1) ? pick(g, 0, 4000) : 0);
  p.leave_spin = static_cast<uint8_t>(uni(g, 0, 1));  // a switch: 0 or 1 (checked)
  p.align_spin_mm = static_cast<uint16_t>(uni(g, 0, 1) ? pick(g, 0, 4000) : 0);
  p.back_mm = static_cast<uint16_t>(uni(g, 0, 1) ? pick(g, 0, 4000) : 0);
  p.side_spin_mm = static_cast<uint16_t>(uni(g, 0, 1) ? pick(g, 0, 4000) : 0);
  p.scan_side_mm = static_cast<uint16_t>(uni(g, 0, 1) ? pick(g, 0, 4000) : 0);
  return p;
}

uint16_t random_echo(Rng& g, bool allow_invalid) {
  switch (uni(g, 0, 9)) {
    case 0: return WF_NO_ECHO;
    case 1: return static_cast<uint16_t>(pick(g, 1, WF_ECHO_MAX_US));
    case 2:
      if (allow_invalid) return static_cast<uint16_t>(uni(g, 0, 1) ? 0 : pick(g, 30001, 65534));
      return 1;
    case 3: return static_cast<uint16_t>(uni(g, 1, 3000));
    default: return static_cast<uint16_t>(uni(g, 60, 2400));
  }
}

wf_input_t random_input(Rng& g, const wf_state_t& s, bool allow_invalid) {
  wf_input_t in{};
  in.tick = static_cast<uint32_t>(uni(g, 0, 0xFFFFFFFFll));
  for (uint16_t& e : in.echo_us) e = random_echo(g, allow_invalid);
  if (allow_invalid && uni(g, 0, 63) == 0)
    in.azimuth_ddeg = static_cast<uint16_t>(pick(g, 3600, 65535));
  else if (uni(g, 0, 1))
    in.azimuth_ddeg = static_cast<uint16_t>(pick(g, 0, 3599));
  else
    in.azimuth_ddeg = static_cast<uint16_t>((s.prev_az_ddeg % 3600 + 3600 + uni(g, -60, 60)) % 3600);
  // encoders: small increments from the last counts (a moving robot), or anything
  const int32_t l = static_cast<int16_t>(s.enc_l), r = static_cast<int16_t>(s.enc_r);
  if (uni(g, 0, 2)) {
    in.left_ticks = l + static_cast<int32_t>(pick(g, -40, 40)) + 65536 * static_cast<int32_t>(uni(g, -3, 3));
    in.right_ticks = r + static_cast<int32_t>(pick(g, -40, 40));
  } else {
    in.left_ticks = static_cast<int32_t>(uni(g, INT32_MIN, INT32_MAX));
    in.right_ticks = static_cast<int32_t>(uni(g, INT32_MIN, INT32_MAX));
  }
  return in;
}

// The flags bits that only live between wf_step_output and wf_step_update
// (the pose update owed, H owed), and the flags2 bits the reference lacks
// (the line test and the arrival on the view wf_step_update prepared).
constexpr uint8_t kTransient = 0x30;
constexpr uint8_t kViewBits = 0xC0;

// Random states, the point goal's pose estimate and hit memory included.
wf_state_t random_state(Rng& g, const wf_params_t& p) {
  wf_state_t s;
  wf_init(&s, &p);
  if (uni(g, 0, 3) == 0) return s;
  s.step = static_cast<uint8_t>(uni(g, 0, 7) == 0 ? uni(g, 0, 255) : uni(g, 1, 4));
  s.flags = static_cast<uint8_t>((uni(g, 0, 15) == 0 ? uni(g, 0, 255) : uni(g, 0, 7)) |
                                 (uni(g, 0, 3) == 0 ? 0x40 : 0));  // Steps 2/4's spin
  s.prev_side_mm = static_cast<uint16_t>(uni(g, 0, 3) == 0 ? 0xFFFF : pick(g, 0, 5000));
  s.side_min_mm = static_cast<uint16_t>(uni(g, 0, 3) == 0 ? 0xFFFF : pick(g, 0, 5000));
  s.rise_count = static_cast<uint8_t>(pick(g, 0, 255));
  s.last_angle_mm = static_cast<int8_t>(pick(g, -128, 127));
  s.e_prev_mm = static_cast<int16_t>(pick(g, -5000, 5000));
  s.prev_az_ddeg = static_cast<uint16_t>(uni(g, 0, 15) == 0 ? pick(g, 0, 65535) : pick(g, 0, 3599));
  s.turned_ddeg = static_cast<uint16_t>(pick(g, 0, 65535));
  s.ticks_in_step = static_cast<uint16_t>(pick(g, 0, 65535));
  s.lost_ticks = static_cast<uint16_t>(pick(g, 0, 65535));
  const int64_t m = int64_t{WF_POINT_MAX_MM} * 1024;
  s.x_q10 = static_cast<int32_t>(uni(g, 0, 7) ? pick(g, -m, m) : pick(g, -2 * m, 2 * m));
  s.y_q10 = static_cast<int32_t>(uni(g, 0, 7) ? pick(g, -m, m) : pick(g, -2 * m, 2 * m));
  s.enc_l = static_cast<int16_t>(pick(g, -32768, 32767));
  s.enc_r = static_cast<int16_t>(pick(g, -32768, 32767));
  s.hit_x_mm = static_cast<int16_t>(pick(g, -WF_POINT_MAX_MM, WF_POINT_MAX_MM));
  s.hit_y_mm = static_cast<int16_t>(pick(g, -WF_POINT_MAX_MM, WF_POINT_MAX_MM));
  s.hit_d2 = static_cast<uint32_t>(pick(g, 0, 2048LL * 1024 * 1024));
  s.flags2 = static_cast<uint8_t>(uni(g, 0, 7) | (uni(g, 0, 3) == 0 ? 0x20 : 0));  // Step 2's spin
  s.hits = static_cast<uint8_t>(pick(g, 0, 255));
  s.guard_left_ddeg = static_cast<uint16_t>(uni(g, 0, 1) ? pick(g, 0, 65535) : 0);
  s.loop_ddeg = static_cast<int16_t>(uni(g, 0, 1) ? pick(g, -4000, 4000) : pick(g, -32768, 32767));
  s.flags = static_cast<uint8_t>(s.flags & ~kTransient);  // clear at every tick boundary
  return s;
}

// a and b equal in the reference's state, the view bits of flags2 aside.
bool same_ref_state(wf_state_t a, wf_state_t b) {
  a.flags2 = static_cast<uint8_t>(a.flags2 & ~kViewBits);
  b.flags2 = static_cast<uint8_t>(b.flags2 & ~kViewBits);
  return std::memcmp(&a, &b, kRefState) == 0;
}

// The new core's decision on s0 (wf_step_output): the area goal as is; a pose goal with the view
// of s0's pose prepared first (wf_step_update on an input without wheel
// travel and the owed pose update: the pose does not move), and in's
// encoders those of s0's last counts, so that the reference's decision sees
// the same pose as the new core's.
// An input wf_step decides on (wallfollow.h: valid echoes and azimuth).
bool valid_input(const wf_input_t& in) {
  for (uint16_t e : in.echo_us)
    if (e != WF_NO_ECHO && (e == 0 || e > WF_ECHO_MAX_US)) return false;
  return in.azimuth_ddeg < 3600;
}

void new_step(wf_state_t* a, const wf_params_t& p, wf_input_t* in, wf_output_t* oa) {
  // (a tick that decides nothing leaves the state as it is: then no view
  // is prepared either)
  if (p.goal != WF_GOAL_AREA) {
    a->flags2 |= 0x01;  // WF_G_ENC: the counts of s0 are the last ones
    in->left_ticks = a->enc_l;
    in->right_ticks = a->enc_r;
  }
  if (p.goal != WF_GOAL_AREA && valid_input(*in) && !(a->flags & 0x08)) {
    wf_input_t still = *in;
    still.echo_us[0] = 1;  // any valid reading: the update reads no echo
    still.azimuth_ddeg = 0;
    a->flags |= 0x10;  // WF_F_POSE: as after wf_step_output
    wf_step_update(a, &p, &still);
  }
  wf_step_output(a, &p, in, oa);
}

::testing::AssertionResult same_step(const wf_state_t& s0, const wf_params_t& p,
                                     const wf_input_t& in0, wf_state_t* s_out = nullptr) {
  wf_state_t a = s0, b = s0;
  wf_input_t in = in0;
  wf_output_t oa, ob;
  std::memset(&oa, 0xA5, sizeof oa);
  std::memset(&ob, 0xA5, sizeof ob);
  new_step(&a, p, &in, &oa);
  if (p.goal != WF_GOAL_AREA) b.flags2 |= 0x01;
  wf_ref2_step(&b, &p, &in, &ob);
  // the bookkeeping half: H of a hit, then the next tick's view (and its
  // first line test, which the reference makes at the next tick)
  wf_state_t after = a;
  wf_step_update(&after, &p, &in);
  if (s_out) *s_out = after;
  a.flags = static_cast<uint8_t>(a.flags & ~kTransient);
  if (ob.events & WF_EVENT_HIT) {
    if (after.hit_x_mm != b.hit_x_mm || after.hit_y_mm != b.hit_y_mm || after.hit_d2 != b.hit_d2)
      return ::testing::AssertionFailure() << "H differs (goal " << int(p.goal) << ")";
    a.hit_x_mm = b.hit_x_mm;
    a.hit_y_mm = b.hit_y_mm;
    a.hit_d2 = b.hit_d2;
  }
  if (std::memcmp(&oa, &ob, sizeof oa) != 0)
    return ::testing::AssertionFailure()
           << "output differs: new L/R " << oa.left_pulse_us << "/" << oa.right_pulse_us
           << " step " << int(oa.step) << " ev " << int(oa.events) << " e " << oa.e_k_mm
           << " v1 " << oa.v1_mrad_s << " v2 " << oa.v2_mrad_s << "; ref L/R "
           << ob.left_pulse_us << "/" << ob.right_pulse_us << " step " << int(ob.step)
           << " ev " << int(ob.events) << " e " << ob.e_k_mm << " v1 " << ob.v1_mrad_s
           << " v2 " << ob.v2_mrad_s << " (goal " << int(p.goal) << ", step "
           << int(s0.step) << ")";
  if (ob.events & WF_EVENT_ARRIVED) {  // stopped for good: the line test is moot
    a.flags2 = static_cast<uint8_t>(a.flags2 & ~0x06);
    b.flags2 = static_cast<uint8_t>(b.flags2 & ~0x06);
  }
  if (!same_ref_state(a, b)) {
    size_t at = 0;
    while (at < kRefState && reinterpret_cast<const uint8_t*>(&a)[at] ==
                                 reinterpret_cast<const uint8_t*>(&b)[at])
      ++at;
    return ::testing::AssertionFailure() << "state differs at byte " << at << " (" << int(reinterpret_cast<const uint8_t*>(&a)[at]) << " vs " << int(reinterpret_cast<const uint8_t*>(&b)[at]) << ", from " << int(reinterpret_cast<const uint8_t*>(&s0)[at]) << ") after the step (in step "
                                         << int(s0.step) << ", goal " << int(p.goal) << ")";
  }
  return ::testing::AssertionSuccess();
}

// The dead reckoning of a pose goal on any input (wheel travel included):
// the pose after wf_step_output + wf_step_update equals the reference's
// after its step, which updated the pose before deciding.
bool same_pose(const wf_state_t& a, const wf_state_t& b) {
  return a.x_q10 == b.x_q10 && a.y_q10 == b.y_q10 && a.enc_l == b.enc_l && a.enc_r == b.enc_r &&
         (a.flags2 & 0x01) == (b.flags2 & 0x01);
}

::testing::AssertionResult same_pose_step(const wf_state_t& s0, const wf_params_t& p,
                                          const wf_input_t& in) {
  wf_state_t a = s0, b = s0;
  wf_output_t oa, ob;
  wf_step(&a, &p, &in, &oa);
  wf_ref2_step(&b, &p, &in, &ob);
  if (!same_pose(a, b))
    return ::testing::AssertionFailure() << "pose differs (step " << int(s0.step) << ")";
  return ::testing::AssertionSuccess();
}

TEST(WallfollowEquivalenceV2, DefaultsChecksAndInitAgree) {
  wf_params_t a, b;
  std::memset(&a, 0, sizeof a);
  std::memset(&b, 0, sizeof b);
  wf_params_default(&a);
  wf_ref2_params_default(&b);
  EXPECT_EQ(0, std::memcmp(&a, &b, sizeof a));
  Rng g(11);
  for (int i = 0; i < 200000; ++i) {
    wf_params_t p = random_params(g);
    if (uni(g, 0, 1))
      reinterpret_cast<uint8_t*>(&p)[uni(g, 0, sizeof p - 1)] = static_cast<uint8_t>(uni(g, 0, 255));
    if (p.goal == WF_GOAL_LINE) continue;  // newer than the reference (test_control_core)
    ASSERT_EQ(wf_params_check(&p), wf_ref2_params_check(&p));
    wf_state_t s1, s2;
    std::memset(&s1, 0x5A, sizeof s1);
    std::memset(&s2, 0x5A, sizeof s2);
    wf_init(&s1, &p);
    wf_ref2_init(&s2, &p);
    ASSERT_TRUE(same_ref_state(s1, s2));  // the view's bits: the arrival from the start
  }
}

TEST(WallfollowEquivalenceV2, RandomStepsBitIdentical) {
  Rng g(20261217);
  for (int pset = 0; pset < 20000; ++pset) {
    const wf_params_t p = random_params(g);
    ASSERT_EQ(WF_OK, wf_params_check(&p));
    for (int k = 0; k < 100; ++k) {
      const wf_state_t s = random_state(g, p);
      const wf_input_t in = random_input(g, s, true);
      ASSERT_TRUE(same_step(s, p, in)) << "params set " << pset << " case " << k;
      if (p.goal != WF_GOAL_AREA) {
        ASSERT_TRUE(same_pose_step(s, p, in)) << "params set " << pset << " case " << k;
      }
    }
  }
}

TEST(WallfollowEquivalenceV2, RandomSequencesBitIdentical) {
  Rng g(777);
  for (int run = 0; run < 4000; ++run) {
    const wf_params_t p = random_params(g);
    wf_state_t s = random_state(g, p);
    wf_state_t r = s;  // pose goals: the reference's own run, for the pose
    for (int k = 0; k < 250; ++k) {
      const wf_input_t in = random_input(g, s, uni(g, 0, 31) == 0);
      wf_state_t next;
      if (p.goal == WF_GOAL_AREA) {
        ASSERT_TRUE(same_step(s, p, in, &next)) << "run " << run << " tick " << k;
      } else {
        // both run on; the decisions part (one tick's pose apart), the dead
        // reckoning must not while both are still moving
        const bool both = s.step != WF_STEP_STOPPED && r.step != WF_STEP_STOPPED;
        next = s;
        wf_output_t o, ro;
        wf_step(&next, &p, &in, &o);
        wf_ref2_step(&r, &p, &in, &ro);
        if (both && next.step != WF_STEP_STOPPED && r.step != WF_STEP_STOPPED) {
          ASSERT_TRUE(same_pose(next, r)) << "run " << run << " tick " << k;
        }
        if (!both) r = next;  // start the two over together
      }
      s = next;
    }
  }
}

// Every commanded wheel speed through the inverse servo curves, both goal
// modes (the point goal's turn on the spot shares the wheel term).
TEST(WallfollowEquivalenceV2, EveryWheelSpeedThroughTheCurves) {
  Rng g(6);
  for (int c = 0; c < 40; ++c) {
    wf_params_t p;
    wf_params_default(&p);
    p.goal = c % 2 ? WF_GOAL_POINT : WF_GOAL_AREA;
    if (c > 1) {
      random_curve(g, p.left);
      random_curve(g, p.right);
      p.wheel_radius_um = static_cast<uint16_t>(pick(g, 1000, 65535));
      p.half_track_um = static_cast<uint16_t>(pick(g, 1000, 65535));
    }
    for (int v1 = 1; v1 <= 10000; v1 += (c < 2 ? 1 : 3)) {
      p.step1_v1_mrad_s = static_cast<int16_t>(v1);
      p.step2_v2_mrad_s = static_cast<int16_t>(1 + (v1 * 37) % 10000);
      p.turn_v2_mrad_s = static_cast<int16_t>(1 + (v1 * 53) % 10000);
      p.target_x_mm = static_cast<int16_t>((v1 * 7) % 4000 - 2000);
      ASSERT_EQ(WF_OK, wf_params_check(&p));
      wf_state_t s;
      wf_init(&s, &p);
      wf_input_t in{};
      for (uint16_t& x : in.echo_us) x = WF_NO_ECHO;
      in.azimuth_ddeg = static_cast<uint16_t>((v1 * 13) % 3600);
      ASSERT_TRUE(same_step(s, p, in)) << "curve set " << c << " v1 " << v1;
      if (p.goal != WF_GOAL_AREA) {
        ASSERT_TRUE(same_pose_step(s, p, in));
      }
    }
  }
}

// The closed-loop scenarios with the project's defaults, tick by tick (the
// area goal's; the point goal's decisions differ by the one-tick pose lag,
// tests/control/test_wallfollow_split.cpp holds its contract).
TEST(WallfollowEquivalenceV2, ClosedLoopScenariosTickByTick) {
  using namespace echorig;
  for (const char* name : {"paper", "rot30", "left", "square", "circle", "offset", "rectangle",
                           "clear"}) {
    const Scenario sc = echorig::testing::named_scenario(name);
    const wf_params_t p = to_core_params(sc);
    World w(sc);
    wf_state_t s, r;
    wf_init(&s, &p);
    wf_ref2_init(&r, &p);
    int64_t ticks = 0;
    while (w.time_s() < sc.sim.duration) {
      if (sc.sim.stop_at_target && w.target_reached()) break;
      const wf_input_t in = to_core_input(w.sense());
      wf_output_t o{}, ro{};
      wf_step(&s, &p, &in, &o);
      wf_ref2_step(&r, &p, &in, &ro);
      ASSERT_EQ(0, std::memcmp(&o, &ro, sizeof o)) << name << " tick " << ticks;
      ASSERT_EQ(0, std::memcmp(&s, &r, kRefState)) << name << " tick " << ticks;
      w.set_command(ServoCommand{o.left_pulse_us, o.right_pulse_us});
      w.advance_control_period();
      ++ticks;
      if (s.step == WF_STEP_STOPPED && ticks > 50) break;
    }
    EXPECT_GT(ticks, 50) << name;
  }
}

}  // namespace
