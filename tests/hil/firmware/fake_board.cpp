#include "fake_board.hpp"

#include <algorithm>

#include "echorig/fw/fw_sonar.h"

namespace fake {
static Board g_board;
Board& board() { return g_board; }
void reset() { g_board = Board{}; }
}  // namespace fake

using fake::g_board;

extern "C" {

void board_init(void) {}
uint8_t board_reset_cause(void) { return g_board.reset_cause; }
uint32_t board_micros(void) { return g_board.now_us; }

void board_servo_set_us(uint16_t l, uint16_t r) {
  g_board.servo_left = std::clamp<uint16_t>(l, BOARD_SERVO_MIN_US, BOARD_SERVO_MAX_US);
  g_board.servo_right = std::clamp<uint16_t>(r, BOARD_SERVO_MIN_US, BOARD_SERVO_MAX_US);
  ++g_board.servo_sets;
}

uint16_t board_serial_read(uint8_t* buf, uint16_t max) {
  uint16_t n = 0;
  while (n < max && !g_board.rx.empty()) {
    buf[n++] = g_board.rx.front();
    g_board.rx.pop_front();
  }
  return n;
}

uint16_t board_serial_write(const uint8_t* buf, uint16_t n) {
  uint16_t room = g_board.tx_capacity;
  uint16_t k = std::min(n, room);
  g_board.tx.insert(g_board.tx.end(), buf, buf + k);
  return k;
}

uint16_t board_serial_tx_free(void) { return g_board.tx_capacity; }
uint16_t board_serial_overruns(void) { return g_board.overruns; }
void board_watchdog_kick(void) { ++g_board.wdt_kicks; }
void board_idle(uint32_t max_us) { g_board.now_us += max_us; }

void board_encoders_read(int32_t* l, int32_t* r) {
  *l = g_board.enc_left;
  *r = g_board.enc_right;
}

uint32_t board_sonar_trigger(uint8_t mask) {
  g_board.now_us += 10;  // the 10 us pulse
  uint32_t t = g_board.now_us;
  g_board.triggers.push_back({t, mask});
  for (int i = 0; i < 6; ++i) {
    uint8_t bit = static_cast<uint8_t>(1u << i);
    if (!(mask & bit) || g_board.echo_width_us[i] == 0) continue;
    g_board.edges.push_back({t + g_board.echo_delay_us, bit});  // rise
    g_board.edges.push_back(
        {t + g_board.echo_delay_us + g_board.echo_width_us[i], static_cast<uint8_t>(0x80u | bit)});
  }
  std::stable_sort(g_board.edges.begin(), g_board.edges.end(),
                   [](const fake::Edge& a, const fake::Edge& b) { return a.t_us < b.t_us; });
  return t;
}

uint8_t board_sonar_poll_edge(uint8_t* levels, uint32_t* t_e8) {
  if (g_board.edges.empty() || g_board.edges.front().t_us > g_board.now_us) return 0;
  fake::Edge e = g_board.edges.front();
  g_board.edges.erase(g_board.edges.begin());
  uint8_t bit = e.levels & 0x3Fu;
  if (e.levels & 0x80u)
    g_board.echo_levels = static_cast<uint8_t>(g_board.echo_levels & ~bit);
  else
    g_board.echo_levels = static_cast<uint8_t>(g_board.echo_levels | bit);
  *levels = g_board.echo_levels;
  *t_e8 = FW_SONAR_E8(e.t_us);
  return 1;
}

uint16_t board_compass_read(uint8_t* buf, uint16_t max) {
  uint16_t n = 0;
  while (n < max && !g_board.compass.empty()) {
    buf[n++] = g_board.compass.front();
    g_board.compass.pop_front();
  }
  return n;
}

}  // extern "C"
