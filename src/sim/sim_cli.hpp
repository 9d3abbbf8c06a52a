// echorig-sim's flags (CLI11), scenario loading and progress lines; kept out
// of main() so main only parses and wires.
#pragma once

#include <CLI/CLI.hpp>

#include <optional>
#include <string>

#include "echorig/scenario.hpp"
#include "echorig/sim/sim_node.hpp"

namespace echorig {
namespace sim {

struct SimOptions {
  std::string scenario_path;
  std::string lcm_url;
  std::string mode;                // "", "lockstep" or "realtime"
  std::optional<double> duration;  // s
  std::string state_csv;
  int64_t run_id = 0;              // 0: pick a random one
  double give_up_s = 30.0;
  std::string start_gate;          // FIFO to read one byte from before LCM opens
  bool print_scenario = false;
  bool quiet = false;
};

extern const char* const kSimDescription;

// Registers every flag; validators reject bad values (CLI11 -> exit 2).
void add_sim_flags(CLI::App& app, SimOptions& o);
// Loads, overrides and validates the scenario; picks the run id. Returns 0,
// or the exit status after printing why.
int load_sim_scenario(SimOptions& o, Scenario& out);
// "echorig-sim: scenario ..." and "echorig-sim: run finished ..." lines.
std::string start_line(const Scenario& s, const SimNode& node, const std::string& url);
std::string end_line(const SimNode& node);
// --start-gate: blocks until one byte can be read from the FIFO. Returns 0,
// or the exit status after printing why (cannot open it: 2; closed without
// the byte, i.e. whoever was to start the run gave up: 1).
int wait_start_gate(const std::string& path);

}  // namespace sim
}  // namespace echorig
