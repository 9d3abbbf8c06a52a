// echorig run: which processes a run starts, and where their programs are.
//
// The controller kinds are a table (kKinds in children.cpp): each kind is a
// list of roles started in order before the sim; each role is one row
// (program, child name, command line, readiness handshake). Adding a
// controller kind = an enumerator in run_options.hpp and a row here.
//
// Programs are found relative to the running echorig (/proc/self/exe): in
// the build tree (src/run/echorig next to src/sim/, src/controller/,
// hil/adapter/, hil/avr/) or installed (<prefix>/bin/echorig and
// <prefix>/libexec/echorig/<program>, the firmware in
// <prefix>/share/echorig/firmware/). ECHORIG_*_BIN / ECHORIG_FIRMWARE_ELF
// override each one.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "echorig/run/run_options.hpp"
#include "echorig/run/supervisor.hpp"
#include "echorig/scenario.hpp"

namespace echorig::run {

enum class Program { Sim, Controller, Hil, Avr, Cosim };

// A program's file name ("echorig-sim", ...).
const char* program_name(Program p);
// True when the program takes --run-id (it then follows exactly that run).
bool program_takes_run_id(Program p);

// A file looked up: path ("" = not found) and what was tried.
struct Located {
  std::string path;
  std::string tried;
};
// `exe_dir`: the directory of the running echorig (self_exe_dir()).
Located locate_program(Program p, const std::string& exe_dir);
// The firmware ELF of --controller firmware (robot: firmware-robot's
// robot-mode ELF) when no --firmware is given.
Located locate_firmware(const std::string& exe_dir, bool robot = false);

// What `echorig run` waits for after starting a child, before the next.
enum class Ready {
  Started,     // nothing: the next one starts at once
  LcmUp,       // its LCM self-test came by: its LCM is up and subscribing
  PtyLink,     // the pty link it creates exists
  HilRunning,  // HIL_STATS says "running": the board has our parameters
};

// Everything the command lines are made of.
struct LaunchContext {
  const RunOptions* opt = nullptr;
  const Scenario* scenario = nullptr;
  std::string url;                  // the run's LCM URL
  std::optional<int64_t> run_id;    // passed on only when the sim takes it
  std::string out_dir;
  std::string programs[5];          // resolved paths, indexed by Program
  std::string firmware;             // ELF (Firmware only)
};

struct PlannedChild {
  ChildSpec spec;
  Ready ready = Ready::Started;
  double ready_timeout_s = 0.0;
  bool ready_required = false;      // true: not ready in time is a failure
  std::string pty_link;             // Ready::PtyLink: the path
  // A FIFO the child waits on before it starts (its argv names it): it is
  // spawned before the others, so its start-up overlaps theirs, and let go
  // when its turn comes. Empty: spawned at its turn.
  std::string start_gate;
};

// The programs a run of `kind` needs (the sim included).
std::vector<Program> programs_of(ControllerKind kind);
// The children of a run, in start order: the controller side, then the sim.
std::vector<PlannedChild> plan_children(const LaunchContext& ctx);
// Names of the controller-side children (for death and stall reports).
std::vector<std::string> controller_side(ControllerKind kind);

}  // namespace echorig::run
