// echorig run: command-line parsing with CLI11 (see run_options.hpp).
#include "echorig/run/run_options.hpp"

#include <CLI/CLI.hpp>

#include <cmath>
#include <vector>

namespace echorig::run {

const char* controller_kind_name(ControllerKind k) {
  switch (k) {
    case ControllerKind::Native: return "native";
    case ControllerKind::Hil: return "hil";
    case ControllerKind::Firmware: return "firmware";
    case ControllerKind::External: return "external";
    case ControllerKind::FirmwareRobot: return "firmware-robot";
  }
  return "native";
}

std::string bad_input_text(const std::string& msg) {
  return "echorig: " + msg + "\n(try 'echorig run --help')\n";
}

namespace {

const char* const kFooter =
    "Without SCENARIO it runs the built-in paper scenario (Wu et al. 2017,\n"
    "Figs. 10-11). Writes DIR/run.lcmlog (the run's own channels), summary.json,\n"
    "trajectory.csv, trajectory.svg, replay.html (open it in a browser: the run\n"
    "replayed), sim_state.csv and one <process>.log per child.\n"
    "--controller-cmd runs CMD with LCM_DEFAULT_URL set (and ECHORIG_RUN_ID once the\n"
    "sim takes echorig's run id); its "
    "output goes to DIR/controller.log.\n"
    "Programs are found next to echorig (build tree) or in ../libexec/echorig/\n"
    "(installed); override with ECHORIG_SIM_BIN, ECHORIG_CONTROLLER_BIN,\n"
    "ECHORIG_HIL_BIN, ECHORIG_AVR_BIN, ECHORIG_FIRMWARE_ELF.\n"
    "Exit status: 0 success (target reached, no collision); 1 the run failed\n"
    "(collision, timeout, target not reached, a process died, another run on the\n"
    "LCM URL); 2 bad input; 130 interrupted.";

// Thrown by the combination checks at the first problem; caught in
// parse_run_command_line (never escapes it).
struct BadFlag {
  std::string msg;
};

std::string check_avr_speed(const std::string& v) {
  if (v == "max" || v == "lockstep") return "";
  char* end = nullptr;
  const double f = std::strtod(v.c_str(), &end);
  if (!v.empty() && *end == '\0' && f > 0.0 && std::isfinite(f)) return "";
  return "expected max, lockstep or a positive factor, got '" + v + "'";
}

std::string check_nonempty(const std::string& v) { return v.empty() ? "empty value" : ""; }

// Every flag of `echorig run`, bound to `o` (and `kind`, `scenario`).
void add_flags(CLI::App& app, RunOptions& o, std::string& kind, std::string& scenario) {
  const CLI::Validator nonempty(check_nonempty, "");
  app.add_option("SCENARIO", scenario, "scenario file (default: the built-in paper scenario)");
  app.add_option("--out", o.out_dir, "output directory (default: out/<scenario-name>)")
      ->type_name("DIR")->check(nonempty);
  app.add_option("--controller", kind,
                 "native (default) | hil | firmware | firmware-robot | external")
      ->type_name("KIND")
      ->check(CLI::IsMember({"native", "hil", "firmware", "firmware-robot", "external"}));
  app.add_option("--controller-cmd", o.controller_cmd,
                 "run CMD (a /bin/sh command line) as the controller")
      ->type_name("'CMD ARGS...'")->check(nonempty);
  app.add_option("--lcm-url", o.lcm_url,
                 "LCM URL of every process (default: a free private\n"
                 "udpm://239.255.76.67:<port>?ttl=0&recv_buf_size=2097152;\n"
                 "LCM_DEFAULT_URL is ignored)")
      ->type_name("URL")->check(nonempty);
  app.add_option("--port", o.port, "serial device of the board (--controller hil)")
      ->type_name("DEVICE")->check(nonempty);
  app.add_option("--baud", o.baud, "serial baud rate (default 115200)")
      ->type_name("N")->check(CLI::Range(300L, 4000000L));
  app.add_option("--firmware", o.firmware,
                 "firmware image (--controller firmware / firmware-robot; default:\n"
                 "the one built or installed with echorig, or $ECHORIG_FIRMWARE_ELF /\n"
                 "$ECHORIG_FIRMWARE_ROBOT_ELF)")
      ->type_name("ELF")->check(nonempty);
  app.add_option("--avr-speed", o.avr_speed,
                 "emulated-clock pacing of echorig-avr (--controller firmware;\n"
                 "default lockstep when the sim runs lockstep, else 1 = real time)")
      ->type_name("1|N|max|lockstep")->check(CLI::Validator(check_avr_speed, ""));
  app.add_option("--mode", o.mode, "sim pacing (default: the scenario's)")
      ->type_name("lockstep|realtime")->check(CLI::IsMember({"lockstep", "realtime"}));
  app.add_option("--stall-timeout", o.stall_timeout_s,
                 "give up (exit 1) when no WHEEL_CMD, or nothing at all, arrives\n"
                 "for S seconds of wall time (default 10)")
      ->type_name("S")->check(CLI::Validator(
          [](const std::string& v) {
            const double t = std::strtod(v.c_str(), nullptr);
            return t >= 0.1 && t <= 3600.0 ? std::string() : "expected seconds in [0.1, 3600]";
          },
          ""));
  app.add_flag("-q,--quiet", o.quiet, "no progress and no summary (errors only)")
      ->disable_flag_override();
  app.footer(kFooter);
}

// The flags only some controller kinds use.
void check_kind_flags(const RunOptions& o) {
  if (o.controller == ControllerKind::Hil && o.port.empty()) {
    throw BadFlag{"--controller hil needs --port DEVICE (the board's serial device)"};
  }
  if (o.controller != ControllerKind::Hil && !o.port.empty()) {
    throw BadFlag{"--port is only used with --controller hil"};
  }
  const bool fw = o.controller == ControllerKind::Firmware ||
                  o.controller == ControllerKind::FirmwareRobot;
  if (!fw && !o.firmware.empty()) {
    throw BadFlag{"--firmware is only used with --controller firmware or firmware-robot"};
  }
  if (o.controller != ControllerKind::Firmware && !o.avr_speed.empty()) {
    throw BadFlag{"--avr-speed is only used with --controller firmware (firmware-robot runs "
                  "on emulated time only)"};
  }
}

// Combinations CLI11 cannot express.
void check_combinations(RunOptions& o, const std::string& kind) {
  if (!o.controller_cmd.empty()) {
    if (!kind.empty() && kind != "external") {
      throw BadFlag{"--controller-cmd runs an external controller: it cannot be combined "
                    "with --controller " + kind};
    }
    o.controller = ControllerKind::External;
  } else if (kind == "external") {
    throw BadFlag{"--controller external needs --controller-cmd 'CMD ARGS...'"};
  } else if (kind == "hil") {
    o.controller = ControllerKind::Hil;
  } else if (kind == "firmware") {
    o.controller = ControllerKind::Firmware;
  } else if (kind == "firmware-robot") {
    o.controller = ControllerKind::FirmwareRobot;
  }
  check_kind_flags(o);
}

const char* const kDescription =
    "Runs one experiment as separate processes (the controller side and the\n"
    "sim) on a private LCM URL, records it and writes the reports.";

}  // namespace

std::string commands_usage() {
  return "Usage: echorig COMMAND ...\n"
         "Commands:\n"
         "  run [SCENARIO] [OPTIONS]   one experiment as separate processes (below)\n"
         "  sweep SPEC [OPTIONS]       many runs in-process from a sweep spec\n"
         "                             (echorig sweep --help; echorig sweep merge --help)\n"
         "  --version                  the version\n\n";
}

std::string run_usage() {
  RunOptions o;
  std::string kind, scenario;
  CLI::App app(kDescription, "echorig run");
  add_flags(app, o, kind, scenario);
  return app.help();
}

RunCommandLine parse_run_command_line(int argc, const char* const* argv) {
  RunCommandLine r;
  if (argc < 2) {
    r.action = RunAction::Usage;
    return r;
  }
  const std::string cmd = argv[1];
  if (cmd == "-h" || cmd == "--help" || cmd == "help") {
    r.action = RunAction::Help;
    return r;
  }
  if (cmd == "--version") {
    r.action = RunAction::Version;
    return r;
  }
  if (cmd != "run") {
    r.action = RunAction::Error;
    r.error = "unknown command '" + cmd + "' (the commands are 'run' and 'sweep')";
    return r;
  }
  std::string kind, scenario;
  CLI::App app(kDescription, "echorig run");
  add_flags(app, r.options, kind, scenario);
  std::vector<std::string> args;  // CLI11 takes them last first
  for (int i = argc - 1; i >= 2; --i) args.emplace_back(argv[i]);
  try {
    app.parse(args);
    if (!scenario.empty()) r.options.scenario_path = scenario;
    check_combinations(r.options, kind);
  } catch (const CLI::CallForHelp&) {
    r = RunCommandLine{};
    r.action = RunAction::Help;
  } catch (const CLI::ParseError& e) {
    r = RunCommandLine{};
    r.action = RunAction::Error;
    r.error = e.what();
  } catch (const BadFlag& e) {
    r = RunCommandLine{};
    r.action = RunAction::Error;
    r.error = e.msg;
  }
  return r;
}

}  // namespace echorig::run
