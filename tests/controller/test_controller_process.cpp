// Integration tests of the echorig-controller process: a real child process
// on a private LCM URL (ports 17650-17699), fed hand-made sensor ticks by an
// in-test LCM peer. Its WHEEL_CMDs must equal what wf_step gives in-process;
// stale sensors -> 1500/1500; garbage -> dropped and counted, never fatal.
#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <climits>
#include <array>
#include <cmath>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "child_process.hpp"
#include "echorig/control/core_io.hpp"
#include "echorig/bridge/codec.hpp"
#include "echorig/sim/sim_node.hpp"
#include "lcm_bridge.hpp"

#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wsign-conversion"
#endif
#include <echorig/controller_status_t.hpp>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

#ifndef ECHORIG_CONTROLLER_EXE
#error "ECHORIG_CONTROLLER_EXE must name the echorig-controller binary"
#endif

namespace echorig {
namespace {

// How long a wait for something that must happen may take before the test
// calls it a hang: generous, since a loaded machine can be slow to start a
// process; a passing run never waits this long.
constexpr double kPatience = 30.0;

namespace lb = echorig::lcm_bridge;
constexpr int64_t kRun = 31337;  // the run id of the peer's ticks
using Clock = std::chrono::steady_clock;

std::string url_for(int port) {
  return "udpm://239.255.76.67:" + std::to_string(port) + "?ttl=0";
}

using echorig_test::TempDir;
std::string read_file(const std::string& p) { return echorig_test::slurp(p); }

// The controller as a child process (stdout and stderr into one file);
// killed (by its pid) if still alive at the end.
class Child {
 public:
  Child(const std::vector<std::string>& args, const std::string& stderr_path)
      : child_(with_exe(args), stderr_path, stderr_path) {}
  // Exit status once it exited within `timeout_s`; -1 if it did not (then
  // it is killed).
  int wait_exit(double timeout_s) { return child_.wait(timeout_s); }
  bool alive() { return child_.running(); }
  void signal(int sig) { child_.signal(sig); }

 private:
  static std::vector<std::string> with_exe(std::vector<std::string> args) {
    args.insert(args.begin(), ECHORIG_CONTROLLER_EXE);
    return args;
  }
  echorig_test::ChildProcess child_;
};

// The in-test LCM peer: publishes sensor parts, collects WHEEL_CMD and
// CONTROLLER_STATUS by tick.
class Peer {
 public:
  explicit Peer(const std::string& url) : lcm_(url) {
    lcm_.subscribe(lb::kChannelWheelCmd, &Peer::on_cmd, this);
    lcm_.subscribe(lb::kChannelControllerStatus, &Peer::on_status, this);
  }
  bool good() { return lcm_.good(); }

  // The three parts of `f` in one of three orders, stamped with run kRun.
  void publish_frame(const SensorFrame& f, int order = 0) {
    const auto g = echorig::bridge::sensor_datagrams(kRun, f);
    for (int i = 0; i < 3; ++i) {
      const auto& d = g[static_cast<size_t>((i + 3 - order % 3) % 3)];
      lcm_.publish(d.channel, d.data.data(), static_cast<unsigned>(d.data.size()));
    }
  }
  void publish_raw(const char* channel, const std::string& bytes) {
    lcm_.publish(channel, bytes.data(), static_cast<unsigned>(bytes.size()));
  }
  template <class Msg>
  void publish(const char* channel, const Msg& m) {
    lcm_.publish(channel, &m);
  }

  // Handles traffic until pred() or timeout; returns pred().
  bool pump_until(const std::function<bool()>& pred, double timeout_s) {
    const auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
    while (!pred() && Clock::now() < end) lcm_.handleTimeout(20);
    return pred();
  }
  // Sends the run's MISSION and `f` until its WHEEL_CMD arrives (the
  // controller may still be starting up), as the sim re-sends both; returns
  // false on timeout.
  bool send_until_answered(const SensorFrame& f, double timeout_s = kPatience) {
    const std::string mission =
        echorig::bridge::encode(kRun, echorig::sim::mission_of(mission_scenario));
    const auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
    while (Clock::now() < end) {
      publish_raw(echorig::bridge::kChannelMission, mission);
      publish_frame(f);
      if (pump_until([&] { return cmds.count(f.tick) > 0; }, 0.2)) return true;
    }
    return false;
  }

  std::map<int64_t, std::vector<lb::WheelCommand>> cmds;
  std::vector<controller_status_t> statuses;
  Scenario mission_scenario = default_scenario();  // the run the peer plays

 private:
  void on_cmd(const lcm::ReceiveBuffer* rb, const std::string&) {
    auto d = lb::decode_wheel_cmd(rb->data, static_cast<size_t>(rb->data_size));
    if (d) cmds[d->tick].push_back(*d);
  }
  void on_status(const lcm::ReceiveBuffer* rb, const std::string&) {
    controller_status_t s;
    if (s.decode(rb->data, 0, static_cast<int>(rb->data_size)) >= 0) statuses.push_back(s);
  }
  lcm::LCM lcm_;
};

// A hand-made sensor frame: ranges in cm (< 0 = no echo), azimuth in deg.
SensorFrame frame(int64_t tick, double az, std::array<double, 6> cm) {
  SensorFrame f;
  f.tick = tick;
  f.utime = tick * 100000;
  f.azimuth_deg = az;
  f.left_ticks = static_cast<int32_t>(tick);
  f.right_ticks = static_cast<int32_t>(tick);
  for (size_t i = 0; i < 6; ++i) {
    SonarReading& r = f.sonar[i];
    r.ping_utime = f.utime;
    if (cm[i] < 0) {
      r.echo = false;
      r.echo_us = kNoEchoPulseUs;
      r.range_m = -1.0;
    } else {
      r.echo = true;
      r.echo_us = static_cast<int32_t>(std::lround(cm[i] * 60.0));
      r.range_m = r.echo_us / 60.0 / 100.0;
    }
  }
  return f;
}

// A sequence through Steps 1-3: approach, hit, turn with a U5 minimum,
// follow with Eq. 8's cases.
std::vector<SensorFrame> script() {
  std::vector<SensorFrame> v;
  int64_t k = 0;
  const double n = -1;
  for (int i = 0; i < 8; ++i) v.push_back(frame(k++, 0.0, {60.0 - 4 * i, 61.0 - 4 * i, n, n, n, n}));
  v.push_back(frame(k++, 0.0, {22, 23, n, n, n, n}));  // HIT
  double az = 360.0;
  const double u5[] = {n, n, 40, 30, 24, 20, 18, 17, 17.5, 19, 22};
  for (double u : u5) {
    az -= 1.2;
    v.push_back(frame(k++, az, {n, n, n, n, u, n}));
  }
  const double pairs[][2] = {{11, 12}, {11, 9}, {9, 11}, {9, 9}, {10, 10}, {12, 13}, {-1, -1}};
  for (auto& p : pairs) v.push_back(frame(k++, az, {n, n, p[1], n, p[0], n}));
  return v;
}

struct Fixture {
  TempDir dir;
  std::string err_path() const { return dir.path() + "/controller.stderr"; }
};

TEST(ControllerProcess, AnswersEveryTickLikeTheCoreInProcess) {
  Fixture fx;
  ASSERT_FALSE(fx.dir.path().empty());
  const std::string url = url_for(17651);
  Peer peer(url);
  ASSERT_TRUE(peer.good());
  Child child({"--lcm-url", url}, fx.err_path());

  const std::vector<SensorFrame> frames = script();
  wf_params_t p = to_core_params(default_scenario());
  wf_state_t s;
  wf_init(&s, &p);
  bool saw_step[5] = {false, false, false, false, false};
  for (size_t i = 0; i < frames.size(); ++i) {
    const SensorFrame& f = frames[i];
    if (i == 0) {
      ASSERT_TRUE(peer.send_until_answered(f)) << read_file(fx.err_path());
    } else {
      peer.publish_frame(f, static_cast<int>(i));  // parts in varying order
      ASSERT_TRUE(peer.pump_until([&] { return peer.cmds.count(f.tick) > 0; }, kPatience))
          << "no WHEEL_CMD for tick " << f.tick << "\n"
          << read_file(fx.err_path());
    }
    const wf_input_t in = to_core_input(f);
    wf_output_t out{};
    wf_step(&s, &p, &in, &out);
    saw_step[out.step] = true;
    ASSERT_EQ(peer.cmds[f.tick].size(), 1u) << "tick " << f.tick;
    const lb::WheelCommand& c = peer.cmds[f.tick][0];
    EXPECT_EQ(c.tick, f.tick);
    EXPECT_EQ(c.utime, f.utime);
    EXPECT_EQ(c.cmd.left_pulse_us, out.left_pulse_us) << "tick " << f.tick;
    EXPECT_EQ(c.cmd.right_pulse_us, out.right_pulse_us) << "tick " << f.tick;
  }
  EXPECT_TRUE(saw_step[1] && saw_step[2] && saw_step[3]);
  // CONTROLLER_STATUS: one per tick, with the step and the H event.
  ASSERT_TRUE(peer.pump_until([&] { return peer.statuses.size() >= frames.size(); }, kPatience));
  bool hit_seen = false;
  for (const controller_status_t& st : peer.statuses) {
    EXPECT_FALSE(st.sensors_stale);
    if (st.events & controller_status_t::EVENT_HIT) {
      hit_seen = true;
      EXPECT_EQ(st.tick, 8);
      EXPECT_EQ(st.step, 2);
    }
  }
  EXPECT_TRUE(hit_seen);
  EXPECT_TRUE(child.alive());
}

TEST(ControllerProcess, StaleSensorsStopThenResume) {
  Fixture fx;
  ASSERT_FALSE(fx.dir.path().empty());
  const std::string yaml = fx.dir.path() + "/stale.yaml";
  // Real time: in lockstep stale sensors only mean the sim is slow.
  std::ofstream(yaml) << "name: stale-test\ncontroller:\n  sensor_timeout_s: 0.3\n"
                         "sim: {mode: realtime}\n";
  const std::string url = url_for(17652);
  Peer peer(url);
  peer.mission_scenario.sim.mode = SimMode::Realtime;
  Child child({yaml, "--lcm-url", url}, fx.err_path());
  const double n = -1;
  ASSERT_TRUE(peer.send_until_answered(frame(0, 0.0, {n, n, n, n, n, n})))
      << read_file(fx.err_path());
  // Driving (Step 1): not a stop.
  EXPECT_NE(peer.cmds[0][0].cmd.left_pulse_us, 1500);
  // Silence: after 0.3 s a stop for the last tick, flagged stale.
  const auto t0 = Clock::now();
  ASSERT_TRUE(peer.pump_until([&] { return peer.cmds[0].size() >= 2; }, kPatience))
      << read_file(fx.err_path());
  const double waited = std::chrono::duration<double>(Clock::now() - t0).count();
  EXPECT_GE(waited, 0.2);
  EXPECT_EQ(peer.cmds[0][1].cmd.left_pulse_us, 1500);
  EXPECT_EQ(peer.cmds[0][1].cmd.right_pulse_us, 1500);
  ASSERT_TRUE(peer.pump_until(
      [&] { return !peer.statuses.empty() && peer.statuses.back().sensors_stale; }, 1.0));
  EXPECT_EQ(peer.statuses.back().step, 0);
  // Sensors return: normal commands again.
  peer.publish_frame(frame(1, 0.0, {n, n, n, n, n, n}));
  ASSERT_TRUE(peer.pump_until([&] { return peer.cmds.count(1) > 0; }, kPatience));
  EXPECT_EQ(peer.cmds[1][0].cmd.left_pulse_us, peer.cmds[0][0].cmd.left_pulse_us);
  const std::string err = read_file(fx.err_path());
  EXPECT_NE(err.find("stale"), std::string::npos) << err;
  EXPECT_NE(err.find("resuming"), std::string::npos) << err;
  EXPECT_TRUE(child.alive());
}

TEST(ControllerProcess, GarbageIsDroppedAndCounted) {
  Fixture fx;
  ASSERT_FALSE(fx.dir.path().empty());
  const std::string url = url_for(17653);
  Peer peer(url);
  Child child({"--lcm-url", url}, fx.err_path());
  const double n = -1;
  ASSERT_TRUE(peer.send_until_answered(frame(0, 0.0, {n, n, n, n, n, n})))
      << read_file(fx.err_path());
  // 1: random bytes; 2: a compass_t on SONAR (wrong type); 3: a zero-filled
  // sonar_t (STATUS_INVALID); 4: a compass with azimuth 400 deg; 5: garbage
  // on SIM_EVENT.
  peer.publish_raw(lb::kChannelSonar, std::string("\x01\x02garbage-bytes", 15));
  peer.publish(lb::kChannelSonar, lb::to_compass_msg(frame(1, 0.0, {n, n, n, n, n, n})));
  sonar_t zero{};
  peer.publish(lb::kChannelSonar, zero);
  compass_t badc = lb::to_compass_msg(frame(1, 0.0, {n, n, n, n, n, n}));
  badc.azimuth_deg = 400.0f;
  peer.publish(lb::kChannelCompass, badc);
  peer.publish_raw(lb::kChannelSimEvent, std::string("xx"));
  // 6-8: SIM_EVENTs whose string length is 0, -1, INT32_MIN (lcm-gen's
  // decoder throws on them); 9: a MISSION with a negative curve count.
  SimEvent ev;
  ev.detail = "x";
  for (int32_t len : {0, -1, INT32_MIN}) {
    std::string b = echorig::bridge::encode(kRun, ev);
    for (int i = 0; i < 4; ++i)
      b[8 + 8 + 8 + 8 + 1 + 8 + 8 + static_cast<size_t>(i)] =
          static_cast<char>(static_cast<uint32_t>(len) >> (24 - 8 * i));
    peer.publish_raw(lb::kChannelSimEvent, b);
  }
  echorig::bridge::Mission m;
  m.target_radius = m.wheel_radius_m = m.track_m = 0.1;
  m.left_curve = m.right_curve = {{1500, 0.0}};
  std::string mb = echorig::bridge::encode(kRun, m);
  // The left count follows the 1-byte name "" (length 1): offset 8+8+8+4+4+1+...
  const size_t left_at = 8 + 8 + 8 + 4 + 4 + 1 + 7 * 8 + 8 + 1 + 8 + 8 + 8 + 4 + 12 + 2;
  for (int i = 0; i < 4; ++i) mb[left_at + static_cast<size_t>(i)] = '\xff';
  peer.publish_raw(echorig::bridge::kChannelMission, mb);
  // A valid tick of the far future is dropped, not taken as the reference.
  peer.publish_frame(frame(1000000000000, 0.0, {n, n, n, n, n, n}));
  // A valid tick afterwards is still answered, and the count is reported.
  const SensorFrame f1 = frame(1, 0.0, {n, n, n, n, n, n});
  peer.publish_frame(f1);
  ASSERT_TRUE(peer.pump_until([&] { return peer.cmds.count(1) > 0; }, kPatience))
      << read_file(fx.err_path());
  ASSERT_TRUE(peer.pump_until(
      [&] { return !peer.statuses.empty() && peer.statuses.back().tick == 1; }, 1.0));
  EXPECT_EQ(peer.statuses.back().dropped_messages, 9);
  EXPECT_TRUE(child.alive());
}

TEST(ControllerProcess, ExitsZeroOnRunFinished) {
  Fixture fx;
  ASSERT_FALSE(fx.dir.path().empty());
  const std::string url = url_for(17654);
  Peer peer(url);
  Child child({"--lcm-url", url, "--quiet"}, fx.err_path());
  const double n = -1;
  ASSERT_TRUE(peer.send_until_answered(frame(0, 0.0, {n, n, n, n, n, n})));
  SimEvent e;
  e.type = SimEventType::RunFinished;
  e.tick = 1;
  e.detail = "target";
  // Another run's RUN_FINISHED does not end it; its own does.
  peer.publish_raw(lb::kChannelSimEvent, echorig::bridge::encode(kRun + 1, e));
  EXPECT_EQ(child.wait_exit(0.5), -1);
  Child again({"--lcm-url", url, "--quiet", "--run-id", std::to_string(kRun)}, fx.err_path());
  ASSERT_TRUE(peer.send_until_answered(frame(1, 0.0, {n, n, n, n, n, n})));
  peer.publish_raw(lb::kChannelSimEvent, echorig::bridge::encode(kRun, e));
  EXPECT_EQ(again.wait_exit(kPatience), 0) << read_file(fx.err_path());
}

TEST(ControllerProcess, ExitsZeroOnSigterm) {
  Fixture fx;
  ASSERT_FALSE(fx.dir.path().empty());
  const std::string url = url_for(17655);
  Peer peer(url);
  Child child({"--lcm-url", url}, fx.err_path());
  const double n = -1;
  ASSERT_TRUE(peer.send_until_answered(frame(0, 0.0, {n, n, n, n, n, n})));
  child.signal(SIGTERM);
  EXPECT_EQ(child.wait_exit(kPatience), 0) << read_file(fx.err_path());
}

TEST(ControllerProcess, BadInputExitsTwo) {
  Fixture fx;
  ASSERT_FALSE(fx.dir.path().empty());
  for (const char* id : {"0", "99999999999999999999", "run-7"}) {
    Child c({"--run-id", id}, fx.err_path());
    EXPECT_EQ(c.wait_exit(kPatience), 2) << "--run-id " << id;
    EXPECT_NE(read_file(fx.err_path()).find("--run-id"), std::string::npos);
  }
  {
    Child c({"--no-such-flag"}, fx.err_path());
    EXPECT_EQ(c.wait_exit(kPatience), 2);
    EXPECT_NE(read_file(fx.err_path()).find("--no-such-flag"), std::string::npos);
  }
  {
    Child c({fx.dir.path() + "/missing.yaml"}, fx.err_path());
    EXPECT_EQ(c.wait_exit(kPatience), 2);
  }
  {
    const std::string yaml = fx.dir.path() + "/bad.yaml";
    std::ofstream(yaml) << "controller:\n  safe_D: -1.0\n";
    Child c({yaml}, fx.err_path());
    EXPECT_EQ(c.wait_exit(kPatience), 2);
    EXPECT_NE(read_file(fx.err_path()).find("safe_D"), std::string::npos)
        << read_file(fx.err_path());
  }
  {
    Child c({"--lcm-url"}, fx.err_path());
    EXPECT_EQ(c.wait_exit(kPatience), 2);
  }
  {
    Child c({"--lcm-url", "bogus://x"}, fx.err_path());
    EXPECT_EQ(c.wait_exit(kPatience), 2);
    EXPECT_NE(read_file(fx.err_path()).find("unknown LCM provider"), std::string::npos)
        << read_file(fx.err_path());
  }
  {
    const std::string yaml = fx.dir.path() + "/timeout.yaml";
    std::ofstream(yaml) << "controller:\n  sensor_timeout_s: 1e300\n";
    Child c({yaml}, fx.err_path());
    EXPECT_EQ(c.wait_exit(kPatience), 2);
    EXPECT_NE(read_file(fx.err_path()).find("controller.sensor_timeout_s"), std::string::npos)
        << read_file(fx.err_path());
  }
  {
    Child c({"--help"}, fx.err_path());
    EXPECT_EQ(c.wait_exit(kPatience), 0);
    EXPECT_NE(read_file(fx.err_path()).find("--run-id"), std::string::npos);
  }
}

}  // namespace
}  // namespace echorig
