// echorig-hil: command-line parsing with CLI11 (see adapter_options.hpp).
#include "echorig/hil/adapter_options.hpp"

#include "echorig/cli.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <functional>

#include <CLI/CLI.hpp>

#include "echorig/hil/serial_port.hpp"
#include "echorig/bridge/channels.hpp"

namespace echorig {
namespace hil {

namespace {

const char* const kDescription =
    "Serial-to-LCM adapter: connects a board speaking the echorig HIL wire protocol\n"
    "(a real ATmega162 on /dev/ttyUSB0, the emulated board's pty, or the firmware's\n"
    "host build) to the sim, in place of echorig-controller.";

const char* const kFooter =
    "Subscribes SONAR, COMPASS, ENCODERS, SIM_EVENT; publishes WHEEL_CMD,\n"
    "CONTROLLER_STATUS, HIL_BOOT, HIL_STATUS, HIL_ERROR, HIL_STATS. Exits 0 on\n"
    "SIM_EVENT RUN_FINISHED or SIGINT/SIGTERM, 2 on bad arguments, a scenario\n"
    "it cannot use, or a --port that is not a serial device.";

bool parse_number(const std::string& v, double& out) {
  char* end = nullptr;
  errno = 0;
  const double d = std::strtod(v.c_str(), &end);
  if (v.empty() || errno != 0 || *end != '\0' || !std::isfinite(d)) return false;
  out = d;
  return true;
}

using Check = std::function<std::string(const std::string&)>;

Check seconds_in(double lo, double hi) {
  return [=](const std::string& v) -> std::string {
    double d = 0;
    if (parse_number(v, d) && d >= lo && d <= hi) return "";
    return "expected seconds in [" + std::to_string(lo) + ", " + std::to_string(hi) +
           "], got '" + v + "'";
  };
}

Check non_empty(const char* what) {
  return [what](const std::string& v) { return v.empty() ? std::string("empty ") + what : ""; };
}

Check baud_check() {
  return [](const std::string& v) -> std::string {
    char* end = nullptr;
    errno = 0;
    const long b = std::strtol(v.c_str(), &end, 10);
    if (!v.empty() && errno == 0 && *end == '\0' && b > 0 && b <= 100000000 &&
        baud_supported(static_cast<int>(b)))
      return "";
    std::string list;
    for (int s : supported_bauds()) list += " " + std::to_string(s);
    return "unsupported baud rate '" + v + "' (supported:" + list + ")";
  };
}

// Number flags are taken as text, checked by the table, converted after.
struct Flags {
  std::string baud = "115200", stats = "1", retry = "0.5", answer;
};

void add_flags(CLI::App& app, AdapterOptions& o, Flags& f) {
  app.add_option("SCENARIO.yaml", o.scenario_path,
                 "scenario whose controller parameters are sent to the MCU (default: the "
                 "built-in paper scenario)");
  app.add_option("--port", o.port, "serial device (required)")
      ->type_name("DEVICE")->check(non_empty("device path"));
  std::string bauds;
  for (int s : supported_bauds()) bauds += (bauds.empty() ? "" : " ") + std::to_string(s);
  app.add_option("--baud", f.baud, "one of " + bauds + " (default 115200)")
      ->type_name("N")->check(baud_check());
  app.add_option("--lcm-url", o.lcm_url,
                 std::string("LCM URL (default: $LCM_DEFAULT_URL, else ") +
                     echorig::bridge::kDefaultLcmUrl + ")")
      ->type_name("URL")
      ->check([](const std::string& v) { return echorig::bridge::check_lcm_url(v); });
  app.add_option("--stats-period", f.stats,
                 "seconds between HIL_STATS messages, 0.05..3600 (default 1)")
      ->type_name("S")->check(seconds_in(0.05, 3600));
  app.add_option("--retry", f.retry,
                 "seconds between attempts to open a missing device, 0.05..60 (default 0.5)")
      ->type_name("S")->check(seconds_in(0.05, 60));
  app.add_option("--answer-timeout", f.answer,
                 "resend a SENSOR frame with no COMMAND after S seconds, 0.001..10 "
                 "(default: max(30 ms, 4 x wire time of a tick)); not with --lockstep")
      ->type_name("S")->check(seconds_in(0.001, 10));
  app.add_flag("--lockstep", o.lockstep,
               "the device is an emulated board in lockstep (echorig-avr --speed lockstep): "
               "its time advances only with the frames sent to it, so every frame is sent "
               "once and its answer waited for as long as it takes (no re-sends, no tick "
               "given up on the wall clock)");
  app.add_option("--run-id", o.run_id,
                 "follow this run only (default: the first run whose sensors arrive); "
                 "messages of other runs are ignored and counted")
      ->type_name("ID")->check(CLI::Validator(echorig::cli::check_run_id, "ID", "run id"));
  app.add_flag("--quiet", o.quiet, "only warnings and errors on stderr");
}

void configure(CLI::App& app) {
  app.description(kDescription);
  app.footer(kFooter);
  app.get_formatter()->column_width(26);
}

AdapterCommandLine error(const std::string& msg) {
  AdapterCommandLine r;
  r.action = AdapterAction::Error;
  r.error = msg;
  return r;
}

}  // namespace

std::string adapter_usage() {
  CLI::App app{"", "echorig-hil"};
  AdapterOptions o;
  Flags f;
  configure(app);
  add_flags(app, o, f);
  return app.help();
}

void print_adapter_usage(FILE* f) { std::fputs(adapter_usage().c_str(), f); }

std::string adapter_bad_input_text(const std::string& msg) {
  return "echorig-hil: " + msg + "\nechorig-hil: try --help\n";
}

AdapterCommandLine parse_adapter_command_line(int argc, const char* const* argv) {
  AdapterCommandLine r;
  CLI::App app{"", "echorig-hil"};
  Flags f;
  configure(app);
  add_flags(app, r.options, f);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    r.action = AdapterAction::Help;
    return r;
  } catch (const CLI::ParseError& e) {
    return error(e.what());
  }
  AdapterOptions& o = r.options;
  if (app.count("--port") == 0) return error("--port DEVICE is required");
  if (o.lockstep && !f.answer.empty())
    return error("--answer-timeout: not used with --lockstep (nothing is re-sent)");
  o.baud = static_cast<int>(std::strtol(f.baud.c_str(), nullptr, 10));
  parse_number(f.stats, o.stats_period_s);
  parse_number(f.retry, o.retry_s);
  if (!f.answer.empty()) parse_number(f.answer, o.answer_timeout_s);
  return r;
}

}  // namespace hil
}  // namespace echorig
