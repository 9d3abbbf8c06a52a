/* The control core with every feature beyond the paper (point goal, front
 * guard, gate, ...) as it was before the cycle-budget rework
 * (wallfollow_v2.c, a verbatim copy of src/control/wallfollow.c at commit
 * 0b571a1), compiled under the prefix wf_ref2_ so tests can run it next to
 * the real core and check they give bit-identical outputs and whole states.
 * Same types as <echorig/control/wallfollow.h>. Test-only. */
#ifndef ECHORIG_TESTS_CONTROL_WALLFOLLOW_REF2_H
#define ECHORIG_TESTS_CONTROL_WALLFOLLOW_REF2_H

#include "echorig/control/wallfollow.h"

#ifdef __cplusplus
extern "C" {
#endif

void wf_ref2_params_default(wf_params_t *p);
int wf_ref2_params_check(const wf_params_t *p);
void wf_ref2_init(wf_state_t *s, const wf_params_t *p);
void wf_ref2_step(wf_state_t *s, const wf_params_t *p, const wf_input_t *in,
                  wf_output_t *out);
void wf_ref2_output_stop(wf_output_t *out);

#ifdef __cplusplus
}
#endif

#endif
