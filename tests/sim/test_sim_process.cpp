// echorig-sim as a real process, driven over LCM by a small in-test client.
// Each test uses its own LCM port from the sim range 17600-17649.
#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>
#include <lcm/lcm.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "child_process.hpp"
#include "echorig/bridge/codec.hpp"
#include "lcm_bridge.hpp"

using namespace echorig;
using namespace echorig::lcm_bridge;
using Clock = std::chrono::steady_clock;

namespace {

std::string url_for(int port) {
  return "udpm://239.255.76.67:" + std::to_string(port) + "?ttl=0";
}

using echorig_test::slurp;
using echorig_test::TempDir;

// The sim as a child process; stdout/stderr go to files in the temp dir.
class SimProcess {
 public:
  SimProcess(const TempDir& dir, std::vector<std::string> args)
      : out_(dir.file("sim.out")), err_(dir.file("sim.err")), child_(with_exe(args), out_, err_) {}
  // Exit status, or -1 if it did not exit within `seconds` (then killed).
  int wait(double seconds) { return child_.wait(seconds); }
  bool running() { return child_.running(); }
  void signal(int sig) { child_.signal(sig); }
  std::string stderr_text() const { return slurp(err_); }
  std::string stdout_text() const { return slurp(out_); }

 private:
  static std::vector<std::string> with_exe(std::vector<std::string> args) {
    args.insert(args.begin(), ECHORIG_SIM_EXE);
    return args;
  }
  std::string out_, err_;
  echorig_test::ChildProcess child_;
};

// The in-test controller: assembles sensor ticks, answers through `policy`
// (return false to stay silent for that tick), records everything.
class Client {
 public:
  using Policy = std::function<bool(const SensorFrame&, ServoCommand&)>;

  explicit Client(int port) : lcm_(url_for(port)) {
    // C API + trampoline (the LCM 1.3.1 C++ subscribe templates break under UBSan).
    if (!lcm_.good()) return;
    lcm_subscribe(lcm_.getUnderlyingLCM(), ".*", &Client::dispatch, this);
  }
  bool good() { return lcm_.good(); }
  lcm::LCM& lcm() { return lcm_; }

  // Handles traffic until RUN_FINISHED (true) or `seconds` of wall time pass.
  bool run(Policy policy, double seconds) {
    policy_ = std::move(policy);
    const auto end = Clock::now() + std::chrono::duration<double>(seconds);
    while (!finished_ && Clock::now() < end) lcm_.handleTimeout(20);
    return finished_;
  }

  // Handles traffic until `pred()` holds (true) or `seconds` pass.
  bool run_until(const std::function<bool()>& pred, double seconds) {
    const auto end = Clock::now() + std::chrono::duration<double>(seconds);
    while (!pred() && Clock::now() < end) lcm_.handleTimeout(20);
    return pred();
  }

  void send_raw(const std::string& bytes) {
    lcm_.publish(kChannelWheelCmd, bytes.data(), static_cast<unsigned int>(bytes.size()));
  }
  // Answers carry the run id the sensors carried.
  void send(int64_t tick, int64_t utime, ServoCommand c) {
    send_raw(bridge::encode(run_id, bridge::WheelCommand{tick, utime, c}));
  }

  std::map<int64_t, SensorFrame> frames;
  std::map<int64_t, RobotState> states;
  std::vector<SimEvent> events;
  int bad_messages = 0;
  int resends_seen = 0;  // SONAR of a tick already complete (the sim re-sent it)
  int64_t run_id = 0;
  bool finished_ = false;
  std::function<void(const SensorFrame&)> before_answer;

  std::vector<SimEvent> events_of(SimEventType t) const {
    std::vector<SimEvent> out;
    for (const auto& e : events)
      if (e.type == t) out.push_back(e);
    return out;
  }

 private:
  void frame(std::optional<SensorFrame> f) {
    if (!f) return;
    frames[f->tick] = *f;
    answer(*f);
  }
  void answer(const SensorFrame& fr) {
    const std::optional<SensorFrame> f = fr;
    ServoCommand c;
    if (before_answer) before_answer(*f);
    if (policy_ && policy_(*f, c)) send(f->tick, f->utime, c);
  }
  static void dispatch(const lcm_recv_buf_t* b, const char* channel, void* self) {
    static_cast<Client*>(self)->on_message(channel, b->data, static_cast<size_t>(b->data_size));
  }
  void on_message(const std::string& ch, const void* data, size_t size) {
    if (ch == kChannelSonar) {
      auto d = decode_sonar(data, size);
      if (!d) { ++bad_messages; return; }
      if (auto r = bridge::decode_sonar(data, size)) run_id = r->run_id;
      if (d->tick == asm_.last_complete_tick() && frames.count(d->tick)) {
        ++resends_seen;
        return answer(frames[d->tick]);
      }
      frame(asm_.add(*d));
    } else if (ch == kChannelCompass) {
      auto d = decode_compass(data, size);
      if (!d) { ++bad_messages; return; }
      frame(asm_.add(*d));
    } else if (ch == kChannelEncoders) {
      auto d = decode_encoders(data, size);
      if (!d) { ++bad_messages; return; }
      frame(asm_.add(*d));
    } else if (ch == kChannelRobotState) {
      auto d = decode_robot_state(data, size);
      if (!d) { ++bad_messages; return; }
      states[d->tick] = *d;
    } else if (ch == kChannelSimEvent) {
      auto d = decode_sim_event(data, size);
      if (!d) { ++bad_messages; return; }
      events.push_back(*d);
      if (d->type == SimEventType::RunFinished) finished_ = true;
    }
  }

  lcm::LCM lcm_;
  TickAssembler asm_;
  Policy policy_;
};

const ServoCommand kForward{1600, 1400};  // both wheels forward (mirrored servos)

// A client policy that answers every tick with `cmd`.
Client::Policy answer_always(ServoCommand cmd) {
  return [cmd](const SensorFrame&, ServoCommand& c) {
    c = cmd;
    return true;
  };
}

// A wall across the path 0.6 m north of the robot, no sonar noise.
const char* kWallScenario = R"(
name: wall-ahead
start: {x: 0.0, y: 0.0, heading_deg: 90}
target: {x: 0.0, y: 3.0, radius: 0.2}
obstacles:
  - {type: wall, points: [[-1.0, 0.6], [1.0, 0.6]]}
sensors:
  sonar: {noise_frac: 0.0}
sim: {duration: 6.0, seed: 3}
)";

}  // namespace

TEST(SimProcess, DrivesIntoAWallU1U2FallAndTheCollisionArrives) {
  const int port = 17600;
  TempDir dir;
  const std::string scn = dir.write("wall.yaml", kWallScenario);
  const std::string csv = dir.file("state.csv");
  Client client(port);
  ASSERT_TRUE(client.good());
  SimProcess sim(dir, {scn, "--lcm-url", url_for(port), "--mode", "lockstep", "--state-csv", csv});

  ASSERT_TRUE(client.run(
      answer_always(kForward),
      30.0))
      << sim.stderr_text();
  ASSERT_EQ(sim.wait(10.0), 0) << sim.stderr_text();
  EXPECT_EQ(client.bad_messages, 0);

  // Every tick 0..59 arrived; 60 is the last state (6 s / 0.1 s).
  for (int64_t k = 0; k < 60; ++k) {
    ASSERT_TRUE(client.frames.count(k)) << "missing sensor tick " << k;
    ASSERT_TRUE(client.states.count(k)) << "missing robot state tick " << k;
    EXPECT_EQ(client.frames[k].utime, k * 100000);
  }
  ASSERT_TRUE(client.states.count(60));
  EXPECT_FALSE(client.frames.count(60));  // the final tick publishes no sensors

  // U1/U2 see the wall at its true distance and fall tick by tick while the
  // robot approaches.
  const double front = 0.075, side = 0.03;  // default mounts of U1/U2
  int checked = 0;
  double prev_u1 = 1e9, prev_u2 = 1e9;
  for (int64_t k = 0; k < 60; ++k) {
    const SensorFrame& f = client.frames[k];
    const RobotState& s = client.states[k];
    if (s.in_contact) break;
    const double c = std::cos(s.theta), sn = std::sin(s.theta);
    const double y1 = s.y + front * sn + side * c;   // U1 (left)
    const double y2 = s.y + front * sn - side * c;   // U2 (right)
    const SonarReading& u1 = f.sonar[0];
    const SonarReading& u2 = f.sonar[1];
    if (!u1.echo || !u2.echo) {
      // Only allowed when the wall is nearer than the minimum echo (1.67 cm).
      EXPECT_LT(0.6 - std::max(y1, y2), 0.02) << "tick " << k;
      continue;
    }
    EXPECT_NEAR(u1.range_m, 0.6 - y1, 0.002) << "tick " << k;
    EXPECT_NEAR(u2.range_m, 0.6 - y2, 0.002) << "tick " << k;
    EXPECT_NEAR(u1.range_m, u1.echo_us / 6000.0, 1e-4);
    if (k >= 3) {  // the servos have spun up
      EXPECT_LT(u1.range_m, prev_u1 - 0.005) << "U1 did not fall at tick " << k;
      EXPECT_LT(u2.range_m, prev_u2 - 0.005) << "U2 did not fall at tick " << k;
    }
    prev_u1 = u1.range_m;
    prev_u2 = u2.range_m;
    ++checked;
  }
  EXPECT_GT(checked, 25);
  EXPECT_LT(prev_u1, 0.06);  // it got close before the contact

  // The collision event came, once contact began, and the wall held.
  const auto coll = client.events_of(SimEventType::Collision);
  ASSERT_FALSE(coll.empty());
  EXPECT_GT(coll[0].tick, 20);
  EXPECT_LT(coll[0].tick, 60);
  EXPECT_TRUE(client.states[60].in_contact);
  EXPECT_LT(client.states[60].y + front, 0.6 + 0.01);
  EXPECT_TRUE(client.events_of(SimEventType::CommandTimeout).empty());

  // RUN_FINISHED(duration) is the last event.
  ASSERT_FALSE(client.events.empty());
  EXPECT_EQ(client.events.back().type, SimEventType::RunFinished);
  EXPECT_EQ(client.events.back().detail, "duration");
  EXPECT_EQ(client.events.back().tick, 60);

  // The CSV has the header and one row per tick 0..60.
  std::istringstream rows(slurp(csv));
  std::string line;
  std::getline(rows, line);
  EXPECT_EQ(line,
            "tick,t,x,y,theta,v,omega,left_pulse_us,right_pulse_us,in_contact,"
            "obstacle_distance_m");
  int n = 0;
  while (std::getline(rows, line)) {
    EXPECT_EQ(line.rfind(std::to_string(n) + ",", 0), 0u) << line;
    ++n;
  }
  EXPECT_EQ(n, 61);
}

TEST(SimProcess, BadScenarioExitsTwoNamingTheKey) {
  const int port = 17601;
  TempDir dir;
  const std::string scn = dir.write(
      "bad.yaml", "obstacles:\n  - {type: circle, center: [0, 0], radius: -0.3}\n");
  SimProcess sim(dir, {scn, "--lcm-url", url_for(port)});
  EXPECT_EQ(sim.wait(10.0), 2);
  const std::string err = sim.stderr_text();
  EXPECT_NE(err.find("bad.yaml"), std::string::npos) << err;
  EXPECT_NE(err.find("obstacles[0].radius"), std::string::npos) << err;
  EXPECT_NE(err.find("must be in [0.001, 1000] m"), std::string::npos) << err;

  const std::string typo = dir.write("typo.yaml", "sim: {durration: 5}\n");
  SimProcess sim2(dir, {typo, "--lcm-url", url_for(port)});
  EXPECT_EQ(sim2.wait(10.0), 2);
  EXPECT_NE(sim2.stderr_text().find("sim.durration"), std::string::npos) << sim2.stderr_text();

  SimProcess sim3(dir, {dir.file("missing.yaml"), "--lcm-url", url_for(port)});
  EXPECT_EQ(sim3.wait(10.0), 2);
}

TEST(SimProcess, BadFlagsExitTwoAndHelpExitsZero) {
  const int port = 17606;
  TempDir dir;
  {
    SimProcess sim(dir, {"--mode", "fast", "--lcm-url", url_for(port)});
    EXPECT_EQ(sim.wait(10.0), 2);
    EXPECT_NE(sim.stderr_text().find("--mode"), std::string::npos);
  }
  {
    SimProcess sim(dir, {"--duration", "-1", "--lcm-url", url_for(port)});
    EXPECT_EQ(sim.wait(10.0), 2);
  }
  {
    SimProcess sim(dir, {"--bogus"});
    EXPECT_EQ(sim.wait(10.0), 2);
    EXPECT_NE(sim.stderr_text().find("--bogus"), std::string::npos);
  }
  for (const char* d : {"0x10", " 5", "nan", "inf", "1e400", ""}) {
    SimProcess sim(dir, {"--duration", d, "--lcm-url", url_for(port)});
    EXPECT_EQ(sim.wait(10.0), 2) << "--duration \"" << d << "\"";
    EXPECT_NE(sim.stderr_text().find("--duration"), std::string::npos) << sim.stderr_text();
  }
  for (const char* id : {"0", "99999999999999999999", "12x", ""}) {
    SimProcess sim(dir, {"--run-id", id, "--lcm-url", url_for(port)});
    EXPECT_EQ(sim.wait(10.0), 2) << "--run-id \"" << id << "\"";
    EXPECT_NE(sim.stderr_text().find("--run-id"), std::string::npos) << sim.stderr_text();
  }
  for (const char* g : {"-1", "inf", "nan", "x"}) {
    SimProcess sim(dir, {"--lockstep-give-up", g, "--lcm-url", url_for(port)});
    EXPECT_EQ(sim.wait(10.0), 2) << "--lockstep-give-up " << g;
    // One short line that says what is allowed (not a 300-digit range).
    EXPECT_NE(sim.stderr_text().find("expected seconds >= 0"), std::string::npos)
        << sim.stderr_text();
    EXPECT_LT(sim.stderr_text().size(), 300u) << sim.stderr_text();
  }
  {
    // tcpq without its server: LCM 1.3.1 would abort the process on the first
    // handle() (FD_SET of socket -1); refused with a message instead.
    SimProcess sim(dir, {"--lcm-url", "tcpq://127.0.0.1:1", "--duration", "0.1"});
    EXPECT_EQ(sim.wait(10.0), 1) << sim.stderr_text();
    EXPECT_NE(sim.stderr_text().find("no LCM TCP server answers at 127.0.0.1:1"), std::string::npos)
        << sim.stderr_text();
  }
  for (const char* u : {"bogus://x", "no-provider"}) {
    SimProcess sim(dir, {"--lcm-url", u});
    EXPECT_EQ(sim.wait(10.0), 2) << u;
    EXPECT_NE(sim.stderr_text().find("--lcm-url"), std::string::npos) << sim.stderr_text();
  }
  {
    // A directory, an empty file or a binary file is not a scenario.
    for (const std::string& f :
         {dir.path(), dir.write("empty.yaml", ""), dir.write("bin.yaml", std::string("\x7f" "ELF\0\1", 6))}) {
      SimProcess sim(dir, {f, "--lcm-url", url_for(port)});
      EXPECT_EQ(sim.wait(10.0), 2) << f;
      EXPECT_NE(sim.stderr_text().find(f + ": "), std::string::npos) << sim.stderr_text();
    }
  }
  {
    SimProcess sim(dir, {"--state-csv", dir.file("no/such/dir/x.csv"), "--lcm-url", url_for(port)});
    EXPECT_EQ(sim.wait(10.0), 2);
  }
  {
    SimProcess sim(dir, {"--help"});
    EXPECT_EQ(sim.wait(10.0), 0);
    EXPECT_NE(sim.stdout_text().find("--lcm-url"), std::string::npos);
  }
  {
    // --print-scenario dumps YAML that names the overridden values.
    SimProcess sim(dir, {"--print-scenario", "--duration", "12.5", "--mode", "realtime"});
    EXPECT_EQ(sim.wait(10.0), 0);
    const std::string out = sim.stdout_text();
    EXPECT_NE(out.find("duration: 12.5"), std::string::npos) << out;
    EXPECT_NE(out.find("mode: realtime"), std::string::npos) << out;
  }
}

TEST(SimProcess, LockstepWaitsForALateAnswerWithoutStoppingTheServos) {
  const int port = 17602;
  TempDir dir;
  const std::string scn = dir.write("late.yaml",
                                    "name: late\n"
                                    "sim: {duration: 2.0, command_timeout_s: 0.3}\n");
  Client client(port);
  ASSERT_TRUE(client.good());
  SimProcess sim(dir, {scn, "--lcm-url", url_for(port), "--quiet"});
  // Tick 5 is answered only after the sim has re-sent it three times.
  ASSERT_TRUE(client.run(
      [&client](const SensorFrame& f, ServoCommand& c) {
        c = kForward;
        return f.tick != 5 || client.resends_seen >= 3;
      },
      30.0))
      << sim.stderr_text();
  ASSERT_EQ(sim.wait(10.0), 0) << sim.stderr_text();
  EXPECT_TRUE(client.events_of(SimEventType::CommandTimeout).empty());
  for (int64_t k = 1; k <= 20; ++k) {
    ASSERT_TRUE(client.states.count(k)) << k;
    EXPECT_EQ(client.states[k].applied.left_pulse_us, kForward.left_pulse_us) << k;
  }
  EXPECT_GE(client.resends_seen, 3);
  EXPECT_EQ(client.events.back().type, SimEventType::RunFinished);
  EXPECT_EQ(client.events.back().detail, "duration");
}

TEST(SimProcess, OtherRunsCommandsAreIgnoredAndReported) {
  const int port = 17610;
  TempDir dir;
  const std::string scn = dir.write("o.yaml", "name: other\nobstacles: []\nsim: {duration: 0.5}\n");
  Client client(port);
  ASSERT_TRUE(client.good());
  SimProcess sim(dir, {scn, "--lcm-url", url_for(port), "--run-id", "123"});
  client.before_answer = [&client](const SensorFrame& f) {
    if (f.tick != 1) return;
    const std::string other = bridge::encode(999, bridge::WheelCommand{f.tick, f.utime, {1300, 1700}});
    client.send_raw(other);
  };
  ASSERT_TRUE(client.run(answer_always(kForward), 30.0)) << sim.stderr_text();
  ASSERT_EQ(sim.wait(10.0), 0) << sim.stderr_text();
  EXPECT_EQ(client.run_id, 123);
  ASSERT_TRUE(client.states.count(2));
  EXPECT_EQ(client.states[2].applied.left_pulse_us, kForward.left_pulse_us);
  EXPECT_NE(sim.stderr_text().find("another run (run id 999)"), std::string::npos)
      << sim.stderr_text();
}

TEST(SimProcess, MalformedAndWrongTickCommandsAreIgnored) {
  const int port = 17603;
  TempDir dir;
  const std::string scn =
      dir.write("m.yaml", "name: malformed\nobstacles: []\nsim: {duration: 0.6}\n");
  Client client(port);
  ASSERT_TRUE(client.good());
  SimProcess sim(dir, {scn, "--lcm-url", url_for(port)});
  client.before_answer = [&client](const SensorFrame& f) {
    if (f.tick != 2) return;
    client.send_raw("garbage, not an LCM message");
    client.send_raw(encode_bytes(to_compass_msg(f)));             // wrong type
    client.send(f.tick, f.utime, ServoCommand{9000, 1500});       // out of range
    client.send(f.tick + 50, f.utime, ServoCommand{1700, 1300});  // wrong tick
  };
  ASSERT_TRUE(client.run(
      [](const SensorFrame& f, ServoCommand& c) {
        c = f.tick == 2 ? ServoCommand{1550, 1450} : kForward;
        return true;
      },
      30.0))
      << sim.stderr_text();
  ASSERT_EQ(sim.wait(10.0), 0) << sim.stderr_text();
  ASSERT_TRUE(client.states.count(3));
  EXPECT_EQ(client.states[3].applied.left_pulse_us, 1550);
  EXPECT_EQ(client.states[3].applied.right_pulse_us, 1450);
  EXPECT_TRUE(client.events_of(SimEventType::CommandTimeout).empty());
  EXPECT_NE(sim.stderr_text().find("malformed WHEEL_CMD 3"), std::string::npos)
      << sim.stderr_text();
}

TEST(SimProcess, TargetReachedEndsTheRun) {
  const int port = 17604;
  TempDir dir;
  const std::string scn = dir.write("clear.yaml", "name: clear\nobstacles: []\n");
  Client client(port);
  ASSERT_TRUE(client.good());
  SimProcess sim(dir, {scn, "--lcm-url", url_for(port), "--quiet"});
  ASSERT_TRUE(client.run(
      answer_always(kForward),
      60.0))
      << sim.stderr_text();
  ASSERT_EQ(sim.wait(10.0), 0) << sim.stderr_text();
  ASSERT_EQ(client.events_of(SimEventType::TargetReached).size(), 1u);
  const SimEvent& last = client.events.back();
  EXPECT_EQ(last.type, SimEventType::RunFinished);
  EXPECT_EQ(last.detail, "target");
  // The robot centre is inside the target area (0, 1.5) r 0.4.
  EXPECT_LE(std::hypot(last.x - 0.0, last.y - 1.5), 0.4);
  EXPECT_LT(last.tick, 3000);
}

TEST(SimProcess, LockstepRunsAreDeterministic) {
  const int port = 17605;
  TempDir dir;
  const std::string scn = dir.write("det.yaml", "name: det\nsim: {duration: 3.0, seed: 11}\n");
  std::string csv[2];
  for (int run = 0; run < 2; ++run) {
    csv[run] = dir.file("run" + std::to_string(run) + ".csv");
    Client client(port);
    ASSERT_TRUE(client.good());
    SimProcess sim(dir, {scn, "--lcm-url", url_for(port), "--quiet", "--state-csv", csv[run]});
    // A scripted zig-zag that depends on the sensors, so noise matters.
    ASSERT_TRUE(client.run(
        [](const SensorFrame& f, ServoCommand& c) {
          const bool near = f.sonar[0].echo && f.sonar[0].range_m < 0.6;
          c = near ? ServoCommand{1560, 1560} : kForward;
          return true;
        },
        30.0));
    ASSERT_EQ(sim.wait(10.0), 0) << sim.stderr_text();
  }
  const std::string a = slurp(csv[0]), b = slurp(csv[1]);
  EXPECT_GT(a.size(), 1000u);
  EXPECT_EQ(a, b);
}

TEST(SimProcess, RealtimeStopsCleanlyOnSigterm) {
  const int port = 17607;
  TempDir dir;
  const std::string csv = dir.file("rt.csv");
  Client client(port);
  ASSERT_TRUE(client.good());
  SimProcess sim(dir, {"--mode", "realtime", "--lcm-url", url_for(port), "--state-csv", csv});
  const auto t0 = Clock::now();
  bool signalled = false;
  client.run(
      [&](const SensorFrame& f, ServoCommand& c) {
        c = kForward;
        if (f.tick >= 8 && !signalled) {
          sim.signal(SIGTERM);
          signalled = true;
        }
        return true;
      },
      20.0);
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  ASSERT_EQ(sim.wait(10.0), 0) << sim.stderr_text();
  ASSERT_TRUE(signalled);
  ASSERT_FALSE(client.events.empty());
  EXPECT_EQ(client.events.back().type, SimEventType::RunFinished);
  EXPECT_EQ(client.events.back().detail, "signal");
  // Paced to the wall clock: 8 ticks of 0.1 s take at least ~0.8 s.
  EXPECT_GT(wall, 0.7);
  // No check on COMMAND_TIMEOUT events: in realtime mode an answer delayed
  // past three periods by a busy machine is one, and that is not what this
  // test is about.
  // The CSV was written and closed.
  const std::string text = slurp(csv);
  EXPECT_EQ(text.rfind("tick,t,x,y", 0), 0u);
  EXPECT_GE(std::count(text.begin(), text.end(), '\n'), 9);
  // The robot moved forward (north) under the commands.
  ASSERT_TRUE(client.states.count(8));
  EXPECT_GT(client.states[8].y, -1.3 + 0.05);
}

TEST(SimProcess, LockstepSigintWhileWaitingFinishesCleanly) {
  const int port = 17608;
  TempDir dir;
  Client client(port);
  ASSERT_TRUE(client.good());
  SimProcess sim(dir, {"--lcm-url", url_for(port), "--quiet"});
  // Never answer; interrupt while the sim waits for tick 0's command.
  ASSERT_TRUE(client.run_until([&] { return client.frames.count(0) > 0; }, 10.0));
  sim.signal(SIGINT);
  ASSERT_TRUE(client.run([](const SensorFrame&, ServoCommand&) { return false; }, 10.0));
  EXPECT_EQ(sim.wait(10.0), 0);
  EXPECT_EQ(client.events.back().detail, "signal");
}

TEST(SimProcess, ControllerStartingAfterTheSimStillGetsTickZero) {
  const int port = 17609;
  TempDir dir;
  const std::string scn = dir.write("late.yaml", "name: late\nsim: {duration: 0.5}\n");
  SimProcess sim(dir, {scn, "--lcm-url", url_for(port), "--quiet"});
  // The sim publishes tick 0 before this client exists.
  std::this_thread::sleep_for(std::chrono::milliseconds(350));
  Client client(port);
  ASSERT_TRUE(client.good());
  ASSERT_TRUE(client.run(
      answer_always(kForward),
      30.0))
      << sim.stderr_text();
  ASSERT_EQ(sim.wait(10.0), 0) << sim.stderr_text();
  EXPECT_TRUE(client.frames.count(0));
  EXPECT_TRUE(client.events_of(SimEventType::CommandTimeout).empty());
  ASSERT_TRUE(client.states.count(1));
  EXPECT_EQ(client.states[1].applied.left_pulse_us, kForward.left_pulse_us);
  EXPECT_EQ(client.events.back().detail, "duration");
}

namespace {
// Opens the write end of a FIFO once a reader has it open (bounded wait).
int open_writer_when_read(const std::string& fifo) {
  for (int i = 0; i < 1000; ++i) {
    const int fd = ::open(fifo.c_str(), O_WRONLY | O_NONBLOCK);
    if (fd >= 0 || errno != ENXIO) return fd;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return -1;
}
}  // namespace

TEST(SimProcess, StartGateHoldsTheSimUntilItsByteAndAClosedGateEndsIt) {
  const int port = 17611;
  TempDir dir;
  const std::string scn = dir.write("gated.yaml", "name: gated\nsim: {duration: 0.5}\n");
  const std::string fifo = dir.file("start");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  Client client(port);
  ASSERT_TRUE(client.good());
  SimProcess sim(dir, {scn, "--lcm-url", url_for(port), "--start-gate", fifo, "--quiet"});
  const int w = open_writer_when_read(fifo);  // the sim is at its gate
  ASSERT_GE(w, 0);
  EXPECT_FALSE(client.run_until([&] { return !client.frames.empty(); }, 0.3))
      << "published before its gate opened";
  ASSERT_EQ(::write(w, "1", 1), 1);
  ASSERT_TRUE(client.run(answer_always(kForward), 30.0)) << sim.stderr_text();
  ::close(w);
  EXPECT_EQ(sim.wait(10.0), 0) << sim.stderr_text();
  EXPECT_TRUE(client.frames.count(0));
  EXPECT_EQ(client.events.back().detail, "duration");

  // The one who was to open it gives up: the sim does not start.
  SimProcess sim2(dir, {scn, "--lcm-url", url_for(port), "--start-gate", fifo, "--quiet"});
  const int w2 = open_writer_when_read(fifo);
  ASSERT_GE(w2, 0);
  ::close(w2);
  EXPECT_EQ(sim2.wait(10.0), 1);
  EXPECT_NE(sim2.stderr_text().find("closed before the start"), std::string::npos)
      << sim2.stderr_text();

  SimProcess sim3(dir, {scn, "--lcm-url", url_for(port), "--start-gate", dir.file("none")});
  EXPECT_EQ(sim3.wait(10.0), 2);
  // Not a FIFO: bad input, not a gate that "closed" (a directory) or opens
  // at once (a regular file).
  SimProcess sim4(dir, {scn, "--lcm-url", url_for(port), "--start-gate", dir.path()});
  EXPECT_EQ(sim4.wait(10.0), 2) << sim4.stderr_text();
  EXPECT_NE(sim4.stderr_text().find("not a FIFO"), std::string::npos) << sim4.stderr_text();
  SimProcess sim5(dir, {scn, "--lcm-url", url_for(port), "--start-gate", scn});
  EXPECT_EQ(sim5.wait(10.0), 2) << sim5.stderr_text();
}
