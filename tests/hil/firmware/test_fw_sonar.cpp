// SRF05 schedule and echo timing (fw_sonar), and the timer arithmetic of
// fw_clock.h, on the host.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <vector>

#include "echorig/fw/fw_clock.h"
#include "echorig/fw/fw_sonar.h"

namespace {

// Drives fw_sonar like the main loop does, every step_us, with sonar i
// echoing width[i] us (0 = nothing) starting delay_us after its trigger.
struct Sim {
  fw_sonar_t s{};
  uint32_t now = 1000;
  std::vector<std::pair<uint32_t, uint8_t>> fired;  // (time, mask)
  struct Ev {
    uint32_t t;
    uint8_t bit;
    bool rise;
  };
  std::vector<Ev> pending;
  uint8_t levels = 0;
  uint32_t width[6] = {0, 0, 0, 0, 0, 0};
  uint32_t delay_us = 700;

  void run_until(uint32_t t_end, uint32_t step_us = 100) {
    while (now < t_end) {
      // deliver due edges in time order
      for (;;) {
        size_t best = pending.size();
        for (size_t i = 0; i < pending.size(); ++i)
          if (pending[i].t <= now && (best == pending.size() || pending[i].t < pending[best].t))
            best = i;
        if (best == pending.size()) break;
        Ev e = pending[best];
        pending.erase(pending.begin() + static_cast<long>(best));
        levels = e.rise ? static_cast<uint8_t>(levels | e.bit)
                        : static_cast<uint8_t>(levels & ~e.bit);
        fw_sonar_edge(&s, levels, FW_SONAR_E8(e.t));
      }
      fw_sonar_tick(&s, now);
      uint8_t m = fw_sonar_due(&s, now);
      if (m) {
        uint32_t t = now + 10;
        fired.emplace_back(t, m);
        fw_sonar_fired(&s, m, t);
        for (int i = 0; i < 6; ++i) {
          uint8_t bit = static_cast<uint8_t>(1u << i);
          if ((m & bit) && width[i]) {
            pending.push_back({t + delay_us, bit, true});
            pending.push_back({t + delay_us + width[i], bit, false});
          }
        }
      }
      now += step_us;
    }
  }
};

// All six at once, one ping per 50 ms: still a valid schedule (the timing
// tests below use it to see six echoes per ping).
const uint8_t kAllSix[1] = {0x3F};
void init_all_six(fw_sonar_t* s) { ASSERT_EQ(fw_sonar_init(s, kAllSix, 1, 50000), 0); }

// Every trigger of a sonar, in order.
std::map<int, std::vector<uint32_t>> pings_per_sonar(const Sim& sim) {
  std::map<int, std::vector<uint32_t>> by;
  for (const auto& [t, m] : sim.fired)
    for (int b = 0; b < 6; ++b)
      if (m & (1 << b)) by[b].push_back(t);
  return by;
}

TEST(FwSonar, DefaultFiresTheCrossTalkFreeGroupsEachSonarOncePer100ms) {
  Sim sim;
  ASSERT_EQ(fw_sonar_init(&sim.s, nullptr, 0, 0), -1);  // bad input -> defaults
  ASSERT_EQ(sim.s.n_groups, 3);
  // U1+U5, U2+U6, U3+U4: the sim's sonar_crosstalk_free_groups()
  EXPECT_EQ(sim.s.groups[0], 0x11);
  EXPECT_EQ(sim.s.groups[1], 0x22);
  EXPECT_EQ(sim.s.groups[2], 0x0C);
  EXPECT_EQ(sim.s.interval_us, 33333u);
  for (int i = 0; i < 6; ++i) sim.width[i] = 29000;  // long echoes: windows nearly full
  sim.run_until(1000 + 1000000);
  ASSERT_GE(sim.fired.size(), 29u);
  ASSERT_LE(sim.fired.size(), 31u);
  for (size_t i = 1; i < sim.fired.size(); ++i) {
    EXPECT_EQ(sim.fired[i].second, sim.s.groups[i % 3]);
    const uint32_t gap = sim.fired[i].first - sim.fired[i - 1].first;
    // the previous group's windows (delay + echo) closed before this ping
    EXPECT_GE(gap, sim.delay_us + 29000u) << i;
    EXPECT_GE(gap, FW_SONAR_MIN_GAP_US) << i;
    EXPECT_LE(gap, 33333u + 200u) << i;  // the grid, at most one loop pass late
  }
  for (const auto& [b, ts] : pings_per_sonar(sim)) {
    ASSERT_GE(ts.size(), 9u) << "U" << b + 1;
    for (size_t i = 1; i < ts.size(); ++i) {
      EXPECT_GE(ts[i] - ts[i - 1], 99900u) << "U" << b + 1;
      EXPECT_LE(ts[i] - ts[i - 1], 100200u) << "U" << b + 1;
    }
  }
  // on the grid: 30 slots take 30 x 33.333 ms, not 30 x (33.333 ms + lateness)
  EXPECT_LE(sim.fired.back().first - sim.fired.front().first, 29u * 33333u + 200u);
}

TEST(FwSonar, LateSlotsSlipTheGridAndNoSonarPingsTwiceWithin50ms) {
  for (const int n : {1, 2, 3}) {
    Sim sim;
    const uint8_t groups[3] = {0x03, 0x0C, 0x30};
    const uint32_t interval = n == 1 ? 50000u : 31000u;  // the least each allows
    ASSERT_EQ(fw_sonar_init(&sim.s, groups, static_cast<uint8_t>(n), interval), 0);
    // slow loop passes (3 ms) make slots late: the rules must still hold
    sim.run_until(2000000, 3000);
    ASSERT_GE(sim.fired.size(), 30u);
    for (size_t i = 0; i < sim.fired.size(); ++i) {
      EXPECT_EQ(sim.fired[i].second, groups[i % n]) << i;
      if (i > 0) {
        EXPECT_GE(sim.fired[i].first - sim.fired[i - 1].first, interval) << i;
      }
    }
    for (const auto& [b, ts] : pings_per_sonar(sim))
      for (size_t i = 1; i < ts.size(); ++i) EXPECT_GE(ts[i] - ts[i - 1], 50000u) << "U" << b + 1;
  }
}

TEST(FwSonar, BadConfigurationIsRefused) {
  fw_sonar_t s{};
  const uint8_t g_ok[1] = {0x01};
  const uint8_t g_zero[2] = {0x01, 0x00};
  const uint8_t g_bits[1] = {0x40};
  const uint8_t g_two[2] = {0x03, 0x0C};
  const uint8_t g_overlap[2] = {0x03, 0x06};  // U2 in both
  EXPECT_EQ(fw_sonar_init(&s, g_ok, 1, 49999), -1);  // one group: 50 ms per sonar
  EXPECT_EQ(fw_sonar_init(&s, g_two, 2, 30999), -1);  // inside the last window
  EXPECT_EQ(fw_sonar_init(&s, g_overlap, 2, 50000), -1);
  EXPECT_EQ(fw_sonar_init(&s, g_zero, 2, 50000), -1);
  EXPECT_EQ(fw_sonar_init(&s, g_bits, 1, 50000), -1);
  EXPECT_EQ(fw_sonar_init(&s, g_ok, 7, 50000), -1);
  EXPECT_EQ(s.groups[0], 0x11);  // left at the default
  EXPECT_EQ(fw_sonar_init(&s, g_ok, 1, 60000), 0);
  EXPECT_EQ(s.interval_us, 60000u);
  EXPECT_EQ(fw_sonar_init(&s, g_two, 2, 31000), 0);
  EXPECT_EQ(s.gap_us, FW_SONAR_MIN_GAP_US);
}

TEST(FwSonar, EchoWidthsAreTimedToTheMicrosecond) {
  Sim sim;
  init_all_six(&sim.s);
  const uint32_t w[6] = {100, 1234, 6000, 17777, 24999, 29000};
  for (int i = 0; i < 6; ++i) sim.width[i] = w[i];
  sim.delay_us = 450;
  sim.run_until(200000, 37);  // loop pass length unrelated to the edges
  uint16_t out[6];
  uint8_t fresh = fw_sonar_take(&sim.s, out);
  EXPECT_EQ(fresh, 0x3F);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(out[i], w[i]) << "U" << i + 1;
  EXPECT_EQ(fw_sonar_take(&sim.s, out), 0);  // nothing new since
}

// A width is rounded once from the edges' eighths of a us: edges on the
// board's 0.54 us timer ticks give the nearest us, where flooring each
// edge to the us first could be off by one more.
TEST(FwSonar, WidthsFromSubMicrosecondEdgesAreRoundedOnce) {
  fw_sonar_t s{};
  init_all_six(&s);
  const uint32_t t0 = 1000;
  ASSERT_EQ(fw_sonar_due(&s, t0), 0x3F);
  fw_sonar_fired(&s, 0x3F, t0);
  // U1: 1799.875 us -> 1800; U2: 1800.5 -> 1801 (half up); U3: 1800.375 -> 1800
  const uint32_t rise = FW_SONAR_E8(t0 + 700u) + 7u;
  fw_sonar_edge(&s, 0x07, rise);
  fw_sonar_edge(&s, 0x06, rise + 8u * 1800u - 1u);
  fw_sonar_edge(&s, 0x04, rise + 8u * 1800u + 4u);
  fw_sonar_edge(&s, 0x00, rise + 8u * 1800u + 3u);
  fw_sonar_tick(&s, t0 + 31000u);
  uint16_t out[6];
  fw_sonar_take(&s, out);
  EXPECT_EQ(out[0], 1800);
  EXPECT_EQ(out[1], 1801);
  EXPECT_EQ(out[2], 1800);
}

TEST(FwSonar, NoEchoWithin30msIsNoEcho) {
  Sim sim;
  init_all_six(&sim.s);
  sim.width[0] = 0;      // never rises
  sim.width[1] = 31000;  // falls after the 30 ms window
  sim.width[2] = 2000;   // normal
  sim.delay_us = 600;
  sim.run_until(1000 + 30000);  // inside the first window: nothing yet
  uint16_t out[6];
  fw_sonar_take(&sim.s, out);
  EXPECT_EQ(out[0], FW_SONAR_NO_ECHO);
  EXPECT_EQ(out[2], 2000);
  EXPECT_NE(sim.s.active & 0x01, 0);  // U1 still waiting at 29.99 ms
  sim.run_until(1000 + 32000);
  EXPECT_EQ(sim.s.active, 0);  // timed out
  uint8_t fresh = fw_sonar_take(&sim.s, out);
  EXPECT_NE(fresh & 0x01, 0);
  EXPECT_EQ(out[0], FW_SONAR_NO_ECHO);
  EXPECT_EQ(out[1], FW_SONAR_NO_ECHO);
  EXPECT_EQ(out[3], FW_SONAR_NO_ECHO);
  // a reading is replaced by "no echo" when the object goes away
  sim.width[2] = 0;
  sim.run_until(1000 + 120000);
  fw_sonar_take(&sim.s, out);
  EXPECT_EQ(out[2], FW_SONAR_NO_ECHO);
}

TEST(FwSonar, EchoAcrossTimerWrapIsTimedRight) {
  fw_sonar_t s{};
  init_all_six(&s);
  const uint32_t t0 = 0xFFFFFFFFu - 5000u;  // board_micros() wraps mid-echo
  ASSERT_EQ(fw_sonar_due(&s, t0), 0x3F);
  fw_sonar_fired(&s, 0x3F, t0);
  fw_sonar_edge(&s, 0x10, FW_SONAR_E8(t0 + 700u));
  fw_sonar_tick(&s, t0 + 3000u);
  fw_sonar_edge(&s, 0x00, FW_SONAR_E8(t0 + 700u + 15000u));  // wrapped: small number
  fw_sonar_tick(&s, t0 + 31000u);
  uint16_t out[6];
  EXPECT_EQ(fw_sonar_take(&s, out), 0x3F);
  EXPECT_EQ(out[4], 15000);
  EXPECT_EQ(out[0], FW_SONAR_NO_ECHO);
  EXPECT_EQ(fw_sonar_due(&s, t0 + 49000u), 0);  // not before 50 ms
  EXPECT_EQ(fw_sonar_due(&s, t0 + 50000u), 0x3F);
}

TEST(FwClock, ServoTicksAndTimeBaseAreExact) {
  EXPECT_EQ(FW_TIMER_HZ, 1843200UL);
  EXPECT_EQ(FW_SERVO_PERIOD_TICKS, fw_us_to_ticks(20000));
  EXPECT_EQ(FW_UBRR(115200UL), 7UL);
  EXPECT_EQ(FW_UBRR(9600UL), 95UL);
  // baud error 0: F_CPU / (16 (UBRR + 1)) == baud
  EXPECT_EQ(FW_F_CPU_HZ / (16UL * (FW_UBRR(115200UL) + 1UL)), 115200UL);
  for (uint32_t us = 1300; us <= 1700; ++us) {
    uint32_t t = fw_us_to_ticks(us);
    double back = static_cast<double>(t) * 1e6 / static_cast<double>(FW_TIMER_HZ);
    EXPECT_LE(std::abs(back - us), 0.5 * 1e6 / FW_TIMER_HZ + 1e-9) << us;  // half a tick
    EXPECT_LT(fw_us_to_ticks(us), fw_us_to_ticks(us + 1)) << "1 us resolution at " << us;
  }
  // the time base period: 1152 ticks are exactly 625 us, and the in-period
  // conversion is the exact floor for every tick count
  EXPECT_EQ(static_cast<unsigned long>(FW_TB_PERIOD_TICKS) * FW_TICKS_DEN,
            static_cast<unsigned long>(FW_TB_PERIOD_US) * FW_TICKS_NUM);
  for (uint16_t t = 0; t < FW_TB_PERIOD_TICKS; ++t)
    ASSERT_EQ(fw_tb_ticks_to_us(t), static_cast<uint16_t>(t * 625u / 1152u)) << t;
  EXPECT_EQ(fw_tb_ticks_to_us(1151), 624);
  // eighths of a us, the echo edges' unit: whole us x 8 plus the fraction
  for (uint16_t t = 0; t < FW_TB_PERIOD_TICKS; ++t)
    ASSERT_EQ(fw_tb_ticks_to_e8(t) >> 3, fw_tb_ticks_to_us(t)) << t;
  EXPECT_EQ(fw_ticks_to_us(1843200UL), 1000000UL);
  EXPECT_EQ(fw_ticks_to_us(65535UL), 35555UL);
}

}  // namespace
