// Unit tests of the echorig-avr command line (avr_options.hpp): good flags
// give the expected options, every bad flag is refused with a message that
// names it.
#include "avr_options.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace {

using echorig::avr::AvrAction;
using echorig::avr::AvrCommandLine;

AvrCommandLine parse(std::vector<std::string> args) {
  args.insert(args.begin(), "echorig-avr");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  argv.push_back(nullptr);
  return echorig::avr::parse_avr_command_line(static_cast<int>(args.size()), argv.data());
}

TEST(AvrOptions, FirmwareAloneGivesTheDefaults) {
  const auto r = parse({"fw.elf"});
  ASSERT_EQ(r.action, AvrAction::Run) << r.error;
  const auto& o = r.options;
  EXPECT_EQ(o.elf, "fw.elf");
  EXPECT_EQ(o.pty_link, "");
  EXPECT_EQ(o.lcm_url, "");
  EXPECT_DOUBLE_EQ(o.speed, 1.0);
  EXPECT_DOUBLE_EQ(o.lockstep_ms, 100.0);
  EXPECT_LE(o.stop_after, 0.0);
  EXPECT_EQ(o.freq, 0u);
  EXPECT_FALSE(o.quiet);
  ASSERT_EQ(o.pins.size(), 4u);  // PD5,PE2,PD4,PB4
  EXPECT_EQ(o.pins[0].name, "PD5");
  EXPECT_EQ(o.pins[1].name, "PE2");
  EXPECT_EQ(o.pins[2].name, "PD4");
  EXPECT_EQ(o.pins[3].name, "PB4");
}

TEST(AvrOptions, EveryFlag) {
  const auto r = parse({"--pty-link", "/tmp/l", "--speed", "2.5", "--lockstep-period", "20",
                        "--lcm-url", "udpm://239.255.76.67:17751?ttl=0", "--freq", "8000000",
                        "--pins", "pd5,PA0", "--stop-after", "1.5", "--report", "r.json",
                        "--uart-log", "u.log", "--quiet", "fw.elf"});
  ASSERT_EQ(r.action, AvrAction::Run) << r.error;
  const auto& o = r.options;
  EXPECT_EQ(o.elf, "fw.elf");
  EXPECT_EQ(o.pty_link, "/tmp/l");
  EXPECT_DOUBLE_EQ(o.speed, 2.5);
  EXPECT_DOUBLE_EQ(o.lockstep_ms, 20.0);
  EXPECT_EQ(o.lcm_url, "udpm://239.255.76.67:17751?ttl=0");
  EXPECT_EQ(o.freq, 8000000u);
  ASSERT_EQ(o.pins.size(), 2u);
  EXPECT_EQ(o.pins[0].name, "PD5");
  EXPECT_EQ(o.pins[1].name, "PA0");
  EXPECT_DOUBLE_EQ(o.stop_after, 1.5);
  EXPECT_EQ(o.report, "r.json");
  EXPECT_EQ(o.uart_log, "u.log");
  EXPECT_TRUE(o.quiet);
}

TEST(AvrOptions, SpeedWords) {
  const auto m = parse({"fw.elf", "--speed", "max"});
  ASSERT_EQ(m.action, AvrAction::Run) << m.error;
  EXPECT_DOUBLE_EQ(m.options.speed, 0.0);
  const auto l = parse({"fw.elf", "--speed", "lockstep"});
  ASSERT_EQ(l.action, AvrAction::Run) << l.error;
  EXPECT_LT(l.options.speed, 0.0);
}

TEST(AvrOptions, Help) {
  EXPECT_EQ(parse({"--help"}).action, AvrAction::Help);
  EXPECT_EQ(parse({"-h"}).action, AvrAction::Help);
  EXPECT_EQ(parse({"--speed", "0", "--help"}).action, AvrAction::Error);
}

TEST(AvrOptions, EveryBadFlagIsNamed) {
  struct Case {
    std::vector<std::string> args;
    std::string names;
  };
  const std::vector<Case> cases = {
      {{}, "no FIRMWARE.elf given"},
      {{"fw.elf", "--pty-link"}, "--pty-link"},
      {{"fw.elf", "--pty-link", ""}, "--pty-link"},
      {{"fw.elf", "--speed", "0"}, "--speed"},
      {{"fw.elf", "--speed", "-2"}, "--speed"},
      {{"fw.elf", "--speed", "2000000"}, "--speed"},
      {{"fw.elf", "--speed", "fast"}, "--speed"},
      {{"fw.elf", "--lockstep-period", "0.5"}, "--lockstep-period"},
      {{"fw.elf", "--lockstep-period", "20ms"}, "--lockstep-period"},
      {{"fw.elf", "--lcm-url", ""}, "--lcm-url"},
      {{"fw.elf", "--lcm-url", "garbage"}, "PROVIDER://ADDRESS"},
      {{"fw.elf", "--lcm-url", "bogus://x"}, "unknown LCM provider"},
      {{"fw.elf", "--freq", "999"}, "--freq"},
      {{"fw.elf", "--freq", "8e6.5"}, "--freq"},
      {{"fw.elf", "--freq", "1000.5"}, "--freq"},
      {{"fw.elf", "--freq", "5e7"}, "--freq"},
      {{"fw.elf", "--pins", "PF0"}, "--pins"},
      {{"fw.elf", "--pins", "PD5,PD5"}, "--pins"},
      {{"fw.elf", "--pins", ""}, "--pins"},
      {{"fw.elf", "--stop-after", "0"}, "--stop-after"},
      {{"fw.elf", "--stop-after", "inf"}, "--stop-after"},
      {{"fw.elf", "--report", ""}, "--report"},
      {{"fw.elf", "--uart-log", ""}, "--uart-log"},
      {{"fw.elf", "--turbo"}, "--turbo"},
      {{"fw.elf", "other.elf"}, "other.elf"},
  };
  for (const auto& c : cases) {
    const auto r = parse(c.args);
    std::string line;
    for (const auto& a : c.args) line += " " + a;
    EXPECT_EQ(r.action, AvrAction::Error) << line;
    EXPECT_NE(r.error.find(c.names), std::string::npos) << line << " -> " << r.error;
  }
}

TEST(AvrOptions, BadInputTextNamesTheProgramAndHelp) {
  EXPECT_EQ(echorig::avr::avr_bad_input_text("--freq: bad"),
            "echorig-avr: --freq: bad\ntry 'echorig-avr --help'\n");
}

}  // namespace
