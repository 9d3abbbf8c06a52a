// wire_values against the codec: for messages across the whole range of
// values (echoes near the float rounding limits, compass azimuths that round
// to 360, refused pulses, negative ticks, bad ping times) the plain-struct
// functions give what encode + decode give, field for field, and refuse
// exactly what the decoder refuses.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "echorig/bridge/codec.hpp"
#include "echorig/sweep/wire_values.hpp"

using namespace echorig;
using namespace echorig::bridge;
using echorig::sweep::compass_as_received;
using echorig::sweep::encoders_as_received;
using echorig::sweep::sonar_as_received;
using echorig::sweep::wheel_cmd_as_received;

namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expect_same(const SonarPart& a, const SonarPart& b) {
  EXPECT_EQ(a.tick, b.tick);
  EXPECT_EQ(a.utime, b.utime);
  for (size_t i = 0; i < a.sonar.size(); ++i) {
    EXPECT_EQ(a.sonar[i].echo, b.sonar[i].echo) << i;
    EXPECT_EQ(a.sonar[i].echo_us, b.sonar[i].echo_us) << i;
    EXPECT_TRUE(same_bits(a.sonar[i].range_m, b.sonar[i].range_m)) << i;
    EXPECT_EQ(a.sonar[i].ping_utime, b.sonar[i].ping_utime) << i;
  }
}

SonarReading random_reading(std::mt19937_64& g, int64_t utime) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  SonarReading r;
  r.echo = u(g) < 0.7;
  r.echo_us = static_cast<int32_t>(std::uniform_int_distribution<int>(-5, 30005)(g));
  const double kinds[] = {u(g) * 5.0, 1e-46, -0.1, 0.0, 1e39,
                          std::numeric_limits<double>::quiet_NaN(), u(g) * 1e-3};
  r.range_m = kinds[std::uniform_int_distribution<int>(0, 6)(g)];
  if (u(g) < 0.6) r.range_m = u(g) * 5.0;
  r.ping_utime = utime - std::uniform_int_distribution<int64_t>(-10, 100000)(g);
  return r;
}

}  // namespace

TEST(WireValues, SonarEqualsEncodeDecode) {
  std::mt19937_64 g(7);
  int accepted = 0, refused = 0;
  for (int n = 0; n < 20000; ++n) {
    SonarPart p;
    p.tick = std::uniform_int_distribution<int64_t>(-2, 1000)(g);
    p.utime = std::uniform_int_distribution<int64_t>(-2, 100000000)(g);
    // Mostly valid readings, so that whole messages pass too.
    for (auto& r : p.sonar) {
      r = random_reading(g, p.utime);
      if (n % 2 == 0) {
        r.echo_us = std::uniform_int_distribution<int>(1, 29999)(g);
        r.range_m = r.echo_us / 5800.0;
        r.ping_utime = std::max<int64_t>(0, p.utime - 40000);
      }
    }
    const std::string bytes = encode(0, p);
    const auto d = decode_sonar(bytes.data(), bytes.size());
    const auto m = sonar_as_received(p);
    ASSERT_EQ(d.ok(), m.has_value()) << "message " << n << ": " << d.error;
    if (!m) {
      ++refused;
      continue;
    }
    ++accepted;
    expect_same(d->msg, *m);
  }
  EXPECT_GT(accepted, 1000);
  EXPECT_GT(refused, 1000);
}

TEST(WireValues, CompassEqualsEncodeDecode) {
  std::mt19937_64 g(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double special[] = {359.99999999, 359.99998, 360.0, 0.0, -0.0, -1e-9, -3.0, 1e40,
                            std::numeric_limits<double>::infinity(),
                            -std::numeric_limits<double>::infinity(),
                            std::numeric_limits<double>::quiet_NaN()};
  for (int n = 0; n < 20000; ++n) {
    CompassPart p{n % 7 == 0 ? -1 : n, n % 11 == 0 ? -5 : 100 * n, u(g) * 360.0};
    if (n < static_cast<int>(std::size(special))) p.azimuth_deg = special[n];
    const std::string bytes = encode(0, p);
    const auto d = decode_compass(bytes.data(), bytes.size());
    const auto m = compass_as_received(p);
    ASSERT_EQ(d.ok(), m.has_value()) << n << " " << p.azimuth_deg;
    if (!m) continue;
    EXPECT_EQ(d->msg.tick, m->tick);
    EXPECT_EQ(d->msg.utime, m->utime);
    EXPECT_TRUE(same_bits(d->msg.azimuth_deg, m->azimuth_deg)) << n << " " << p.azimuth_deg;
  }
}

TEST(WireValues, EncodersAndWheelCommandEqualEncodeDecode) {
  std::mt19937_64 g(13);
  std::uniform_int_distribution<int32_t> pulse(400, 2600), ticks(-100000, 100000), tpr(-2, 64);
  for (int n = 0; n < 20000; ++n) {
    const int64_t tick = n % 13 == 0 ? -1 : n, utime = n % 17 == 0 ? -1 : 50000 * n;
    const EncodersPart e{tick, utime, ticks(g), ticks(g), tpr(g)};
    const std::string eb = encode(0, e);
    const auto de = decode_encoders(eb.data(), eb.size());
    const auto me = encoders_as_received(e);
    ASSERT_EQ(de.ok(), me.has_value()) << n;
    if (me) {
      EXPECT_EQ(de->msg.left_ticks, me->left_ticks);
      EXPECT_EQ(de->msg.right_ticks, me->right_ticks);
      EXPECT_EQ(de->msg.ticks_per_rev, me->ticks_per_rev);
      EXPECT_EQ(de->msg.tick, me->tick);
      EXPECT_EQ(de->msg.utime, me->utime);
    }
    const WheelCommand c{tick, utime, ServoCommand{pulse(g), pulse(g)}};
    const std::string cb = encode(0, c);
    const auto dc = decode_wheel_cmd(cb.data(), cb.size());
    const auto mc = wheel_cmd_as_received(c);
    ASSERT_EQ(dc.ok(), mc.has_value()) << n;
    if (mc) {
      EXPECT_EQ(dc->msg.cmd.left_pulse_us, mc->cmd.left_pulse_us);
      EXPECT_EQ(dc->msg.cmd.right_pulse_us, mc->cmd.right_pulse_us);
      EXPECT_EQ(dc->msg.tick, mc->tick);
      EXPECT_EQ(dc->msg.utime, mc->utime);
    }
  }
}
