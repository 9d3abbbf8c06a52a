// Bounded LCM fuzz: for every channel, a fixed-seed stream of random and
// mutated datagrams (>= 100,000 per channel) into every decoder and into the
// nodes this repository owns (SimNode, ControllerNode), in-process. Nothing
// may crash or throw, and afterwards each node still answers the next valid
// tick (no wedge). Then the hand-made worst cases (string lengths 0, -1,
// INT32_MIN; negative and oversized array counts) through a real LCM
// subscription on a private URL.
#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>
#include <lcm/lcm.h>

#include <unistd.h>

#include <climits>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "echorig/control/core_io.hpp"
#include "node_bus.hpp"

namespace echorig {
namespace {

namespace bb = echorig::bridge;
constexpr int64_t kRun = 4242;
constexpr int kPerChannel = 100000;

// One valid message of each channel, of run kRun, of tick `tick`.
bb::Datagram valid_of(const std::string& ch, int64_t tick) {
  SensorFrame f;
  f.tick = tick;
  f.utime = tick * 100000;
  const auto s = bb::sensor_datagrams(kRun, f);
  if (ch == bb::kChannelSonar) return s[0];
  if (ch == bb::kChannelCompass) return s[1];
  if (ch == bb::kChannelEncoders) return s[2];
  if (ch == bb::kChannelWheelCmd) return bb::to_datagram(kRun, bb::WheelCommand{tick, f.utime, {}});
  if (ch == bb::kChannelRobotState) return bb::to_datagram(kRun, RobotState{});
  if (ch == bb::kChannelSimEvent) {
    SimEvent e;
    e.detail = "fuzz";
    return bb::to_datagram(kRun, e);  // a COLLISION
  }
  if (ch == bb::kChannelControllerStatus) return bb::to_datagram(kRun, bb::ControllerStatus{});
  if (ch == bb::kChannelMission) return bb::to_datagram(kRun, sim::mission_of(default_scenario()));
  if (ch == bb::kChannelHilBoot) return bb::to_datagram(kRun, bb::HilBoot{});
  if (ch == bb::kChannelHilStatus) return bb::to_datagram(kRun, bb::HilStatus{});
  if (ch == bb::kChannelHilError) return bb::to_datagram(kRun, bb::HilError{});
  if (ch == bb::kChannelHilStats) return bb::to_datagram(kRun, bb::HilStats{});
  bb::AvrPins p;
  p.pins.resize(4);
  return bb::to_datagram(p);
}

void put_i32(std::string& b, size_t off, int32_t v) {
  for (int i = 0; i < 4 && off + static_cast<size_t>(i) < b.size(); ++i)
    b[off + static_cast<size_t>(i)] = static_cast<char>(static_cast<uint32_t>(v) >> (24 - 8 * i));
}

// A random or mutated datagram of `base`.
std::string fuzz_bytes(std::mt19937_64& rng, const std::string& base) {
  auto pick = [&](size_t n) { return static_cast<size_t>(rng() % (n ? n : 1)); };
  std::string b = base;
  switch (rng() % 6) {
    case 0: {  // random bytes, sometimes behind the right fingerprint
      b.assign(pick(2 * base.size() + 16), '\0');
      for (char& c : b) c = static_cast<char>(rng());
      if (rng() % 2 && b.size() >= 8) std::memcpy(&b[0], base.data(), 8);
      break;
    }
    case 1:  // bit flips
      for (int i = 0, n = 1 + static_cast<int>(pick(4)); i < n; ++i)
        b[pick(b.size())] ^= static_cast<char>(1u << pick(8));
      break;
    case 2: {  // hostile int32 anywhere (string lengths and counts)
      static const int32_t kBad[] = {0, -1, INT32_MIN, INT32_MAX, 1 << 20, -100, 1, 2};
      put_i32(b, 8 + pick(b.size() - 8), kBad[pick(8)]);
      break;
    }
    case 3: b.resize(pick(b.size())); break;  // truncated
    case 4: b.append(1 + pick(8), static_cast<char>(rng())); break;  // trailing bytes
    default:  // random bytes overwritten
      for (int i = 0, n = 1 + static_cast<int>(pick(8)); i < n; ++i)
        b[pick(b.size())] = static_cast<char>(rng());
  }
  return b;
}

struct Nodes {
  Scenario scn;
  std::unique_ptr<sim::SimNode> sim;
  std::unique_ptr<controller::ControllerNode> ctl;
  Nodes() : scn(default_scenario()) {
    scn.sim.duration = 1e6;
    scn.sim.stop_at_target = false;
    sim = std::make_unique<sim::SimNode>(scn, sim::SimNodeConfig{kRun, 0.1, 0.0});
    ctl = std::make_unique<controller::ControllerNode>(
        to_core_params(scn), controller::ControllerNodeConfig{kRun, 0.5, true, 0.0, 0.1, std::nullopt});
    sim->start(0);
    sim->take_outbox();
    sim->take_states();
  }
};

// After the fuzz: a valid tick for the controller is answered, and the sim
// still takes the WHEEL_CMD of the tick it waits for.
void expect_alive(Nodes& n, const std::string& ch, bool controller_finished_legally) {
  if (!controller_finished_legally) {
    ASSERT_FALSE(n.ctl->finished()) << ch;
    n.ctl->take_outbox();
    const int64_t k = n.ctl->assembler().last_complete_tick() + 1;
    SensorFrame f;
    f.tick = k;
    f.utime = k * 100000;
    for (const auto& g : bb::sensor_datagrams(kRun, f))
      n.ctl->on_message(g.channel, g.data.data(), g.data.size(), 0);
    bool answered = false;
    for (const auto& g : n.ctl->take_outbox().datagrams)
      if (auto w = bb::decode_wheel_cmd(g.data.data(), g.data.size()))
        answered = answered || (w->msg.tick == k && w->run_id == kRun);
    EXPECT_TRUE(answered) << ch << ": tick " << k << " not answered";
  }
  ASSERT_FALSE(n.sim->finished()) << ch;
  const int64_t t = n.sim->world().tick();
  const auto g = bb::to_datagram(kRun, bb::WheelCommand{t, 0, {1500, 1500}});
  n.sim->on_message(g.channel, g.data.data(), g.data.size(), 0);
  EXPECT_EQ(n.sim->world().tick(), t + 1) << ch;
}

TEST(LcmFuzz, NoDatagramCrashesThrowsOrWedgesADecoderOrANode) {
  std::mt19937_64 rng(20261217);
  for (const char* ch : bb::kAllChannels) {
    Nodes n;
    const std::string base = valid_of(ch, 1).data;
    bool finished_by_valid_run_finished = false;
    uint64_t accepted = 0;
    for (int i = 0; i < kPerChannel; ++i) {
      const std::string b = fuzz_bytes(rng, base);
      const auto any = bb::decode_any(ch, b.data(), b.size());
      accepted += any.ok();
      if (std::string(ch) == bb::kChannelSimEvent && any) {
        const auto e = bb::decode_sim_event(b.data(), b.size());
        finished_by_valid_run_finished = finished_by_valid_run_finished ||
            (e->run_id == kRun && e->msg.type == SimEventType::RunFinished);
      }
      n.sim->on_message(ch, b.data(), b.size(), i);
      n.ctl->on_message(ch, b.data(), b.size(), i);
      if (i % 1024 == 0) {
        n.sim->on_timer(i);
        n.ctl->on_timer(i);
        n.sim->take_outbox();
        n.sim->take_states();
        n.ctl->take_outbox();
      }
    }
    // Most of the stream is garbage, but not all of it: the mutations keep
    // exercising the validators past the layout check.
    EXPECT_LT(accepted, static_cast<uint64_t>(kPerChannel)) << ch;
    EXPECT_GT(accepted, 0u) << ch;
    expect_alive(n, ch, finished_by_valid_run_finished);
  }
}

// A controller that takes where to go from the MISSION: a mutated MISSION of
// its run either gives valid parameters or is refused and said; either way
// the next valid tick is answered.
TEST(LcmFuzz, AMutatedMissionNeverBreaksTheControllersParameters) {
  std::mt19937_64 rng(20261218);
  const Scenario scn = default_scenario();
  const bb::Datagram valid = valid_of(bb::kChannelMission, 0);
  int applied = 0, refused = 0;
  for (int i = 0; i < 5000; ++i) {
    controller::ControllerNodeConfig cfg{kRun, 0.5, true, 0.0, 0.1, scn};
    controller::ControllerNode c(to_core_params(scn), cfg);
    const std::string b = fuzz_bytes(rng, valid.data);
    c.on_message(bb::kChannelMission, b.data(), b.size(), 0);
    if (!c.counters().mission_seen) c.on_message(valid.channel, valid.data.data(), valid.data.size(), 0);
    (c.counters().mission_applied ? applied : refused)++;
    SensorFrame f;
    for (const auto& g : bb::sensor_datagrams(kRun, f)) c.on_message(g.channel, g.data.data(), g.data.size(), 0);
    ASSERT_EQ(c.counters().answered, 1u) << "mutation " << i;
  }
  EXPECT_GT(applied, 0);
  EXPECT_GT(refused, 0);
}

// The hand-made worst cases, as raw datagrams.
std::vector<bb::Datagram> hostile_datagrams() {
  std::vector<bb::Datagram> out;
  SimEvent e;
  e.detail = "x";
  const std::string ev = bb::encode(kRun, e);
  for (int32_t len : {0, -1, INT32_MIN}) {
    std::string b = ev;
    put_i32(b, 8 + 8 + 8 + 8 + 1 + 8 + 8, len);
    out.push_back({bb::kChannelSimEvent, b});
  }
  const std::string mission = valid_of(bb::kChannelMission, 0).data;
  const size_t name_len_at = 8 + 8 + 8 + 4;
  for (int32_t len : {0, -1, INT32_MIN}) {
    std::string b = mission;
    put_i32(b, name_len_at, len);
    out.push_back({bb::kChannelMission, b});
  }
  const std::string pins = valid_of(bb::kChannelAvrPins, 0).data;
  for (int8_t count : {static_cast<int8_t>(-1), static_cast<int8_t>(-128), static_cast<int8_t>(127)}) {
    std::string b = pins;
    b[8 + 8 + 8 + 8 + 4 + 1] = static_cast<char>(count);
    out.push_back({bb::kChannelAvrPins, b});
  }
  return out;
}

struct Receiver {
  std::unique_ptr<Nodes> nodes = std::make_unique<Nodes>();
  int decoded = 0, refused = 0;
  std::vector<int64_t> answered;
  static void on(const lcm_recv_buf_t* rb, const char* ch, void* self) {
    auto* r = static_cast<Receiver*>(self);
    const auto d = bb::decode_any(ch, rb->data, static_cast<size_t>(rb->data_size));
    (d ? r->decoded : r->refused)++;
    r->nodes->sim->on_message(ch, rb->data, static_cast<size_t>(rb->data_size), 0);
    r->nodes->ctl->on_message(ch, rb->data, static_cast<size_t>(rb->data_size), 0);
    for (const auto& g : r->nodes->ctl->take_outbox().datagrams)
      if (auto w = bb::decode_wheel_cmd(g.data.data(), g.data.size())) r->answered.push_back(w->msg.tick);
  }
};

TEST(LcmFuzz, HostileLengthsAndCountsThroughARealSubscription) {
  const std::string url =
      "udpm://239.255.76.67:" + std::to_string(18400 + getpid() % 100) + "?ttl=0";
  lcm::LCM tx(url), rx(url);
  ASSERT_TRUE(tx.good() && rx.good());
  Receiver r;
  lcm_subscription_t* sub = lcm_subscribe(rx.getUnderlyingLCM(), ".*", &Receiver::on, &r);
  ASSERT_NE(sub, nullptr);
  lcm_subscription_set_queue_capacity(sub, 1000);
  const auto bad = hostile_datagrams();
  for (const auto& g : bad) tx.publish(g.channel, g.data.data(), static_cast<unsigned>(g.data.size()));
  SensorFrame f;
  f.tick = 0;
  for (const auto& g : bb::sensor_datagrams(kRun, f))
    tx.publish(g.channel, g.data.data(), static_cast<unsigned>(g.data.size()));
  // Bounded wait for the valid tick's answer (not a timing assertion).
  for (int i = 0; i < 100 && r.answered.empty(); ++i) rx.handleTimeout(100);
  while (rx.handleTimeout(0) > 0) {
  }
  EXPECT_EQ(r.refused, static_cast<int>(bad.size()));
  EXPECT_EQ(r.decoded, 3);
  ASSERT_EQ(r.answered.size(), 1u);
  EXPECT_EQ(r.answered[0], 0);
  EXPECT_EQ(r.nodes->ctl->counters().dropped, 6);  // SIM_EVENT and MISSION ones
  lcm_unsubscribe(rx.getUnderlyingLCM(), sub);
}

}  // namespace
}  // namespace echorig
