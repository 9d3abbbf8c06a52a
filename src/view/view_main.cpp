// echorig-view: writes RUN_DIR/replay.html, a self-contained page replaying
// a run of `echorig run` (see include/echorig/view/replay.hpp). Thin main.
#include <sys/stat.h>

#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "echorig/scenario_io.hpp"
#include "echorig/view/replay.hpp"

namespace {

bool is_file(const std::string& p) {
  struct stat st;
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "echorig-view: writes RUN_DIR/replay.html, a self-contained page (no network)\n"
      "that replays a run from RUN_DIR/trajectory.csv. The scenario (obstacles,\n"
      "robot, sonars) is SCENARIO, else RUN_DIR/scenario.yaml, else the built-in\n"
      "paper scenario. Exit 0 written, 1 could not write, 2 bad input.",
      "echorig-view"};
  std::string run_dir, scenario_path;
  app.add_option("RUN_DIR", run_dir, "output directory of echorig run")->required();
  app.add_option("SCENARIO", scenario_path, "scenario file of the run");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;  // --help: 0; bad flags: 2 like every echorig program
  }

  if (scenario_path.empty() && is_file(run_dir + "/scenario.yaml"))
    scenario_path = run_dir + "/scenario.yaml";
  echorig::Scenario sc = echorig::default_scenario();
  if (!scenario_path.empty()) {
    try {
      sc = echorig::load_scenario_file(scenario_path);
    } catch (const std::exception& e) {
      std::cerr << "echorig-view: " << e.what() << "\n";
      return 2;
    }
  }
  if (!is_file(run_dir + "/trajectory.csv")) {
    struct stat st;
    const bool exists = ::stat((run_dir + "/trajectory.csv").c_str(), &st) == 0;
    std::cerr << "echorig-view: " << run_dir << "/trajectory.csv: "
              << (exists ? "not a regular file" : "no such file") << "\n";
    return 2;
  }
  const std::string err = echorig::view::write_replay_html(run_dir, sc);
  if (!err.empty()) {
    std::cerr << "echorig-view: " << err << "\n";
    return err.find("cannot write") != std::string::npos ? 1 : 2;
  }
  std::cout << run_dir << "/replay.html\n";
  return 0;
}
