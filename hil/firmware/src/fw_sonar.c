/* SRF05 schedule and echo timing (see fw_sonar.h). */
#include "echorig/fw/fw_sonar.h"

#define ALL_SONARS ((uint8_t)((1u << FW_SONAR_N) - 1u))

/* The sim's cross-talk free groups: U1+U5, U2+U6, U3+U4. */
static const uint8_t default_groups[3] = {0x11u, 0x22u, 0x0Cu};

static uint32_t min_gap(uint8_t n_groups) {
  return n_groups == 1u ? FW_SONAR_SRF05_PERIOD_US : FW_SONAR_MIN_GAP_US;
}

static int valid(const uint8_t *groups, uint8_t n_groups, uint32_t interval_us) {
  uint8_t i, seen = 0;
  if (groups == 0 || n_groups < 1u || n_groups > FW_SONAR_MAX_GROUPS) return 0;
  if (interval_us < min_gap(n_groups)) return 0;
  for (i = 0; i < n_groups; ++i) {
    if (groups[i] == 0u || (groups[i] & (uint8_t)~ALL_SONARS) != 0u) return 0;
    if (groups[i] & seen) return 0; /* a sonar in two groups */
    seen |= groups[i];
  }
  return 1;
}

int fw_sonar_init(fw_sonar_t *s, const uint8_t *groups, uint8_t n_groups,
                  uint32_t interval_us) {
  uint8_t i, *p = (uint8_t *)s;
  int ok = valid(groups, n_groups, interval_us);
  if (!ok) {
    groups = default_groups;
    n_groups = (uint8_t)sizeof default_groups;
    interval_us = FW_SONAR_DEFAULT_INTERVAL_US;
  }
  for (i = 0; i < sizeof *s; ++i) p[i] = 0;
  for (i = 0; i < n_groups; ++i) s->groups[i] = groups[i];
  s->n_groups = n_groups;
  s->interval_us = interval_us;
  s->gap_us = min_gap(n_groups);
  for (i = 0; i < FW_SONAR_N; ++i) s->echo_us[i] = FW_SONAR_NO_ECHO;
  return ok ? 0 : -1;
}

uint8_t fw_sonar_due(const fw_sonar_t *s, uint32_t now_us) {
  if (s->active != 0u) return 0;
  if (s->started && (int32_t)(now_us - s->next_slot_us) < 0) return 0;
  return s->groups[s->slot];
}

void fw_sonar_fired(fw_sonar_t *s, uint8_t mask, uint32_t t_us) {
  /* on the grid, but never closer than gap_us to this actual trigger: a
   * late slot delays the next one instead of crowding it */
  uint32_t next = (s->started ? s->next_slot_us : t_us) + s->interval_us;
  if ((int32_t)(next - (t_us + s->gap_us)) < 0) next = t_us + s->gap_us;
  s->active = (uint8_t)(mask & ALL_SONARS);
  s->risen = 0;
  s->trigger_us = t_us;
  s->next_slot_us = next;
  s->started = 1;
  s->slot = (uint8_t)((s->slot + 1u) % s->n_groups);
}

/* The measurements of the sonars in mask end with value. */
static void finish(fw_sonar_t *s, uint8_t mask, uint16_t value) {
  uint8_t i;
  for (i = 0; i < FW_SONAR_N; ++i)
    if (mask & (1u << i)) s->echo_us[i] = value;
  s->active = (uint8_t)(s->active & ~mask);
  s->risen = (uint8_t)(s->risen & ~mask);
  s->fresh |= mask;
}

void fw_sonar_edge(fw_sonar_t *s, uint8_t levels, uint32_t t_e8) {
  uint8_t i;
  if (t_e8 - FW_SONAR_E8(s->trigger_us) > FW_SONAR_E8(FW_SONAR_TIMEOUT_US)) {
    finish(s, s->active, FW_SONAR_NO_ECHO); /* edges came too late */
    return;
  }
  for (i = 0; i < FW_SONAR_N; ++i) {
    uint8_t bit = (uint8_t)(1u << i);
    if (!(s->active & bit)) continue;
    if ((levels & bit) && !(s->risen & bit)) {
      s->rise_e8[i] = t_e8;
      s->risen |= bit;
    } else if (!(levels & bit) && (s->risen & bit)) {
      uint32_t w = (t_e8 - s->rise_e8[i] + 4u) >> 3; /* nearest us */
      finish(s, bit, w < FW_SONAR_NO_ECHO ? (uint16_t)w : FW_SONAR_NO_ECHO);
    }
  }
}

void fw_sonar_tick(fw_sonar_t *s, uint32_t now_us) {
  if (now_us - s->trigger_us > FW_SONAR_TIMEOUT_US) finish(s, s->active, FW_SONAR_NO_ECHO);
}

uint8_t fw_sonar_take(fw_sonar_t *s, uint16_t *out) {
  uint8_t i, f = s->fresh;
  for (i = 0; i < FW_SONAR_N; ++i) out[i] = s->echo_us[i];
  s->fresh = 0;
  return f;
}
