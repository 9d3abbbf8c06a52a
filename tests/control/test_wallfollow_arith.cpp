// The control core's arithmetic helpers against the arithmetic they
// replaced (kept here as oracles): the defaults image in program memory
// against the field-by-field defaults, wf_init's divisions through
// wf_udiv's short path against the plain divisions, Eq. 8's term with its
// 16-bit path against the two partial products, over the whole valid
// domain or random and edge values.
#include <gtest/gtest.h>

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
  p->lost_leave = WF_DEFAULT_LOST_LEAVE;
  p->loop_leave = WF_DEFAULT_LOOP_LEAVE;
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

}  // namespace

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
    p.wheel_radius_um = static_cast<uint16_t>(uni(g, 1000, 65535));
    p.half_track_um = static_cast<uint16_t>(uni(g, 1000, 65535));
    wf_state_t s;
    wf_arith_init(&s, &p);
    ASSERT_NE(WF_STEP_STOPPED, s.step);
    const uint16_t c = p.echo_us_per_cm;
    EXPECT_EQ(old_echo_for(p.safe_D_mm, c), s.echo_safe_us);
    EXPECT_EQ(p.gate_mm ? static_cast<uint16_t>(old_echo_for(p.gate_mm + 1u, c) - 1u) : 0xFFFFu,
              s.echo_gate_us);
    EXPECT_EQ(p.front_guard_mm ? old_echo_for(p.front_guard_mm, c) : 0u, s.echo_guard_us);
    EXPECT_EQ(c >= 11u ? static_cast<uint16_t>(655360u / c) : 0u, s.mm_recip);
    const uint32_t k = (static_cast<uint32_t>(p.half_track_um) << 13) / p.wheel_radius_um;
    ASSERT_EQ(k < 26000u ? k : 0u, s.k2br_q12) << p.half_track_um << " " << p.wheel_radius_um;
  }
}
