// echorig-cosim: the command line and the program around CoSim (cosim.hpp):
// the robot's own firmware in the emulated ATmega162, closed-loop against
// the World at pin level, in one process, deterministic.
//
//   echorig-cosim FIRMWARE.elf [SCENARIO.yaml] [--out DIR] [--lcm-url URL]
//                 [--run-id N] [--compass-sentence HDG|HDM|HDT]
//                 [--compass-decimals N] [--compass-baud B] [--quiet]
//
// --out DIR: summary.json, trajectory.csv and trajectory.svg as `echorig
// run` writes them (summary controller "firmware-robot"). --lcm-url: also
// publish the run's messages there (ROBOT_STATE, SONAR, WHEEL_CMD,
// CONTROLLER_STATUS, SIM_EVENT), each carrying --run-id, so `echorig run
// --controller firmware-robot` records them like any run. Exit: 0 the run
// ended (target or duration; its success is in summary.json), 1 the firmware
// crashed, halted or did not answer, or an output could not be written, 2
// bad input (flags, files, a scenario the firmware refuses).
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "devices.hpp"

namespace echorig::avr {

struct CosimOptions {
  std::string elf;                          ///< FIRMWARE.elf (required)
  std::optional<std::string> scenario;      ///< SCENARIO.yaml; none = the built-in one
  std::string out_dir;                      ///< --out ("" = no files)
  std::string lcm_url;                      ///< --lcm-url ("" = no LCM)
  int64_t run_id = 0;                       ///< --run-id (> 0 when given)
  CompassFormat compass;                    ///< --compass-*
  bool quiet = false;
};

enum class CosimAction { Run, Help, Error };
struct CosimCommandLine {
  CosimAction action = CosimAction::Run;
  CosimOptions options;
  std::string error;  ///< without the "echorig-cosim: " prefix
  std::string usage;  ///< the --help text
};

/// Parses argv with CLI11 and checks every value (no files opened).
CosimCommandLine parse_cosim_command_line(int argc, const char* const* argv);

/// Runs it; returns the exit status. Messages go to stderr.
int run_cosim(const CosimOptions& o);

}  // namespace echorig::avr
