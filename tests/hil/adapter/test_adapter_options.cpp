// Unit tests of the echorig-hil command line (adapter_options.hpp): good
// flags give the expected options, every bad flag is refused with a message
// that names it.
#include "echorig/hil/adapter_options.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace {

using echorig::hil::AdapterAction;
using echorig::hil::AdapterCommandLine;

AdapterCommandLine parse(std::vector<std::string> args) {
  args.insert(args.begin(), "echorig-hil");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  argv.push_back(nullptr);
  return echorig::hil::parse_adapter_command_line(static_cast<int>(args.size()), argv.data());
}

TEST(HilAdapterOptions, PortAloneGivesTheDefaults) {
  const auto r = parse({"--port", "/dev/ttyUSB0"});
  ASSERT_EQ(r.action, AdapterAction::Run) << r.error;
  EXPECT_EQ(r.options.port, "/dev/ttyUSB0");
  EXPECT_EQ(r.options.baud, 115200);
  EXPECT_EQ(r.options.lcm_url, "");
  EXPECT_DOUBLE_EQ(r.options.stats_period_s, 1.0);
  EXPECT_DOUBLE_EQ(r.options.retry_s, 0.5);
  EXPECT_DOUBLE_EQ(r.options.answer_timeout_s, 0.0);
  EXPECT_FALSE(r.options.quiet);
  EXPECT_FALSE(r.options.lockstep);
  EXPECT_EQ(r.options.scenario_path, "");
  EXPECT_EQ(r.options.run_id, 0);
}

TEST(HilAdapterOptions, EveryFlag) {
  const auto r = parse({"s.yaml", "--port", "/tmp/pty", "--baud", "230400", "--lcm-url",
                        "udpm://239.255.76.67:17701?ttl=0", "--stats-period", "0.25", "--retry",
                        "2", "--answer-timeout", "0.05", "--quiet"});
  ASSERT_EQ(r.action, AdapterAction::Run) << r.error;
  const auto& o = r.options;
  EXPECT_EQ(o.port, "/tmp/pty");
  EXPECT_EQ(o.baud, 230400);
  EXPECT_EQ(o.lcm_url, "udpm://239.255.76.67:17701?ttl=0");
  EXPECT_DOUBLE_EQ(o.stats_period_s, 0.25);
  EXPECT_DOUBLE_EQ(o.retry_s, 2.0);
  EXPECT_DOUBLE_EQ(o.answer_timeout_s, 0.05);
  EXPECT_TRUE(o.quiet);
  EXPECT_EQ(o.scenario_path, "s.yaml");
  const auto l = parse({"--port", "/tmp/pty", "--lockstep", "--run-id", "-8070450532247928832"});
  ASSERT_EQ(l.action, AdapterAction::Run) << l.error;
  EXPECT_TRUE(l.options.lockstep);
  EXPECT_EQ(l.options.run_id, -8070450532247928832LL);
}

TEST(HilAdapterOptions, Help) {
  EXPECT_EQ(parse({"--help"}).action, AdapterAction::Help);
  EXPECT_EQ(parse({"-h"}).action, AdapterAction::Help);
  // --help needs no --port, but a bad flag before it is reported.
  EXPECT_EQ(parse({"--port", "/dev/x", "--help"}).action, AdapterAction::Help);
  EXPECT_EQ(parse({"--baud", "7", "--help"}).action, AdapterAction::Error);
}

TEST(HilAdapterOptions, EveryBadFlagIsNamed) {
  struct Case {
    std::vector<std::string> args;
    std::string names;
  };
  const std::vector<Case> cases = {
      {{}, "--port DEVICE is required"},
      {{"--port"}, "--port: 1 required DEVICE missing"},
      {{"--port", ""}, "--port"},
      {{"--port", "/dev/x", "--baud", "12345"}, "--baud"},
      {{"--port", "/dev/x", "--baud", "fast"}, "--baud"},
      {{"--port", "/dev/x", "--baud", "115200x"}, "--baud"},
      {{"--port", "/dev/x", "--baud"}, "--baud: 1 required N missing"},
      {{"--port", "/dev/x", "--lcm-url", ""}, "--lcm-url"},
      {{"--port", "/dev/x", "--lcm-url", "garbage"}, "PROVIDER://ADDRESS"},
      {{"--port", "/dev/x", "--lcm-url", "bogus://x"}, "unknown LCM provider"},
      {{"--port", "/dev/x", "--stats-period", "0.01"}, "--stats-period"},
      {{"--port", "/dev/x", "--stats-period", "inf"}, "--stats-period"},
      {{"--port", "/dev/x", "--retry", "61"}, "--retry"},
      {{"--port", "/dev/x", "--retry", "1s"}, "--retry"},
      {{"--port", "/dev/x", "--answer-timeout", "0"}, "--answer-timeout"},
      {{"--port", "/dev/x", "--answer-timeout", ""}, "--answer-timeout"},
      {{"--port", "/dev/x", "--port=/dev/y"}, "--port"},
      {{"--port", "/dev/x", "--lockstep", "--answer-timeout", "0.1"}, "--answer-timeout"},
      {{"--port", "/dev/x", "--verbose"}, "--verbose"},
      {{"--port", "/dev/x", "--run-id", "seven"}, "--run-id"},
      {{"--port", "/dev/x", "--run-id", "99999999999999999999"}, "--run-id"},
      {{"--port", "/dev/x", "a.yaml", "b.yaml"}, "b.yaml"},
  };
  for (const auto& c : cases) {
    const auto r = parse(c.args);
    std::string line;
    for (const auto& a : c.args) line += " " + a;
    EXPECT_EQ(r.action, AdapterAction::Error) << line;
    EXPECT_NE(r.error.find(c.names), std::string::npos) << line << " -> " << r.error;
  }
}

TEST(HilAdapterOptions, BadInputTextNamesTheProgramAndHelp) {
  EXPECT_EQ(echorig::hil::adapter_bad_input_text("--baud: bad"),
            "echorig-hil: --baud: bad\nechorig-hil: try --help\n");
}

}  // namespace
