// The robot's virtual devices (hil/avr/devices.hpp) in-process: SRF05
// timing, compass sentences through the firmware's own parser, encoder
// pulses, PWM timing. Pure logic, emulated time passed in as cycles.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "devices.hpp"
#include "echorig/fw/fw_compass.h"

namespace {

using namespace echorig::avr;
constexpr double kF = 14745600.0;

uint64_t us(double u) { return us_to_cycles(u, kF); }

TEST(Srf05, ValidTriggerStartsAnEchoAfterTheDelayOfTheReadingsWidth) {
  Srf05 s({kF, 700.0, 30000.0, 10.0});
  EXPECT_FALSE(s.on_trigger(true, us(1000)));
  ASSERT_TRUE(s.on_trigger(false, us(1010.4)));
  s.start_echo(true, 1234.0);
  auto rise = s.next_edge();
  ASSERT_TRUE(rise);
  EXPECT_TRUE(rise->level);
  EXPECT_NEAR(cycles_to_us(rise->cycle, kF), 1010.4 + 700.0, 0.1);
  s.pop_edge();
  auto fall = s.next_edge();
  ASSERT_TRUE(fall);
  EXPECT_FALSE(fall->level);
  EXPECT_NEAR(cycles_to_us(fall->cycle - rise->cycle, kF), 1234.0, 0.07);
  s.pop_edge();
  EXPECT_FALSE(s.next_edge());
  EXPECT_EQ(s.stats().pings, 1u);
  EXPECT_NEAR(s.stats().min_trigger_us, 10.4, 0.07);
}

TEST(Srf05, NoEchoGivesTheThirtyMillisecondPulse) {
  Srf05 s({kF, 700.0, 30000.0, 10.0});
  s.on_trigger(true, 0);
  ASSERT_TRUE(s.on_trigger(false, us(12)));
  s.start_echo(false, 0.0);
  const PinEdge r = *s.next_edge();
  s.pop_edge();
  EXPECT_NEAR(cycles_to_us(s.next_edge()->cycle - r.cycle, kF), 30000.0, 0.07);
}

TEST(Srf05, ShortTriggersAndTriggersWhileBusyStartNothing) {
  Srf05 s({kF, 700.0, 30000.0, 10.0});
  s.on_trigger(true, 0);
  EXPECT_FALSE(s.on_trigger(false, us(9.5)));
  EXPECT_EQ(s.stats().short_triggers, 1u);
  s.on_trigger(true, us(100));
  ASSERT_TRUE(s.on_trigger(false, us(115)));
  s.start_echo(true, 5000.0);
  s.on_trigger(true, us(2000));  // echo still high
  EXPECT_FALSE(s.on_trigger(false, us(2020)));
  EXPECT_EQ(s.stats().ignored_busy, 1u);
  s.on_trigger(true, us(50115));
  ASSERT_TRUE(s.on_trigger(false, us(50130)));
  EXPECT_NEAR(s.stats().min_period_us, 50015.0, 0.1);
  EXPECT_EQ(s.stats().pings, 2u);
}

// What the firmware makes of a sentence: its own parser, byte by byte.
bool parse(const std::string& s, uint16_t* ddeg) {
  fw_compass_t c;
  fw_compass_init(&c);
  bool ok = false;
  for (char ch : s) ok = fw_compass_feed(&c, static_cast<uint8_t>(ch)) || ok;
  *ddeg = c.azimuth_ddeg;
  return ok && c.errors == 0;
}

TEST(CompassSentence, TheFirmwaresParserReadsTheAzimuthWithinTheResolution) {
  for (const char* type : {"HDG", "HDM", "HDT"}) {
    CompassFormat f;
    f.type = type;
    for (double az = 0.0; az < 360.0; az += 0.37) {
      uint16_t dd = 0;
      const std::string s = compass_sentence(f, az);
      ASSERT_TRUE(parse(s, &dd)) << s;
      const long want = std::lround(az * 10.0) % 3600;
      EXPECT_EQ(dd, want) << s;
    }
  }
}

TEST(CompassSentence, WrapsAfterRoundingAndHasTheNmeaShape) {
  CompassFormat f;
  EXPECT_EQ(compass_sentence(f, 359.96), compass_sentence(f, 0.0));
  EXPECT_EQ(compass_sentence(f, 0.0).substr(0, 15), "$HCHDG,0.0,,,,*");
  const std::string s = compass_sentence(f, 123.44);
  EXPECT_EQ(s.substr(0, 13), "$HCHDG,123.4,");
  EXPECT_EQ(s.substr(s.size() - 2), "\r\n");
  uint16_t dd = 0;
  ASSERT_TRUE(parse(s, &dd));
  EXPECT_EQ(dd, 1234);
}

TEST(CompassTx, BytesOneFrameApartAtTheBaudRate) {
  CompassFormat f;  // 9600 8N1
  CompassTx tx(f, kF);
  EXPECT_EQ(tx.frame_cycles(), 15360u);  // 10 bits / 9600 baud at 14.7456 MHz
  ASSERT_TRUE(tx.send(12.5, 1000));
  EXPECT_FALSE(tx.send(13.0, 1001));  // still sending
  std::string got;
  uint64_t prev = 1000;
  while (auto b = tx.next_byte()) {
    EXPECT_EQ(b->cycle - prev, tx.frame_cycles());
    prev = b->cycle;
    got += static_cast<char>(b->value);
    tx.pop_byte();
  }
  EXPECT_EQ(got, compass_sentence(f, 12.5));
  EXPECT_TRUE(tx.send(13.0, prev));
}

TEST(EncoderPulser, OnePulsePerSlotEitherWayInsideTheWindow) {
  EncoderPulser e(kF);
  e.set_count(100, 0, us(5000));  // the first count is the reference
  EXPECT_FALSE(e.next_edge());
  e.set_count(103, 0, us(5000));
  e.set_count(101, us(5000), us(5000));  // backwards: still pulses
  int rises = 0;
  uint64_t last = 0;
  bool level = false;
  while (auto x = e.next_edge()) {
    EXPECT_NE(x->level, level);
    EXPECT_GE(x->cycle, last);
    level = x->level;
    last = x->cycle;
    rises += x->level ? 1 : 0;
    e.pop_edge();
  }
  EXPECT_EQ(rises, 5);
  EXPECT_EQ(e.pulses(), 5u);
  EXPECT_LE(last, us(10000));
}

TEST(PwmMeter, HighTimeAndPeriodFromTheEdges) {
  PwmMeter m(kF);
  EXPECT_FALSE(m.on_edge(false, 10));  // no rise yet
  EXPECT_FALSE(m.on_edge(true, us(100)));
  auto w = m.on_edge(false, us(1600.25));
  ASSERT_TRUE(w);
  EXPECT_NEAR(*w, 1500.25, 0.07);
  m.on_edge(true, us(20100));
  EXPECT_NEAR(m.last_period_us(), 20000.0, 0.07);
  EXPECT_EQ(m.pulses(), 1u);
}

}  // namespace
