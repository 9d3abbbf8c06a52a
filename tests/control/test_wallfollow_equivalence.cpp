// The control core after the AVR speed-ups (src/control/wallfollow.c: no
// division by a parameter in wf_step, 16-bit arithmetic) against the core
// as it was (tests/control/reference/wallfollow_v1.c, run as wf_ref_*), with
// the parameters beyond the paper set to their "paper" values: every output
// and every byte of the paper's state must be bit-identical, for random and
// edge inputs, params and states, and tick by tick in the closed-loop
// scenarios.
#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>

#include "closed_loop.hpp"
#include "echorig/control/core_io.hpp"
#include "echorig/control/wallfollow.h"
#include "echorig/world.hpp"
#include "reference/wallfollow_ref.h"

namespace {

static_assert(sizeof(wf_state_t) == 104, "wf_state_t has no padding to compare");
// The paper's state: the fields the reference core knows (wf_state_t's
// first block); the rest is derived or the point goal's.
constexpr size_t kPaperState = offsetof(wf_state_t, echo_safe_us);
static_assert(kPaperState == 18, "the paper's state block");
constexpr size_t kPaperParams = offsetof(wf_params_t, gate_mm);

bool same_paper_state(const wf_state_t& a, const wf_state_t& b) {
  return std::memcmp(&a, &b, kPaperState) == 0;
}

// The parameters beyond the paper at the values that give its behaviour.
void paper_mode(wf_params_t& p) {
  p.gate_mm = 0;
  p.align_fallback_ddeg = 0;
  p.blind_v2_mrad_s = 0;
  p.max_hits = 0;
  p.front_guard_mm = 0;
  p.scan_ddeg = 0;
  p.blind_arc_mm = 0;
  p.guard_turn_ddeg = 0;
  p.lost_leave = 0;
  p.loop_leave = 0;
  p.side_guard_mm = 0;
  p.leave_spin = 0;
  p.align_spin_mm = 0;
  p.back_mm = 0;
  p.side_spin_mm = 0;
  p.scan_side_mm = 0;
  p.goal = WF_GOAL_AREA;
}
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
  // strictly ascending speeds: narrow (small spans), wide (up to the whole
  // int16 range, spans > 32767) or around the default calibration
  const int mode = static_cast<int>(uni(g, 0, 2));
  int64_t lo = -32768, hi = 32767;
  if (mode == 1) {
    lo = uni(g, -6000, 0);
    hi = uni(g, lo + n, 6000);
  }
  if (mode == 2) {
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

// A gain 0..WF_GAIN_MAX_Q16; often a multiple of a power of two, so that
// k * e * 100 / 65536 lands exactly on .5 (the rounding ties of wf_mul_q16).
int32_t random_gain(Rng& g) {
  if (uni(g, 0, 1)) return static_cast<int32_t>(pick(g, 0, WF_GAIN_MAX_Q16));
  const int64_t unit = int64_t{1} << uni(g, 6, 16);
  return static_cast<int32_t>(unit * uni(g, 0, WF_GAIN_MAX_Q16 / unit));
}

// Params that pass wf_params_check (checked by the caller).
wf_params_t random_params(Rng& g) {
  wf_params_t p;
  wf_params_default(&p);
  paper_mode(p);
  if (uni(g, 0, 3) == 0) return p;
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
  p.wheel_radius_um = static_cast<uint16_t>(pick(g, 1000, 65535));
  p.half_track_um = static_cast<uint16_t>(pick(g, 1000, 65535));
  if (uni(g, 0, 1)) random_curve(g, p.left);
  if (uni(g, 0, 1)) random_curve(g, p.right);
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
    default: return static_cast<uint16_t>(uni(g, 60, 2400));  // 1..40 cm: near walls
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
  else  // a small turn from the previous heading (crossing tests)
    in.azimuth_ddeg = static_cast<uint16_t>((s.prev_az_ddeg % 3600 + 3600 + uni(g, -60, 60)) % 3600);
  in.left_ticks = static_cast<int32_t>(uni(g, INT32_MIN, INT32_MAX));
  in.right_ticks = static_cast<int32_t>(uni(g, INT32_MIN, INT32_MAX));
  return in;
}

// Any state bytes at all (the core must agree even on states it never makes).
wf_state_t random_state(Rng& g, const wf_params_t& p) {
  wf_state_t s;
  wf_init(&s, &p);
  if (uni(g, 0, 3) == 0) return s;
  s.step = static_cast<uint8_t>(uni(g, 0, 7) == 0 ? uni(g, 0, 255) : uni(g, 1, 4));
  s.flags = static_cast<uint8_t>(uni(g, 0, 15) == 0 ? uni(g, 0, 255) : uni(g, 0, 7));
  s.prev_side_mm = static_cast<uint16_t>(uni(g, 0, 3) == 0 ? 0xFFFF : pick(g, 0, 5000));
  s.side_min_mm = static_cast<uint16_t>(uni(g, 0, 3) == 0 ? 0xFFFF : pick(g, 0, 5000));
  s.rise_count = static_cast<uint8_t>(pick(g, 0, 255));
  s.last_angle_mm = static_cast<int8_t>(pick(g, -128, 127));
  s.e_prev_mm = static_cast<int16_t>(pick(g, -5000, 5000));
  s.prev_az_ddeg = static_cast<uint16_t>(uni(g, 0, 15) == 0 ? pick(g, 0, 65535) : pick(g, 0, 3599));
  s.turned_ddeg = static_cast<uint16_t>(pick(g, 0, 65535));
  s.ticks_in_step = static_cast<uint16_t>(pick(g, 0, 65535));
  s.lost_ticks = static_cast<uint16_t>(pick(g, 0, 65535));
  return s;
}

// pulses = false: everything but the two pulses (servo curves changed
// after wf_init, whose slopes wf_init derived from the old ones).
::testing::AssertionResult same_step(const wf_state_t& s0, const wf_params_t& p,
                                     const wf_input_t& in, wf_state_t* s_out = nullptr,
                                     bool pulses = true) {
  wf_state_t a = s0, b = s0;
  wf_output_t oa, ob;
  std::memset(&oa, 0xA5, sizeof oa);
  std::memset(&ob, 0xA5, sizeof ob);
  wf_step(&a, &p, &in, &oa);
  wf_ref_step(&b, &p, &in, &ob);
  if (s_out) *s_out = a;
  if (!pulses) oa.left_pulse_us = ob.left_pulse_us, oa.right_pulse_us = ob.right_pulse_us;
  if (std::memcmp(&oa, &ob, sizeof oa) != 0)
    return ::testing::AssertionFailure()
           << "output differs: new L/R " << oa.left_pulse_us << "/" << oa.right_pulse_us
           << " step " << int(oa.step) << " ev " << int(oa.events) << " e " << oa.e_k_mm
           << " v1 " << oa.v1_mrad_s << " v2 " << oa.v2_mrad_s << "; ref L/R "
           << ob.left_pulse_us << "/" << ob.right_pulse_us << " step " << int(ob.step)
           << " ev " << int(ob.events) << " e " << ob.e_k_mm << " v1 " << ob.v1_mrad_s
           << " v2 " << ob.v2_mrad_s;
  if (!same_paper_state(a, b))
    return ::testing::AssertionFailure() << "state differs after the step (in step "
                                         << int(s0.step) << ")";
  return ::testing::AssertionSuccess();
}

TEST(WallfollowEquivalence, DefaultsChecksAndInitAgree) {
  wf_params_t a, b;
  std::memset(&a, 0, sizeof a);  // wf_params_t has padding bytes
  std::memset(&b, 0, sizeof b);
  wf_params_default(&a);
  wf_ref_params_default(&b);
  EXPECT_EQ(0, std::memcmp(&a, &b, kPaperParams));
  Rng g(7);
  for (int i = 0; i < 200000; ++i) {
    wf_params_t p = random_params(g);
    // corrupt one byte now and then: both checks must say the same
    if (uni(g, 0, 1)) reinterpret_cast<uint8_t*>(&p)[uni(g, 0, kPaperParams - 1)] =
        static_cast<uint8_t>(uni(g, 0, 255));
    ASSERT_EQ(wf_params_check(&p), wf_ref_params_check(&p));
    wf_state_t s1, s2;
    std::memset(&s1, 0x5A, sizeof s1);
    std::memset(&s2, 0x5A, sizeof s2);
    wf_init(&s1, &p);
    wf_ref_init(&s2, &p);
    ASSERT_TRUE(same_paper_state(s1, s2));
  }
  EXPECT_EQ(wf_params_check(nullptr), wf_ref_params_check(nullptr));
}

// Millions of single steps from random states, params and inputs.
TEST(WallfollowEquivalence, RandomStepsBitIdentical) {
  Rng g(20261212);
  int64_t checked = 0;
  for (int pset = 0; pset < 20000; ++pset) {
    const wf_params_t p = random_params(g);
    ASSERT_EQ(WF_OK, wf_params_check(&p));
    for (int k = 0; k < 100; ++k) {
      const wf_state_t s = random_state(g, p);
      const wf_input_t in = random_input(g, s, true);
      ASSERT_TRUE(same_step(s, p, in)) << "params set " << pset << " case " << k;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 2000000);
}

// Params take effect at wf_init (wallfollow.h). What still holds without
// it, pinned here: wf_step does not check params (only wf_init does), and
// params it reads as they are (not derived by wf_init) changed after
// wf_init, to values wf_params_check refuses, still give what the old core
// gave (everything except what was undefined there: a zero sonar scale or
// wheel radius, fewer than one curve knot, int32 overflow of a curve
// segment product or of Eq. 8's PD sum; knots out of order). The servo
// curves, like safe_D, target_az, wall_side, the sonar scale and the wheel
// geometry, are derived by wf_init (the curves' slopes): changed without
// wf_init, only the pulses may differ from the old core's (the rest of the
// output and the state still agree, and every tick ends); changed and
// re-initialised, everything agrees.
TEST(WallfollowEquivalence, ParamsChangedAfterInitBitIdentical) {
  Rng g(31337);
  for (int run = 0; run < 20000; ++run) {
    wf_params_t p = random_params(g);
    wf_state_t s0 = random_state(g, p);
    const int what = static_cast<int>(uni(g, 1, 10));
    bool pulses = true;
    switch (what) {
      case 1: p.d_mm = static_cast<uint16_t>(pick(g, 0, 65535)); break;
      case 2: p.v2_limit_mrad_s = static_cast<int16_t>(pick(g, -32768, 32767)); break;
      case 3: p.leave_window_ddeg = static_cast<uint16_t>(pick(g, 0, 65535)); break;
      case 4: p.leave_window_ddeg = static_cast<uint16_t>(pick(g, 0, 65535)); break;
      case 5:
        p.step1_v1_mrad_s = static_cast<int16_t>(pick(g, -32768, 32767));
        p.step2_v2_mrad_s = static_cast<int16_t>(pick(g, -32768, 32767));
        p.v2_limit_mrad_s = static_cast<int16_t>(pick(g, -32768, 32767));
        break;
      case 6:
        // Refused by the check (negative, or above WF_GAIN_MAX_Q16) but
        // small enough that Eq. 8's kp*e + kd*de stays inside int32: larger
        // gains overflow it, undefined behaviour in the old core too (UBSan
        // in the debug-asan preset caught a case).
        p.kp1_q16 = static_cast<int32_t>(pick(g, -4 * WF_GAIN_MAX_Q16, 4 * WF_GAIN_MAX_Q16));
        p.kd1_q16 = static_cast<int32_t>(pick(g, -4 * WF_GAIN_MAX_Q16, 4 * WF_GAIN_MAX_Q16));
        break;
      case 7: p.d_mm = static_cast<uint16_t>(pick(g, 1, 2000)); break;
      case 8: {  // valid curves changed, then wf_init (a new run, as every caller does)
        random_curve(g, uni(g, 0, 1) ? p.left : p.right);
        s0 = random_state(g, p);
        break;
      }
      default: {  // pulses outside 500..2500, one knot (the knot search is
                  // a bisection: speeds must ascend, as the check demands)
        wf_curve_t& c = uni(g, 0, 1) ? p.left : p.right;
        c.n = static_cast<uint8_t>(uni(g, 1, WF_CURVE_MAX));
        int16_t w = static_cast<int16_t>(uni(g, -16000, 0));
        for (int i = 0; i < WF_CURVE_MAX; ++i) {
          c.wheel_mrad_s[i] = w;
          w = static_cast<int16_t>(w + uni(g, 1, 2500));
          c.pulse_us[i] = static_cast<uint16_t>(pick(g, 0, 65535));
        }
        pulses = false;
        break;
      }
    }
    for (int k = 0; k < 50; ++k) {
      const wf_input_t in = random_input(g, s0, false);
      ASSERT_TRUE(same_step(s0, p, in, nullptr, pulses))
          << "run " << run << " change " << what << " case " << k << " step " << int(s0.step)
          << " turned " << s0.turned_ddeg;
    }
  }
}

// Random walks: consecutive steps of one state (state carried by the core).
TEST(WallfollowEquivalence, RandomSequencesBitIdentical) {
  Rng g(4242);
  for (int run = 0; run < 4000; ++run) {
    const wf_params_t p = random_params(g);
    wf_state_t s = random_state(g, p);
    for (int k = 0; k < 250; ++k) {
      const wf_input_t in = random_input(g, s, uni(g, 0, 31) == 0);
      wf_state_t next;
      ASSERT_TRUE(same_step(s, p, in, &next)) << "run " << run << " tick " << k;
      s = next;
    }
  }
}

// Every echo value through the echo -> mm conversion (seen in e_k and the
// angle log of Step 3) for many sonar scales, including 1 and 1000.
TEST(WallfollowEquivalence, EveryEchoForManyScales) {
  Rng g(99);
  std::vector<uint16_t> scales;
  for (uint16_t c = 1; c <= 70; ++c) scales.push_back(c);
  for (int c : {97, 127, 128, 255, 256, 257, 333, 500, 511, 512, 777, 999, 1000})
    scales.push_back(static_cast<uint16_t>(c));
  for (int i = 0; i < 10; ++i) scales.push_back(static_cast<uint16_t>(uni(g, 1, 1000)));
  for (uint16_t c : scales) {
    wf_params_t p;
    wf_params_default(&p);
    paper_mode(p);
    p.echo_us_per_cm = c;
    p.target_az_ddeg = 1800;  // leave heading 2700: never reached below
    ASSERT_EQ(WF_OK, wf_params_check(&p));
    wf_state_t s;
    wf_init(&s, &p);
    s.step = WF_STEP_FOLLOW;
    s.flags = 0x03;  // prev azimuth and e_{k-1} valid
    s.prev_az_ddeg = 0;
    s.ticks_in_step = 3;
    for (uint32_t e = 1; e <= WF_ECHO_MAX_US; ++e) {
      wf_input_t in{};
      for (uint16_t& x : in.echo_us) x = WF_NO_ECHO;
      in.echo_us[WF_U5] = static_cast<uint16_t>(e);               // rear: e_k
      in.echo_us[WF_U3] = static_cast<uint16_t>(e % 7 == 0 ? WF_NO_ECHO : (e * 7919u) % WF_ECHO_MAX_US + 1u);
      in.azimuth_ddeg = 0;
      ASSERT_TRUE(same_step(s, p, in)) << "scale " << c << " echo " << e;
    }
  }
}

// Eq. 6 (U1 and U2 closer than safe_D) for every echo, around the
// boundaries of the rounding (wf_init turns safe_D into an echo threshold).
TEST(WallfollowEquivalence, EveryEchoAgainstSafeD) {
  for (int c : {1, 2, 3, 7, 10, 11, 59, 60, 61, 1000}) {
    for (int lim : {1, 2, 99, 250, 3999, 4000}) {
      wf_params_t p;
      wf_params_default(&p);
      paper_mode(p);
      p.echo_us_per_cm = static_cast<uint16_t>(c);
      p.safe_D_mm = static_cast<uint16_t>(lim);
      wf_state_t s;
      wf_init(&s, &p);
      for (uint32_t e = 1; e <= WF_ECHO_MAX_US; ++e) {
        wf_input_t in{};
        for (uint16_t& x : in.echo_us) x = WF_NO_ECHO;
        in.echo_us[WF_U1] = static_cast<uint16_t>(e);
        in.echo_us[WF_U2] = static_cast<uint16_t>(e % 5 == 0 ? WF_NO_ECHO : e);
        ASSERT_TRUE(same_step(s, p, in)) << "scale " << c << " safe_D " << lim << " echo " << e;
      }
    }
  }
}

// Every commanded wheel speed through the inverse servo curves (Step 1:
// v1 = step1_v1 on the left wheel, v1 + 2b/r v2 on the right).
TEST(WallfollowEquivalence, EveryWheelSpeedThroughTheCurves) {
  Rng g(5);
  for (int c = 0; c < 30; ++c) {
    wf_params_t p;
    wf_params_default(&p);
    paper_mode(p);
    if (c > 0) {
      random_curve(g, p.left);
      random_curve(g, p.right);
      p.wheel_radius_um = static_cast<uint16_t>(pick(g, 1000, 65535));
      p.half_track_um = static_cast<uint16_t>(pick(g, 1000, 65535));
    }
    for (int v1 = 1; v1 <= 10000; v1 += (c == 0 ? 1 : 3)) {
      p.step1_v1_mrad_s = static_cast<int16_t>(v1);
      p.step2_v2_mrad_s = static_cast<int16_t>(1 + (v1 * 37) % 10000);
      ASSERT_EQ(WF_OK, wf_params_check(&p));
      wf_state_t s;
      wf_init(&s, &p);
      wf_input_t in{};
      for (uint16_t& x : in.echo_us) x = WF_NO_ECHO;
      in.azimuth_ddeg = static_cast<uint16_t>((v1 * 13) % 3600);  // heading hold v2
      ASSERT_TRUE(same_step(s, p, in)) << "curve set " << c << " v1 " << v1;
    }
  }
}

// The closed-loop scenarios, tick by tick: the new core drives the World and
// the reference core, fed the same sensors, must give the same command and
// state at every tick.
TEST(WallfollowEquivalence, ClosedLoopScenariosTickByTick) {
  using namespace echorig;
  for (const char* name : {"paper", "rot30", "left", "square", "circle", "offset", "rectangle",
                           "clear"}) {
    const Scenario sc = echorig::testing::named_scenario(name);
    wf_params_t p = to_core_params(sc);
    paper_mode(p);
    World w(sc);
    wf_state_t s, r;
    wf_init(&s, &p);
    wf_ref_init(&r, &p);
    int64_t ticks = 0, follow = 0;
    while (w.time_s() < sc.sim.duration) {
      if (sc.sim.stop_at_target && w.target_reached()) break;
      const wf_input_t in = to_core_input(w.sense());
      wf_output_t o{}, ro{};
      wf_step(&s, &p, &in, &o);
      wf_ref_step(&r, &p, &in, &ro);
      ASSERT_EQ(0, std::memcmp(&o, &ro, sizeof o)) << name << " tick " << ticks;
      ASSERT_TRUE(same_paper_state(s, r)) << name << " tick " << ticks;
      if (o.step == WF_STEP_FOLLOW) ++follow;
      w.set_command(ServoCommand{o.left_pulse_us, o.right_pulse_us});
      w.advance_control_period();
      ++ticks;
      if (s.step == WF_STEP_STOPPED && ticks > 50) break;
    }
    EXPECT_GT(ticks, 50) << name;
    std::printf("%s: %lld ticks, %lld in Step 3, final step %d\n", name,
                static_cast<long long>(ticks), static_cast<long long>(follow), int(s.step));
    if (std::string(name) != "clear") {
      EXPECT_GT(follow, 0) << name << ": Step 3 never ran";
    }
  }
}

}  // namespace
