/* echorig firmware: the board boundary.
 *
 * Everything above this interface (fw_app.c, fw_sonar.c, fw_compass.c, the
 * protocol codec and the control core) is portable C99 that builds for the
 * host and for avr-gcc. Exactly one implementation is linked into a program:
 *   board_atmega162.c  the real chip (the ONLY file with registers and ISRs)
 *   board_posix.c      the host: the serial link is a file descriptor
 *                      (pty or serial device), time from CLOCK_MONOTONIC
 *   tests' fake board  scripted time and bytes for the unit tests
 *
 * Ownership: the board owns all hardware state; callers pass buffers they
 * own and the board copies. Every function is non-blocking unless stated.
 */
#ifndef ECHORIG_FW_BOARD_H
#define ECHORIG_FW_BOARD_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Reset cause bits: the ATmega162's MCUCSR bit layout, also used by the
 * other boards. More than one bit can be set (e.g. power-on + brown-out). */
#define BOARD_RESET_POWER_ON 0x01u /* PORF */
#define BOARD_RESET_EXTERNAL 0x02u /* EXTRF: reset pin */
#define BOARD_RESET_BROWN_OUT 0x04u /* BORF */
#define BOARD_RESET_WATCHDOG 0x08u /* WDRF: the hardware watchdog fired */
#define BOARD_RESET_JTAG 0x10u     /* JTRF */
#define BOARD_RESET_SOFTWARE 0x80u /* host board: the process started */

#define BOARD_SONAR_COUNT 6u
#define BOARD_SERVO_MIN_US 1300u /* hardware clamp of board_servo_set_us */
#define BOARD_SERVO_MAX_US 1700u

/* Bring up the board: clocks/timers, servos at 1500 us (stopped), serial
 * link(s), watchdog armed, interrupts on. Captures and clears the reset
 * cause first. Call once, before anything else. */
void board_init(void);

/* The reset cause captured by board_init (BOARD_RESET_* bits). */
uint8_t board_reset_cause(void);

/* Free-running time in microseconds since board_init; wraps after 2^32 us
 * (71.6 min): compare with (uint32_t)(a - b). Safe to call from anywhere. */
uint32_t board_micros(void);

/* Servo pulse widths in us, applied from the next 20 ms PWM frame on.
 * Clamped to [BOARD_SERVO_MIN_US, BOARD_SERVO_MAX_US]. */
void board_servo_set_us(uint16_t left_us, uint16_t right_us);

/* Host link (USART0 on the chip). read: copies up to max received bytes
 * into buf, returns the count (0 = nothing). write: queues up to n bytes,
 * returns how many were accepted (the rest must be retried or dropped). */
uint16_t board_serial_read(uint8_t *buf, uint16_t max);
uint16_t board_serial_write(const uint8_t *buf, uint16_t n);
/* Bytes that can be queued right now without loss. */
uint16_t board_serial_tx_free(void);
/* Received bytes lost so far (UART data overrun or receive buffer full),
 * cumulative since board_init, saturating at 0xFFFF. */
uint16_t board_serial_overruns(void);

/* Restart the hardware watchdog timeout. */
void board_watchdog_kick(void);

/* Nothing to do until work arrives or max_us (<= 60 ms) have passed: the
 * host blocks in poll() until a byte arrives; the chip (max_us >= 5000)
 * sleeps in idle mode through interrupts that bring no work and returns
 * when a frame delimiter (or half a receive buffer) has arrived or max_us
 * have passed, at the next 5 ms time-base tick after them; shorter budgets
 * return at once (busy polling). */
void board_idle(uint32_t max_us);

/* Cumulative wheel encoder counts (robot mode; 0 on boards without). */
void board_encoders_read(int32_t *left, int32_t *right);

/* Robot mode, SRF05 sonars. trigger: a 10 us high pulse on the trigger pin
 * of every sonar whose bit is set in mask (bit i = U(i+1)); returns the
 * board_micros() time of the trigger's falling edge.
 * poll_edge: the next captured change of the echo pins, oldest first:
 * returns 1 and fills levels (bit i = echo pin of U(i+1) after the change)
 * and t_e8 (the time of the change in eighths of a us on board_micros()'s
 * scale: board_micros() x 8 + fraction, wrapping with it), or 0 when none
 * is pending. */
uint32_t board_sonar_trigger(uint8_t mask);
uint8_t board_sonar_poll_edge(uint8_t *levels, uint32_t *t_e8);

/* Robot mode, compass link (USART1): received bytes, like serial_read. */
uint16_t board_compass_read(uint8_t *buf, uint16_t max);

#ifdef __cplusplus
}
#endif

#endif
