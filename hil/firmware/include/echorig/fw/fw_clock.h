/* echorig firmware: clock constants and the exact integer conversions
 * between microseconds and timer ticks. Portable (host-tested); the
 * ATmega162 board uses them for Timer1 (servo PWM) and Timer3 (time base).
 *
 * F_CPU = 14.7456 MHz (crystal): USART 115200 baud exact (UBRR = 7, U2X = 0),
 * 9600 baud exact (UBRR = 95). Timers 1 and 3 run at F_CPU / 8 =
 * 1.8432 MHz: one tick = 0.54253 us (625/1152 us). */
#ifndef ECHORIG_FW_CLOCK_H
#define ECHORIG_FW_CLOCK_H

#include <stdint.h>

#define FW_F_CPU_HZ 14745600UL
#define FW_TIMER_PRESCALE 8UL
#define FW_TIMER_HZ (FW_F_CPU_HZ / FW_TIMER_PRESCALE) /* 1843200 */
/* us -> ticks = us * 1152 / 625 exactly (1843200 / 1e6 reduced). */
#define FW_TICKS_NUM 1152UL
#define FW_TICKS_DEN 625UL
#define FW_SERVO_PERIOD_US 20000UL
#define FW_SERVO_PERIOD_TICKS 36864UL /* 20000 * 1152 / 625, exact */
#define FW_HOST_BAUD 115200UL
#define FW_COMPASS_BAUD 9600UL

/* Timer ticks (F_CPU/8) nearest to us; valid for us <= 3.7e6. */
static inline uint32_t fw_us_to_ticks(uint32_t us) {
  return (uint32_t)((us * FW_TICKS_NUM + FW_TICKS_DEN / 2u) / FW_TICKS_DEN);
}

/* Whole microseconds in ticks (rounded down); valid for ticks <= 6.8e6. */
static inline uint32_t fw_ticks_to_us(uint32_t ticks) {
  return (uint32_t)((ticks * FW_TICKS_DEN) / FW_TICKS_NUM);
}

/* Time base period: 9216 ticks = exactly 5000 us (Timer3 CTC, TOP 9215). */
#define FW_TB_PERIOD_TICKS 9216u
#define FW_TB_PERIOD_US 5000u

/* us within a time-base period for t < FW_TB_PERIOD_TICKS ticks, exact
 * floor(t * 625 / 1152) without a 32-bit division (AVR-cheap):
 * floor(x / 1152) = floor(floor(x / 128) / 9), and floor(y / 9) =
 * (y * 58255) >> 19 for y < 74898 (here y < 45000). */
static inline uint16_t fw_tb_ticks_to_us(uint16_t t) {
  /* >> 7 as << 1 then >> 8, >> 19 as >> 16 then >> 3: avr-gcc turns
   * shifts by whole bytes into register moves but any other 32-bit shift
   * into a loop of one bit per pass */
  uint16_t y = (uint16_t)((((uint32_t)t * FW_TICKS_DEN) << 1) >> 8);
  return (uint16_t)((uint16_t)(((uint32_t)y * 58255UL) >> 16) >> 3);
}

/* The same in eighths of a us, floor(t * 625 / 144), for the echo edges:
 * timed in these units, a width is rounded once instead of floored twice.
 * A 32-bit division (main loop only, once per edge). */
static inline uint32_t fw_tb_ticks_to_e8(uint16_t t) { return (uint32_t)t * 625u / 144u; }

/* UBRR for a baud rate, normal speed (U2X = 0), rounded. */
#define FW_UBRR(baud) ((FW_F_CPU_HZ + 8UL * (baud)) / (16UL * (baud)) - 1UL)

#endif
