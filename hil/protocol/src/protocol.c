/* echorig HIL wire protocol: CRC, COBS framing, pack/unpack, decoder.
 * Portable C99 (host + avr-gcc); see protocol.h and hil/README.md.
 * Note for AVR: int is 16 bits there, so every shift of a byte into bit 8
 * or higher is done on an unsigned or 32-bit operand. */
#include "echorig/hil/protocol.h"

/* ---------------------------------------------------------------- CRC */
/* CRC-16/CCITT-FALSE one byte at a time, without a table: the eight
 * shift/xor steps of the bitwise definition collapse, for poly 0x1021, to
 *   x    = (crc >> 8) ^ byte;  x ^= x >> 4;
 *   crc' = (crc << 8) ^ (x << 12) ^ (x << 5) ^ x
 * The two result bytes are computed separately with 8-bit operations only,
 * which suits the AVR: about 20 cycles per byte inline instead of ~118 for
 * the bit loop, and no flash table. Identical to the bitwise reference for
 * every (crc, byte) pair, hence for every message (tests/hil/protocol,
 * test_crc_fast.cpp). A macro so that the hot loops get it inline. */
#define CRC16_STEP(crc, byte)                                               \
  do {                                                                      \
    uint8_t x_ = (uint8_t)((uint8_t)((crc) >> 8) ^ (uint8_t)(byte));        \
    uint8_t hi_;                                                            \
    x_ = (uint8_t)(x_ ^ (uint8_t)(x_ >> 4));                                \
    hi_ = (uint8_t)((uint8_t)(crc) ^ (uint8_t)(x_ << 4) ^ (uint8_t)(x_ >> 3)); \
    (crc) = (uint16_t)(((uint16_t)hi_ << 8) |                               \
                       (uint8_t)((uint8_t)(x_ << 5) ^ x_));                 \
  } while (0)

uint16_t hil_crc16(uint16_t crc, const uint8_t *data, size_t n) {
  while (n-- > 0u) {
    CRC16_STEP(crc, *data);
    ++data;
  }
  return crc;
}

/* ---------------------------------------------------------------- LE I/O */
/* The fields outside a layout: SENSOR and COMMAND (the critical path: a
 * layout loop costs the AVR about 300 more cycles a frame each way), the
 * curves, LINK and the decoder's CRC. */
static uint8_t *put_u8(uint8_t *p, uint8_t v) {
  *p = v;
  return p + 1;
}
static uint8_t *put_u16(uint8_t *p, uint16_t v) {
  p[0] = (uint8_t)(v & 0xFFu);
  p[1] = (uint8_t)((v >> 8) & 0xFFu);
  return p + 2;
}
static uint8_t *put_i16(uint8_t *p, int16_t v) {
  return put_u16(p, (uint16_t)v);
}
static uint8_t *put_u32(uint8_t *p, uint32_t v) {
  p[0] = (uint8_t)(v & 0xFFu);
  p[1] = (uint8_t)((v >> 8) & 0xFFu);
  p[2] = (uint8_t)((v >> 16) & 0xFFu);
  p[3] = (uint8_t)((v >> 24) & 0xFFu);
  return p + 4;
}
static uint8_t *put_i32(uint8_t *p, int32_t v) {
  return put_u32(p, (uint32_t)v);
}

static uint16_t get_u16(const uint8_t *p) {
  return (uint16_t)((unsigned)p[0] | ((unsigned)p[1] << 8));
}
/* Two's complement without implementation-defined conversions. */
static int16_t get_i16(const uint8_t *p) {
  uint16_t u = get_u16(p);
  if (u & 0x8000u) {
    return (int16_t)(-(int16_t)((uint16_t)(~u) & 0x7FFFu) - 1);
  }
  return (int16_t)u;
}
static uint32_t get_u32(const uint8_t *p) {
  return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) |
         ((uint32_t)p[3] << 24);
}
static int32_t get_i32(const uint8_t *p) {
  uint32_t u = get_u32(p);
  if (u & 0x80000000ul) {
    return (int32_t)(-(int32_t)((~u) & 0x7FFFFFFFul) - 1);
  }
  return (int32_t)u;
}

/* ---------------------------------------------------------------- layouts */
/* A body whose fields are consecutive little-endian integers is described
 * once, by a layout: one byte per field in wire order, its offset in the C
 * struct from the struct's first wire field (bits 0-5) and its width - 1
 * (bits 6-7: 1, 2 or 4 bytes). One loop packs and one unpacks every such
 * body on host and MCU alike (field-by-field code costs about five times
 * the table in AVR flash). Tables live in program memory on the AVR (a
 * const table would be copied to RAM at start-up). */
#if defined(__AVR__)
#include <avr/pgmspace.h>
#define HIL_FLASH PROGMEM
#define HIL_FLASH_BYTE(a) pgm_read_byte(a)
#else
#define HIL_FLASH
#define HIL_FLASH_BYTE(a) (*(a))
#endif

#define HIL_F(type, first, member)                                         \
  ((uint8_t)((offsetof(type, member) - offsetof(type, first)) |          \
             ((sizeof(((type *)0)->member) - 1u) << 6)))
/* The first wire field of the struct at ptr, as the layouts' base (from
 * the struct's own address: the fields after it are part of the object). */
#define HIL_AT(ptr, type, first) ((uint8_t *)(ptr) + offsetof(type, first))
#define HIL_CAT(ptr, type, first) ((const uint8_t *)(ptr) + offsetof(type, first))
/* A layout's offsets fit its 6 bits: its last field's offset below 64. */
#define HIL_LAYOUT_FITS(name, type, first, last) \
  typedef char name[offsetof(type, last) - offsetof(type, first) < 64u ? 1 : -1]

/* The byte order of the wire is the AVR's: there a field's bytes in memory
 * are its wire bytes, copied as they are (smallest and fastest); any other
 * target converts through the field's value, whatever its byte order. */
#if defined(__AVR__)
#define HIL_LE_MEMORY 1
#else
#define HIL_LE_MEMORY 0
#endif

/* Pack n fields of the struct at src (from its first wire field). */
static uint8_t *put_fields(uint8_t *p, const void *src, const uint8_t *lay, uint8_t n) {
  const uint8_t *s = (const uint8_t *)src;
  while (n-- > 0u) {
    uint8_t e = HIL_FLASH_BYTE(lay), w = (uint8_t)((e >> 6) + 1u), i;
    const uint8_t *f = s + (e & 0x3Fu);
    ++lay;
    if (HIL_LE_MEMORY) {
      for (i = 0; i < w; ++i) *p++ = f[i];
    } else {
      uint32_t v = w == 1u ? *f : w == 2u ? *(const uint16_t *)(const void *)f
                                          : *(const uint32_t *)(const void *)f;
      for (i = 0; i < w; ++i) {
        *p++ = (uint8_t)v;
        v >>= 8;
      }
    }
  }
  return p;
}

/* Unpack n fields from p into the struct at dst (the exact-width signed
 * fields are stored through their unsigned type: two's complement). */
static const uint8_t *get_fields(const uint8_t *p, void *dst, const uint8_t *lay, uint8_t n) {
  uint8_t *d = (uint8_t *)dst;
  while (n-- > 0u) {
    uint8_t e = HIL_FLASH_BYTE(lay), w = (uint8_t)((e >> 6) + 1u), i = w;
    uint8_t *f = d + (e & 0x3Fu);
    ++lay;
    if (HIL_LE_MEMORY) {
      for (i = 0; i < w; ++i) f[i] = p[i];
    } else {
      uint32_t v = 0;
      while (i-- > 0u) v = (v << 8) | p[i];
      if (w == 1u) {
        *f = (uint8_t)v;
      } else if (w == 2u) {
        *(uint16_t *)(void *)f = (uint16_t)v;
      } else {
        *(uint32_t *)(void *)f = v;
      }
    }
    p += w;
  }
  return p;
}

#define BOOT_F(m) HIL_F(hil_boot_t, fw_major, m)
static const uint8_t boot_layout[] HIL_FLASH = {
    BOOT_F(fw_major), BOOT_F(fw_minor), BOOT_F(fw_patch), BOOT_F(protocol_version),
    BOOT_F(reset_cause), BOOT_F(board), BOOT_F(flags), BOOT_F(stale_timeout_ms),
    BOOT_F(uptime_ms)};
HIL_LAYOUT_FITS(boot_layout_fits, hil_boot_t, fw_major, uptime_ms);

#define STATUS_F(m) HIL_F(hil_status_t, uptime_ms, m)
static const uint8_t status_layout[] HIL_FLASH = {
    STATUS_F(uptime_ms),      STATUS_F(steps),         STATUS_F(last_tick),
    STATUS_F(rx_frames),      STATUS_F(tx_frames),     STATUS_F(crc_errors),
    STATUS_F(framing_errors), STATUS_F(version_errors), STATUS_F(type_errors),
    STATUS_F(length_errors),  STATUS_F(overruns),      STATUS_F(stale_stops),
    STATUS_F(last_error),     STATUS_F(step),          STATUS_F(flags)};
HIL_LAYOUT_FITS(status_layout_fits, hil_status_t, uptime_ms, flags);

#define ERROR_F(m) HIL_F(hil_error_t, code, m)
static const uint8_t error_layout[] HIL_FLASH = {ERROR_F(code), ERROR_F(detail),
                                                  ERROR_F(tick)};
HIL_LAYOUT_FITS(error_layout_fits, hil_error_t, code, tick);

#define SCALAR_F(m) HIL_F(wf_params_t, target_az_ddeg, m)
static const uint8_t scalars_layout[] HIL_FLASH = {
    SCALAR_F(target_az_ddeg),   SCALAR_F(wall_side),         SCALAR_F(echo_us_per_cm),
    SCALAR_F(safe_D_mm),        SCALAR_F(d_mm),              SCALAR_F(kp1_q16),
    SCALAR_F(kd1_q16),          SCALAR_F(kp2_q16),           SCALAR_F(kd2_q16),
    SCALAR_F(step1_v1_mrad_s),  SCALAR_F(step2_v1_mrad_s),   SCALAR_F(step2_v2_mrad_s),
    SCALAR_F(step3_v1_mrad_s),  SCALAR_F(v2_limit_mrad_s),   SCALAR_F(leave_window_ddeg),
    SCALAR_F(wheel_radius_um),  SCALAR_F(half_track_um)};
HIL_LAYOUT_FITS(scalars_layout_fits, wf_params_t, target_az_ddeg, half_track_um);

#define EXT_F(m) HIL_F(wf_params_t, gate_mm, m)
static const uint8_t ext_layout[] HIL_FLASH = {
    EXT_F(gate_mm),        EXT_F(align_fallback_ddeg), EXT_F(blind_v2_mrad_s),
    EXT_F(front_guard_mm), EXT_F(max_hits),            EXT_F(goal),
    EXT_F(target_x_mm),    EXT_F(target_y_mm),         EXT_F(tolerance_mm),
    EXT_F(half_tick_q10),  EXT_F(turn_v2_mrad_s),      EXT_F(scan_ddeg),
    EXT_F(blind_arc_mm),   EXT_F(guard_turn_ddeg),     EXT_F(lost_leave),
    EXT_F(loop_leave),     EXT_F(side_guard_mm),       EXT_F(leave_spin),
    EXT_F(align_spin_mm),  EXT_F(back_mm),             EXT_F(side_spin_mm),
    EXT_F(scan_side_mm)};
HIL_LAYOUT_FITS(ext_layout_fits, wf_params_t, gate_mm, scan_side_mm);

/* ---------------------------------------------------------------- encoder */
/* COBS output of one byte: code_at is the pending block's code byte slot,
 * w the next free output byte (raw frames are < 254 bytes: a block never
 * reaches 0xFF). */
#define COBS_PUT(b)        \
  do {                     \
    if ((b) == 0) {        \
      *code_at = code;     \
      code_at = w++;       \
      code = 1;            \
    } else {               \
      *w++ = (b);          \
      ++code;              \
    }                      \
  } while (0)

/* One pass over the raw frame: CRC and COBS together, byte by byte, with
 * nothing called per byte. */
size_t hil_encode_frame(uint8_t type, const uint8_t *body, size_t len,
                        uint8_t *out, size_t cap) {
  uint8_t *code_at, *w;
  uint8_t code = 1, i, n, b;
  uint16_t crc = 0xFFFFu;

  if (len > HIL_MAX_BODY || out == NULL || (len > 0 && body == NULL)) {
    return 0;
  }
  /* leading 0x00, one COBS overhead byte, raw frame, trailing 0x00 */
  if (cap < HIL_WIRE_LEN(len)) {
    return 0;
  }
  out[0] = 0x00; /* leading delimiter */
  code_at = out + 1;
  w = out + 2;
  b = (uint8_t)HIL_PROTOCOL_VERSION;
  CRC16_STEP(crc, b);
  COBS_PUT(b);
  CRC16_STEP(crc, type);
  COBS_PUT(type);
  n = (uint8_t)len;
  for (i = 0; i < n; ++i) {
    b = body[i];
    CRC16_STEP(crc, b);
    COBS_PUT(b);
  }
  b = (uint8_t)(crc & 0xFFu); /* CRC, little-endian */
  COBS_PUT(b);
  b = (uint8_t)(crc >> 8);
  COBS_PUT(b);
  *code_at = code;
  *w++ = 0x00; /* trailing delimiter */
  return (size_t)(w - out);
}

/* ---------------------------------------------------------------- pack */
uint8_t hil_pack_sensor(const wf_input_t *in, uint8_t *body) {
  uint8_t *p = body;
  int i;
  if (in == NULL || body == NULL) {
    return 0;
  }
  p = put_u32(p, in->tick);
  for (i = 0; i < WF_SONAR_COUNT; ++i) {
    p = put_u16(p, in->echo_us[i]);
  }
  p = put_u16(p, in->azimuth_ddeg);
  p = put_i32(p, in->left_ticks);
  p = put_i32(p, in->right_ticks);
  return (uint8_t)(p - body);
}

uint8_t hil_pack_command(const hil_command_t *c, uint8_t *body) {
  uint8_t *p = body;
  if (c == NULL || body == NULL) {
    return 0;
  }
  p = put_u32(p, c->tick);
  p = put_u16(p, c->out.left_pulse_us);
  p = put_u16(p, c->out.right_pulse_us);
  p = put_u8(p, c->out.step);
  p = put_u8(p, c->out.events);
  p = put_i16(p, c->out.e_k_mm);
  p = put_i16(p, c->out.v1_mrad_s);
  p = put_i16(p, c->out.v2_mrad_s);
  p = put_u8(p, c->flags);
  return (uint8_t)(p - body);
}

uint8_t hil_pack_boot(const hil_boot_t *b, uint8_t *body) {
  if (b == NULL || body == NULL) {
    return 0;
  }
  return (uint8_t)(put_fields(body, b, boot_layout, sizeof boot_layout) - body);
}

uint8_t hil_pack_status(const hil_status_t *s, uint8_t *body) {
  if (s == NULL || body == NULL) {
    return 0;
  }
  return (uint8_t)(put_fields(body, s, status_layout, sizeof status_layout) - body);
}

static uint8_t *put_curve(uint8_t *p, const wf_curve_t *c) {
  uint8_t i;
  p = put_u8(p, c->n);
  for (i = 0; i < c->n; ++i) {
    p = put_i16(p, c->wheel_mrad_s[i]);
    p = put_u16(p, c->pulse_us[i]);
  }
  return p;
}

uint8_t hil_pack_params(const wf_params_t *prm, const hil_link_params_t *link,
                        uint8_t part, uint8_t *body) {
  uint8_t *p = body;
  if (body == NULL) {
    return 0;
  }
  p = put_u8(p, part);
  switch (part) {
    case HIL_PARAMS_SCALARS:
      if (prm == NULL) {
        return 0;
      }
      p = put_fields(p, HIL_CAT(prm, wf_params_t, target_az_ddeg), scalars_layout,
                     sizeof scalars_layout);
      break;
    case HIL_PARAMS_LEFT:
    case HIL_PARAMS_RIGHT: {
      const wf_curve_t *c;
      if (prm == NULL) {
        return 0;
      }
      c = (part == HIL_PARAMS_LEFT) ? &prm->left : &prm->right;
      if (c->n > WF_CURVE_MAX) {
        return 0;
      }
      p = put_curve(p, c);
      break;
    }
    case HIL_PARAMS_EXT:
      if (prm == NULL) {
        return 0;
      }
      p = put_fields(p, HIL_CAT(prm, wf_params_t, gate_mm), ext_layout, sizeof ext_layout);
      break;
    case HIL_PARAMS_LINK:
      if (link == NULL) {
        return 0;
      }
      p = put_u16(p, link->period_ms);
      p = put_u8(p, link->stale_periods);
      break;
    case HIL_PARAMS_APPLY:
      break;
    default:
      return 0;
  }
  return (uint8_t)(p - body);
}

uint8_t hil_pack_ack(const hil_ack_t *a, uint8_t *body) {
  if (a == NULL || body == NULL) {
    return 0;
  }
  body[0] = a->ref_type;
  body[1] = a->part;
  body[2] = a->code;
  body[3] = a->detail;
  return HIL_LEN_ACK;
}

uint8_t hil_pack_error(const hil_error_t *e, uint8_t *body) {
  if (e == NULL || body == NULL) {
    return 0;
  }
  return (uint8_t)(put_fields(body, e, error_layout, sizeof error_layout) - body);
}

/* ---------------------------------------------------------------- encode */
static size_t encode_body(uint8_t type, const uint8_t *body, uint8_t len,
                          uint8_t *out, size_t cap) {
  if (len == 0) {
    return 0;
  }
  return hil_encode_frame(type, body, len, out, cap);
}

size_t hil_encode_sensor(const wf_input_t *in, uint8_t *out, size_t cap) {
  uint8_t body[HIL_MAX_BODY];
  return encode_body(HIL_T_SENSOR, body, hil_pack_sensor(in, body), out, cap);
}
size_t hil_encode_command(const hil_command_t *c, uint8_t *out, size_t cap) {
  uint8_t body[HIL_MAX_BODY];
  return encode_body(HIL_T_COMMAND, body, hil_pack_command(c, body), out,
                     cap);
}
size_t hil_encode_boot(const hil_boot_t *b, uint8_t *out, size_t cap) {
  uint8_t body[HIL_MAX_BODY];
  return encode_body(HIL_T_BOOT, body, hil_pack_boot(b, body), out, cap);
}
size_t hil_encode_status(const hil_status_t *s, uint8_t *out, size_t cap) {
  uint8_t body[HIL_MAX_BODY];
  return encode_body(HIL_T_STATUS, body, hil_pack_status(s, body), out, cap);
}
size_t hil_encode_params(const wf_params_t *p, const hil_link_params_t *link,
                         uint8_t part, uint8_t *out, size_t cap) {
  uint8_t body[HIL_MAX_BODY];
  return encode_body(HIL_T_PARAMS, body, hil_pack_params(p, link, part, body),
                     out, cap);
}
size_t hil_encode_ack(const hil_ack_t *a, uint8_t *out, size_t cap) {
  uint8_t body[HIL_MAX_BODY];
  return encode_body(HIL_T_ACK, body, hil_pack_ack(a, body), out, cap);
}
size_t hil_encode_error(const hil_error_t *e, uint8_t *out, size_t cap) {
  uint8_t body[HIL_MAX_BODY];
  return encode_body(HIL_T_ERROR, body, hil_pack_error(e, body), out, cap);
}
size_t hil_encode_hello(uint8_t *out, size_t cap) {
  return hil_encode_frame(HIL_T_HELLO, NULL, 0, out, cap);
}

/* ---------------------------------------------------------------- lengths */
/* Body length per type HIL_T_FIRST..HIL_T_LAST (PARAMS: per part, below). */
static const uint8_t type_len[] HIL_FLASH = {HIL_LEN_SENSOR, HIL_LEN_COMMAND, HIL_LEN_BOOT,
                                             HIL_LEN_STATUS, 0,               HIL_LEN_ACK,
                                             HIL_LEN_ERROR,  HIL_LEN_HELLO};
typedef char type_len_fits[sizeof type_len == HIL_T_LAST - HIL_T_FIRST + 1 ? 1 : -1];
/* PARAMS body length per part SCALARS..APPLY (LEFT/RIGHT: from their n). */
static const uint8_t part_len[] HIL_FLASH = {HIL_LEN_PARAMS_SCALARS, 0, 0, HIL_LEN_PARAMS_LINK,
                                             HIL_LEN_PARAMS_EXT, HIL_LEN_PARAMS_APPLY};
typedef char part_len_fits[sizeof part_len == HIL_PARAMS_APPLY + 1 ? 1 : -1];

int hil_type_len_range(uint8_t type, uint8_t *min_len, uint8_t *max_len) {
  uint8_t lo, hi, k = (uint8_t)(type - HIL_T_FIRST);
  if (k >= sizeof type_len) {
    return 0;
  }
  lo = hi = HIL_FLASH_BYTE(type_len + k);
  if (type == HIL_T_PARAMS) {
    lo = 1;
    hi = HIL_MAX_BODY;
  }
  if (min_len) {
    *min_len = lo;
  }
  if (max_len) {
    *max_len = hi;
  }
  return 1;
}

/* The type and the exact body length (PARAMS: from its part byte and
 * curve n): HIL_OK, HIL_E_TYPE or HIL_E_LENGTH. One table read a frame. */
static int body_check(uint8_t type, const uint8_t *body, uint8_t len) {
  uint8_t lo, hi, part;
  if (!hil_type_len_range(type, &lo, &hi)) {
    return HIL_E_TYPE;
  }
  if (len < lo || len > hi) {
    return HIL_E_LENGTH;
  }
  if (type != HIL_T_PARAMS) {
    return HIL_OK;
  }
  part = body[0];
  if (part == HIL_PARAMS_LEFT || part == HIL_PARAMS_RIGHT) {
    return len >= 2 && body[1] <= WF_CURVE_MAX && len == HIL_LEN_PARAMS_CURVE(body[1])
               ? HIL_OK
               : HIL_E_LENGTH;
  }
  return part < sizeof part_len && len == HIL_FLASH_BYTE(part_len + part) ? HIL_OK
                                                                          : HIL_E_LENGTH;
}

/* ---------------------------------------------------------------- unpack */
static int check_frame(const hil_frame_t *f, uint8_t type) {
  if (f == NULL || (f->len > 0 && f->body == NULL)) {
    return HIL_E_VALUE;
  }
  if (f->type != type) {
    return HIL_E_TYPE;
  }
  if (body_check(type, f->body, f->len) != HIL_OK) {
    return HIL_E_LENGTH;
  }
  return HIL_OK;
}

int hil_unpack_sensor(const hil_frame_t *f, wf_input_t *in) {
  const uint8_t *p;
  wf_input_t v;
  int i, rc = check_frame(f, HIL_T_SENSOR);
  if (rc != HIL_OK) {
    return rc;
  }
  if (in == NULL) {
    return HIL_E_VALUE;
  }
  p = f->body;
  v.tick = get_u32(p);
  p += 4;
  for (i = 0; i < WF_SONAR_COUNT; ++i) {
    v.echo_us[i] = get_u16(p);
    p += 2;
  }
  v.azimuth_ddeg = get_u16(p);
  p += 2;
  v.left_ticks = get_i32(p);
  p += 4;
  v.right_ticks = get_i32(p);
  if (v.azimuth_ddeg > 3599u) {
    return HIL_E_VALUE;
  }
  *in = v;
  return HIL_OK;
}

int hil_unpack_command(const hil_frame_t *f, hil_command_t *c) {
  const uint8_t *p;
  hil_command_t v;
  int rc = check_frame(f, HIL_T_COMMAND);
  if (rc != HIL_OK) {
    return rc;
  }
  if (c == NULL) {
    return HIL_E_VALUE;
  }
  p = f->body;
  v.tick = get_u32(p);
  v.out.left_pulse_us = get_u16(p + 4);
  v.out.right_pulse_us = get_u16(p + 6);
  v.out.step = p[8];
  v.out.events = p[9];
  v.out.e_k_mm = get_i16(p + 10);
  v.out.v1_mrad_s = get_i16(p + 12);
  v.out.v2_mrad_s = get_i16(p + 14);
  v.flags = p[16];
  if (v.out.step > WF_STEP_LEAVE) {
    return HIL_E_VALUE;
  }
  *c = v;
  return HIL_OK;
}

int hil_unpack_boot(const hil_frame_t *f, hil_boot_t *b) {
  int rc = check_frame(f, HIL_T_BOOT);
  if (rc != HIL_OK) {
    return rc;
  }
  if (b == NULL) {
    return HIL_E_VALUE;
  }
  get_fields(f->body, b, boot_layout, sizeof boot_layout);
  return HIL_OK;
}

int hil_unpack_status(const hil_frame_t *f, hil_status_t *s) {
  int rc = check_frame(f, HIL_T_STATUS);
  if (rc != HIL_OK) {
    return rc;
  }
  if (s == NULL) {
    return HIL_E_VALUE;
  }
  get_fields(f->body, s, status_layout, sizeof status_layout);
  return HIL_OK;
}

/* The PARAMS parts with their own body layout (p = the body after the
 * part byte; check_frame has checked its length); SCALARS and EXT are
 * layouts. Static with one caller each, so avr-gcc inlines them. */
static void unpack_curve(const uint8_t *p, wf_curve_t *c) {
  uint8_t i, n = p[0];
  c->n = n;
  ++p;
  for (i = 0; i < WF_CURVE_MAX; ++i) {
    if (i < n) {
      c->wheel_mrad_s[i] = get_i16(p);
      c->pulse_us[i] = get_u16(p + 2);
      p += 4;
    } else {
      c->wheel_mrad_s[i] = 0;
      c->pulse_us[i] = 0;
    }
  }
}

static int unpack_link(const uint8_t *p, hil_link_params_t *link) {
  hil_link_params_t v;
  v.period_ms = get_u16(p);
  v.stale_periods = p[2];
  if (v.period_ms < 10u || v.period_ms > 1000u || v.stale_periods == 0) {
    return HIL_E_VALUE;
  }
  *link = v;
  return HIL_OK;
}

int hil_unpack_params(const hil_frame_t *f, wf_params_t *prm,
                      hil_link_params_t *link, uint8_t *part) {
  const uint8_t *p;
  uint8_t which;
  int rc;
  if (f != NULL && f->type == HIL_T_PARAMS && f->len >= 1 && f->body &&
      part != NULL) {
    *part = f->body[0];
  }
  rc = check_frame(f, HIL_T_PARAMS);
  if (rc != HIL_OK) {
    return rc;
  }
  which = f->body[0];
  p = f->body + 1;
  if (which == HIL_PARAMS_APPLY) {
    return HIL_OK;
  }
  if (which == HIL_PARAMS_LINK) {
    return link == NULL ? HIL_E_VALUE : unpack_link(p, link);
  }
  if (prm == NULL) {
    return HIL_E_VALUE;
  }
  switch (which) {
    case HIL_PARAMS_SCALARS:
      get_fields(p, HIL_AT(prm, wf_params_t, target_az_ddeg), scalars_layout,
                 sizeof scalars_layout);
      return HIL_OK;
    case HIL_PARAMS_LEFT:
      unpack_curve(p, &prm->left);
      return HIL_OK;
    case HIL_PARAMS_RIGHT:
      unpack_curve(p, &prm->right);
      return HIL_OK;
    case HIL_PARAMS_EXT:
      get_fields(p, HIL_AT(prm, wf_params_t, gate_mm), ext_layout, sizeof ext_layout);
      return HIL_OK;
    default:
      return HIL_E_VALUE; /* not reached: body_check rejects it */
  }
}

int hil_unpack_ack(const hil_frame_t *f, hil_ack_t *a) {
  int rc = check_frame(f, HIL_T_ACK);
  if (rc != HIL_OK) {
    return rc;
  }
  if (a == NULL) {
    return HIL_E_VALUE;
  }
  a->ref_type = f->body[0];
  a->part = f->body[1];
  a->code = f->body[2];
  a->detail = f->body[3];
  return HIL_OK;
}

int hil_unpack_error(const hil_frame_t *f, hil_error_t *e) {
  int rc = check_frame(f, HIL_T_ERROR);
  if (rc != HIL_OK) {
    return rc;
  }
  if (e == NULL) {
    return HIL_E_VALUE;
  }
  get_fields(f->body, e, error_layout, sizeof error_layout);
  return HIL_OK;
}

/* ---------------------------------------------------------------- decoder */
/* Running CRC. The CRC of a received chunk covers all its bytes but the
 * last two, and which two are last is known only at the closing 0x00. So
 * the decoder folds byte i - 2 into a running CRC when byte i is stored:
 * at the delimiter the CRC of buf[0 .. len - 2) is ready and finish() has
 * no pass left to make (the CRC is the costly part on the AVR, and the
 * bytes arrive one by one anyway). The running CRC lives in the last two
 * bytes of buf (CRC_AT, little-endian), which hold no frame data as long as
 * len <= CRC_AT; only chunks of raw length 53 or 54 (the longest PARAMS
 * curve frame is 54) overwrite it, and finish() then computes the CRC over
 * buf instead. No field is added to hil_decoder_t. */
#define CRC_AT (HIL_MAX_RAW - 2u)

/* Append one decoded byte (the caller checked len < HIL_MAX_RAW). */
static void store(hil_decoder_t *d, uint8_t byte) {
  uint8_t i = d->len;
  uint16_t crc = 0xFFFFu; /* first byte of a chunk: CRC init */
  if (i >= 2u) {
    crc = hil_crc16(get_u16(d->buf + CRC_AT), d->buf + i - 2u, 1);
  }
  if (i < CRC_AT) {
    d->buf[CRC_AT] = (uint8_t)(crc & 0xFFu);
    d->buf[CRC_AT + 1u] = (uint8_t)(crc >> 8);
  }
  d->buf[i] = byte;
  d->len = (uint8_t)(i + 1u);
}

void hil_decoder_init(hil_decoder_t *d) {
  size_t i;
  uint8_t *p = (uint8_t *)d;
  for (i = 0; i < sizeof(*d); ++i) {
    p[i] = 0;
  }
}

static void restart(hil_decoder_t *d) {
  d->len = 0;
  d->code = 0;
  d->left = 0;
  d->discard = 0;
}

/* The counter of each rejection code HIL_E_CRC .. HIL_E_LENGTH (1..5);
 * any other code counts as framing. */
static const uint8_t reject_counter[] HIL_FLASH = {
    offsetof(hil_decoder_stats_t, crc_errors), offsetof(hil_decoder_stats_t, framing_errors),
    offsetof(hil_decoder_stats_t, version_errors), offsetof(hil_decoder_stats_t, type_errors),
    offsetof(hil_decoder_stats_t, length_errors)};

/* ++*n out of line (GCC; the error path only): smaller than two inline
 * 32-bit increments. */
#if defined(__GNUC__) && !defined(__clang__)
__attribute__((noinline, noclone))
#elif defined(__GNUC__)
__attribute__((noinline))
#endif
static void inc32(uint32_t *n) {
  ++*n;
}

static int reject(hil_decoder_t *d, uint8_t code) {
  uint8_t k = (uint8_t)(code - HIL_E_CRC);
  if (k >= sizeof reject_counter) k = HIL_E_FRAMING - HIL_E_CRC;
  d->last_error = code;
  inc32((uint32_t *)(void *)((uint8_t *)&d->stats + HIL_FLASH_BYTE(reject_counter + k)));
  inc32(&d->stats.resyncs);
  return HIL_DEC_ERROR;
}

/* A complete COBS-decoded chunk is in buf[0..len): validate it. */
static int finish(hil_decoder_t *d, hil_frame_t *out) {
  uint16_t crc, got;
  uint8_t body_len;
  int rc;
  if (d->left != 0 || d->len < 4) {
    return reject(d, HIL_E_FRAMING); /* truncated block or too short */
  }
  if (d->len <= CRC_AT) {
    crc = get_u16(d->buf + CRC_AT); /* running CRC of buf[0 .. len - 2) */
  } else {
    crc = hil_crc16(0xFFFFu, d->buf, (size_t)(d->len - 2u));
  }
  got = get_u16(d->buf + d->len - 2);
  if (crc != got) {
    return reject(d, HIL_E_CRC);
  }
  if (d->buf[0] != HIL_PROTOCOL_VERSION) {
    return reject(d, HIL_E_VERSION);
  }
  body_len = (uint8_t)(d->len - 4u);
  rc = body_check(d->buf[1], d->buf + 2, body_len);
  if (rc != HIL_OK) {
    return reject(d, (uint8_t)rc);
  }
  ++d->stats.frames_ok;
  if (out != NULL) {
    out->version = d->buf[0];
    out->type = d->buf[1];
    out->len = body_len;
    out->body = d->buf + 2;
  }
  return HIL_DEC_FRAME;
}

int hil_decoder_feed(hil_decoder_t *d, uint8_t byte, hil_frame_t *out) {
  ++d->stats.bytes;
  if (byte == 0x00) {
    int rc;
    if (d->discard) {
      restart(d); /* already counted when it was rejected */
      return HIL_DEC_MORE;
    }
    if (d->code == 0) {
      restart(d); /* empty frame: idle filler */
      return HIL_DEC_MORE;
    }
    rc = finish(d, out);
    restart(d); /* buf stays as it is: out->body points into it */
    return rc;
  }
  if (d->discard) {
    return HIL_DEC_MORE;
  }
  if (d->left == 0) {
    /* A code byte. The block before it (if any, and shorter than 254 data
     * bytes) ended with an implicit zero. */
    if (d->code != 0 && d->code != 0xFFu) {
      if (d->len >= HIL_MAX_RAW) {
        d->discard = 1;
        return reject(d, HIL_E_FRAMING);
      }
      store(d, 0x00);
    }
    d->code = byte;
    d->left = (uint8_t)(byte - 1u);
    return HIL_DEC_MORE;
  }
  if (d->len >= HIL_MAX_RAW) {
    d->discard = 1;
    return reject(d, HIL_E_FRAMING); /* longer than any valid frame */
  }
  store(d, byte);
  --d->left;
  return HIL_DEC_MORE;
}

int hil_decoder_feed_buf(hil_decoder_t *d, const uint8_t *data, size_t n,
                         size_t *used, hil_frame_t *out) {
  size_t i;
  for (i = 0; i < n; ++i) {
    int rc = hil_decoder_feed(d, data[i], out);
    if (rc != HIL_DEC_MORE) {
      if (used) {
        *used = i + 1;
      }
      return rc;
    }
  }
  if (used) {
    *used = n;
  }
  return HIL_DEC_MORE;
}
