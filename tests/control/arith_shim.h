/* See arith_shim.c. */
#ifndef ECHORIG_TESTS_CONTROL_ARITH_SHIM_H
#define ECHORIG_TESTS_CONTROL_ARITH_SHIM_H

#include "echorig/control/wallfollow.h"

#ifdef __cplusplus
extern "C" {
#endif

void wf_arith_params_default(wf_params_t *p);
void wf_arith_init(wf_state_t *s, const wf_params_t *p);
int wf_arith_params_check(const wf_params_t *p);
uint16_t wf_arith_echo_for(uint32_t mm, uint16_t c);
uint32_t wf_arith_udiv(uint32_t n, uint16_t d);
uint8_t wf_arith_udiv_q8(uint32_t n, uint16_t d);
uint32_t wf_arith_pd_mag(uint16_t k, uint16_t ax);
uint16_t wf_arith_seg_slope(uint16_t den, uint16_t dp);
uint16_t wf_arith_seg_quot(uint16_t a, uint16_t den, uint16_t dp, uint16_t slope);
uint16_t wf_arith_curve_pulse(const wf_curve_t *c, const uint16_t *slope, int16_t w);
int wf_arith_heading_reached(const wf_state_t *s, const wf_params_t *p, uint16_t az, int16_t daz,
                             uint16_t goal);
int32_t wf_arith_mul_q16(int32_t a, int32_t b);
int16_t wf_arith_blind_arc(const wf_state_t *s, const wf_params_t *p, int16_t lim);
void wf_arith_sincos(uint16_t az, int16_t *east, int16_t *north);
int16_t wf_arith_q10_mm(int32_t x);
uint16_t wf_arith_atan_ddeg(uint16_t t);
uint16_t wf_arith_bearing(int16_t dx, int16_t dy);
int32_t wf_arith_pose_add(int32_t acc, uint16_t ads, uint8_t neg, uint16_t h, int16_t c);

#ifdef __cplusplus
}
#endif

#endif
