#include "firmware_mcu.hpp"

#include "fake_board.hpp"

namespace hiltest {

FirmwareMcu::FirmwareMcu(uint32_t now_us) { power_on_ = reset(HIL_RESET_POWER_ON, now_us); }

std::vector<uint8_t> FirmwareMcu::reset(uint8_t cause, uint32_t now_us) {
  fake::reset();
  fake::Board& b = fake::board();
  b.now_us = now_us;
  b.reset_cause = cause;
  board_init();
  fw_app_init(&app_, HIL_BOARD_POSIX);
  hil_decoder_init(&from_pc_);
  hil_decoder_init(&from_mcu_);
  return take_tx();
}

std::vector<uint8_t> FirmwareMcu::feed(uint32_t now_us, const uint8_t* data, size_t n) {
  fake::Board& b = fake::board();
  b.now_us = now_us;
  const std::vector<uint8_t> in = tap_pc_bytes(data, n);
  b.rx.insert(b.rx.end(), in.begin(), in.end());
  do {
    fw_app_poll(&app_);  // FW_RX_BUDGET bytes a pass at most
  } while (!b.rx.empty());
  return take_tx();
}

std::vector<uint8_t> FirmwareMcu::take_tx() {
  fake::Board& b = fake::board();
  std::vector<uint8_t> out;
  out.swap(b.tx);
  const uint8_t* p = out.data();
  size_t left = out.size();
  while (left > 0) {
    size_t used = 0;
    hil_frame_t f{};
    const int rc = hil_decoder_feed_buf(&from_mcu_, p, left, &used, &f);
    p += used;
    left -= used;
    if (rc == HIL_DEC_FRAME) tap_mcu_frame(f);
  }
  return out;
}

// Frames end with a 0x00 delimiter: each is decoded on its own (a fresh
// decoder per frame, the running one for the counts) so a lost SENSOR frame
// can be cut out whole.
std::vector<uint8_t> FirmwareMcu::tap_pc_bytes(const uint8_t* data, size_t n) {
  std::vector<uint8_t> kept;
  size_t start = 0;
  for (size_t i = 0; i < n; ++i) {
    if (data[i] != 0 && i + 1 < n) continue;
    hil_decoder_t one;
    hil_decoder_init(&one);
    bool sensor = false;
    for (size_t k = start; k <= i; ++k) {
      hil_frame_t f{};
      if (hil_decoder_feed(&one, data[k], &f) == HIL_DEC_FRAME) sensor = f.type == HIL_T_SENSOR;
      hil_frame_t g{};
      if (hil_decoder_feed(&from_pc_, data[k], &g) == HIL_DEC_FRAME) {
        hellos += g.type == HIL_T_HELLO;
        sensors += g.type == HIL_T_SENSOR;
      }
    }
    if (!(sensor && lose_sensors)) kept.insert(kept.end(), data + start, data + i + 1);
    start = i + 1;
  }
  return kept;
}

void FirmwareMcu::tap_mcu_frame(const hil_frame_t& f) {
  if (f.type == HIL_T_ACK) {
    hil_ack_t a{};
    if (hil_unpack_ack(&f, &a) == HIL_OK && a.ref_type == HIL_T_PARAMS &&
        a.part == HIL_PARAMS_APPLY && a.code == HIL_OK)
      ++params_applied;
  } else if (f.type == HIL_T_COMMAND) {
    hil_command_t c{};
    if (hil_unpack_command(&f, &c) != HIL_OK) return;
    if (c.flags & HIL_FLAG_REPEAT) {
      ++repeats;
    } else {
      outputs.push_back(c.out);
      output_ticks.push_back(c.tick);
    }
  }
}

std::vector<uint8_t> status_frame_bytes(uint32_t uptime_ms) {
  hil_status_t s{};
  s.uptime_ms = uptime_ms;
  s.flags = HIL_FLAG_PARAMS_SET;
  uint8_t w[HIL_MAX_WIRE];
  const size_t n = hil_encode_status(&s, w, sizeof w);
  return std::vector<uint8_t>(w, w + n);
}

}  // namespace hiltest
