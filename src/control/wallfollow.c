/* echorig control core: the paper's Steps 1-4 (Wu et al. 2017, section 4).
 *
 * Portable C99, integer only, no heap, no libc beyond <stdint.h> and
 * <stddef.h>; compiled unchanged for the host and for the ATmega162
 * (avr-gcc, where int is 16 bits: every intermediate that can exceed 16
 * bits is int32_t). The
 * behaviour the paper leaves open is documented in wallfollow.h and
 * docs/paper-reproduction.md. */
#include "echorig/control/wallfollow.h"

#include <stddef.h> /* offsetof (freestanding) */

/* Internal flag bits of wf_state_t.flags. */
#define WF_F_PREV_AZ 0x01u  /* prev_az_ddeg holds a valid reading */
#define WF_F_E_PREV 0x02u   /* e_prev_mm holds e_{k-1} of a valid echo */
#define WF_F_DRIVE 0x04u    /* Step 4: the 90-degree turn is done, driving on */
#define WF_F_BADPARAM 0x08u /* wf_init saw bad params: stay stopped */
#define WF_F_POSE 0x10u     /* pose goals: wf_step_output decided this tick,
                               wf_step_update owes its dead reckoning */
#define WF_F_HIT_H 0x20u    /* pose goals: a hit this tick, wf_step_update
                               records H from the pose through this tick */
#define WF_F_TURN_SPIN 0x40u /* Steps 2/4's turn: the other side's front side
                                sonar heard a face within side_spin_mm */

#define WF_NONE16 0xFFFFu
#define WF_HIT_SPIN 0x20u /* = WF_G_SPIN (flags2), from wf_obstacle_ahead */

/* A build without the point goal (-DWF_POINT_GOAL=0, for an MCU with less
 * flash) refuses goal = WF_GOAL_POINT in wf_params_check and drops its code. */
#ifndef WF_POINT_GOAL
#define WF_POINT_GOAL 1
#endif
#define WF_IS_POINT(p) (WF_POINT_GOAL && (p)->goal == WF_GOAL_POINT)
/* The goals that keep the pose estimate: the point goal, and the area goal
 * that leaves on the line (WF_GOAL_LINE). */
#define WF_HAS_POSE(p) (WF_POINT_GOAL && (p)->goal != WF_GOAL_AREA)

#if WF_ALIGN_HYST_DIV != (1 << WF_ALIGN_HYST_SHIFT)
#error "Step 2's hysteresis shift assumes WF_ALIGN_HYST_DIV = 2^WF_ALIGN_HYST_SHIFT"
#endif
#if WF_PF_RAMP_MM != 256
#error "wf_approach's ramp assumes WF_PF_RAMP_MM == 256"
#endif

/* Kept out of its callers (the comment at each use says why). */
#if defined(__GNUC__)
#define WF_NOINLINE __attribute__((noinline))
#define WF_INLINE __inline__ __attribute__((always_inline))
#else
#define WF_NOINLINE
#define WF_INLINE
#endif

/* Constant tables live in program memory: on the ATmega162 a const table
 * without PROGMEM would be copied to RAM at start-up, and it is read with
 * the program-memory load (LPM). */
#if defined(__AVR__)
#include <avr/pgmspace.h>
#define WF_FLASH PROGMEM
#define WF_FLASH_BYTE(a) pgm_read_byte(a)
#define WF_FLASH_WORD(a) pgm_read_word(a)
#else
#define WF_FLASH
#define WF_FLASH_BYTE(a) (*(a))
#define WF_FLASH_WORD(a) (*(a))
#endif

/* ------------------------------------------------------------ integer math */

/* Not inlined: called from many places, a call is smaller than a 32-bit
 * compare pair (flash is what the ATmega162 lacks). */
WF_NOINLINE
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
 * runs 16 steps, or 8 when the top 8 quotient bits are 0 (skipped at
 * once): wf_step's usual paths do not divide here (wf_init derives the
 * reciprocals and slopes they use; Step 3's blind arc has wf_udiv_q8), so
 * no finer skip is worth its flash. Invariant: r < d before each step.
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

/* floor(n / d) for n < 256 d (a quotient below 256) and d <= 32768:
 * wf_udiv's steps on the 16-bit remainder n >> 8 < d, which stays below
 * 2^16 when shifted (r < d <= 2^15), and the 8 quotient bits only. */
static uint8_t wf_udiv_q8(uint32_t n, uint16_t d) {
  uint16_t r = (uint16_t)(n >> 8);
  uint8_t q = (uint8_t)n, k = 8;
  do {
    r = (uint16_t)(r << 1);
    if (q & 0x80u) r |= 1u;
    q = (uint8_t)(q << 1);
    if (r >= d) {
      r = (uint16_t)(r - d);
      q |= 1u;
    }
  } while (--k);
  return q;
}

/* a * b as a 16x16 -> 32-bit product: avr-gcc's __umulhisi3, whose own
 * calling convention leaves the caller's registers alone. Where avr-gcc
 * can see that a 32-bit operand fits 16 bits it drops the zero extension
 * and calls its 32x32-bit __mulsi3 instead; an empty asm statement (no
 * instruction) hides the operands' origin from it. */
static uint32_t wf_mul16(uint16_t a, uint16_t b) {
#if defined(__AVR__) && defined(__GNUC__)
  __asm__("" : "+r"(a), "+r"(b));
#endif
  return (uint32_t)a * b;
}

/* (uint16_t)(x >> s) for a constant 8 <= s <= 16, from the high word and
 * the second byte: avr-gcc -Os shifts a 32-bit value by a constant that is
 * not a multiple of 8 one bit at a time in a loop (7 cycles a bit). */
#define WF_BITS(x, s)                                              \
  ((uint16_t)((uint16_t)((uint16_t)((x) >> 16) << (16 - (s))) |    \
              (uint8_t)((uint8_t)((x) >> 8) >> ((s) - 8))))

/* Rounded divisions (to nearest, halves away from zero, as
 * (num + den / 2) / den for num >= 0 and -((-num + den / 2) / den) below 0)
 * are done by wf_udiv on the magnitude, with den / 2 = den >> 1; the sign is
 * put back by the caller. */

/* r + t, or 0xFFFFFFFF once the sum passes 0x7FFFFFFF (and from then on:
 * 0xFFFFFFFF + t carries). */
WF_NOINLINE
static uint32_t wf_add_sat(uint32_t r, uint32_t t) {
  r += t;
  return r < t || r > 0x7FFFFFFFu ? 0xFFFFFFFFu : r;
}

/* (a * b) / 65536 rounded to nearest (halves away from zero), saturated to
 * +-0x7FFFFFFF; pure 32-bit arithmetic on 16x16 partial products, identical
 * on every target: |a| |b| / 2^16 = (ah bh << 16) + ah bl + al bh +
 * al bl / 2^16, and only the last term has a fraction, so rounding it alone
 * rounds the sum. Only wf_pd_term_any (gains of 1.0 or more, errors beyond
 * the gate) calls it: written for flash, not for speed. Not inlined: its
 * caller's fast paths would otherwise save all the registers it needs. */
WF_NOINLINE
static int32_t wf_mul_q16(int32_t a, int32_t b) {
  uint32_t ua = (uint32_t)a, ub = (uint32_t)b, r, t;
  uint8_t neg = (uint8_t)((uint8_t)(ua >> 24) ^ (uint8_t)(ub >> 24)) & 0x80u;
  uint16_t ah, al, bh, bl;
  if (a < 0) ua = 0u - ua;
  if (b < 0) ub = 0u - ub;
  ah = (uint16_t)(ua >> 16);
  al = (uint16_t)ua;
  bh = (uint16_t)(ub >> 16);
  bl = (uint16_t)ub;
  r = (wf_mul16(al, bl) + 0x8000u) >> 16;
  t = wf_mul16(ah, bh);
  r = t >= 0x8000u ? 0xFFFFFFFFu : wf_add_sat(r, t << 16);
  r = wf_add_sat(wf_add_sat(r, wf_mul16(ah, bl)), wf_mul16(al, bh));
  if (r > 0x7FFFFFFFu) r = 0x7FFFFFFFu;
  return neg ? -(int32_t)r : (int32_t)r;
}

/* wf_pd_term's general case; not inlined (its registers would be saved
 * on every call of the fast path). */
WF_NOINLINE
static int32_t wf_pd_term_any(int32_t k, int32_t x) { return wf_mul_q16(k, x * 100); }

/* round(k * |x| * 100 / 65536) for k < 2^16, 655 < |x| < 2^15: the two
 * partial products of wf_mul_q16(k, x * 100) that are not zero, without
 * its saturation (never reached). Not inlined: the registers it keeps
 * across its products would be saved on every call of the usual path. */
WF_NOINLINE static uint32_t wf_pd_mag_big(uint16_t k, uint16_t ax) {
  uint32_t m = wf_mul16(ax, 100u);
  uint32_t r = (wf_mul16(k, (uint16_t)m) + 0x8000u) >> 16;
  return r + wf_mul16(k, (uint16_t)(m >> 16));
}

/* The same for any |x| < 2^15; for |x| <= 655 (every e and de of a wall
 * within the gate) x * 100 fits 16 bits, one 16-bit product, and the high
 * half's partial product is 0. The caller puts the sign back. */
static uint32_t wf_pd_mag(uint16_t k, uint16_t ax) {
  if (ax <= 655u) return (wf_mul16(k, (uint16_t)(ax * 100u)) + 0x8000u) >> 16;
  return wf_pd_mag_big(k, ax);
}

/* wf_mul_q16(k, x * 100): Eq. 8's term (gains are rad/s per cm, e in mm,
 * v2 in mrad/s); for 0 <= k < 2^16 and |x| < 2^15 (every checked gain
 * below 1.0 and every e of checked params) through wf_pd_mag. */
static int32_t wf_pd_term(int32_t k, int32_t x) {
  uint32_t m;
  if ((uint32_t)k >= 0x10000u || x <= -32768 || x >= 32768) return wf_pd_term_any(k, x);
  m = wf_pd_mag((uint16_t)k, (uint16_t)(x < 0 ? -x : x));
  return x < 0 ? -(int32_t)m : (int32_t)m;
}

/* wf_angle_diff for a state or parameter changed by hand (32 bits; not
 * inlined, so the 16-bit path saves no registers for it). */
WF_NOINLINE static int16_t wf_angle_diff_any(uint16_t a, uint16_t b) {
  int32_t w = (int32_t)a - (int32_t)b;
  if (w <= -3600 || w >= 3600) w %= 3600;
  if (w > 1800) w -= 3600;
  if (w <= -1800) w += 3600;
  return (int16_t)w;
}

/* Signed angle a - b wrapped to (-1800, 1800] ddeg. a, b are 0..3599 in
 * every valid use (16 bits, no modulo); anything else (a state or a
 * parameter changed by hand) takes the 32-bit path the old core took. */
static int16_t wf_angle_diff(uint16_t a, uint16_t b) {
  int16_t d;
  if (a >= 3600u || b >= 3600u) return wf_angle_diff_any(a, b);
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
 * For the point goal's dead reckoning and bearing; fixed point. */

/* round(16384 sin(0.8 k deg)), k = 0..113: a quarter wave with knots
 * 8 ddeg apart (a power of two: the knot and the fraction are shifts),
 * one knot past 90 deg for the interpolation up to it. */
static const uint16_t wf_sin_knots[114] WF_FLASH = {
    0u,     229u,   457u,   686u,   915u,   1143u,  1371u,  1599u,  1826u,  2053u,
    2280u,  2507u,  2732u,  2958u,  3182u,  3406u,  3630u,  3853u,  4075u,  4296u,
    4516u,  4735u,  4954u,  5172u,  5388u,  5604u,  5818u,  6031u,  6243u,  6454u,
    6664u,  6872u,  7079u,  7285u,  7489u,  7692u,  7893u,  8093u,  8291u,  8487u,
    8682u,  8875u,  9067u,  9256u,  9444u,  9630u,  9814u,  9997u,  10177u, 10355u,
    10531u, 10706u, 10878u, 11048u, 11216u, 11381u, 11545u, 11706u, 11865u, 12021u,
    12176u, 12328u, 12477u, 12624u, 12769u, 12911u, 13050u, 13187u, 13322u, 13454u,
    13583u, 13710u, 13833u, 13955u, 14073u, 14189u, 14302u, 14412u, 14520u, 14624u,
    14726u, 14825u, 14921u, 15014u, 15104u, 15191u, 15275u, 15356u, 15435u, 15510u,
    15582u, 15651u, 15717u, 15780u, 15840u, 15897u, 15951u, 16002u, 16049u, 16094u,
    16135u, 16173u, 16208u, 16240u, 16269u, 16294u, 16317u, 16336u, 16352u, 16364u,
    16374u, 16380u, 16384u, 16384u};

/* The value between knot k[0] and k[1] (in program memory, k[1] - k[0] in
 * 0..255) at the fraction f / 256, rounded half up: k[0] +
 * ((k[1] - k[0]) f + 128) >> 8, an 8x8-bit product below 2^16 whose high
 * byte is the shift. */
WF_INLINE static uint16_t wf_knot_lerp(const uint16_t *k, uint8_t f) {
  uint16_t lo = WF_FLASH_WORD(k);
  uint8_t d = (uint8_t)(WF_FLASH_WORD(k + 1) - lo);
  uint16_t x = (uint16_t)((uint16_t)((uint16_t)d * f) + 128u);
  return (uint16_t)(lo + (uint16_t)(x >> 8u));
}

/* sin(a ddeg) in Q14 for 0 <= a <= 900: linear between the two knots
 * around a (the step 0..229: the knots rise), the fraction (a & 7) / 8
 * = ((a & 7) << 5) / 256; |error| < 7.2e-5 (0.004 deg). The knot a >> 3
 * is at byte offset (a >> 2) & ~1: two shifts instead of a three-bit
 * shift loop. */
WF_INLINE static uint16_t wf_sin_ddeg(uint16_t a) {
  return wf_knot_lerp(
      (const uint16_t *)(const void *)((const uint8_t *)wf_sin_knots + ((a >> 2) & 0xFFFEu)),
      (uint8_t)((uint8_t)a << 5));
}

/* The east (sin az) and north (cos az) components of azimuth az
 * (0..3599 ddeg, clockwise from north) in Q14, returned in registers.
 * One quadrant reduction for both: in quadrant q (az = 900 q + a) the two
 * magnitudes are sin a and sin(90 deg - a), swapped in the odd quadrants;
 * east is negative in quadrants 2 and 3, north in 1 and 2. */
typedef struct {
  int16_t e, n;
} wf_en_t;
static wf_en_t wf_sincos(uint16_t az) {
  uint8_t q = 0;
  uint16_t sn, cs, t;
  wf_en_t r;
  if (az >= 1800u) {
    az = (uint16_t)(az - 1800u);
    q = 2u;
  }
  if (az >= 900u) {
    az = (uint16_t)(az - 900u);
    ++q;
  }
  sn = wf_sin_ddeg(az);
  cs = wf_sin_ddeg((uint16_t)(900u - az));
  if (q & 1u) {
    t = sn;
    sn = cs;
    cs = t;
  }
  r.e = (int16_t)(q & 2u ? -sn : sn);
  r.n = (int16_t)((uint8_t)(q + 1u) & 2u ? -cs : cs);
  return r;
}

/* floor(mn * 2^13 / mx) for mn < mx <= 32768 (the udiv of (mn << 13) by
 * mx): 13 restoring steps, on a remainder below mx whose doubling never
 * carries out of 16 bits; one step, then six pairs (a pair per loop pass
 * halves the loop's count and branch). */
#define WF_RATIO_STEP()        \
  do {                         \
    r = (uint16_t)(r << 1);    \
    q = (uint16_t)(q << 1);    \
    if (r >= mx) {             \
      r = (uint16_t)(r - mx);  \
      q |= 1u;                 \
    }                          \
  } while (0)
static uint16_t wf_ratio_q13(uint16_t mn, uint16_t mx) {
  uint16_t r = mn, q = 0;
  uint8_t k = 6;
  WF_RATIO_STEP();
  do {
    WF_RATIO_STEP();
    WF_RATIO_STEP();
  } while (--k);
  return q;
}
#undef WF_RATIO_STEP

/* round(8 atan(j / 32)) in ddeg (Q3), j = 0..33: knots 1/32 apart in the
 * octant's ratio (steps 0..143), one past 45 deg for the interpolation up
 * to it. */
static const uint16_t wf_atan_knots[34] WF_FLASH = {
    0u,    143u,  286u,  428u,  570u,  710u,  850u,  987u,  1123u, 1257u,
    1388u, 1518u, 1644u, 1769u, 1890u, 2009u, 2125u, 2238u, 2349u, 2456u,
    2560u, 2662u, 2761u, 2857u, 2950u, 3040u, 3128u, 3212u, 3295u, 3375u,
    3452u, 3527u, 3600u, 3671u};

/* atan(u / 2^13) in ddeg, rounded, for 0 <= u <= 8192: linear between
 * the two knots around u (knot u >> 8, fraction (u & 255) / 256) in Q3
 * ddeg (error < 0.17 ddeg), then rounded to ddeg. */
static uint16_t wf_atan_ddeg(uint16_t u) {
  uint16_t q3 = wf_knot_lerp(wf_atan_knots + (uint8_t)(u >> 8), (uint8_t)u);
  return (uint16_t)((uint16_t)(q3 + 4u) >> 3);
}

/* Azimuth (ddeg, clockwise from north) of the vector (east dx, north dy),
 * |dx|, |dy| <= 32767, not both 0: atan of the octant's ratio in [0, 1]
 * (floored to Q13, one division; the diagonal needs none), |error| < 0.62
 * ddeg with the rounding. The octant is one byte of flags, so that no
 * operand has to live across the calls. */
static uint16_t wf_bearing(int16_t dx, int16_t dy) {
  uint16_t mn = (uint16_t)(dx < 0 ? -dx : dx), mx = (uint16_t)(dy < 0 ? -dy : dy), a;
  uint8_t f = (uint8_t)((dx < 0 ? 4u : 0u) | (dy < 0 ? 2u : 0u));
  if (mn > mx) { /* |dx| > |dy|: the angle from the east-west axis */
    a = mn;
    mn = mx;
    mx = a;
    f |= 1u;
  }
  if (mx == 0u) return 0;
  a = mn == mx ? 450u : wf_atan_ddeg(wf_ratio_q13(mn, mx));
  if (f & 1u) a = (uint16_t)(900u - a);
  if (f & 2u) a = (uint16_t)(1800u - a);
  if (f & 4u) a = (uint16_t)(3600u - a);
  return a >= 3600u ? (uint16_t)(a - 3600u) : a;
}

/* ------------------------------------------------------------ defaults */

/* The defaults as one image in program memory (WF_FLASH), copied byte by
 * byte: field-by-field stores cost several times its size in flash. */

/* The servo curves are the inverse of the default Parallax-style curves of
 * src/core (default_left/right_servo_curve) as to_core_params() builds it:
 * 15 knots reduced to WF_CURVE_MAX by dropping the ones whose loss costs
 * least (-1.0 rad/s has no mirror); tests/control checks that the two stay
 * equal. The right servo is mounted mirrored: the same speeds at
 * 3000 - pulse. */
#define WF_DEFAULT_SPEEDS {-5030, -4950, -4400, -2500, -600, 0, 600, 1000, 2500, 4400, 4950, 5030}
static const wf_params_t wf_defaults WF_FLASH = {
    0,             /* target_az_ddeg */
    WF_SIDE_RIGHT, /* wall_side */
    60,            /* echo_us_per_cm */
    250,           /* safe_D_mm */
    100,           /* d_mm */
    32768L, 6554L, /* kp1 0.5, kd1 0.1 */
    13107L, 2621L, /* kp2 0.2, kd2 0.04 */
    1000,          /* step1_v1 */
    600, 200,      /* step2_v1, step2_v2 */
    1500,          /* step3_v1 */
    250,           /* v2_limit */
    20,            /* leave_window_ddeg */
    33000u,        /* wheel_radius_um */
    52850u,        /* half_track_um */
    {WF_DEFAULT_SPEEDS,
     {1300, 1350, 1400, 1450, 1490, 1500, 1510, 1520, 1550, 1600, 1650, 1700},
     WF_CURVE_MAX},
    {WF_DEFAULT_SPEEDS,
     {1700, 1650, 1600, 1550, 1510, 1500, 1490, 1480, 1450, 1400, 1350, 1300},
     WF_CURVE_MAX},
    WF_DEFAULT_GATE_MM,
    WF_DEFAULT_ALIGN_FALLBACK_DDEG,
    WF_DEFAULT_BLIND_V2,
    WF_DEFAULT_FRONT_GUARD_MM,
    WF_DEFAULT_MAX_HITS,
    WF_GOAL_AREA,
    0, 2800, /* target_x, target_y: the paper scenario's target, from its start */
    50,      /* tolerance_mm */
    3318u,   /* half_tick_q10: pi * 33 mm / 32 ticks, * 1024 */
    400,     /* turn_v2 */
    WF_DEFAULT_SCAN_DDEG, /* scan_ddeg */
    WF_DEFAULT_BLIND_ARC_MM, /* blind_arc_mm */
    WF_DEFAULT_GUARD_TURN_DDEG, /* guard_turn_ddeg */
    WF_DEFAULT_LOST_LEAVE, /* lost_leave */
    WF_DEFAULT_LOOP_LEAVE, /* loop_leave */
    WF_DEFAULT_SIDE_GUARD_MM, /* side_guard_mm */
    WF_DEFAULT_LEAVE_SPIN, /* leave_spin */
    WF_DEFAULT_ALIGN_SPIN_MM, /* align_spin_mm */
    WF_DEFAULT_BACK_MM, /* back_mm */
    WF_DEFAULT_SIDE_SPIN_MM, /* side_spin_mm */
    WF_DEFAULT_SCAN_SIDE_MM /* scan_side_mm */
};

/* wf_params_default counts the bytes in 8 bits */
typedef char wf_params_fit[sizeof(wf_params_t) < 256u ? 1 : -1];

void wf_params_default(wf_params_t *p) {
  const uint8_t *src = (const uint8_t *)&wf_defaults;
  uint8_t *dst = (uint8_t *)p;
  uint8_t i;
  if (!p) return;
  for (i = 0; i < sizeof *p; ++i) dst[i] = WF_FLASH_BYTE(src + i);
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

/* The range checks as one table per group, in the order they are made
 * (the first failing field names the error): 4 bytes a field, its offset,
 * then its type (WF_CK_*), the lower bound's code (WF_LO_*) and the error
 * code in one byte, then the upper bound (a gain's / 256; a gain's lower
 * bound is 0). One loop reads
 * them, in place of a compare chain per field (flash is what the ATmega162
 * lacks). */
enum { WF_CK_U8 = 0, WF_CK_U16 = 1, WF_CK_S16 = 2, WF_CK_S32 = 3 };
enum { WF_LO_0 = 0, WF_LO_1 = 1, WF_LO_1000 = 2, WF_LO_NEG = 3 /* -upper */ };
#define WF_CK(field, type, lo, hi, err)                                          \
  (uint8_t)offsetof(wf_params_t, field), (uint8_t)((type) | (lo) << 2 | (err) << 4), \
      (uint8_t)((hi) & 0xFFu), (uint8_t)((hi) >> 8)
#define WF_GAIN_CK(field) WF_CK(field, WF_CK_S32, WF_LO_0, WF_GAIN_MAX_Q16 / 256, WF_EPARAM_GAIN)
#define WF_SPEED_CK(field, lo) WF_CK(field, WF_CK_S16, lo, 10000, WF_EPARAM_SPEED)
#if WF_GAIN_MAX_Q16 % 256 != 0 || WF_GAIN_MAX_Q16 / 256 > 0xFFFF
#error "wf_checks store the gains' bound / 256"
#endif

/* Before the servo curves. */
static const uint8_t wf_checks_a[] WF_FLASH = {
    WF_CK(wall_side, WF_CK_U8, WF_LO_0, WF_SIDE_LEFT, WF_EPARAM_SIDE),
    WF_CK(target_az_ddeg, WF_CK_U16, WF_LO_0, 3599, WF_EPARAM_AZIMUTH),
    WF_CK(leave_window_ddeg, WF_CK_U16, WF_LO_0, 450, WF_EPARAM_AZIMUTH),
    WF_CK(scan_ddeg, WF_CK_U16, WF_LO_0, 900, WF_EPARAM_AZIMUTH),
    WF_CK(guard_turn_ddeg, WF_CK_U16, WF_LO_0, 1800, WF_EPARAM_AZIMUTH),
    WF_CK(echo_us_per_cm, WF_CK_U16, WF_LO_1, 1000, WF_EPARAM_DISTANCE),
    WF_CK(safe_D_mm, WF_CK_U16, WF_LO_1, 4000, WF_EPARAM_DISTANCE),
    WF_CK(d_mm, WF_CK_U16, WF_LO_1, 2000, WF_EPARAM_DISTANCE),
    WF_GAIN_CK(kp1_q16),
    WF_GAIN_CK(kd1_q16),
    WF_GAIN_CK(kp2_q16),
    WF_GAIN_CK(kd2_q16),
    WF_SPEED_CK(step1_v1_mrad_s, WF_LO_1),
    WF_SPEED_CK(step2_v1_mrad_s, WF_LO_0),
    WF_SPEED_CK(step2_v2_mrad_s, WF_LO_1),
    WF_SPEED_CK(step3_v1_mrad_s, WF_LO_1),
    WF_SPEED_CK(v2_limit_mrad_s, WF_LO_1),
    WF_CK(wheel_radius_um, WF_CK_U16, WF_LO_1000, 0xFFFF, WF_EPARAM_GEOMETRY),
    WF_CK(half_track_um, WF_CK_U16, WF_LO_1000, 0xFFFF, WF_EPARAM_GEOMETRY)};

/* After the curves: the options beyond the paper and the goal. */
static const uint8_t wf_checks_b[] WF_FLASH = {
    WF_CK(gate_mm, WF_CK_U16, WF_LO_0, 4000, WF_EPARAM_DISTANCE),
    WF_CK(align_fallback_ddeg, WF_CK_U16, WF_LO_0, 1800, WF_EPARAM_DISTANCE),
    WF_CK(front_guard_mm, WF_CK_U16, WF_LO_0, 4000, WF_EPARAM_DISTANCE),
    WF_CK(blind_arc_mm, WF_CK_U16, WF_LO_0, 1000, WF_EPARAM_DISTANCE),
    WF_CK(side_guard_mm, WF_CK_U16, WF_LO_0, 4000, WF_EPARAM_DISTANCE),
    WF_CK(align_spin_mm, WF_CK_U16, WF_LO_0, 4000, WF_EPARAM_DISTANCE),
    WF_CK(back_mm, WF_CK_U16, WF_LO_0, 4000, WF_EPARAM_DISTANCE),
    WF_CK(side_spin_mm, WF_CK_U16, WF_LO_0, 4000, WF_EPARAM_DISTANCE),
    WF_CK(scan_side_mm, WF_CK_U16, WF_LO_0, 4000, WF_EPARAM_DISTANCE),
    WF_CK(blind_v2_mrad_s, WF_CK_U16, WF_LO_0, 10000, WF_EPARAM_SPEED),
    WF_CK(goal, WF_CK_U8, WF_LO_0, WF_POINT_GOAL ? WF_GOAL_LINE : WF_GOAL_AREA, WF_EPARAM_GOAL),
    WF_SPEED_CK(turn_v2_mrad_s, WF_LO_1),
    /* the switches are 0 or 1: a PARAMS frame's other byte values would
     * be taken as "on" without a word */
    WF_CK(lost_leave, WF_CK_U8, WF_LO_0, 1, WF_EPARAM_SWITCH),
    WF_CK(loop_leave, WF_CK_U8, WF_LO_0, 1, WF_EPARAM_SWITCH),
    WF_CK(leave_spin, WF_CK_U8, WF_LO_0, 1, WF_EPARAM_SWITCH)};

/* The pose goals': the point goal checks all four, the line goal the last. */
#define WF_LINE_CHECKS 1u
static const uint8_t wf_checks_pose[] WF_FLASH = {
    WF_CK(tolerance_mm, WF_CK_U16, WF_LO_1, 2000, WF_EPARAM_GOAL),
    WF_CK(target_x_mm, WF_CK_S16, WF_LO_NEG, WF_POINT_MAX_MM, WF_EPARAM_GOAL),
    WF_CK(target_y_mm, WF_CK_S16, WF_LO_NEG, WF_POINT_MAX_MM, WF_EPARAM_GOAL),
    WF_CK(half_tick_q10, WF_CK_U16, WF_LO_1, 0xFFFF, WF_EPARAM_GEOMETRY)};

/* The first field of the table t (n bytes) outside its range: its error
 * code, else WF_OK. 16-bit fields compare in 16 bits, a signed one with
 * its sign bit flipped (the order of int16 as uint16); the gains (32 bits,
 * lower bound 0) in 32. */
static int wf_check_fields(const wf_params_t *p, const uint8_t *t, uint8_t n) {
  const uint8_t *base = (const uint8_t *)p;
  for (; n >= 4u; n = (uint8_t)(n - 4u), t += 4) {
    const uint8_t *f = base + WF_FLASH_BYTE(t);
    uint8_t info = WF_FLASH_BYTE(t + 1), type = info & 3u, lo_code = (info >> 2) & 3u;
    uint16_t hi = (uint16_t)(WF_FLASH_BYTE(t + 2) | (uint16_t)WF_FLASH_BYTE(t + 3) << 8), lo, v;
    if (type == WF_CK_S32) {
      int32_t g = *(const int32_t *)(const void *)f;
      if (g < 0 || g > (int32_t)hi * 256) return info >> 4;
      continue;
    }
    v = type == WF_CK_U8 ? *f : *(const uint16_t *)(const void *)f; /* an int16 as its bits */
    lo = lo_code == WF_LO_0 ? 0u : lo_code == WF_LO_1 ? 1u : lo_code == WF_LO_1000 ? 1000u
                                                                                : (uint16_t)(0u - hi);
    if (type == WF_CK_S16) {
      v ^= 0x8000u;
      lo ^= 0x8000u;
      hi ^= 0x8000u;
    }
    if (v < lo || v > hi) return info >> 4;
  }
  return WF_OK;
}

int wf_params_check(const wf_params_t *p) {
  int e;
  if (!p) return WF_EPARAM_GEOMETRY;
  e = wf_check_fields(p, wf_checks_a, sizeof wf_checks_a);
  if (e != WF_OK) return e;
  if (!wf_curve_check(&p->left) || !wf_curve_check(&p->right)) return WF_EPARAM_CURVE;
  e = wf_check_fields(p, wf_checks_b, sizeof wf_checks_b);
  if (e != WF_OK || p->goal == WF_GOAL_AREA) return e;
  if (p->goal == WF_GOAL_LINE)
    return wf_check_fields(p, wf_checks_pose + sizeof wf_checks_pose - 4u * WF_LINE_CHECKS,
                           4u * WF_LINE_CHECKS);
  return wf_check_fields(p, wf_checks_pose, sizeof wf_checks_pose);
}

/* ------------------------------------------------------------ outputs */

/* The safe output's fields (wf_output_stop; inline at wf_step's start,
 * which every tick runs). */
#if defined(__GNUC__)
__attribute__((always_inline))
#endif
static inline void wf_stop_fields(wf_output_t *out) {
  out->left_pulse_us = WF_STOP_PULSE_US;
  out->right_pulse_us = WF_STOP_PULSE_US;
  out->step = WF_STEP_STOPPED;
  out->events = 0;
  out->e_k_mm = 0;
  out->v1_mrad_s = 0;
  out->v2_mrad_s = 0;
}

void wf_output_stop(wf_output_t *out) {
  if (!out) return;
  wf_stop_fields(out);
}

/* x saturated to int16 (the high word is the sign extension of the low
 * one <=> x + 32768 fits 16 bits). */
static int16_t wf_sat16(int32_t x) {
  if ((uint16_t)((uint32_t)(x + 32768) >> 16) == 0u) return (int16_t)x;
  return x < 0 ? (int16_t)-32768 : (int16_t)32767;
}

/* The slope of a curve segment for wf_seg_quot: floor(dp * 2^16 / den)
 * when dp < den <= WF_SLOPE_DEN_MAX, else 0 (divide). */
#define WF_SLOPE_DEN_MAX 21845u /* a < 2^15 and 2 den fit 16 bits */
static uint16_t wf_seg_slope(uint16_t den, uint16_t dp) {
  if (dp >= den || den > WF_SLOPE_DEN_MAX) return 0;
  return (uint16_t)wf_udiv((uint32_t)dp << 16, den); /* < 2^16: dp < den */
}

/* floor((a dp + den / 2) / den), the curve segment's rounded offset, for
 * a < den (the plain division it replaces). With the segment's slope
 * S = floor(dp 2^16 / den) (nonzero: dp < den <= WF_SLOPE_DEN_MAX) no
 * division runs: x = a dp / den exceeds a S / 2^16 by less than
 * a / 2^16 < 1/2, so the estimate floor(a S / 2^16) is above x - 3/2 and
 * the quotient at most x + 1/2: at most 1 below it. The remainder
 * a dp + den/2 - estimate den is then below 2 den < 65536, exact in
 * 16-bit arithmetic (mod 2^16), and one subtraction finishes it. S = 0
 * (no slope: a wide segment, a steep one, dp = 0, a right curve that does
 * not mirror the left, or a state not made by wf_init) divides. */
static uint16_t wf_seg_quot(uint16_t a, uint16_t den, uint16_t dp, uint16_t slope) {
  uint16_t q, rem;
  uint32_t n;
  if (slope) { /* one correction, no loop: a slope of other params ends too */
    q = (uint16_t)(wf_mul16(a, slope) >> 16);
    rem = (uint16_t)((uint16_t)((unsigned)a * dp) + (uint16_t)(den >> 1) -
                     (uint16_t)((unsigned)q * den));
    return rem >= den ? (uint16_t)(q + 1u) : q;
  }
  n = wf_mul16(a, dp) + (den >> 1);
  return (uint16_t)wf_udiv(n, den);
}

/* Every segment's slope of the servo curves (0 beyond the knots), one
 * table for both: when the right curve c has the left curve l's speeds
 * and pulse steps (up or down: the default calibration is one curve
 * mirrored at 1500 us), their slopes are the same; else the table stays
 * 0 (wf_init cleared it) and both curves divide. Checked pulses
 * (500..2500): the steps are exact mod 2^16. */
static void wf_curve_slopes(const wf_curve_t *l, const wf_curve_t *c, uint16_t *slope) {
  uint8_t i;
  if (l->n != c->n || l->wheel_mrad_s[0] != c->wheel_mrad_s[0]) return;
  for (i = 1; i < l->n; ++i) {
    uint16_t d = (uint16_t)(l->pulse_us[i] - l->pulse_us[i - 1]);
    uint16_t dr = (uint16_t)(c->pulse_us[i] - c->pulse_us[i - 1]);
    if (l->wheel_mrad_s[i] != c->wheel_mrad_s[i] || (dr != d && dr != (uint16_t)-d)) return;
  }
  for (i = 1; i < l->n; ++i) {
    uint16_t d = (uint16_t)(l->pulse_us[i] - l->pulse_us[i - 1]);
    slope[i - 1] =
        wf_seg_slope((uint16_t)((uint16_t)l->wheel_mrad_s[i] - (uint16_t)l->wheel_mrad_s[i - 1]),
                     d < 0x8000u ? d : (uint16_t)-d);
  }
}

/* Inverse servo curve: wheel speed (mrad/s) -> pulse (us), linear between
 * knots, clamped at the ends (the servo's saturation). slope: the
 * segments' slopes (wf_curve_slopes; 0: divide). w: the speed
 * saturated to int16 (wf_sat16; the end knots are int16, so the
 * saturation changes no pulse). Not inlined: a repeated speed
 * (wf_memo_pulse) then saves none of its registers. */
WF_NOINLINE static uint16_t wf_curve_pulse(const wf_curve_t *c, const uint16_t *slope, int16_t w) {
  const int16_t *k = c->wheel_mrad_s, *kk;
  const uint16_t *pp;
  uint8_t hi = (uint8_t)(c->n - 1u), mid;
  uint16_t p0, p1, a, den, dp, q;
  if (w <= k[0]) return c->pulse_us[0];
  if (w >= k[hi]) return c->pulse_us[hi];
  /* k[0] < w < k[hi]: the knot pair around w, kk[-1] <= w < kk[0] (the
   * speeds ascend): a walk from the first or the middle knot, which ends
   * at k[hi] at the latest */
  kk = k + 1;
  mid = (uint8_t)(hi >> 1);
  if (w >= k[mid]) kk += mid;
  while (w >= *kk) ++kk;
  pp = c->pulse_us + (kk - k);
  p0 = pp[-1];
  p1 = pp[0];
  /* p0 + (w - w0) * (p1 - p0) / (w1 - w0), rounded: 0 <= w - w0 < w1 - w0
   * <= 65535, |p1 - p0| <= 2000; the sign of the product is that of
   * p1 - p0 (a zero product rounds to 0 either way). The quotient is at
   * most |p1 - p0|: below 256 (the usual calibration) 8 division steps. */
  a = (uint16_t)((uint16_t)w - (uint16_t)kk[-1]);
  den = (uint16_t)((uint16_t)kk[0] - (uint16_t)kk[-1]);
  dp = (uint16_t)(p1 >= p0 ? p1 - p0 : p0 - p1);
  q = wf_seg_quot(a, den, dp, slope[kk - k - 1]);
  return (uint16_t)(p1 >= p0 ? p0 + q : p0 - q);
}

/* round(2 b |v2| / r) = floor((2 b |v2| + r / 2) / r) for |v2| <= 10000
 * (2 |v2| fits 16 bits):
 * the estimate |v2| k2br / 4096 is at most 4 below the quotient (k2br is
 * floored, the rounding adds < 1), so a few subtractions finish it. */
static uint32_t wf_wheel_term(const wf_state_t *s, const wf_params_t *p, uint16_t av2) {
  uint32_t n = wf_mul16(p->half_track_um, (uint16_t)(av2 << 1)) + (p->wheel_radius_um >> 1);
  uint16_t r = p->wheel_radius_um, q;
  uint32_t rem, n2;
  if (s->k2br_q12 == 0u) return wf_udiv(n, r);
  n2 = wf_mul16(av2, s->k2br_q12);
  q = WF_BITS(n2, 12);
  rem = n - wf_mul16(q, r);
  while (rem >= r) {
    rem -= r;
    ++q;
  }
  return q;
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
/* wf_curve_pulse of curve side (0 left, 1 right), or its last result for
 * the same speed (a wheel often keeps its speed from tick to tick: Step
 * 3's outer wheel, the turns). A pulse is never 0 (wf_params_check), so 0
 * is "none" (wf_init clears it); the memo holds for the curves of wf_init. */
static uint16_t wf_memo_pulse(wf_state_t *s, const wf_curve_t *c, uint8_t side, int16_t w) {
  if (s->memo_w[side] == w && s->memo_pulse[side]) return s->memo_pulse[side];
  s->memo_w[side] = w;
  return s->memo_pulse[side] = wf_curve_pulse(c, s->slope_q16, w);
}

static void wf_drive(wf_state_t *s, const wf_params_t *p, int32_t v1, int32_t v2,
                     uint8_t step, wf_output_t *out) {
  int32_t other, left, right;
  /* inline: a call passes three int32; one unsigned compare each when
   * already within +-10000 (the usual case) */
  if ((uint32_t)v1 + 10000u > 20000u) v1 = v1 < 0 ? -10000 : 10000;
  if ((uint32_t)v2 + 10000u > 20000u) v2 = v2 < 0 ? -10000 : 10000;
  other = (int32_t)wf_wheel_term(s, p, (uint16_t)(v2 < 0 ? -v2 : v2));
  if (step & WF_CENTRE) other = (int32_t)((uint32_t)other >> 1);
  if (v2 < 0) other = -other;
  left = right = v1; /* wheel speeds (mrad/s, forward positive) */
  if (step & WF_CENTRE) {
    left -= other;
    right += other;
  } else if (p->wall_side == WF_SIDE_RIGHT) {
    right += other;
  } else {
    left -= other;
  }
  out->left_pulse_us = wf_memo_pulse(s, &p->left, 0, wf_sat16(left));
  out->right_pulse_us = wf_memo_pulse(s, &p->right, 1, wf_sat16(right));
  out->step = (uint8_t)(step & ~WF_CENTRE);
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

/* wf_range_mm by division (small sonar scales; not inlined, so the usual
 * path saves no registers for it). */
WF_NOINLINE static uint16_t wf_range_mm_div(uint16_t echo, uint16_t c) {
  uint32_t n = ((uint32_t)echo << 3) + ((uint32_t)echo << 1) + (uint32_t)(c >> 1);
  n = wf_udiv(n, c);
  return (uint16_t)(n > WF_FAR_MM ? WF_FAR_MM : n);
}

/* Range in mm of sonar reading `echo` (valid, checked), or WF_NONE16:
 * floor((10 echo + c/2) / c), clamped to WF_FAR_MM. The estimate
 * echo * floor(655360 / c) / 65536 is at most 2 below the quotient (the
 * reciprocal is floored, echo < 65536, the rounding adds < 1); a few
 * subtractions finish it. */
static uint16_t wf_range_mm(const wf_state_t *s, const wf_params_t *p, uint16_t echo) {
  uint16_t c = p->echo_us_per_cm, q, rem;
  if (echo == WF_NO_ECHO) return WF_NONE16;
  if (s->mm_recip == 0u) return wf_range_mm_div(echo, c); /* c < 11: not the paper's */
  /* the remainder 10 echo + c/2 - q c is below 3 c < 65536: exact in
   * 16-bit arithmetic (mod 2^16) */
  rem = (uint16_t)((uint16_t)(echo * 10u) + (uint16_t)(c >> 1));
  q = (uint16_t)(wf_mul16(echo, s->mm_recip) >> 16);
  rem = (uint16_t)(rem - (uint16_t)(q * (unsigned)c));
  while (rem >= c) {
    rem = (uint16_t)(rem - c);
    ++q;
  }
  return q > WF_FAR_MM ? (uint16_t)WF_FAR_MM : q;
}

/* A side reading as Steps 2-3 use it: gated (beyond gate_mm: no echo). */
static uint16_t wf_side_mm(const wf_state_t *s, const wf_params_t *p, uint16_t echo) {
  if (echo != WF_NO_ECHO && echo > s->echo_gate_us) return WF_NONE16;
  return wf_range_mm(s, p, echo);
}

/* One reading: none, or 1..WF_ECHO_MAX_US (<=> e - 1 < WF_ECHO_MAX_US);
 * "none" first, the one compare of the silent beams (most of a tick's). */
#define WF_ECHO_OK(e) ((e) == WF_NO_ECHO || (uint16_t)((e) - 1u) < WF_ECHO_MAX_US)
typedef char wf_six_sonars[WF_SONAR_COUNT == 6 ? 1 : -1];
static int wf_input_valid(const wf_input_t *in) {
  const uint16_t *e = in->echo_us;
  /* unrolled: no loop count on every tick */
  return in->azimuth_ddeg < 3600u && WF_ECHO_OK(e[0]) && WF_ECHO_OK(e[1]) && WF_ECHO_OK(e[2]) &&
         WF_ECHO_OK(e[3]) && WF_ECHO_OK(e[4]) && WF_ECHO_OK(e[5]);
}

/* Eq. 6: U1 and U2 both closer than safe_D: range < safe_D <=>
 * 10 echo + c/2 < safe_D c <=> echo < echo_safe_us (wf_init). */
/* Front guard: U1 or U2 closer than front_guard_mm (echo < echo_guard_us;
 * WF_NO_ECHO is never below it, echo_guard_us is 0 when off). */
static int wf_front_close(const wf_state_t *s, const wf_input_t *in) {
  return in->echo_us[WF_U1] < s->echo_guard_us || in->echo_us[WF_U2] < s->echo_guard_us;
}

/* Eq. 6 (U1 and U2 closer than safe_D), or one of them closer than the
 * front guard: an edge met off the axis, that only one forward beam hears.
 * With the guard on, one closer than safe_D while the other is silent is a
 * hit too (a vertex or an edge that only one beam hears: without it the
 * robot goes on to the guard's distance). On the larger (hi) and the
 * smaller (lo) echo; "no echo" is the largest value. 0: no hit; a hit:
 * nonzero, with WF_G_SPIN set when the nearer echo is within
 * align_spin_mm (wf_hit passes it on to Step 2). */
WF_NOINLINE static uint8_t wf_obstacle_ahead(const wf_state_t *s, const wf_input_t *in) {
  uint16_t a = in->echo_us[WF_U1], b = in->echo_us[WF_U2];
  uint16_t hi = a > b ? a : b, lo = a > b ? b : a;
  if (hi == WF_NO_ECHO && s->echo_guard_us) hi = lo;
  if (!(hi < s->echo_safe_us || lo < s->echo_guard_us)) return 0;
  return lo < s->echo_spin_us ? (uint8_t)(WF_HIT_SPIN | 1u) : 1u;
}

/* An echo closer than mm (mm 0: off): echo < wf_echo_for(mm, c) <=>
 * 10 echo + c/2 < mm c, two products instead of a division (no state for
 * a derived threshold: the RAM is short), and none for "no echo", the
 * usual reading of a side sonar. */
static int wf_echo_within(uint16_t echo, uint16_t mm, const wf_params_t *p) {
  if (echo == WF_NO_ECHO || !mm) return 0;
  return wf_mul16(echo, 10u) + (p->echo_us_per_cm >> 1) < wf_mul16(mm, p->echo_us_per_cm);
}

/* Side guard: the front side sonar on the wall side (other = 0) or on the
 * other side (other = 1) closer than side_guard_mm (echo_side_us is 0 when
 * off, and WF_NO_ECHO is never below it). */
/* wf_side_close picks U3/U4 by wall_side */
typedef char wf_side_index_fit[WF_SIDE_RIGHT == 0 && WF_SIDE_LEFT == 1 && WF_U4 == WF_U3 + 1 ? 1 : -1];
static int wf_side_close(const wf_state_t *s, const wf_params_t *p, const wf_input_t *in,
                         uint8_t other) {
  return in->echo_us[WF_U3 + (uint8_t)(p->wall_side ^ other)] < s->echo_side_us;
}

/* ------------------------------------------------------------ steps */

/* Internal flag bits of wf_state_t.flags2. */
#define WF_G_ENC 0x01u      /* enc_l/enc_r hold the last encoder counts */
#define WF_G_SIDE 0x02u     /* Step 3 (point): the robot has left the H-T line */
#define WF_G_SIDE_POS 0x04u /* ... to the side where (P-H) x (T-H) > 0 */
#define WF_G_SCAN_R 0x08u   /* Steps 1/4: the scan swings to the right */
#define WF_G_BLIND_HOLD 0x10u /* Step 3: the front guard fired while both
                                 side sonars were silent */
#define WF_G_SPIN WF_HIT_SPIN /* Step 2: the hit was within align_spin_mm */
#define WF_G_LINE 0x40u     /* Step 3 (pose goals): wf_line_met on the pose
                               wf_step_update left (read by the next tick) */
#define WF_G_ARRIVE 0x80u   /* point goal: that pose is within tolerance */

static void wf_enter(wf_state_t *s, uint8_t step) {
  s->step = step;
  s->ticks_in_step = 0;
  s->turned_ddeg = 0;
  s->rise_count = 0;
  s->prev_side_mm = WF_NONE16;
  s->side_min_mm = WF_NONE16;
  s->e_prev_mm = 0;
  s->lost_ticks = 0;
  s->guard_left_ddeg = 0;
  s->loop_ddeg = 0;
  s->flags = (uint8_t)(s->flags & ~(WF_F_E_PREV | WF_F_DRIVE));
  s->flags2 = (uint8_t)(s->flags2 & ~(WF_G_SIDE | WF_G_SIDE_POS | WF_G_BLIND_HOLD | WF_G_SPIN));
}

/* The smallest echo whose range (floor((10 echo + c/2) / c)) is >= mm:
 * range < mm <=> 10 echo + c/2 < mm c <=> echo < ceil((mm c - c/2) / 10).
 * Saturated to 16 bits (then every valid echo is below it). */
WF_NOINLINE
static uint16_t wf_echo_for(uint32_t mm, uint16_t c) {
  uint32_t n = mm * c - (c >> 1) + 9u;
  /* n / 10 > 0xFFFF <=> n >= 655360; below it the quotient fits 16 bits,
   * wf_udiv's short path (the firmware runs wf_init at boot) */
  return n >= 655360UL ? 0xFFFFu : (uint16_t)wf_udiv(n, 10u);
}

/* What wf_step reads instead of dividing by a parameter (valid p). */
static void wf_derive(wf_state_t *s, const wf_params_t *p) {
  uint16_t c = p->echo_us_per_cm;
  uint32_t k;
  s->echo_safe_us = wf_echo_for(p->safe_D_mm, c);
  /* range <= gate <=> range < gate + 1 */
  s->echo_gate_us = p->gate_mm ? (uint16_t)(wf_echo_for(p->gate_mm + 1u, c) - 1u) : 0xFFFFu;
  s->echo_guard_us = p->front_guard_mm ? wf_echo_for(p->front_guard_mm, c) : 0u;
  s->echo_side_us = p->side_guard_mm ? wf_echo_for(p->side_guard_mm, c) : 0u;
  s->echo_spin_us = p->align_spin_mm ? wf_echo_for(p->align_spin_mm, c) : 0u;
  s->mm_recip = c >= 11u ? (uint16_t)wf_udiv(655360UL, c) : 0u; /* < 2^16 */
  s->leave_az_ddeg =
      wf_angle_add(p->target_az_ddeg, p->wall_side == WF_SIDE_RIGHT ? 900 : -900);
  /* the pose goals' target: the point, or the line goal's point far along
   * target_az (Q14 components times WF_LINE_FAR_MM / 2^14) */
  if (WF_IS_POINT(p)) {
    s->target_x_mm = p->target_x_mm;
    s->target_y_mm = p->target_y_mm;
  } else if (WF_HAS_POSE(p)) {
    wf_en_t en = wf_sincos(p->target_az_ddeg);
    s->target_x_mm = (int16_t)(((int32_t)en.e * WF_LINE_FAR_MM) / 16384);
    s->target_y_mm = (int16_t)(((int32_t)en.n * WF_LINE_FAR_MM) / 16384);
  }
  k = wf_udiv((uint32_t)p->half_track_um << 13, p->wheel_radius_um); /* 4096 * 2b / r */
  s->k2br_q12 = k < 26000u ? (uint16_t)k : 0u; /* then the quotient < 2^16 */
  s->arc_num = wf_mul16((uint16_t)p->step3_v1_mrad_s, p->wheel_radius_um) >> 4;
  wf_curve_slopes(&p->left, &p->right, s->slope_q16);
}

static void wf_view(wf_state_t *s, const wf_params_t *p);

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
  if (WF_HAS_POSE(p)) wf_view(s, p); /* the first decision's, from the start */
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
 * difference changed sign between two ticks through 0 (not through 180).
 * daz: wf_step's az - prev_az (wf_angle_diff). The previous difference
 * prev_az - goal is now - daz wrapped once into (-1800, 1800]: both
 * wf_angle_diff results lie there and agree with the true differences
 * mod 3600, so it equals wf_angle_diff(prev_az, goal) without a call. */
static int wf_heading_reached(const wf_state_t *s, const wf_params_t *p, uint16_t az,
                              int16_t daz, uint16_t goal) {
  int16_t now, prev;
  if (goal < 3600u) { /* wf_angle_diff's 16-bit path inline (az is valid) */
    now = (int16_t)((int16_t)az - (int16_t)goal);
    if (now > 1800) now = (int16_t)(now - 3600);
    if (now <= -1800) now = (int16_t)(now + 3600);
  } else {
    now = wf_angle_diff(az, goal);
  }
  if ((uint16_t)(now < 0 ? -now : now) <= p->leave_window_ddeg) return 1;
  if (!(s->flags & WF_F_PREV_AZ) || s->ticks_in_step == 0) return 0;
  prev = (int16_t)(now - daz); /* (-3600, 3600) */
  if (prev > 1800) prev = (int16_t)(prev - 3600);
  if (prev <= -1800) prev = (int16_t)(prev + 3600);
  if ((prev < 0 && now > 0) || (prev > 0 && now < 0))
    return (prev < 0 ? -prev : prev) + (now < 0 ? -now : now) < 1800;
  return 0;
}

/* ------------------------------------------------------------ point goal */

/* x / 1024 truncated toward zero (no implementation-defined shift of a
 * negative number), clamped to +-WF_POINT_MAX_MM. Below the clamp |x| <
 * 2^24, so |x| >> 10 is bytes 1-2 of |x| shifted by 2 (WF_BITS would shift
 * the empty top byte too). */
#if (WF_POINT_MAX_MM + 1L) * 1024L > 0x1000000L
#error "wf_q10_mm assumes (WF_POINT_MAX_MM + 1) << 10 <= 2^24"
#endif
WF_NOINLINE
static int16_t wf_q10_mm(int32_t x) {
  uint32_t u = x >= 0 ? (uint32_t)x : 0u - (uint32_t)x;
  uint16_t m = u >= ((uint32_t)WF_POINT_MAX_MM + 1u) << 10 ? (uint16_t)WF_POINT_MAX_MM
                                                           : (uint16_t)((uint16_t)(u >> 8) >> 2);
  return x >= 0 ? (int16_t)m : (int16_t)-(int16_t)m;
}

/* acc + ds * ((h * c + 8192) >> 14) (an arithmetic shift), ds = +-ads
 * (neg: ds < 0), 1 <= ads < 2^14, |c| <= 16384,
 * wrapping as int32 addition does on every target: on the magnitudes with
 * 16x16-bit products; a negative h c rounds as (8192 - |h c|) >> 14 =
 * -((|h c| + 8191) >> 14). A tick's travel is a few half ticks: then
 * ads * step by additions (a product costs more). */
WF_INLINE static int32_t wf_pose_add(int32_t acc, uint16_t ads, uint8_t neg, uint16_t h, int16_t c) {
  uint8_t cneg = c < 0;
  uint32_t x = wf_mul16(h, (uint16_t)(cneg ? -c : c)) + (cneg ? 8191u : 8192u);
  uint16_t step = WF_BITS(x, 14);
  uint32_t d = step;
  if (ads > 3u)
    d = wf_mul16(ads, step);
  else if (ads > 1u)
    d += ads > 2u ? (uint32_t)step + step : step;
  if (cneg != neg) return (int32_t)((uint32_t)acc - d);
  return (int32_t)((uint32_t)acc + d);
}

/* Dead reckoning (the paper's further work): the travel of the axle centre
 * since the last tick is the mean of the two wheels' encoder increments
 * (ds half ticks), along the compass heading halfway between the last and
 * this tick's azimuth. x += ds * round(half_tick * sin); y with cos. The
 * counts wrap at 16 bits (a tick's increment must stay within +-32767).
 * ds = dl + dr clamped to +-16383; increments within +-8191 need no clamp
 * and add in 16 bits. */
static void wf_pose_update(wf_state_t *s, const wf_params_t *p, const wf_input_t *in,
                           int16_t daz) {
  int16_t l = (int16_t)(uint16_t)in->left_ticks, r = (int16_t)(uint16_t)in->right_ticks;
  int16_t dl, dr, ds;
  uint16_t ads, az;
  wf_en_t en;
  uint8_t neg, i;
  if (!(s->flags2 & WF_G_ENC)) {
    s->enc_l = l;
    s->enc_r = r;
    s->flags2 |= WF_G_ENC;
    return;
  }
  dl = (int16_t)(uint16_t)((uint16_t)l - (uint16_t)s->enc_l);
  dr = (int16_t)(uint16_t)((uint16_t)r - (uint16_t)s->enc_r);
  s->enc_l = l;
  s->enc_r = r;
  if ((uint16_t)((uint16_t)dl + 8191u) <= 16382u && (uint16_t)((uint16_t)dr + 8191u) <= 16382u)
    ds = (int16_t)(dl + dr);
  else
    ds = (int16_t)wf_clamp32((int32_t)dl + dr, -16383, 16383);
  if (ds == 0) return;
  neg = ds < 0;
  ads = (uint16_t)(neg ? -ds : ds);
  /* the azimuth is valid (0..3599) and |daz / 2| <= 900: one wrap at most */
  az = (uint16_t)(in->azimuth_ddeg - (uint16_t)(daz / 2));
  if (az >= 3600u) az = (uint16_t)(az + (daz > 0 ? 3600u : (uint16_t)-3600));
  en = wf_sincos(az);
  for (i = 0; i < 2u; ++i) { /* east: sin az; north: cos az */
    int32_t *acc = i ? &s->y_q10 : &s->x_q10;
    *acc = wf_pose_add(*acc, ads, neg, p->half_tick_q10, i ? en.n : en.e);
  }
}

/* The pose goals' position of one tick (wf_step_update, after the pose
 * update): the estimated position (mm) and the target minus it. */
typedef struct {
  int16_t x_mm, y_mm;
  int16_t dx, dy; /* |.| < 2 WF_POINT_MAX_MM */
} wf_pos_t;

static void wf_to_target(const wf_state_t *s, wf_pos_t *g) {
  g->x_mm = wf_q10_mm(s->x_q10);
  g->y_mm = wf_q10_mm(s->y_q10);
  g->dx = (int16_t)(s->target_x_mm - g->x_mm);
  g->dy = (int16_t)(s->target_y_mm - g->y_mm);
}

/* |dx| and |dy| both at most m: otherwise dx^2 + dy^2 > m^2, so a
 * comparison of the squared distance with m^2 needs no products. */
static int wf_goal_within(const wf_pos_t *g, uint16_t m) {
  return (uint16_t)(g->dx < 0 ? -g->dx : g->dx) <= m &&
         (uint16_t)(g->dy < 0 ? -g->dy : g->dy) <= m;
}

/* |T - P|^2 (< 2^31), for the rules that compare it: the arrival and the
 * approach's ramp (after wf_goal_within), H and the line's "closer" test.
 * Not inlined: the calls are smaller than copies. */
WF_NOINLINE static uint32_t wf_goal_d2(const wf_pos_t *g) {
  uint16_t ax = (uint16_t)(g->dx < 0 ? -g->dx : g->dx);
  uint16_t ay = (uint16_t)(g->dy < 0 ? -g->dy : g->dy);
  return wf_mul16(ax, ax) + wf_mul16(ay, ay);
}

/* What the decision reads of the target (g: the state's view, prepared by
 * wf_view for this tick's decision). */
typedef wf_state_t wf_goal_t;
static uint16_t wf_goal_bearing(const wf_goal_t *g) { return g->goal_bearing_ddeg; }

/* The compass heading hold (Step 1, Step 4's drive on, the approach):
 * v2 = -round(7 err / 8) (WF_HOLD_GAIN_NUM / WF_HOLD_GAIN_DEN, halves away
 * from zero) (err: goal - heading, ddeg, > 0 when the goal is
 * clockwise of the heading -> a right turn, v2 < 0), within
 * +-step2_v2; 0 within +-deadband. |err| <= 1800: 7 err fits 16 bits. */
#if WF_HOLD_GAIN_DEN != 8 || WF_HOLD_GAIN_NUM > 18
#error "wf_hold_v2 assumes WF_HOLD_GAIN_DEN == 8 and 1800 WF_HOLD_GAIN_NUM < 2^15"
#endif
static int16_t wf_hold_v2(const wf_params_t *p, int16_t err, int16_t deadband) {
  int16_t v = p->step2_v2_mrad_s, n, r;
  if (err <= deadband && err >= -deadband) return 0;
  n = (int16_t)(err * WF_HOLD_GAIN_NUM);
  r = n >= 0 ? (int16_t)((uint16_t)(n + 4) >> 3) : (int16_t)-(int16_t)((uint16_t)(4 - n) >> 3);
  /* -r clamped to [-v, v] in wf_clamp32's order (a negative v, set by hand
   * after wf_init, gives -v); -v = 32768 saturates to 32767, the same
   * after wf_drive's clamp to +-10000 */
  if (r > v) return v == -32768 ? (int16_t)32767 : (int16_t)-v;
  if (-r > v) return v;
  return (int16_t)-r;
}

/* The scan of Steps 1 and 4's drive on: v2 = +-step2_v2, reversed when
 * the heading is scan_ddeg past the goal heading (err as wf_hold_v2's);
 * the heading hold's v2 (with that deadband) while U1 or U2 hears
 * something within the gate. */
WF_NOINLINE
static int16_t wf_scan_v2(wf_state_t *s, const wf_params_t *p, const wf_input_t *in,
                          int16_t err, int16_t deadband) {
  int16_t a = (int16_t)p->scan_ddeg, v = p->step2_v2_mrad_s;
  uint8_t f = s->flags2;
  /* a face close beside on the side away from the wall side: swing away
   * from it (Step 2 turns toward that side, so it cannot be a hit) */
  if (wf_side_close(s, p, in, 1)) {
    f = p->wall_side == WF_SIDE_RIGHT ? (uint8_t)(f | WF_G_SCAN_R) : (uint8_t)(f & ~WF_G_SCAN_R);
  } else if (wf_echo_within(in->echo_us[WF_U3 + p->wall_side], p->scan_side_mm, p)) {
    /* a face within scan_side_mm on the wall side, not yet a hit (the
     * side guard's is nearer): swing away from it, since a swing toward
     * it turns that sonar's beam off the face and the body onto it */
    f = p->wall_side == WF_SIDE_RIGHT ? (uint8_t)(f & ~WF_G_SCAN_R) : (uint8_t)(f | WF_G_SCAN_R);
  } else {
    /* something ahead within the gate: hold the heading, so that Eq. 6
     * meets it square (and Step 2 starts as the paper's does) */
    if (in->echo_us[WF_U1] < s->echo_gate_us || in->echo_us[WF_U2] < s->echo_gate_us)
      return wf_hold_v2(p, err, deadband);
    if (err >= a) f |= WF_G_SCAN_R;
    if (err <= -a) f = (uint8_t)(f & ~WF_G_SCAN_R);
  }
  s->flags2 = f;
  return (f & WF_G_SCAN_R) ? (int16_t)-v : v;
}

/* The potential-field approach (Ge & Cui's attractive potential
 * U = k |T - P|^2 / 2, its force k (T - P) pointing at the target): steer
 * toward the force's direction with the heading-hold law, and drive at a
 * speed that falls with U inside WF_PF_RAMP_MM of the target, from step1_v1
 * down to step2_v1 (the paper's slow speed). More than WF_PF_PIVOT_DDEG off
 * the bearing: turn on the spot at turn_v2 first (no orbiting a point closer
 * than the turning radius). Obstacles are the Steps 2-3's business (their
 * repulsion is the wall following). */
static void wf_approach(wf_state_t *s, const wf_params_t *p, const wf_input_t *in,
                        const wf_goal_t *g, uint8_t step, wf_output_t *out) {
  int16_t err = wf_angle_diff(wf_goal_bearing(g), in->azimuth_ddeg), v2;
  int32_t u = p->step1_v1_mrad_s, lo = p->step2_v1_mrad_s;
  uint16_t near = g->goal_near_q2; /* |T - P|^2 / 4 inside the ramp */
  if (err > WF_PF_PIVOT_DDEG || err < -WF_PF_PIVOT_DDEG) {
    wf_drive(s, p, 0, err > 0 ? -(int32_t)p->turn_v2_mrad_s : p->turn_v2_mrad_s,
             (uint8_t)(step | WF_CENTRE), out);
    return;
  }
  if (near == WF_NONE16 && p->scan_ddeg) {
    v2 = wf_scan_v2(s, p, in, err, -1); /* none near the point; no deadband */
  } else {
    v2 = wf_hold_v2(p, err, -1);
    if (near != WF_NONE16 && u > lo) {
      uint32_t x = wf_mul16((uint16_t)(u - lo), near);
      u = lo + (int32_t)WF_BITS(x, 14);
    }
  }
  wf_drive(s, p, u, v2, (uint8_t)(step | WF_CENTRE), out);
}

/* A hit (Eq. 6): count it, have wf_step_update remember H and |T - H|^2
 * (pose goals: the pose through this tick, which Step 3 first reads two
 * ticks later), and whether the nearer forward echo was within
 * align_spin_mm (ahead, from wf_obstacle_ahead: Step 2 then turns on the
 * spot). 0 when max_hits is exceeded (then out is the safe stop). */
static int wf_hit(wf_state_t *s, const wf_params_t *p, uint8_t ahead, wf_output_t *out) {
  if (s->hits < 255u) ++s->hits;
  if (p->max_hits && s->hits > p->max_hits) { /* bounded: safe stop */
    wf_enter(s, WF_STEP_STOPPED);
    wf_output_stop(out);
    out->events |= WF_EVENT_LIMIT;
    return 0;
  }
  if (WF_HAS_POSE(p)) s->flags |= WF_F_HIT_H;
  wf_enter(s, WF_STEP_ALIGN);
  s->flags2 = (uint8_t)(s->flags2 | (ahead & WF_G_SPIN));
  out->events |= WF_EVENT_HIT;
  wf_stop_in_step(WF_STEP_ALIGN, out); /* Eq. 6: MR => Stop */
  return 1;
}

/* Point goal, Step 3: leave where the H-T line is met again closer to T
 * than H was (Bug2's rule; H, L, T collinear as in the paper's Fig. 8).
 * The side of the line is the sign of (P - H) x (T - H); the line is met
 * when that sign flips (or is 0) after the robot has been off it, and
 * "closer" is |T - P|^2 < |T - H|^2 (1 - 1/16). */
static int wf_line_met(wf_state_t *s, const wf_params_t *p, const wf_pos_t *g) {
  /* all within +-WF_POINT_MAX_MM: the differences fit 16 bits */
  int16_t px = (int16_t)(g->x_mm - s->hit_x_mm);
  int16_t py = (int16_t)(g->y_mm - s->hit_y_mm);
  int16_t tx = (int16_t)(s->target_x_mm - s->hit_x_mm), ty = (int16_t)(s->target_y_mm - s->hit_y_mm);
  int32_t a = (int32_t)px * ty, b = (int32_t)py * tx; /* (P-H) x (T-H) = a - b */
  if (!(s->flags2 & WF_G_SIDE)) {
    if (a != b) s->flags2 = (uint8_t)(s->flags2 | WF_G_SIDE | (a > b ? WF_G_SIDE_POS : 0u));
    return 0;
  }
  if ((s->flags2 & WF_G_SIDE_POS) ? a > b : a < b) return 0;
  /* the line goal's T is WF_LINE_FAR_MM away: 1/64 of |T - H|^2 is about
   * 0.1 m closer there (the point goal's 1/16: 3 % of the way) */
  return wf_goal_d2(g) < s->hit_d2 - (WF_IS_POINT(p) ? s->hit_d2 >> 4 : s->hit_d2 >> 6);
}

/* Straight drive toward target_az with the compass heading hold (Step 1 and
 * Step 4's drive on), area goal. */
static void wf_drive_to_target(wf_state_t *s, const wf_params_t *p,
                               const wf_input_t *in, uint8_t step, wf_output_t *out) {
  int16_t err = wf_angle_diff(p->target_az_ddeg, in->azimuth_ddeg);
  int16_t v2 = p->scan_ddeg ? wf_scan_v2(s, p, in, err, WF_HOLD_DEADBAND_DDEG)
                            : wf_hold_v2(p, err, WF_HOLD_DEADBAND_DDEG);
  wf_drive(s, p, p->step1_v1_mrad_s, v2, step, out);
}

/* Step 1 and Step 4's drive on: an obstacle ahead is a hit (Eq. 6), and
 * so is one close beside on the wall side (side guard: a face met at a
 * shallow angle converges on the body's side unheard by U1/U2; Step 2 then
 * turns away from it and follows it), else toward the target. */
static void wf_go(wf_state_t *s, const wf_params_t *p, const wf_input_t *in,
                  const wf_goal_t *g, uint8_t step, wf_output_t *out) {
  uint8_t ahead = wf_obstacle_ahead(s, in);
  if (ahead || wf_side_close(s, p, in, 0)) {
    wf_hit(s, p, ahead, out);
  } else if (WF_IS_POINT(p)) {
    wf_approach(s, p, in, g, step, out);
  } else {
    wf_drive_to_target(s, p, in, step, out);
  }
}

/* A turn on the spot at turn_v2 away from the obstacle, or straight back
 * at step2_v1 while U1 or U2 is closer than back_mm (on the nearer echo,
 * the threshold as wf_init's; only on a turn's ticks, so not kept). */
static void wf_spin(wf_state_t *s, const wf_params_t *p, const wf_input_t *in,
                    uint8_t step, wf_output_t *out) {
  uint16_t a = in->echo_us[WF_U1], b = in->echo_us[WF_U2];
  int16_t v1 = 0, v2 = p->turn_v2_mrad_s; /* 1..10000 (checked) */
  if (p->wall_side != WF_SIDE_RIGHT) v2 = (int16_t)-v2;
  if (p->back_mm && (a < b ? a : b) < wf_echo_for(p->back_mm, p->echo_us_per_cm)) {
    v1 = (int16_t)-p->step2_v1_mrad_s; /* 0..10000 (checked) */
    v2 = 0;
  }
  wf_drive(s, p, v1, v2, (uint8_t)(step | WF_CENTRE), out);
}

/* Steps 2 and 4's turn: nonzero once the front side sonar on the other
 * side (U4; U3 with the obstacle on the left) has been closer than
 * side_spin_mm in this turn (a latch in flags: that face leaves the beam
 * past its specular limit while the turn still heads for it). */
static uint8_t wf_turn_spin(wf_state_t *s, const wf_params_t *p, const wf_input_t *in) {
  uint16_t other = in->echo_us[WF_U3 + (uint8_t)(p->wall_side ^ 1u)];
  if (!p->side_spin_mm) return 0; /* the bit untouched: the paper's core */
  /* a turn's first tick (Step 2's, Step 4's: both begin in wf_enter)
   * forgets the last turn's */
  if (s->ticks_in_step <= 1u) s->flags = (uint8_t)(s->flags & ~WF_F_TURN_SPIN);
  if (wf_echo_within(other, p->side_spin_mm, p)) s->flags |= WF_F_TURN_SPIN;
  return s->flags & WF_F_TURN_SPIN;
}

/* Step 2's turn (Table 1: v1 = step2_v1, v2 = step2_v2 away from the
 * obstacle), or, with an edge close ahead (front guard), after a hit
 * within align_spin_mm, or once the other side's front side sonar has
 * heard a face within side_spin_mm in this turn, the same turn on the spot
 * at turn_v2: the arc turns toward that side and its forward motion
 * carries the body's front corner into what is there (a concave corner of
 * a room, a second obstacle beside the first); on the spot the corners
 * stay within their 0.1 m circle about the axle. */
static void wf_turn_away(wf_state_t *s, const wf_params_t *p, const wf_input_t *in,
                         int32_t v1, uint8_t step, wf_output_t *out) {
  uint8_t beside = wf_turn_spin(s, p, in); /* every tick: its latch */
  if ((p->front_guard_mm && wf_front_close(s, in)) ||
      ((s->flags2 & WF_G_SPIN) && s->turned_ddeg < p->guard_turn_ddeg) || beside)
    wf_spin(s, p, in, step, out);
  else
    wf_drive(s, p, v1, wf_turn_sign(p) * (int32_t)p->step2_v2_mrad_s, step, out);
}

/* Step 2, Eq. 7. */
static void wf_step_align(wf_state_t *s, const wf_params_t *p, const wf_input_t *in,
                          int16_t daz, wf_output_t *out) {
  uint16_t e = in->echo_us[p->wall_side == WF_SIDE_RIGHT ? WF_U5 : WF_U6], side;
  /* with the gate on, Step 2's gate is safe_D: the face just hit ends up
   * nearer than that beside the robot; a farther echo during the turn is
   * another edge, whose loss would end Eq. 7 at the wrong heading */
  if (s->echo_gate_us != WF_NONE16 && e >= s->echo_safe_us) e = WF_NO_ECHO;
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

/* Pose goals, Step 3 once round the obstacle (a net turn of 360 deg)
 * without meeting the H-T line closer to T: the line does not run through
 * the obstacle (it was hit at its flank, or the line only touches it), and
 * Bug2 would follow it for good. Leave where T lies square to the heading on
 * the side away from the obstacle (the paper's leave rule, on the bearing
 * of T instead of target_az): every turn round a convex obstacle passes
 * that heading, and driving toward T from there moves straight away from
 * the face just followed. */
static int wf_loop_done(wf_state_t *s, const wf_params_t *p, const wf_input_t *in,
                        int16_t daz, const wf_goal_t *g) {
  if (s->loop_ddeg < 3600 && s->loop_ddeg > -3600) { /* |daz| <= 1800: no overflow */
    s->loop_ddeg = (int16_t)(s->loop_ddeg + daz);
    if (s->loop_ddeg < 3600 && s->loop_ddeg > -3600) return 0;
  }
  return wf_heading_reached(s, p, in->azimuth_ddeg, daz,
                            wf_angle_add(wf_goal_bearing(g),
                                         p->wall_side == WF_SIDE_RIGHT ? 900 : -900));
}

/* Step 3's end: the paper's leave heading (area goal) or the H-T line
 * (point goal). */
static int wf_follow_done(wf_state_t *s, const wf_params_t *p, const wf_input_t *in,
                          int16_t daz, const wf_goal_t *g) {
  if (WF_HAS_POSE(p))
    return (s->flags2 & WF_G_LINE) || (p->loop_leave && wf_loop_done(s, p, in, daz, g));
  return wf_heading_reached(s, p, in->azimuth_ddeg, daz, s->leave_az_ddeg);
}

/* Step 3 lost the wall (both side sonars silent for a whole turn or
 * WF_LOST_MAX_TICKS): nothing within the gate is left to follow (a vertex
 * hit head-on that no side sonar hears). With lost_leave the robot goes on
 * toward the target as after Step 4's turn (the heading hold or the
 * approach turns the shorter way: no face is beside it to turn away from);
 * Eq. 6 starts Step 2 again if the obstacle is still in the way, bounded by
 * max_hits. Otherwise the safe stop. */
static void wf_lost(wf_state_t *s, const wf_params_t *p, wf_output_t *out) {
  if (!p->lost_leave) {
    wf_enter(s, WF_STEP_STOPPED);
    wf_output_stop(out);
    return;
  }
  wf_enter(s, WF_STEP_LEAVE);
  s->flags |= WF_F_DRIVE;
  out->events |= WF_EVENT_LEAVE;
  wf_stop_in_step(WF_STEP_LEAVE, out);
}

/* Eq. 8's four cases on the rear (r) and front (f) ranges: e_k and the
 * gain pair. 32-bit: d_mm is checked to 2000 by wf_params_check, but
 * wf_step gives what the old core gave for any d_mm. */
static int32_t wf_pd_case(const wf_params_t *p, int16_t f, int16_t r, uint8_t *pair2) {
  int32_t d = (int32_t)p->d_mm;
  *pair2 = 0; /* far: right turn; close: left turn (kp1, kd1, e = d - r) */
  if (d <= 32767) { /* 16 bits: the same comparisons, |e| < 2^15 (r >= 0) */
    int16_t d16 = (int16_t)d;
    if ((r >= d16) == (f >= d16)) return (int16_t)(d16 - r);
    *pair2 = 1; /* front close, rear far: left turn; rear close, front out:
                   right turn (kp2, kd2, e = r - d) */
    return (int16_t)(r - d16);
  }
  if ((r >= d) == (f >= d)) return d - r;
  *pair2 = 1;
  return r - d;
}

/* Step 3's blind turn (both side sonars silent: the rear one has just
 * passed a convex vertex): |v2| no larger than the yaw rate whose circle,
 * outer wheel at step3_v1, has the radius R = last rear range + blind_arc
 * (about the vertex, so the body rounds it at the distance it followed).
 * A tighter turn about a centre nearer than the vertex brings the body back
 * onto it, or onto the next face, within half a turn. The centre's speed is
 * r v1 - b v2, so v2 = v1 r / (R + b); num (wf_init: it is the run's
 * constant) and den in 16 um units. The quotient matters only below lim:
 * num >= lim den <=> quotient >= lim needs one product, and a quotient
 * below lim fits 16 bits (wf_udiv's short path), below 256 (the usual
 * limit) 8 bits. */
static int16_t wf_blind_arc(const wf_state_t *s, const wf_params_t *p, int16_t lim) {
  uint16_t ra = (uint16_t)(s->prev_side_mm + p->blind_arc_mm), den = 0xFFFFu;
  uint32_t num = s->arc_num, x;
  if (ra >= s->prev_side_mm) { /* else R + blind_arc >= 2^16 mm: den saturates */
    x = wf_mul16(ra, 1000u) + p->half_track_um;
    if (x < 0x100000UL) den = (uint16_t)(x >> 4);
  }
  if (lim <= 0 || num >= wf_mul16((uint16_t)lim, den)) return lim;
  if (lim <= 256 && den <= 0x8000u) /* num < 256 den; R below 0.52 m */
    return (int16_t)wf_udiv_q8(num, den);
  return (int16_t)wf_udiv(num, den); /* < lim: 16 bits */
}

/* Step 3: the front guard heard something. front_and_rear == WF_NONE16:
 * both side sonars silent, then the blind turn toward the wall ends until a
 * side echo comes back. The hold restarts: WF_GUARD_HOLD_TICKS ticks, and
 * guard_turn_ddeg of turning from here when U1/U2's echo is shorter than
 * the front side sonar's (something ahead nearer than the face beside; a
 * wide beam also hears the followed face's own next vertex beside it, and
 * the short hold is enough there). Echo times compare as ranges do. */
static void wf_guard_heard(wf_state_t *s, const wf_params_t *p, const wf_input_t *in,
                           uint16_t front_and_rear) {
  const uint16_t *e = in->echo_us;
  uint16_t ahead = e[WF_U1] < e[WF_U2] ? e[WF_U1] : e[WF_U2];
  s->rise_count = WF_GUARD_HOLD_TICKS + 1u;
  if (ahead < e[p->wall_side == WF_SIDE_RIGHT ? WF_U3 : WF_U4])
    s->guard_left_ddeg = p->guard_turn_ddeg;
  if (p->blind_arc_mm && front_and_rear == WF_NONE16) s->flags2 |= WF_G_BLIND_HOLD;
}

/* Step 3: the front guard's hold after this tick's turn daz; nonzero while
 * the turn on the spot goes on. U1/U2 lose a face at their specular limit,
 * with the face still 35-55 deg off the heading, where no beam hears it:
 * a hold of a few ticks ended there, and Eq. 8 (its side sonars hearing
 * the vertex or the room corner, not the face) turned back into it. */
static int wf_guard_hold(wf_state_t *s, const wf_params_t *p, const wf_input_t *in,
                         int16_t daz, uint16_t front_and_rear) {
  uint16_t t = (uint16_t)(daz < 0 ? -daz : daz), left = s->guard_left_ddeg;
  s->guard_left_ddeg = left > t ? (uint16_t)(left - t) : 0u;
  if (wf_front_close(s, in)) wf_guard_heard(s, p, in, front_and_rear);
  if (!s->rise_count && !s->guard_left_ddeg) return 0;
  if (s->rise_count) --s->rise_count;
  return 1;
}

/* Step 3, Eq. 8 (U3/U5 for the obstacle on the right, U4/U6 mirrored). */
static void wf_step_follow(wf_state_t *s, const wf_params_t *p, const wf_input_t *in,
                           int16_t daz, const wf_goal_t *g, wf_output_t *out) {
  int right = p->wall_side == WF_SIDE_RIGHT;
  uint16_t front = wf_side_mm(s, p, in->echo_us[right ? WF_U3 : WF_U4]);
  uint16_t rear = wf_side_mm(s, p, in->echo_us[right ? WF_U5 : WF_U6]);
  int16_t f = front == WF_NONE16 ? WF_FAR_MM : (int16_t)front;
  int16_t r = rear == WF_NONE16 ? WF_FAR_MM : (int16_t)rear;
  int16_t lim = p->v2_limit_mrad_s;
  uint8_t pair2; /* Eq. 8's second gain pair */
  int32_t e, de, v2;

  if (wf_follow_done(s, p, in, daz, g)) {
    wf_enter(s, WF_STEP_LEAVE);
    out->events |= WF_EVENT_LEAVE;
    wf_stop_in_step(WF_STEP_LEAVE, out); /* "the robot stops and rotates" */
    return;
  }
  if (front == WF_NONE16 && rear == WF_NONE16) {
    s->turned_ddeg = wf_add_turn(s->turned_ddeg, daz);
    if (s->lost_ticks < 0xFFFFu) ++s->lost_ticks;
    if (s->turned_ddeg > WF_LOST_TURN_DDEG || s->lost_ticks > WF_LOST_MAX_TICKS) {
      wf_lost(s, p, out);
      return;
    }
    if (p->blind_v2_mrad_s) lim = (int16_t)p->blind_v2_mrad_s;
    if (p->blind_arc_mm && s->prev_side_mm != WF_NONE16) lim = wf_blind_arc(s, p, lim);
  } else {
    s->turned_ddeg = 0;
    s->lost_ticks = 0;
    s->flags2 = (uint8_t)(s->flags2 & ~WF_G_BLIND_HOLD);
  }
  if (p->blind_arc_mm && rear != WF_NONE16) s->prev_side_mm = rear; /* the arc radius */
  e = wf_pd_case(p, f, r, &pair2);
  de = (s->flags & WF_F_E_PREV) && rear != WF_NONE16 ? e - s->e_prev_mm : 0;
  /* gains are rad/s per cm: v2 [mrad/s] = k * e_mm * 100 */
  v2 = wf_pd_term(pair2 ? p->kp2_q16 : p->kp1_q16, e);
  if (de) v2 += wf_pd_term(pair2 ? p->kd2_q16 : p->kd1_q16, de);
  if (v2 < -(int32_t)lim) /* wf_clamp32's order: a negative lim gives -lim */
    v2 = -(int32_t)lim;
  else if (v2 > lim)
    v2 = lim;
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
    /* a 16-bit division by a constant: the compiler shifts (with the
     * round-toward-zero fix-up, so a negative limit divides as before);
     * a 32-bit one calls the library's division */
    int32_t blind = -(int32_t)(int16_t)(p->v2_limit_mrad_s / WF_BLIND_TURN_DIV);
    if (v2 < blind) v2 = blind;
  } else if ((s->flags2 & WF_G_BLIND_HOLD) && v2 < 0) { /* both lost, guard heard */
    v2 = 0; /* the next face, in the blind turn: no further in */
  }
  if (!right) v2 = -v2;
  s->e_prev_mm = (int16_t)e; /* |e| <= WF_FAR_MM for checked params */
  if (rear != WF_NONE16)
    s->flags |= WF_F_E_PREV;
  else
    s->flags = (uint8_t)(s->flags & ~WF_F_E_PREV);
  /* An edge ahead: turn on the spot away first, and on for
   * WF_GUARD_HOLD_TICKS and guard_turn_ddeg after U1/U2 last heard it
   * (their echo from a face at a steep angle comes and goes; Eq. 8 between
   * two echoes would turn back into it). rise_count (Step 2's) counts the
   * ticks down. */
  if (p->front_guard_mm && wf_guard_hold(s, p, in, daz, front & rear)) {
    wf_spin(s, p, in, WF_STEP_FOLLOW, out);
  } else {
    wf_drive(s, p, p->step3_v1_mrad_s, v2, WF_STEP_FOLLOW, out);
  }
  out->e_k_mm = (int16_t)e;
}

/* Step 4: turn toward the target (target_az, or the bearing of the target
 * point), away from the obstacle, then drive on as in Step 1. With the
 * front guard on, the area goal hears Eq. 6 during the turn too: the
 * obstacle just left is still ahead, so it is followed on (the point
 * goal's leave on the H-T line has the point clear ahead, and a hit there
 * would make L the new H). */
static void wf_step_leave(wf_state_t *s, const wf_params_t *p, const wf_input_t *in,
                          int16_t daz, const wf_goal_t *g, wf_output_t *out) {
  if (!(s->flags & WF_F_DRIVE)) {
    uint16_t goal = WF_IS_POINT(p) ? wf_goal_bearing(g) : p->target_az_ddeg;
    uint8_t ahead;
    s->turned_ddeg = wf_add_turn(s->turned_ddeg, daz);
    if (wf_heading_reached(s, p, in->azimuth_ddeg, daz, goal)) {
      s->flags |= WF_F_DRIVE;
    } else if (s->turned_ddeg > WF_ALIGN_MAX_TURN_DDEG) {
      if (!p->lost_leave) { /* the paper's core: a safe stop */
        wf_enter(s, WF_STEP_STOPPED);
        wf_output_stop(out);
        return;
      }
      s->flags |= WF_F_DRIVE; /* the drive on turns toward the goal itself */
    } else if (p->front_guard_mm && p->goal == WF_GOAL_AREA && (ahead = wf_obstacle_ahead(s, in))) {
      wf_hit(s, p, ahead, out);
      return;
    } else if (p->leave_spin) {
      wf_drive(s, p, 0, wf_turn_sign(p) * (int32_t)p->turn_v2_mrad_s,
               (uint8_t)(WF_STEP_LEAVE | WF_CENTRE), out);
      return;
    } else {
      wf_turn_away(s, p, in, p->step2_v1_mrad_s, WF_STEP_LEAVE, out);
      return;
    }
  }
  wf_go(s, p, in, g, WF_STEP_LEAVE, out);
}

/* The view of the target from the pose just updated, for the next tick's
 * decision (wf_goal_t): its bearing, the approach's ramp and the arrival
 * (point goal), H of a hit decided this tick, and Step 3's line test.
 * Not inlined: wf_init calls it too, and two copies cost flash. */
WF_NOINLINE static void wf_view(wf_state_t *s, const wf_params_t *p) {
  wf_pos_t g;
  uint32_t d2 = 0xFFFFFFFFu; /* computed where a rule needs it */
  uint8_t f = (uint8_t)(s->flags2 & ~(WF_G_LINE | WF_G_ARRIVE));
  wf_to_target(s, &g);
  s->goal_bearing_ddeg = wf_bearing(g.dx, g.dy);
  s->goal_near_q2 = WF_NONE16;
  if (WF_IS_POINT(p)) {
    /* within the ramp's box the squared distance decides; outside it, it
     * is beyond the ramp */
    if (wf_goal_within(&g, WF_PF_RAMP_MM - 1)) {
      d2 = wf_goal_d2(&g);
      if (d2 < (uint32_t)WF_PF_RAMP_MM * WF_PF_RAMP_MM) s->goal_near_q2 = (uint16_t)((uint16_t)d2 >> 2);
    }
    if (wf_goal_within(&g, p->tolerance_mm)) {
      if (d2 == 0xFFFFFFFFu) d2 = wf_goal_d2(&g);
      if (d2 <= wf_mul16(p->tolerance_mm, p->tolerance_mm)) f |= WF_G_ARRIVE;
    }
  }
  if (s->flags & WF_F_HIT_H) {
    s->flags = (uint8_t)(s->flags & ~WF_F_HIT_H);
    s->hit_d2 = wf_goal_d2(&g);
    s->hit_x_mm = g.x_mm;
    s->hit_y_mm = g.y_mm;
  }
  s->flags2 = f;
  if (s->step == WF_STEP_FOLLOW && wf_line_met(s, p, &g)) s->flags2 |= WF_G_LINE;
}

/* Not inlined into the caller (link-time optimisation would put it in the
 * firmware's main loop, whose many live values push wf_step's onto the
 * stack). */
WF_NOINLINE
void wf_step_output(wf_state_t *s, const wf_params_t *p, const wf_input_t *in, wf_output_t *out) {
  int16_t daz = 0;
  if (!out) return;
  wf_stop_fields(out);
  if (!s || !p || !in) return;
  if (!wf_input_valid(in)) return; /* safe stop, state untouched */
  if (s->step == WF_STEP_STOPPED || (s->flags & WF_F_BADPARAM)) return;
  if (s->flags & WF_F_PREV_AZ) { /* wf_angle_diff, its 16-bit path inline (az is valid) */
    uint16_t prev = s->prev_az_ddeg;
    if (prev < 3600u) {
      daz = (int16_t)((int16_t)in->azimuth_ddeg - (int16_t)prev);
      if (daz > 1800) daz = (int16_t)(daz - 3600);
      if (daz <= -1800) daz = (int16_t)(daz + 3600);
    } else {
      daz = wf_angle_diff(in->azimuth_ddeg, prev);
    }
  }
  if (WF_HAS_POSE(p)) {
    s->daz_ddeg = daz; /* the pose update's, after the command */
    s->flags |= WF_F_POSE;
    if (WF_IS_POINT(p) && (s->flags2 & WF_G_ARRIVE)) { /* within tolerance: stop for good */
      wf_enter(s, WF_STEP_STOPPED);
      out->events |= WF_EVENT_ARRIVED;
      return;
    }
  }
  switch (s->step) {
    case WF_STEP_TO_TARGET:
      wf_go(s, p, in, s, WF_STEP_TO_TARGET, out);
      break;
    case WF_STEP_ALIGN:
      wf_step_align(s, p, in, daz, out);
      break;
    case WF_STEP_FOLLOW:
      wf_step_follow(s, p, in, daz, s, out);
      break;
    case WF_STEP_LEAVE:
      wf_step_leave(s, p, in, daz, s, out);
      break;
    default:
      wf_enter(s, WF_STEP_STOPPED);
      break;
  }
  s->prev_az_ddeg = in->azimuth_ddeg;
  s->flags |= WF_F_PREV_AZ;
  if (s->ticks_in_step < 0xFFFFu) ++s->ticks_in_step;
}

/* wf_step_update's work, apart from its test: a tick without it (the area
 * goal's every tick) then saves no registers. */
WF_NOINLINE static void wf_update_pose(wf_state_t *s, const wf_params_t *p, const wf_input_t *in) {
  s->flags = (uint8_t)(s->flags & ~WF_F_POSE);
  wf_pose_update(s, p, in, s->daz_ddeg);
  wf_view(s, p);
}

WF_NOINLINE
void wf_step_update(wf_state_t *s, const wf_params_t *p, const wf_input_t *in) {
  if (s && p && in && WF_HAS_POSE(p) && (s->flags & WF_F_POSE)) wf_update_pose(s, p, in);
}

void wf_step(wf_state_t *s, const wf_params_t *p, const wf_input_t *in, wf_output_t *out) {
  if (!out) return;
  wf_step_output(s, p, in, out);
  wf_step_update(s, p, in);
}
