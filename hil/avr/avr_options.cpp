// echorig-avr: command-line parsing with CLI11 (see avr_options.hpp).
#include "avr_options.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <functional>

#include <CLI/CLI.hpp>

#include "echorig/bridge/channels.hpp"

namespace echorig::avr {
namespace {

const char* const kDescription =
    "Runs an ATmega162 firmware (avr-gcc -mmcu=atmega162 ELF) on an emulated\n"
    "board (simavr + echorig's ATmega162 core). USART0 is bridged to a new\n"
    "pseudo-terminal; its slave path is printed on stdout as 'pty: PATH'.";

const char* const kFooter =
    "Pacing (--speed): N = emulated time runs N x the wall clock (fractions\n"
    "allowed); max = never sleep; lockstep = host frames enter exactly one\n"
    "--lockstep-period apart in emulated time and emulated time stands still\n"
    "while the host is silent (deterministic, no wall-clock limit; see\n"
    "hil/avr/README.md).\n"
    "\n"
    "Exit status: 0 on SIGINT/SIGTERM/--stop-after, 1 firmware crash or\n"
    "runtime failure, 2 bad input (flags, firmware file, wrong MCU, refused\n"
    "--pty-link).";

bool parse_double(const std::string& s, double& out) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const double v = strtod(s.c_str(), &end);
  if (errno != 0 || *end != 0 || !std::isfinite(v)) return false;
  out = v;
  return true;
}

using Check = std::function<std::string(const std::string&)>;

Check non_empty(const char* what) {
  return [what](const std::string& v) { return v.empty() ? std::string("empty ") + what : ""; };
}

// A finite number in [lo, hi] (integral if asked); `what` names the unit.
Check number_in(double lo, double hi, bool integral, const std::string& what) {
  return [=](const std::string& v) -> std::string {
    double d = 0;
    if (parse_double(v, d) && d >= lo && d <= hi && (!integral || d == std::floor(d))) return "";
    return "'" + v + "' is not " + what;
  };
}

double speed_of(const std::string& v) {
  if (v == "max") return 0.0;
  if (v == "lockstep") return -1.0;
  double d = 0;
  parse_double(v, d);
  return d;
}

Check speed_check() {
  return [](const std::string& v) -> std::string {
    double d = 0;
    if (v == "max" || v == "lockstep" || (parse_double(v, d) && d > 0 && d <= 1e6)) return "";
    return "'" + v + "' is not 'max', 'lockstep' or a positive factor (<= 1e6)";
  };
}

// The flag table. Strings are checked by the table; conversions follow.
struct Flags {
  std::string speed = "1", lockstep = "100", freq, stop_after, pins = kAvrDefaultPins;
};

void add_flags(CLI::App& app, AvrOptions& o, Flags& f) {
  app.add_option("FIRMWARE.elf", o.elf, "the firmware (avr-gcc -mmcu=atmega162 ELF)");
  app.add_option("--pty-link", o.pty_link, "also make PATH a symlink to the pty slave")
      ->type_name("PATH")->check(non_empty("path"));
  app.add_option("--speed", f.speed, "1|N|max|lockstep: emulated-clock pacing (default 1)")
      ->type_name("S")->check(speed_check());
  app.add_option("--lockstep-period", f.lockstep,
                 "emulated ms granted per host frame batch in lockstep, 1..10000 (default "
                 "100, the firmware's default control period)")
      ->type_name("MS")->check(number_in(1, 10000, false, "a period in ms (1..10000)"));
  app.add_option("--lcm-url", o.lcm_url,
                 std::string("LCM URL (default: env LCM_DEFAULT_URL, else ") +
                     echorig::bridge::kDefaultLcmUrl + ")")
      ->type_name("URL")
      ->check([](const std::string& v) { return echorig::bridge::check_lcm_url(v); });
  app.add_option("--freq", f.freq,
                 "CPU clock in Hz, 1000..40000000 (default: the ELF's .mmcu F_CPU, else "
                 "14745600, the echorig board's crystal)")
      ->type_name("HZ")->check(number_in(1000, 40e6, true, "a clock in Hz (1000..40000000)"));
  app.add_option("--pins", f.pins,
                 std::string("pins to measure and publish on AVR_PINS (default ") +
                     kAvrDefaultPins + " = OC1A,OC1B,OC3A,OC3B)")
      ->type_name("LIST");
  app.add_option("--stop-after", f.stop_after, "exit 0 after S emulated seconds")
      ->type_name("S")
      ->check(number_in(1e-9, 1e9, false, "a positive number of seconds"));
  app.add_option("--report", o.report, "write a JSON summary (speed, ticks, pins) at exit")
      ->type_name("FILE")->check(non_empty("path"));
  app.add_option("--uart-log", o.uart_log,
                 "log USART0 traffic: one line per burst, emulated time in us, '>' to the "
                 "MCU / '<' from it, hex bytes")
      ->type_name("FILE")->check(non_empty("path"));
  app.add_flag("--quiet", o.quiet, "only errors on stderr");
}

void configure(CLI::App& app) {
  app.description(kDescription);
  app.footer(kFooter);
  app.get_formatter()->column_width(30);
}

}  // namespace

std::string avr_usage() {
  CLI::App app{"", "echorig-avr"};
  AvrOptions o;
  Flags f;
  configure(app);
  add_flags(app, o, f);
  return app.help();
}

void print_avr_usage(FILE* f) { fputs(avr_usage().c_str(), f); }

std::string avr_bad_input_text(const std::string& msg) {
  return "echorig-avr: " + msg + "\ntry 'echorig-avr --help'\n";
}

std::string resolve_avr_lcm_url(const std::string& flag) {
  return echorig::bridge::resolve_lcm_url(flag.empty() ? nullptr : flag.c_str());
}

AvrCommandLine parse_avr_command_line(int argc, const char* const* argv) {
  AvrCommandLine r;
  CLI::App app{"", "echorig-avr"};
  Flags f;
  configure(app);
  add_flags(app, r.options, f);
  AvrOptions& o = r.options;
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    r.action = AvrAction::Help;
    return r;
  } catch (const CLI::ParseError& e) {
    r.action = AvrAction::Error;
    r.error = e.what();
    r.options = AvrOptions{};
    return r;
  }
  const std::string perr = parse_pin_list(f.pins, o.pins);
  if (o.elf.empty() || !perr.empty()) {
    r.action = AvrAction::Error;
    r.error = o.elf.empty() ? "no FIRMWARE.elf given" : "--pins: " + perr;
    r.options = AvrOptions{};
    return r;
  }
  o.speed = speed_of(f.speed);
  parse_double(f.lockstep, o.lockstep_ms);
  double d = 0;
  if (parse_double(f.freq, d)) o.freq = static_cast<uint32_t>(d);
  if (!parse_double(f.stop_after, o.stop_after)) o.stop_after = -1.0;
  return r;
}

}  // namespace echorig::avr
