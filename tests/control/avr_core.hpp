// The control core on the emulated ATmega162, in process: a small firmware
// (tests/control/wfcore_fw.c) that runs wf_step on HIL PARAMS / SENSOR
// frames, PA0 high around wf_step_output and PA1 around wf_step_update. Used by the AVR equivalence test
// (host core == AVR core, bit for bit, tick by tick in closed loop) and by
// control_cycles (wf_step cycles per step on the paper run, both goal modes).
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "echorig/control/wallfollow.h"
#include "echorig/scenario.hpp"

namespace echorig::testing {

class AvrCore {
 public:
  // Loads `elf`; nullptr and *err on failure.
  static std::unique_ptr<AvrCore> load(const std::string& elf, std::string* err);
  ~AvrCore();
  // Sends every PARAMS part and APPLY; false (with *err) unless all ACK OK.
  bool apply(const wf_params_t& p, std::string* err);
  // Sends every PARAMS part and APPLY: the MCU's wf_params_check result
  // (WF_OK or the WF_EPARAM_* of its NAK), -1 (with *err) on a link failure.
  int check(const wf_params_t& p, std::string* err);
  // One wf_step on the MCU: its output, the cycles of wf_step_output (PA0
  // high) and of wf_step_update (PA1 high), each minus the pulse overhead.
  // nullopt when the MCU did not answer.
  std::optional<wf_output_t> step(const wf_input_t& in, uint64_t* cycles,
                                  uint64_t* update_cycles = nullptr);
  // Profiling (slow): while set, the cycles of every instruction run with
  // PA0 high are added to (*pc_cycles)[byte address]. nullptr stops it.
  // only_tick >= 0: only the step of that input tick is profiled.
  void set_profile(std::map<uint32_t, uint64_t>* pc_cycles, int64_t only_tick = -1);

 private:
  struct Impl;
  std::unique_ptr<Impl> m_;
  AvrCore();
};

// One closed-loop run (World + host core) with every tick's input also
// stepped on the MCU: counts and cycles.
struct AvrLoopResult {
  int64_t ticks = 0;
  int64_t mismatches = 0;        // ticks whose MCU output differs from the host's
  int64_t first_mismatch = -1;   // tick
  std::vector<uint32_t> cycles;         // per tick: wf_step_output (the decision)
  std::vector<uint32_t> update_cycles;  // per tick: wf_step_update (after it)
  std::vector<uint8_t> step;     // host step before each tick
  bool reached = false;
  std::string error;             // empty when the MCU answered every tick
};
AvrLoopResult run_with_avr(const Scenario& sc, AvrCore& mcu);

}  // namespace echorig::testing
