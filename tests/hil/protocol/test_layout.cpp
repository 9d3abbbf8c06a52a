// The body layouts of SENSOR, COMMAND, BOOT, STATUS, ERROR and the SCALARS
// and EXT parts of PARAMS are tables shared by the packer and the unpacker,
// so a round trip cannot see a field out of place. Here each body is
// written field by field as protocol.h documents it (the oracle,
// independent of the tables), with a different value in every byte:
// hil_pack_* must give exactly those bytes, and hil_unpack_* must read
// every field back from them.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <vector>

#include "echorig/hil/protocol.h"

namespace {

using Bytes = std::vector<uint8_t>;

// Little-endian field writer, and a value source whose every byte differs
// from the bytes before it (so a swapped, shifted or truncated field shows).
struct Le {
  Bytes b;
  uint8_t next = 0x11;
  uint32_t take(int width) {
    uint32_t v = 0;
    for (int i = 0; i < width; ++i) v |= static_cast<uint32_t>(next++) << (8 * i);
    return v;
  }
  template <typename T>
  void put(T* field) {
    put_value(field, take(static_cast<int>(sizeof(T))));
  }
  // A field that unpack checks: a value in its range (no byte taken).
  template <typename T>
  void put_value(T* field, uint32_t v) {
    for (size_t i = 0; i < sizeof(T); ++i) b.push_back(static_cast<uint8_t>(v >> (8 * i)));
    std::memcpy(field, &v, sizeof(T));  // little-endian host: the low bytes
  }
};

hil_frame_t frame_of(uint8_t type, const Bytes& body) {
  hil_frame_t f{};
  f.version = HIL_PROTOCOL_VERSION;
  f.type = type;
  f.len = static_cast<uint8_t>(body.size());
  f.body = body.data();
  return f;
}

Bytes packed(uint8_t n, const uint8_t* body) { return Bytes(body, body + n); }

}  // namespace

TEST(HilLayout, HostIsLittleEndianAsTheOracleAssumes) {
  const uint16_t one = 1;
  uint8_t low;
  std::memcpy(&low, &one, 1);
  ASSERT_EQ(low, 1);
}

TEST(HilLayout, SensorBytesAreTheDocumentedFields) {
  wf_input_t in, back;
  std::memset(&in, 0, sizeof in);
  Le w;
  w.put(&in.tick);
  for (uint16_t& e : in.echo_us) w.put(&e);
  w.put_value(&in.azimuth_ddeg, 3599u);
  w.put(&in.left_ticks);
  w.put(&in.right_ticks);
  ASSERT_EQ(w.b.size(), HIL_LEN_SENSOR);
  uint8_t body[HIL_MAX_BODY];
  EXPECT_EQ(packed(hil_pack_sensor(&in, body), body), w.b);
  std::memset(&back, 0xA5, sizeof back);
  hil_frame_t f = frame_of(HIL_T_SENSOR, w.b);
  ASSERT_EQ(hil_unpack_sensor(&f, &back), HIL_OK);
  EXPECT_EQ(back.tick, in.tick);
  for (int i = 0; i < WF_SONAR_COUNT; ++i) EXPECT_EQ(back.echo_us[i], in.echo_us[i]) << i;
  EXPECT_EQ(back.azimuth_ddeg, in.azimuth_ddeg);
  EXPECT_EQ(back.left_ticks, in.left_ticks);
  EXPECT_EQ(back.right_ticks, in.right_ticks);
}

TEST(HilLayout, CommandBytesAreTheDocumentedFields) {
  hil_command_t c, back;
  std::memset(&c, 0, sizeof c);
  Le w;
  w.put(&c.tick);
  w.put(&c.out.left_pulse_us);
  w.put(&c.out.right_pulse_us);
  w.put_value(&c.out.step, WF_STEP_LEAVE);
  w.put(&c.out.events);
  w.put(&c.out.e_k_mm);
  w.put(&c.out.v1_mrad_s);
  w.put(&c.out.v2_mrad_s);
  w.put(&c.flags);
  ASSERT_EQ(w.b.size(), HIL_LEN_COMMAND);
  uint8_t body[HIL_MAX_BODY];
  EXPECT_EQ(packed(hil_pack_command(&c, body), body), w.b);
  std::memset(&back, 0xA5, sizeof back);
  hil_frame_t f = frame_of(HIL_T_COMMAND, w.b);
  ASSERT_EQ(hil_unpack_command(&f, &back), HIL_OK);
  EXPECT_EQ(back.tick, c.tick);
  EXPECT_EQ(back.out.left_pulse_us, c.out.left_pulse_us);
  EXPECT_EQ(back.out.right_pulse_us, c.out.right_pulse_us);
  EXPECT_EQ(back.out.step, c.out.step);
  EXPECT_EQ(back.out.events, c.out.events);
  EXPECT_EQ(back.out.e_k_mm, c.out.e_k_mm);
  EXPECT_EQ(back.out.v1_mrad_s, c.out.v1_mrad_s);
  EXPECT_EQ(back.out.v2_mrad_s, c.out.v2_mrad_s);
  EXPECT_EQ(back.flags, c.flags);
}

TEST(HilLayout, BootBytesAreTheDocumentedFields) {
  hil_boot_t b, back;
  std::memset(&b, 0, sizeof b);
  Le w;
  w.put(&b.fw_major);
  w.put(&b.fw_minor);
  w.put(&b.fw_patch);
  w.put(&b.protocol_version);
  w.put(&b.reset_cause);
  w.put(&b.board);
  w.put(&b.flags);
  w.put(&b.stale_timeout_ms);
  w.put(&b.uptime_ms);
  ASSERT_EQ(w.b.size(), HIL_LEN_BOOT);
  uint8_t body[HIL_MAX_BODY];
  EXPECT_EQ(packed(hil_pack_boot(&b, body), body), w.b);
  std::memset(&back, 0xA5, sizeof back);
  hil_frame_t f = frame_of(HIL_T_BOOT, w.b);
  ASSERT_EQ(hil_unpack_boot(&f, &back), HIL_OK);
  EXPECT_EQ(back.fw_major, b.fw_major);
  EXPECT_EQ(back.fw_minor, b.fw_minor);
  EXPECT_EQ(back.fw_patch, b.fw_patch);
  EXPECT_EQ(back.protocol_version, b.protocol_version);
  EXPECT_EQ(back.reset_cause, b.reset_cause);
  EXPECT_EQ(back.board, b.board);
  EXPECT_EQ(back.flags, b.flags);
  EXPECT_EQ(back.stale_timeout_ms, b.stale_timeout_ms);
  EXPECT_EQ(back.uptime_ms, b.uptime_ms);
}

TEST(HilLayout, StatusBytesAreTheDocumentedFields) {
  hil_status_t s, back;
  std::memset(&s, 0, sizeof s);
  Le w;
  w.put(&s.uptime_ms);
  w.put(&s.steps);
  w.put(&s.last_tick);
  w.put(&s.rx_frames);
  w.put(&s.tx_frames);
  w.put(&s.crc_errors);
  w.put(&s.framing_errors);
  w.put(&s.version_errors);
  w.put(&s.type_errors);
  w.put(&s.length_errors);
  w.put(&s.overruns);
  w.put(&s.stale_stops);
  w.put(&s.last_error);
  w.put(&s.step);
  w.put(&s.flags);
  ASSERT_EQ(w.b.size(), HIL_LEN_STATUS);
  uint8_t body[HIL_MAX_BODY];
  EXPECT_EQ(packed(hil_pack_status(&s, body), body), w.b);
  std::memset(&back, 0xA5, sizeof back);
  hil_frame_t f = frame_of(HIL_T_STATUS, w.b);
  ASSERT_EQ(hil_unpack_status(&f, &back), HIL_OK);
  EXPECT_EQ(back.uptime_ms, s.uptime_ms);
  EXPECT_EQ(back.steps, s.steps);
  EXPECT_EQ(back.last_tick, s.last_tick);
  EXPECT_EQ(back.rx_frames, s.rx_frames);
  EXPECT_EQ(back.tx_frames, s.tx_frames);
  EXPECT_EQ(back.crc_errors, s.crc_errors);
  EXPECT_EQ(back.framing_errors, s.framing_errors);
  EXPECT_EQ(back.version_errors, s.version_errors);
  EXPECT_EQ(back.type_errors, s.type_errors);
  EXPECT_EQ(back.length_errors, s.length_errors);
  EXPECT_EQ(back.overruns, s.overruns);
  EXPECT_EQ(back.stale_stops, s.stale_stops);
  EXPECT_EQ(back.last_error, s.last_error);
  EXPECT_EQ(back.step, s.step);
  EXPECT_EQ(back.flags, s.flags);
}

TEST(HilLayout, ErrorBytesAreTheDocumentedFields) {
  hil_error_t e, back;
  std::memset(&e, 0, sizeof e);
  Le w;
  w.put(&e.code);
  w.put(&e.detail);
  w.put(&e.tick);
  ASSERT_EQ(w.b.size(), HIL_LEN_ERROR);
  uint8_t body[HIL_MAX_BODY];
  EXPECT_EQ(packed(hil_pack_error(&e, body), body), w.b);
  std::memset(&back, 0xA5, sizeof back);
  hil_frame_t f = frame_of(HIL_T_ERROR, w.b);
  ASSERT_EQ(hil_unpack_error(&f, &back), HIL_OK);
  EXPECT_EQ(back.code, e.code);
  EXPECT_EQ(back.detail, e.detail);
  EXPECT_EQ(back.tick, e.tick);
}

namespace {

// The SCALARS part as documented: part byte, then the fields in order.
Le scalars_oracle(wf_params_t* p) {
  Le w;
  w.b.push_back(HIL_PARAMS_SCALARS);
  w.put(&p->target_az_ddeg);
  w.put(&p->wall_side);
  w.put(&p->echo_us_per_cm);
  w.put(&p->safe_D_mm);
  w.put(&p->d_mm);
  w.put(&p->kp1_q16);
  w.put(&p->kd1_q16);
  w.put(&p->kp2_q16);
  w.put(&p->kd2_q16);
  w.put(&p->step1_v1_mrad_s);
  w.put(&p->step2_v1_mrad_s);
  w.put(&p->step2_v2_mrad_s);
  w.put(&p->step3_v1_mrad_s);
  w.put(&p->v2_limit_mrad_s);
  w.put(&p->leave_window_ddeg);
  w.put(&p->wheel_radius_um);
  w.put(&p->half_track_um);
  return w;
}

Le ext_oracle(wf_params_t* p) {
  Le w;
  w.b.push_back(HIL_PARAMS_EXT);
  w.put(&p->gate_mm);
  w.put(&p->align_fallback_ddeg);
  w.put(&p->blind_v2_mrad_s);
  w.put(&p->front_guard_mm);
  w.put(&p->max_hits);
  w.put(&p->goal);
  w.put(&p->target_x_mm);
  w.put(&p->target_y_mm);
  w.put(&p->tolerance_mm);
  w.put(&p->half_tick_q10);
  w.put(&p->turn_v2_mrad_s);
  w.put(&p->scan_ddeg);
  w.put(&p->blind_arc_mm);
  w.put(&p->guard_turn_ddeg);
  w.put(&p->lost_leave);
  w.put(&p->loop_leave);
  w.put(&p->side_guard_mm);
  w.put(&p->leave_spin);
  w.put(&p->align_spin_mm);
  w.put(&p->back_mm);
  w.put(&p->side_spin_mm);
  w.put(&p->scan_side_mm);
  return w;
}

}  // namespace

// Packed from the oracle's values, and unpacked into a struct full of
// garbage: the part's fields come back, every other byte stays untouched.
TEST(HilLayout, ParamsScalarsAndExtBytesAreTheDocumentedFields) {
  for (const uint8_t part : {uint8_t{HIL_PARAMS_SCALARS}, uint8_t{HIL_PARAMS_EXT}}) {
    wf_params_t p, back, want;
    std::memset(&p, 0xA5, sizeof p);
    want = p;
    const Le w = part == HIL_PARAMS_SCALARS ? scalars_oracle(&p) : ext_oracle(&p);
    ASSERT_EQ(w.b.size(),
              part == HIL_PARAMS_SCALARS ? HIL_LEN_PARAMS_SCALARS : HIL_LEN_PARAMS_EXT);
    uint8_t body[HIL_MAX_BODY];
    EXPECT_EQ(packed(hil_pack_params(&p, nullptr, part, body), body), w.b) << int{part};
    std::memset(&back, 0x5A, sizeof back);
    std::memset(&want, 0x5A, sizeof want);
    Le again = part == HIL_PARAMS_SCALARS ? scalars_oracle(&want) : ext_oracle(&want);
    ASSERT_EQ(again.b, w.b);
    hil_frame_t f = frame_of(HIL_T_PARAMS, w.b);
    uint8_t got_part = 0xEE;
    ASSERT_EQ(hil_unpack_params(&f, &back, nullptr, &got_part), HIL_OK);
    EXPECT_EQ(got_part, part);
    EXPECT_EQ(std::memcmp(&back, &want, sizeof back), 0) << int{part};
  }
}
