// The control core's arithmetic helpers against the arithmetic they
// replaced (kept here as oracles): the defaults image in program memory
// against the field-by-field defaults, wf_init's divisions through
// wf_udiv's short path against the plain divisions, Eq. 8's term with its
// 16-bit path against the two partial products, the servo curve's
// segment offset by its slope against the rounded division, the heading
// test's previous difference from the tick's turn against its own
// difference, the dead reckoning's
// position and travel against their plain forms, the sine and arctangent
// tables against their knots and the true functions, Step 3's blind arc
// against its plain quotient, over the whole valid
// domain or random and edge values.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

#include "arith_shim.h"

namespace {

using Rng = std::mt19937_64;

uint32_t uni(Rng& g, uint32_t lo, uint32_t hi) {
  return std::uniform_int_distribution<uint32_t>(lo, hi)(g);
}

// The defaults as wf_params_default set them before the image (oracle).
void old_default_curves(wf_params_t* p) {
  static const uint8_t off[6] = {10, 20, 50, 100, 150, 200};
  static const int16_t spd[6] = {600, 1000, 2500, 4400, 4950, 5030};
  int16_t* w = p->left.wheel_mrad_s;
  uint16_t* u = p->left.pulse_us;
  for (int i = 0; i < 6; ++i) {
    w[6 + i] = spd[i];
    u[6 + i] = static_cast<uint16_t>(1500u + off[i]);
  }
  w[5] = 0;
  u[5] = 1500;
  for (int i = 0, j = 5; i < 6; ++i) {
    if (i == 1) continue;
    --j;
    w[j] = static_cast<int16_t>(-spd[i]);
    u[j] = static_cast<uint16_t>(1500u - off[i]);
  }
  for (int i = 0; i < WF_CURVE_MAX; ++i) {
    p->right.wheel_mrad_s[i] = w[i];
    p->right.pulse_us[i] = static_cast<uint16_t>(3000u - u[i]);
  }
  p->left.n = WF_CURVE_MAX;
  p->right.n = WF_CURVE_MAX;
}

void old_params_default(wf_params_t* p) {
  p->target_az_ddeg = 0;
  p->wall_side = WF_SIDE_RIGHT;
  p->echo_us_per_cm = 60;
  p->safe_D_mm = 250;
  p->d_mm = 100;
  p->kp1_q16 = 32768L;
  p->kd1_q16 = 6554L;
  p->kp2_q16 = 13107L;
  p->kd2_q16 = 2621L;
  p->step1_v1_mrad_s = 1000;
  p->step2_v1_mrad_s = 600;
  p->step2_v2_mrad_s = 200;
  p->step3_v1_mrad_s = 1500;
  p->v2_limit_mrad_s = 250;
  p->leave_window_ddeg = 20;
  p->wheel_radius_um = 33000u;
  p->half_track_um = 52850u;
  old_default_curves(p);
  p->gate_mm = WF_DEFAULT_GATE_MM;
  p->align_fallback_ddeg = WF_DEFAULT_ALIGN_FALLBACK_DDEG;
  p->blind_v2_mrad_s = WF_DEFAULT_BLIND_V2;
  p->front_guard_mm = WF_DEFAULT_FRONT_GUARD_MM;
  p->max_hits = WF_DEFAULT_MAX_HITS;
  p->goal = WF_GOAL_AREA;
  p->target_x_mm = 0;
  p->target_y_mm = 2800;
  p->tolerance_mm = 50;
  p->half_tick_q10 = 3318u;
  p->turn_v2_mrad_s = 400;
  p->scan_ddeg = WF_DEFAULT_SCAN_DDEG;
  p->blind_arc_mm = WF_DEFAULT_BLIND_ARC_MM;
  p->guard_turn_ddeg = WF_DEFAULT_GUARD_TURN_DDEG;
  p->lost_leave = WF_DEFAULT_LOST_LEAVE;
  p->loop_leave = WF_DEFAULT_LOOP_LEAVE;
  p->side_guard_mm = WF_DEFAULT_SIDE_GUARD_MM;
  p->leave_spin = WF_DEFAULT_LEAVE_SPIN;
  p->align_spin_mm = WF_DEFAULT_ALIGN_SPIN_MM;
  p->back_mm = WF_DEFAULT_BACK_MM;
  p->side_spin_mm = WF_DEFAULT_SIDE_SPIN_MM;
  p->scan_side_mm = WF_DEFAULT_SCAN_SIDE_MM;
}

// wf_echo_for as it divided before (oracle).
uint16_t old_echo_for(uint32_t mm, uint16_t c) {
  const uint32_t n = (mm * c - (c >> 1) + 9u) / 10u;
  return static_cast<uint16_t>(n > 0xFFFFu ? 0xFFFFu : n);
}

// Eq. 8's term magnitude as it was computed before its 16-bit path
// (oracle): the two partial products of k * (|x| * 100).
uint32_t old_pd_mag(uint16_t k, uint16_t ax) {
  const uint32_t m = static_cast<uint32_t>(ax) * 100u;
  const uint32_t r = (static_cast<uint32_t>(k) * (m & 0xFFFFu) + 0x8000u) >> 16;
  return r + static_cast<uint32_t>(k) * (m >> 16);
}

// (a * b) / 65536 rounded to nearest, halves away from zero, saturated to
// +-0x7FFFFFFF, in 64 bits (oracle of wf_mul_q16's partial products).
int32_t old_mul_q16(int32_t a, int32_t b) {
  const uint64_t ua = static_cast<uint64_t>(a < 0 ? -static_cast<int64_t>(a) : a);
  const uint64_t ub = static_cast<uint64_t>(b < 0 ? -static_cast<int64_t>(b) : b);
  const uint64_t r = std::min<uint64_t>((ua * ub + 0x8000u) >> 16, 0x7FFFFFFFu);
  return (a < 0) != (b < 0) ? -static_cast<int32_t>(r) : static_cast<int32_t>(r);
}

}  // namespace

// Signs, zero, the extremes, both sides of every saturation bound and of
// each 16-bit half, and random operands of every magnitude.
TEST(WallfollowArith, MulQ16EqualsTheRoundedSaturatedProduct) {
  Rng g(34);
  std::vector<int32_t> v = {0,      1,          2,           0x7FFF,     0x8000,  0xFFFF,
                            0x10000, 0x10001,    0x7FFFFFFF,  INT32_MIN,  46340,   46341,
                            0x16A09, 0xB504F3,   0xB504F4,    6553600,    0x7FFF0000,
                            3,       0x8000000,  0x800000};
  const size_t n = v.size();
  for (size_t i = 0; i < n; ++i)
    for (const int64_t w : {-static_cast<int64_t>(v[i]), static_cast<int64_t>(v[i]) - 1})
      if (w >= INT32_MIN && w <= INT32_MAX) v.push_back(static_cast<int32_t>(w));
  for (int i = 0; i < 300; ++i) {
    const int bits = static_cast<int>(uni(g, 0, 31));
    int32_t x = static_cast<int32_t>(uni(g, 0, 0xFFFFFFFFu) >> (31 - bits) >> 1);
    v.push_back(uni(g, 0, 1) ? -x : x);
  }
  for (const int32_t a : v)
    for (const int32_t b : v)
      ASSERT_EQ(old_mul_q16(a, b), wf_arith_mul_q16(a, b)) << "a " << a << " b " << b;
}

// Every |x| below 2^15 (both sides of the 16-bit path's bound 655) with
// edge and random gains below 2^16.
TEST(WallfollowArith, PdTermEqualsTheTwoPartialProducts) {
  Rng g(21);
  std::vector<uint16_t> ks = {0, 1, 2, 2621, 6554, 13107, 32767, 32768, 65534, 65535};
  for (int i = 0; i < 200; ++i) ks.push_back(static_cast<uint16_t>(uni(g, 0, 65535)));
  for (const uint16_t k : ks)
    for (uint32_t ax = 0; ax < 32768u; ++ax)
      ASSERT_EQ(old_pd_mag(k, static_cast<uint16_t>(ax)),
                wf_arith_pd_mag(k, static_cast<uint16_t>(ax)))
          << "k " << k << " |x| " << ax;
}

TEST(WallfollowArith, DefaultsImageEqualsTheFieldByFieldDefaults) {
  wf_params_t a, b;
  std::memset(&a, 0, sizeof a);
  std::memset(&b, 0, sizeof b);
  wf_arith_params_default(&a);
  old_params_default(&b);
  EXPECT_EQ(0, std::memcmp(&a, &b, sizeof a));
  // every field is written (nothing left from before the call)
  std::memset(&a, 0xA5, sizeof a);
  wf_arith_params_default(&a);
  b = a;
  old_params_default(&b);
  EXPECT_EQ(0, std::memcmp(&a, &b, sizeof a));
}

// Every sonar scale the check allows with every distance wf_init asks for
// (safe_D, gate + 1, front guard: 1..4001 mm), and beyond.
TEST(WallfollowArith, EchoThresholdsEqualThePlainDivision) {
  for (uint32_t c = 1; c <= 1000; ++c)
    for (uint32_t mm = 0; mm <= 4001; ++mm)
      ASSERT_EQ(old_echo_for(mm, static_cast<uint16_t>(c)),
                wf_arith_echo_for(mm, static_cast<uint16_t>(c)))
          << "mm " << mm << " c " << c;
  Rng g(5);
  for (int i = 0; i < 2000000; ++i) {
    const auto c = static_cast<uint16_t>(uni(g, 1, 65535));
    const uint32_t mm = uni(g, 0, 65536);
    ASSERT_EQ(old_echo_for(mm, c), wf_arith_echo_for(mm, c)) << "mm " << mm << " c " << c;
  }
}

// wf_udiv against n / d: the range reciprocal 655360 / c (c >= 11), the
// wheel term's 4096 * 2b / r (any 16-bit b, r >= 1000), and random and
// edge operands (quotients above 2^16 take the plain division).
TEST(WallfollowArith, UdivEqualsThePlainDivision) {
  for (uint32_t c = 1; c <= 65535; ++c)
    ASSERT_EQ(655360u / c, wf_arith_udiv(655360u, static_cast<uint16_t>(c))) << c;
  Rng g(8);
  for (int i = 0; i < 3000000; ++i) {
    const uint32_t b = uni(g, 0, 65535);
    const auto r = static_cast<uint16_t>(uni(g, 1000, 65535));
    ASSERT_EQ((b << 13) / r, wf_arith_udiv(b << 13, r)) << b << " / " << r;
  }
  for (int i = 0; i < 3000000; ++i) {
    const auto d = static_cast<uint16_t>(uni(g, 0, 3) == 0 ? uni(g, 1, 16) : uni(g, 1, 65535));
    uint32_t n = uni(g, 0, 0xFFFFFFFFu);
    if (uni(g, 0, 1)) n = static_cast<uint32_t>(d) * uni(g, 0, 65535) + uni(g, 0, d - 1u);
    ASSERT_EQ(n / d, wf_arith_udiv(n, d)) << n << " / " << d;
  }
}

// The 8-bit quotient's division (Step 3's blind arc below a limit of 256,
// divisors up to 2^15) against the plain division: every n below 256 d for
// small divisors, the edges n = 256 d - 1 and q d +- 1 and random n for
// every other d.
TEST(WallfollowArith, UdivQ8EqualsThePlainDivision) {
  Rng g(31);
  for (uint32_t d = 1; d <= 32768u; ++d) {
    if (d <= 64u) {
      for (uint32_t n = 0; n < 256u * d; ++n)
        ASSERT_EQ(n / d, wf_arith_udiv_q8(n, static_cast<uint16_t>(d))) << n << " / " << d;
      continue;
    }
    const uint32_t q = uni(g, 0, 255);
    const uint32_t ns[] = {0, d - 1u, d, 256u * d - 1u, q * d, q * d + d - 1u, uni(g, 0, 256u * d - 1u)};
    for (uint32_t n : ns)
      ASSERT_EQ(n / d, wf_arith_udiv_q8(n, static_cast<uint16_t>(d))) << n << " / " << d;
  }
}

// wf_init derives the same state as before from random valid-looking
// params (the echo thresholds, the reciprocal and 2b/r among them): the
// derived fields against the oracle divisions.
TEST(WallfollowArith, InitDerivesTheOracleValues) {
  Rng g(13);
  for (int i = 0; i < 200000; ++i) {
    wf_params_t p;
    wf_arith_params_default(&p);
    p.echo_us_per_cm = static_cast<uint16_t>(uni(g, 1, 1000));
    p.safe_D_mm = static_cast<uint16_t>(uni(g, 1, 4000));
    p.gate_mm = static_cast<uint16_t>(uni(g, 0, 1) ? uni(g, 0, 4000) : 0);
    p.front_guard_mm = static_cast<uint16_t>(uni(g, 0, 1) ? uni(g, 0, 4000) : 0);
    p.side_guard_mm = static_cast<uint16_t>(uni(g, 0, 1) ? uni(g, 0, 4000) : 0);
    p.wheel_radius_um = static_cast<uint16_t>(uni(g, 1000, 65535));
    p.half_track_um = static_cast<uint16_t>(uni(g, 1000, 65535));
    p.step3_v1_mrad_s = static_cast<int16_t>(uni(g, 1, 10000));
    wf_state_t s;
    wf_arith_init(&s, &p);
    ASSERT_NE(WF_STEP_STOPPED, s.step);
    const uint16_t c = p.echo_us_per_cm;
    EXPECT_EQ(old_echo_for(p.safe_D_mm, c), s.echo_safe_us);
    EXPECT_EQ(p.gate_mm ? static_cast<uint16_t>(old_echo_for(p.gate_mm + 1u, c) - 1u) : 0xFFFFu,
              s.echo_gate_us);
    EXPECT_EQ(p.front_guard_mm ? old_echo_for(p.front_guard_mm, c) : 0u, s.echo_guard_us);
    EXPECT_EQ(p.side_guard_mm ? old_echo_for(p.side_guard_mm, c) : 0u, s.echo_side_us);
    EXPECT_EQ(c >= 11u ? static_cast<uint16_t>(655360u / c) : 0u, s.mm_recip);
    const uint32_t k = (static_cast<uint32_t>(p.half_track_um) << 13) / p.wheel_radius_um;
    ASSERT_EQ(k < 26000u ? k : 0u, s.k2br_q12) << p.half_track_um << " " << p.wheel_radius_um;
    EXPECT_EQ((static_cast<uint32_t>(static_cast<uint16_t>(p.step3_v1_mrad_s)) *
               p.wheel_radius_um) >> 4,
              s.arc_num);
    // the servo curves' slopes (the default left curve's; 0 beyond the
    // knots), which the default right curve (its mirror) shares
    const wf_curve_t& cv = p.left;
    for (int j = 0; j + 1 < WF_CURVE_MAX; ++j) {
      const uint32_t den = static_cast<uint16_t>(cv.wheel_mrad_s[j + 1] - cv.wheel_mrad_s[j]);
      const uint32_t dp = cv.pulse_us[j + 1] >= cv.pulse_us[j]
                              ? cv.pulse_us[j + 1] - cv.pulse_us[j]
                              : cv.pulse_us[j] - cv.pulse_us[j + 1];
      const uint32_t want = j + 1 < cv.n && dp < den && den <= 21845u ? (dp << 16) / den : 0u;
      ASSERT_EQ(want, s.slope_q16[j]) << j;
    }
  }
}


// The curve segment's rounded offset floor((a dp + den/2) / den), a < den,
// through wf_seg_quot with the slope wf_init stores (and with slope 0, the
// division): every a of every den up to 1024 for edge and random dp, every
// a of random wider segments up to the slope's limit and beyond it, and
// random operands everywhere (dp up to 65535: curves changed by hand).
TEST(WallfollowArith, CurveSegmentOffsetEqualsTheRoundedDivision) {
  auto plain = [](uint32_t a, uint32_t den, uint32_t dp) {
    return static_cast<uint16_t>((a * dp + den / 2u) / den);
  };
  auto check = [&](uint16_t a, uint16_t den, uint16_t dp) {
    const uint16_t slope = wf_arith_seg_slope(den, dp);
    if (dp < den && den <= 21845u)
      EXPECT_EQ(static_cast<uint16_t>((static_cast<uint32_t>(dp) << 16) / den), slope);
    else
      EXPECT_EQ(0u, slope);
    const uint16_t want = plain(a, den, dp);
    return want == wf_arith_seg_quot(a, den, dp, slope) && want == wf_arith_seg_quot(a, den, dp, 0);
  };
  Rng g(17);
  for (uint32_t den = 1; den <= 1024; ++den) {
    const uint32_t dps[] = {0, 1, den / 2, den - 1, den, den + 1, 255, 2000, uni(g, 0, 2000)};
    for (uint32_t dp : dps)
      for (uint32_t a = 0; a < den; ++a)
        ASSERT_TRUE(check(static_cast<uint16_t>(a), static_cast<uint16_t>(den),
                          static_cast<uint16_t>(dp)))
            << a << " " << den << " " << dp;
  }
  for (int i = 0; i < 300; ++i) {
    const uint32_t den = i < 8 ? 21842u + static_cast<uint32_t>(i) : uni(g, 1025, 65535);
    const uint32_t dp = uni(g, 0, 3) == 0 ? den - 1u : uni(g, 0, std::min<uint32_t>(den, 2000));
    for (uint32_t a = 0; a < den; ++a)
      ASSERT_TRUE(check(static_cast<uint16_t>(a), static_cast<uint16_t>(den),
                        static_cast<uint16_t>(dp)))
          << a << " " << den << " " << dp;
  }
  for (int i = 0; i < 3000000; ++i) {
    const auto den = static_cast<uint16_t>(uni(g, 1, 65535));
    const auto a = static_cast<uint16_t>(uni(g, 0, den - 1u));
    const auto dp = static_cast<uint16_t>(uni(g, 0, 1) ? uni(g, 0, 2000) : uni(g, 0, 65535));
    ASSERT_TRUE(check(a, den, dp)) << a << " " << den << " " << dp;
  }
}

// The whole curve with wf_init's slopes against the interpolation as the
// core did it before (the rounded division per segment), for every int16
// speed, on the default curves and on random valid ones (a right curve the
// same as the left or mirrored: one slope table; or its own: divisions).
TEST(WallfollowArith, CurveWithSlopesEqualsTheInterpolation) {
  auto oracle = [](const wf_curve_t& c, int32_t w) -> uint16_t {
    if (w <= c.wheel_mrad_s[0]) return c.pulse_us[0];
    if (w >= c.wheel_mrad_s[c.n - 1]) return c.pulse_us[c.n - 1];
    int i = 1;
    while (w >= c.wheel_mrad_s[i]) ++i;
    const int32_t w0 = c.wheel_mrad_s[i - 1], w1 = c.wheel_mrad_s[i];
    const int32_t p0 = c.pulse_us[i - 1], p1 = c.pulse_us[i];
    const int32_t num = (w - w0) * (p1 - p0), den = w1 - w0;
    const int32_t q = num >= 0 ? (num + den / 2) / den : -((-num + den / 2) / den);
    return static_cast<uint16_t>(p0 + q);
  };
  Rng g(19);
  int shared = 0, own = 0;
  for (int run = 0; run < 60; ++run) {
    wf_params_t p;
    wf_arith_params_default(&p);
    if (run > 0) {
      wf_curve_t& c = p.left;
      c.n = static_cast<uint8_t>(uni(g, 2, WF_CURVE_MAX));
      const int32_t span = run % 3 == 0 ? 65535 : run % 3 == 1 ? 12000 : 300;
      int32_t w = -32768 + static_cast<int32_t>(uni(g, 0, static_cast<uint32_t>(65535 - span)));
      const int32_t step = span / c.n;
      for (int i = 0; i < c.n; ++i) {
        c.wheel_mrad_s[i] = static_cast<int16_t>(w);
        w += static_cast<int32_t>(uni(g, 1, static_cast<uint32_t>(step)));
        c.pulse_us[i] = static_cast<uint16_t>(uni(g, 500, 2500));
      }
      p.right = c;
      if (run % 4 == 1)  // mirrored at 1500 us: the same steps, down
        for (int i = 0; i < c.n; ++i) p.right.pulse_us[i] = static_cast<uint16_t>(3000 - c.pulse_us[i]);
      if (run % 4 == 2)  // one step changed: its own curve
        p.right.pulse_us[uni(g, 0, c.n - 1u)] = static_cast<uint16_t>(uni(g, 500, 2500));
      if (run % 4 == 3 && c.wheel_mrad_s[0] > -32768)  // one speed changed
        p.right.wheel_mrad_s[0] = static_cast<int16_t>(c.wheel_mrad_s[0] - 1);
    }
    ASSERT_EQ(WF_OK, wf_arith_params_check(&p)) << run;
    wf_state_t s;
    wf_arith_init(&s, &p);
    // one slope table for both curves when the right has the left's
    // speeds and pulse steps up or down
    bool same = p.left.n == p.right.n;
    for (int i = 0; same && i < p.left.n; ++i) {
      const int32_t dl = i ? p.left.pulse_us[i] - p.left.pulse_us[i - 1] : 0;
      const int32_t dr = i ? p.right.pulse_us[i] - p.right.pulse_us[i - 1] : 0;
      same = p.left.wheel_mrad_s[i] == p.right.wheel_mrad_s[i] && (dl == dr || dl == -dr);
    }
    // (the left curve's slopes), else the table is 0: both curves divide
    for (int j = 0; j + 1 < WF_CURVE_MAX; ++j) {
      const wf_curve_t& cv = p.left;
      const uint32_t den = static_cast<uint16_t>(cv.wheel_mrad_s[j + 1] - cv.wheel_mrad_s[j]);
      const uint32_t dp = cv.pulse_us[j + 1] >= cv.pulse_us[j]
                              ? cv.pulse_us[j + 1] - cv.pulse_us[j]
                              : cv.pulse_us[j] - cv.pulse_us[j + 1];
      const uint32_t want =
          same && j + 1 < cv.n && dp < den && den <= 21845u ? (dp << 16) / den : 0u;
      ASSERT_EQ(want, s.slope_q16[j]) << "run " << run << " segment " << j;
    }
    ++(same ? shared : own);
    for (int side = 0; side < 2; ++side) {
      const wf_curve_t& c = side ? p.right : p.left;
      for (int32_t w = -32768; w <= 32767; ++w)
        ASSERT_EQ(oracle(c, w), wf_arith_curve_pulse(&c, s.slope_q16, static_cast<int16_t>(w)))
            << "run " << run << " side " << side << " w " << w;
    }
  }
  EXPECT_GT(shared, 10);  // both kinds of right curve were seen
  EXPECT_GT(own, 10);
}

// wf_heading_reached's previous difference from daz (now - daz wrapped)
// against the plain one it replaced: the old function, with its second
// wf_angle_diff of prev_az, for every azimuth step of random goals,
// windows and previous azimuths (invalid ones too: a state changed by
// hand), daz as wf_step computes it.
TEST(WallfollowArith, HeadingReachedEqualsTheTwoDifferences) {
  auto diff = [](int32_t a, int32_t b) {  // wf_angle_diff's plain form
    int32_t w = a - b;
    if (w <= -3600 || w >= 3600) w %= 3600;
    if (w > 1800) w -= 3600;
    if (w <= -1800) w += 3600;
    return w;
  };
  constexpr uint8_t kPrevAz = 0x01;  // wallfollow.c's WF_F_PREV_AZ
  Rng g(29);
  wf_params_t p;
  wf_arith_params_default(&p);
  wf_state_t s;
  wf_arith_init(&s, &p);
  for (int i = 0; i < 3000000; ++i) {
    const auto az = static_cast<uint16_t>(uni(g, 0, 3599));
    const auto goal = static_cast<uint16_t>(uni(g, 0, 15) == 0 ? uni(g, 0, 65535) : uni(g, 0, 3599));
    s.prev_az_ddeg = static_cast<uint16_t>(uni(g, 0, 15) == 0 ? uni(g, 0, 65535)
                                           : uni(g, 0, 1) ? uni(g, 0, 3599)
                                                          : (az + uni(g, 3500, 3700)) % 3600);
    s.flags = static_cast<uint8_t>(uni(g, 0, 7) == 0 ? 0 : kPrevAz);
    s.ticks_in_step = static_cast<uint16_t>(uni(g, 0, 7) == 0 ? 0 : uni(g, 1, 65535));
    p.leave_window_ddeg = static_cast<uint16_t>(uni(g, 0, 1) ? 20 : uni(g, 0, 450));
    const int32_t daz = (s.flags & kPrevAz) ? diff(az, s.prev_az_ddeg) : 0;
    const int32_t now = diff(az, goal), prev = diff(s.prev_az_ddeg, goal);
    int want = 0;
    if ((now < 0 ? -now : now) <= p.leave_window_ddeg)
      want = 1;
    else if ((s.flags & kPrevAz) && s.ticks_in_step != 0 &&
             ((prev < 0 && now > 0) || (prev > 0 && now < 0)))
      want = (prev < 0 ? -prev : prev) + (now < 0 ? -now : now) < 1800;
    ASSERT_EQ(want, wf_arith_heading_reached(&s, &p, az, static_cast<int16_t>(daz), goal))
        << az << " " << goal << " " << s.prev_az_ddeg << " " << p.leave_window_ddeg;
  }
}

namespace {

constexpr double kPi = 3.14159265358979323846;

// The dead reckoning's sine (oracle): linear interpolation, rounded half
// up, between knots round(16384 sin(0.8 k deg)) computed here in double.
int32_t sin_knot(int k) {
  return static_cast<int32_t>(std::lround(16384.0 * std::sin(k * 0.8 * kPi / 180.0)));
}
int32_t oracle_sin_ddeg(int a) {
  const int k = a / 8, f = a % 8;
  return sin_knot(k) + ((sin_knot(k + 1) - sin_knot(k)) * f + 4) / 8;
}

// Every azimuth: the components are the table's interpolation of the
// right quadrant (sine east, cosine north), and within 7.2e-5 of the true
// sine and cosine (the polynomial before the table: 1.7e-4).
TEST(WallfollowArith, SinCosInterpolatesTheKnotsOnEveryAzimuth) {
  double worst = 0.0;
  for (int az = 0; az < 3600; ++az) {
    int16_t e = 0, n = 0;
    wf_arith_sincos(static_cast<uint16_t>(az), &e, &n);
    const int q = az / 900, a = az % 900;
    const int32_t sn = oracle_sin_ddeg(a), cs = oracle_sin_ddeg(900 - a);
    const int32_t oe[4] = {sn, cs, -sn, -cs}, on[4] = {cs, -sn, -cs, sn};
    ASSERT_EQ(oe[q], e) << "az " << az;
    ASSERT_EQ(on[q], n) << "az " << az;
    const double rad = az * kPi / 1800.0;
    worst = std::max(worst, std::fabs(std::sin(rad) - e / 16384.0));
    worst = std::max(worst, std::fabs(std::cos(rad) - n / 16384.0));
  }
  EXPECT_LT(worst, 7.2e-5);
  EXPECT_GT(worst, 1e-5);  // a table, not the exact value: the bound is the real one
}

// The bearing's arctangent (oracle): knots round(8 atan(j / 32)) in ddeg,
// linear between them (the fraction's 8 bits), rounded half up, then
// rounded to ddeg.
int32_t atan_knot(int j) {
  return static_cast<int32_t>(std::lround(8.0 * 1800.0 / kPi * std::atan(j / 32.0)));
}
// Every vector of a grid over both signs and all octants, the axes and the
// diagonals among them: the azimuth of (dx east, dy north) within 0.62
// ddeg of atan2 (the polynomial before the table: 1.86 ddeg on this grid),
// 0..3599; and every ratio of the octant against the oracle's knots.
TEST(WallfollowArith, BearingWithinItsErrorOfAtan2) {
  for (int t = 0; t <= 16384; ++t) {
    const int j = t >> 9, f = (t >> 1) & 255;
    const int32_t q3 = atan_knot(j) + (((atan_knot(j + 1) - atan_knot(j)) * f + 128) >> 8);
    ASSERT_EQ((q3 + 4) >> 3, wf_arith_atan_ddeg(static_cast<uint16_t>(t))) << t;
  }
  double worst = 0.0;
  for (int dx = -3000; dx <= 3000; dx += 7) {
    for (int dy = -3000; dy <= 3000; dy += 11) {
      if (dx == 0 && dy == 0) continue;
      const uint16_t b = wf_arith_bearing(static_cast<int16_t>(dx), static_cast<int16_t>(dy));
      ASSERT_LT(b, 3600u);
      double want = std::atan2(dx, dy) * 1800.0 / kPi;  // clockwise from north
      if (want < 0) want += 3600.0;
      double err = std::fabs(b - want);
      if (err > 1800.0) err = 3600.0 - err;
      worst = std::max(worst, err);
    }
  }
  for (int16_t v : {int16_t{1}, int16_t{-1}, int16_t{32767}, int16_t{-32767}}) {
    EXPECT_EQ(0u, wf_arith_bearing(0, v > 0 ? v : static_cast<int16_t>(-v)));
    EXPECT_EQ(v > 0 ? 900u : 2700u, wf_arith_bearing(v, 0));
    EXPECT_EQ(1800u, wf_arith_bearing(0, static_cast<int16_t>(v > 0 ? -v : v)));
    EXPECT_EQ(v > 0 ? 450u : 3150u, wf_arith_bearing(v, v > 0 ? v : static_cast<int16_t>(-v)));
  }
  EXPECT_LT(worst, 0.62);
  EXPECT_GT(worst, 0.3);  // rounded to ddeg: the bound is the real one
}

// x / 1024 truncated toward zero, clamped to +-WF_POINT_MAX_MM (oracle),
// for every x around the clamp and zero and a random sample elsewhere.
int16_t old_q10_mm(int32_t x) {
  const int64_t q = static_cast<int64_t>(x) / 1024;  // C++: truncates toward zero
  if (q > WF_POINT_MAX_MM) return WF_POINT_MAX_MM;
  if (q < -WF_POINT_MAX_MM) return -WF_POINT_MAX_MM;
  return static_cast<int16_t>(q);
}
TEST(WallfollowArith, Q10MmEqualsTheTruncatedQuotient) {
  const int32_t edge = (WF_POINT_MAX_MM + 1) * 1024;
  for (int32_t x = -edge - 4096; x <= edge + 4096; ++x)
    ASSERT_EQ(old_q10_mm(x), wf_arith_q10_mm(x)) << x;
  Rng g(21);
  for (int i = 0; i < 1000000; ++i) {
    const auto x = static_cast<int32_t>(uni(g, 0, 0xFFFFFFFFu));
    ASSERT_EQ(old_q10_mm(x), wf_arith_q10_mm(x)) << x;
  }
  for (int32_t x : {INT32_MIN, INT32_MIN + 1, INT32_MAX, INT32_MAX - 1})
    ASSERT_EQ(old_q10_mm(x), wf_arith_q10_mm(x)) << x;
}

// acc + ds * ((h c + 8192) >> 14) with an arithmetic shift, wrapping as
// int32 (oracle, in 64 bits).
int32_t old_pose_add(int32_t acc, int16_t ds, uint16_t h, int16_t c) {
  const int64_t hc = static_cast<int64_t>(h) * c + 8192;
  const int64_t step = hc >= 0 ? hc / 16384 : -((-hc + 16383) / 16384);  // floor
  const int64_t sum = static_cast<int64_t>(acc) + ds * step;
  return static_cast<int32_t>(static_cast<uint32_t>(static_cast<uint64_t>(sum)));
}
// Every component c with the small travels a tick has (1-8 half ticks,
// both signs) and the product path's edges, for the default and extreme
// half ticks; then random operands over the whole domain.
TEST(WallfollowArith, PoseAddEqualsTheRoundedProduct) {
  for (uint16_t h : {uint16_t{3318}, uint16_t{1}, uint16_t{65535}}) {
    for (int c = -16384; c <= 16384; ++c) {
      for (int ds : {1, 2, 3, 4, 5, 8, 16383, -1, -2, -3, -4, -5, -8, -16383}) {
        const int32_t acc = c * 977 - 123456;
        const auto ads = static_cast<uint16_t>(ds < 0 ? -ds : ds);
        ASSERT_EQ(old_pose_add(acc, static_cast<int16_t>(ds), h, static_cast<int16_t>(c)),
                  wf_arith_pose_add(acc, ads, ds < 0, h, static_cast<int16_t>(c)))
            << "h " << h << " c " << c << " ds " << ds;
      }
    }
  }
  Rng g(34);
  for (int i = 0; i < 2000000; ++i) {
    const auto acc = static_cast<int32_t>(uni(g, 0, 0xFFFFFFFFu));
    const auto ads = static_cast<uint16_t>(uni(g, 1, 16383));
    const bool neg = uni(g, 0, 1) != 0;
    const auto h = static_cast<uint16_t>(uni(g, 0, 65535));
    const auto c = static_cast<int16_t>(static_cast<int32_t>(uni(g, 0, 32768)) - 16384);
    const auto ds = static_cast<int16_t>(neg ? -ads : ads);
    ASSERT_EQ(old_pose_add(acc, ds, h, c), wf_arith_pose_add(acc, ads, neg, h, c))
        << acc << " " << ds << " " << h << " " << c;
  }
}

// Step 3's blind arc against the plain quotient it replaced: v2 = min(lim,
// floor(((v1 r) >> 4) / den)) for lim > 0, else lim, over the last rear
// range, blind_arc, the wheel geometry, step3_v1 and the limit.
TEST(WallfollowArith, BlindArcEqualsThePlainQuotient) {
  Rng g(23);
  wf_params_t p;
  wf_arith_params_default(&p);
  wf_state_t s;
  wf_arith_init(&s, &p);
  for (int i = 0; i < 3000000; ++i) {
    s.prev_side_mm = static_cast<uint16_t>(uni(g, 0, 7) == 0 ? uni(g, 0, 65534) : uni(g, 0, 5000));
    p.blind_arc_mm = static_cast<uint16_t>(uni(g, 0, 1000));
    p.half_track_um = static_cast<uint16_t>(uni(g, 0, 1) ? 52850 : uni(g, 1000, 65535));
    p.wheel_radius_um = static_cast<uint16_t>(uni(g, 0, 1) ? 33000 : uni(g, 1000, 65535));
    p.step3_v1_mrad_s = static_cast<int16_t>(uni(g, 0, 1) ? 1500 : uni(g, 1, 10000));
    const auto lim = static_cast<int16_t>(uni(g, 0, 3) == 0 ? uni(g, 0, 65535) : uni(g, 1, 600));
    const uint32_t den = ((static_cast<uint32_t>(s.prev_side_mm) + p.blind_arc_mm) * 1000u +
                          p.half_track_um) >> 4;
    if (i % 4 == 0 && lim > 0 && lim * den <= 65535u) {
      // the quotient at lim exactly, or one below or above it: r = 16 makes
      // num = step3_v1 (the arithmetic takes any r)
      p.wheel_radius_um = 16;
      p.step3_v1_mrad_s = static_cast<int16_t>(static_cast<uint16_t>(
          lim * den + uni(g, 0, 2) * den - den + uni(g, 0, 1) * uni(g, 0, den - 1u)));
    }
    const uint32_t arc = ((static_cast<uint32_t>(static_cast<uint16_t>(p.step3_v1_mrad_s)) *
                           p.wheel_radius_um) >> 4) / (den > 0xFFFFu ? 0xFFFFu : den);
    const int16_t want = lim > 0 && static_cast<uint32_t>(lim) > arc ? static_cast<int16_t>(arc) : lim;
    // the numerator as wf_init derives it (InitDerivesTheOracleValues)
    s.arc_num = (static_cast<uint32_t>(static_cast<uint16_t>(p.step3_v1_mrad_s)) *
                 p.wheel_radius_um) >> 4;
    ASSERT_EQ(want, wf_arith_blind_arc(&s, &p, lim))
        << s.prev_side_mm << " " << p.blind_arc_mm << " " << p.half_track_um << " "
        << p.wheel_radius_um << " " << p.step3_v1_mrad_s << " " << lim;
  }
}

}  // namespace
