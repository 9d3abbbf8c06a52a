// The real firmware (fw_app, HIL mode) on the tests' fake board
// (tests/hil/firmware/fake_board.cpp), as a byte machine for the adapter
// tests: bytes from the PC in at a time, the bytes the firmware sent out.
// The dialogue (BOOT, HELLO, PARAMS + ACK, SENSOR -> wf_step -> COMMAND,
// repeats, STATUS heartbeats, stale stops) is the firmware's own, so the
// adapter is tested against what runs on the ATmega162.
//
// On top, taps decode both directions of the line (what crossed it, not the
// firmware's own counters) and one line fault the firmware cannot produce
// itself: lose_sensors drops every SENSOR frame before the firmware sees it
// (a line that eats the PC's frames, for the retry and give-up tests).
//
// The fake board is one global, so one FirmwareMcu may exist at a time in a
// process; time is whatever the caller passes (virtual or wall clock).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "echorig/fw/fw_app.h"
#include "echorig/hil/protocol.h"

namespace hiltest {

class FirmwareMcu {
 public:
  // Powered on at now_us; its power-on BOOT is in power_on_bytes().
  explicit FirmwareMcu(uint32_t now_us = 0);

  // A reset with this cause (HIL_RESET_*) at now_us: the firmware starts
  // over; returns the BOOT it sends at once.
  std::vector<uint8_t> reset(uint8_t cause, uint32_t now_us);
  // The main loop at now_us after the bytes from the PC have arrived (run
  // until they are consumed; n = 0: just a pass for the firmware's timers).
  // Returns the bytes the firmware sent.
  std::vector<uint8_t> feed(uint32_t now_us, const uint8_t* data, size_t n);
  std::vector<uint8_t> poll(uint32_t now_us) { return feed(now_us, nullptr, 0); }
  const std::vector<uint8_t>& power_on_bytes() const { return power_on_; }

  // The firmware's state.
  const fw_app_t& app() const { return app_; }
  bool params_set() const { return (app_.st.flags & HIL_FLAG_PARAMS_SET) != 0; }
  const wf_params_t& params() const { return app_.params; }
  hil_link_params_t link() const { return hil_link_params_t{app_.period_ms, app_.stale_periods}; }
  uint32_t steps() const { return app_.st.steps; }

  // Line fault (see the top of this file).
  bool lose_sensors = false;
  // Taps. PC -> MCU: HELLO and SENSOR frames (lost ones included).
  uint32_t hellos = 0, sensors = 0;
  // MCU -> PC: OK ACKs of PARAMS APPLY, COMMANDs flagged REPEAT, and the
  // output of every other COMMAND with its tick, in order.
  uint32_t params_applied = 0, repeats = 0;
  std::vector<wf_output_t> outputs;
  std::vector<uint32_t> output_ticks;

 private:
  std::vector<uint8_t> take_tx();
  std::vector<uint8_t> tap_pc_bytes(const uint8_t* data, size_t n);
  void tap_mcu_frame(const hil_frame_t& f);

  fw_app_t app_{};
  hil_decoder_t from_pc_{}, from_mcu_{};
  std::vector<uint8_t> power_on_;
};

// A STATUS frame as the firmware would send it (for truncation tests).
std::vector<uint8_t> status_frame_bytes(uint32_t uptime_ms);

}  // namespace hiltest
