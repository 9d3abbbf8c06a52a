/* Test firmware for the ATmega162: wf_step alone (tests/control/avr_core.hpp),
 * its two halves timed apart.
 *
 * Speaks the HIL protocol on USART0 (115200 8N1 at 14.7456 MHz, polled, no
 * interrupts): PARAMS parts SCALARS / LEFT / RIGHT are collected and APPLY
 * runs wf_params_check + wf_init (each part answered by ACK); every SENSOR
 * frame runs one wf_step and is answered by a COMMAND frame.
 *
 * PA0 is high exactly while wf_step_output runs (sbi before the call, cbi
 * after), PA1 while wf_step_update runs, so the emulator's cycle-stamped
 * pin edges give the cycles of each half
 * (plus the constant call/sbi overhead, measured by one empty pulse
 * sbi; cbi right after reset). Nothing else runs during the pulse: no
 * interrupts are enabled and the host sends nothing before the answer.
 *
 * Built with the real firmware's compiler flags (tests/control/CMakeLists.txt;
 * bench/hil/loop builds it too, for bench_hil_loop)
 * so wf_step is compiled exactly as in echorig-fw.elf. */
#include <avr/io.h>
#include <stddef.h>
#include <stdint.h>

#include <echorig/control/wallfollow.h>
#include <echorig/hil/protocol.h>

#ifndef F_CPU
#error "F_CPU"
#endif
#define WFSTEP_BAUD 115200UL
#define WFSTEP_UBRR ((F_CPU / (16UL * WFSTEP_BAUD)) - 1UL)

static wf_params_t g_params;
static wf_state_t g_state;
static hil_decoder_t g_dec;
static uint8_t g_wire[HIL_MAX_WIRE];

static void uart_init(void) {
  UBRR0H = (uint8_t)(WFSTEP_UBRR >> 8); /* URSEL = 0: UBRR0H */
  UBRR0L = (uint8_t)WFSTEP_UBRR;
  UCSR0A = 0;
  UCSR0B = (uint8_t)((1u << RXEN0) | (1u << TXEN0));
  UCSR0C = (uint8_t)((1u << URSEL0) | (1u << UCSZ01) | (1u << UCSZ00)); /* 8N1 */
}

static void uart_send(const uint8_t *p, size_t n) {
  for (size_t i = 0; i < n; i++) {
    while (!(UCSR0A & (1u << UDRE0))) {
    }
    UDR0 = p[i];
  }
}

static void ack(uint8_t part, uint8_t code, uint8_t detail) {
  hil_ack_t a;
  a.ref_type = HIL_T_PARAMS;
  a.part = part;
  a.code = code;
  a.detail = detail;
  uart_send(g_wire, hil_encode_ack(&a, g_wire, sizeof g_wire));
}

int main(void) {
  DDRA = 0x03;
  PORTA = 0x00;
  uart_init();
  wf_params_default(&g_params);
  wf_init(&g_state, &g_params);
  hil_decoder_init(&g_dec);

  /* calibration: the overhead of an empty measurement (each pin) */
  PORTA |= 0x01;
  PORTA &= (uint8_t)~0x01;
  PORTA |= 0x02;
  PORTA &= (uint8_t)~0x02;

  for (;;) {
    if (!(UCSR0A & (1u << RXC0))) continue;
    const uint8_t b = UDR0;
    hil_frame_t f = {0}; /* the decoder fills it only for a whole frame */
    if (hil_decoder_feed(&g_dec, b, &f) != HIL_DEC_FRAME) continue;
    if (f.type == HIL_T_PARAMS) {
      uint8_t part = 0xFF;
      hil_link_params_t link;
      const int rc = hil_unpack_params(&f, &g_params, &link, &part);
      if (rc != HIL_OK) {
        ack(part, (uint8_t)rc, 0);
      } else if (part == HIL_PARAMS_APPLY) {
        const int chk = wf_params_check(&g_params);
        if (chk == WF_OK) {
          wf_init(&g_state, &g_params);
          ack(part, HIL_OK, 0);
        } else {
          ack(part, HIL_E_PARAMS_INVALID, (uint8_t)chk);
        }
      } else {
        ack(part, HIL_OK, 0);
      }
    } else if (f.type == HIL_T_SENSOR) {
      wf_input_t in;
      if (hil_unpack_sensor(&f, &in) != HIL_OK) continue;
      hil_command_t c;
      PORTA |= 0x01;
      wf_step_output(&g_state, &g_params, &in, &c.out);
      PORTA &= (uint8_t)~0x01;
      /* the bookkeeping half, timed on PA1; before the answer here (the
       * firmware sends first), so that the host reads both pulses with it */
      PORTA |= 0x02;
      wf_step_update(&g_state, &g_params, &in);
      PORTA &= (uint8_t)~0x02;
      c.tick = in.tick;
      c.flags = 0;
      uart_send(g_wire, hil_encode_command(&c, g_wire, sizeof g_wire));
    }
  }
}
