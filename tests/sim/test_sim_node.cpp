// SimNode and ControllerNode in-process on a fake bus and a fake clock: the
// lockstep contract, re-sends, the give-up, real-time command timeouts and
// run identity. Deterministic: no sockets, no threads, no real time.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "echorig/control/core_io.hpp"
#include "node_bus.hpp"

namespace echorig {
namespace {

using echorig_test::NodeBus;
namespace bb = echorig::bridge;

Scenario short_paper(double duration_s) {
  Scenario s = default_scenario();
  s.sim.duration = duration_s;
  return s;
}

controller::ControllerNodeConfig ctl_config(const Scenario& s, int64_t run_id) {
  return controller::ControllerNodeConfig{run_id, s.controller.sensor_timeout_s,
                                          s.sim.mode == SimMode::Lockstep,
                                          s.controller.target_heading_deg,
                                          s.sim.control_period, std::nullopt};
}

std::string csv_of(const std::vector<RobotState>& states) {
  std::string out = sim::state_csv_header();
  for (const auto& s : states) out += sim::state_csv_row(s);
  return out;
}

// The paper scenario, one sim and one controller, nothing in the way.
std::string solo_csv(const Scenario& scn, int64_t run_id) {
  sim::SimNode s(scn, sim::SimNodeConfig{run_id, 0.1, 30.0});
  controller::ControllerNode c(to_core_params(scn), ctl_config(scn, 0));
  NodeBus bus;
  bus.sims = {&s};
  bus.controllers = {&c};
  s.start(bus.now_us);
  bus.pump();
  EXPECT_TRUE(s.finished());
  EXPECT_FALSE(s.failed());
  return csv_of(bus.states.at(0));
}

std::vector<bb::InRun<SimEvent>> events_in(const std::vector<bb::Datagram>& log) {
  std::vector<bb::InRun<SimEvent>> out;
  for (const auto& g : log)
    if (g.channel == bb::kChannelSimEvent)
      if (auto e = bb::decode_sim_event(g.data.data(), g.data.size())) out.push_back(*e);
  return out;
}

TEST(SimNodeLockstep, TheWholePaperRunAnswersEveryTickAndReachesTheTarget) {
  const Scenario scn = default_scenario();
  sim::SimNode s(scn, sim::SimNodeConfig{77, 0.1, 30.0});
  controller::ControllerNode c(to_core_params(scn), ctl_config(scn, 0));
  NodeBus bus;
  bus.sims = {&s};
  bus.controllers = {&c};
  s.start(0);
  // MISSION first, then tick 0's state and sensors.
  ASSERT_FALSE(bus.log.size());
  bus.pump();
  ASSERT_GE(bus.log.size(), 5u);
  EXPECT_EQ(bus.log[0].channel, "MISSION");
  EXPECT_EQ(bus.log[1].channel, "ROBOT_STATE");
  EXPECT_EQ(bus.log[2].channel, "SONAR");
  EXPECT_TRUE(s.finished());
  EXPECT_EQ(s.finish_reason(), "target");
  EXPECT_EQ(c.run_id(), 77);
  EXPECT_TRUE(c.finished());
  EXPECT_TRUE(c.counters().mission_seen);
  EXPECT_FALSE(c.counters().mission_mismatch);
  EXPECT_EQ(c.counters().answered, static_cast<uint64_t>(s.world().tick()));
  EXPECT_EQ(s.counters().resends, 0u);
  // Every message of the run carries its run id.
  for (const auto& g : bus.log) {
    const auto d = bb::decode_any(g.channel, g.data.data(), g.data.size());
    ASSERT_TRUE(d) << g.channel << ": " << d.error;
    EXPECT_EQ(bb::run_id_of(*d), 77) << g.channel;
  }
  EXPECT_EQ(events_in(bus.log).back().msg.type, SimEventType::RunFinished);
}

TEST(SimNodeLockstep, AnUnansweredTickIsResentIdenticallyWithItsMission) {
  sim::SimNode s(short_paper(1.0), sim::SimNodeConfig{5, 0.1, 30.0});
  NodeBus bus;
  bus.sims = {&s};
  s.start(0);
  bus.pump();
  const std::vector<bb::Datagram> first = bus.log;
  ASSERT_EQ(first.size(), 5u);  // MISSION, ROBOT_STATE, SONAR, COMPASS, ENCODERS
  bus.advance(99000);
  EXPECT_EQ(bus.log.size(), 5u);  // nothing before 100 ms
  bus.advance(1000);
  ASSERT_EQ(bus.log.size(), 9u);
  EXPECT_EQ(bus.log[5].channel, "MISSION");
  EXPECT_EQ(bus.log[5].data, first[0].data);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(bus.log[6 + i].data, first[2 + i].data);
  EXPECT_EQ(s.counters().resends, 1u);
  EXPECT_EQ(s.world().tick(), 0);
}

TEST(SimNodeLockstep, NoAnswerForTheGiveUpEndsTheRunAsFailedNeverAsAStop) {
  sim::SimNode s(short_paper(1.0), sim::SimNodeConfig{5, 0.1, 3.0});
  NodeBus bus;
  bus.sims = {&s};
  s.start(0);
  bus.pump();
  bus.advance(2990000, 10000);
  EXPECT_FALSE(s.finished());
  EXPECT_TRUE(events_in(bus.log).empty());  // no COMMAND_TIMEOUT in lockstep
  bus.advance(20000, 10000);
  ASSERT_TRUE(s.finished());
  EXPECT_TRUE(s.failed());
  EXPECT_EQ(s.finish_reason(), "give-up");
  const auto ev = events_in(bus.log);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].msg.type, SimEventType::RunFinished);
  EXPECT_EQ(ev[0].msg.detail, "give-up");
  EXPECT_GE(s.counters().resends, 29u);
}

TEST(SimNodeLockstep, AStalledControllerOrALateOneDoesNotChangeTheTrajectory) {
  const Scenario scn = short_paper(20.0);
  const std::string solo = solo_csv(scn, 9);
  // The controller's answers are held for 2.5 s at tick 50 (SIGSTOP), and the
  // controller joins 1.5 s after the sim started.
  sim::SimNode s(scn, sim::SimNodeConfig{9, 0.1, 30.0});
  controller::ControllerNode c(to_core_params(scn), ctl_config(scn, 0));
  NodeBus bus;
  bus.sims = {&s};
  s.start(0);
  bus.pump();
  bus.advance(1500000);
  bus.controllers = {&c};
  bool paused = false;
  bus.filter = [&](const bb::Datagram& g) {
    if (g.channel == bb::kChannelControllerStatus) return !paused;
    if (g.channel != bb::kChannelWheelCmd) return true;
    const auto w = bb::decode_wheel_cmd(g.data.data(), g.data.size());
    if (w && w->msg.tick == 50) paused = true;
    return !paused;
  };
  bus.advance(100000);  // the next re-send reaches the controller
  ASSERT_TRUE(paused);
  bus.advance(2500000);
  EXPECT_GT(bus.held(), 10u);  // it re-answered the re-sent tick 50
  paused = false;
  bus.release();
  while (!s.finished()) bus.advance(1000);
  EXPECT_FALSE(s.failed());
  EXPECT_GE(s.counters().resends, 35u);
  EXPECT_GT(c.counters().reanswered, 10u);
  EXPECT_EQ(csv_of(bus.states.at(0)), solo);
  for (const auto& e : events_in(bus.log)) EXPECT_NE(e.msg.type, SimEventType::CommandTimeout);
}

TEST(SimNodeRealtime, SilenceStopsTheServosAndCommandsResumeThem) {
  Scenario scn = short_paper(2.0);
  scn.sim.mode = SimMode::Realtime;
  scn.sim.command_timeout_s = 0.3;
  sim::SimNode s(scn, sim::SimNodeConfig{3, 0.1, 30.0});
  controller::ControllerNode c(to_core_params(scn), ctl_config(scn, 3));
  NodeBus bus;
  bus.sims = {&s};
  bus.controllers = {&c};
  bool silent = false;
  bus.filter = [&](const bb::Datagram& g) { return g.channel != bb::kChannelWheelCmd || !silent; };
  s.start(0);
  bus.pump();
  bus.advance(500000);
  silent = true;
  bus.advance(600000);
  silent = false;
  while (!s.finished()) bus.advance(1000);
  EXPECT_EQ(s.finish_reason(), "duration");
  EXPECT_EQ(s.counters().timeouts, 1);
  int timeouts = 0, resumed = 0;
  for (const auto& e : events_in(bus.log)) {
    timeouts += e.msg.type == SimEventType::CommandTimeout;
    resumed += e.msg.type == SimEventType::CommandResumed;
  }
  EXPECT_EQ(timeouts, 1);
  EXPECT_EQ(resumed, 1);
  bool stopped_seen = false;
  for (const auto& st : bus.states.at(0))
    if (st.tick > 8 && st.tick < 11)
      stopped_seen = stopped_seen || (st.applied.left_pulse_us == 1500);
  EXPECT_TRUE(stopped_seen);
}

TEST(RunIdentity, TwoRunsWithTheirOwnIdsOnOneBusEachMatchTheirSoloRun) {
  const Scenario scn = short_paper(15.0);
  Scenario other = scn;
  other.start.x = 0.3;  // a different trajectory, so mixing would show
  const std::string solo_a = solo_csv(scn, 1), solo_b = solo_csv(other, 2);
  ASSERT_NE(solo_a, solo_b);
  sim::SimNode a(scn, sim::SimNodeConfig{1, 0.1, 30.0});
  sim::SimNode b(other, sim::SimNodeConfig{2, 0.1, 30.0});
  controller::ControllerNode ca(to_core_params(scn), ctl_config(scn, 1));
  controller::ControllerNode cb(to_core_params(other), ctl_config(other, 2));
  NodeBus bus;
  bus.sims = {&a, &b};
  bus.controllers = {&ca, &cb};
  b.start(0);
  a.start(0);
  while (!bus.all_sims_finished()) bus.advance(1000);
  EXPECT_EQ(csv_of(bus.states.at(0)), solo_a);
  EXPECT_EQ(csv_of(bus.states.at(1)), solo_b);
  EXPECT_GT(a.counters().other_run, 0u);
  EXPECT_EQ(a.counters().other_run_id, 2);
  EXPECT_GT(ca.counters().other_run, 0u);
}

TEST(RunIdentity, ControllersWithoutIdsNeverMixRuns) {
  // Both controllers follow the first MISSION they see (run 1); run 2 gets no
  // answers: it fails, saying another run is on the URL; run 1 is unchanged.
  const Scenario scn = short_paper(10.0);
  const std::string solo = solo_csv(scn, 1);
  sim::SimNode a(scn, sim::SimNodeConfig{1, 0.1, 30.0});
  sim::SimNode b(scn, sim::SimNodeConfig{2, 0.1, 2.0});
  controller::ControllerNode c1(to_core_params(scn), ctl_config(scn, 0));
  controller::ControllerNode c2(to_core_params(scn), ctl_config(scn, 0));
  NodeBus bus;
  bus.sims = {&a, &b};
  bus.controllers = {&c1, &c2};
  a.start(0);
  b.start(0);
  while (!bus.all_sims_finished()) bus.advance(10000, 10000);
  EXPECT_EQ(csv_of(bus.states.at(0)), solo);
  EXPECT_FALSE(a.failed());
  EXPECT_TRUE(b.failed());
  EXPECT_EQ(b.counters().other_run_id, 1);
  bool said_so = false;
  for (const auto& l : bus.logs)
    said_so = said_so || (l.level == bb::LogLine::Error &&
                          l.text.find("another run, run id 1, is on this LCM URL") !=
                              std::string::npos);
  EXPECT_TRUE(said_so);
  EXPECT_EQ(c1.run_id(), 1);
  EXPECT_EQ(c2.run_id(), 1);
}

TEST(ControllerNode, AMismatchedMissionIsReported) {
  const Scenario scn = short_paper(1.0);
  Scenario mine = scn;
  mine.controller.target_heading_deg = 45.0;
  sim::SimNode s(scn, sim::SimNodeConfig{4, 0.1, 30.0});
  controller::ControllerNode c(to_core_params(mine), ctl_config(mine, 0));
  s.start(0);
  bb::Outbox o = s.take_outbox();
  for (const auto& g : o.datagrams) c.on_message(g.channel, g.data.data(), g.data.size(), 0);
  EXPECT_TRUE(c.counters().mission_mismatch);
  const bb::Outbox out = c.take_outbox();
  bool warned = false;
  for (const auto& l : out.logs)
    warned = warned || l.text.find("target azimuth 0.000 deg (mine 45.000 deg)") != std::string::npos;
  EXPECT_TRUE(warned);
}

TEST(ControllerNode, WhereToGoComesFromTheMission) {
  // The controller's own scenario says the target is elsewhere (azimuth 45,
  // target east): following the run's MISSION, it drives the run exactly as
  // a controller given the sim's scenario does.
  const Scenario scn = short_paper(40.0);
  const std::string solo = solo_csv(scn, 5);
  Scenario mine = scn;
  mine.controller.target_heading_deg = 45.0;
  mine.target.center = Vec2{1.0, 0.0};
  sim::SimNode s(scn, sim::SimNodeConfig{5, 0.1, 30.0});
  controller::ControllerNodeConfig cfg = ctl_config(mine, 0);
  cfg.scenario = mine;
  controller::ControllerNode c(to_core_params(mine), cfg);
  NodeBus bus;
  bus.sims = {&s};
  bus.controllers = {&c};
  s.start(0);
  while (!bus.all_sims_finished()) bus.advance(1000);
  EXPECT_TRUE(c.counters().mission_applied);
  EXPECT_TRUE(c.counters().mission_mismatch);
  EXPECT_EQ(csv_of(bus.states.at(0)), solo);
}

TEST(ControllerNode, InLockstepTheFirstTickWaitsForTheMission) {
  const Scenario scn = short_paper(1.0);
  Scenario mine = scn;
  mine.controller.target_heading_deg = 45.0;
  sim::SimNode s(scn, sim::SimNodeConfig{6, 0.1, 30.0});
  controller::ControllerNodeConfig cfg = ctl_config(mine, 0);
  cfg.scenario = mine;
  controller::ControllerNode c(to_core_params(mine), cfg);
  s.start(0);
  std::vector<bb::Datagram> mission;
  for (const auto& g : s.take_outbox().datagrams) {
    if (g.channel == bb::kChannelMission) mission.push_back(g);
    else c.on_message(g.channel, g.data.data(), g.data.size(), 0);
  }
  ASSERT_EQ(mission.size(), 1u);
  EXPECT_EQ(c.counters().answered, 0u) << "stepped before the MISSION";
  EXPECT_TRUE(c.take_outbox().datagrams.empty());
  c.on_message(mission[0].channel, mission[0].data.data(), mission[0].data.size(), 0);
  EXPECT_EQ(c.counters().answered, 1u);
  EXPECT_TRUE(c.counters().mission_applied);
  bool answered_tick0 = false;
  for (const auto& g : c.take_outbox().datagrams) {
    if (g.channel != bb::kChannelWheelCmd) continue;
    const auto w = bb::decode_wheel_cmd(g.data.data(), g.data.size());
    answered_tick0 = w && w->msg.tick == 0 && w->run_id == 6;
  }
  EXPECT_TRUE(answered_tick0);
}

TEST(ControllerNode, AMissionWithoutValidParametersIsIgnoredAndSaid) {
  const Scenario scn = short_paper(1.0);
  sim::SimNode s(scn, sim::SimNodeConfig{7, 0.1, 30.0});
  controller::ControllerNodeConfig cfg = ctl_config(scn, 0);
  cfg.scenario = scn;
  controller::ControllerNode c(to_core_params(scn), cfg);
  s.start(0);
  for (const auto& g : s.take_outbox().datagrams) {
    if (g.channel != bb::kChannelMission) continue;
    auto m = bb::decode_mission(g.data.data(), g.data.size());
    ASSERT_TRUE(m);
    bb::Mission bad = m->msg;
    bad.wheel_radius_m = 1e6;  // a valid message, but no robot has such a wheel
    const bb::Datagram d = bb::to_datagram(7, bad);
    c.on_message(d.channel, d.data.data(), d.data.size(), 0);
  }
  EXPECT_FALSE(c.counters().mission_applied);
  bool said = false;
  for (const auto& l : c.take_outbox().logs)
    said = said || l.text.find("gives no valid parameters") != std::string::npos;
  EXPECT_TRUE(said);
}

}  // namespace
}  // namespace echorig
