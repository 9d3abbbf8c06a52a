/* echorig firmware: the portable application (main loop body).
 *
 * Runs the control core (wf_step) behind the HIL wire protocol
 * (echorig/hil/protocol.h), on top of the board boundary (board.h):
 *   - HIL mode (default): SENSOR(tick k) in -> wf_step -> servos + COMMAND(k)
 *   - robot mode (compile definition ECHORIG_FW_ROBOT=1): own sensors
 *     (SRF05 schedule, compass on USART1, encoders), one wf_step every
 *     control period, COMMAND/STATUS as telemetry on the host link.
 * Safety: starts stopped (1500 us) and announces itself with BOOT (reset
 * cause); no SENSOR (robot mode: no compass heading) for stale_periods
 * control periods -> servos at 1500 us until data returns; the main loop
 * kicks the hardware watchdog, so a hang resets the MCU.
 * Test build (compile definition ECHORIG_FW_TEST_HANG=<tick>): a SENSOR
 * frame with that tick makes the firmware spin forever without kicking the
 * watchdog.
 *
 * One fw_app_t (about 340 bytes) is owned by main() as a static; nothing
 * else keeps state. */
#ifndef ECHORIG_FW_APP_H
#define ECHORIG_FW_APP_H

#include <stdint.h>

#include "echorig/control/wallfollow.h"
#include "echorig/hil/protocol.h"
#ifndef ECHORIG_FW_ROBOT
#define ECHORIG_FW_ROBOT 0
#endif
#if ECHORIG_FW_ROBOT
#include "echorig/fw/fw_compass.h"
#include "echorig/fw/fw_sonar.h"
#endif

#ifdef __cplusplus
extern "C" {
#endif

#define FW_VERSION_MAJOR 1u
#define FW_VERSION_MINOR 0u
#define FW_VERSION_PATCH 0u

#define FW_DEFAULT_PERIOD_MS 100u   /* scenario default control_period */
#define FW_DEFAULT_STALE_PERIODS 5u /* 5 x 100 ms = sensor_timeout_s 0.5 */
#define FW_BOOT_REPEAT_US 1000000UL   /* BOOT every 1 s until PARAMS applied */
#define FW_STATUS_PERIOD_US 1000000UL /* STATUS heartbeat */
#define FW_TX_DEADLINE_US 20000UL     /* give up a frame after 20 ms */
/* HIL mode: the longest idle sleep without a frame, i.e. how late the
 * stale stop, BOOT, STATUS and a rate-limited HELLO answer may come (by
 * one more 5 ms time-base period at most); the watchdog is kicked far
 * inside its ~0.26 s timeout. */
#define FW_IDLE_MAX_US 20000UL
/* BOOT answers to HELLO at most this often (a HELLO flood gets one BOOT per
 * interval; a HELLO inside it is answered when it has passed). 40 ms keeps
 * the answers to a HELLO every control period (>= 50 ms in the tests,
 * lockstep) immediate while a flood costs <= 500 B/s of the MCU -> PC line
 * (20-byte BOOT every 40 ms: 4 % at 115200 baud). */
#define FW_HELLO_MIN_INTERVAL_US 40000UL
/* Received bytes decoded per main-loop pass at most (a multiple of 16; more
 * than 4 longest frames, so a whole PARAMS load fits in one pass): however
 * fast bytes arrive, every pass ends (256 bytes take 22 ms at 115200 baud)
 * and the next one kicks the watchdog; the rest waits in the board's
 * receive buffer. */
#define FW_RX_BUDGET 256u

/* Bits of fw_app_t.pending_parts. */
#define FW_PART_SCALARS 0x01u
#define FW_PART_LEFT 0x02u
#define FW_PART_RIGHT 0x04u
#define FW_PART_EXT 0x08u /* optional: the parameters beyond the paper */
#define FW_PART_REQUIRED (FW_PART_SCALARS | FW_PART_LEFT | FW_PART_RIGHT)

typedef struct {
  hil_decoder_t dec;
  wf_params_t params;  /* active parameters (PARAMS parts land here) */
  wf_state_t wf;
  hil_command_t last;  /* last COMMAND sent (for repeats) */
  hil_status_t st;     /* counters reported in STATUS */
  uint8_t pending_parts; /* FW_PART_* received since the last APPLY; while
                            nonzero the firmware is stopped ("loading") */
  uint8_t have_last;     /* a tick was stepped since start/APPLY */
  uint8_t stale;         /* 1: stopped for lack of data */
  uint8_t ever_data;     /* 1: some SENSOR (robot: heading) has arrived */
  uint8_t reset_cause;   /* HIL_RESET_* */
  uint8_t board_kind;    /* HIL_BOARD_* */
  uint16_t period_ms;    /* control period */
  uint8_t stale_periods; /* stale stop after this many periods */
  uint16_t overruns_seen; /* board_serial_overruns() already reported */
  uint32_t now_us;       /* board_micros() of this pass */
  uint32_t last_data_us; /* last SENSOR (robot: compass heading) */
  uint32_t last_boot_us, last_status_us;
  uint32_t last_hello_us; /* last BOOT sent in answer to HELLO */
  uint8_t hello_pending;  /* 1: a HELLO waits for its BOOT (rate limit) */
  uint8_t data_pass;      /* 1: a SENSOR arrived in this main-loop pass */
  uint32_t up_ms;        /* uptime */
  uint16_t up_rem_us;
  uint32_t prev_us;
#if ECHORIG_FW_ROBOT
  fw_sonar_t sonar;
  fw_compass_t compass;
  uint32_t next_step_us; /* next control tick */
  uint32_t robot_tick;
#endif
} fw_app_t;

/* Initialise after board_init(): defaults (wf_params_default, period 100
 * ms, 5 stale periods), servos at 1500 us, sends BOOT with the reset cause.
 * board_kind is HIL_BOARD_ATMEGA162 or HIL_BOARD_POSIX. */
void fw_app_init(fw_app_t *a, uint8_t board_kind);

/* One pass of the main loop: kick the watchdog, read and handle the host
 * link, run the safety and periodic frames (and robot-mode sensors). Never
 * blocks longer than FW_TX_DEADLINE_US. */
void fw_app_poll(fw_app_t *a);

/* The longest the main loop may sleep before the next fw_app_poll (us). */
uint32_t fw_app_idle_budget_us(const fw_app_t *a);

/* Stale stop timeout in us (period_ms * stale_periods * 1000). */
uint32_t fw_app_stale_timeout_us(const fw_app_t *a);

#ifdef __cplusplus
}
#endif

#endif
