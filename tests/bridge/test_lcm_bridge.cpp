// Translators core <-> LCM messages, decoders' validation, TickAssembler.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "lcm_bridge.hpp"

using namespace echorig;
using namespace echorig::lcm_bridge;

namespace {

SensorFrame sample_frame() {
  SensorFrame f;
  f.tick = 42;
  f.utime = 4200000;
  for (int i = 0; i < kSonarCount; ++i) {
    SonarReading& r = f.sonar[static_cast<size_t>(i)];
    r.ping_utime = 4150000 + i;
    if (i % 2 == 0) {
      r.echo = true;
      r.echo_us = 600 * (i + 1);              // i+1 * 10 cm
      r.range_m = 0.1 * (i + 1);
    }
  }
  f.azimuth_deg = 359.9;
  f.left_ticks = 123;
  f.right_ticks = -7;
  f.ticks_per_rev = 32;
  return f;
}

}  // namespace

TEST(LcmBridge, SensorFrameRoundTripsThroughTheThreeMessages) {
  const SensorFrame f = sample_frame();
  const sonar_t s = to_sonar_msg(f);
  EXPECT_EQ(s.tick, 42);
  EXPECT_EQ(s.utime, 4200000);
  EXPECT_EQ(s.status[0], sonar_t::STATUS_ECHO);
  EXPECT_EQ(s.echo_us[2], 1800);
  EXPECT_FLOAT_EQ(s.range_m[2], 0.3f);
  EXPECT_EQ(s.status[1], sonar_t::STATUS_NO_ECHO);
  EXPECT_EQ(s.echo_us[1], sonar_t::NO_ECHO_PULSE_US);
  EXPECT_FLOAT_EQ(s.range_m[1], -1.0f);
  EXPECT_EQ(s.ping_utime[5], 4150005);

  // Through the wire format as well.
  const auto ds = decode_sonar(encode_bytes(s).data(), encode_bytes(s).size());
  ASSERT_TRUE(ds) << ds.error;
  const auto dc = decode_compass(to_compass_msg(f));
  ASSERT_TRUE(dc) << dc.error;
  const auto de = decode_encoders(to_encoders_msg(f));
  ASSERT_TRUE(de) << de.error;

  TickAssembler a;
  EXPECT_FALSE(a.add(*dc));
  EXPECT_FALSE(a.add(*ds));
  const auto frame = a.add(*de);
  ASSERT_TRUE(frame);
  EXPECT_EQ(frame->tick, 42);
  EXPECT_EQ(frame->utime, 4200000);
  for (int i = 0; i < kSonarCount; ++i) {
    const SonarReading& want = f.sonar[static_cast<size_t>(i)];
    const SonarReading& got = frame->sonar[static_cast<size_t>(i)];
    EXPECT_EQ(got.echo, want.echo) << i;
    EXPECT_EQ(got.echo_us, want.echo_us) << i;
    EXPECT_NEAR(got.range_m, want.range_m, 1e-6) << i;
    EXPECT_EQ(got.ping_utime, want.ping_utime) << i;
  }
  EXPECT_NEAR(frame->azimuth_deg, 359.9, 1e-4);
  EXPECT_EQ(frame->left_ticks, 123);
  EXPECT_EQ(frame->right_ticks, -7);
  EXPECT_EQ(frame->ticks_per_rev, 32);
}

TEST(LcmBridge, CompassNeverSends360) {
  SensorFrame f = sample_frame();
  f.azimuth_deg = std::nextafter(360.0, 0.0);  // rounds to 360.0f as a float
  const compass_t c = to_compass_msg(f);
  EXPECT_LT(c.azimuth_deg, 360.0f);
  EXPECT_TRUE(decode_compass(c));
}

TEST(LcmBridge, RobotStateAndSimEventRoundTrip) {
  RobotState s;
  s.tick = 7;
  s.utime = 700000;
  s.x = 0.25;
  s.y = -1.1;
  s.theta = 1.5;
  s.v = 0.1;
  s.omega = -0.2;
  s.left_wheel_rad_s = 3.0;
  s.right_wheel_rad_s = 2.5;
  s.applied = {1560, 1450};
  s.in_contact = true;
  s.obstacle_distance_m = 0.0;
  const robot_state_t m = to_robot_state_msg(s);
  const auto d = decode_robot_state(encode_bytes(m).data(), encode_bytes(m).size());
  ASSERT_TRUE(d) << d.error;
  EXPECT_EQ(d->tick, 7);
  EXPECT_DOUBLE_EQ(d->y, -1.1);
  EXPECT_DOUBLE_EQ(d->right_wheel_rad_s, 2.5);
  EXPECT_EQ(d->applied.left_pulse_us, 1560);
  EXPECT_EQ(d->applied.right_pulse_us, 1450);
  EXPECT_TRUE(d->in_contact);

  SimEvent e;
  e.type = SimEventType::RunFinished;
  e.tick = 9;
  e.utime = 900000;
  e.x = 1.0;
  e.y = 2.0;
  e.detail = "duration";
  const sim_event_t em = to_sim_event_msg(e);
  EXPECT_EQ(em.type, sim_event_t::RUN_FINISHED);
  const auto de = decode_sim_event(encode_bytes(em).data(), encode_bytes(em).size());
  ASSERT_TRUE(de) << de.error;
  EXPECT_EQ(de->type, SimEventType::RunFinished);
  EXPECT_EQ(de->detail, "duration");
  EXPECT_STREQ(sim_event_name(de->type), "RUN_FINISHED");
  EXPECT_STREQ(sim_event_name(SimEventType::Collision), "COLLISION");

  sim_event_t bad = em;
  bad.type = 0;
  EXPECT_FALSE(decode_sim_event(bad));
  bad.type = 7;
  EXPECT_FALSE(decode_sim_event(bad));
}

TEST(LcmBridge, WheelCmdDecodeValidates) {
  const wheel_cmd_t ok = to_wheel_cmd_msg(5, 500000, ServoCommand{1520, 1480});
  const auto d = decode_wheel_cmd(ok);
  ASSERT_TRUE(d) << d.error;
  EXPECT_EQ(d->tick, 5);
  EXPECT_EQ(d->utime, 500000);
  EXPECT_EQ(d->cmd.left_pulse_us, 1520);
  EXPECT_EQ(d->cmd.right_pulse_us, 1480);

  wheel_cmd_t m = ok;
  m.left_pulse_us = 0;
  EXPECT_FALSE(decode_wheel_cmd(m));
  EXPECT_NE(decode_wheel_cmd(m).error.find("left pulse 0"), std::string::npos);
  m = ok;
  m.right_pulse_us = 2501;
  EXPECT_FALSE(decode_wheel_cmd(m));
  m = ok;
  m.right_pulse_us = -1500;
  EXPECT_FALSE(decode_wheel_cmd(m));
  m = ok;
  m.tick = -1;
  EXPECT_FALSE(decode_wheel_cmd(m));
  m = ok;
  m.utime = -5;
  EXPECT_FALSE(decode_wheel_cmd(m));
  m = ok;
  m.left_pulse_us = kMinCommandPulseUs;
  m.right_pulse_us = kMaxCommandPulseUs;
  EXPECT_TRUE(decode_wheel_cmd(m));
}

TEST(LcmBridge, RawDecodersRejectGarbageBytes) {
  const std::string good = encode_bytes(to_wheel_cmd_msg(1, 100000, ServoCommand{}));
  EXPECT_TRUE(decode_wheel_cmd(good.data(), good.size()));
  // Truncated.
  EXPECT_FALSE(decode_wheel_cmd(good.data(), good.size() - 1));
  // Empty / null.
  EXPECT_FALSE(decode_wheel_cmd(nullptr, 0));
  EXPECT_FALSE(decode_wheel_cmd(good.data(), 0));
  // Wrong fingerprint: a compass_t payload on the WHEEL_CMD channel.
  const std::string other = encode_bytes(to_compass_msg(sample_frame()));
  const auto d = decode_wheel_cmd(other.data(), other.size());
  EXPECT_FALSE(d);
  EXPECT_NE(d.error.find("wrong type"), std::string::npos) << d.error;
  // Random bytes of every length up to 64.
  std::string junk;
  uint32_t x = 12345;
  for (int n = 0; n < 64; ++n) {
    x = x * 1664525u + 1013904223u;
    junk.push_back(static_cast<char>(x >> 24));
    EXPECT_FALSE(decode_wheel_cmd(junk.data(), junk.size()));
    EXPECT_FALSE(decode_sonar(junk.data(), junk.size()));
    EXPECT_FALSE(decode_compass(junk.data(), junk.size()));
    EXPECT_FALSE(decode_encoders(junk.data(), junk.size()));
    EXPECT_FALSE(decode_sim_event(junk.data(), junk.size()));
    EXPECT_FALSE(decode_robot_state(junk.data(), junk.size()));
  }
}

TEST(LcmBridge, SonarDecodeRejectsBadStatusAndValues) {
  const sonar_t good = to_sonar_msg(sample_frame());
  ASSERT_TRUE(decode_sonar(good));

  sonar_t m = good;
  m.status[3] = sonar_t::STATUS_INVALID;  // zero-filled
  auto d = decode_sonar(m);
  EXPECT_FALSE(d);
  EXPECT_NE(d.error.find("U4"), std::string::npos) << d.error;
  EXPECT_NE(d.error.find("STATUS_INVALID"), std::string::npos) << d.error;

  m = good;
  m.status[0] = 9;
  EXPECT_FALSE(decode_sonar(m));

  m = good;
  m.range_m[0] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_FALSE(decode_sonar(m));
  m = good;
  m.range_m[0] = -0.2f;
  EXPECT_FALSE(decode_sonar(m));
  m = good;
  m.echo_us[0] = sonar_t::NO_ECHO_PULSE_US;  // the timeout pulse is never an echo
  EXPECT_FALSE(decode_sonar(m));
  m = good;
  m.echo_us[0] = 0;
  EXPECT_FALSE(decode_sonar(m));
  m = good;
  m.ping_utime[2] = m.utime + 1;  // a ping from the future
  EXPECT_FALSE(decode_sonar(m));
  m = good;
  m.tick = -3;
  EXPECT_FALSE(decode_sonar(m));

  // A no-echo reading is normalised whatever garbage its numbers hold.
  m = good;
  m.status[0] = sonar_t::STATUS_NO_ECHO;
  m.echo_us[0] = 77;
  m.range_m[0] = std::numeric_limits<float>::quiet_NaN();
  d = decode_sonar(m);
  ASSERT_TRUE(d) << d.error;
  EXPECT_FALSE(d->sonar[0].echo);
  EXPECT_EQ(d->sonar[0].echo_us, kNoEchoPulseUs);
  EXPECT_EQ(d->sonar[0].range_m, -1.0);
}

TEST(LcmBridge, CompassAndEncodersDecodeValidate) {
  compass_t c = to_compass_msg(sample_frame());
  ASSERT_TRUE(decode_compass(c));
  c.azimuth_deg = 360.0f;
  EXPECT_FALSE(decode_compass(c));
  c.azimuth_deg = -0.1f;
  EXPECT_FALSE(decode_compass(c));
  c.azimuth_deg = std::numeric_limits<float>::infinity();
  EXPECT_FALSE(decode_compass(c));
  c.azimuth_deg = std::numeric_limits<float>::quiet_NaN();
  EXPECT_FALSE(decode_compass(c));
  c.azimuth_deg = 0.0f;
  EXPECT_TRUE(decode_compass(c));

  encoders_t e = to_encoders_msg(sample_frame());
  ASSERT_TRUE(decode_encoders(e));
  e.ticks_per_rev = 0;
  EXPECT_FALSE(decode_encoders(e));
  e.ticks_per_rev = 32;
  e.utime = -1;
  EXPECT_FALSE(decode_encoders(e));
}

TEST(LcmBridge, ResolveLcmUrl) {
  ::unsetenv("LCM_DEFAULT_URL");
  EXPECT_EQ(resolve_lcm_url(nullptr), kDefaultLcmUrl);
  EXPECT_EQ(resolve_lcm_url(""), kDefaultLcmUrl);
  ::setenv("LCM_DEFAULT_URL", "udpm://239.255.76.67:17640?ttl=0", 1);
  EXPECT_EQ(resolve_lcm_url(nullptr), "udpm://239.255.76.67:17640?ttl=0");
  EXPECT_EQ(resolve_lcm_url("udpm://239.255.76.67:17641?ttl=0"),
            "udpm://239.255.76.67:17641?ttl=0");
  ::unsetenv("LCM_DEFAULT_URL");
}

// ---------------------------------------------------------------- assembler
namespace {
SonarPart sonar_part(int64_t tick) {
  SonarPart p;
  p.tick = tick;
  p.utime = tick * 100000;
  p.sonar[0].echo = true;
  p.sonar[0].echo_us = static_cast<int32_t>(1000 + tick);
  p.sonar[0].range_m = (1000.0 + static_cast<double>(tick)) / 6000.0;
  return p;
}
CompassPart compass_part(int64_t tick) {
  return CompassPart{tick, tick * 100000, static_cast<double>(tick % 360)};
}
EncodersPart encoders_part(int64_t tick) {
  return EncodersPart{tick, tick * 100000, static_cast<int32_t>(tick), static_cast<int32_t>(2 * tick),
                      32};
}
}  // namespace

TEST(TickAssembler, CompletesInAnyOrder) {
  TickAssembler a;
  EXPECT_EQ(a.pending_tick(), -1);
  EXPECT_FALSE(a.add(encoders_part(0)));
  EXPECT_EQ(a.pending_tick(), 0);
  EXPECT_FALSE(a.add(sonar_part(0)));
  auto f = a.add(compass_part(0));
  ASSERT_TRUE(f);
  EXPECT_EQ(f->tick, 0);
  EXPECT_EQ(a.last_complete_tick(), 0);
  EXPECT_EQ(a.pending_tick(), -1);

  EXPECT_FALSE(a.add(compass_part(1)));
  EXPECT_FALSE(a.add(encoders_part(1)));
  f = a.add(sonar_part(1));
  ASSERT_TRUE(f);
  EXPECT_EQ(f->tick, 1);
  EXPECT_EQ(f->utime, 100000);
  EXPECT_EQ(f->sonar[0].echo_us, 1001);
  EXPECT_EQ(f->right_ticks, 2);
  EXPECT_DOUBLE_EQ(f->azimuth_deg, 1.0);
  EXPECT_EQ(a.completed(), 2u);
  EXPECT_EQ(a.superseded(), 0u);
  EXPECT_EQ(a.stale(), 0u);
}

TEST(TickAssembler, AStrayPartOfAnotherTickDoesNotBlockTheRealOne) {
  TickAssembler a;
  EXPECT_FALSE(a.add(sonar_part(3)));
  EXPECT_FALSE(a.add(compass_part(3)));
  // A stray part far ahead (before any reference: plausible) ...
  EXPECT_FALSE(a.add(sonar_part(1000000000000)));
  EXPECT_EQ(a.pending_tick(), 3);
  // ... does not keep tick 3 from completing, and is given up then.
  auto f = a.add(encoders_part(3));
  ASSERT_TRUE(f);
  EXPECT_EQ(f->tick, 3);
  EXPECT_EQ(f->left_ticks, 3);
  EXPECT_EQ(a.superseded(), 0u);
  EXPECT_EQ(a.implausible(), 1u);
  EXPECT_EQ(a.pending_tick(), -1);
  // Now there is a reference: ticks beyond the window are implausible.
  EXPECT_FALSE(a.add(compass_part(1000000000000)));
  EXPECT_FALSE(a.add(encoders_part(3 + bridge::kTickWindow + 1)));
  EXPECT_EQ(a.implausible(), 3u);
  // Tick 4 completes; an incomplete tick 5 started before stays pending.
  a.add(sonar_part(5));
  a.add(sonar_part(4));
  a.add(compass_part(4));
  f = a.add(encoders_part(4));
  ASSERT_TRUE(f);
  EXPECT_EQ(f->sonar[0].echo_us, 1004);
  EXPECT_EQ(a.pending_tick(), 5);
  // Tick 7 completes before 5 and 6: both are given up.
  a.add(compass_part(6));
  a.add(sonar_part(7));
  a.add(compass_part(7));
  ASSERT_TRUE(a.add(encoders_part(7)));
  EXPECT_EQ(a.superseded(), 2u);
  EXPECT_EQ(a.pending_tick(), -1);
  EXPECT_FALSE(a.add(encoders_part(5)));
  EXPECT_EQ(a.stale(), 1u);
}

TEST(TickAssembler, FullSlotsEvictTheFarthestTick) {
  TickAssembler a;
  for (int64_t k : {10, 50, 20, 90}) a.add(sonar_part(k));
  a.add(sonar_part(11));  // evicts 90
  EXPECT_EQ(a.superseded(), 1u);
  a.add(compass_part(11));
  ASSERT_TRUE(a.add(encoders_part(11)));
  EXPECT_EQ(a.superseded(), 2u);  // and 10 given up as older
  a.add(compass_part(50));
  a.add(compass_part(90));  // 90 was evicted: starts over
  ASSERT_TRUE(a.add(encoders_part(50)));
}

TEST(TickAssembler, IgnoresPartsOfCompletedTicksAndCountsDuplicates) {
  TickAssembler a;
  a.add(sonar_part(5));
  a.add(compass_part(5));
  ASSERT_TRUE(a.add(encoders_part(5)));
  // A repeated tick-5 message must not start a new tick 5.
  EXPECT_FALSE(a.add(sonar_part(5)));
  EXPECT_EQ(a.stale(), 1u);
  EXPECT_EQ(a.pending_tick(), -1);
  // Duplicates within the pending tick: the latest wins.
  a.add(sonar_part(6));
  SonarPart again = sonar_part(6);
  again.sonar[0].echo_us = 4242;
  a.add(again);
  EXPECT_EQ(a.duplicates(), 1u);
  a.add(compass_part(6));
  const auto f = a.add(encoders_part(6));
  ASSERT_TRUE(f);
  EXPECT_EQ(f->sonar[0].echo_us, 4242);
  // Skipping ticks is fine.
  a.add(sonar_part(9));
  a.add(compass_part(9));
  EXPECT_TRUE(a.add(encoders_part(9)));
  // reset() lets a new run start at tick 0.
  EXPECT_FALSE(a.add(sonar_part(0)));
  EXPECT_EQ(a.pending_tick(), -1);
  a.reset();
  a.add(sonar_part(0));
  a.add(compass_part(0));
  EXPECT_TRUE(a.add(encoders_part(0)));
  EXPECT_EQ(a.completed(), 1u);
}
