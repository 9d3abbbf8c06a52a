// Unit tests of RunBus (run_bus.hpp), in process over LCM's memq:// provider
// (and once over udpm:// with its own socket, receive_directly):
// one run id followed, other runs' messages ignored and counted, malformed
// ones counted, only the run's channels recorded, everything bounded, and
// the handshakes (self-test, HIL_STATS, barrier).
#include "echorig/run/run_bus.hpp"

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <string>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wsign-conversion"
#include <echorig/hil_stats_t.hpp>
#include <echorig/robot_state_t.hpp>
#include <echorig/sim_event_t.hpp>
#include <echorig/wheel_cmd_t.hpp>
#pragma GCC diagnostic pop

namespace {

using echorig::run::BusLimits;
using echorig::run::RunBus;

template <class Msg>
std::string encode(const Msg& m) {
  std::string b(static_cast<size_t>(m.getEncodedSize()), '\0');
  m.encode(&b[0], 0, static_cast<int>(b.size()));
  return b;
}

echorig::robot_state_t state(int64_t tick, int64_t run_id, double x = 0.5) {
  echorig::robot_state_t m{};
  m.tick = tick;
  m.utime = tick * 100000;
  m.run_id = run_id;
  m.x = x;
  m.y = -1.0;
  m.left_pulse_us = m.right_pulse_us = 1500;
  return m;
}

// Events (channel -> count) of an LCM log.
std::map<std::string, int> log_channels(const std::string& path) {
  std::map<std::string, int> n;
  lcm::LogFile log(path, "r");
  while (const lcm::LogEvent* e = log.readNextEvent()) ++n[e->channel];
  return n;
}

struct RunBusTest : ::testing::Test {
  std::string dir;
  lcm::LCM lcm{"memq://"};
  echorig::Scenario sc;
  echorig::report::RunRecorder rec{sc};
  void SetUp() override {
    char t[] = "/tmp/echorig-run-bus-XXXXXX";
    ASSERT_NE(mkdtemp(t), nullptr);
    dir = t;
    ASSERT_TRUE(lcm.good());
  }
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
  template <class Msg>
  void send(const std::string& channel, const Msg& m) {
    const std::string b = encode(m);
    lcm.publish(channel, b.data(), static_cast<unsigned>(b.size()));
  }
  void send_raw(const std::string& channel, const std::string& b) {
    lcm.publish(channel, b.data(), static_cast<unsigned>(b.size()));
  }
};

TEST_F(RunBusTest, FollowsOneRunIdAndCountsTheOthers) {
  RunBus bus(lcm, rec, BusLimits{});
  ASSERT_TRUE(bus.open_log(dir + "/run.lcmlog"));
  bus.subscribe();
  bus.expect_run_id(42);
  send("ROBOT_STATE", state(0, 42));
  send("ROBOT_STATE", state(1, 42));
  send("ROBOT_STATE", state(1, 7, 9.0));   // another run's tick 1
  send("ROBOT_STATE", state(2, 8, 9.0));   // and a third run's
  echorig::wheel_cmd_t c{};
  c.tick = 0;
  c.run_id = 42;
  c.left_pulse_us = c.right_pulse_us = 1600;
  send("WHEEL_CMD", c);
  send("UNRELATED", state(3, 42));          // not a run channel: never seen
  bus.pump(0);
  bus.close_log();
  EXPECT_EQ(bus.own_messages(), 3);
  EXPECT_EQ(bus.commands(), 1);
  EXPECT_EQ(bus.foreign_messages(), 2);
  EXPECT_EQ(bus.other_run_ids(), (std::vector<int64_t>{7, 8}));
  EXPECT_EQ(rec.state_count(), 2);
  EXPECT_DOUBLE_EQ(rec.rows().at(1).x, 0.5);  // ours, not the other run's 9.0
  const auto logged = log_channels(dir + "/run.lcmlog");
  EXPECT_EQ(logged.at("ROBOT_STATE"), 2);
  EXPECT_EQ(logged.at("WHEEL_CMD"), 1);
  EXPECT_EQ(logged.count("UNRELATED"), 0u);
}

TEST_F(RunBusTest, WithoutAKnownIdTheSimsFirstMessageFixesIt) {
  RunBus bus(lcm, rec, BusLimits{});
  bus.subscribe();
  send("ROBOT_STATE", state(0, 5));  // before our sim started: another run
  bus.pump(0);
  EXPECT_EQ(bus.foreign_messages(), 1);
  EXPECT_FALSE(bus.run_id().has_value());
  bus.sim_started();
  send("ROBOT_STATE", state(0, 6));
  send("ROBOT_STATE", state(1, 5));
  bus.pump(0);
  ASSERT_TRUE(bus.run_id().has_value());
  EXPECT_EQ(*bus.run_id(), 6);
  EXPECT_EQ(bus.own_messages(), 1);
  EXPECT_EQ(bus.foreign_messages(), 2);
}

// Datagrams no decoder may trust: a SIM_EVENT whose string length is 0, -1
// or INT32_MIN, truncated and oversized messages, another type's bytes.
TEST_F(RunBusTest, MalformedMessagesAreCountedNeverFatal) {
  RunBus bus(lcm, rec, BusLimits{});
  bus.subscribe();
  bus.expect_run_id(1);
  echorig::sim_event_t ev{};
  ev.run_id = 1;
  ev.type = echorig::sim_event_t::RUN_FINISHED;
  ev.detail = "target";
  const std::string good = encode(ev);
  constexpr size_t kLen = 8 + 8 + 8 + 8 + 1 + 8 + 8;
  for (const uint32_t len : {0u, 0xffffffffu, 0x80000000u}) {
    std::string bad = good.substr(0, kLen + 4);
    for (int i = 0; i < 4; ++i) bad[kLen + static_cast<size_t>(i)] = static_cast<char>(len >> (24 - 8 * i));
    send_raw("SIM_EVENT", bad);
  }
  send_raw("ROBOT_STATE", encode(state(0, 1)).substr(0, 30));
  send_raw("ROBOT_STATE", encode(state(0, 1)) + "trailing");
  send_raw("WHEEL_CMD", encode(state(0, 1)));
  send_raw("SONAR", std::string(70 * 1024, 'x'));
  EXPECT_NO_THROW(bus.pump(0));
  EXPECT_EQ(rec.malformed(), 7);
  EXPECT_FALSE(rec.run_finished());
  send_raw("SIM_EVENT", good);  // the next valid one still counts
  bus.pump(0);
  EXPECT_TRUE(rec.run_finished());
}

TEST_F(RunBusTest, TheLogAndEachChannelAreBounded) {
  BusLimits lim;
  lim.max_log_bytes = 2000;
  lim.max_per_channel = 30;
  RunBus bus(lcm, rec, lim);
  ASSERT_TRUE(bus.open_log(dir + "/run.lcmlog"));
  bus.subscribe();
  bus.expect_run_id(3);
  for (int k = 0; k < 100; ++k) {
    send("ROBOT_STATE", state(k, 3));
    if (k % 10 == 9) bus.pump(0);
  }
  bus.pump(0);
  bus.close_log();
  EXPECT_EQ(rec.state_count(), 30);
  EXPECT_TRUE(bus.log_truncated());
  EXPECT_LE(std::filesystem::file_size(dir + "/run.lcmlog"), 2000u);
  EXPECT_LT(bus.logged_messages(), 30);
  EXPECT_GT(bus.logged_messages(), 5);
}

TEST_F(RunBusTest, Handshakes) {
  RunBus bus(lcm, rec, BusLimits{});
  bus.subscribe();
  bus.pump(0);
  const int64_t tests = bus.self_tests();
  lcm.publish("LCM_SELF_TEST", "lcm self test", 13);
  bus.pump(0);
  EXPECT_EQ(bus.self_tests(), tests + 1);
  EXPECT_EQ(bus.own_messages(), 0);  // a handshake is not a run message

  bus.expect_hil_port("/dev/ours");
  echorig::hil_stats_t st{};
  st.port = "/dev/theirs";
  st.state = "running";
  send("HIL_STATS", st);  // another run's adapter
  bus.pump(0);
  EXPECT_FALSE(bus.hil_running());
  st.port = "/dev/ours";
  st.state = "loading";
  send("HIL_STATS", st);
  bus.pump(0);
  EXPECT_FALSE(bus.hil_running());
  st.state = "running";
  send("HIL_STATS", st);
  bus.pump(0);
  EXPECT_TRUE(bus.hil_running());

  EXPECT_TRUE(bus.barrier(1.0));
  EXPECT_TRUE(bus.barrier(1.0));
}

}  // namespace

// ---------------------------------------------------------------- direct udpm
// The same bus on a real udpm:// URL, reading the group with its own socket
// (receive_directly): what the run records must not depend on the path.
// Port 17893 (the run engineer's range).
namespace {

constexpr const char* kUdpmUrl = "udpm://239.255.76.67:17893?ttl=0&recv_buf_size=1048576";

// Sends one datagram to the group as it is, with no LCM framing around it.
void send_datagram(const std::string& bytes) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(fd, 0);
  const unsigned char ttl = 0, loop = 1;
  ::setsockopt(fd, IPPROTO_IP, IP_MULTICAST_TTL, &ttl, sizeof ttl);
  ::setsockopt(fd, IPPROTO_IP, IP_MULTICAST_LOOP, &loop, sizeof loop);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(17893);
  ::inet_aton("239.255.76.67", &to.sin_addr);
  EXPECT_EQ(::sendto(fd, bytes.data(), bytes.size(), 0, reinterpret_cast<sockaddr*>(&to), sizeof to),
            static_cast<ssize_t>(bytes.size()));
  ::close(fd);
}

// Handles what arrives until `done` or 2 s (the datagrams are local).
template <class Done>
bool pump_until(RunBus& bus, Done done) {
  for (int i = 0; i < 200 && !done(); ++i) bus.await(10);
  return done();
}

TEST(RunBusDirect, RecordsTheRunLikeLcmsReceiverAndSeesTheHandshakes) {
  char t[] = "/tmp/echorig-run-bus-XXXXXX";
  ASSERT_NE(mkdtemp(t), nullptr);
  const std::string dir = t;
  lcm::LCM lcm(kUdpmUrl);
  ASSERT_TRUE(lcm.good());
  echorig::Scenario sc;
  echorig::report::RunRecorder rec{sc};
  RunBus bus(lcm, rec, BusLimits{});
  ASSERT_EQ(bus.receive_directly(kUdpmUrl), "");
  ASSERT_TRUE(bus.open_log(dir + "/run.lcmlog"));
  bus.subscribe();
  bus.expect_run_id(42);
  {
    lcm::LCM child(kUdpmUrl);  // another process's LCM: its self-test
    lcm_subscribe(child.getUnderlyingLCM(), "NOTHING",
                  [](const lcm_recv_buf_t*, const char*, void*) {}, nullptr);
    ASSERT_TRUE(pump_until(bus, [&] { return bus.self_tests() >= 1; }));
    for (int64_t k = 0; k < 300; ++k) {
      const std::string b = encode(state(k, 42));
      child.publish("ROBOT_STATE", b.data(), static_cast<unsigned>(b.size()));
    }
    const std::string other = encode(state(1, 7, 9.0));
    child.publish("ROBOT_STATE", other.data(), static_cast<unsigned>(other.size()));
    child.publish("UNRELATED", other.data(), static_cast<unsigned>(other.size()));
  }
  send_datagram("not LCM at all");
  send_datagram(std::string("LC03\0\0\0\1", 8) + std::string(40, 'x'));  // a fragment
  ASSERT_TRUE(bus.barrier(2.0));  // after it, all of the above is handled
  bus.close_log();
  EXPECT_EQ(bus.own_messages(), 300);
  EXPECT_EQ(bus.foreign_messages(), 1);
  EXPECT_EQ(bus.other_run_ids(), (std::vector<int64_t>{7}));
  EXPECT_EQ(rec.state_count(), 300);
  EXPECT_DOUBLE_EQ(rec.rows().at(1).x, 0.5);
  const auto logged = log_channels(dir + "/run.lcmlog");
  EXPECT_EQ(logged.at("ROBOT_STATE"), 300);
  EXPECT_EQ(logged.size(), 1u);  // no handshakes, nothing unrelated
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
}

TEST(RunBusDirect, RefusesWhatIsNotAUdpmGroup) {
  lcm::LCM lcm("memq://");
  echorig::Scenario sc;
  echorig::report::RunRecorder rec{sc};
  RunBus bus(lcm, rec, BusLimits{});
  EXPECT_NE(bus.receive_directly("memq://"), "");
  EXPECT_NE(bus.receive_directly("udpm://not-an-address:17893"), "");
  EXPECT_NE(bus.receive_directly("udpm://239.255.76.67:99999"), "");
}

}  // namespace
