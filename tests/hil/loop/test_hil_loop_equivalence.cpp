// Issue 5, "In the loop": the same recorded sensor stream fed to the native
// controller and to the firmware in the emulator gives identical pulse-width
// commands, tick for tick, bit for bit.
//
//  1. Record: echorig-sim (lockstep, paper scenario) + echorig-controller on
//     their own LCM port; an in-test subscriber records SONAR / COMPASS /
//     ENCODERS (the sensor stream), WHEEL_CMD and CONTROLLER_STATUS.
//  2. Replay exactly those sensor messages, tick by tick (the next tick only
//     after the answer), (a) to a fresh echorig-controller and (b) to
//     echorig-hil + echorig-avr --speed lockstep running the real ATmega162
//     ELF, each on a port of its own.
//  3. Every WHEEL_CMD (tick, utime, left, right) of (a) and (b) equals the
//     other's and the recorded run's; so does the controller step of every
//     tick, and the stream covers all four of the paper's steps.
//
// LCM ports 17950-17952 (the loop engineer's range).
#include <algorithm>
#include <cstdio>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "../hil_skip.hpp"

#include <unistd.h>

#include "loop_support.hpp"

namespace {

using namespace echorig::loop;

const std::string kSim = ECHORIG_SIM_EXE;
const std::string kCtl = ECHORIG_CONTROLLER_EXE;
const std::string kHil = ECHORIG_HIL_EXE;
const std::string kAvr = ECHORIG_AVR_EXE;
const std::string kElf = ECHORIG_FW_ELF;
const std::string kScenario = ECHORIG_SCENARIO_DIR "/paper-hexagon.yaml";

std::vector<std::optional<Cmd>> cmds_of(const Recording& r) {
  std::vector<std::optional<Cmd>> v;
  for (const auto& t : r.ticks) v.push_back(t.cmd);
  return v;
}
std::vector<std::optional<Cmd>> cmds_of(const Replay& r) {
  std::vector<std::optional<Cmd>> v;
  for (const auto& t : r.ticks) v.push_back(t.cmd);
  return v;
}

TEST(HilLoopEquivalence, FirmwareInEmulatorEqualsNativeControllerTickForTick) {
  if (kElf.empty() || access(kElf.c_str(), R_OK) != 0)
    ECHORIG_HIL_SKIP("firmware ELF not built (" << kElf << "): needs avr-gcc + avr-libc");
  const TempDir tmp("echorig-loop-eq");
  const std::string& dir = tmp.path();
  ASSERT_FALSE(dir.empty());

  // ---- 1. record sim + native controller
  std::string err;
  auto rec = record_native_run(kSim, kCtl, kScenario, url_for_port(17950), dir, 60.0, &err);
  ASSERT_TRUE(rec) << err;
  ASSERT_TRUE(rec->run_finished) << "no RUN_FINISHED recorded";
  EXPECT_EQ(rec->finish_detail, "target") << "the recorded paper run did not reach the target";
  EXPECT_EQ(rec->incomplete_ticks, 0u) << "sensor messages lost while recording";
  ASSERT_GE(rec->ticks.size(), 500u) << "recorded run too short";
  std::set<int> steps;
  for (size_t i = 0; i < rec->ticks.size(); i++) {
    const auto& t = rec->ticks[i];
    ASSERT_EQ(t.tick, static_cast<int64_t>(i)) << "recorded ticks not contiguous from 0";
    ASSERT_TRUE(t.cmd) << "no WHEEL_CMD recorded for tick " << t.tick;
    steps.insert(t.step);
  }
  for (int s = 1; s <= 4; s++)
    EXPECT_TRUE(steps.count(s)) << "the recorded stream never reaches Step " << s;

  // ---- 2a. replay to a fresh native controller
  const std::string url_a = url_for_port(17951);
  Replay native;
  {
    Proc ctl("echorig-controller", {kCtl, kScenario, "--lcm-url", url_a, "--quiet"},
             dir + "/replay-controller.log");
    ASSERT_TRUE(ctl.started()) << ctl.describe();
    ReplayOptions o;
    o.tick_timeout_s = 60.0;  // a loaded host is slow, not wrong
    auto r = replay(*rec, url_a, o, &err);
    ASSERT_TRUE(r) << err;
    native = std::move(*r);
    ASSERT_TRUE(ctl.wait_exit(5.0)) << "controller did not exit on RUN_FINISHED: "
                                    << ctl.describe();
    EXPECT_EQ(ctl.exit_code(), 0) << ctl.describe();
  }

  // ---- 2b. replay to adapter + emulated ATmega162 (lockstep pacing)
  const std::string url_b = url_for_port(17952);
  Replay fw;
  {
    const std::string link = dir + "/avr.pty";
    Proc avr("echorig-avr",
             {kAvr, kElf, "--speed", "lockstep", "--pty-link", link, "--lcm-url", url_b,
              "--report", dir + "/avr.json", "--quiet"},
             dir + "/avr.log");
    ASSERT_TRUE(avr.started()) << avr.describe();
    ASSERT_TRUE(wait_for_path(link, avr, 10.0)) << "no pty link: " << avr.describe();
    Proc hil("echorig-hil",
             {kHil, "--port", link, "--lockstep", "--baud", "115200", "--lcm-url", url_b, "--stats-period",
              "0.05", kScenario},
             dir + "/hil.log");
    ASSERT_TRUE(hil.started()) << hil.describe();
    ReplayOptions o;
    o.wait_hil_running = true;
    o.tick_timeout_s = 60.0;
    auto r = replay(*rec, url_b, o, &err);
    ASSERT_TRUE(r) << err << "\n" << hil.describe() << "\n" << avr.describe();
    fw = std::move(*r);
    ASSERT_TRUE(hil.wait_exit(5.0)) << "echorig-hil did not exit on RUN_FINISHED: "
                                    << hil.describe();
    EXPECT_EQ(hil.exit_code(), 0) << hil.describe();
    EXPECT_TRUE(avr.stop(5.0)) << avr.describe();
    EXPECT_EQ(avr.exit_code(), 0) << avr.describe();
  }

  // ---- 3. compare
  const size_t n = rec->ticks.size();
  ASSERT_EQ(native.ticks.size(), n);
  ASSERT_EQ(fw.ticks.size(), n);
  EXPECT_EQ(native.answered, n) << "native controller left ticks unanswered";
  EXPECT_EQ(fw.answered, n) << "firmware left ticks unanswered";
  std::string why;
  const size_t bad_native = count_mismatches(cmds_of(*rec), cmds_of(native), &why);
  EXPECT_EQ(bad_native, 0u) << "native replay vs recorded run:\n" << why;
  why.clear();
  const size_t bad_fw = count_mismatches(cmds_of(native), cmds_of(fw), &why);
  EXPECT_EQ(bad_fw, 0u) << "firmware vs native controller:\n" << why;
  why.clear();
  const size_t bad_fw_rec = count_mismatches(cmds_of(*rec), cmds_of(fw), &why);
  EXPECT_EQ(bad_fw_rec, 0u) << "firmware vs recorded run:\n" << why;

  size_t step_bad = 0;
  for (size_t i = 0; i < n; i++) {
    if (native.ticks[i].step != rec->ticks[i].step || fw.ticks[i].step != native.ticks[i].step) {
      if (step_bad++ < 5)
        ADD_FAILURE() << "tick " << i << ": step recorded " << rec->ticks[i].step << ", native "
                      << native.ticks[i].step << ", firmware " << fw.ticks[i].step;
    }
  }
  EXPECT_EQ(step_bad, 0u);
  // the commands must really vary, or equality proves little
  std::set<std::pair<int32_t, int32_t>> distinct;
  for (const auto& t : rec->ticks) distinct.insert({t.cmd->left, t.cmd->right});
  EXPECT_GE(distinct.size(), 20u) << "too few distinct commands in the stream";

  RecordProperty("ticks_compared", static_cast<int>(n));
  RecordProperty("mismatches_fw_vs_native", static_cast<int>(bad_fw));
  std::printf(
      "equivalence: %zu ticks compared (steps 1-4 present: %s), %zu distinct commands; "
      "mismatches: native-vs-recorded %zu, firmware-vs-native %zu, firmware-vs-recorded %zu; "
      "wall: record %.2f s, native replay %.2f s, firmware replay %.2f s\n",
      n, steps.count(1) && steps.count(2) && steps.count(3) && steps.count(4) ? "yes" : "no",
      distinct.size(), bad_native, bad_fw, bad_fw_rec, rec->wall_s, native.wall_s, fw.wall_s);
}

}  // namespace
