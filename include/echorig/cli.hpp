// echorig command-line helpers shared by the mains (echorig-sim,
// echorig-controller): exit codes, flag values, strict numbers, the LCM URL
// flag and the stop-signal set-up. Header-only; no state beyond what the
// caller passes in. Messages go to stderr as "PROG: what is wrong".
#pragma once

#include <signal.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <string>

namespace echorig {
namespace cli {

// Exit status of every main: 0 done, 1 runtime failure, 2 bad input
// (flags, files, scenario).
constexpr int kExitOk = 0;
constexpr int kExitRuntime = 1;
constexpr int kExitBadInput = 2;

// Prints "PROG: MSG" and a pointer to --help on stderr, exits kExitBadInput.
[[noreturn]] inline void bad_input(const char* prog, const std::string& msg) {
  std::fprintf(stderr, "%s: %s\n(run %s --help for usage)\n", prog, msg.c_str(), prog);
  std::exit(kExitBadInput);
}

// True if `arg` is the flag `name` ("--name") or "--name=VALUE".
inline bool is_flag(const std::string& arg, const std::string& name) {
  return arg == name || arg.rfind(name + "=", 0) == 0;
}

// The value of the flag `name` found at argv[i]: the text after "=", or the
// next argument (then i is advanced). A missing or empty value is bad input.
inline std::string flag_value(const char* prog, int argc, char** argv, int& i,
                              const std::string& name) {
  const std::string arg = argv[i];
  std::string v;
  if (arg.size() > name.size() && arg[name.size()] == '=') {
    v = arg.substr(name.size() + 1);
  } else {
    if (i + 1 >= argc) bad_input(prog, name + " needs a value");
    v = argv[++i];
  }
  if (v.empty()) bad_input(prog, name + ": empty value");
  return v;
}

// A plain decimal number as written in a scenario file ("12", "-0.5",
// "2.5e3"): no hex, no inf/nan, no white space or trailing text, finite.
inline std::optional<double> parse_decimal(const std::string& s) {
  if (s.empty() || s.find_first_not_of("0123456789+-.eE") != std::string::npos ||
      s.find_first_of("0123456789") == std::string::npos)
    return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (!end || *end != '\0' || !std::isfinite(v)) return std::nullopt;
  return v;
}

// Checks a --run-id value: a nonzero decimal 64-bit integer (CLI11 alone
// would saturate one that does not fit). Returns an error message or "".
inline std::string check_run_id(const std::string& v) {
  int64_t id = 0;
  const char* end = v.data() + v.size();
  const auto r = std::from_chars(v.data(), end, id);
  if (v.empty() || r.ec != std::errc() || r.ptr != end)
    return "must be a decimal 64-bit integer, got \"" + v.substr(0, 40) + "\"";
  if (id == 0) return "must not be 0";
  return {};
}

// SIGINT and SIGTERM call `handler` (no SA_RESTART, so a blocking wait
// returns early with EINTR); SIGPIPE is ignored.
inline void install_stop_handler(void (*handler)(int)) {
  struct sigaction sa;
  std::memset(&sa, 0, sizeof sa);
  sa.sa_handler = handler;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  signal(SIGPIPE, SIG_IGN);
}

}  // namespace cli
}  // namespace echorig
