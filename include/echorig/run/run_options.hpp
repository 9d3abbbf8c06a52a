// echorig run: the command line of the `echorig` executable. Pure: parsing
// and checking flags only (no files, no processes); the work is
// run_session.hpp's run_experiment(). The flags are CLI11's; --help is
// generated from them.
#pragma once

#include <optional>
#include <string>

namespace echorig::run {

/// Who answers the sim's ticks. Each kind is one row of the child table
/// (children.hpp); adding a kind means one enumerator, one name here and
/// one row there.
enum class ControllerKind {
  Native,    ///< echorig-controller
  Hil,       ///< echorig-hil with a real board on --port
  Firmware,  ///< echorig-avr (the emulated board) + echorig-hil on its pty
  External,  ///< any program (--controller-cmd), run by /bin/sh -c
  FirmwareRobot,  ///< echorig-cosim: the robot-mode firmware and the World in one
                  ///< process, at pin level (it takes the sim's place)
};

/// "native", "hil", "firmware", "external", "firmware-robot" (summary.json, messages).
const char* controller_kind_name(ControllerKind k);

/// Everything `echorig run` takes from its command line (validated values).
struct RunOptions {
  std::optional<std::string> scenario_path;  ///< SCENARIO.yaml; none = built-in scenario
  std::string out_dir;             ///< --out; "" = out/<scenario-name>
  ControllerKind controller = ControllerKind::Native;
  std::string controller_cmd;      ///< --controller-cmd (External): a /bin/sh command line
  std::string lcm_url;             ///< --lcm-url; "" = a private URL picked per run
  std::string port;                ///< --port: serial device (controller hil only)
  long baud = 115200;              ///< --baud, 300..4000000 baud
  std::string firmware;            ///< --firmware ELF path ("" = the default one of the kind)
  std::string mode;                ///< --mode lockstep|realtime ("" = the scenario's)
  std::string avr_speed;           ///< --avr-speed for echorig-avr --speed ("" = its default)
  double stall_timeout_s = 10.0;   ///< --stall-timeout, s of wall time: no WHEEL_CMD / no message
  bool quiet = false;              ///< --quiet: errors only
};

/// What the command line asks for.
enum class RunAction {
  Run,      ///< `echorig run ...`: options are valid
  Help,     ///< usage text on stdout, exit 0
  Version,  ///< version on stdout, exit 0
  Usage,    ///< no command at all: usage text on stderr, exit 2
  Error,    ///< bad input: `error` says what (names the flag), exit 2
};

/// Result of parse_run_command_line: options valid only when action == Run.
struct RunCommandLine {
  RunAction action = RunAction::Run;
  RunOptions options;
  std::string error;  ///< set when action == Error, without the "echorig: " prefix
};

/// The usage text (`echorig run --help`), generated from the flags.
std::string run_usage();

/// The list of commands (`echorig --help` prints it before run_usage()).
std::string commands_usage();

/// Parses the whole command line (argv[0] = program, argv[1] = command).
/// Checks the form of every flag value and their combinations; does not
/// look at files. The first problem found is reported.
RunCommandLine parse_run_command_line(int argc, const char* const* argv);

/// The stderr text of a bad-input error: "echorig: MSG" and a pointer to
/// `echorig run --help`, newline-terminated.
std::string bad_input_text(const std::string& msg);

}  // namespace echorig::run
