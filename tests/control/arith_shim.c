/* The control core's static arithmetic helpers, reachable from a test:
 * src/control/wallfollow.c compiled once more with its public functions
 * renamed (wf_arith_*), and a wrapper per helper. Test-only. */
#define wf_params_default wf_arith_params_default
#define wf_params_check wf_arith_params_check
#define wf_init wf_arith_init
#define wf_step wf_arith_step
#define wf_output_stop wf_arith_output_stop
#include "../../src/control/wallfollow.c"

#include "arith_shim.h"

uint16_t wf_arith_echo_for(uint32_t mm, uint16_t c) { return wf_echo_for(mm, c); }
uint32_t wf_arith_udiv(uint32_t n, uint16_t d) { return wf_udiv(n, d); }
uint8_t wf_arith_udiv_q8(uint32_t n, uint16_t d) { return wf_udiv_q8(n, d); }
uint32_t wf_arith_pd_mag(uint16_t k, uint16_t ax) { return wf_pd_mag(k, ax); }
uint16_t wf_arith_seg_slope(uint16_t den, uint16_t dp) { return wf_seg_slope(den, dp); }
uint16_t wf_arith_seg_quot(uint16_t a, uint16_t den, uint16_t dp, uint16_t slope) {
  return wf_seg_quot(a, den, dp, slope);
}
uint16_t wf_arith_curve_pulse(const wf_curve_t *c, const uint16_t *slope, int16_t w) {
  return wf_curve_pulse(c, slope, w);
}
int wf_arith_heading_reached(const wf_state_t *s, const wf_params_t *p, uint16_t az, int16_t daz,
                             uint16_t goal) {
  return wf_heading_reached(s, p, az, daz, goal);
}
int32_t wf_arith_mul_q16(int32_t a, int32_t b) { return wf_mul_q16(a, b); }
int16_t wf_arith_blind_arc(const wf_state_t *s, const wf_params_t *p, int16_t lim) {
  return wf_blind_arc(s, p, lim);
}
void wf_arith_sincos(uint16_t az, int16_t *east, int16_t *north) {
  wf_en_t en = wf_sincos(az);
  *east = en.e;
  *north = en.n;
}
int16_t wf_arith_q10_mm(int32_t x) { return wf_q10_mm(x); }
uint16_t wf_arith_atan_ddeg(uint16_t t) { return wf_atan_ddeg((uint16_t)(t >> 1)); }
uint16_t wf_arith_bearing(int16_t dx, int16_t dy) { return wf_bearing(dx, dy); }
int32_t wf_arith_pose_add(int32_t acc, uint16_t ads, uint8_t neg, uint16_t h, int16_t c) {
  return wf_pose_add(acc, ads, neg, h, c);
}
