/* NMEA heading sentence parser (see fw_compass.h): a streaming state
 * machine, about 20 bytes of RAM, no line buffer. */
#include "echorig/fw/fw_compass.h"

#include <stddef.h>

enum { ST_IDLE = 0, ST_BODY = 1, ST_SUM = 2 };

void fw_compass_init(fw_compass_t *c) {
  uint8_t *p = (uint8_t *)c;
  uint8_t i;
  for (i = 0; i < sizeof *c; ++i) p[i] = 0;
  c->state = ST_IDLE;
}

/* 0..15, or 0xFF for a byte that is no hex digit. */
static uint8_t hexval(uint8_t b) {
  uint8_t d = (uint8_t)(b - '0');
  if (d <= 9u) return d;
  d = (uint8_t)((b | 0x20u) - 'a'); /* 'A'..'F' and 'a'..'f' */
  return d <= 5u ? (uint8_t)(d + 10u) : 0xFFu;
}

/* A digit of the heading field: up to 3 whole, up to 3 decimal digits; of
 * the decimals the first two are kept (hundredths), which round to 0.1
 * exactly as all three would. */
static void heading_digit(fw_compass_t *c, uint8_t d) {
  if (!c->dot) {
    if (++c->digits > 3u) c->bad = 1;
    c->whole = (uint16_t)(c->whole * 10u + d);
  } else {
    if (++c->frac > 3u) c->bad = 1;
    if (c->frac <= 2u) c->hundredths = (uint8_t)(c->hundredths * 10u + d);
  }
}

/* One body byte at position c->pos (0-based after '$'). */
static void body_byte(fw_compass_t *c, uint8_t b) {
  uint8_t p = c->pos, d = (uint8_t)(b - '0');
  if (c->bad) return;
  if (p < 2u) { /* talker id, e.g. "HC" */
    if (b < 'A' || b > 'Z') c->bad = 1;
  } else if (p < 4u) {
    if (b != (uint8_t)"HD"[p - 2u]) c->bad = 1;
  } else if (p == 4u) {
    if (b != 'G' && b != 'M' && b != 'T') c->bad = 1;
  } else if (p == 5u) {
    if (b != ',') c->bad = 1;
  } else if (c->field == 0u) { /* the heading field */
    if (b == ',') {
      c->field = 1;
    } else if (b == '.') {
      if (c->dot) c->bad = 1;
      c->dot = 1;
    } else if (d <= 9u) {
      heading_digit(c, d);
    } else {
      c->bad = 1;
    }
  }
}

static uint8_t finish(fw_compass_t *c) {
  uint16_t dd, h = c->hundredths;
  if (c->bad || c->pos < 7u || c->digits == 0u || c->whole >= 360u || c->hex != c->sum) {
    ++c->errors;
    return 0;
  }
  if (c->frac == 1u) h = (uint16_t)(h * 10u);
  dd = (uint16_t)(c->whole * 10u + (h + 5u) / 10u);
  if (dd >= 3600u) dd = (uint16_t)(dd - 3600u); /* 359.96 rounds to 0 */
  c->azimuth_ddeg = dd;
  ++c->good;
  return 1;
}

/* '$': a new sentence, whatever came before. */
static void restart(fw_compass_t *c) {
  uint8_t *p = (uint8_t *)c + offsetof(fw_compass_t, pos);
  uint8_t i;
  if (c->state != ST_IDLE) ++c->errors;
  for (i = 0; i < offsetof(fw_compass_t, azimuth_ddeg) - offsetof(fw_compass_t, pos); ++i) p[i] = 0;
  c->state = ST_BODY;
}

uint8_t fw_compass_feed(fw_compass_t *c, uint8_t b) {
  if (b == '$') {
    restart(c);
  } else if (c->state == ST_BODY) {
    if (b == '*') {
      c->state = ST_SUM;
    } else if (b < 0x20 || b > 0x7E || c->pos >= FW_COMPASS_LINE_MAX) {
      ++c->errors;
      c->state = ST_IDLE;
    } else {
      body_byte(c, b);
      c->sum ^= b;
      ++c->pos;
    }
  } else if (c->state == ST_SUM) {
    uint8_t v = hexval(b);
    if (v == 0xFFu) {
      ++c->errors;
      c->state = ST_IDLE;
      return 0;
    }
    c->hex = (uint8_t)((c->hex << 4) | v);
    if (++c->hex_n < 2u) return 0;
    c->state = ST_IDLE;
    return finish(c);
  }
  return 0; /* else noise between sentences (CR, LF, ...) */
}
