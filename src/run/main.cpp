// echorig: the experiment runner. `echorig run [SCENARIO] ...` starts the
// controller side (native, HIL adapter, emulated firmware, or any program)
// and the sim as separate processes on a private LCM URL, records the run,
// stops everything cleanly and writes the reports.
//
// Thin shell: the flags are parsed by run_options.hpp (CLI11), the run
// itself is run_session.hpp.
#include <iostream>
#include <string>

#include "echorig/run/run_options.hpp"
#include "echorig/run/run_session.hpp"
#include "echorig/sweep/command.hpp"

#ifndef ECHORIG_VERSION
#define ECHORIG_VERSION "0.0.0"
#endif

int main(int argc, char** argv) {
  if (argc >= 2 && std::string(argv[1]) == "sweep") return echorig::sweep::sweep_main(argc - 1, argv + 1);
  using echorig::run::RunAction;
  const echorig::run::RunCommandLine cl = echorig::run::parse_run_command_line(argc, argv);
  switch (cl.action) {
    case RunAction::Usage:
      std::cerr << echorig::run::commands_usage() << echorig::run::run_usage();
      return 2;
    case RunAction::Help:
      // `echorig --help` lists every command; `echorig run --help` is run's alone.
      if (std::string(argv[1]) != "run") std::cout << echorig::run::commands_usage();
      std::cout << echorig::run::run_usage();
      return 0;
    case RunAction::Version:
      std::cout << "echorig " << ECHORIG_VERSION << "\n";
      return 0;
    case RunAction::Error:
      std::cerr << echorig::run::bad_input_text(cl.error);
      return 2;
    case RunAction::Run:
      break;
  }
  return echorig::run::run_experiment(cl.options);
}
