// End-to-end tests of `echorig run`: the sim, the native controller and the
// logger as separate processes over LCM, on the scenarios/ files. Each test
// has its own LCM port (17800-17899) and its own temporary output directory.
#include <gtest/gtest.h>
#include <dirent.h>
#include <lcm/lcm-cpp.hpp>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <sys/resource.h>
#include <iostream>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wconversion"
#include <echorig/controller_status_t.hpp>
#include <echorig/robot_state_t.hpp>
#include <echorig/sim_event_t.hpp>
#include <echorig/wheel_cmd_t.hpp>
#pragma GCC diagnostic pop

#include "echorig/run/supervisor.hpp"
#include <nlohmann/json.hpp>
#include "run_test_util.hpp"

using echorig::run::ChildSpec;
using echorig::run::Supervisor;

namespace {

using namespace run_test;

struct Case {
  const char* file;  // in scenarios/
  int port;
  bool clear_path;   // never meets an obstacle: never in Step 2
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.file; }

class RunScenario : public ::testing::TestWithParam<Case> {};

TEST_P(RunScenario, SucceedsWithinTheWallDistanceBand) {
  const Case c = GetParam();
  ScopedDir scoped;
  const std::string& dir = scoped.path;
  const std::string out = dir + "/out";
  const auto r = run_echorig({"run", kScenarios + "/" + c.file, "--out", out, "--lcm-url",
                              url_for(c.port)},
                             dir + "/echorig.log");
  ASSERT_EQ(r.code, 0) << r.output;
  ASSERT_TRUE(exists(out + "/summary.json")) << r.output;
  const auto s = nlohmann::json::parse(slurp(out + "/summary.json"));
  EXPECT_EQ(s["controller"].get<std::string>(), "native");
  EXPECT_TRUE(s["success"].get<bool>()) << r.output;
  EXPECT_TRUE(s["reached_target_area"].get<bool>());
  EXPECT_EQ(s["collisions"].get<double>(), 0);
  EXPECT_GT(s["sim_time_s"].get<double>(), 1.0);
  EXPECT_GT(s["path_length_m"].get<double>(), 0.5);
  EXPECT_EQ(s["missing_state_ticks"].get<double>(), 0);
  const double d = s["d"].get<double>();
  const auto& w = s["wall_distance_m"];
  if (c.clear_path) {
    EXPECT_EQ(s["ticks_in_step"][2].get<double>(), 0) << "clear path: never in Step 2";
    EXPECT_TRUE(s["hit_point"].is_null());
  } else {
    ASSERT_GT(w["samples"].get<double>(), 10) << r.output;
    EXPECT_NEAR(w["mean"].get<double>(), d, 0.02) << r.output;
    EXPECT_GE(w["min"].get<double>(), 0.04) << r.output;
    EXPECT_FALSE(s["hit_point"].is_null());
    EXPECT_FALSE(s["leave_point"].is_null());
  }
  // The recorded log and the reports.
  EXPECT_GT(file_size(out + "/run.lcmlog"), 1000);
  const std::string csv = slurp(out + "/trajectory.csv");
  const auto rows = std::count(csv.begin(), csv.end(), '\n') - 1;
  EXPECT_EQ(static_cast<double>(rows), s["ticks"].get<double>());
  const std::string svg = slurp(out + "/trajectory.svg");
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  EXPECT_NE(svg.find("class=\"step-1\""), std::string::npos);
  // nothing left running
  EXPECT_TRUE(processes_mentioning(url_for(c.port).substr(7, 20)).empty());
}

INSTANTIATE_TEST_SUITE_P(
    Scenarios, RunScenario,
    ::testing::Values(Case{"paper-hexagon.yaml", 17800, false},
                      Case{"hexagon-left.yaml", 17801, false},
                      Case{"hexagon-rot30.yaml", 17802, false},
                      Case{"square.yaml", 17803, false}, Case{"circle.yaml", 17804, false},
                      Case{"rectangle-long.yaml", 17805, false},
                      Case{"offset-start.yaml", 17806, false},
                      Case{"clear-path.yaml", 17807, true},
                      // the paper's own t_s = 2 s (Step 2 slowed, see
                      // docs/paper-reproduction.md)
                      Case{"paper-ts2.yaml", 17809, false}),
    [](const ::testing::TestParamInfo<Case>& i) {
      std::string n = i.param.file;
      n = n.substr(0, n.find('.'));
      for (auto& ch : n) {
        if (ch == '-') ch = '_';
      }
      return n;
    });

TEST(RunPaper, BuiltInScenarioLeavesOnTheFarSide) {
  ScopedDir scoped;
  const std::string& dir = scoped.path;
  const std::string out = dir + "/out";
  const auto r = run_echorig({"run", "--out", out, "--lcm-url", url_for(17808)}, dir + "/e.log");
  ASSERT_EQ(r.code, 0) << r.output;
  const auto s = nlohmann::json::parse(slurp(out + "/summary.json"));
  EXPECT_EQ(s["scenario"].get<std::string>(), "paper-hexagon");
  EXPECT_TRUE(s["success"].get<bool>());
  // H south of the hexagon (centre 0, 0), L on its far (north) half.
  EXPECT_LT(s["hit_point"][1].get<double>(), 0.0);
  EXPECT_GT(s["leave_point"][1].get<double>(), 0.0);
  // the one-screen summary was printed
  EXPECT_NE(r.output.find("SUCCESS"), std::string::npos);
}

// ---------------------------------------------------------------- replay
struct CmdSink {
  std::map<int64_t, std::pair<int32_t, int32_t>> cmds;
  void on(const lcm::ReceiveBuffer*, const std::string&, const echorig::wheel_cmd_t* m) {
    cmds[m->tick] = {m->left_pulse_us, m->right_pulse_us};
  }
};

TEST(RunReplay, LoggedSensorsIntoAFreshControllerGiveTheSameCommands) {
  ScopedDir scoped;
  const std::string& dir = scoped.path;
  const std::string out = dir + "/out";
  const std::string scen = kScenarios + "/paper-hexagon.yaml";
  const auto r = run_echorig({"run", scen, "--out", out, "--lcm-url", url_for(17810)},
                             dir + "/e.log");
  // A completed run (success or not: this test is about determinism).
  ASSERT_TRUE(r.code == 0 || r.code == 1) << r.output;

  // The recorded commands, and the recorded sensor stream re-timed: the
  // same messages in the same order, but ticks evenly 5 ms apart. The log's
  // receive timestamps carry the recording machine's scheduling hiccups (a
  // descheduled logger stamps dozens of ticks with one time); played back
  // as-is they arrive as one burst, which measures LCM queue sizes rather
  // than the controller's determinism.
  std::map<int64_t, std::pair<int32_t, int32_t>> recorded;
  const std::string sensors = dir + "/sensors.lcmlog";
  {
    lcm::LogFile log(out + "/run.lcmlog", "r");
    ASSERT_TRUE(log.good());
    lcm::LogFile w(sensors, "w");
    ASSERT_TRUE(w.good());
    int64_t n = 0, t0 = -1, last_tick = -1, within = 0;
    while (const lcm::LogEvent* ev = log.readNextEvent()) {
      if (t0 < 0) t0 = ev->timestamp;
      if (ev->channel == "WHEEL_CMD") {
        echorig::wheel_cmd_t m;
        ASSERT_EQ(m.decode(ev->data, 0, ev->datalen), ev->datalen);
        recorded[m.tick] = {m.left_pulse_us, m.right_pulse_us};
      } else if (ev->channel == "SONAR" || ev->channel == "COMPASS" ||
                 ev->channel == "ENCODERS") {
        // utime (int64) and tick (int64) follow the 8-byte fingerprint
        ASSERT_GE(ev->datalen, 24);
        const auto* b = static_cast<const uint8_t*>(ev->data) + 16;
        int64_t tick = 0;
        for (int i = 0; i < 8; ++i) tick = (tick << 8) | b[i];
        within = tick == last_tick ? within + 1 : 0;
        last_tick = tick;
        lcm::LogEvent e = *ev;
        e.eventnum = n++;
        e.timestamp = t0 + tick * 5000 + within * 10;
        ASSERT_EQ(w.writeEvent(&e), 0);
      } else if (ev->channel == "MISSION") {
        // The controller's first step waits for the run's MISSION.
        lcm::LogEvent e = *ev;
        e.eventnum = n++;
        e.timestamp = t0 + std::max<int64_t>(last_tick, 0) * 5000 + within * 10;
        ASSERT_EQ(w.writeEvent(&e), 0);
      }
    }
  }
  ASSERT_GT(recorded.size(), 50u);

  // A fresh controller on another port, fed only the MISSION and the sensor
  // channels. If it misses sensor messages (a transport loss on an
  // overloaded machine: the controller then answers fewer ticks, and its
  // state would diverge) the
  // replay is repeated, up to 3 attempts; a complete replay must match.
  const std::string url2 = url_for(17811);
  lcm::LCM lcm(url2);
  ASSERT_TRUE(lcm.good());
  CmdSink sink;
  lcm.subscribe("WHEEL_CMD", &CmdSink::on, &sink)->setQueueCapacity(0);
  std::string last_failure;
  int attempt = 0;
  for (; attempt < 3; ++attempt) {
    sink.cmds.clear();
    Supervisor sup;
    const std::string clog = dir + "/controller" + std::to_string(attempt) + ".log";
    const pid_t cpid = sup.spawn({"controller", {ECHORIG_CONTROLLER_BIN, scen, "--lcm-url", url2},
                                  clog, {}});
    for (int i = 0; i < 1000 && !echorig::run::process_has_udp_port(cpid, 17811); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    sup.spawn({"player",
               {ECHORIG_LCM_LOGPLAYER, "--speed=1", "--regexp=^(MISSION|SONAR|COMPASS|ENCODERS)$",
                "--lcm-url=" + url2, sensors},
               dir + "/player.log", {}});
    const auto t0 = std::chrono::steady_clock::now();
    while (sup.running("player") &&
           std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120)) {
      lcm.handleTimeout(20);
      sup.poll();
    }
    // collect the stragglers
    const auto t1 = std::chrono::steady_clock::now();
    while (sink.cmds.size() < recorded.size() &&
           std::chrono::steady_clock::now() - t1 < std::chrono::seconds(2)) {
      lcm.handleTimeout(20);
    }
    sup.stop_all(2.0);
    if (sink.cmds.size() == recorded.size()) break;
    std::string missing;
    int shown = 0;
    for (const auto& [tick, lr] : recorded) {
      if (!sink.cmds.count(tick) && shown++ < 20) missing += std::to_string(tick) + " ";
    }
    last_failure = "replayed " + std::to_string(sink.cmds.size()) + " of " +
                   std::to_string(recorded.size()) + " commands; first missing ticks: " + missing +
                   "\n" + slurp(clog);
    std::cerr << "replay attempt " << attempt + 1 << ": " << last_failure << "\n";
  }
  ASSERT_LT(attempt, 3) << last_failure;
  int diffs = 0;
  for (const auto& [tick, lr] : recorded) {
    auto it = sink.cmds.find(tick);
    ASSERT_NE(it, sink.cmds.end()) << "no replayed command for tick " << tick;
    if (it->second != lr) {
      if (++diffs <= 5) {
        ADD_FAILURE() << "tick " << tick << ": recorded " << lr.first << "/" << lr.second
                      << ", replayed " << it->second.first << "/" << it->second.second;
      }
    }
  }
  EXPECT_EQ(diffs, 0);
}

// ---------------------------------------------------------------- Ctrl-C
TEST(RunSignals, SigintMidRunStopsEverythingAndWritesOutputs) {
  ScopedDir scoped;
  const std::string& dir = scoped.path;
  const std::string out = dir + "/out";
  Supervisor sup;
  const pid_t pid = sup.spawn({"echorig",
                               {kEchorig, "run", kScenarios + "/paper-hexagon.yaml", "--out", out,
                                "--lcm-url", url_for(17812), "--mode", "realtime"},
                               dir + "/e.log", {}});
  // Wait until the run is under way (the logger has recorded some ticks).
  const auto t0 = std::chrono::steady_clock::now();
  while (file_size(out + "/run.lcmlog") < 4000 &&
         std::chrono::steady_clock::now() - t0 < std::chrono::seconds(20)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(800));
  ASSERT_TRUE(sup.running("echorig"));
  ASSERT_FALSE(processes_mentioning(out).empty()) << "the children should be running";
  ::kill(pid, SIGINT);
  ASSERT_TRUE(sup.wait_exit("echorig", 20.0));
  const auto info = sup.exit_info("echorig");
  ASSERT_TRUE(info && info->exited);
  EXPECT_NE(info->code, 0);
  EXPECT_TRUE(processes_mentioning(out).empty());
  EXPECT_TRUE(processes_mentioning(url_for(17812).substr(7, 20)).empty());
  ASSERT_TRUE(exists(out + "/summary.json"));
  const auto s = nlohmann::json::parse(slurp(out + "/summary.json"));
  EXPECT_FALSE(s["success"].get<bool>());
  EXPECT_GT(s["ticks"].get<double>(), 0);
  EXPECT_GT(file_size(out + "/run.lcmlog"), 0);
  EXPECT_TRUE(exists(out + "/trajectory.svg"));
}

// ---------------------------------------------------------------- failures
TEST(RunFailures, ControllerDyingEarlyIsReported) {
  ScopedDir scoped;
  const std::string& dir = scoped.path;
  const std::string out = dir + "/out";
  const std::string fake = dir + "/fake-controller.sh";
  {
    std::ofstream f(fake);
    f << "#!/bin/sh\necho 'fake controller: giving up' >&2\nexit 1\n";
  }
  ::chmod(fake.c_str(), 0755);
  const auto r = run_echorig({"run", "--out", out, "--lcm-url", url_for(17813)}, dir + "/e.log",
                             {{"ECHORIG_CONTROLLER_BIN", fake}}, 30.0);
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("controller"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("giving up"), std::string::npos) << r.output;
  EXPECT_TRUE(processes_mentioning(out).empty());
}

TEST(RunFailures, ChildRejectingItsInputGivesExit2) {
  ScopedDir scoped;
  const std::string& dir = scoped.path;
  const std::string out = dir + "/out";
  const std::string fake = dir + "/fake-controller.sh";
  {
    std::ofstream f(fake);
    f << "#!/bin/sh\necho 'fake controller: bad scenario' >&2\nexit 2\n";
  }
  ::chmod(fake.c_str(), 0755);
  const auto r = run_echorig({"run", "--out", out, "--lcm-url", url_for(17814)}, dir + "/e.log",
                             {{"ECHORIG_CONTROLLER_BIN", fake}}, 30.0);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(processes_mentioning(out).empty());
}

TEST(RunFailures, SilentControllerIsDetectedNotWaitedOut) {
  // A "controller" that subscribes (binds the port) but never answers: the
  // lockstep sim would time out tick after tick for the whole duration.
  ScopedDir scoped;
  const std::string& dir = scoped.path;
  const std::string out = dir + "/out";
  const std::string fake = dir + "/silent-controller.sh";
  {
    std::ofstream f(fake);
    f << "#!/bin/sh\nfor a; do case \"$a\" in udpm://*) url=\"$a\";; esac; done\n"
      << "exec " << ECHORIG_LCM_LOGGER << " -q -f --lcm-url=\"$url\" " << dir << "/silent.lcmlog\n";
  }
  ::chmod(fake.c_str(), 0755);
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = run_echorig({"run", "--out", out, "--lcm-url", url_for(17815), "--stall-timeout", "1.5"},
                             dir + "/e.log", {{"ECHORIG_CONTROLLER_BIN", fake}}, 60.0);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("no WHEEL_CMD"), std::string::npos) << r.output;
  EXPECT_LT(took, 20.0);
  const auto s = nlohmann::json::parse(slurp(out + "/summary.json"));
  EXPECT_FALSE(s["success"].get<bool>());
  EXPECT_TRUE(processes_mentioning(out).empty());
}

TEST(RunFailures, ForeignRunFinishedIsNotTakenAsTheResult) {
  // Another run's sim on the same URL says RUN_FINISHED while ours (real
  // time) keeps running: echorig must not report that as the end of its
  // own run.
  ScopedDir scoped;
  const std::string& dir = scoped.path;
  const std::string out = dir + "/out";
  const std::string url = url_for(17816);
  std::thread intruder([&] {
    lcm::LCM lcm(url);
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));
    echorig::sim_event_t ev{};
    ev.type = echorig::sim_event_t::RUN_FINISHED;
    ev.tick = 826;
    ev.utime = 82600000;
    ev.detail = "target";
    for (int i = 0; i < 3; ++i) {
      lcm.publish("SIM_EVENT", &ev);
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  });
  // 5 s of real time: the controllers follow their own run only, so the
  // intruder's RUN_FINISHED ends nothing.
  const std::string scn = dir + "/short.yaml";
  std::ofstream(scn) << "name: short\nsim: {duration: 5.0}\n";
  const auto r = run_echorig({"run", scn, "--out", out, "--lcm-url", url, "--mode", "realtime"},
                             dir + "/e.log", {}, 60.0);
  intruder.join();
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("another run"), std::string::npos) << r.output;
  const auto s = nlohmann::json::parse(slurp(out + "/summary.json"));
  EXPECT_FALSE(s["success"].get<bool>());
  EXPECT_TRUE(processes_mentioning(out).empty());
}

TEST(RunBadInput, MissingScenarioFileIsExit2) {
  ScopedDir scoped;
  const std::string& dir = scoped.path;
  const auto r = run_echorig({"run", dir + "/no-such.yaml", "--out", dir + "/out"}, dir + "/e.log");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("no-such.yaml"), std::string::npos) << r.output;
  EXPECT_FALSE(exists(dir + "/out")) << "nothing may start on bad input";
}

TEST(RunBadInput, InvalidScenarioIsExit2WithTheKey) {
  ScopedDir scoped;
  const std::string& dir = scoped.path;
  const std::string bad = dir + "/bad.yaml";
  {
    std::ofstream f(bad);
    f << "name: bad\ntarget:\n  radius: -1.0\n";
  }
  const auto r = run_echorig({"run", bad, "--out", dir + "/out"}, dir + "/e.log");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("radius"), std::string::npos) << r.output;
  EXPECT_FALSE(exists(dir + "/out/summary.json"));
}

TEST(RunBadInput, BadFlagsAreExit2) {
  ScopedDir scoped;
  const std::string& dir = scoped.path;
  const std::vector<std::vector<std::string>> cases = {
      {"run", "--bogus"},
      {"run", "--controller", "quantum"},
      {"run", "--controller", "hil"},  // needs --port
      {"run", "--mode", "sometimes"},
      {"run", "--stall-timeout", "-1"},
      {"run", "--avr-speed", "max"},  // only with --controller firmware
      {"run", "--controller", "firmware", "--firmware", "/nonexistent/fw.elf"},
      {"run", "--baud", "fast"},
      {"run", "--out"},
      {"run", "a.yaml", "b.yaml"},
      {"fly"},
      {},
  };
  for (const auto& c : cases) {
    const auto r = run_echorig(c, dir + "/e.log", {}, 10.0);
    std::string joined;
    for (const auto& a : c) joined += a + " ";
    EXPECT_EQ(r.code, 2) << joined << "\n" << r.output;
  }
  EXPECT_EQ(run_echorig({"--help"}, dir + "/e.log").code, 0);
  EXPECT_EQ(run_echorig({"run", "--help"}, dir + "/e.log").code, 0);
  const auto v = run_echorig({"--version"}, dir + "/e.log");
  EXPECT_EQ(v.code, 0);
  EXPECT_NE(v.output.find("echorig "), std::string::npos);
}

}  // namespace


// ---------------------------------------------------------------- one run per URL
namespace {

// Publishes on `url` until stopped: another run's ROBOT_STATE and
// CONTROLLER_STATUS (run id 777, as a second run on the URL would send),
// and/or large messages on a channel that is no run's.
struct Intruder {
  std::atomic<bool> stop{false};
  std::thread th;
  Intruder(const std::string& url, bool other_run, bool flood) {
    th = std::thread([this, url, other_run, flood] {
      lcm::LCM lcm(url);
      const std::string junk(60 * 1024, 'j');
      int64_t k = 0;
      while (!stop) {
        if (other_run) {
          echorig::robot_state_t s{};
          s.tick = k % 800;
          s.utime = s.tick * 100000;
          s.run_id = 777;
          s.x = 99.0;
          s.left_pulse_us = s.right_pulse_us = 1500;
          lcm.publish("ROBOT_STATE", &s);
          echorig::controller_status_t c{};
          c.tick = s.tick;
          c.run_id = 777;
          c.step = 2;
          lcm.publish("CONTROLLER_STATUS", &c);
        }
        if (flood) lcm.publish("SOMEONE_ELSES_CAMERA", junk.data(), static_cast<unsigned>(junk.size()));
        ++k;
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
    });
  }
  ~Intruder() {
    stop = true;
    th.join();
  }
};

}  // namespace

TEST(RunOneUrl, AnotherRunsMessagesAreIgnoredCountedAndReported) {
  ScopedDir scoped;
  const std::string& dir = scoped.path;
  const std::string out = dir + "/out";
  Result r;
  {
    Intruder other(url_for(17830), /*other_run=*/true, /*flood=*/false);
    std::this_thread::sleep_for(std::chrono::milliseconds(200));  // on the URL before the run
    r = run_echorig({"run", "--out", out, "--lcm-url", url_for(17830)}, dir + "/e.log");
  }
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("another run is on LCM URL"), std::string::npos) << r.output;
  const auto s = nlohmann::json::parse(slurp(out + "/summary.json"));
  EXPECT_FALSE(s["success"].get<bool>());
  EXPECT_GT(s["foreign_messages"].get<int64_t>(), 0);
  EXPECT_EQ(s["other_run_ids"], nlohmann::json::array({777}));
  // Nothing of the other run in the record: its ticks would have x = 99.
  const std::string csv = slurp(out + "/trajectory.csv");
  EXPECT_EQ(csv.find(",99.0,"), std::string::npos);
  EXPECT_EQ(s["ticks"].get<int64_t>(), static_cast<int64_t>(std::count(csv.begin(), csv.end(), '\n')) - 1);
  // The other run says "Step 2" at every tick it sends.
  EXPECT_LT(s["ticks_in_step"][2].get<int64_t>(), s["ticks"].get<int64_t>() / 2);
  EXPECT_GT(s["ticks_in_step"][3].get<int64_t>(), 0);
}

// A flood buffered for even a second would be hundreds of MB; the limit
// leaves room for one batch of the recorder's receive buffer, and for the
// shadow memory and quarantine of AddressSanitizer, which roughly double a
// process's resident size.
#if defined(__SANITIZE_ADDRESS__)
constexpr long kFloodRssLimitKb = 160 * 1024;
#else
constexpr long kFloodRssLimitKb = 80 * 1024;
#endif

TEST(RunOneUrl, AFloodOnAnUnrelatedChannelIsNeitherBufferedNorRecorded) {
  ScopedDir scoped;
  const std::string& dir = scoped.path;
  const std::string out = dir + "/out";
  Result r;
  {
    Intruder flood(url_for(17831), /*other_run=*/false, /*flood=*/true);
    std::this_thread::sleep_for(std::chrono::milliseconds(200));  // flooding before the run
    r = run_echorig({"run", "--out", out, "--lcm-url", url_for(17831)}, dir + "/e.log");
  }
  // The flood (60 MB/s) can overrun the recorder's socket buffer on a busy
  // machine: the run must then say what it lost, never claim a result it did
  // not see. The sim and the controller re-send in lockstep, so the run itself
  // is the run alone either way.
  const auto s = nlohmann::json::parse(slurp(out + "/summary.json"));
  if (r.code != 0) {
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_FALSE(s["success"].get<bool>());
    EXPECT_GT(s["missing_state_ticks"].get<int64_t>(), 0) << r.output;
  }
  const auto solo = run_echorig({"run", "--out", dir + "/solo", "--lcm-url", url_for(17839)},
                                dir + "/solo.log");
  ASSERT_EQ(solo.code, 0) << solo.output;
  EXPECT_EQ(slurp(out + "/sim_state.csv"), slurp(dir + "/solo/sim_state.csv"));
  // The paper scenario's own record is ~0.5 MB; every 60 KB datagram of the
  // flood recorded would add up to far more.
  EXPECT_LT(file_size(out + "/run.lcmlog"), 2 * 1024 * 1024);
  struct rusage ru {};
  ASSERT_EQ(::getrusage(RUSAGE_CHILDREN, &ru), 0);
  EXPECT_LT(ru.ru_maxrss, kFloodRssLimitKb) << "KB: the largest of echorig and its children";
}

// Two whole runs started together on one URL: each either succeeds or fails
// saying another run is on the URL -- never a "success" made of both runs'
// ticks -- and each drives the trajectory of a run alone.
TEST(RunOneUrl, TwoRunsAtOnceNeverMix) {
  ScopedDir scoped;
  const std::string& dir = scoped.path;
  const auto solo = run_echorig({"run", "--out", dir + "/solo", "--lcm-url", url_for(17837)},
                                dir + "/solo.log");
  ASSERT_EQ(solo.code, 0) << solo.output;
  const std::string alone = slurp(dir + "/solo/trajectory.csv");
  ASSERT_GT(alone.size(), 1000u);

  Supervisor sup;
  for (const char* who : {"a", "b"}) {
    sup.spawn({who,
               {kEchorig, "run", "--out", dir + "/" + who, "--lcm-url", url_for(17838)},
               dir + "/" + who + ".log",
               {}});
  }
  int failed_saying_so = 0;
  for (const char* who : {"a", "b"}) {
    ASSERT_TRUE(sup.wait_exit(who, 150.0)) << who;
    const auto info = sup.exit_info(who);
    ASSERT_TRUE(info && info->exited) << who;
    const std::string log = slurp(dir + "/" + who + ".log");
    const auto s = nlohmann::json::parse(slurp(dir + "/" + who + "/summary.json"));
    // Each run follows its own run id, so even a run that fails for the
    // company on its URL drove exactly the solo trajectory.
    EXPECT_EQ(slurp(dir + "/" + who + "/trajectory.csv"), alone) << who << ": mixed\n" << log;
    if (info->code == 0) {
      EXPECT_TRUE(s["success"].get<bool>()) << who;
    } else {
      EXPECT_EQ(info->code, 1) << who << "\n" << log;
      EXPECT_FALSE(s["success"].get<bool>()) << who;
      EXPECT_NE(log.find("another run is on LCM URL"), std::string::npos) << who << "\n" << log;
      ++failed_saying_so;
    }
  }
  // Runs that both succeeded cannot have overlapped: neither heard the other.
  if (failed_saying_so == 0) {
    for (const char* who : {"a", "b"}) {
      const auto s = nlohmann::json::parse(slurp(dir + "/" + who + "/summary.json"));
      EXPECT_EQ(s["foreign_messages"].get<int64_t>(), 0) << who;
    }
  }
  EXPECT_TRUE(processes_mentioning(url_for(17838).substr(7, 20)).empty());
}

TEST(RunOutput, AScenarioNameIsNeverAPath) {
  ScopedDir scoped;
  const std::string& dir = scoped.path;
  ASSERT_EQ(::mkdir((dir + "/a").c_str(), 0755), 0);
  ASSERT_EQ(::mkdir((dir + "/a/b").c_str(), 0755), 0);
  int n = 0;
  for (const char* name : {"../../escaped", "/tmp/absolute-escape", ".hidden", "a/b"}) {
    const std::string file = dir + "/s" + std::to_string(n++) + ".yaml";
    {
      std::ofstream f(file);
      f << "name: \"" << name << "\"\n";
    }
    // echorig run FILE without --out, from dir/a/b: out/<name> would escape.
    Supervisor sup;
    sup.spawn({"echorig",
               {"/bin/sh", "-c",
                "cd '" + dir + "/a/b' && exec '" + kEchorig + "' run '" + file + "' --lcm-url '" +
                    url_for(17832) + "'"},
               dir + "/e.log",
               {}});
    ASSERT_TRUE(sup.wait_exit("echorig", 30.0));
    const auto info = sup.exit_info("echorig");
    ASSERT_TRUE(info && info->exited);
    EXPECT_EQ(info->code, 2) << name << "\n" << slurp(dir + "/e.log");
  }
  EXPECT_FALSE(exists(dir + "/escaped"));
  EXPECT_FALSE(exists("/tmp/absolute-escape"));
}

TEST(RunFailures, AKilledControllerStillGivesTheSimsOwnRunningTime) {
  // The controller is killed 2 s into a real-time run: the summary's
  // real-time factor must come from the time the sim ran, not be made up.
  ScopedDir scoped;
  const std::string& dir = scoped.path;
  const std::string out = dir + "/out";
  const std::string fake = dir + "/short-lived-controller.sh";
  {
    std::ofstream f(fake);
    f << "#!/bin/sh\nexec timeout -s KILL 2 " << ECHORIG_CONTROLLER_BIN << " \"$@\"\n";
  }
  ::chmod(fake.c_str(), 0755);
  const auto r = run_echorig({"run", "--out", out, "--lcm-url", url_for(17833), "--mode", "realtime"},
                             dir + "/e.log", {{"ECHORIG_CONTROLLER_BIN", fake}}, 60.0);
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("controller ended"), std::string::npos) << r.output;
  const auto s = nlohmann::json::parse(slurp(out + "/summary.json"));
  const double sim_wall = s["sim_wall_time_s"].get<double>();
  EXPECT_GT(sim_wall, 0.5);
  EXPECT_NEAR(s["real_time_factor"].get<double>(), s["sim_time_s"].get<double>() / sim_wall, 0.02);
}

// ---------------------------------------------------------------- --controller-cmd
TEST(RunExternal, AnyProgramAsTheControllerGivesTheUsualOutputs) {
  ScopedDir scoped;
  const std::string& dir = scoped.path;
  const std::string scen = kScenarios + "/paper-hexagon.yaml";
  // The native controller run as an outside program: it finds the URL in
  // LCM_DEFAULT_URL like any LCM program; the trajectory must be the native
  // run's, byte for byte.
  const std::string cmd = "env > " + dir + "/env.txt; exec " + ECHORIG_CONTROLLER_BIN + " " + scen;
  const auto ext = run_echorig({"run", scen, "--out", dir + "/ext", "--lcm-url", url_for(17834),
                                "--controller-cmd", cmd},
                               dir + "/e1.log");
  ASSERT_EQ(ext.code, 0) << ext.output;
  const auto nat = run_echorig({"run", scen, "--out", dir + "/nat", "--lcm-url", url_for(17835)},
                               dir + "/e2.log");
  ASSERT_EQ(nat.code, 0) << nat.output;
  const auto s = nlohmann::json::parse(slurp(dir + "/ext/summary.json"));
  EXPECT_EQ(s["controller"].get<std::string>(), "external");
  EXPECT_EQ(s["controller_command"].get<std::string>(), cmd);
  EXPECT_TRUE(s["success"].get<bool>());
  EXPECT_EQ(slurp(dir + "/ext/trajectory.csv"), slurp(dir + "/nat/trajectory.csv"));
  EXPECT_TRUE(exists(dir + "/ext/trajectory.svg"));
  EXPECT_GT(file_size(dir + "/ext/run.lcmlog"), 1000);
  EXPECT_TRUE(exists(dir + "/ext/controller.log"));
  EXPECT_NE(slurp(dir + "/env.txt").find("LCM_DEFAULT_URL=" + url_for(17834)), std::string::npos);
}

TEST(RunExternal, ItsDeathIsReportedLikeOurControllers) {
  ScopedDir scoped;
  const std::string& dir = scoped.path;
  const std::string out = dir + "/out";
  const auto r = run_echorig({"run", "--out", out, "--lcm-url", url_for(17836), "--controller-cmd",
                              "echo 'external: cannot go on' >&2; exit 3"},
                             dir + "/e.log", {}, 30.0);
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("controller ended"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("cannot go on"), std::string::npos) << r.output;
  EXPECT_NE(slurp(out + "/controller.log").find("cannot go on"), std::string::npos);
  const auto s = nlohmann::json::parse(slurp(out + "/summary.json"));
  EXPECT_EQ(s["controller"].get<std::string>(), "external");
  EXPECT_FALSE(s["success"].get<bool>());
  EXPECT_TRUE(processes_mentioning(out).empty());
}
