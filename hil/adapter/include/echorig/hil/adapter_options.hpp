// echorig-hil: the command line of the serial-to-LCM adapter. Pure:
// parsing and checking flags only (no device, no scenario file, no LCM);
// the work is adapter_loop.hpp's run_adapter().
#pragma once

#include <cstdio>
#include <cstdint>
#include <string>

namespace echorig {
namespace hil {

/// Everything echorig-hil takes from its command line (validated values).
struct AdapterOptions {
  std::string port;               ///< --port: serial device path (required)
  int baud = 115200;              ///< --baud: one of supported_bauds(), baud
  std::string lcm_url;            ///< --lcm-url; "" = env LCM_DEFAULT_URL, else the default
  double stats_period_s = 1.0;    ///< --stats-period: s between HIL_STATS, 0.05..3600
  double retry_s = 0.5;           ///< --retry: s between attempts to open the device, 0.05..60
  double answer_timeout_s = 0.0;  ///< --answer-timeout: s, 0.001..10; 0 = auto
  bool quiet = false;             ///< --quiet: only warnings and errors
  bool lockstep = false;          ///< --lockstep: the device is an emulated board in lockstep
  std::string scenario_path;      ///< SCENARIO.yaml; "" = the built-in scenario
  int64_t run_id = 0;             ///< --run-id: the run to follow; 0 = the first one seen
};

/// What the command line asks for.
enum class AdapterAction {
  Run,    ///< options are valid
  Help,   ///< usage text on stdout, exit 0
  Error,  ///< bad input: `error` says what (names the flag), exit 2
};

/// Result of parse_adapter_command_line: options valid only when action == Run.
struct AdapterCommandLine {
  AdapterAction action = AdapterAction::Run;
  AdapterOptions options;
  std::string error;  ///< set when action == Error, without the "echorig-hil: " prefix
};

/// Parses argv[1..argc-1] (argv[0] = program) with CLI11. Checks the form
/// of every flag value; does not open anything. The first problem found is
/// reported.
AdapterCommandLine parse_adapter_command_line(int argc, const char* const* argv);

/// The usage text (`echorig-hil --help`), generated from the flag table.
std::string adapter_usage();
/// Writes adapter_usage() to `f` (not owned).
void print_adapter_usage(FILE* f);

/// The stderr text of a bad-input error: "echorig-hil: MSG" and
/// "echorig-hil: try --help", each newline-terminated.
std::string adapter_bad_input_text(const std::string& msg);

}  // namespace hil
}  // namespace echorig
