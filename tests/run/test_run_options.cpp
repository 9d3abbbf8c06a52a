// Unit tests of the `echorig` command line (run_options.hpp): good flags
// give the expected options, every bad flag is refused with a message that
// names it.
#include "echorig/run/run_options.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace {

using echorig::run::RunAction;
using echorig::run::RunCommandLine;

RunCommandLine parse(std::vector<std::string> args) {
  args.insert(args.begin(), "echorig");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  argv.push_back(nullptr);
  return echorig::run::parse_run_command_line(static_cast<int>(args.size()), argv.data());
}

TEST(RunOptions, DefaultsWithoutFlags) {
  const auto r = parse({"run"});
  ASSERT_EQ(r.action, RunAction::Run) << r.error;
  EXPECT_FALSE(r.options.scenario_path.has_value());
  EXPECT_EQ(r.options.out_dir, "");
  EXPECT_EQ(r.options.controller, echorig::run::ControllerKind::Native);
  EXPECT_EQ(r.options.lcm_url, "");
  EXPECT_EQ(r.options.baud, 115200);
  EXPECT_DOUBLE_EQ(r.options.stall_timeout_s, 10.0);
  EXPECT_FALSE(r.options.quiet);
}

TEST(RunOptions, CommandsWithoutRun) {
  EXPECT_EQ(parse({}).action, RunAction::Usage);
  EXPECT_EQ(parse({"--help"}).action, RunAction::Help);
  EXPECT_EQ(parse({"-h"}).action, RunAction::Help);
  EXPECT_EQ(parse({"help"}).action, RunAction::Help);
  EXPECT_EQ(parse({"--version"}).action, RunAction::Version);
  const auto r = parse({"walk"});
  EXPECT_EQ(r.action, RunAction::Error);
  EXPECT_NE(r.error.find("unknown command 'walk'"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("'sweep'"), std::string::npos) << r.error;
}

TEST(RunOptions, CommandsUsageNamesRunAndSweep) {
  const std::string u = echorig::run::commands_usage();
  EXPECT_NE(u.find("  run "), std::string::npos) << u;
  EXPECT_NE(u.find("  sweep "), std::string::npos) << u;
}

TEST(RunOptions, HelpAfterRunAndAfterGoodFlags) {
  EXPECT_EQ(parse({"run", "--help"}).action, RunAction::Help);
  EXPECT_EQ(parse({"run", "--out", "d", "-h"}).action, RunAction::Help);
  // The first problem wins: a bad flag before --help is reported.
  EXPECT_EQ(parse({"run", "--mode", "x", "--help"}).action, RunAction::Error);
}

TEST(RunOptions, FirmwareRunWithEveryFlag) {
  const auto r = parse({"run", "s.yaml", "--out", "o/d", "--controller", "firmware", "--firmware",
                        "fw.elf", "--avr-speed", "max", "--mode", "lockstep", "--stall-timeout",
                        "2.5", "--lcm-url", "udpm://239.255.76.67:17801?ttl=0", "--baud", "57600",
                        "-q"});
  ASSERT_EQ(r.action, RunAction::Run) << r.error;
  const auto& o = r.options;
  ASSERT_TRUE(o.scenario_path.has_value());
  EXPECT_EQ(*o.scenario_path, "s.yaml");
  EXPECT_EQ(o.out_dir, "o/d");
  EXPECT_EQ(o.controller, echorig::run::ControllerKind::Firmware);
  EXPECT_EQ(o.firmware, "fw.elf");
  EXPECT_EQ(o.avr_speed, "max");
  EXPECT_EQ(o.mode, "lockstep");
  EXPECT_DOUBLE_EQ(o.stall_timeout_s, 2.5);
  EXPECT_EQ(o.lcm_url, "udpm://239.255.76.67:17801?ttl=0");
  EXPECT_EQ(o.baud, 57600);
  EXPECT_TRUE(o.quiet);
}

TEST(RunOptions, InlineValuesAndHil) {
  const auto r = parse({"run", "--controller=hil", "--port=/dev/ttyUSB0", "--baud=230400",
                        "--mode=realtime", "--avr-speed=2"});
  // --avr-speed without --controller firmware is refused ...
  EXPECT_EQ(r.action, RunAction::Error);
  EXPECT_NE(r.error.find("--avr-speed"), std::string::npos) << r.error;
  // ... and without it the line is good.
  const auto g = parse({"run", "--controller=hil", "--port=/dev/ttyUSB0", "--baud=230400",
                        "--mode=realtime", "--quiet"});
  ASSERT_EQ(g.action, RunAction::Run) << g.error;
  EXPECT_EQ(g.options.controller, echorig::run::ControllerKind::Hil);
  EXPECT_EQ(g.options.port, "/dev/ttyUSB0");
  EXPECT_EQ(g.options.baud, 230400);
  EXPECT_EQ(g.options.mode, "realtime");
  EXPECT_TRUE(g.options.quiet);
}

TEST(RunOptions, EveryBadFlagIsNamed) {
  struct Case {
    std::vector<std::string> args;
    std::string names;
  };
  const std::vector<Case> cases = {
      {{"run", "--out"}, "--out"},
      {{"run", "--out="}, "--out"},
      {{"run", "--controller", "ros"}, "--controller"},
      {{"run", "--lcm-url="}, "--lcm-url"},
      {{"run", "--lcm-url"}, "--lcm-url"},
      {{"run", "--controller", "hil", "--port="}, "--port"},
      {{"run", "--baud", "fast"}, "--baud"},
      {{"run", "--baud", "299"}, "--baud"},
      {{"run", "--baud", "4000001"}, "--baud"},
      {{"run", "--baud", "9600x"}, "--baud"},
      {{"run", "--controller", "firmware", "--avr-speed", "0"}, "--avr-speed"},
      {{"run", "--controller", "firmware", "--avr-speed", "fast"}, "--avr-speed"},
      {{"run", "--stall-timeout", "0.05"}, "--stall-timeout"},
      {{"run", "--stall-timeout", "3601"}, "--stall-timeout"},
      {{"run", "--stall-timeout", "nan"}, "--stall-timeout"},
      {{"run", "--stall-timeout", "5s"}, "--stall-timeout"},
      {{"run", "--mode", "fast"}, "--mode"},
      {{"run", "--quiet=yes"}, "quiet"},
      {{"run", "--frobnicate"}, "--frobnicate"},
      {{"run", "-x"}, "-x"},
      {{"run", "a.yaml", "b.yaml"}, "b.yaml"},
      {{"run", "--controller", "hil"}, "--port"},
      {{"run", "--port", "/dev/ttyS0"}, "--port"},
      {{"run", "--firmware", "fw.elf"}, "--firmware"},
      {{"run", "--controller", "external"}, "--controller-cmd"},
      {{"run", "--controller", "hil", "--controller-cmd", "x"}, "--controller-cmd"},
      {{"run", "--controller-cmd="}, "--controller-cmd"},
  };
  for (const auto& c : cases) {
    const auto r = parse(c.args);
    std::string line;
    for (const auto& a : c.args) line += " " + a;
    EXPECT_EQ(r.action, RunAction::Error) << line;
    EXPECT_NE(r.error.find(c.names), std::string::npos) << line << " -> " << r.error;
  }
}

TEST(RunOptions, ExternalController) {
  const auto r = parse({"run", "--controller-cmd", "python3 ctl.py --fast", "--out", "d"});
  ASSERT_EQ(r.action, RunAction::Run) << r.error;
  EXPECT_EQ(r.options.controller, echorig::run::ControllerKind::External);
  EXPECT_EQ(r.options.controller_cmd, "python3 ctl.py --fast");
  const auto e = parse({"run", "--controller=external", "--controller-cmd=./c"});
  ASSERT_EQ(e.action, RunAction::Run) << e.error;
  EXPECT_EQ(e.options.controller, echorig::run::ControllerKind::External);
  EXPECT_STREQ(echorig::run::controller_kind_name(e.options.controller), "external");
}

TEST(RunOptions, HelpIsGeneratedFromTheFlags) {
  const std::string h = echorig::run::run_usage();
  for (const char* flag : {"--out", "--controller", "--controller-cmd", "--lcm-url", "--port",
                           "--baud", "--firmware", "--avr-speed", "--mode", "--stall-timeout",
                           "--quiet"}) {
    EXPECT_NE(h.find(flag), std::string::npos) << flag;
  }
}

TEST(RunOptions, BadInputTextNamesTheProgramAndHelp) {
  EXPECT_EQ(echorig::run::bad_input_text("--mode: bad"),
            "echorig: --mode: bad\n(try 'echorig run --help')\n");
}

}  // namespace
