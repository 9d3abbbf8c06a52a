// The compass sentence parser (fw_compass) on good and garbage input.
#include <gtest/gtest.h>

#include <cctype>
#include <cstdio>
#include <random>
#include <string>

#include "echorig/fw/fw_compass.h"
#include "nmea_util.hpp"

namespace {

using fwtest::nmea;

int feed(fw_compass_t& c, const std::string& s) {
  int got = 0;
  for (char ch : s) got += fw_compass_feed(&c, static_cast<uint8_t>(ch));
  return got;
}

TEST(FwCompass, ParsesHeadingSentences) {
  fw_compass_t c;
  fw_compass_init(&c);
  struct {
    const char* body;
    uint16_t ddeg;
  } cases[] = {
      {"HCHDG,123.4,,,,", 1234}, {"HCHDM,0.0,M", 0},   {"HCHDT,359.9,T", 3599},
      {"HCHDG,7,,,,", 70},       {"IIHDG,45.25,0.0,E,1.0,W", 453}, {"HCHDG,359.96,,,,", 0},
      {"HCHDG,12.349,,,,", 123}, {"HCHDT,270.05,T", 2701},
  };
  for (const auto& k : cases) {
    EXPECT_EQ(feed(c, nmea(k.body)), 1) << k.body;
    EXPECT_EQ(c.azimuth_ddeg, k.ddeg) << k.body;
  }
  EXPECT_EQ(c.good, sizeof cases / sizeof cases[0]);
  EXPECT_EQ(c.errors, 0);
  // lower-case checksum digits are fine
  std::string s = nmea("HCHDG,10.0,,,,");
  for (size_t i = s.size() - 4; i < s.size() - 2; ++i)
    s[i] = static_cast<char>(std::tolower(static_cast<unsigned char>(s[i])));
  EXPECT_EQ(feed(c, s), 1);
  EXPECT_EQ(c.azimuth_ddeg, 100);
}

// Every heading with 0 to 3 decimals rounds half up to the nearest 0.1
// degree (integer arithmetic on the digits as written; 359.95 and up wrap
// to 0).
TEST(FwCompass, EveryHeadingRoundsToTheNearestTenth) {
  fw_compass_t c;
  fw_compass_init(&c);
  int n = 0;
  for (int decimals = 0; decimals <= 3; ++decimals) {
    const int unit = decimals == 0 ? 1 : decimals == 1 ? 10 : decimals == 2 ? 100 : 1000;
    for (int v = 0; v < 360 * unit; ++v) {
      char body[32];
      if (decimals == 0)
        std::snprintf(body, sizeof body, "HCHDT,%d,T", v);
      else
        std::snprintf(body, sizeof body, "HCHDT,%d.%0*d,T", v / unit, decimals, v % unit);
      // tenths, rounded half up: (v * 10 + unit / 2) / unit
      const int want = ((v * 10 + unit / 2) / unit) % 3600;
      ASSERT_EQ(feed(c, nmea(body)), 1) << body;
      ASSERT_EQ(c.azimuth_ddeg, want) << body;
      ++n;
    }
  }
  EXPECT_EQ(c.good, static_cast<uint16_t>(n));
  EXPECT_EQ(c.errors, 0);
}

TEST(FwCompass, RejectsBadSentencesAndKeepsTheLastHeading) {
  fw_compass_t c;
  fw_compass_init(&c);
  ASSERT_EQ(feed(c, nmea("HCHDG,90.0,,,,")), 1);
  const std::string bad[] = {
      "$HCHDG,91.0,,,,*00\r\n",       // wrong checksum
      nmea("HCHDG,360.0,,,,"),        // out of range
      nmea("HCHDG,,,,,"),             // empty heading
      nmea("HCHDG,1.2.3,,,,"),        // two dots
      nmea("HCHDG,12a,,,,"),          // not a number
      nmea("HCHDG,1234,,,,"),         // four digits
      nmea("HCHDG,1.2345,,,,"),       // too many decimals
      nmea("GPGGA,123519,4807.038,N"),// another sentence
      nmea("HCXDG,10.0"),             // not a heading
      "$HCHDG,92.0,,,,*4",            // truncated checksum, then a new '$'
      "$HCHDG,93.0,,,,*G1\r\n",       // bad hex
      "$HCHDG,94.0\n,,,*11\r\n",      // control char inside
  };
  for (const auto& s : bad) EXPECT_EQ(feed(c, s), 0) << s;
  EXPECT_EQ(c.azimuth_ddeg, 900);
  EXPECT_GE(c.errors, 11);
  // a too-long line
  std::string longline = "$HCHDG,95.0," + std::string(100, 'x');
  EXPECT_EQ(feed(c, longline), 0);
  // and the parser resyncs at the next '$'
  EXPECT_EQ(feed(c, nmea("HCHDG,96.5,,,,")), 1);
  EXPECT_EQ(c.azimuth_ddeg, 965);
}

TEST(FwCompass, RandomGarbageNeverYieldsAHeadingAndResyncs) {
  fw_compass_t c;
  fw_compass_init(&c);
  std::mt19937 rng(42);
  std::uniform_int_distribution<int> byte(0, 255);
  int spurious = 0;
  for (int i = 0; i < 200000; ++i) {
    uint8_t b = static_cast<uint8_t>(byte(rng));
    spurious += fw_compass_feed(&c, b);
  }
  // random bytes essentially never form a checksummed heading sentence
  EXPECT_LE(spurious, 2);
  EXPECT_EQ(feed(c, nmea("HCHDG,12.3,,,,")), 1);
  EXPECT_EQ(c.azimuth_ddeg, 123);
}

}  // namespace
