/* The second reference core (see wallfollow_ref2.h): wallfollow_v2.c with its
 * public functions renamed. */
#define wf_params_default wf_ref2_params_default
#define wf_params_check wf_ref2_params_check
#define wf_init wf_ref2_init
#define wf_step wf_ref2_step
#define wf_output_stop wf_ref2_output_stop
#include "wallfollow_v2.c"
