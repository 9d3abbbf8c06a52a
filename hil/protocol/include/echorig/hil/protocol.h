/* echorig HIL wire protocol: the serial link between the PC (adapter
 * echorig-hil) and the ATmega162 (firmware), one codec for both ends.
 *
 * Portable C99: no heap, no float/double, only <stdint.h>/<stddef.h>;
 * builds for the host and with avr-gcc -mmcu=atmega162 -Os -std=c99.
 * Full specification with byte tables: hil/README.md.
 *
 * ---------------------------------------------------------------- framing
 * A frame on the wire is
 *
 *     0x00  COBS( version | type | body[len] | crc16_lo | crc16_hi )  0x00
 *
 *   version  HIL_PROTOCOL_VERSION (1 byte)
 *   type     HIL_T_* (1 byte)
 *   body     0..HIL_MAX_BODY bytes, layout fixed per type (all multi-byte
 *            fields little-endian, serialised field by field)
 *   crc16    CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF, no reflection,
 *            xorout 0; check("123456789") = 0x29B1) over version, type and
 *            body, stored little-endian
 *
 * COBS (consistent overhead byte stuffing) removes every 0x00 from the
 * frame, so 0x00 only ever delimits. Each frame is sent with a delimiter
 * before and after it: a single damaged delimiter then costs at most the one
 * frame next to it. Empty frames (consecutive 0x00) are idle filler and are
 * ignored. The decoder is a byte-fed state machine that throws away whatever
 * it holds at each 0x00, so it resynchronises by itself after any corrupted,
 * dropped or inserted byte. A received frame is accepted only if its COBS
 * structure, CRC, version, type and body length (exact, per type) are all
 * right; every rejection is counted by kind in hil_decoder_t.stats.
 *
 * ---------------------------------------------------------------- dialogue
 *   MCU after reset      -> BOOT (and again every ~1 s until PARAMS applied,
 *                           and in answer to HELLO)
 *   PC on BOOT / re-BOOT -> PARAMS parts SCALARS, LEFT, RIGHT, [LINK], APPLY;
 *                           the MCU answers each with ACK (stop-and-wait, the
 *                           PC retries a part on timeout)
 *   PC every tick        -> SENSOR(tick k); MCU -> COMMAND(tick k)
 *   MCU periodically     -> STATUS (heartbeat with counters, ~1 s)
 *   MCU on a problem     -> ERROR
 * The MCU runs wf_step exactly once per new tick. A SENSOR whose tick equals
 * the last tick stepped (a PC retry after a lost COMMAND) is answered with
 * the stored COMMAND again, flag HIL_FLAG_REPEAT, without stepping.
 * Until PARAMS are applied the MCU uses wf_params_default() (flag
 * HIL_FLAG_PARAMS_SET clear).
 */
#ifndef ECHORIG_HIL_PROTOCOL_H
#define ECHORIG_HIL_PROTOCOL_H

#include <stddef.h>
#include <stdint.h>

#include "echorig/control/wallfollow.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- sizes */
#define HIL_PROTOCOL_VERSION 1u

/* Frame types (byte 1 of every frame). Direction in brackets. */
enum {
  HIL_T_SENSOR = 0x01,  /* PC -> MCU: one control tick's sensors */
  HIL_T_COMMAND = 0x02, /* MCU -> PC: the answer to a SENSOR tick */
  HIL_T_BOOT = 0x03,    /* MCU -> PC: firmware announces itself after reset */
  HIL_T_STATUS = 0x04,  /* MCU -> PC: heartbeat with link/safety counters */
  HIL_T_PARAMS = 0x05,  /* PC -> MCU: one part of the control parameters */
  HIL_T_ACK = 0x06,     /* MCU -> PC: result of a PARAMS part (or NAK) */
  HIL_T_ERROR = 0x07,   /* MCU -> PC: something went wrong (code, detail) */
  HIL_T_HELLO = 0x08    /* PC -> MCU: "announce yourself": MCU sends BOOT */
};
#define HIL_T_FIRST HIL_T_SENSOR
#define HIL_T_LAST HIL_T_HELLO

/* Body lengths in bytes (exact, except PARAMS which depends on its part). */
#define HIL_LEN_SENSOR 26u
#define HIL_LEN_COMMAND 17u
#define HIL_LEN_BOOT 13u
#define HIL_LEN_STATUS 37u
#define HIL_LEN_PARAMS_SCALARS 42u      /* part byte + 41 */
#define HIL_LEN_PARAMS_CURVE(n) (2u + 4u * (unsigned)(n)) /* part, n, n pairs */
#define HIL_LEN_PARAMS_LINK 4u
#define HIL_LEN_PARAMS_EXT 40u          /* part byte + 39 */
#define HIL_LEN_PARAMS_APPLY 1u
#define HIL_LEN_ACK 4u
#define HIL_LEN_ERROR 6u
#define HIL_LEN_HELLO 0u

#define HIL_MAX_BODY 50u                  /* = HIL_LEN_PARAMS_CURVE(12) */
#define HIL_MAX_RAW (2u + HIL_MAX_BODY + 2u) /* version,type,body,crc = 54 */
/* Bytes on the wire for a frame with a body of len bytes: leading 0x00,
 * COBS overhead (1 byte, frames are < 254 bytes), raw frame, trailing 0x00. */
#define HIL_WIRE_LEN(len) (1u + 1u + 2u + (unsigned)(len) + 2u + 1u)
#define HIL_MAX_WIRE HIL_WIRE_LEN(HIL_MAX_BODY) /* 57 */

/* ---------------------------------------------------------------- codes */
/* Result / error codes: return values of the pack/unpack functions, the
 * decoder's last_error, ACK.code, ERROR.code and STATUS.last_error. */
enum {
  HIL_OK = 0,
  HIL_E_CRC = 1,      /* CRC mismatch */
  HIL_E_FRAMING = 2,  /* COBS structure broken, frame truncated or too long */
  HIL_E_VERSION = 3,  /* version byte != HIL_PROTOCOL_VERSION */
  HIL_E_TYPE = 4,     /* unknown type byte */
  HIL_E_LENGTH = 5,   /* body length wrong for the type (or PARAMS part) */
  HIL_E_VALUE = 6,    /* a field out of range (part, curve n, azimuth, ...) */
  HIL_E_PARAMS_INCOMPLETE = 7, /* APPLY before SCALARS, LEFT and RIGHT */
  HIL_E_PARAMS_INVALID = 8,    /* wf_params_check failed: detail = WF_EPARAM_* */
  HIL_E_OVERRUN = 9,  /* MCU receive buffer / UART overrun (bytes lost) */
  HIL_E_STALE = 10,   /* MCU entered stale stop: no SENSOR for N periods */
  HIL_E_TICK = 11,    /* SENSOR tick older than the last one stepped: ignored */
  HIL_E_BUFFER = 12,  /* caller's output buffer too small */
  HIL_E_DIRECTION = 13 /* a frame type the receiver never accepts (e.g. a
                          COMMAND arriving at the MCU) */
};

/* Reset causes (BOOT.reset_cause), bit-compatible with the ATmega162's
 * MCUCSR flags; several may be set. 0 = unknown (e.g. the POSIX board). */
#define HIL_RESET_POWER_ON 0x01u /* PORF */
#define HIL_RESET_EXTERNAL 0x02u /* EXTRF: reset pin */
#define HIL_RESET_BROWN_OUT 0x04u /* BORF */
#define HIL_RESET_WATCHDOG 0x08u /* WDRF */
#define HIL_RESET_JTAG 0x10u      /* JTRF */
#define HIL_RESET_SOFTWARE 0x80u  /* host build: process (re)started */

/* Board kinds (BOOT.board). */
#define HIL_BOARD_UNKNOWN 0u
#define HIL_BOARD_ATMEGA162 1u /* real chip or echorig-avr emulation */
#define HIL_BOARD_POSIX 2u     /* host build of the firmware */

/* Flag bits of COMMAND.flags, BOOT.flags and STATUS.flags. */
#define HIL_FLAG_PARAMS_SET 0x01u /* PARAMS from the PC applied (else defaults) */
#define HIL_FLAG_STALE 0x02u      /* stale stop active: servos at 1500 us */
#define HIL_FLAG_REPEAT 0x04u     /* COMMAND: resent answer, no new wf_step */
#define HIL_FLAG_ROBOT_MODE 0x08u /* firmware in robot mode (own sensors) */

/* PARAMS parts (first body byte). */
enum {
  HIL_PARAMS_SCALARS = 0, /* every scalar field of wf_params_t, struct order */
  HIL_PARAMS_LEFT = 1,    /* wf_params_t.left curve */
  HIL_PARAMS_RIGHT = 2,   /* wf_params_t.right curve */
  HIL_PARAMS_LINK = 3,    /* hil_link_params_t: applies on receipt */
  HIL_PARAMS_EXT = 4,     /* wf_params_t's fields beyond the paper (gate_mm
                             .. scan_side_mm, struct order); optional: the
                             firmware keeps its values when it is not sent */
  HIL_PARAMS_APPLY = 5    /* check + apply SCALARS/LEFT/RIGHT(/EXT), wf_init */
};

/* ---------------------------------------------------------------- frames */
/* In-memory forms. SENSOR is wf_input_t itself and PARAMS is wf_params_t,
 * so the firmware can hand decoded frames straight to wf_step. */

/* COMMAND body (17 bytes): tick u32, out.left_pulse_us u16,
 * out.right_pulse_us u16, out.step u8, out.events u8, out.e_k_mm i16,
 * out.v1_mrad_s i16, out.v2_mrad_s i16, flags u8. */
typedef struct {
  uint32_t tick;   /* the SENSOR tick this answers */
  wf_output_t out; /* wf_step's decision (or wf_output_stop when stale) */
  uint8_t flags;   /* HIL_FLAG_* */
} hil_command_t;

/* BOOT body (13 bytes): fw_major u8, fw_minor u8, fw_patch u8,
 * protocol_version u8, reset_cause u8, board u8, flags u8,
 * stale_timeout_ms u16, uptime_ms u32. */
typedef struct {
  uint8_t fw_major, fw_minor, fw_patch; /* firmware version */
  uint8_t protocol_version;  /* HIL_PROTOCOL_VERSION the firmware speaks */
  uint8_t reset_cause;       /* HIL_RESET_* bits */
  uint8_t board;             /* HIL_BOARD_* */
  uint8_t flags;             /* HIL_FLAG_* */
  uint16_t stale_timeout_ms; /* no SENSOR this long -> stale stop */
  uint32_t uptime_ms;        /* since reset (wraps after 49 days) */
} hil_boot_t;

/* STATUS body (37 bytes): uptime_ms u32, steps u32, last_tick u32,
 * rx_frames u32, tx_frames u32, crc_errors u16, framing_errors u16,
 * version_errors u16, type_errors u16, length_errors u16, overruns u16,
 * stale_stops u16, last_error u8, step u8, flags u8. Counters since reset;
 * the u16 ones saturate at 0xFFFF. */
typedef struct {
  uint32_t uptime_ms;   /* since reset */
  uint32_t steps;       /* wf_step calls since reset */
  uint32_t last_tick;   /* tick of the last wf_step */
  uint32_t rx_frames;   /* valid frames received */
  uint32_t tx_frames;   /* frames sent */
  uint16_t crc_errors, framing_errors, version_errors, type_errors,
      length_errors;    /* frames the MCU's decoder rejected, by kind */
  uint16_t overruns;    /* receive overruns (bytes lost before decoding) */
  uint16_t stale_stops; /* times the stale stop was entered */
  uint8_t last_error;   /* HIL_E_* of the latest problem, 0 if none */
  uint8_t step;         /* current WF_STEP_* */
  uint8_t flags;        /* HIL_FLAG_* */
} hil_status_t;

/* PARAMS part LINK (body: part u8, period_ms u16, stale_periods u8). */
typedef struct {
  uint16_t period_ms;    /* control period, 10..1000 ms */
  uint8_t stale_periods; /* stale stop after this many periods, 1..255 */
} hil_link_params_t;

/* ACK body (4 bytes): ref_type u8, part u8, code u8, detail u8. */
typedef struct {
  uint8_t ref_type; /* type of the frame acknowledged (HIL_T_PARAMS) */
  uint8_t part;     /* its part */
  uint8_t code;     /* HIL_OK, or HIL_E_* (a NAK) */
  uint8_t detail;   /* e.g. WF_EPARAM_* with HIL_E_PARAMS_INVALID */
} hil_ack_t;

/* ERROR body (6 bytes): code u8, detail u8, tick u32. */
typedef struct {
  uint8_t code;   /* HIL_E_* */
  uint8_t detail; /* code-specific */
  uint32_t tick;  /* last tick seen when it happened */
} hil_error_t;

/* A decoded, validated frame. body points into the decoder's buffer and is
 * valid until the next hil_decoder_feed* call on that decoder. */
typedef struct {
  uint8_t version;
  uint8_t type;
  uint8_t len;
  const uint8_t *body;
} hil_frame_t;

/* ---------------------------------------------------------------- CRC */
/* CRC-16/CCITT-FALSE of n bytes, continuing from crc (start with 0xFFFF). */
uint16_t hil_crc16(uint16_t crc, const uint8_t *data, size_t n);

/* ---------------------------------------------------------------- encoder */
/* Build the wire form of one frame (leading 0x00, COBS, trailing 0x00) of
 * type with len body bytes into out (capacity cap bytes; HIL_MAX_WIRE is
 * always enough). Returns the number of bytes written, 0 if len >
 * HIL_MAX_BODY or cap is too small. Does not check that type/len match. */
size_t hil_encode_frame(uint8_t type, const uint8_t *body, size_t len,
                        uint8_t *out, size_t cap);

/* Serialise an in-memory form into body (HIL_MAX_BODY bytes available).
 * Return the body length, 0 on an invalid argument. */
uint8_t hil_pack_sensor(const wf_input_t *in, uint8_t *body);
uint8_t hil_pack_command(const hil_command_t *c, uint8_t *body);
uint8_t hil_pack_boot(const hil_boot_t *b, uint8_t *body);
uint8_t hil_pack_status(const hil_status_t *s, uint8_t *body);
/* part HIL_PARAMS_SCALARS/LEFT/RIGHT read p; LINK reads link; APPLY reads
 * neither (both may be NULL when unused). A curve with n > WF_CURVE_MAX
 * gives 0. */
uint8_t hil_pack_params(const wf_params_t *p, const hil_link_params_t *link,
                        uint8_t part, uint8_t *body);
uint8_t hil_pack_ack(const hil_ack_t *a, uint8_t *body);
uint8_t hil_pack_error(const hil_error_t *e, uint8_t *body);

/* Pack + hil_encode_frame in one call: wire bytes written to out (cap
 * bytes), 0 if cap is too small or the argument invalid. */
size_t hil_encode_sensor(const wf_input_t *in, uint8_t *out, size_t cap);
size_t hil_encode_command(const hil_command_t *c, uint8_t *out, size_t cap);
size_t hil_encode_boot(const hil_boot_t *b, uint8_t *out, size_t cap);
size_t hil_encode_status(const hil_status_t *s, uint8_t *out, size_t cap);
size_t hil_encode_params(const wf_params_t *p, const hil_link_params_t *link,
                         uint8_t part, uint8_t *out, size_t cap);
size_t hil_encode_ack(const hil_ack_t *a, uint8_t *out, size_t cap);
size_t hil_encode_error(const hil_error_t *e, uint8_t *out, size_t cap);
size_t hil_encode_hello(uint8_t *out, size_t cap);

/* ---------------------------------------------------------------- unpack */
/* Deserialise a frame body (f->type must match) into the in-memory form.
 * Return HIL_OK, or HIL_E_TYPE / HIL_E_LENGTH / HIL_E_VALUE; on error the
 * output is left unchanged. */
int hil_unpack_sensor(const hil_frame_t *f, wf_input_t *in);
int hil_unpack_command(const hil_frame_t *f, hil_command_t *c);
int hil_unpack_boot(const hil_frame_t *f, hil_boot_t *b);
int hil_unpack_status(const hil_frame_t *f, hil_status_t *s);
/* Writes *part always when the part byte is readable. SCALARS/LEFT/RIGHT
 * write only their fields of *p (so the parts can be collected into one
 * pending wf_params_t); LINK writes *link (NULL allowed for other parts);
 * APPLY writes nothing. */
int hil_unpack_params(const hil_frame_t *f, wf_params_t *p,
                      hil_link_params_t *link, uint8_t *part);
int hil_unpack_ack(const hil_frame_t *f, hil_ack_t *a);
int hil_unpack_error(const hil_frame_t *f, hil_error_t *e);

/* ---------------------------------------------------------------- decoder */
/* Counters of one decoder (since hil_decoder_init). Every non-empty chunk of
 * bytes between two 0x00 delimiters is either one frame_ok or exactly one of
 * the error counters. */
typedef struct {
  uint32_t bytes;          /* bytes fed */
  uint32_t frames_ok;      /* valid frames delivered */
  uint32_t crc_errors;     /* HIL_E_CRC */
  uint32_t framing_errors; /* HIL_E_FRAMING (bad COBS, too short/long) */
  uint32_t version_errors; /* HIL_E_VERSION */
  uint32_t type_errors;    /* HIL_E_TYPE */
  uint32_t length_errors;  /* HIL_E_LENGTH */
  uint32_t resyncs;        /* frames thrown away -> decoder restarted at the
                              next delimiter (sum of the error counters) */
} hil_decoder_stats_t;

/* Streaming decoder: feed it every received byte, in order. No heap; about
 * 90 bytes of RAM. Initialise with hil_decoder_init before use. */
typedef struct {
  uint8_t buf[HIL_MAX_RAW]; /* decoded raw frame so far */
  uint8_t len;              /* bytes in buf */
  uint8_t code;             /* current COBS block code, 0 = none yet */
  uint8_t left;             /* data bytes left in the current block */
  uint8_t discard;          /* 1: frame already rejected, skip to 0x00 */
  uint8_t last_error;       /* HIL_E_* of the latest rejected frame */
  hil_decoder_stats_t stats;
} hil_decoder_t;

/* Results of hil_decoder_feed / hil_decoder_feed_buf. */
enum {
  HIL_DEC_MORE = 0,  /* nothing complete yet */
  HIL_DEC_FRAME = 1, /* *out holds a valid frame */
  HIL_DEC_ERROR = 2  /* a frame was rejected: d->last_error says why */
};

void hil_decoder_init(hil_decoder_t *d);

/* Feed one byte. Returns HIL_DEC_FRAME (then *out is set), HIL_DEC_ERROR
 * (one rejected frame, counted) or HIL_DEC_MORE. */
int hil_decoder_feed(hil_decoder_t *d, uint8_t byte, hil_frame_t *out);

/* Feed bytes from data[0..n) until the first frame or error: returns as
 * hil_decoder_feed and sets *used to the bytes consumed (all n when
 * HIL_DEC_MORE). Call again with data + *used for the rest. */
int hil_decoder_feed_buf(hil_decoder_t *d, const uint8_t *data, size_t n,
                         size_t *used, hil_frame_t *out);

/* Allowed body length range of a type: returns 1 and sets *min_len and
 * *max_len (either may be NULL) if type is known, else returns 0. */
int hil_type_len_range(uint8_t type, uint8_t *min_len, uint8_t *max_len);

#ifdef __cplusplus
}
#endif

#endif
