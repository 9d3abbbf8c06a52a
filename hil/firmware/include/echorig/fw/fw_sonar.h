/* echorig firmware, robot mode: the SRF05 firing schedule and echo timing.
 * Portable logic only; the board triggers pins and timestamps echo edges.
 *
 * Schedule: disjoint groups of sonars (bit masks) fire in turn, one group
 * per slot, slots interval_us apart on a grid. Default: the sim's cross-talk
 * free groups {U1, U5}, {U2, U6}, {U3, U4} (no two overlapping beams fire
 * together), 33.333 ms apart, so every sonar is pinged once per 100 ms
 * control period. A slot never fires less than FW_SONAR_MIN_GAP_US after
 * the previous trigger (late loop: the grid slips), nor before every
 * measurement of the previous group is done: a group's listening windows
 * (700 us + at most 30 ms) are closed, and the longest echo the sim reports
 * (25 ms) is back, before the next group pings, so no group hears
 * another's ping. n_groups x FW_SONAR_MIN_GAP_US >= 50 ms keeps the SRF05
 * limit of one ping per 50 ms per sonar. A sonar's echo pulse width in us
 * is its reading; no rising+falling edge within timeout_us (30 ms) of the
 * trigger gives WF_NO_ECHO. Edges are timed in eighths of a us (the
 * board's timer is finer than 1 us); the width is rounded to the nearest
 * us once.
 *
 * Usage per main-loop pass: drain board edges into fw_sonar_edge(), then
 * fw_sonar_tick(now); if (m = fw_sonar_due(now)) fw_sonar_fired(m,
 * board_sonar_trigger(m)).
 */
#ifndef ECHORIG_FW_SONAR_H
#define ECHORIG_FW_SONAR_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define FW_SONAR_N 6u
#define FW_SONAR_MAX_GROUPS 6u
#define FW_SONAR_SRF05_PERIOD_US 50000UL /* SRF05: one ping per 50 ms */
#define FW_SONAR_MIN_GAP_US 31000UL      /* > 700 us + 30 ms listening */
#define FW_SONAR_DEFAULT_INTERVAL_US 33333UL /* 3 groups per 100 ms */
#define FW_SONAR_TIMEOUT_US 30000UL      /* paper: > 30 ms = no echo */
#define FW_SONAR_NO_ECHO 0xFFFFu         /* == WF_NO_ECHO */
#define FW_SONAR_E8(us) ((uint32_t)(us) << 3) /* us -> edge time units */

typedef struct {
  /* configuration */
  uint8_t groups[FW_SONAR_MAX_GROUPS]; /* bit i = U(i+1) */
  uint8_t n_groups;
  uint32_t interval_us;   /* slot grid */
  uint32_t gap_us;        /* least time between two slots' triggers */
  /* state */
  uint8_t slot;            /* next group to fire */
  uint8_t started;         /* 0 until the first ping */
  uint8_t active;          /* sonars of the running ping not yet done */
  uint8_t risen;           /* active sonars whose echo went high */
  uint8_t fresh;           /* readings completed since fw_sonar_take */
  uint32_t next_slot_us;   /* time the next slot may fire (the grid) */
  uint32_t trigger_us;     /* trigger time of the running ping */
  uint32_t rise_e8[FW_SONAR_N]; /* eighths of a us */
  uint16_t echo_us[FW_SONAR_N]; /* latest reading, or FW_SONAR_NO_ECHO */
} fw_sonar_t;

/* Configure: n_groups masks (1..FW_SONAR_MAX_GROUPS, each nonzero, only
 * bits 0..5, no bit in two groups), interval_us >= the minimum gap between
 * slots: FW_SONAR_MIN_GAP_US, or 50 ms with a single group (so a sonar's
 * pings are always >= 50 ms apart). Returns 0 on success, -1 (and leaves
 * *s the default schedule) on bad input. Readings start as
 * FW_SONAR_NO_ECHO. */
int fw_sonar_init(fw_sonar_t *s, const uint8_t *groups, uint8_t n_groups,
                  uint32_t interval_us);

/* The mask to trigger now (0 = nothing): the next group, once its slot
 * time has come and the previous ping is complete. Slots are at least
 * FW_SONAR_MIN_GAP_US apart and a sonar is in one group only, so no sonar
 * is pinged twice within n_groups x FW_SONAR_MIN_GAP_US (>= 50 ms). */
uint8_t fw_sonar_due(const fw_sonar_t *s, uint32_t now_us);

/* Record that mask was triggered at t_us (the trigger's falling edge). */
void fw_sonar_fired(fw_sonar_t *s, uint8_t mask, uint32_t t_us);

/* One change of the echo pins (levels after the change, at t_e8 =
 * FW_SONAR_E8(board_micros()) + fraction, see board_sonar_poll_edge). */
void fw_sonar_edge(fw_sonar_t *s, uint8_t levels, uint32_t t_e8);

/* Time out measurements older than timeout_us at now_us. */
void fw_sonar_tick(fw_sonar_t *s, uint32_t now_us);

/* Copy the latest readings (us, or FW_SONAR_NO_ECHO) into out[6] and
 * return the mask of readings completed since the previous call. */
uint8_t fw_sonar_take(fw_sonar_t *s, uint16_t *out);

#ifdef __cplusplus
}
#endif

#endif
