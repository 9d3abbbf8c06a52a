/* echorig-avr: the ATmega162 declared for simavr 1.6 from its public API.
 *
 * Written from the ATmega162 datasheet (register map, vector table, pin
 * alternate functions) and the field meanings in simavr's installed headers
 * (avr_uart.h, avr_timer.h, avr_ioport.h, ...). Things simavr 1.6 gets wrong
 * for this chip are handled here:
 *
 *  - UBRRnH and UCSRnC share one I/O address; bit 7 (URSEL) of the written
 *    value selects the register. simavr has no URSEL logic, so the shared
 *    address gets a write hook that routes the byte into one of two shadow
 *    registers (reserved extended-I/O addresses 0xF0-0xF3) which the simavr
 *    UART reads its ubrrh / ucsz / usbs bits from. Reads follow the
 *    datasheet: a read returns UBRRnH; a read in the very next cycle returns
 *    UCSRnC (with URSEL set).
 *  - simavr's baud writer always counts a parity bit; the core recomputes
 *    cycles_per_byte = (UBRR+1) * (U2X ? 8 : 16) * (1 + data + parity + stop)
 *    after every write that changes it (UBRRnL, UBRRnH, UCSRnA, UCSRnB,
 *    UCSRnC), so 8N1 is 10 bit times as on the wire.
 *  - OCRnx in the PWM modes are double buffered as on the chip: a write is
 *    latched (high byte via the TEMP register, 16-bit timers) and takes
 *    effect at the next timer overflow (BOTTOM in fast PWM). simavr applies
 *    it at once, which cuts or stretches the pulse that is in progress.
 *  - Writing ICRn while the timer runs with TOP = ICRn restarts the timer
 *    with the new TOP (simavr does not watch ICRn at all).
 *  - Timer3's clock select has clk/16 and clk/32 where Timers 0/1 have the
 *    external clock inputs; Timer2 has 1/8/32/64/128/256/1024. */
#include "m162_core.h"

#include <stdlib.h>
#include <string.h>

#include <avr_eeprom.h>
#include <avr_extint.h>
#include <avr_ioport.h>
#include <avr_timer.h>
#include <avr_uart.h>
#include <avr_watchdog.h>
#include <sim_io.h>
#include <sim_regbit.h>

/* ------------------------------------------------------------ registers
 * Data-space addresses (datasheet "Register Summary" I/O address + 0x20). */
enum {
  R_UBRR1L = 0x20, R_UCSR1B = 0x21, R_UCSR1A = 0x22, R_UDR1 = 0x23,
  R_PINE = 0x25, R_DDRE = 0x26, R_PORTE = 0x27,
  R_UBRR0L = 0x29, R_UCSR0B = 0x2A, R_UCSR0A = 0x2B, R_UDR0 = 0x2C,
  R_PIND = 0x30, R_DDRD = 0x31, R_PORTD = 0x32,
  R_PINC = 0x33, R_DDRC = 0x34, R_PORTC = 0x35,
  R_PINB = 0x36, R_DDRB = 0x37, R_PORTB = 0x38,
  R_PINA = 0x39, R_DDRA = 0x3A, R_PORTA = 0x3B,
  R_EECR = 0x3C, R_EEDR = 0x3D, R_EEARL = 0x3E, R_EEARH = 0x3F,
  R_UBRR0H_UCSR0C = 0x40, R_WDTCR = 0x41,
  R_OCR2 = 0x42, R_TCNT2 = 0x43, R_ICR1L = 0x44, R_ICR1H = 0x45,
  R_ASSR = 0x46, R_TCCR2 = 0x47,
  R_OCR1BL = 0x48, R_OCR1BH = 0x49, R_OCR1AL = 0x4A, R_OCR1AH = 0x4B,
  R_TCNT1L = 0x4C, R_TCNT1H = 0x4D, R_TCCR1B = 0x4E, R_TCCR1A = 0x4F,
  R_SFIOR = 0x50, R_OCR0 = 0x51, R_TCNT0 = 0x52, R_TCCR0 = 0x53,
  R_MCUCSR = 0x54, R_MCUCR = 0x55, R_EMCUCR = 0x56,
  R_TIFR = 0x58, R_TIMSK = 0x59, R_GIFR = 0x5A, R_GICR = 0x5B,
  R_UBRR1H_UCSR1C = 0x5C,
  R_PCMSK0 = 0x6B, R_PCMSK1 = 0x6C,
  R_ETIFR = 0x7C, R_ETIMSK = 0x7D,
  R_ICR3L = 0x80, R_ICR3H = 0x81,
  R_OCR3BL = 0x84, R_OCR3BH = 0x85, R_OCR3AL = 0x86, R_OCR3AH = 0x87,
  R_TCNT3L = 0x88, R_TCNT3H = 0x89, R_TCCR3B = 0x8A, R_TCCR3A = 0x8B,
  /* Shadows for the URSEL-shared registers: reserved addresses of the
   * ATmega162's extended I/O space, invisible to a correct firmware. */
  R_SHADOW_UBRR0H = 0xF0, R_SHADOW_UCSR0C = 0xF1,
  R_SHADOW_UBRR1H = 0xF2, R_SHADOW_UCSR1C = 0xF3,
};

/* Interrupt vector numbers (datasheet "Reset and Interrupt Vectors"). */
enum {
  V_INT0 = 1, V_INT1 = 2, V_INT2 = 3, V_PCINT0 = 4, V_PCINT1 = 5,
  V_TIMER3_CAPT = 6, V_TIMER3_COMPA = 7, V_TIMER3_COMPB = 8,
  V_TIMER3_OVF = 9, V_TIMER2_COMP = 10, V_TIMER2_OVF = 11,
  V_TIMER1_CAPT = 12, V_TIMER1_COMPA = 13, V_TIMER1_COMPB = 14,
  V_TIMER1_OVF = 15, V_TIMER0_COMP = 16, V_TIMER0_OVF = 17,
  V_SPI_STC = 18, V_USART0_RXC = 19, V_USART1_RXC = 20,
  V_USART0_UDRE = 21, V_USART1_UDRE = 22, V_USART0_TXC = 23,
  V_USART1_TXC = 24, V_EE_RDY = 25, V_ANA_COMP = 26, V_SPM_RDY = 27,
};

#define RB(r, b) AVR_IO_REGBIT((r), (b))
#define RBS(r, b, m) AVR_IO_REGBITS((r), (b), (m))
#define EXTCLK AVR_TIMER_EXTCLK_CHOOSE

/* ------------------------------------------------------------ the chip */

/* One URSEL-shared register: where it is and where its halves live. */
typedef struct m162_ursel {
  avr_io_addr_t shared;
  avr_io_addr_t shadow_h;
  avr_io_addr_t shadow_c;
  avr_cycle_count_t last_read; /* cycle of the last read (double read) */
  int has_read;
} m162_ursel_t;

/* A write hook the core wraps (the previous owner is called first). */
typedef struct m162_wrap {
  avr_io_write_t prev;
  void *prev_param;
  struct m162 *chip;
  int uart; /* -1 when not a UART register */
} m162_wrap_t;

/* Double-buffer state of one OCRnx in PWM modes. */
typedef struct m162_ocr_buf {
  avr_io_write_t prev; /* the simavr timer's OCRnxL write hook */
  void *prev_param;
  struct m162 *chip;
  avr_timer_t *timer;
  avr_io_addr_t r_l, r_h;
  uint8_t temp;      /* TEMP (high byte written first) */
  uint8_t pend_l, pend_h;
  int pending;
} m162_ocr_buf_t;

typedef struct m162_icr_hook {
  struct m162 *chip;
  avr_timer_t *timer;
  avr_io_addr_t r_tccrb;
} m162_icr_hook_t;

typedef struct m162 {
  avr_t core; /* must stay first: simavr hands us avr_t * */
  avr_eeprom_t eeprom;
  avr_watchdog_t watchdog;
  avr_extint_t extint;
  avr_ioport_t porta, portb, portc, portd, porte;
  avr_uart_t uart0, uart1;
  avr_timer_t timer0, timer1, timer2, timer3;
  /* core-private state (not part of the const template's meaning) */
  m162_ursel_t ursel[2];
  m162_wrap_t wraps[8];
  int nwraps;
  m162_ocr_buf_t ocr[6]; /* 0A, 1A, 1B, 2, 3A, 3B */
  int nocr;
  m162_icr_hook_t icr[2];
  m162_wrap_t wdtcr; /* simavr's WDTCR write hook, wrapped */
  void (*watchdog_reset)(avr_io_t *io); /* simavr's watchdog reset */
  uint32_t resets;
  uint64_t slept; /* cycles slept through (sleep hook) */
  int initialised;
} m162_t;

static void m162_init(avr_t *avr);
static void m162_reset(avr_t *avr);

/* The chip, as a const template that avr_core_allocate() copies. */
static const m162_t m162_template = {
  .core = {
    .mmcu = ECHORIG_M162_NAME,
    .ioend = ECHORIG_M162_IOEND,
    .ramend = ECHORIG_M162_RAMEND,
    .flashend = ECHORIG_M162_FLASHEND,
    .e2end = ECHORIG_M162_E2END,
    .vector_size = 4, /* JMP vectors: 16 KB part */
    .signature = { 0x1E, 0x94, 0x04 },
    /* datasheet defaults: low 0x62 (int. RC, CKDIV8), high 0x99, ext 0xFF */
    .fuse = { 0x62, 0x99, 0xFF },
    .lockbits = 0xFF,
    .reset_flags = {
      .porf = RB(R_MCUCSR, 0),
      .extrf = RB(R_MCUCSR, 1),
      .borf = RB(R_MCUCSR, 2),
      .wdrf = RB(R_MCUCSR, 3),
    },
    .init = m162_init,
    .reset = m162_reset,
  },
  .eeprom = {
    .size = ECHORIG_M162_E2END + 1,
    .r_eearh = R_EEARH, .r_eearl = R_EEARL, .r_eedr = R_EEDR,
    .r_eecr = R_EECR,
    /* ATmega162: EEMWE/EEWE, no EEPM programming-mode bits */
    .eempe = RB(R_EECR, 2), .eepe = RB(R_EECR, 1), .eere = RB(R_EECR, 0),
    .ready = { .enable = RB(R_EECR, 3), .vector = V_EE_RDY },
  },
  .watchdog = {
    /* WDTCR: WDCE 4, WDE 3, WDP2:0; no watchdog interrupt on this chip */
    .wdrf = RB(R_MCUCSR, 3),
    .wdce = RB(R_WDTCR, 4),
    .wde = RB(R_WDTCR, 3),
    .wdp = { RB(R_WDTCR, 0), RB(R_WDTCR, 1), RB(R_WDTCR, 2) },
  },
  .extint = {
    .eint = {
      [0] = { /* INT0 = PD2, ISC01:00 in MCUCR */
        .port_ioctl = AVR_IOCTL_IOPORT_GETIRQ('D'), .port_pin = 2,
        .isc = { RB(R_MCUCR, 0), RB(R_MCUCR, 1) },
        .vector = { .enable = RB(R_GICR, 6), .raised = RB(R_GIFR, 6),
                    .vector = V_INT0 },
      },
      [1] = { /* INT1 = PD3, ISC11:10 in MCUCR */
        .port_ioctl = AVR_IOCTL_IOPORT_GETIRQ('D'), .port_pin = 3,
        .isc = { RB(R_MCUCR, 2), RB(R_MCUCR, 3) },
        .vector = { .enable = RB(R_GICR, 7), .raised = RB(R_GIFR, 7),
                    .vector = V_INT1 },
      },
      [2] = { /* INT2 = PE0, edge only: ISC2 in EMCUCR (0 fall, 1 rise) */
        .port_ioctl = AVR_IOCTL_IOPORT_GETIRQ('E'), .port_pin = 0,
        .isc = { RB(R_EMCUCR, 0) },
        .vector = { .enable = RB(R_GICR, 5), .raised = RB(R_GIFR, 5),
                    .vector = V_INT2 },
      },
    },
  },
  .porta = { .name = 'A', .r_port = R_PORTA, .r_ddr = R_DDRA,
             .r_pin = R_PINA, .r_pcint = R_PCMSK0,
             .pcint = { .enable = RB(R_GICR, 3), .raised = RB(R_GIFR, 3),
                        .vector = V_PCINT0 } },
  .portb = { .name = 'B', .r_port = R_PORTB, .r_ddr = R_DDRB,
             .r_pin = R_PINB },
  .portc = { .name = 'C', .r_port = R_PORTC, .r_ddr = R_DDRC,
             .r_pin = R_PINC, .r_pcint = R_PCMSK1,
             .pcint = { .enable = RB(R_GICR, 4), .raised = RB(R_GIFR, 4),
                        .vector = V_PCINT1 } },
  .portd = { .name = 'D', .r_port = R_PORTD, .r_ddr = R_DDRD,
             .r_pin = R_PIND },
  .porte = { .name = 'E', .r_port = R_PORTE, .r_ddr = R_DDRE,
             .r_pin = R_PINE },
  .uart0 = {
    .name = '0',
    .r_udr = R_UDR0, .r_ucsra = R_UCSR0A, .r_ucsrb = R_UCSR0B,
    .r_ucsrc = R_SHADOW_UCSR0C,
    .rxen = RB(R_UCSR0B, 4), .txen = RB(R_UCSR0B, 3),
    .u2x = RB(R_UCSR0A, 1),
    .usbs = RB(R_SHADOW_UCSR0C, 3),
    .ucsz = RBS(R_SHADOW_UCSR0C, 1, 0x3), .ucsz2 = RB(R_UCSR0B, 2),
    .fe = RB(R_UCSR0A, 4), .dor = RB(R_UCSR0A, 3), .upe = RB(R_UCSR0A, 2),
    .rxb8 = RB(R_UCSR0B, 1),
    .ubrrl = RBS(R_UBRR0L, 0, 0xFF), .ubrrh = RBS(R_SHADOW_UBRR0H, 0, 0xF),
    .rxc = { .enable = RB(R_UCSR0B, 7), .raised = RB(R_UCSR0A, 7),
             .vector = V_USART0_RXC, .raise_sticky = 1 },
    .txc = { .enable = RB(R_UCSR0B, 6), .raised = RB(R_UCSR0A, 6),
             .vector = V_USART0_TXC },
    .udrc = { .enable = RB(R_UCSR0B, 5), .raised = RB(R_UCSR0A, 5),
              .vector = V_USART0_UDRE, .raise_sticky = 1 },
  },
  .uart1 = {
    .name = '1',
    .r_udr = R_UDR1, .r_ucsra = R_UCSR1A, .r_ucsrb = R_UCSR1B,
    .r_ucsrc = R_SHADOW_UCSR1C,
    .rxen = RB(R_UCSR1B, 4), .txen = RB(R_UCSR1B, 3),
    .u2x = RB(R_UCSR1A, 1),
    .usbs = RB(R_SHADOW_UCSR1C, 3),
    .ucsz = RBS(R_SHADOW_UCSR1C, 1, 0x3), .ucsz2 = RB(R_UCSR1B, 2),
    .fe = RB(R_UCSR1A, 4), .dor = RB(R_UCSR1A, 3), .upe = RB(R_UCSR1A, 2),
    .rxb8 = RB(R_UCSR1B, 1),
    .ubrrl = RBS(R_UBRR1L, 0, 0xFF), .ubrrh = RBS(R_SHADOW_UBRR1H, 0, 0xF),
    .rxc = { .enable = RB(R_UCSR1B, 7), .raised = RB(R_UCSR1A, 7),
             .vector = V_USART1_RXC, .raise_sticky = 1 },
    .txc = { .enable = RB(R_UCSR1B, 6), .raised = RB(R_UCSR1A, 6),
             .vector = V_USART1_TXC },
    .udrc = { .enable = RB(R_UCSR1B, 5), .raised = RB(R_UCSR1A, 5),
              .vector = V_USART1_UDRE, .raise_sticky = 1 },
  },
  /* Timer0, 8 bit: TCCR0 = FOC0 WGM00 COM01 COM00 WGM01 CS02 CS01 CS00.
   * Clock: off, 1, 8, 64, 256, 1024, T0 falling, T0 rising (T0 = PB0).
   * OC0 = PB0. */
  .timer0 = {
    .name = '0',
    .wgm = { RB(R_TCCR0, 6), RB(R_TCCR0, 3) },
    .wgm_op = {
      [0] = AVR_TIMER_WGM_NORMAL8(),
      [1] = AVR_TIMER_WGM_FCPWM8(),
      [2] = AVR_TIMER_WGM_CTC(),
      [3] = AVR_TIMER_WGM_FASTPWM8(),
    },
    .cs = { RB(R_TCCR0, 0), RB(R_TCCR0, 1), RB(R_TCCR0, 2) },
    .cs_div = { 0, 0, 3, 6, 8, 10, EXTCLK, EXTCLK },
    .ext_clock_pin = RB(R_PORTB, 0),
    .r_tcnt = R_TCNT0,
    .overflow = { .enable = RB(R_TIMSK, 1), .raised = RB(R_TIFR, 1),
                  .vector = V_TIMER0_OVF },
    .comp = {
      [AVR_TIMER_COMPA] = {
        .r_ocr = R_OCR0,
        .com = RBS(R_TCCR0, 4, 0x3),
        .com_pin = RB(R_PORTB, 0),
        .interrupt = { .enable = RB(R_TIMSK, 0), .raised = RB(R_TIFR, 0),
                       .vector = V_TIMER0_COMP },
      },
    },
  },
  /* Timer1, 16 bit. TCCR1A = COM1A1:0 COM1B1:0 FOC1A FOC1B WGM11 WGM10,
   * TCCR1B = ICNC1 ICES1 - WGM13 WGM12 CS12:0. Clock as Timer0 with
   * T1 = PB1. OC1A = PD5, OC1B = PE2, ICP1 = PE0. Mode 14 = fast PWM with
   * TOP = ICR1 (the servo mode); mode 15 (fast PWM, TOP = OCR1A) and the
   * reserved mode 13 are not modelled by simavr 1.6. */
  .timer1 = {
    .name = '1',
    .wgm = { RB(R_TCCR1A, 0), RB(R_TCCR1A, 1), RB(R_TCCR1B, 3),
             RB(R_TCCR1B, 4) },
    .wgm_op = {
      [0] = AVR_TIMER_WGM_NORMAL16(),
      [1] = AVR_TIMER_WGM_FCPWM8(),
      [2] = AVR_TIMER_WGM_FCPWM9(),
      [3] = AVR_TIMER_WGM_FCPWM10(),
      [4] = AVR_TIMER_WGM_CTC(),
      [5] = AVR_TIMER_WGM_FASTPWM8(),
      [6] = AVR_TIMER_WGM_FASTPWM9(),
      [7] = AVR_TIMER_WGM_FASTPWM10(),
      [8] = AVR_TIMER_WGM_ICPWM(),
      [9] = AVR_TIMER_WGM_OCPWM(),
      [10] = AVR_TIMER_WGM_ICPWM(),
      [11] = AVR_TIMER_WGM_OCPWM(),
      [12] = AVR_TIMER_WGM_ICCTC(),
      [14] = AVR_TIMER_WGM_ICFASTPWM(),
    },
    .cs = { RB(R_TCCR1B, 0), RB(R_TCCR1B, 1), RB(R_TCCR1B, 2) },
    .cs_div = { 0, 0, 3, 6, 8, 10, EXTCLK, EXTCLK },
    .ext_clock_pin = RB(R_PORTB, 1),
    .r_tcnt = R_TCNT1L, .r_tcnth = R_TCNT1H,
    .r_icr = R_ICR1L, .r_icrh = R_ICR1H,
    .ices = RB(R_TCCR1B, 6),
    .icp = RB(R_PORTE, 0),
    .overflow = { .enable = RB(R_TIMSK, 7), .raised = RB(R_TIFR, 7),
                  .vector = V_TIMER1_OVF },
    .icr = { .enable = RB(R_TIMSK, 3), .raised = RB(R_TIFR, 3),
             .vector = V_TIMER1_CAPT },
    .comp = {
      [AVR_TIMER_COMPA] = {
        .r_ocr = R_OCR1AL, .r_ocrh = R_OCR1AH,
        .com = RBS(R_TCCR1A, 6, 0x3),
        .com_pin = RB(R_PORTD, 5),
        .interrupt = { .enable = RB(R_TIMSK, 6), .raised = RB(R_TIFR, 6),
                       .vector = V_TIMER1_COMPA },
      },
      [AVR_TIMER_COMPB] = {
        .r_ocr = R_OCR1BL, .r_ocrh = R_OCR1BH,
        .com = RBS(R_TCCR1A, 4, 0x3),
        .com_pin = RB(R_PORTE, 2),
        .interrupt = { .enable = RB(R_TIMSK, 5), .raised = RB(R_TIFR, 5),
                       .vector = V_TIMER1_COMPB },
      },
    },
  },
  /* Timer2, 8 bit, asynchronous capable (AS2 in ASSR, TOSC1/2 = PD4/PD5).
   * TCCR2 like TCCR0; clock: off, 1, 8, 32, 64, 128, 256, 1024. OC2 = PB1. */
  .timer2 = {
    .name = '2',
    .wgm = { RB(R_TCCR2, 6), RB(R_TCCR2, 3) },
    .wgm_op = {
      [0] = AVR_TIMER_WGM_NORMAL8(),
      [1] = AVR_TIMER_WGM_FCPWM8(),
      [2] = AVR_TIMER_WGM_CTC(),
      [3] = AVR_TIMER_WGM_FASTPWM8(),
    },
    .cs = { RB(R_TCCR2, 0), RB(R_TCCR2, 1), RB(R_TCCR2, 2) },
    .cs_div = { 0, 0, 3, 5, 6, 7, 8, 10 },
    .as2 = RB(R_ASSR, 3),
    .r_tcnt = R_TCNT2,
    .overflow = { .enable = RB(R_TIMSK, 2), .raised = RB(R_TIFR, 2),
                  .vector = V_TIMER2_OVF },
    .comp = {
      [AVR_TIMER_COMPA] = {
        .r_ocr = R_OCR2,
        .com = RBS(R_TCCR2, 4, 0x3),
        .com_pin = RB(R_PORTB, 1),
        .interrupt = { .enable = RB(R_TIMSK, 4), .raised = RB(R_TIFR, 4),
                       .vector = V_TIMER2_COMP },
      },
    },
  },
  /* Timer3, 16 bit, registers in extended I/O; same WGM table as Timer1.
   * Clock: off, 1, 8, 64, 256, 1024, 16, 32 (no external input).
   * OC3A = PD4, OC3B = PB4, ICP3 = PD3. Flags/masks in ETIFR/ETIMSK. */
  .timer3 = {
    .name = '3',
    .wgm = { RB(R_TCCR3A, 0), RB(R_TCCR3A, 1), RB(R_TCCR3B, 3),
             RB(R_TCCR3B, 4) },
    .wgm_op = {
      [0] = AVR_TIMER_WGM_NORMAL16(),
      [1] = AVR_TIMER_WGM_FCPWM8(),
      [2] = AVR_TIMER_WGM_FCPWM9(),
      [3] = AVR_TIMER_WGM_FCPWM10(),
      [4] = AVR_TIMER_WGM_CTC(),
      [5] = AVR_TIMER_WGM_FASTPWM8(),
      [6] = AVR_TIMER_WGM_FASTPWM9(),
      [7] = AVR_TIMER_WGM_FASTPWM10(),
      [8] = AVR_TIMER_WGM_ICPWM(),
      [9] = AVR_TIMER_WGM_OCPWM(),
      [10] = AVR_TIMER_WGM_ICPWM(),
      [11] = AVR_TIMER_WGM_OCPWM(),
      [12] = AVR_TIMER_WGM_ICCTC(),
      [14] = AVR_TIMER_WGM_ICFASTPWM(),
    },
    .cs = { RB(R_TCCR3B, 0), RB(R_TCCR3B, 1), RB(R_TCCR3B, 2) },
    .cs_div = { 0, 0, 3, 6, 8, 10, 4, 5 },
    .r_tcnt = R_TCNT3L, .r_tcnth = R_TCNT3H,
    .r_icr = R_ICR3L, .r_icrh = R_ICR3H,
    .ices = RB(R_TCCR3B, 6),
    .icp = RB(R_PORTD, 3),
    .overflow = { .enable = RB(R_ETIMSK, 2), .raised = RB(R_ETIFR, 2),
                  .vector = V_TIMER3_OVF },
    .icr = { .enable = RB(R_ETIMSK, 5), .raised = RB(R_ETIFR, 5),
             .vector = V_TIMER3_CAPT },
    .comp = {
      [AVR_TIMER_COMPA] = {
        .r_ocr = R_OCR3AL, .r_ocrh = R_OCR3AH,
        .com = RBS(R_TCCR3A, 6, 0x3),
        .com_pin = RB(R_PORTD, 4),
        .interrupt = { .enable = RB(R_ETIMSK, 4), .raised = RB(R_ETIFR, 4),
                       .vector = V_TIMER3_COMPA },
      },
      [AVR_TIMER_COMPB] = {
        .r_ocr = R_OCR3BL, .r_ocrh = R_OCR3BH,
        .com = RBS(R_TCCR3A, 4, 0x3),
        .com_pin = RB(R_PORTB, 4),
        .interrupt = { .enable = RB(R_ETIMSK, 3), .raised = RB(R_ETIFR, 3),
                       .vector = V_TIMER3_COMPB },
      },
    },
  },
};

/* ------------------------------------------------------------ USART */

static avr_uart_t *m162_uart(m162_t *m, int n) {
  return n == 0 ? &m->uart0 : &m->uart1;
}

/* Recomputes the frame timing of USART n from the (shadow) registers:
 * start + data + parity (if UPMn1:0 != 0) + stop bits. */
static void m162_uart_retime(m162_t *m, int n) {
  avr_t *avr = &m->core;
  avr_uart_t *u = m162_uart(m, n);
  const m162_ursel_t *s = &m->ursel[n];
  uint32_t ubrr = avr->data[u->ubrrl.reg] |
                  ((uint32_t)(avr->data[s->shadow_h] & 0x0Fu) << 8);
  uint8_t ucsrc = avr->data[s->shadow_c];
  uint32_t ucsz = ((ucsrc >> 1) & 0x3u) |
                  (uint32_t)(avr_regbit_get(avr, u->ucsz2) << 2);
  static const uint8_t databits[8] = { 5, 6, 7, 8, 8, 8, 8, 9 };
  uint32_t parity = ((ucsrc >> 4) & 0x3u) ? 1u : 0u;
  uint32_t stop = (ucsrc & 0x08u) ? 2u : 1u;
  uint32_t bits = 1u + databits[ucsz] + parity + stop;
  uint32_t per_bit = (ubrr + 1u) * (avr_regbit_get(avr, u->u2x) ? 8u : 16u);
  u->cycles_per_byte = (avr_cycle_count_t)per_bit * bits;
}

/* Write hook wrapper: simavr's own handler, then the timing fix. */
static void m162_uart_wrap_write(avr_t *avr, avr_io_addr_t addr, uint8_t v,
                                 void *param) {
  m162_wrap_t *w = (m162_wrap_t *)param;
  if (w->prev)
    w->prev(avr, addr, v, w->prev_param);
  else
    avr_core_watch_write(avr, addr, v);
  if (w->uart >= 0)
    m162_uart_retime(w->chip, w->uart);
}

/* URSEL routing on the shared UBRRnH / UCSRnC address. */
static void m162_ursel_write(avr_t *avr, avr_io_addr_t addr, uint8_t v,
                             void *param) {
  m162_ursel_t *s = (m162_ursel_t *)param;
  m162_t *m = (m162_t *)avr;
  int n = (s == &m->ursel[0]) ? 0 : 1;
  if (v & 0x80u)
    avr_core_watch_write(avr, s->shadow_c, (uint8_t)(v & 0x7Fu));
  else
    avr_core_watch_write(avr, s->shadow_h, (uint8_t)(v & 0x0Fu));
  avr->data[addr] = avr->data[s->shadow_h];
  m162_uart_retime(m, n);
}

static uint8_t m162_ursel_read(avr_t *avr, avr_io_addr_t addr, void *param) {
  m162_ursel_t *s = (m162_ursel_t *)param;
  uint8_t v;
  if (s->has_read && avr->cycle == s->last_read + 1)
    v = (uint8_t)(avr->data[s->shadow_c] | 0x80u); /* second read: UCSRnC */
  else
    v = (uint8_t)(avr->data[s->shadow_h] & 0x0Fu); /* UBRRnH, URSEL = 0 */
  s->last_read = avr->cycle;
  s->has_read = 1;
  avr->data[addr] = v;
  return v;
}

static void m162_wrap(m162_t *m, avr_io_addr_t addr, int uart) {
  avr_t *avr = &m->core;
  avr_io_addr_t a = AVR_DATA_TO_IO(addr);
  if (m->nwraps >= (int)(sizeof m->wraps / sizeof m->wraps[0]))
    return;
  m162_wrap_t *w = &m->wraps[m->nwraps++];
  w->prev = avr->io[a].w.c;
  w->prev_param = avr->io[a].w.param;
  w->chip = m;
  w->uart = uart;
  avr->io[a].w.c = m162_uart_wrap_write;
  avr->io[a].w.param = w;
}

/* ------------------------------------------------------------ timers */

static int m162_timer_is_pwm(const avr_timer_t *t) {
  return t->wgm_op_mode_kind == avr_timer_wgm_fast_pwm ||
         t->wgm_op_mode_kind == avr_timer_wgm_pwm ||
         t->wgm_op_mode_kind == avr_timer_wgm_fc_pwm;
}

static int m162_timer_running(const avr_timer_t *t) {
  return t->cs_div_value != 0 && t->tov_cycles > 1;
}

static void m162_ocr_apply(avr_t *avr, m162_ocr_buf_t *b) {
  if (b->r_h)
    avr->data[b->r_h] = b->pend_h;
  b->pending = 0;
  b->prev(avr, b->r_l, b->pend_l, b->prev_param);
}

/* Runs one cycle after a timer overflow: latch the buffered OCR values. */
static avr_cycle_count_t m162_ocr_update(avr_t *avr, avr_cycle_count_t when,
                                         void *param) {
  m162_ocr_buf_t *first = (m162_ocr_buf_t *)param;
  m162_t *m = first->chip;
  (void)when;
  for (int i = 0; i < m->nocr; i++) {
    m162_ocr_buf_t *b = &m->ocr[i];
    if (b->pending && b->timer == first->timer)
      m162_ocr_apply(avr, b);
  }
  return 0;
}

/* Returns the first OCR buffer of timer t (the cycle-timer key). */
static m162_ocr_buf_t *m162_ocr_key(m162_t *m, const avr_timer_t *t) {
  for (int i = 0; i < m->nocr; i++)
    if (m->ocr[i].timer == t)
      return &m->ocr[i];
  return NULL;
}

static void m162_ocrh_write(avr_t *avr, avr_io_addr_t addr, uint8_t v,
                            void *param) {
  m162_ocr_buf_t *b = (m162_ocr_buf_t *)param;
  (void)avr;
  (void)addr;
  b->temp = v; /* the 16-bit TEMP register: used by the low-byte write */
}

static void m162_ocrl_write(avr_t *avr, avr_io_addr_t addr, uint8_t v,
                            void *param) {
  m162_ocr_buf_t *b = (m162_ocr_buf_t *)param;
  avr_timer_t *t = b->timer;
  (void)addr;
  b->pend_l = v;
  b->pend_h = b->r_h ? b->temp : 0;
  if (!m162_timer_is_pwm(t) || !m162_timer_running(t) || t->tov_base == 0) {
    m162_ocr_apply(avr, b); /* normal/CTC or stopped: immediate */
    return;
  }
  b->pending = 1;
  m162_ocr_buf_t *key = m162_ocr_key(b->chip, t);
  if (avr_cycle_timer_status(avr, m162_ocr_update, key) == 0) {
    avr_cycle_count_t next = t->tov_base + t->tov_cycles;
    avr_cycle_count_t delay = next > avr->cycle ? next - avr->cycle : 0;
    avr_cycle_timer_register(avr, delay + 1, m162_ocr_update, key);
  }
}

static void m162_ocr_buffer(m162_t *m, avr_timer_t *t, int comp) {
  avr_t *avr = &m->core;
  avr_timer_comp_t *c = &t->comp[comp];
  if (!c->r_ocr || m->nocr >= (int)(sizeof m->ocr / sizeof m->ocr[0]))
    return;
  m162_ocr_buf_t *b = &m->ocr[m->nocr++];
  avr_io_addr_t a = AVR_DATA_TO_IO(c->r_ocr);
  b->prev = avr->io[a].w.c;
  b->prev_param = avr->io[a].w.param;
  b->chip = m;
  b->timer = t;
  b->r_l = c->r_ocr;
  b->r_h = c->r_ocrh;
  avr->io[a].w.c = m162_ocrl_write;
  avr->io[a].w.param = b;
  if (c->r_ocrh)
    avr_register_io_write(avr, c->r_ocrh, m162_ocrh_write, b);
}

static void m162_icr_write(avr_t *avr, avr_io_addr_t addr, uint8_t v,
                           void *param) {
  m162_icr_hook_t *h = (m162_icr_hook_t *)param;
  avr_timer_t *t = h->timer;
  avr_core_watch_write(avr, addr, v);
  if (t->mode.top == avr_timer_wgm_reg_icr && m162_timer_running(t)) {
    /* restart the timer so simavr picks up the new TOP */
    avr_io_addr_t a = AVR_DATA_TO_IO(h->r_tccrb);
    uint8_t tccrb = avr->data[h->r_tccrb];
    if (avr->io[a].w.c) {
      avr->io[a].w.c(avr, h->r_tccrb, (uint8_t)(tccrb & 0xF8u),
                     avr->io[a].w.param);
      avr->io[a].w.c(avr, h->r_tccrb, tccrb, avr->io[a].w.param);
    }
  }
}

/* ------------------------------------------------------------ watchdog */

/* simavr's generic watchdog follows the newer AVRs (ATmega88 and later):
 * there WDRF forces WDE on, so after a watchdog reset the watchdog is
 * re-armed at its shortest timeout and cannot be turned off until WDRF is
 * cleared. The ATmega162 has neither: WDTCR resets to 0 whatever the reset
 * cause (the watchdog stays off until the firmware enables it; a WDTON
 * fuse is not modelled), and the WDCE + WDE timed sequence clears WDE with
 * WDRF still set (datasheet, "Watchdog Timer", "WDTCR"). */
/* simavr's write with WDRF hidden from it (it would keep WDE set). */
static void m162_wdtcr_put(m162_wrap_t *w, uint8_t v) {
  avr_t *avr = &w->chip->core;
  const uint8_t wdrf = (uint8_t)(avr->data[R_MCUCSR] & 0x08u);
  avr->data[R_MCUCSR] &= (uint8_t)~0x08u;
  w->prev(avr, R_WDTCR, v, w->prev_param);
  avr->data[R_MCUCSR] |= wdrf;
}

static void m162_watchdog_reset(avr_io_t *io) {
  m162_t *m = (m162_t *)io->avr;
  /* simavr's own reset first: it also ends the watchdog-reset state of
   * its run loop, and re-arms the watchdog, which is then undone by the
   * chip's own disable sequence (WDCE + WDE, then 0) */
  m->watchdog_reset(io);
  if (m->wdtcr.prev && (io->avr->data[R_WDTCR] & 0x08u)) {
    m162_wdtcr_put(&m->wdtcr, 0x18u);
    m162_wdtcr_put(&m->wdtcr, 0x00u);
  }
  io->avr->data[R_WDTCR] = 0;
}

static void m162_wdtcr_write(avr_t *avr, avr_io_addr_t addr, uint8_t v,
                             void *param) {
  (void)avr;
  (void)addr;
  m162_wdtcr_put((m162_wrap_t *)param, v);
}

static void m162_watchdog_hooks(m162_t *m) {
  avr_t *avr = &m->core;
  const avr_io_addr_t a = AVR_DATA_TO_IO(R_WDTCR);
  m->watchdog_reset = m->watchdog.io.reset;
  m->watchdog.io.reset = m162_watchdog_reset;
  m->wdtcr = (m162_wrap_t){ avr->io[a].w.c, avr->io[a].w.param, m, -1 };
  if (m->wdtcr.prev) {
    avr->io[a].w.c = m162_wdtcr_write;
    avr->io[a].w.param = &m->wdtcr;
  }
}

/* ------------------------------------------------------------ init/reset */

static void m162_init(avr_t *avr) {
  m162_t *m = (m162_t *)avr;

  /* simavr 1.6 reports a data access beyond RAMEND as a crash but still
   * performs it: give the data array the whole 64 KB data space so a
   * crashing firmware cannot corrupt the emulator's heap. */
  uint8_t *data = (uint8_t *)realloc(avr->data, 0x10000u);
  if (data) {
    memset(data + avr->ramend + 1, 0, 0x10000u - (size_t)avr->ramend - 1u);
    avr->data = data;
  }

  avr_eeprom_init(avr, &m->eeprom);
  avr_watchdog_init(avr, &m->watchdog);
  m162_watchdog_hooks(m);
  avr_extint_init(avr, &m->extint);
  avr_ioport_init(avr, &m->porta);
  avr_ioport_init(avr, &m->portb);
  avr_ioport_init(avr, &m->portc);
  avr_ioport_init(avr, &m->portd);
  avr_ioport_init(avr, &m->porte);
  avr_uart_init(avr, &m->uart0);
  avr_uart_init(avr, &m->uart1);
  avr_timer_init(avr, &m->timer0);
  avr_timer_init(avr, &m->timer1);
  avr_timer_init(avr, &m->timer2);
  avr_timer_init(avr, &m->timer3);

  /* USART: URSEL routing + frame timing without the phantom parity bit */
  m->ursel[0] = (m162_ursel_t){ R_UBRR0H_UCSR0C, R_SHADOW_UBRR0H,
                                R_SHADOW_UCSR0C, 0, 0 };
  m->ursel[1] = (m162_ursel_t){ R_UBRR1H_UCSR1C, R_SHADOW_UBRR1H,
                                R_SHADOW_UCSR1C, 0, 0 };
  for (int n = 0; n < 2; n++) {
    avr_register_io_write(avr, m->ursel[n].shared, m162_ursel_write,
                          &m->ursel[n]);
    avr_register_io_read(avr, m->ursel[n].shared, m162_ursel_read,
                         &m->ursel[n]);
  }
  m162_wrap(m, R_UBRR0L, 0);
  m162_wrap(m, R_UCSR0A, 0);
  m162_wrap(m, R_UCSR0B, 0);
  m162_wrap(m, R_UBRR1L, 1);
  m162_wrap(m, R_UCSR1A, 1);
  m162_wrap(m, R_UCSR1B, 1);

  /* The emulator polls: no usleep() in status reads, no console echo. */
  uint32_t flags = 0;
  avr_ioctl(avr, AVR_IOCTL_UART_SET_FLAGS('0'), &flags);
  avr_ioctl(avr, AVR_IOCTL_UART_SET_FLAGS('1'), &flags);

  /* Timers: double-buffered OCR in PWM modes, ICR writes re-TOP. */
  m162_ocr_buffer(m, &m->timer0, AVR_TIMER_COMPA);
  m162_ocr_buffer(m, &m->timer1, AVR_TIMER_COMPA);
  m162_ocr_buffer(m, &m->timer1, AVR_TIMER_COMPB);
  m162_ocr_buffer(m, &m->timer2, AVR_TIMER_COMPA);
  m162_ocr_buffer(m, &m->timer3, AVR_TIMER_COMPA);
  m162_ocr_buffer(m, &m->timer3, AVR_TIMER_COMPB);
  m->icr[0] = (m162_icr_hook_t){ m, &m->timer1, R_TCCR1B };
  m->icr[1] = (m162_icr_hook_t){ m, &m->timer3, R_TCCR3B };
  avr_register_io_write(avr, R_ICR1L, m162_icr_write, &m->icr[0]);
  avr_register_io_write(avr, R_ICR3L, m162_icr_write, &m->icr[1]);
  m->initialised = 1;
}

static void m162_reset(avr_t *avr) {
  m162_t *m = (m162_t *)avr;
  if (m->initialised && avr->cycle > 0)
    m->resets++;
  for (int i = 0; i < m->nocr; i++)
    m->ocr[i].pending = 0;
  for (int n = 0; n < 2; n++) {
    m->ursel[n].has_read = 0;
    /* UCSRnC reset value 0x86: asynchronous, 8 data bits, 1 stop */
    avr->data[m->ursel[n].shadow_c] = 0x06;
    avr->data[m->ursel[n].shadow_h] = 0x00;
    avr->data[m->ursel[n].shared] = 0x00;
  }
}

/* ------------------------------------------------------------ public */

static avr_t *m162_make(void) {
  return avr_core_allocate(&m162_template.core, sizeof(m162_t));
}

avr_t *echorig_m162_make(void) { return m162_make(); }

const avr_kind_t echorig_m162_kind = {
  .names = { ECHORIG_M162_NAME, "m162" },
  .make = m162_make,
};

uint32_t echorig_m162_reset_count(const avr_t *avr) {
  return avr ? ((const m162_t *)avr)->resets : 0;
}

const uint32_t *echorig_m162_reset_counter(const avr_t *avr) {
  return &((const m162_t *)avr)->resets;
}

/* simavr calls the sleep hook with the cycles a sleeping core skips (then
 * adds one more for the step itself); wall-clock pacing is the caller's. */
static void m162_count_sleep(avr_t *avr, avr_cycle_count_t how_long) {
  ((m162_t *)avr)->slept += how_long + 1u;
}

void echorig_m162_count_sleep(avr_t *avr) { avr->sleep = m162_count_sleep; }

uint64_t echorig_m162_slept_cycles(const avr_t *avr) {
  return avr ? ((const m162_t *)avr)->slept : 0;
}

int echorig_m162_uart_timing(const avr_t *avr, int n,
                             uint64_t *cycles_per_frame, uint16_t *ubrr) {
  if (!avr || (n != 0 && n != 1))
    return -1;
  const m162_t *m = (const m162_t *)avr;
  const avr_uart_t *u = n == 0 ? &m->uart0 : &m->uart1;
  if (cycles_per_frame)
    *cycles_per_frame = u->cycles_per_byte;
  if (ubrr)
    *ubrr = (uint16_t)(avr->data[u->ubrrl.reg] |
                       ((avr->data[m->ursel[n].shadow_h] & 0x0Fu) << 8));
  return 0;
}
