/* echorig control core: the paper's Steps 1-4 (Wu et al. 2017, section 4).
 *
 * Portable C99, integer only, no heap, no libc beyond <stdint.h>; compiled
 * unchanged for the host and for the ATmega162 (avr-gcc, where int is 16
 * bits: every intermediate that can exceed 16 bits is int32_t). The
 * behaviour the paper leaves open is documented in wallfollow.h and
 * docs/paper-reproduction.md. */
#include "echorig/control/wallfollow.h"

#include <math.h>

#define WF_REF_PI 3.14159265358979323846

/* Internal flag bits of wf_state_t.flags. */
#define WF_F_PREV_AZ 0x01u  /* prev_az_ddeg holds a valid reading */
#define WF_F_E_PREV 0x02u   /* e_prev_mm holds e_{k-1} of a valid echo */
#define WF_F_DRIVE 0x04u    /* Step 4: the 90-degree turn is done, driving on */
#define WF_F_BADPARAM 0x08u /* wf_init saw bad params: stay stopped */
#define WF_F_TURN_SPIN 0x40u /* (later behaviour) Steps 2/4's turn: side_spin heard */

#define WF_NONE16 0xFFFFu

/* A build without the point goal (-DWF_POINT_GOAL=0, for an MCU with less
 * flash) refuses goal = WF_GOAL_POINT in wf_params_check and drops its code. */
#ifndef WF_POINT_GOAL
#define WF_POINT_GOAL 1
#endif
#define WF_IS_POINT(p) (WF_POINT_GOAL && (p)->goal == WF_GOAL_POINT)

#if WF_ALIGN_HYST_DIV != (1 << WF_ALIGN_HYST_SHIFT)
#error "Step 2's hysteresis shift assumes WF_ALIGN_HYST_DIV = 2^WF_ALIGN_HYST_SHIFT"
#endif
#if WF_PF_RAMP_MM != 256
#error "wf_approach's ramp assumes WF_PF_RAMP_MM == 256"
#endif

/* ------------------------------------------------------------ integer math */

/* Not inlined: called from many places, a call is smaller than a 32-bit
 * compare pair (flash is what the ATmega162 lacks). */
#if defined(__GNUC__)
__attribute__((noinline))
#endif
static int32_t wf_clamp32(int32_t x, int32_t lo, int32_t hi) {
  if (x < lo) return lo;
  if (x > hi) return hi;
  return x;
}

/* floor(n / d), exact (the plain n / d it replaces). The ATmega162 has no
 * divide instruction and avr-gcc's 32-bit division (__udivmodsi4) always
 * runs 32 shift-subtract steps (~600 cycles). Here, when the quotient fits
 * 16 bits (curve offsets always; ranges for echo_us_per_cm >= 5; the wheel
 * term 2 b |v2| / r for |v2| < 32768 r / b: all of the paper's cases; else
 * the plain n / d below), a restoring division on 16-bit words (r:q, r the
 * remainder, q the dividend bits shifting out as quotient bits shift in)
 * runs only as many steps as the quotient has bits, skipping 8 and then 4
 * leading zero quotient bits at once. Invariant: r < d before each step.
 * d = 0 takes the n / d path. */
static uint32_t wf_udiv(uint32_t n, uint16_t d) {
  uint16_t r = (uint16_t)(n >> 16); /* remainder: the top half first */
  uint16_t q = (uint16_t)n;         /* dividend bits, becoming quotient bits */
  uint16_t t;
  uint8_t k = 16, top;
  if (r >= d) return n / d; /* quotient >= 2^16: not on valid params */
  if (r == 0u && q < d) return 0;
  t = (uint16_t)(n >> 8);
  if (r < 0x100u && t < d) { /* (r:q) << 8 keeps r < d: 8 quotient bits 0 */
    r = t;
    q = (uint16_t)(q << 8);
    k = 8;
  }
  t = (uint16_t)((uint16_t)(r << 4) | (q >> 12));
  if (r < 0x1000u && t < d) { /* the same for the next 4 bits */
    r = t;
    q = (uint16_t)(q << 4);
    k = (uint8_t)(k - 4u);
  }
  do { /* one step: (r:q) <<= 1, then subtract d from r if it fits */
    top = (uint8_t)(r & 0x8000u ? 1u : 0u); /* bit 16 of the shifted r */
    r = (uint16_t)(r << 1);
    if (q & 0x8000u) r |= 1u;
    q = (uint16_t)(q << 1);
    if (top || r >= d) {
      r = (uint16_t)(r - d); /* mod 2^16: exact, the true result is < d */
      q |= 1u;
    }
  } while (--k);
  return q;
}

/* a * b as a 16x16 -> 32-bit product. Not inlined: where avr-gcc can see
 * that a 32-bit operand fits 16 bits it drops the zero extension and calls
 * its 32x32-bit __mulsi3 instead of the 16x16 one. */
#if defined(__GNUC__)
__attribute__((noinline))
#endif
static uint32_t wf_mul16(uint16_t a, uint16_t b) {
  return (uint32_t)a * b;
}

/* Rounded divisions (to nearest, halves away from zero, as
 * (num + den / 2) / den for num >= 0 and -((-num + den / 2) / den) below 0)
 * are done by wf_udiv on the magnitude, with den / 2 = den >> 1; the sign is
 * put back by the caller. */

/* num / 8 rounded (WF_HOLD_GAIN_DEN), without a division call. */
#if WF_HOLD_GAIN_DEN != 8
#error "wf_round_div8 assumes WF_HOLD_GAIN_DEN == 8"
#endif
static int32_t wf_round_div8(int32_t num) {
  if (num >= 0) return (int32_t)(((uint32_t)num + 4u) >> 3);
  return -(int32_t)(((uint32_t)(-num) + 4u) >> 3);
}

/* (a * b) / 65536 rounded to nearest (halves away from zero), saturated to +-0x7FFFFFFF; pure
 * 32-bit arithmetic (16x16 partial products), identical on every target. */
static int32_t wf_mul_q16(int32_t a, int32_t b) {
  uint32_t ua, ub, r, t;
  uint16_t ah, al, bh, bl; /* 16-bit halves: 16x16->32 products on the AVR */
  int neg = 0;
  if (a < 0) {
    ua = (uint32_t)(-(a + 1)) + 1u;
    neg = !neg;
  } else {
    ua = (uint32_t)a;
  }
  if (b < 0) {
    ub = (uint32_t)(-(b + 1)) + 1u;
    neg = !neg;
  } else {
    ub = (uint32_t)b;
  }
  ah = (uint16_t)(ua >> 16);
  al = (uint16_t)(ua & 0xFFFFu);
  bh = (uint16_t)(ub >> 16);
  bl = (uint16_t)(ub & 0xFFFFu);
  /* result = (ah*bh << 16) + ah*bl + al*bh + round(al*bl / 2^16) */
  r = 0; /* a zero half skips its products (the usual case: small gains) */
  if (ah) {
    t = bh ? wf_mul16(ah, bh) : 0u;
    if (t >= 0x8000u) return neg ? -0x7FFFFFFFL : 0x7FFFFFFFL;
    r = t << 16;
    t = wf_mul16(ah, bl);
    if (t > 0x7FFFFFFFu - r) return neg ? -0x7FFFFFFFL : 0x7FFFFFFFL;
    r += t;
  }
  if (bh) {
    t = wf_mul16(al, bh);
    if (t > 0x7FFFFFFFu - r) return neg ? -0x7FFFFFFFL : 0x7FFFFFFFL;
    r += t;
  }
  t = (wf_mul16(al, bl) + 0x8000u) >> 16; /* the only fractional partial: round it */
  if (t > 0x7FFFFFFFu - r) return neg ? -0x7FFFFFFFL : 0x7FFFFFFFL;
  r += t;
  return neg ? -(int32_t)r : (int32_t)r;
}

/* Signed angle a - b wrapped to (-1800, 1800] ddeg. a, b are 0..3599 in
 * every valid use (16 bits, no modulo); anything else (a state or a
 * parameter changed by hand) takes the 32-bit path the old core took. */
static int16_t wf_angle_diff(uint16_t a, uint16_t b) {
  int16_t d;
  if (a >= 3600u || b >= 3600u) {
    int32_t w = (int32_t)a - (int32_t)b;
    if (w <= -3600 || w >= 3600) w %= 3600;
    if (w > 1800) w -= 3600;
    if (w <= -1800) w += 3600;
    return (int16_t)w;
  }
  d = (int16_t)((int16_t)a - (int16_t)b);
  if (d > 1800) d = (int16_t)(d - 3600);
  if (d <= -1800) d = (int16_t)(d + 3600);
  return d;
}

/* a + delta wrapped to 0..3599; |delta| <= 3600 (the same 32-bit path for
 * an out-of-range a). */
static uint16_t wf_angle_add(uint16_t a, int16_t delta) {
  int16_t r;
  if (a >= 3600u) {
    int32_t w = (int32_t)a + delta;
    if (w <= -3600 || w >= 3600) w %= 3600;
    if (w < 0) w += 3600;
    return (uint16_t)w;
  }
  r = (int16_t)((int16_t)a + delta);
  if (r >= 3600) r = (int16_t)(r - 3600);
  if (r < 0) r = (int16_t)(r + 3600);
  return (uint16_t)r;
}

/* ------------------------------------------------------------ trigonometry
 * For the point goal's dead reckoning and bearing. Not this core's own:
 * its polynomial sine and arctangent were later replaced by interpolated
 * tables (more accurate; src/control/wallfollow.c, tested against the true
 * functions in tests/control/test_wallfollow_arith.cpp). The reference
 * computes the same values the plain way, so that everything else stays
 * compared bit for bit. */

/* round(16384 sin(0.8 k deg)): the core's table, computed here */
static uint16_t wf_sin_knot(unsigned k) {
  return (uint16_t)lround(16384.0 * sin(k * 0.8 * WF_REF_PI / 180.0));
}

/* sin(a ddeg) in Q14, 0 <= a <= 900: linear between knots, rounded half up */
static uint16_t wf_sin_ddeg(uint16_t a) {
  uint16_t lo = wf_sin_knot(a / 8u), hi = wf_sin_knot(a / 8u + 1u);
  return (uint16_t)(lo + ((uint32_t)(hi - lo) * (a % 8u) + 4u) / 8u);
}

/* East (sin) and north (cos) components of azimuth az (ddeg, clockwise
 * from north), Q14. */
static void wf_sincos(uint16_t az, int16_t *east, int16_t *north) {
  uint8_t q = 0;
  uint16_t sn, cs;
  while (az >= 900u) {
    az = (uint16_t)(az - 900u);
    ++q;
  }
  sn = wf_sin_ddeg(az);
  cs = wf_sin_ddeg((uint16_t)(900u - az));
  switch (q) {
    case 0: *east = (int16_t)sn; *north = (int16_t)cs; break;
    case 1: *east = (int16_t)cs; *north = (int16_t)-(int16_t)sn; break;
    case 2: *east = (int16_t)-(int16_t)sn; *north = (int16_t)-(int16_t)cs; break;
    default: *east = (int16_t)-(int16_t)cs; *north = (int16_t)sn; break;
  }
}

/* round(8 atan(j / 32)) in ddeg (Q3): the core's table, computed here */
static uint32_t wf_atan_knot(unsigned j) {
  return (uint32_t)lround(8.0 * 1800.0 / WF_REF_PI * atan(j / 32.0));
}

/* Azimuth (ddeg, clockwise from north) of the vector (east dx, north dy),
 * |dx|, |dy| <= 32767, not both 0: atan of the octant's ratio
 * t = floor(2^14 mn / mx), linear between knots in Q3 ddeg (the
 * fraction's top 8 of its 9 bits), rounded. */
static uint16_t wf_bearing(int16_t dx, int16_t dy) {
  uint16_t ax = (uint16_t)(dx < 0 ? -dx : dx), ay = (uint16_t)(dy < 0 ? -dy : dy);
  uint16_t mn = ax < ay ? ax : ay, mx = ax < ay ? ay : ax, t, a;
  uint32_t lo, hi;
  if (mx == 0u) return 0;
  t = (uint16_t)wf_udiv((uint32_t)mn << 14, mx); /* Q14, 0..16384 */
  lo = wf_atan_knot(t / 512u);
  hi = wf_atan_knot(t / 512u + 1u);
  a = (uint16_t)((lo + ((hi - lo) * ((t % 512u) / 2u) + 128u) / 256u + 4u) / 8u);
  if (ax > ay) a = (uint16_t)(900u - a);
  if (dy < 0) a = (uint16_t)(1800u - a);
  if (dx < 0) a = (uint16_t)(3600u - a);
  return a >= 3600u ? (uint16_t)(a - 3600u) : a;
}

/* ------------------------------------------------------------ defaults */

/* The inverse of the default Parallax-style servo curves of src/core
 * (default_left/right_servo_curve) as to_core_params() builds it: 15 knots
 * reduced to WF_CURVE_MAX by dropping the ones whose loss costs least.
 * tests/control checks that the two stay equal. Built by code from the
 * curve's forward half, not kept as a table (avr-gcc would copy a const
 * table to RAM): speed w at 1500 + off us for the left servo, -w at
 * 1500 - off, except that the dropped knot -1.0 rad/s has no mirror; the
 * right servo is mounted mirrored (the same speeds at 3000 - pulse). */
static void wf_default_curves(wf_params_t *p) {
  static const uint8_t off[6] = {10, 20, 50, 100, 150, 200};
  static const int16_t spd[6] = {600, 1000, 2500, 4400, 4950, 5030};
  uint8_t i, j;
  int16_t *w = p->left.wheel_mrad_s;
  uint16_t *u = p->left.pulse_us;
  for (i = 0; i < 6; ++i) { /* knots 6..11: forward */
    w[6 + i] = spd[i];
    u[6 + i] = (uint16_t)(1500u + off[i]);
  }
  w[5] = 0;
  u[5] = 1500;
  for (i = 0, j = 5; i < 6; ++i) { /* knots 4..0: backward, without -1.0 */
    if (i == 1) continue;
    --j;
    w[j] = (int16_t)-spd[i];
    u[j] = (uint16_t)(1500u - off[i]);
  }
  for (i = 0; i < WF_CURVE_MAX; ++i) {
    p->right.wheel_mrad_s[i] = w[i];
    p->right.pulse_us[i] = (uint16_t)(3000u - u[i]);
  }
  p->left.n = WF_CURVE_MAX;
  p->right.n = WF_CURVE_MAX;
}

void wf_params_default(wf_params_t *p) {
  if (!p) return;
  p->target_az_ddeg = 0;
  p->wall_side = WF_SIDE_RIGHT;
  p->echo_us_per_cm = 60;
  p->safe_D_mm = 250;
  p->d_mm = 100;
  p->kp1_q16 = 32768L; /* 0.5 */
  p->kd1_q16 = 6554L;  /* 0.1 */
  p->kp2_q16 = 13107L; /* 0.2 */
  p->kd2_q16 = 2621L;  /* 0.04 */
  p->step1_v1_mrad_s = 1000;
  p->step2_v1_mrad_s = 600;
  p->step2_v2_mrad_s = 200;
  p->step3_v1_mrad_s = 1500;
  p->v2_limit_mrad_s = 250;
  p->leave_window_ddeg = 20;
  p->wheel_radius_um = 33000u;
  p->half_track_um = 52850u;
  wf_default_curves(p);
  p->gate_mm = WF_DEFAULT_GATE_MM;
  p->align_fallback_ddeg = WF_DEFAULT_ALIGN_FALLBACK_DDEG;
  p->blind_v2_mrad_s = WF_DEFAULT_BLIND_V2;
  p->front_guard_mm = WF_DEFAULT_FRONT_GUARD_MM;
  p->max_hits = WF_DEFAULT_MAX_HITS;
  p->goal = WF_GOAL_AREA;
  p->target_x_mm = 0;
  p->target_y_mm = 2800; /* the paper scenario's target, from its start */
  p->tolerance_mm = 50;
  p->half_tick_q10 = 3318u; /* pi * 33 mm / 32 ticks, * 1024 */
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
  p->side_spin_mm = WF_DEFAULT_SIDE_SPIN_MM; /* (later behaviour) */
  p->scan_side_mm = WF_DEFAULT_SCAN_SIDE_MM; /* (later behaviour) */
}

/* ------------------------------------------------------------ checks */

static int wf_curve_check(const wf_curve_t *c) {
  uint8_t i;
  if (c->n < 2 || c->n > WF_CURVE_MAX) return 0;
  for (i = 0; i < c->n; ++i) {
    if (c->pulse_us[i] < 500u || c->pulse_us[i] > 2500u) return 0;
    if (i > 0 && c->wheel_mrad_s[i] <= c->wheel_mrad_s[i - 1]) return 0;
  }
  return 1;
}

static int wf_speed_ok(int16_t v, int16_t lo) { return v >= lo && v <= 10000; }

static int wf_extra_check(const wf_params_t *p) {
  if (p->gate_mm > 4000u || p->align_fallback_ddeg > 1800u || p->front_guard_mm > 4000u ||
      p->blind_arc_mm > 1000u || p->side_guard_mm > 4000u /* (later behaviour) */ ||
      p->align_spin_mm > 4000u || p->back_mm > 4000u || p->side_spin_mm > 4000u ||
      p->scan_side_mm > 4000u /* (later) */)
    return WF_EPARAM_DISTANCE;
  if (p->blind_v2_mrad_s > 10000u) return WF_EPARAM_SPEED;
  if (p->goal != WF_GOAL_AREA && (p->goal != WF_GOAL_POINT || !WF_POINT_GOAL))
    return WF_EPARAM_GOAL;
  if (!wf_speed_ok(p->turn_v2_mrad_s, 1)) return WF_EPARAM_SPEED;
  if (p->lost_leave > 1u || p->loop_leave > 1u || p->leave_spin > 1u) /* (later) */
    return WF_EPARAM_SWITCH;
  if (p->goal == WF_GOAL_AREA) return WF_OK;
  if (p->tolerance_mm < 1u || p->tolerance_mm > 2000u) return WF_EPARAM_GOAL;
  if (p->target_x_mm < -WF_POINT_MAX_MM || p->target_x_mm > WF_POINT_MAX_MM ||
      p->target_y_mm < -WF_POINT_MAX_MM || p->target_y_mm > WF_POINT_MAX_MM)
    return WF_EPARAM_GOAL;
  if (p->half_tick_q10 < 1u) return WF_EPARAM_GEOMETRY;
  return WF_OK;
}

int wf_params_check(const wf_params_t *p) {
  if (!p) return WF_EPARAM_GEOMETRY;
  if (p->wall_side != WF_SIDE_RIGHT && p->wall_side != WF_SIDE_LEFT)
    return WF_EPARAM_SIDE;
  if (p->target_az_ddeg >= 3600u || p->leave_window_ddeg > 450u || p->scan_ddeg > 900u ||
      p->guard_turn_ddeg > 1800u) /* (later behaviour) */
    return WF_EPARAM_AZIMUTH;
  if (p->echo_us_per_cm < 1u || p->echo_us_per_cm > 1000u) return WF_EPARAM_DISTANCE;
  if (p->safe_D_mm < 1u || p->safe_D_mm > 4000u) return WF_EPARAM_DISTANCE;
  if (p->d_mm < 1u || p->d_mm > 2000u) return WF_EPARAM_DISTANCE;
  if (p->kp1_q16 < 0 || p->kp1_q16 > WF_GAIN_MAX_Q16 || p->kd1_q16 < 0 ||
      p->kd1_q16 > WF_GAIN_MAX_Q16 || p->kp2_q16 < 0 ||
      p->kp2_q16 > WF_GAIN_MAX_Q16 || p->kd2_q16 < 0 ||
      p->kd2_q16 > WF_GAIN_MAX_Q16)
    return WF_EPARAM_GAIN;
  if (!wf_speed_ok(p->step1_v1_mrad_s, 1) || !wf_speed_ok(p->step2_v1_mrad_s, 0) ||
      !wf_speed_ok(p->step2_v2_mrad_s, 1) || !wf_speed_ok(p->step3_v1_mrad_s, 1) ||
      !wf_speed_ok(p->v2_limit_mrad_s, 1))
    return WF_EPARAM_SPEED;
  if (p->wheel_radius_um < 1000u || p->half_track_um < 1000u) return WF_EPARAM_GEOMETRY;
  if (!wf_curve_check(&p->left) || !wf_curve_check(&p->right)) return WF_EPARAM_CURVE;
  return wf_extra_check(p);
}

/* ------------------------------------------------------------ outputs */

void wf_output_stop(wf_output_t *out) {
  if (!out) return;
  out->left_pulse_us = WF_STOP_PULSE_US;
  out->right_pulse_us = WF_STOP_PULSE_US;
  out->step = WF_STEP_STOPPED;
  out->events = 0;
  out->e_k_mm = 0;
  out->v1_mrad_s = 0;
  out->v2_mrad_s = 0;
}

/* Inverse servo curve: wheel speed (mrad/s) -> pulse (us), linear between
 * knots, clamped at the ends (the servo's saturation). */
static uint16_t wf_curve_pulse(const wf_curve_t *c, int16_t w) {
  uint8_t lo = 0, hi = (uint8_t)(c->n - 1u), mid;
  int16_t w0;
  uint16_t p0, p1, a, den, dp, q;
  if (w <= c->wheel_mrad_s[0]) return c->pulse_us[0];
  if (w >= c->wheel_mrad_s[hi]) return c->pulse_us[hi];
  /* wheel_mrad_s[lo] <= w < wheel_mrad_s[hi]: the knot pair around w */
  while ((uint8_t)(hi - lo) > 1u) {
    mid = (uint8_t)((lo + hi) >> 1);
    if (w < c->wheel_mrad_s[mid])
      hi = mid;
    else
      lo = mid;
  }
  w0 = c->wheel_mrad_s[lo];
  p0 = c->pulse_us[lo];
  p1 = c->pulse_us[hi];
  /* p0 + (w - w0) * (p1 - p0) / (w1 - w0), rounded: 0 <= w - w0 < w1 - w0
   * <= 65535, |p1 - p0| <= 2000; the sign of the product is that of
   * p1 - p0 (a zero product rounds to 0 either way). */
  a = (uint16_t)((uint16_t)w - (uint16_t)w0);
  den = (uint16_t)((uint16_t)c->wheel_mrad_s[hi] - (uint16_t)w0);
  dp = (uint16_t)(p1 >= p0 ? p1 - p0 : p0 - p1);
  q = (uint16_t)wf_udiv(wf_mul16(a, dp) + (den >> 1), den);
  return (uint16_t)(p1 >= p0 ? p0 + q : p0 - q);
}

/* round(2 b |v2| / r) = floor((2 b |v2| + r / 2) / r) for |v2| <= 10000:
 * the estimate |v2| k2br / 4096 is at most 4 below the quotient (k2br is
 * floored, the rounding adds < 1), so a few subtractions finish it. */
static uint32_t wf_wheel_term(const wf_state_t *s, const wf_params_t *p, uint16_t av2) {
  uint32_t n = 2u * wf_mul16(p->half_track_um, av2) + (uint32_t)(p->wheel_radius_um >> 1);
  uint16_t r = p->wheel_radius_um, q;
  uint32_t rem;
  if (s->k2br_q12 == 0u) return wf_udiv(n, r);
  q = (uint16_t)(wf_mul16(av2, s->k2br_q12) >> 12);
  rem = n - wf_mul16(q, r);
  while (rem >= r) {
    rem -= r;
    ++q;
  }
  return q;
}

/* Wheel speeds (mrad/s, forward positive) -> out. */
static void wf_wheels(const wf_params_t *p, int32_t left, int32_t right, uint8_t step,
                      wf_output_t *out) {
  left = wf_clamp32(left, -32768, 32767);
  right = wf_clamp32(right, -32768, 32767);
  out->left_pulse_us = wf_curve_pulse(&p->left, (int16_t)left);
  out->right_pulse_us = wf_curve_pulse(&p->right, (int16_t)right);
  out->step = step;
}

/* (v1, v2) -> wheel speeds (Eqs. 4, 5) -> pulses. v2 yaw rate (positive =
 * counter-clockwise = left turn), mrad/s. Obstacle on the right (the paper):
 * v1 is the left wheel, right = v1 + (2b/r) v2. Obstacle on the left: the
 * mirror image, v1 is the right wheel, left = v1 - (2b/r) v2, so a left-side
 * run is the exact mirror of a right-side one. With step | WF_CENTRE (the
 * point goal's approach) v1 is the mean wheel speed instead and both wheels
 * share the turn (left = v1 - (b/r) v2, right = v1 + (b/r) v2): v1 = 0
 * turns on the spot. */
#define WF_CENTRE 0x80u
static void wf_drive(const wf_state_t *s, const wf_params_t *p, int32_t v1, int32_t v2,
                     uint8_t step, wf_output_t *out) {
  int32_t other;
  v1 = wf_clamp32(v1, -10000, 10000);
  v2 = wf_clamp32(v2, -10000, 10000);
  other = (int32_t)wf_wheel_term(s, p, (uint16_t)(v2 < 0 ? -v2 : v2));
  if (step & WF_CENTRE) {
    other = (int32_t)((uint32_t)other >> 1);
    if (v2 < 0) other = -other;
    wf_wheels(p, v1 - other, v1 + other, (uint8_t)(step & ~WF_CENTRE), out);
  } else {
    if (v2 < 0) other = -other;
    if (p->wall_side == WF_SIDE_RIGHT)
      wf_wheels(p, v1, v1 + other, step, out);
    else
      wf_wheels(p, v1 - other, v1, step, out);
  }
  out->v1_mrad_s = (int16_t)v1;
  out->v2_mrad_s = (int16_t)v2;
}

/* A stop tick that keeps the step number (transitions, Eqs. 6, 7). */
static void wf_stop_in_step(uint8_t step, wf_output_t *out) {
  uint8_t ev = out->events;
  wf_output_stop(out);
  out->events = ev;
  out->step = step;
}

/* ------------------------------------------------------------ sensors */

/* Range in mm of sonar reading `echo` (valid, checked), or WF_NONE16:
 * floor((10 echo + c/2) / c), clamped to WF_FAR_MM. The estimate
 * echo * floor(655360 / c) / 65536 is at most 2 below the quotient (the
 * reciprocal is floored, echo < 65536, the rounding adds < 1); a few
 * subtractions finish it. */
static uint16_t wf_range_mm(const wf_state_t *s, const wf_params_t *p, uint16_t echo) {
  uint16_t c = p->echo_us_per_cm, q;
  uint32_t n, rem;
  if (echo == WF_NO_ECHO) return WF_NONE16;
  n = ((uint32_t)echo << 3) + ((uint32_t)echo << 1) + (uint32_t)(c >> 1);
  if (s->mm_recip == 0u) { /* c < 11: not the paper's case */
    rem = wf_udiv(n, c);
    return (uint16_t)(rem > WF_FAR_MM ? WF_FAR_MM : rem);
  }
  q = (uint16_t)(wf_mul16(echo, s->mm_recip) >> 16);
  rem = n - wf_mul16(q, c);
  while (rem >= c) {
    rem -= c;
    ++q;
  }
  return q > WF_FAR_MM ? (uint16_t)WF_FAR_MM : q;
}

/* A side reading as Steps 2-3 use it: gated (beyond gate_mm: no echo). */
static uint16_t wf_side_mm(const wf_state_t *s, const wf_params_t *p, uint16_t echo) {
  if (echo != WF_NO_ECHO && echo > s->echo_gate_us) return WF_NONE16;
  return wf_range_mm(s, p, echo);
}

static int wf_input_valid(const wf_input_t *in) {
  uint8_t i;
  if (in->azimuth_ddeg >= 3600u) return 0;
  for (i = 0; i < WF_SONAR_COUNT; ++i) {
    uint16_t e = in->echo_us[i];
    if (e == WF_NO_ECHO) continue;
    if (e < 1u || e > WF_ECHO_MAX_US) return 0;
  }
  return 1;
}

/* Eq. 6: U1 and U2 both closer than safe_D: range < safe_D <=>
 * 10 echo + c/2 < safe_D c <=> echo < echo_safe_us (wf_init). */
/* Front guard: U1 or U2 closer than front_guard_mm (echo < echo_guard_us). */
static int wf_front_close(const wf_state_t *s, const wf_input_t *in) {
  uint16_t a = in->echo_us[WF_U1], b = in->echo_us[WF_U2];
  return (a != WF_NO_ECHO && a < s->echo_guard_us) || (b != WF_NO_ECHO && b < s->echo_guard_us);
}

/* (Later behaviour, kept in step with the core: one of U1/U2 within the
 * front guard is a hit too; with the guard on, one within safe_D while the
 * other has no echo as well.) */
static int wf_obstacle_ahead(const wf_state_t *s, const wf_input_t *in) {
  uint16_t a = in->echo_us[WF_U1], b = in->echo_us[WF_U2];
  int an = a != WF_NO_ECHO, bn = b != WF_NO_ECHO;
  if (an && bn && a < s->echo_safe_us && b < s->echo_safe_us) return 1;
  if (s->echo_guard_us && an && !bn && a < s->echo_safe_us) return 1;
  if (s->echo_guard_us && bn && !an && b < s->echo_safe_us) return 1;
  return wf_front_close(s, in);
}

/* ------------------------------------------------------------ steps */

/* Internal flag bits of wf_state_t.flags2. */
#define WF_G_ENC 0x01u      /* enc_l/enc_r hold the last encoder counts */
#define WF_G_SIDE 0x02u     /* Step 3 (point): the robot has left the H-T line */
#define WF_G_SIDE_POS 0x04u /* ... to the side where (P-H) x (T-H) > 0 */
#define WF_G_SCAN_R 0x08u   /* (later behaviour) the scan swings right */
#define WF_G_BLIND_HOLD 0x10u /* (later behaviour) guard heard in a blind turn */
#define WF_G_SPIN 0x20u       /* (later behaviour) Step 2 after a hit within align_spin */

static void wf_enter(wf_state_t *s, uint8_t step) {
  s->step = step;
  s->ticks_in_step = 0;
  s->turned_ddeg = 0;
  s->rise_count = 0;
  s->prev_side_mm = WF_NONE16;
  s->side_min_mm = WF_NONE16;
  s->e_prev_mm = 0;
  s->lost_ticks = 0;
  s->guard_left_ddeg = 0; /* (later behaviour) */
  s->loop_ddeg = 0;
  s->flags = (uint8_t)(s->flags & ~(WF_F_E_PREV | WF_F_DRIVE));
  s->flags2 = (uint8_t)(s->flags2 & ~(WF_G_SIDE | WF_G_SIDE_POS | WF_G_BLIND_HOLD | WF_G_SPIN));
}

/* The smallest echo whose range (floor((10 echo + c/2) / c)) is >= mm:
 * range < mm <=> 10 echo + c/2 < mm c <=> echo < ceil((mm c - c/2) / 10).
 * Saturated to 16 bits (then every valid echo is below it). */
#if defined(__GNUC__)
__attribute__((noinline))
#endif
static uint16_t wf_echo_for(uint32_t mm, uint16_t c) {
  uint32_t n = (mm * c - (c >> 1) + 9u) / 10u;
  return (uint16_t)(n > 0xFFFFu ? 0xFFFFu : n);
}

/* What wf_step reads instead of dividing by a parameter (valid p). */
static void wf_derive(wf_state_t *s, const wf_params_t *p) {
  uint16_t c = p->echo_us_per_cm;
  uint32_t k;
  s->echo_safe_us = wf_echo_for(p->safe_D_mm, c);
  /* range <= gate <=> range < gate + 1 */
  s->echo_gate_us = p->gate_mm ? (uint16_t)(wf_echo_for(p->gate_mm + 1u, c) - 1u) : 0xFFFFu;
  s->echo_guard_us = p->front_guard_mm ? wf_echo_for(p->front_guard_mm, c) : 0u;
  s->echo_side_us = p->side_guard_mm ? wf_echo_for(p->side_guard_mm, c) : 0u; /* (later) */
  s->echo_spin_us = p->align_spin_mm ? wf_echo_for(p->align_spin_mm, c) : 0u; /* (later) */
  s->mm_recip = c >= 11u ? (uint16_t)(655360UL / c) : 0u;
  s->leave_az_ddeg =
      wf_angle_add(p->target_az_ddeg, p->wall_side == WF_SIDE_RIGHT ? 900 : -900);
  k = ((uint32_t)p->half_track_um << 13) / p->wheel_radius_um; /* 4096 * 2b / r */
  s->k2br_q12 = k < 26000u ? (uint16_t)k : 0u; /* then the quotient < 2^16 */
  if (WF_IS_POINT(p)) { /* (later state, as in the core: the target point) */
    s->target_x_mm = p->target_x_mm;
    s->target_y_mm = p->target_y_mm;
  }
}

void wf_init(wf_state_t *s, const wf_params_t *p) {
  uint8_t i, *b;
  if (!s) return;
  b = (uint8_t *)s;
  for (i = 0; i < sizeof *s; ++i) b[i] = 0;
  wf_enter(s, WF_STEP_TO_TARGET);
  if (wf_params_check(p) != WF_OK) {
    s->step = WF_STEP_STOPPED;
    s->flags = WF_F_BADPARAM;
    return;
  }
  wf_derive(s, p);
}

/* Turn sign that puts the obstacle on the wall side: right -> left turn. */
static int32_t wf_turn_sign(const wf_params_t *p) {
  return p->wall_side == WF_SIDE_RIGHT ? 1 : -1;
}

static uint16_t wf_add_turn(uint16_t acc, int16_t d) {
  uint16_t t = (uint16_t)(acc + (uint16_t)(d < 0 ? -d : d));
  return t < acc ? 0xFFFFu : t;
}

/* Heading reached or crossed: |az - goal| <= window, or the signed
 * difference changed sign between two ticks through 0 (not through 180). */
static int wf_heading_reached(const wf_state_t *s, const wf_params_t *p, uint16_t az,
                              uint16_t goal) {
  int16_t now = wf_angle_diff(az, goal), prev;
  if ((uint16_t)(now < 0 ? -now : now) <= p->leave_window_ddeg) return 1;
  if (!(s->flags & WF_F_PREV_AZ) || s->ticks_in_step == 0) return 0;
  prev = wf_angle_diff(s->prev_az_ddeg, goal);
  if ((prev < 0 && now > 0) || (prev > 0 && now < 0))
    return (prev < 0 ? -prev : prev) + (now < 0 ? -now : now) < 1800;
  return 0;
}

/* ------------------------------------------------------------ point goal */

/* x / 1024 truncated toward zero (no implementation-defined shift of a
 * negative number), clamped to +-WF_POINT_MAX_MM. */
#if defined(__GNUC__)
__attribute__((noinline))
#endif
static int16_t wf_q10_mm(int32_t x) {
  int32_t m = x >= 0 ? (int32_t)((uint32_t)x >> 10) : -(int32_t)((uint32_t)(-x) >> 10);
  return (int16_t)wf_clamp32(m, -WF_POINT_MAX_MM, WF_POINT_MAX_MM);
}

/* Dead reckoning (the paper's further work): the travel of the axle centre
 * since the last tick is the mean of the two wheels' encoder increments
 * (ds half ticks), along the compass heading halfway between the last and
 * this tick's azimuth. x += ds * round(half_tick * sin); y with cos. The
 * counts wrap at 16 bits (a tick's increment must stay within +-32767). */
static void wf_pose_update(wf_state_t *s, const wf_params_t *p, const wf_input_t *in,
                           int16_t daz) {
  int16_t l = (int16_t)(uint16_t)in->left_ticks, r = (int16_t)(uint16_t)in->right_ticks;
  int16_t e, n;
  int32_t ds;
  if (!(s->flags2 & WF_G_ENC)) {
    s->enc_l = l;
    s->enc_r = r;
    s->flags2 |= WF_G_ENC;
    return;
  }
  ds = (int32_t)(int16_t)(uint16_t)((uint16_t)l - (uint16_t)s->enc_l) +
       (int32_t)(int16_t)(uint16_t)((uint16_t)r - (uint16_t)s->enc_r);
  s->enc_l = l;
  s->enc_r = r;
  if (ds == 0) return;
  ds = wf_clamp32(ds, -16383, 16383);
  wf_sincos(wf_angle_add(in->azimuth_ddeg, (int16_t)(-(daz / 2))), &e, &n);
  /* Wraps like the optimised core (unsigned sums): the random sequences of
   * the equivalence test drive the estimate far enough to wrap, and a signed
   * overflow would be undefined. */
  s->x_q10 = (int32_t)((uint32_t)s->x_q10 +
                       (uint32_t)(ds * (((int32_t)p->half_tick_q10 * e + 8192) >> 14)));
  s->y_q10 = (int32_t)((uint32_t)s->y_q10 +
                       (uint32_t)(ds * (((int32_t)p->half_tick_q10 * n + 8192) >> 14)));
}

/* Target minus the estimated position (mm) and its squared length. */
#if defined(__GNUC__)
__attribute__((noinline))
#endif
static uint32_t wf_to_target(const wf_state_t *s, const wf_params_t *p, int16_t *dx,
                             int16_t *dy) {
  uint16_t ax, ay;
  *dx = (int16_t)(p->target_x_mm - wf_q10_mm(s->x_q10)); /* |.| < 2 WF_POINT_MAX_MM */
  *dy = (int16_t)(p->target_y_mm - wf_q10_mm(s->y_q10));
  ax = (uint16_t)(*dx < 0 ? -*dx : *dx);
  ay = (uint16_t)(*dy < 0 ? -*dy : *dy);
  return wf_mul16(ax, ax) + wf_mul16(ay, ay);
}

/* The potential-field approach (Ge & Cui's attractive potential
 * U = k |T - P|^2 / 2, its force k (T - P) pointing at the target): steer
 * toward the force's direction with the heading-hold law, and drive at a
 * speed that falls with U inside WF_PF_RAMP_MM of the target, from step1_v1
 * down to step2_v1 (the paper's slow speed). More than WF_PF_PIVOT_DDEG off
 * the bearing: turn on the spot at turn_v2 first (no orbiting a point closer
 * than the turning radius). Obstacles are the Steps 2-3's business (their
 * repulsion is the wall following). */
/* (Later behaviour, kept in step with the core: the scan of Steps 1 and
 * 4's drive on; hold is the heading hold's v2, kept while U1 or U2 hears
 * something within the gate.) */
static int32_t wf_scan_v2(wf_state_t *s, const wf_params_t *p, const wf_input_t *in,
                          int16_t err, int32_t hold) {
  /* (later behaviour: the side guard swings the scan away from a face close
   * beside on the side away from the wall side) */
  uint16_t other = in->echo_us[p->wall_side == WF_SIDE_RIGHT ? WF_U4 : WF_U3];
  if (other < s->echo_side_us) {
    if (p->wall_side == WF_SIDE_RIGHT) {
      s->flags2 |= WF_G_SCAN_R;
      return -(int32_t)p->step2_v2_mrad_s;
    }
    s->flags2 = (uint8_t)(s->flags2 & ~WF_G_SCAN_R);
    return p->step2_v2_mrad_s;
  }
  /* (later behaviour: a face within scan_side on the wall side swings the
   * scan away from it) */
  if (p->scan_side_mm &&
      in->echo_us[p->wall_side == WF_SIDE_RIGHT ? WF_U3 : WF_U4] <
          wf_echo_for(p->scan_side_mm, p->echo_us_per_cm)) {
    if (p->wall_side == WF_SIDE_RIGHT) {
      s->flags2 = (uint8_t)(s->flags2 & ~WF_G_SCAN_R);
      return p->step2_v2_mrad_s;
    }
    s->flags2 |= WF_G_SCAN_R;
    return -(int32_t)p->step2_v2_mrad_s;
  }
  if (in->echo_us[WF_U1] < s->echo_gate_us || in->echo_us[WF_U2] < s->echo_gate_us)
    return hold;
  if (err >= (int16_t)p->scan_ddeg) s->flags2 |= WF_G_SCAN_R;
  if (err <= -(int16_t)p->scan_ddeg) s->flags2 = (uint8_t)(s->flags2 & ~WF_G_SCAN_R);
  return (s->flags2 & WF_G_SCAN_R) ? -(int32_t)p->step2_v2_mrad_s : p->step2_v2_mrad_s;
}

static void wf_approach(wf_state_t *s, const wf_params_t *p, const wf_input_t *in,
                        int16_t dx, int16_t dy, uint32_t d2, uint8_t step,
                        wf_output_t *out) {
  int16_t err = wf_angle_diff(wf_bearing(dx, dy), in->azimuth_ddeg);
  int32_t v2, u = p->step1_v1_mrad_s, lo = p->step2_v1_mrad_s;
  if (err > WF_PF_PIVOT_DDEG || err < -WF_PF_PIVOT_DDEG) {
    wf_drive(s, p, 0, err > 0 ? -(int32_t)p->turn_v2_mrad_s : p->turn_v2_mrad_s,
             (uint8_t)(step | WF_CENTRE), out);
    return;
  }
  v2 = wf_clamp32(-wf_round_div8((int32_t)err * WF_HOLD_GAIN_NUM),
                  -(int32_t)p->step2_v2_mrad_s, (int32_t)p->step2_v2_mrad_s);
  if (p->scan_ddeg && d2 >= (uint32_t)WF_PF_RAMP_MM * WF_PF_RAMP_MM)
    v2 = wf_scan_v2(s, p, in, err, v2);
  if (d2 < (uint32_t)WF_PF_RAMP_MM * WF_PF_RAMP_MM && u > lo)
    u = lo + (int32_t)((wf_mul16((uint16_t)(u - lo), (uint16_t)(d2 >> 2)) >> 14));
  wf_drive(s, p, u, v2, (uint8_t)(step | WF_CENTRE), out);
}

/* A hit (Eq. 6): count it, remember H and |T - H|^2 (point goal). 0 when
 * max_hits is exceeded (then out is the safe stop). */
static int wf_hit(wf_state_t *s, const wf_params_t *p, const wf_input_t *in, int ahead,
                  wf_output_t *out) {
  /* (later behaviour) the nearer forward range of a hit by U1/U2, for
   * align_spin */
  uint16_t r1 = wf_range_mm(s, p, in->echo_us[WF_U1]), r2 = wf_range_mm(s, p, in->echo_us[WF_U2]);
  uint16_t near = r1 < r2 ? r1 : r2;
  if (s->hits < 255u) ++s->hits;
  if (p->max_hits && s->hits > p->max_hits) { /* bounded: safe stop */
    wf_enter(s, WF_STEP_STOPPED);
    wf_output_stop(out);
    out->events |= WF_EVENT_LIMIT;
    return 0;
  }
  if (WF_IS_POINT(p)) {
    int16_t dx, dy;
    s->hit_d2 = wf_to_target(s, p, &dx, &dy);
    s->hit_x_mm = wf_q10_mm(s->x_q10);
    s->hit_y_mm = wf_q10_mm(s->y_q10);
  }
  wf_enter(s, WF_STEP_ALIGN);
  if (ahead && p->align_spin_mm && near != WF_NONE16 && near < p->align_spin_mm)
    s->flags2 |= WF_G_SPIN;
  out->events |= WF_EVENT_HIT;
  wf_stop_in_step(WF_STEP_ALIGN, out); /* Eq. 6: MR => Stop */
  return 1;
}

/* Point goal, Step 3: leave where the H-T line is met again closer to T
 * than H was (Bug2's rule; H, L, T collinear as in the paper's Fig. 8).
 * The side of the line is the sign of (P - H) x (T - H); the line is met
 * when that sign flips (or is 0) after the robot has been off it, and
 * "closer" is |T - P|^2 < |T - H|^2 (1 - 1/16). */
static int wf_line_met(wf_state_t *s, const wf_params_t *p) {
  int16_t dx, dy;
  uint32_t d2 = wf_to_target(s, p, &dx, &dy);
  /* all within +-WF_POINT_MAX_MM: the differences fit 16 bits */
  int16_t px = (int16_t)(wf_q10_mm(s->x_q10) - s->hit_x_mm);
  int16_t py = (int16_t)(wf_q10_mm(s->y_q10) - s->hit_y_mm);
  int16_t tx = (int16_t)(p->target_x_mm - s->hit_x_mm), ty = (int16_t)(p->target_y_mm - s->hit_y_mm);
  int32_t a = (int32_t)px * ty, b = (int32_t)py * tx; /* (P-H) x (T-H) = a - b */
  if (!(s->flags2 & WF_G_SIDE)) {
    if (a != b) s->flags2 = (uint8_t)(s->flags2 | WF_G_SIDE | (a > b ? WF_G_SIDE_POS : 0u));
    return 0;
  }
  if ((s->flags2 & WF_G_SIDE_POS) ? a > b : a < b) return 0;
  return d2 < s->hit_d2 - (s->hit_d2 >> 4);
}

/* Straight drive toward target_az with the compass heading hold (Step 1 and
 * Step 4's drive on), area goal. */
static void wf_drive_to_target(wf_state_t *s, const wf_params_t *p,
                               const wf_input_t *in, uint8_t step, wf_output_t *out) {
  int16_t err = wf_angle_diff(p->target_az_ddeg, in->azimuth_ddeg);
  int32_t v2 = 0;
  /* err > 0: the target is clockwise of the heading -> turn right (v2 < 0) */
  if (err > WF_HOLD_DEADBAND_DDEG || err < -WF_HOLD_DEADBAND_DDEG)
    v2 = wf_clamp32(-wf_round_div8((int32_t)err * WF_HOLD_GAIN_NUM),
                    -(int32_t)p->step2_v2_mrad_s, (int32_t)p->step2_v2_mrad_s);
  if (p->scan_ddeg) v2 = wf_scan_v2(s, p, in, err, v2);
  wf_drive(s, p, p->step1_v1_mrad_s, v2, step, out);
}

/* Step 1 and Step 4's drive on: an obstacle ahead is a hit (Eq. 6), else
 * toward the target. */
static void wf_go(wf_state_t *s, const wf_params_t *p, const wf_input_t *in, int16_t dx,
                  int16_t dy, uint32_t d2, uint8_t step, wf_output_t *out) {
  /* (later behaviour: the side guard, a face close beside on the wall side) */
  uint16_t wall = in->echo_us[p->wall_side == WF_SIDE_RIGHT ? WF_U3 : WF_U4];
  int ahead = wf_obstacle_ahead(s, in);
  if (ahead || wall < s->echo_side_us) {
    wf_hit(s, p, in, ahead, out);
  } else if (WF_IS_POINT(p)) {
    wf_approach(s, p, in, dx, dy, d2, step, out);
  } else {
    wf_drive_to_target(s, p, in, step, out);
  }
}

/* (later behaviour) a turn on the spot away from the obstacle, or straight
 * back at step2_v1 with an echo of U1 or U2 below the one of back_mm */
static void wf_spin(const wf_state_t *s, const wf_params_t *p, const wf_input_t *in,
                    uint8_t step, wf_output_t *out) {
  uint16_t back = p->back_mm ? wf_echo_for(p->back_mm, p->echo_us_per_cm) : 0u;
  if (in->echo_us[WF_U1] < back || in->echo_us[WF_U2] < back)
    wf_drive(s, p, -(int32_t)p->step2_v1_mrad_s, 0, (uint8_t)(step | WF_CENTRE), out);
  else
    wf_drive(s, p, 0, wf_turn_sign(p) * (int32_t)p->turn_v2_mrad_s, (uint8_t)(step | WF_CENTRE),
             out);
}

/* Step 2's turn (Table 1: v1 = step2_v1, v2 = step2_v2 away from the
 * obstacle), or, with an edge close ahead (front guard), the same turn on the
 * spot at turn_v2. */
static void wf_turn_away(wf_state_t *s, const wf_params_t *p, const wf_input_t *in,
                         int32_t v1, uint8_t step, wf_output_t *out) {
  /* (later behaviour) the other side's front side sonar (U4 with the
   * obstacle on the right, U3 on the left) once closer than side_spin in
   * this turn: on the spot for the rest of it */
  uint16_t other = in->echo_us[p->wall_side == WF_SIDE_RIGHT ? WF_U4 : WF_U3];
  int beside = 0;
  if (p->side_spin_mm) {
    if (s->ticks_in_step <= 1u) s->flags &= (uint8_t)~WF_F_TURN_SPIN; /* a new turn */
    if (other < wf_echo_for(p->side_spin_mm, p->echo_us_per_cm)) s->flags |= WF_F_TURN_SPIN;
    beside = (s->flags & WF_F_TURN_SPIN) != 0;
  }
  /* (later behaviour) after a hit within align_spin: on the spot for the
   * first guard_turn of the turn too */
  if ((p->front_guard_mm && wf_front_close(s, in)) ||
      ((s->flags2 & WF_G_SPIN) && s->turned_ddeg < p->guard_turn_ddeg) ||
      beside)
    wf_spin(s, p, in, step, out);
  else
    wf_drive(s, p, v1, wf_turn_sign(p) * (int32_t)p->step2_v2_mrad_s, step, out);
}

/* Step 2, Eq. 7. */
static void wf_step_align(wf_state_t *s, const wf_params_t *p, const wf_input_t *in,
                          int16_t daz, wf_output_t *out) {
  uint16_t e = in->echo_us[p->wall_side == WF_SIDE_RIGHT ? WF_U5 : WF_U6], side;
  /* (later behaviour: with the gate on, Step 2 gates at safe_D) */
  if (s->echo_gate_us != 0xFFFFu && e != WF_NO_ECHO && e >= s->echo_safe_us) e = WF_NO_ECHO;
  side = wf_side_mm(s, p, e);
  s->turned_ddeg = wf_add_turn(s->turned_ddeg, daz);
  if (side != WF_NONE16) {
    if (s->prev_side_mm != WF_NONE16) {
      uint16_t f = side > s->prev_side_mm ? side : s->prev_side_mm;
      if (s->side_min_mm == WF_NONE16 || f < s->side_min_mm) s->side_min_mm = f;
    }
    if (s->side_min_mm != WF_NONE16) {
      uint16_t thr = (uint16_t)(s->side_min_mm + WF_ALIGN_HYST_MM +
                                (s->side_min_mm >> WF_ALIGN_HYST_SHIFT));
      if (side > thr) {
        if (s->rise_count < 255u) ++s->rise_count;
      } else {
        s->rise_count = 0;
      }
    }
  } else if (s->side_min_mm != WF_NONE16) {
    if (s->rise_count < 255u) ++s->rise_count; /* lost after the minimum */
  }
  s->prev_side_mm = side;
  if (s->rise_count >= WF_ALIGN_RISE_TICKS ||
      (p->align_fallback_ddeg && s->turned_ddeg > p->align_fallback_ddeg)) {
    wf_enter(s, WF_STEP_FOLLOW);
    wf_stop_in_step(WF_STEP_FOLLOW, out); /* Eq. 7: MR => Stop */
    return;
  }
  if (s->turned_ddeg > WF_ALIGN_MAX_TURN_DDEG) {
    wf_enter(s, WF_STEP_STOPPED); /* never found the wall's minimum: safe */
    wf_output_stop(out);
    return;
  }
  wf_turn_away(s, p, in, p->step2_v1_mrad_s, WF_STEP_ALIGN, out);
}

/* Step 3's end: the paper's leave heading (area goal) or the H-T line
 * (point goal). */
/* (later behaviour) once round the obstacle: leave with T square to the
 * heading, away from the obstacle */
static int wf_loop_done(wf_state_t *s, const wf_params_t *p, const wf_input_t *in,
                        int16_t daz) {
  int16_t dx, dy;
  if (s->loop_ddeg < 3600 && s->loop_ddeg > -3600) {
    s->loop_ddeg = (int16_t)(s->loop_ddeg + daz);
    if (s->loop_ddeg < 3600 && s->loop_ddeg > -3600) return 0;
  }
  (void)wf_to_target(s, p, &dx, &dy);
  return wf_heading_reached(s, p, in->azimuth_ddeg,
                            wf_angle_add(wf_bearing(dx, dy),
                                         p->wall_side == WF_SIDE_RIGHT ? 900 : -900));
}

static int wf_follow_done(wf_state_t *s, const wf_params_t *p, const wf_input_t *in,
                          int16_t daz) {
  if (WF_IS_POINT(p)) return wf_line_met(s, p) || (p->loop_leave && wf_loop_done(s, p, in, daz));
  return wf_heading_reached(s, p, in->azimuth_ddeg, s->leave_az_ddeg);
}

/* Eq. 8's four cases on the rear (r) and front (f) ranges: e_k and the
 * gain pair. 32-bit: d_mm is checked to 2000 by wf_params_check, but
 * wf_step gives what the old core gave for any d_mm. */
static int32_t wf_pd_case(const wf_params_t *p, int16_t f, int16_t r, int32_t *kp,
                          int32_t *kd) {
  int32_t d = (int32_t)p->d_mm;
  if (r >= d && f >= d) { /* far: right turn */
    *kp = p->kp1_q16;
    *kd = p->kd1_q16;
    return d - r;
  }
  if (r >= d || f >= d) { /* front close, rear far: left turn; rear close,
                             front out: right turn */
    *kp = p->kp2_q16;
    *kd = p->kd2_q16;
    return r - d;
  }
  *kp = p->kp1_q16; /* close: left turn */
  *kd = p->kd1_q16;
  return d - r;
}

/* Step 3, Eq. 8 (U3/U5 for the obstacle on the right, U4/U6 mirrored). */
static void wf_step_follow(wf_state_t *s, const wf_params_t *p, const wf_input_t *in,
                           int16_t daz, wf_output_t *out) {
  int right = p->wall_side == WF_SIDE_RIGHT;
  uint16_t front = wf_side_mm(s, p, in->echo_us[right ? WF_U3 : WF_U4]);
  uint16_t rear = wf_side_mm(s, p, in->echo_us[right ? WF_U5 : WF_U6]);
  int16_t f = front == WF_NONE16 ? WF_FAR_MM : (int16_t)front;
  int16_t r = rear == WF_NONE16 ? WF_FAR_MM : (int16_t)rear;
  int16_t lim = p->v2_limit_mrad_s;
  int32_t e, de, kp, kd, v2;

  if (wf_follow_done(s, p, in, daz)) {
    wf_enter(s, WF_STEP_LEAVE);
    out->events |= WF_EVENT_LEAVE;
    wf_stop_in_step(WF_STEP_LEAVE, out); /* "the robot stops and rotates" */
    return;
  }
  if (front == WF_NONE16 && rear == WF_NONE16) {
    s->turned_ddeg = wf_add_turn(s->turned_ddeg, daz);
    if (s->lost_ticks < 0xFFFFu) ++s->lost_ticks;
    if (s->turned_ddeg > WF_LOST_TURN_DDEG || s->lost_ticks > WF_LOST_MAX_TICKS) {
      if (p->lost_leave) { /* (later behaviour) on toward the target */
        wf_enter(s, WF_STEP_LEAVE);
        s->flags |= WF_F_DRIVE;
        out->events |= WF_EVENT_LEAVE;
        wf_stop_in_step(WF_STEP_LEAVE, out);
        return;
      }
      wf_enter(s, WF_STEP_STOPPED); /* the wall is lost: safe stop */
      wf_output_stop(out);
      return;
    }
    if (p->blind_v2_mrad_s) lim = (int16_t)p->blind_v2_mrad_s;
    /* (later behaviour) the blind arc about the vertex */
    if (p->blind_arc_mm && s->prev_side_mm != WF_NONE16) {
      uint32_t den = (((uint32_t)s->prev_side_mm + p->blind_arc_mm) * 1000u + p->half_track_um) >> 4;
      uint32_t arc = (((uint32_t)(uint16_t)p->step3_v1_mrad_s * p->wheel_radius_um) >> 4) /
                     (den > 0xFFFFu ? 0xFFFFu : den);
      if (lim > 0 && (uint32_t)lim > arc) lim = (int16_t)arc;
    }
  } else {
    s->turned_ddeg = 0;
    s->lost_ticks = 0;
    s->flags2 = (uint8_t)(s->flags2 & ~WF_G_BLIND_HOLD);
  }
  if (p->blind_arc_mm && rear != WF_NONE16) s->prev_side_mm = rear;
  e = wf_pd_case(p, f, r, &kp, &kd);
  de = (s->flags & WF_F_E_PREV) && rear != WF_NONE16 ? e - s->e_prev_mm : 0;
  /* gains are rad/s per cm: v2 [mrad/s] = k * e_mm * 100 */
  v2 = wf_mul_q16(kp, e * 100);
  if (de) v2 += wf_mul_q16(kd, de * 100);
  v2 = wf_clamp32(v2, -(int32_t)lim, (int32_t)lim);
  /* Angle guard: never turn further toward (away from) the wall once the
   * front is WF_ANGLE_GUARD_MM closer (farther) than the rear. With the
   * rear lost but the front seen the angle is unknown (specular loss when
   * pointing in, or the rear beam behind a vertex): no turn toward it. */
  if (front != WF_NONE16 && rear != WF_NONE16) {
    int16_t diff = (int16_t)(r - f);
    s->last_angle_mm = (int8_t)(diff > 127 ? 127 : diff < -127 ? -127 : diff);
    if (diff >= WF_ANGLE_GUARD_MM && v2 < 0) v2 = 0;
    if (-diff >= WF_ANGLE_GUARD_MM && v2 > 0) v2 = 0;
  } else if (front != WF_NONE16) {
    /* a constant divisor: the compiler shifts (with the round-toward-zero
     * fix-up, so a negative limit divides as before) */
    int32_t blind = -(int32_t)p->v2_limit_mrad_s / WF_BLIND_TURN_DIV;
    if (v2 < blind) v2 = blind;
  } else if ((s->flags2 & WF_G_BLIND_HOLD) && v2 < 0) {
    v2 = 0;
  }
  if (!right) v2 = -v2;
  s->e_prev_mm = (int16_t)e; /* |e| <= WF_FAR_MM for checked params */
  if (rear != WF_NONE16)
    s->flags |= WF_F_E_PREV;
  else
    s->flags = (uint8_t)(s->flags & ~WF_F_E_PREV);
  /* (later behaviour, as in the core: the front guard's turn holds, for
   * ticks and, with something ahead nearer than the front side sonar's
   * echo, for guard_turn_ddeg of turning) */
  if (p->front_guard_mm) {
    int32_t t = daz < 0 ? -(int32_t)daz : daz;
    s->guard_left_ddeg = (uint16_t)(s->guard_left_ddeg > t ? s->guard_left_ddeg - t : 0);
  }
  if (p->front_guard_mm && wf_front_close(s, in)) {
    uint16_t u1 = in->echo_us[WF_U1], u2 = in->echo_us[WF_U2];
    uint16_t side = in->echo_us[right ? WF_U3 : WF_U4];
    s->rise_count = WF_GUARD_HOLD_TICKS + 1u;
    if ((u1 < u2 ? u1 : u2) < side) s->guard_left_ddeg = p->guard_turn_ddeg;
    if (p->blind_arc_mm && front == WF_NONE16 && rear == WF_NONE16) s->flags2 |= WF_G_BLIND_HOLD;
  }
  if (p->front_guard_mm && (s->rise_count || s->guard_left_ddeg)) {
    if (s->rise_count) --s->rise_count;
    wf_spin(s, p, in, WF_STEP_FOLLOW, out); /* (later behaviour: back_mm) */
  } else {
    wf_drive(s, p, p->step3_v1_mrad_s, v2, WF_STEP_FOLLOW, out);
  }
  out->e_k_mm = (int16_t)e;
}

/* Step 4: turn toward the target (target_az, or the bearing of the target
 * point), away from the obstacle, then drive on as in Step 1. */
static void wf_step_leave(wf_state_t *s, const wf_params_t *p, const wf_input_t *in,
                          int16_t daz, int16_t dx, int16_t dy, uint32_t d2,
                          wf_output_t *out) {
  if (!(s->flags & WF_F_DRIVE)) {
    uint16_t goal = WF_IS_POINT(p) ? wf_bearing(dx, dy) : p->target_az_ddeg;
    s->turned_ddeg = wf_add_turn(s->turned_ddeg, daz);
    if (wf_heading_reached(s, p, in->azimuth_ddeg, goal)) {
      s->flags |= WF_F_DRIVE;
    } else if (s->turned_ddeg > WF_ALIGN_MAX_TURN_DDEG && p->lost_leave) {
      s->flags |= WF_F_DRIVE; /* (later behaviour) the drive on, as in the core */
    } else if (s->turned_ddeg > WF_ALIGN_MAX_TURN_DDEG) {
      wf_enter(s, WF_STEP_STOPPED);
      wf_output_stop(out);
      return;
    } else if (p->front_guard_mm && !WF_IS_POINT(p) && wf_obstacle_ahead(s, in)) {
      wf_hit(s, p, in, 1, out); /* (later behaviour, as in the core) */
      return;
    } else if (p->leave_spin) { /* (later behaviour, as in the core) */
      wf_drive(s, p, 0, wf_turn_sign(p) * (int32_t)p->turn_v2_mrad_s,
               (uint8_t)(WF_STEP_LEAVE | WF_CENTRE), out);
      return;
    } else {
      wf_turn_away(s, p, in, p->step2_v1_mrad_s, WF_STEP_LEAVE, out);
      return;
    }
  }
  wf_go(s, p, in, dx, dy, d2, WF_STEP_LEAVE, out);
}

/* Point goal: within tolerance of the target -> stop for good. */
static int wf_arrived(wf_state_t *s, const wf_params_t *p, uint32_t d2, wf_output_t *out) {
  if (d2 > wf_mul16(p->tolerance_mm, p->tolerance_mm)) return 0;
  wf_enter(s, WF_STEP_STOPPED);
  out->events |= WF_EVENT_ARRIVED;
  return 1;
}

void wf_step(wf_state_t *s, const wf_params_t *p, const wf_input_t *in, wf_output_t *out) {
  int16_t daz = 0, dx = 0, dy = 0;
  uint32_t d2 = 0;
  if (!out) return;
  wf_output_stop(out);
  if (!s || !p || !in) return;
  if (!wf_input_valid(in)) return; /* safe stop, state untouched */
  if (s->step == WF_STEP_STOPPED || (s->flags & WF_F_BADPARAM)) return;
  if (s->flags & WF_F_PREV_AZ) daz = wf_angle_diff(in->azimuth_ddeg, s->prev_az_ddeg);
  if (WF_IS_POINT(p)) {
    wf_pose_update(s, p, in, daz);
    d2 = wf_to_target(s, p, &dx, &dy);
    if (wf_arrived(s, p, d2, out)) return;
  }
  switch (s->step) {
    case WF_STEP_TO_TARGET:
      wf_go(s, p, in, dx, dy, d2, WF_STEP_TO_TARGET, out);
      break;
    case WF_STEP_ALIGN:
      wf_step_align(s, p, in, daz, out);
      break;
    case WF_STEP_FOLLOW:
      wf_step_follow(s, p, in, daz, out);
      break;
    case WF_STEP_LEAVE:
      wf_step_leave(s, p, in, daz, dx, dy, d2, out);
      break;
    default:
      wf_enter(s, WF_STEP_STOPPED);
      break;
  }
  s->prev_az_ddeg = in->azimuth_ddeg;
  s->flags |= WF_F_PREV_AZ;
  if (s->ticks_in_step < 0xFFFFu) ++s->ticks_in_step;
}
