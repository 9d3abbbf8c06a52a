/* echorig firmware, robot mode: parser for the compass on USART1.
 *
 * Assumption (documented in hil/firmware/README.md): the compass (the
 * paper's TDCM3, or any serial-output compass) is set to stream NMEA 0183
 * heading sentences at 9600 baud 8N1:
 *     $HCHDG,<heading>,<dev>,<E|W>,<var>,<E|W>*hh<CR><LF>
 *     $HCHDM,<heading>,M*hh      $HCHDT,<heading>,T*hh
 * (any two-letter talker). <heading> is degrees clockwise from north,
 * 0 <= h < 360, with up to 3 decimals ("123", "123.4", "7.25"); the
 * checksum hh (XOR of the bytes between '$' and '*', two hex digits) is
 * required. Anything else is counted as an error and skipped; the parser
 * resynchronises at the next '$'.
 */
#ifndef ECHORIG_FW_COMPASS_H
#define ECHORIG_FW_COMPASS_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define FW_COMPASS_LINE_MAX 80u

typedef struct {
  /* parser state (internal): streaming, no line buffer */
  uint8_t state;    /* idle / body / checksum */
  uint8_t pos;      /* bytes of the body so far (after '$') */
  uint8_t sum;      /* running XOR */
  uint8_t hex;      /* checksum digits */
  uint8_t hex_n;
  uint8_t bad;      /* 1: sentence already known bad, wait for '*' */
  uint8_t field;    /* 0: in the heading field, 1: after it */
  uint8_t digits, frac, dot;
  uint16_t whole;   /* integer degrees */
  uint8_t hundredths; /* the heading's first two decimals */
  /* results */
  uint16_t azimuth_ddeg; /* last good heading, 0..3599 */
  uint16_t good;    /* sentences accepted (wraps) */
  uint16_t errors;  /* sentences rejected (wraps) */
} fw_compass_t;

void fw_compass_init(fw_compass_t *c);

/* Feed one received byte. Returns 1 when it completed a good heading
 * sentence (c->azimuth_ddeg updated), else 0. */
uint8_t fw_compass_feed(fw_compass_t *c, uint8_t byte);

#ifdef __cplusplus
}
#endif

#endif
