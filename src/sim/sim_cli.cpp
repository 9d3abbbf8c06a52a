#include "sim_cli.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "echorig/bridge/channels.hpp"
#include "echorig/cli.hpp"
#include "echorig/scenario_io.hpp"

namespace echorig {
namespace sim {

const char* const kSimDescription =
    "Simulates the robot of SCENARIO (default: the built-in paper hexagon) and\n"
    "talks LCM: publishes MISSION (the run id, start, target, servo curves)\n"
    "before tick 0, then every control tick SONAR, COMPASS, ENCODERS and\n"
    "ROBOT_STATE; applies WHEEL_CMD; publishes SIM_EVENT (collisions, command\n"
    "timeouts, target reached) and finally SIM_EVENT RUN_FINISHED.\n"
    "Lockstep: after tick k the sim waits for the WHEEL_CMD of tick k of its\n"
    "run, re-sending tick k and MISSION every 100 ms of wall time until it\n"
    "comes; no wall-clock timeout alters the run, --lockstep-give-up only ends\n"
    "it as failed. Real time: paced to the wall clock, the latest command wins,\n"
    "no command for the command timeout stops the servos.\n"
    "Exit status: 0 run finished (target, duration or SIGINT/SIGTERM), 2 bad\n"
    "flags or scenario (also an --lcm-url that is not PROVIDER://..., a\n"
    "--state-csv that cannot be created), 1 runtime failure (LCM, the CSV, or\n"
    "a lockstep run given up).";

namespace {

std::string check_url(const std::string& u) { return bridge::check_lcm_url(u); }

std::string check_duration(const std::string& v) {
  const std::optional<double> d = cli::parse_decimal(v);
  if (!d || !(*d > 0.0)) return "expected a positive number of seconds, got \"" + v + "\"";
  return {};
}

// CLI11's NonNegativeNumber names its range up to DBL_MAX in 300 digits.
std::string check_give_up(const std::string& v) {
  const std::optional<double> d = cli::parse_decimal(v);
  if (!d || !(*d >= 0.0)) return "expected seconds >= 0 (0 = never), got \"" + v + "\"";
  return {};
}

}  // namespace

void add_sim_flags(CLI::App& app, SimOptions& o) {
  // A flag given twice: the last one wins (callers append overrides).
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  app.add_option("scenario", o.scenario_path, "scenario file (YAML)");
  app.add_option("--lcm-url", o.lcm_url,
                 std::string("LCM URL (default: env LCM_DEFAULT_URL, else ") +
                     bridge::kDefaultLcmUrl + ")")
      ->check(CLI::Validator(check_url, "URL", "LCM URL"));
  app.add_option("--mode", o.mode, "override sim.mode")->check(CLI::IsMember({"lockstep", "realtime"}));
  app.add_option_function<std::string>(
         "--duration", [&o](const std::string& v) { o.duration = *cli::parse_decimal(v); },
         "override sim.duration (simulated seconds, > 0)")
      ->check(CLI::Validator(check_duration, "S", "seconds"));
  app.add_option("--state-csv", o.state_csv, "write one robot-state row per control tick");
  app.add_option("--run-id", o.run_id,
                 "the run id stamped into every message (nonzero; default: random)")
      ->check(CLI::Validator(cli::check_run_id, "ID", "run id"));
  app.add_option("--lockstep-give-up", o.give_up_s,
                 "lockstep: end the run as failed after S s of wall time without the "
                 "awaited WHEEL_CMD (0 = never)")
      ->check(CLI::Validator(check_give_up, "S", "seconds"))
      ->capture_default_str();
  app.add_option("--start-gate", o.start_gate,
                 "before opening LCM, wait until one byte can be read from this FIFO "
                 "(echorig run starts the sim while the controller starts)");
  app.add_flag("--print-scenario", o.print_scenario,
               "print the effective scenario as YAML and exit");
  app.add_flag("-q,--quiet", o.quiet, "no progress output (errors and warnings only)");
}

int wait_start_gate(const std::string& path) {
  // Only a FIFO holds the sim until its byte: a directory cannot be read and
  // a regular file opens the gate at once.
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && !S_ISFIFO(st.st_mode)) {
    std::fprintf(stderr, "echorig-sim: --start-gate: \"%s\" is not a FIFO (mkfifo)\n",
                 path.c_str());
    return cli::kExitBadInput;
  }
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    std::fprintf(stderr, "echorig-sim: --start-gate: cannot open \"%s\": %s\n", path.c_str(),
                 std::strerror(errno));
    return cli::kExitBadInput;
  }
  char c = 0;
  ssize_t n;
  do {
    n = ::read(fd, &c, 1);
  } while (n < 0 && errno == EINTR);
  ::close(fd);
  if (n == 1) return 0;
  std::fprintf(stderr, "echorig-sim: --start-gate %s closed before the start: not starting\n",
               path.c_str());
  return cli::kExitRuntime;
}

int load_sim_scenario(SimOptions& o, Scenario& scn) {
  try {
    scn = o.scenario_path.empty() ? default_scenario() : load_scenario_file(o.scenario_path);
    if (o.mode == "lockstep") scn.sim.mode = SimMode::Lockstep;
    if (o.mode == "realtime") scn.sim.mode = SimMode::Realtime;
    if (o.duration) scn.sim.duration = *o.duration;
    validate_scenario(scn);
  } catch (const ScenarioError& e) {
    std::fprintf(stderr, "echorig-sim: bad scenario: %s\n", e.what());
    return cli::kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "echorig-sim: cannot load the scenario: %s\n", e.what());
    return cli::kExitBadInput;
  }
  if (o.run_id == 0) o.run_id = bridge::make_run_id();
  return 0;
}

std::string start_line(const Scenario& s, const SimNode& node, const std::string& url) {
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "echorig-sim: scenario \"%s\" (%s), %s mode, %lld ticks of %.3f s, LCM %s, run id "
                "%lld, %s\n",
                s.name.c_str(), s.source.c_str(), node.lockstep() ? "lockstep" : "realtime",
                static_cast<long long>(node.final_tick()), s.sim.control_period, url.c_str(),
                static_cast<long long>(node.run_id()),
                node.lockstep() ? "no command timeout (lockstep)"
                                : ("command timeout " + std::to_string(node.command_timeout_s()) +
                                   " s").c_str());
  return buf;
}

std::string end_line(const SimNode& node) {
  const SimCounters& c = node.counters();
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "echorig-sim: run finished (%s) at tick %lld, t=%.3f s; malformed WHEEL_CMD %llu, "
                "ignored %llu, other runs %llu, re-sends %llu, command timeouts %lld\n",
                node.finish_reason().c_str(), static_cast<long long>(node.world().tick()),
                node.world().time_s(), static_cast<unsigned long long>(c.malformed),
                static_cast<unsigned long long>(c.ignored),
                static_cast<unsigned long long>(c.other_run),
                static_cast<unsigned long long>(c.resends), static_cast<long long>(c.timeouts));
  return buf;
}

}  // namespace sim
}  // namespace echorig
