// echorig-cosim as a program and through `echorig run --controller
// firmware-robot` (LCM port 17975): the same trajectory bytes either way,
// the summary naming the firmware mode, and every bad input refused with
// exit 2. A short paper run (sim.duration 12 s) keeps it cheap.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "hil_skip.hpp"
#include "run_test_util.hpp"

namespace {
using namespace run_test;

const std::string kCosim = ECHORIG_COSIM_BIN;
const std::string kRobotElf = ECHORIG_FW_ROBOT_ELF;

bool have_firmware() { return exists(kRobotElf); }

std::string short_scenario(const std::string& dir) {
  const std::string p = dir + "/short.yaml";
  std::ofstream f(p);
  f << "name: paper-short\nsim:\n  duration: 12.0\n";
  return p;
}

Result run_cosim(const std::vector<std::string>& args, const std::string& log) {
  Supervisor sup;
  std::vector<std::string> argv{kCosim};
  argv.insert(argv.end(), args.begin(), args.end());
  sup.spawn({"cosim", argv, log, {}});
  Result r;
  if (!sup.wait_exit("cosim", 200.0)) {
    sup.stop("cosim", 2.0);
    ADD_FAILURE() << "echorig-cosim did not finish";
    return r;
  }
  const auto info = sup.exit_info("cosim");
  r.code = info && info->exited ? info->code : -1;
  r.output = slurp(log);
  return r;
}

TEST(AvrCoSimRun, EchorigRunRecordsTheSameTrajectoryAsTheProgram) {
  if (!have_firmware()) ECHORIG_HIL_SKIP("robot-mode firmware not built (" << kRobotElf << ")");
  ScopedDir scoped;
  const std::string& dir = scoped.path;
  const std::string sc = short_scenario(dir);
  const auto a = run_cosim({kRobotElf, sc, "--out", dir + "/direct", "--quiet"}, dir + "/c.log");
  ASSERT_EQ(a.code, 0) << a.output;
  const auto r = run_echorig({"run", sc, "--controller", "firmware-robot", "--out", dir + "/run",
                              "--lcm-url", url_for(17975), "--quiet"},
                             dir + "/e.log", {}, 200.0);
  // the run ends at its duration short of the target: not a success (exit 1)
  ASSERT_EQ(r.code, 1) << r.output << slurp(dir + "/run/sim.log");
  const auto s = nlohmann::json::parse(slurp(dir + "/run/summary.json"));
  EXPECT_EQ(s["controller"].get<std::string>(), "firmware-robot");
  EXPECT_EQ(s["finish_reason"].get<std::string>(), "duration");
  EXPECT_EQ(s["collisions"].get<double>(), 0);
  EXPECT_EQ(s["ticks"].get<double>(), 121);
  const std::string csv = slurp(dir + "/run/trajectory.csv");
  EXPECT_GT(csv.size(), 1000u);
  EXPECT_EQ(csv, slurp(dir + "/direct/trajectory.csv"));
  const auto d = nlohmann::json::parse(slurp(dir + "/direct/summary.json"));
  EXPECT_EQ(d["controller"].get<std::string>(), "firmware-robot");
  EXPECT_TRUE(processes_mentioning(dir).empty());
}

TEST(AvrCoSimRun, BadInputExitsTwo) {
  if (!have_firmware()) ECHORIG_HIL_SKIP("robot-mode firmware not built (" << kRobotElf << ")");
  ScopedDir scoped;
  const std::string& dir = scoped.path;
  const std::string log = dir + "/c.log";
  EXPECT_EQ(run_cosim({}, log).code, 2);                                  // no firmware
  EXPECT_EQ(run_cosim({kRobotElf, "--frobnicate"}, log).code, 2);         // unknown flag
  EXPECT_EQ(run_cosim({kRobotElf, "--compass-sentence", "GGA"}, log).code, 2);
  EXPECT_EQ(run_cosim({kRobotElf, "--run-id", "0"}, log).code, 2);
  EXPECT_EQ(run_cosim({kRobotElf, dir + "/none.yaml"}, log).code, 2);     // no such scenario
  EXPECT_EQ(run_cosim({dir + "/none.elf"}, log).code, 2);                 // no such ELF
  EXPECT_EQ(run_cosim({kCosim}, log).code, 2);                            // not an AVR ELF
  std::ofstream(dir + "/bad.yaml") << "sim:\n  duration: -1\n";
  EXPECT_EQ(run_cosim({kRobotElf, dir + "/bad.yaml"}, log).code, 2);    // invalid scenario
  const auto r = run_echorig({"run", "--controller", "firmware-robot", "--avr-speed", "max"},
                             dir + "/e.log");
  EXPECT_EQ(r.code, 2) << r.output;
}

}  // namespace
