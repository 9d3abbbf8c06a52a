// echorig-sim: flags, scenario, and SimNode (sim_node.hpp) wired to LCM.
#include <CLI/CLI.hpp>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "echorig/bridge/lcm_shell.hpp"
#include "echorig/cli.hpp"
#include "echorig/scenario_io.hpp"
#include "echorig/sim/sim_node.hpp"
#include "sim_cli.hpp"

namespace {
using namespace echorig;
volatile sig_atomic_t g_stop = 0;
extern "C" void on_signal(int) { g_stop = 1; }

void print_logs(const bridge::Outbox& o, bool quiet) {
  for (const bridge::LogLine& l : o.logs)
    if (!quiet || l.level != bridge::LogLine::Info)
      std::fprintf(stderr, "echorig-sim: %s\n", l.text.c_str());
}
}  // namespace

int main(int argc, char** argv) {
  sim::SimOptions o;
  CLI::App app{sim::kSimDescription, "echorig-sim"};
  sim::add_sim_flags(app, o);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : cli::kExitBadInput;
  }
  Scenario scn;
  if (const int bad = sim::load_sim_scenario(o, scn)) return bad;
  if (o.print_scenario) return std::fputs(scenario_to_yaml(scn).c_str(), stdout) < 0;
  std::FILE* csv = o.state_csv.empty() ? nullptr : std::fopen(o.state_csv.c_str(), "w");
  if (!o.state_csv.empty() && !csv) {
    std::fprintf(stderr, "echorig-sim: --state-csv: cannot open \"%s\" for writing: %s\n",
                 o.state_csv.c_str(), std::strerror(errno));
    return cli::kExitBadInput;
  }
  if (!o.start_gate.empty()) {
    if (const int rc = sim::wait_start_gate(o.start_gate)) {
      if (csv) std::fclose(csv);
      return rc;
    }
  }
  const std::string url = bridge::resolve_lcm_url(o.lcm_url.c_str());
  if (const std::string why = bridge::lcm_open_problem(url); !why.empty()) {
    std::fprintf(stderr, "echorig-sim: cannot open LCM with URL \"%s\": %s\n", url.c_str(),
                 why.c_str());
    return cli::kExitRuntime;
  }
  lcm::LCM lcm(url);
  if (!lcm.good()) {
    std::fprintf(stderr, "echorig-sim: cannot open LCM with URL \"%s\"\n", url.c_str());
    return cli::kExitRuntime;
  }
  cli::install_stop_handler(on_signal);
  int status = cli::kExitOk;
  try {
    sim::SimNode node(scn, sim::SimNodeConfig{o.run_id, 0.1, o.give_up_s});
    if (csv) std::fputs(sim::state_csv_header(), csv);
    if (!o.quiet) std::fputs(sim::start_line(scn, node, url).c_str(), stderr);
    node.start(bridge::steady_now_us());
    auto flush = [&] {
      const bridge::Outbox out = node.take_outbox();
      print_logs(out, o.quiet);  // first: they explain what follows
      bridge::publish_all(lcm, out.datagrams);
      for (const RobotState& s : node.take_states())
        if (csv) std::fputs(sim::state_csv_row(s).c_str(), csv);
    };
    auto on_stop = [&](int64_t now) { node.stop(now, "signal"); };
    const std::vector<const char*> channels{bridge::kChannelWheelCmd, bridge::kChannelMission};
    if (bridge::run_node(lcm, node, channels, g_stop, flush, on_stop) != 0) {
      std::fprintf(stderr, "echorig-sim: LCM receive failed\n");
      node.stop(bridge::steady_now_us(), "signal");
      flush();
      status = cli::kExitRuntime;
    }
    if (!o.quiet) std::fputs(sim::end_line(node).c_str(), stderr);
    if (node.failed()) status = cli::kExitRuntime;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "echorig-sim: error: %s\n", e.what());
    status = cli::kExitRuntime;
  }
  if (csv && std::fclose(csv) != 0) {
    std::fprintf(stderr, "echorig-sim: error writing \"%s\"\n", o.state_csv.c_str());
    status = cli::kExitRuntime;
  }
  return status;
}
