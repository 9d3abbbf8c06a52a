// echorig-cosim: the robot's firmware and the World in one process (see
// cosim_app.hpp). Thin: the flags and the run are cosim_app's.
#include <cstdio>

#include "cosim_app.hpp"

int main(int argc, char** argv) {
  using echorig::avr::CosimAction;
  const auto cl = echorig::avr::parse_cosim_command_line(argc, argv);
  switch (cl.action) {
    case CosimAction::Help:
      std::fputs(cl.usage.c_str(), stdout);
      return 0;
    case CosimAction::Error:
      std::fprintf(stderr, "echorig-cosim: %s\n(run echorig-cosim --help for usage)\n",
                   cl.error.c_str());
      return 2;
    case CosimAction::Run:
      break;
  }
  return echorig::avr::run_cosim(cl.options);
}
