/* echorig firmware: the ATmega162 board. The ONLY file with registers and
 * interrupt service routines; everything else talks to board.h.
 *
 * Pin map (see hil/firmware/README.md):
 *   PD5 OC1A  left servo PWM     PE2 OC1B  right servo PWM  (Timer1 mode 14)
 *   PB0 T0    left encoder  (Timer0 clocked by T0, rising edge)
 *   PD2 INT0  right encoder (external interrupt, rising edge)
 *   PD0/PD1   RXD0/TXD0 host link 115200 8N1
 *   PB2/PB3   RXD1/TXD1 compass 9600 8N1 (robot mode)
 *   PC0..PC5  SRF05 trigger U1..U6 (robot mode; JTAG disabled by JTD)
 *   PA0..PA5  SRF05 echo U1..U6 (PCINT0..5, robot mode)
 * Timers: Timer1 fast PWM, TOP = ICR1 = 36863 (20 ms at F_CPU/8), OCR1A/B =
 * pulse ticks - 1 (the pin is high for OCR1x + 1 ticks); Timer3 CTC mode 4
 * (TOP = OCR3A = 9215) at F_CPU/8 = the time base, compare-A interrupt
 * every 5 ms (also the longest idle sleep); watchdog ~0.26 s (WDP2).
 */
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/sleep.h>
#include <avr/wdt.h>
#include <util/delay.h>

#include "echorig/fw/board.h"
#include "echorig/fw/fw_clock.h"

#ifndef ECHORIG_FW_ROBOT
#define ECHORIG_FW_ROBOT 0
#endif

#if F_CPU != 14745600UL
#error "F_CPU must be 14745600 (fw_clock.h)"
#endif

#ifdef ECHORIG_FW_SIMAVR_SECTION
/* Tells simavr-based loaders the MCU and clock (a non-loaded section). */
#include <avr_mcu_section.h>
#undef _MMCU_ /* keep the tags through LTO and --gc-sections */
#define _MMCU_ __attribute__((used, section(".mmcu")))
AVR_MCU(F_CPU, "atmega162");
#endif

/* ------------------------------------------------------------ reset cause */
/* MCUCSR survives reset; read and clear it (and stop a watchdog left
 * running) before the C runtime starts. */
static uint8_t reset_cause_raw __attribute__((section(".noinit")));
void board_early_init(void) __attribute__((naked, used, section(".init3")));
void board_early_init(void) {
  reset_cause_raw = MCUCSR;
  MCUCSR = 0;
  wdt_disable();
}

/* ------------------------------------------------------------ time base */
/* Timer3 in CTC mode (mode 4, TOP = OCR3A = 9215) at F_CPU/8: one compare
 * interrupt every 9216 ticks = exactly 5 ms. board_micros() = us at the
 * last interrupt + TCNT3 * 625 / 1152, computed without a 32-bit division:
 * floor(x / 1152) = floor(floor(x / 128) / 9) and floor(y / 9) =
 * (y * 7282) >> 16 exactly for y < 5625. */
static volatile uint32_t t3_base_us; /* us at the last compare interrupt */

/* Robot mode: the echo edges' timestamps must not wait for another
 * handler, so every other handler lets the pin-change interrupt in at
 * once. Flag-cleared sources (timers, INT0) simply run with interrupts on
 * (ISR_NOBLOCK); a level-triggered USART source is masked first and
 * unmasked on the way out (NESTING_ISR), or it would re-enter itself. HIL
 * mode has no echoes and keeps plain handlers. */
#if ECHORIG_FW_ROBOT
#define EDGE_FAIR ISR_NOBLOCK
#define NESTING_ISR(vect, reg, bit, body)                                    \
  void body(void) __attribute__((signal, used, externally_visible));        \
  ISR(vect, ISR_NAKED) {                                                     \
    __asm__ __volatile__("cbi %0, %1\n\tsei\n\tjmp " #body ::"I"(_SFR_IO_ADDR(reg)), \
                         "I"(bit));                                          \
  }                                                                          \
  void body(void)
/* The source is unmasked with interrupts still on (one sbi: the USART
 * control registers are in the bit-addressable I/O space), as the body's
 * last statement. A cli here would hold every edge off for the whole
 * epilogue (its register pops and reti); unmasked early, a byte already
 * waiting enters at once, but only after this body is done with the ring,
 * and each such entry consumes that byte, so the nesting is one deep. */
#define NESTING_END(reg, bit) \
  do {                        \
    reg |= (uint8_t)(1 << (bit)); \
  } while (0)
#else
#define EDGE_FAIR ISR_BLOCK
#define NESTING_ISR(vect, reg, bit, body) ISR(vect)
#define NESTING_END(reg, bit) \
  do {                        \
  } while (0)
#endif

ISR(TIMER3_COMPA_vect, EDGE_FAIR) { t3_base_us += FW_TB_PERIOD_US; }

/* TCNT3 with interrupts off for its two byte reads only (a handler reading
 * it in between would overwrite the high byte latched in TEMP). */
static inline __attribute__((always_inline)) uint16_t tcnt3(void) {
  uint8_t sreg = SREG;
  uint16_t t;
  cli();
  t = TCNT3;
  SREG = sreg;
  return t;
}

/* The time base's state (main-loop context only), without holding
 * interrupts off: t3_base_us changes only in its handler, which always
 * changes the low byte (+5000 = +0x1388), so a read that a handler
 * interrupted is seen and repeated. A compare match not yet serviced with
 * TCNT3 already past it counts. */
typedef struct {
  uint32_t base; /* us at the last compare (wrap included) */
  uint16_t t;    /* TCNT3 */
} tb_raw_t;

static void tb_read(tb_raw_t *r) {
  uint8_t pending;
#if ECHORIG_FW_ROBOT
  do {
    r->base = t3_base_us;
    r->t = tcnt3();
    pending = (uint8_t)(ETIFR & (1 << OCF3A));
  } while ((uint8_t)r->base != *(volatile uint8_t *)&t3_base_us);
#else /* no echoes to keep waiting: a few cycles with interrupts off */
  uint8_t sreg = SREG;
  cli();
  r->t = TCNT3;
  r->base = t3_base_us;
  pending = (uint8_t)(ETIFR & (1 << OCF3A));
  SREG = sreg;
#endif
  if (pending && r->t < (FW_TB_PERIOD_TICKS / 2u)) r->base += FW_TB_PERIOD_US;
}

uint32_t board_micros(void) {
  tb_raw_t r;
  tb_read(&r);
  return r.base + fw_tb_ticks_to_us(r.t);
}

/* ------------------------------------------------------------ host link */
/* Ring sizes, powers of two. The PC sends one frame at a time (SENSOR, or
 * a PARAMS part stop-and-wait, <= 57 bytes); robot mode only gets PARAMS. */
#if ECHORIG_FW_ROBOT
#define RX_SIZE 32u
#else
#define RX_SIZE 64u
#endif
#define TX_SIZE 32u
static volatile uint8_t rx_buf[RX_SIZE], tx_buf[TX_SIZE];
static volatile uint8_t rx_head, rx_tail, tx_head, tx_tail;
static volatile uint16_t rx_lost;
/* Set by the RX handler when the main loop has work: a frame delimiter
 * stored (a frame may be complete), and every half ring of bytes stored (a
 * long run without one is drained long before the ring overflows).
 * Cleared by board_idle as it returns, with interrupts off, so none is
 * lost: the pass that follows reads every byte stored before (its budget,
 * FW_RX_BUDGET, is larger than the ring). */
static volatile uint8_t rx_wake;

NESTING_ISR(USART0_RXC_vect, UCSR0B, RXCIE0, __vector_nesting_usart0_rx) {
  uint8_t st = UCSR0A;
  uint8_t b = UDR0;
  uint8_t next = (uint8_t)((rx_head + 1u) & (RX_SIZE - 1u));
  if ((st & (1 << DOR0)) && rx_lost != 0xFFFFu) ++rx_lost;
  if (next == rx_tail) {
    if (rx_lost != 0xFFFFu) ++rx_lost;
  } else {
    rx_buf[rx_head] = b;
    rx_head = next;
    if (b == 0u || !(next & (RX_SIZE / 2u - 1u))) rx_wake = 1;
  }
  NESTING_END(UCSR0B, RXCIE0);
}

NESTING_ISR(USART0_UDRE_vect, UCSR0B, UDRIE0, __vector_nesting_usart0_udre) {
  if (tx_tail == tx_head) {
    UCSR0B &= (uint8_t)~(1 << UDRIE0);
    return;
  }
  UDR0 = tx_buf[tx_tail];
  tx_tail = (uint8_t)((tx_tail + 1u) & (TX_SIZE - 1u));
  NESTING_END(UCSR0B, UDRIE0);
}

uint16_t board_serial_read(uint8_t *buf, uint16_t max) {
  uint16_t n = 0;
  while (n < max && rx_tail != rx_head) {
    buf[n++] = rx_buf[rx_tail];
    rx_tail = (uint8_t)((rx_tail + 1u) & (RX_SIZE - 1u));
  }
  return n;
}

uint16_t board_serial_tx_free(void) {
  return (uint16_t)((tx_tail - tx_head - 1u) & (TX_SIZE - 1u));
}

uint16_t board_serial_write(const uint8_t *buf, uint16_t n) {
  uint16_t i = 0;
  if (n == 0u) return 0;
  /* Line idle and nothing queued: the first byte goes straight into UDR0
   * (no wait for the UDRE interrupt), the rest follows from the ring. The
   * UDRE ISR only ever sends from the ring, so the order is kept. */
  if (tx_head == tx_tail && (UCSR0A & (1 << UDRE0))) {
    UDR0 = buf[0];
    i = 1;
  }
  while (i < n) {
    uint8_t next = (uint8_t)((tx_head + 1u) & (TX_SIZE - 1u));
    if (next == tx_tail) break;
    tx_buf[tx_head] = buf[i++];
    tx_head = next;
  }
  if (tx_head != tx_tail) UCSR0B |= (uint8_t)(1 << UDRIE0);
  return i;
}

uint16_t board_serial_overruns(void) {
  uint16_t v;
#if ECHORIG_FW_ROBOT
  do {
    v = rx_lost;
  } while (v != rx_lost); /* changed by the RX handler meanwhile */
#else
  cli();
  v = rx_lost;
  sei();
#endif
  return v;
}

/* ------------------------------------------------------------ servos */
/* OCR1x for a pulse of us (1 <= us <= 1820; callers clamp to 1300..1700):
 * fw_us_to_ticks(us) - 1 = floor((us * 1152 + 312) / 625) - 1, without the
 * 32-bit division (~600 cycles each on the AVR). floor(x / 32) = us * 36 + 9
 * (16 bits), times 3355 / 2^16 (~ 32 / 625) gives the quotient or one less;
 * one exact correction step on the 16-bit remainder. Checked against
 * fw_us_to_ticks for every us in 1..1820 (exhaustively, on the host). */
static uint16_t us_to_ocr(uint16_t us) {
  uint16_t y = (uint16_t)(us * 36u + 9u);
  uint16_t q = (uint16_t)(((uint32_t)y * 3355u) >> 16);
  /* remainder x - q * 625 is in [0, 1250): exact in 16-bit wrap-around */
  uint16_t r = (uint16_t)((uint16_t)(us * 1152u) + 312u - (uint16_t)(q * 625u));
  if (r >= 625u) ++q;
  return (uint16_t)(q - 1u);
}

void board_servo_set_us(uint16_t left_us, uint16_t right_us) {
  if (left_us < BOARD_SERVO_MIN_US) left_us = BOARD_SERVO_MIN_US;
  if (left_us > BOARD_SERVO_MAX_US) left_us = BOARD_SERVO_MAX_US;
  if (right_us < BOARD_SERVO_MIN_US) right_us = BOARD_SERVO_MIN_US;
  if (right_us > BOARD_SERVO_MAX_US) right_us = BOARD_SERVO_MAX_US;
  {
    /* fast PWM: the pin is high from BOTTOM through the compare match,
     * i.e. OCR1x + 1 timer ticks */
    uint16_t a = us_to_ocr(left_us);
    uint16_t b = us_to_ocr(right_us);
    /* 16-bit writes go through Timer1's TEMP register, which no handler
     * touches: no need to hold interrupts off */
    OCR1A = a; /* double-buffered: takes effect at the next BOTTOM */
    OCR1B = b;
  }
}

/* ------------------------------------------------------------ encoders */
static volatile uint32_t enc_left_hi; /* Timer0 overflows << 8 */
static volatile uint32_t enc_right;

ISR(TIMER0_OVF_vect, EDGE_FAIR) { enc_left_hi += 256u; }
ISR(INT0_vect, EDGE_FAIR) { ++enc_right; }

/* Without holding interrupts off: each handler changes one byte that is
 * always re-read (the second byte of enc_left_hi, the low byte of
 * enc_right), so a read a handler interrupted is repeated. */
void board_encoders_read(int32_t *left, int32_t *right) {
  uint8_t t, ovf;
  uint32_t hi, r;
  do {
    hi = enc_left_hi;
    t = TCNT0;
    ovf = (uint8_t)(TIFR & (1 << TOV0));
  } while ((uint8_t)(hi >> 8) != ((volatile uint8_t *)&enc_left_hi)[1]);
  if (ovf && t < 0x80u) hi += 256u; /* overflow not yet counted */
  do {
    r = enc_right;
  } while ((uint8_t)r != *(volatile uint8_t *)&enc_right);
  *left = (int32_t)(hi + t);
  *right = (int32_t)r;
}

/* ------------------------------------------------------------ sonars */
#if ECHORIG_FW_ROBOT
#define EDGE_SIZE 8u
static volatile uint8_t edge_lv[EDGE_SIZE];
static volatile uint16_t edge_t[EDGE_SIZE]; /* TCNT3 at the edge */
static volatile uint8_t edge_head, edge_tail;

/* The edge's time first: TCNT3 (exact to the timer tick; the constant
 * entry latency cancels in a width), then the pins. No other state is
 * read, so a handler this one interrupts can never tear anything. */
ISR(PCINT0_vect) {
  uint16_t t = TCNT3;
  uint8_t lv = (uint8_t)(PINA & 0x3Fu);
  uint8_t h = edge_head;
  uint8_t next = (uint8_t)((h + 1u) & (EDGE_SIZE - 1u));
  if (next == edge_tail) return; /* full: the ping times out */
  edge_lv[h] = lv;
  edge_t[h] = t;
  edge_head = next;
}

uint32_t board_sonar_trigger(uint8_t mask) {
  uint32_t t;
  mask &= 0x3Fu;
  PORTC |= mask;
  _delay_us(10);
  PORTC &= (uint8_t)~mask;
  t = board_micros();
  return t;
}

/* The edge's period of the time base: the current one if its TCNT3 is not
 * past the current TCNT3, else the one before. Edges are polled every
 * main-loop pass, well within the 5 ms period. Single producer (the
 * handler moves edge_head), single consumer (this, edge_tail): no lock. */
uint8_t board_sonar_poll_edge(uint8_t *levels, uint32_t *t_e8) {
  tb_raw_t now;
  uint16_t t;
  uint8_t tail = edge_tail;
  if (tail == edge_head) return 0;
  *levels = edge_lv[tail];
  t = edge_t[tail];
  edge_tail = (uint8_t)((tail + 1u) & (EDGE_SIZE - 1u));
  tb_read(&now);
  if (t > now.t) now.base -= FW_TB_PERIOD_US;
  *t_e8 = (now.base << 3) + fw_tb_ticks_to_e8(t);
  return 1;
}

#define CRX_SIZE 16u
static volatile uint8_t crx_buf[CRX_SIZE];
static volatile uint8_t crx_head, crx_tail;

NESTING_ISR(USART1_RXC_vect, UCSR1B, RXCIE1, __vector_nesting_usart1_rx) {
  uint8_t b = UDR1;
  uint8_t next = (uint8_t)((crx_head + 1u) & (CRX_SIZE - 1u));
  if (next != crx_tail) { /* else lost: the parser resyncs at the next '$' */
    crx_buf[crx_head] = b;
    crx_head = next;
  }
  NESTING_END(UCSR1B, RXCIE1);
}

uint16_t board_compass_read(uint8_t *buf, uint16_t max) {
  uint16_t n = 0;
  while (n < max && crx_tail != crx_head) {
    buf[n++] = crx_buf[crx_tail];
    crx_tail = (uint8_t)((crx_tail + 1u) & (CRX_SIZE - 1u));
  }
  return n;
}
#else
uint32_t board_sonar_trigger(uint8_t mask) {
  (void)mask;
  return board_micros();
}
uint8_t board_sonar_poll_edge(uint8_t *levels, uint32_t *t_e8) {
  (void)levels;
  (void)t_e8;
  return 0;
}
uint16_t board_compass_read(uint8_t *buf, uint16_t max) {
  (void)buf;
  (void)max;
  return 0;
}
#endif

/* ------------------------------------------------------------ misc */
uint8_t board_reset_cause(void) { return (uint8_t)(reset_cause_raw & 0x1Fu); }

void board_watchdog_kick(void) { wdt_reset(); }

/* Sleeps through every interrupt that brings the main loop no work --
 * received bytes before their frame's delimiter, transmitted bytes, the
 * time base -- so a frame costs one main-loop pass, not one per byte.
 * Returns when the RX handler flags work or once max_us (<= 60 ms) have
 * passed, at the first time-base period after them: never early. The flag
 * is tested with interrupts off and `sei` is followed by `sleep` before
 * any handler can run, so a flag set in between ends that very sleep: no
 * byte waits for a later one. Budgets under one period (robot mode, TX
 * waits) poll without sleeping. Time is the low 16 bits of t3_base_us
 * (exact differences below 65.5 ms); idle mode is SM2..0 = 0, as after
 * any reset (nothing else writes them). */
void board_idle(uint32_t max_us) {
  volatile uint16_t *tb_low = (volatile uint16_t *)&t3_base_us;
  uint16_t t0, lim;
  if (max_us < FW_TB_PERIOD_US) return;
  lim = (uint16_t)((uint16_t)max_us + FW_TB_PERIOD_US);
  cli();
  t0 = *tb_low;
  while (!rx_wake && (uint16_t)(*tb_low - t0) < lim) {
    MCUCR |= (uint8_t)(1 << SE);
    sei();
    sleep_cpu();
    /* SE cleared between SLEEP and cli, as in avr-libc's pattern (with
     * cli right after SLEEP the emulated core, simavr, stalled here) */
    MCUCR = (uint8_t)(MCUCR & ~(1 << SE));
    cli();
  }
  rx_wake = 0;
  sei();
}

void board_init(void) {
  cli();
  /* Servos: OC1A = PD5, OC1B = PE2 outputs; Timer1 mode 14 (fast PWM,
   * TOP = ICR1), non-inverting on both channels, clk/8. */
  DDRD |= (uint8_t)(1 << PD5);
  DDRE |= (uint8_t)(1 << PE2);
  OCR1A = (uint16_t)(fw_us_to_ticks(1500u) - 1u); /* high = OCR1A + 1 ticks */
  OCR1B = (uint16_t)(fw_us_to_ticks(1500u) - 1u);
  ICR1 = (uint16_t)(FW_SERVO_PERIOD_TICKS - 1u);
  TCNT1 = 0;
  TCCR1A = (uint8_t)((1 << COM1A1) | (1 << COM1B1) | (1 << WGM11));
  TCCR1B = (uint8_t)((1 << WGM13) | (1 << WGM12) | (1 << CS11));

  /* Time base: Timer3 CTC (mode 4, TOP = OCR3A), clk/8, compare A
   * interrupt every 9216 ticks = 5 ms. */
  TCCR3A = 0;
  OCR3A = (uint16_t)(FW_TB_PERIOD_TICKS - 1u);
  TCNT3 = 0;
  TCCR3B = (uint8_t)((1 << WGM32) | (1 << CS31));
  ETIMSK = (uint8_t)(1 << OCIE3A);

  /* Encoders: Timer0 counts T0 (PB0) rising edges; INT0 (PD2) rising. */
  DDRB &= (uint8_t)~(1 << PB0);
  DDRD &= (uint8_t)~(1 << PD2);
  TCCR0 = (uint8_t)((1 << CS02) | (1 << CS01) | (1 << CS00));
  TCNT0 = 0;
  TIMSK |= (uint8_t)(1 << TOIE0);
  MCUCR |= (uint8_t)((1 << ISC01) | (1 << ISC00));
  GICR |= (uint8_t)(1 << INT0);

  /* USART0 115200 8N1 (UBRR = 7, exact at 14.7456 MHz). UBRR0H and UCSR0C
   * share one address: URSEL clear writes UBRR0H, URSEL set writes UCSR0C. */
  UBRR0H = (uint8_t)((FW_UBRR(FW_HOST_BAUD) >> 8) & 0x0Fu); /* URSEL0 = 0 */
  UBRR0L = (uint8_t)(FW_UBRR(FW_HOST_BAUD) & 0xFFu);
  UCSR0A = 0;
  UCSR0C = (uint8_t)((1 << URSEL0) | (1 << UCSZ01) | (1 << UCSZ00));
  UCSR0B = (uint8_t)((1 << RXCIE0) | (1 << RXEN0) | (1 << TXEN0));

#if ECHORIG_FW_ROBOT
  /* JTAG off so PC4/PC5 are plain I/O (JTD written twice in 4 cycles). */
  MCUCSR = (uint8_t)(1 << JTD);
  MCUCSR = (uint8_t)(1 << JTD);
  /* SRF05 triggers PC0..PC5 out low; echoes PA0..PA5 in, PCINT0..5. */
  PORTC &= (uint8_t)~0x3Fu;
  DDRC |= 0x3Fu;
  DDRA &= (uint8_t)~0x3Fu;
  PORTA &= (uint8_t)~0x3Fu;
  PCMSK0 = 0x3Fu;
  GICR |= (uint8_t)(1 << PCIE0);
  /* USART1 9600 8N1 receive only (UBRR = 95, exact). */
  UBRR1H = (uint8_t)((FW_UBRR(FW_COMPASS_BAUD) >> 8) & 0x0Fu); /* URSEL1 = 0 */
  UBRR1L = (uint8_t)(FW_UBRR(FW_COMPASS_BAUD) & 0xFFu);
  UCSR1C = (uint8_t)((1 << URSEL1) | (1 << UCSZ11) | (1 << UCSZ10));
  UCSR1B = (uint8_t)((1 << RXCIE1) | (1 << RXEN1));
#endif

  wdt_enable(WDTO_250MS);
  sei();
}
