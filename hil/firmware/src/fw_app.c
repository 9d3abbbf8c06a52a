/* echorig firmware application (see fw_app.h). Portable C99. */
#include "echorig/fw/fw_app.h"

#include <stddef.h>

#include "echorig/fw/board.h"

/* Out of line and not cloned (GCC): a clone specialised on the static
 * fw_app_t would take its pointer arguments' targets by value again. */
#if defined(__GNUC__) && !defined(__clang__)
#define FW_OUTLINE __attribute__((noinline, noclone))
#elif defined(__GNUC__)
#define FW_OUTLINE __attribute__((noinline))
#else
#define FW_OUTLINE
#endif

#define SAT16_INC(x) do { if ((x) != 0xFFFFu) ++(x); } while (0)

static uint8_t app_flags(const fw_app_t *a) {
  uint8_t f = 0;
  if (a->st.flags & HIL_FLAG_PARAMS_SET) f |= HIL_FLAG_PARAMS_SET;
  if (a->stale) f |= HIL_FLAG_STALE;
#if ECHORIG_FW_ROBOT
  f |= HIL_FLAG_ROBOT_MODE;
#endif
  return f;
}

/* At least d us since *since at this pass's clock read. Out of line: each
 * inline copy of the 32-bit subtract and compare costs the AVR ~20 B more
 * than a call. */
FW_OUTLINE
static int elapsed(const fw_app_t *a, const uint32_t *since, uint32_t d) {
  return a->now_us - *since >= d;
}

/* *t = this pass's clock read; out of line like elapsed. */
FW_OUTLINE
static void stamp(const fw_app_t *a, uint32_t *t) {
  *t = a->now_us;
}

/* ++*n for the counters updated after the answer (steps, tx_frames): out
 * of line, a call is smaller than the 32-bit increment of a static. */
FW_OUTLINE
static void count(uint32_t *n) {
  ++*n;
}

uint32_t fw_app_stale_timeout_us(const fw_app_t *a) {
  return (uint32_t)a->period_ms * a->stale_periods * (uint32_t)1000u;
}

/* Whole frame or nothing: waits (bounded) for room in the TX queue. The
 * usual case (the frame fits) costs no clock read; while waiting, the
 * watchdog is kicked (the wait itself is bounded by FW_TX_DEADLINE_US). */
static void send(fw_app_t *a, const uint8_t *buf, uint16_t n) {
  uint32_t t0;
  uint16_t done;
  if (n == 0u) return;
  done = board_serial_write(buf, n);
  if (done < n) {
    t0 = board_micros();
    do {
      board_watchdog_kick();
      if (board_micros() - t0 > FW_TX_DEADLINE_US) return; /* link stuck */
      board_idle(200);
      done = (uint16_t)(done + board_serial_write(buf + done, (uint16_t)(n - done)));
    } while (done < n);
  }
  count(&a->st.tx_frames);
}

/* Encode a packed body as one frame and send it (one wire buffer on the
 * stack at a time). */
static void send_body(fw_app_t *a, uint8_t type, const uint8_t *body, uint8_t len) {
  uint8_t buf[HIL_MAX_WIRE];
  if (len == 0u && type != HIL_T_HELLO) return;
  send(a, buf, (uint16_t)hil_encode_frame(type, body, len, buf, sizeof buf));
}

static void send_boot(fw_app_t *a) {
  uint8_t body[HIL_MAX_BODY];
  hil_boot_t b;
  /* fw_app_stale_timeout_us / 1000 without the division (period_ms is
   * 10..1000, so the product in us never wraps) */
  uint32_t t = (uint32_t)a->period_ms * a->stale_periods;
  b.fw_major = FW_VERSION_MAJOR;
  b.fw_minor = FW_VERSION_MINOR;
  b.fw_patch = FW_VERSION_PATCH;
  b.protocol_version = HIL_PROTOCOL_VERSION;
  b.reset_cause = a->reset_cause;
  b.board = a->board_kind;
  b.flags = app_flags(a);
  b.stale_timeout_ms = t > 0xFFFFu ? 0xFFFFu : (uint16_t)t;
  b.uptime_ms = a->up_ms;
  send_body(a, HIL_T_BOOT, body, hil_pack_boot(&b, body));
  stamp(a, &a->last_boot_us);
}

static void send_status(fw_app_t *a) {
  uint8_t body[HIL_MAX_BODY];
  a->st.uptime_ms = a->up_ms;
  a->st.step = a->wf.step;
  a->st.flags = (uint8_t)((a->st.flags & HIL_FLAG_PARAMS_SET) | app_flags(a));
  send_body(a, HIL_T_STATUS, body, hil_pack_status(&a->st, body));
  stamp(a, &a->last_status_us);
}

static void send_error(fw_app_t *a, uint8_t code, uint8_t detail) {
  uint8_t body[HIL_MAX_BODY];
  hil_error_t e;
  e.code = code;
  e.detail = detail;
  e.tick = a->st.last_tick;
  a->st.last_error = code;
  send_body(a, HIL_T_ERROR, body, hil_pack_error(&e, body));
}

static void send_ack(fw_app_t *a, uint8_t part, uint8_t code, uint8_t detail) {
  uint8_t body[HIL_MAX_BODY];
  hil_ack_t k;
  k.ref_type = HIL_T_PARAMS;
  k.part = part;
  k.code = code;
  k.detail = detail;
  if (code != HIL_OK) a->st.last_error = code;
  send_body(a, HIL_T_ACK, body, hil_pack_ack(&k, body));
}

static void send_command(fw_app_t *a, uint8_t extra_flags) {
  uint8_t body[HIL_MAX_BODY];
  hil_command_t c = a->last;
  c.flags = (uint8_t)(app_flags(a) | extra_flags);
  send_body(a, HIL_T_COMMAND, body, hil_pack_command(&c, body));
}

static uint16_t clamp_pulse(uint16_t us) {
  if (us < BOARD_SERVO_MIN_US) return BOARD_SERVO_MIN_US;
  if (us > BOARD_SERVO_MAX_US) return BOARD_SERVO_MAX_US;
  return us;
}

static void stop_servos(void) {
  board_servo_set_us(WF_STOP_PULSE_US, WF_STOP_PULSE_US);
}

/* One control step's decision on in: a->last updated, servos NOT yet set
 * and the core's bookkeeping not yet done (the caller answers first, then
 * calls apply_servos and step_update). */
static void step(fw_app_t *a, const wf_input_t *in) {
  wf_output_t *out = &a->last.out;
  wf_step_output(&a->wf, &a->params, in, out);
  out->left_pulse_us = clamp_pulse(out->left_pulse_us);
  out->right_pulse_us = clamp_pulse(out->right_pulse_us);
  a->last.tick = in->tick;
  a->have_last = 1;
}

/* Bookkeeping of a step (or of the stop answer while PARAMS are loading),
 * after its COMMAND is on its way. */
static void apply_servos(fw_app_t *a) {
  board_servo_set_us(a->last.out.left_pulse_us, a->last.out.right_pulse_us);
  a->st.last_tick = a->last.tick;
  if (!a->pending_parts) count(&a->st.steps);
}

/* The second half of step's wf_step, once the command is out: the pose
 * goals' dead reckoning and target view for the next tick (the next
 * decision's latency does not include them). */
static void step_update(fw_app_t *a, const wf_input_t *in) {
  wf_step_update(&a->wf, &a->params, in);
}

static void data_arrived(fw_app_t *a) {
  stamp(a, &a->last_data_us);
  a->ever_data = 1;
  a->stale = 0;
}

#if !ECHORIG_FW_ROBOT
/* SENSOR -> wf_step_output -> COMMAND: the critical path (its cost is measured
 * from the frame's closing delimiter to the first COMMAND byte on the
 * wire). Only what the answer needs happens before it is queued; servos,
 * counters, the core's bookkeeping (wf_step_update) and the stale timer
 * follow. The stale flag is cleared first
 * since the answer's flags report it. */
static void on_sensor(fw_app_t *a, const hil_frame_t *f) {
  wf_input_t in;
  int rc = hil_unpack_sensor(f, &in);
  if (rc != HIL_OK) {
    send_error(a, (uint8_t)rc, HIL_T_SENSOR);
    return;
  }
#ifdef ECHORIG_FW_TEST_HANG
  if (in.tick == (uint32_t)(ECHORIG_FW_TEST_HANG)) {
    for (;;) board_idle(1000); /* test build: hang, the watchdog must fire */
  }
#endif
  a->stale = 0;
  if (a->have_last && in.tick == a->last.tick) {
    send_command(a, HIL_FLAG_REPEAT); /* PC retry: same answer, no step */
  } else if (a->have_last && (int32_t)(in.tick - a->last.tick) < 0) {
    send_error(a, HIL_E_TICK, 0); /* older than the last step: ignored */
  } else {
    uint8_t stepped = !a->pending_parts;
    if (!stepped) { /* PARAMS half loaded: stop, do not step */
      wf_output_stop(&a->last.out);
      a->last.tick = in.tick;
      a->have_last = 1;
    } else {
      step(a, &in);
    }
    send_command(a, 0);
    apply_servos(a); /* the stop output while loading: 1500 us */
    if (stepped) step_update(a, &in);
  }
  a->data_pass = 1; /* the stale timer restarts at this pass's clock read */
}
#endif

typedef char fw_part_bits[FW_PART_SCALARS == 1u << HIL_PARAMS_SCALARS &&
                                  FW_PART_LEFT == 1u << HIL_PARAMS_LEFT &&
                                  FW_PART_RIGHT == 1u << HIL_PARAMS_RIGHT
                              ? 1
                              : -1];

static void on_params(fw_app_t *a, const hil_frame_t *f) {
  hil_link_params_t link;
  uint8_t part = 0xFF;
  /* SCALARS/LEFT/RIGHT are unpacked straight into the active parameters
   * (RAM is tight: no second wf_params_t); until APPLY accepts them the
   * firmware is "loading" and answers SENSOR frames with the stop output. */
  int rc = hil_unpack_params(f, &a->params, &link, &part);
  if (rc != HIL_OK) {
    send_ack(a, part, (uint8_t)rc, 0);
    return;
  }
  /* hil_unpack_params accepts the parts SCALARS..APPLY only, and LINK's
   * values only in their range */
  if (part == HIL_PARAMS_LINK) {
    a->period_ms = link.period_ms;
    a->stale_periods = link.stale_periods;
  } else if (part == HIL_PARAMS_APPLY) {
    int chk;
    if ((a->pending_parts & FW_PART_REQUIRED) != FW_PART_REQUIRED) {
      send_ack(a, part, HIL_E_PARAMS_INCOMPLETE, a->pending_parts);
      return;
    }
    a->pending_parts = 0;
    chk = wf_params_check(&a->params);
    if (chk != WF_OK) {
      /* back to the defaults, PARAMS_SET clear */
      wf_params_default(&a->params);
      wf_init(&a->wf, &a->params);
      a->st.flags = (uint8_t)(a->st.flags & ~HIL_FLAG_PARAMS_SET);
      send_ack(a, part, HIL_E_PARAMS_INVALID, (uint8_t)chk);
      return;
    }
    wf_init(&a->wf, &a->params);
    a->have_last = 0; /* a new run: any tick is new */
    a->st.flags |= HIL_FLAG_PARAMS_SET;
  } else if (part <= HIL_PARAMS_RIGHT) { /* SCALARS, LEFT, RIGHT: bits 0..2 */
    a->pending_parts = (uint8_t)(a->pending_parts | (1u << part));
  } else if (part == HIL_PARAMS_EXT) {
    a->pending_parts |= FW_PART_EXT;
  } else {
    send_ack(a, part, HIL_E_VALUE, 0);
    return;
  }
  if (a->pending_parts) a->st.flags = (uint8_t)(a->st.flags & ~HIL_FLAG_PARAMS_SET);
  send_ack(a, part, HIL_OK, 0);
}

/* HIL mode, out of line (GCC): inlined into the byte loop of read_link,
 * the frame handlers' locals gave that loop a stack frame too large for
 * direct addressing, and every received byte paid for it. (Robot mode
 * keeps its inlining: its main loop's timing is part of the echo timing
 * measured in echorig-cosim.) */
#if defined(__GNUC__) && !ECHORIG_FW_ROBOT
__attribute__((noinline))
#endif
static void on_frame(fw_app_t *a, const hil_frame_t *f) {
  ++a->st.rx_frames;
  switch (f->type) {
#if !ECHORIG_FW_ROBOT
    case HIL_T_SENSOR: on_sensor(a, f); break;
#endif
    case HIL_T_PARAMS: on_params(a, f); break;
    case HIL_T_HELLO:
      /* BOOT from fw_app_poll, this very pass or when the rate limit
       * allows */
      a->hello_pending = 1;
      break;
    default: send_error(a, HIL_E_DIRECTION, f->type); break;
  }
}

/* Saturated to 16 bits. Out of line: five inline copies of the 32-bit
 * compare cost several times the calls (flash is what the ATmega162
 * lacks; this runs after the answer, off the critical path). */
#if defined(__GNUC__)
__attribute__((noinline))
#endif
static uint16_t sat16(uint32_t x) {
  return x > 0xFFFFu ? (uint16_t)0xFFFFu : (uint16_t)x;
}

/* The decoder's five rejection counters and STATUS's, in the same order. */
#define FW_DEC_ERR(i) \
  (offsetof(hil_decoder_stats_t, crc_errors) + (i) * sizeof(uint32_t))
#define FW_ST_ERR(i) (offsetof(hil_status_t, crc_errors) + (i) * sizeof(uint16_t))
typedef char fw_err_counters_in_order[
    FW_DEC_ERR(4) == offsetof(hil_decoder_stats_t, length_errors) &&
    FW_DEC_ERR(1) == offsetof(hil_decoder_stats_t, framing_errors) &&
    FW_DEC_ERR(2) == offsetof(hil_decoder_stats_t, version_errors) &&
    FW_DEC_ERR(3) == offsetof(hil_decoder_stats_t, type_errors) &&
    FW_ST_ERR(4) == offsetof(hil_status_t, length_errors) &&
    FW_ST_ERR(1) == offsetof(hil_status_t, framing_errors) &&
    FW_ST_ERR(2) == offsetof(hil_status_t, version_errors) &&
    FW_ST_ERR(3) == offsetof(hil_status_t, type_errors) ? 1 : -1];

/* crc, framing, version, type and length errors, saturated (one loop: five
 * copies of the 32-bit load and call cost ~100 B of flash more). */
static void sync_decoder_stats(fw_app_t *a) {
  const uint8_t *d = (const uint8_t *)&a->dec.stats;
  uint8_t *st = (uint8_t *)&a->st;
  uint8_t i;
  for (i = 0; i < 5u; ++i)
    *(uint16_t *)(void *)(st + FW_ST_ERR(i)) =
        sat16(*(const uint32_t *)(const void *)(d + FW_DEC_ERR(i)));
}

/* Decode what has arrived, at most FW_RX_BUDGET bytes per main-loop pass:
 * a continuous stream (e.g. a HELLO flood) must not keep the loop from
 * kicking the watchdog; the rest waits in the board's receive buffer for
 * the next pass. */
static void read_link(fw_app_t *a) {
  uint8_t buf[16];
  uint16_t n, i;
  uint8_t budget = (uint8_t)(FW_RX_BUDGET / sizeof buf); /* reads of 16 B */
  uint16_t ovr = board_serial_overruns();
  if (ovr != a->overruns_seen) {
    a->st.overruns = ovr;
    a->overruns_seen = ovr;
    send_error(a, HIL_E_OVERRUN, 0);
  }
  while (budget-- > 0u && (n = board_serial_read(buf, sizeof buf)) > 0u) {
    for (i = 0; i < n; ++i) {
      hil_frame_t f;
      int r = hil_decoder_feed(&a->dec, buf[i], &f);
      if (r == HIL_DEC_FRAME) {
        on_frame(a, &f);
      } else if (r == HIL_DEC_ERROR) {
        a->st.last_error = a->dec.last_error;
      }
    }
  }
  sync_decoder_stats(a); /* after any answer: off the critical path */
}

static void update_clock(fw_app_t *a) {
  uint32_t d, ms = 0;
  uint16_t r;
  a->now_us = board_micros();
  d = a->now_us - a->prev_us;
  a->prev_us = a->now_us;
  if (d >= 60000u) { /* rare (long stall): one division */
    ms = d / 1000u;
    d %= 1000u;
  }
  /* usual case, d < 60 ms: no 32-bit division on the AVR; the ms are
   * counted in registers (the loop runs once per ms since the last pass,
   * tens of times when the loop slept) and uptime is stored once */
  r = (uint16_t)(a->up_rem_us + (uint16_t)d);
  while (r >= 1000u) {
    r = (uint16_t)(r - 1000u);
    ++ms;
  }
  a->up_rem_us = r;
  a->up_ms += ms;
}

static void check_stale(fw_app_t *a) {
  if (a->stale || !a->ever_data) return;
  if (elapsed(a, &a->last_data_us, fw_app_stale_timeout_us(a))) {
    a->stale = 1;
    stop_servos();
    SAT16_INC(a->st.stale_stops);
    send_error(a, HIL_E_STALE, a->stale_periods);
  }
}

#if ECHORIG_FW_ROBOT
static void robot_sensors(fw_app_t *a) {
  uint8_t levels, buf[16];
  uint32_t t;
  uint16_t n, i;
  while (board_sonar_poll_edge(&levels, &t)) fw_sonar_edge(&a->sonar, levels, t);
  fw_sonar_tick(&a->sonar, board_micros());
  {
    uint8_t m = fw_sonar_due(&a->sonar, board_micros());
    if (m) fw_sonar_fired(&a->sonar, m, board_sonar_trigger(m));
  }
  while ((n = board_compass_read(buf, sizeof buf)) > 0u) {
    for (i = 0; i < n; ++i)
      if (fw_compass_feed(&a->compass, buf[i])) data_arrived(a);
  }
}

static void robot_control(fw_app_t *a) {
  wf_input_t in;
  if ((int32_t)(a->now_us - a->next_step_us) < 0) return;
  a->next_step_us += (uint32_t)a->period_ms * (uint32_t)1000u;
  if ((int32_t)(a->now_us - a->next_step_us) >= 0) /* fell behind */
    a->next_step_us = a->now_us + (uint32_t)a->period_ms * (uint32_t)1000u;
  in.tick = a->robot_tick++;
  fw_sonar_take(&a->sonar, in.echo_us);
  in.azimuth_ddeg = a->compass.azimuth_ddeg;
  board_encoders_read(&in.left_ticks, &in.right_ticks);
  if (a->stale || !a->ever_data || a->pending_parts) {
    stop_servos(); /* no heading yet / any more: stay stopped */
    return;
  }
  step(a, &in);
  apply_servos(a); /* the PWM first, then the bookkeeping */
  step_update(a, &in);
  send_command(a, 0); /* telemetry */
}
#endif

void fw_app_init(fw_app_t *a, uint8_t board_kind) {
  uint8_t *p = (uint8_t *)a;
  uint16_t i;
  for (i = 0; i < sizeof *a; ++i) p[i] = 0;
  stop_servos();
  hil_decoder_init(&a->dec);
  wf_params_default(&a->params);
  wf_init(&a->wf, &a->params);
  wf_output_stop(&a->last.out);
  a->board_kind = board_kind;
  a->reset_cause = board_reset_cause();
  a->period_ms = FW_DEFAULT_PERIOD_MS;
  a->stale_periods = FW_DEFAULT_STALE_PERIODS;
  a->stale = 0;
  a->overruns_seen = board_serial_overruns();
  a->now_us = board_micros();
  a->prev_us = a->now_us;
  stamp(a, &a->last_status_us);
  /* the first HELLO is answered at once */
  a->last_hello_us = (uint32_t)(a->now_us - (uint32_t)FW_HELLO_MIN_INTERVAL_US);
#if ECHORIG_FW_ROBOT
  fw_sonar_init(&a->sonar, 0, 0, 0); /* the default grouped schedule */
  fw_compass_init(&a->compass);
  a->next_step_us = a->now_us;
#endif
  send_boot(a);
}

void fw_app_poll(fw_app_t *a) {
  board_watchdog_kick();
  /* the link first: a frame that just ended is answered before anything
   * else (no handler needs this pass's clock: the stale timer restart and
   * the HELLO answer come after update_clock below) */
  read_link(a);
#if ECHORIG_FW_ROBOT
  robot_sensors(a);
#endif
  update_clock(a);
  if (a->data_pass) { /* a SENSOR arrived in this pass */
    a->data_pass = 0;
    data_arrived(a);
  }
  check_stale(a);
#if ECHORIG_FW_ROBOT
  robot_control(a);
#endif
  /* BOOT: in answer to HELLO, at most one per FW_HELLO_MIN_INTERVAL_US (a
   * HELLO inside it is answered when it has passed: one BOOT for any number
   * of HELLOs in between, so a HELLO flood can neither saturate the TX line
   * nor starve the loop); else every FW_BOOT_REPEAT_US until PARAMS apply */
  if (a->hello_pending ? elapsed(a, &a->last_hello_us, FW_HELLO_MIN_INTERVAL_US)
                       : (!(a->st.flags & HIL_FLAG_PARAMS_SET) &&
                          elapsed(a, &a->last_boot_us, FW_BOOT_REPEAT_US))) {
    if (a->hello_pending) stamp(a, &a->last_hello_us);
    a->hello_pending = 0;
    send_boot(a);
  }
  if (elapsed(a, &a->last_status_us, FW_STATUS_PERIOD_US)) send_status(a);
}

uint32_t fw_app_idle_budget_us(const fw_app_t *a) {
#if ECHORIG_FW_ROBOT
  (void)a;
  return 500u; /* sonar edges and compass bytes: poll often */
#else
  (void)a;
  /* the board sleeps until a frame is complete: the loop still wakes this
   * often for its own timers (watchdog, stale stop, BOOT, STATUS, a HELLO
   * answer held back by its rate limit) */
  return FW_IDLE_MAX_US;
#endif
}
