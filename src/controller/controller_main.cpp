// echorig-controller: flags, scenario -> core parameters, and ControllerNode
// (controller_node.hpp) wired to LCM.
#include <CLI/CLI.hpp>

#include <cstdio>

#include "echorig/bridge/lcm_shell.hpp"
#include "echorig/cli.hpp"
#include "echorig/control/core_io.hpp"
#include "echorig/controller/controller_node.hpp"
#include "echorig/scenario_io.hpp"

namespace {
using namespace echorig;
volatile sig_atomic_t g_stop = 0;
extern "C" void on_signal(int) { g_stop = 1; }

const char* const kDescription =
    "The paper's wall-following controller (Wu et al. 2017, Steps 1-4) on LCM.\n"
    "Follows one run (--run-id, else the first MISSION or tick-0 sensors seen);\n"
    "once it has SONAR, COMPASS and ENCODERS of tick k it runs one step of the\n"
    "control core and publishes WHEEL_CMD for tick k and CONTROLLER_STATUS,\n"
    "stamped with the run id; messages of other runs are ignored and counted.\n"
    "Where to go (start, target, target azimuth, control period, wheel geometry)\n"
    "comes from the run's MISSION; everything else from SCENARIO's controller\n"
    "section and servo curves (default: the built-in paper scenario). In lockstep\n"
    "the first tick waits for the MISSION. In real time,\n"
    "no complete tick for controller.sensor_timeout_s of wall time commands\n"
    "1500/1500 us (stop) until sensors return; in lockstep it only says so.\n"
    "Exit status: 0 on the run's RUN_FINISHED or SIGINT/SIGTERM; 2 bad flags\n"
    "or scenario; 1 when LCM cannot be opened or fails.";

std::string check_url(const std::string& u) { return bridge::check_lcm_url(u); }
}  // namespace

int main(int argc, char** argv) {
  std::string scenario_path, url_flag;
  int64_t run_id = 0;
  bool quiet = false;
  CLI::App app{kDescription, "echorig-controller"};
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  app.add_option("scenario", scenario_path, "scenario file (YAML)");
  app.add_option("--lcm-url", url_flag, "LCM URL (default: env LCM_DEFAULT_URL, else " +
                                            std::string(bridge::kDefaultLcmUrl) + ")")
      ->check(CLI::Validator(check_url, "URL", "LCM URL"));
  app.add_option("--run-id", run_id, "follow this run only (default: the first one seen)")
      ->check(CLI::Validator(cli::check_run_id, "ID", "run id"));
  app.add_flag("-q,--quiet", quiet, "no informational output (warnings and errors only)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? cli::kExitOk : cli::kExitBadInput;
  }
  Scenario sc;
  wf_params_t params;
  try {
    sc = scenario_path.empty() ? default_scenario() : load_scenario_file(scenario_path);
    params = to_core_params(sc);
  } catch (const ScenarioError& e) {
    cli::bad_input("echorig-controller", e.what());
  } catch (const std::exception& e) {
    cli::bad_input("echorig-controller",
                   (scenario_path.empty() ? sc.source : scenario_path) + ": " + e.what());
  }
  const std::string url = bridge::resolve_lcm_url(url_flag.c_str());
  if (const std::string why = bridge::lcm_open_problem(url); !why.empty()) {
    std::fprintf(stderr, "echorig-controller: cannot open LCM at \"%s\": %s\n", url.c_str(),
                 why.c_str());
    return cli::kExitRuntime;
  }
  lcm::LCM lcm(url);
  if (!lcm.good()) {
    std::fprintf(stderr, "echorig-controller: cannot open LCM at \"%s\"\n", url.c_str());
    return cli::kExitRuntime;
  }
  cli::install_stop_handler(on_signal);
  controller::ControllerNode node(
      params, controller::ControllerNodeConfig{run_id, sc.controller.sensor_timeout_s,
                                               sc.sim.mode == SimMode::Lockstep,
                                               sc.controller.target_heading_deg,
                                               sc.sim.control_period, sc});
  if (!quiet)
    std::fprintf(stderr, "echorig-controller: scenario %s (%s), obstacle on the %s, target "
                 "%.1f deg, LCM %s\n", sc.name.c_str(), sc.source.c_str(),
                 sc.controller.wall_side == WallSide::Right ? "right" : "left",
                 sc.controller.target_heading_deg, url.c_str());
  auto flush = [&] {
    const bridge::Outbox out = node.take_outbox();
    for (const bridge::LogLine& l : out.logs)  // logs first: they explain what follows
      if (!quiet || l.level != bridge::LogLine::Info)
        std::fprintf(stderr, "echorig-controller: %s\n", l.text.c_str());
    bridge::publish_all(lcm, out.datagrams);
  };
  const int status = bridge::run_node(
      lcm, node, {bridge::kChannelSonar, bridge::kChannelCompass, bridge::kChannelEncoders,
                  bridge::kChannelMission, bridge::kChannelSimEvent},
      g_stop, flush, [](int64_t) {});
  if (status != 0) std::fprintf(stderr, "echorig-controller: LCM receive failed\n");
  const controller::ControllerCounters& c = node.counters();
  if (!quiet)
    std::fprintf(stderr, "echorig-controller: done: %llu ticks answered (%llu again), %d "
                 "messages dropped, %llu of other runs (%s)\n",
                 static_cast<unsigned long long>(c.answered),
                 static_cast<unsigned long long>(c.reanswered), c.dropped,
                 static_cast<unsigned long long>(c.other_run),
                 g_stop ? "signal" : "run finished");
  return status == 0 ? cli::kExitOk : cli::kExitRuntime;
}
