/* echorig-avr: an ATmega162 core for simavr 1.6, declared from simavr's
 * public API and the ATmega162 datasheet / avr-libc's iom162.h.
 *
 * simavr ships no ATmega162 and Debian's libsimavr-dev does not install
 * the core templates, so the chip is declared here: ports A-E, USART0/1
 * (with the URSEL-shared UBRRnH/UCSRnC register handled in the core),
 * Timers 0-3, INT0-2 and the two pin-change groups, watchdog, EEPROM,
 * signature 1E 94 04, 16 KB flash, 1 KB SRAM at 0x100, 512 B EEPROM.
 *
 * All addresses in this header are data-space addresses (I/O + 0x20). */
#ifndef ECHORIG_AVR_M162_CORE_H
#define ECHORIG_AVR_M162_CORE_H

#include <stdint.h>

#include <sim_avr.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The MCU name the core answers to (simavr's avr_t.mmcu). */
#define ECHORIG_M162_NAME "atmega162"

/* Memory map (bytes). */
#define ECHORIG_M162_FLASHEND 0x3FFFu /* 16 KB flash */
#define ECHORIG_M162_RAMSTART 0x100u
#define ECHORIG_M162_RAMEND 0x4FFu /* 1 KB internal SRAM */
#define ECHORIG_M162_E2END 0x1FFu  /* 512 B EEPROM */
#define ECHORIG_M162_IOEND 0xFFu

/* A few registers the emulator and the tests look at (data space). */
#define ECHORIG_M162_MCUCSR 0x54u
#define ECHORIG_M162_UCSR0A 0x2Bu
#define ECHORIG_M162_UDR0 0x2Cu

/* Allocates and returns a new, not yet initialised ATmega162 avr_t; pass it
 * to avr_init(). Free it with avr_terminate() + free(). NULL on OOM. */
avr_t *echorig_m162_make(void);

/* The simavr "kind" (names "atmega162", "m162") for code that wants it. */
extern const avr_kind_t echorig_m162_kind;

/* Number of resets (power-on excluded) the core has gone through since
 * avr_init: watchdog resets and explicit avr_reset() calls. */
uint32_t echorig_m162_reset_count(const avr_t *avr);
/* The same counter's address, for a run loop that checks it after every
 * instruction without a call. */
const uint32_t *echorig_m162_reset_counter(const avr_t *avr);

/* Installs a sleep hook that never waits and counts the cycles a sleeping
 * core skips; echorig_m162_slept_cycles() returns their sum (all resets
 * included). */
void echorig_m162_count_sleep(avr_t *avr);
uint64_t echorig_m162_slept_cycles(const avr_t *avr);

/* The baud timing the core currently uses for USART n (0 or 1): emulated CPU
 * cycles per character frame (start + data + parity if enabled + stop bits)
 * and the UBRR value. Returns 0 on success, -1 for a bad n. */
int echorig_m162_uart_timing(const avr_t *avr, int n,
                             uint64_t *cycles_per_frame, uint16_t *ubrr);

/* The UART instance n (0 or 1) as simavr's opaque io name character ('0' or
 * '1'), for AVR_IOCTL_UART_GETIRQ(). */
#define ECHORIG_M162_UART_NAME(n) ((char)('0' + (n)))

#ifdef __cplusplus
}
#endif

#endif
