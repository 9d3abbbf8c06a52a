// The real echorig firmware (hil/firmware, the .elf that is flashed) on the
// emulated ATmega162, driven in-process with SENSOR frames from the HIL
// protocol codec:
//  - every SENSOR tick is answered by a COMMAND, and the PWM the firmware
//    really generates on OC1A/OC1B equals the commanded pulse widths within
//    1 us with a 20 ms +- 1 % period, in every control step;
//  - the sensor stream stops -> the pins go to 1500 us within the stale
//    timeout (period x stale periods, from the BOOT frame) plus one period;
//  - the test-hang build hangs at its tick -> the watchdog resets it and it
//    announces itself again (BOOT with the watchdog reset cause);
//  - the cycles per control tick are reported (benchmarks give the figures).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "../hil_skip.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "board.hpp"

extern "C" {
#include <echorig/hil/protocol.h>
}

namespace {

using echorig::avr::Board;

const uint32_t kFcpu = ECHORIG_AVR_F_CPU;

uint64_t ms_to_cycles(double ms) { return static_cast<uint64_t>(ms * kFcpu / 1e3 + 0.5); }

struct Decoded {
  uint8_t type;
  std::vector<uint8_t> body;
  uint64_t cycle;  // when the frame's last byte was transmitted (approx.)
};

// Collects what the firmware sends, decoded, with timestamps.
struct Link {
  hil_decoder_t dec;
  std::vector<Decoded> frames;
  Link() { hil_decoder_init(&dec); }
  void poll(Board& b) {
    uint8_t buf[512];
    size_t n;
    while ((n = b.uart_take(buf, sizeof buf)) > 0) {
      for (size_t i = 0; i < n; i++) {
        hil_frame_t f;
        if (hil_decoder_feed(&dec, buf[i], &f) == HIL_DEC_FRAME)
          frames.push_back({f.type, std::vector<uint8_t>(f.body, f.body + f.len), b.cycle()});
      }
    }
  }
  const Decoded* last(uint8_t type) const {
    for (auto it = frames.rbegin(); it != frames.rend(); ++it)
      if (it->type == type) return &*it;
    return nullptr;
  }
};

hil_frame_t as_frame(const Decoded& d) {
  hil_frame_t f;
  f.version = HIL_PROTOCOL_VERSION;
  f.type = d.type;
  f.len = static_cast<uint8_t>(d.body.size());
  f.body = d.body.data();
  return f;
}

struct PinSample {
  uint64_t start;  // cycle the period started (rising edge)
  double high_us, period_us;
};

std::unique_ptr<Board> load_fw(const std::string& elf, std::vector<PinSample>* left,
                               std::vector<PinSample>* right) {
  Board::Options opt;
  opt.elf = elf;
  opt.quiet = true;
  EXPECT_EQ(echorig::avr::parse_pin_list("PD5,PE2", opt.pins), "");
  std::string err;
  auto b = Board::load(opt, &err);
  EXPECT_TRUE(b) << err;
  if (!b) return b;
  Board* bp = b.get();
  bp->on_period = [bp, left, right](size_t ch) {
    const auto& p = bp->pins()[ch];
    PinSample s{p.last_rise - p.period_cycles, p.high_us, p.period_us};
    (ch == 0 ? left : right)->push_back(s);
  };
  return b;
}

wf_input_t sensor_input(uint32_t k) {
  wf_input_t in{};
  in.tick = k;
  // a wall on the right drifting in and out, the front mostly clear
  for (int i = 0; i < WF_SONAR_COUNT; i++) {
    uint32_t cm = 20u + ((k * 7u + static_cast<uint32_t>(i) * 13u) % 120u);
    in.echo_us[i] = (i == 0 && k % 9 == 4) ? WF_NO_ECHO : static_cast<uint16_t>(cm * 60u);
  }
  in.azimuth_ddeg = static_cast<uint16_t>((k * 37u) % 3600u);
  in.left_ticks = static_cast<int32_t>(k * 11u);
  in.right_ticks = static_cast<int32_t>(k * 10u);
  return in;
}

void send_sensor(Board& b, uint32_t k) {
  wf_input_t in = sensor_input(k);
  uint8_t wire[HIL_MAX_WIRE];
  size_t n = hil_encode_sensor(&in, wire, sizeof wire);
  ASSERT_GT(n, 0u);
  b.uart_push(wire, n);
}

#define REQUIRE_ELF(path)                                                                 \
  do {                                                                                    \
    if (std::string(path).empty() || access(path, R_OK) != 0)                             \
      ECHORIG_HIL_SKIP("echorig firmware ELF not built (" << path                          \
                   << "): needs avr-gcc and hil/firmware");                                \
  } while (0)

TEST(AvrFirmwareLoop, PinsFollowCommandsThenStaleStop) {
  REQUIRE_ELF(ECHORIG_FW_ELF);
  std::vector<PinSample> left, right;
  auto b = load_fw(ECHORIG_FW_ELF, &left, &right);
  ASSERT_TRUE(b);
  Link link;
  ASSERT_EQ(b->run_until(ms_to_cycles(50)), 0);
  link.poll(*b);
  const Decoded* boot = link.last(HIL_T_BOOT);
  ASSERT_NE(boot, nullptr) << "no BOOT frame after power-on";
  hil_boot_t bt{};
  hil_frame_t bf = as_frame(*boot);
  ASSERT_EQ(hil_unpack_boot(&bf, &bt), 0);
  EXPECT_TRUE(bt.reset_cause & HIL_RESET_POWER_ON);
  EXPECT_EQ(bt.board, HIL_BOARD_ATMEGA162);
  ASSERT_GT(bt.stale_timeout_ms, 0u);

  // 40 control ticks at 100 ms, each answered before the next
  const uint32_t ticks = 40;
  const double period_ms = 100.0;
  std::vector<hil_command_t> cmds;
  std::vector<uint64_t> cmd_cycle;
  uint64_t t = b->cycle();
  for (uint32_t k = 0; k < ticks; k++) {
    send_sensor(*b, k);
    t += ms_to_cycles(period_ms);
    ASSERT_EQ(b->run_until(t), 0);
    size_t before = link.frames.size();
    link.poll(*b);
    bool got = false;
    for (size_t i = before; i < link.frames.size(); i++) {
      if (link.frames[i].type != HIL_T_COMMAND) continue;
      hil_command_t c{};
      hil_frame_t f = as_frame(link.frames[i]);
      ASSERT_EQ(hil_unpack_command(&f, &c), 0);
      EXPECT_EQ(c.tick, k);
      cmds.push_back(c);
      // the pins take the new OCR at the next BOTTOM after the UDR write of
      // the answer's first byte; the frame was polled up to 100 ms later, so
      // use the firmware's tick measurement: answer started at tick end.
      cmd_cycle.push_back(link.frames[i].cycle);
      got = true;
    }
    ASSERT_TRUE(got) << "no COMMAND for tick " << k;
  }
  const uint64_t last_frame = t - ms_to_cycles(period_ms);
  // a stream gap: run for the stale timeout + margin
  ASSERT_EQ(b->run_until(t + ms_to_cycles(bt.stale_timeout_ms + 500.0)), 0);

  // per control step: every PWM period that lies entirely inside a step's
  // window [command sent + 1 period, next SENSOR) shows the commanded pulse
  const uint64_t period_c = ms_to_cycles(20.0);
  const auto& ticks_c = b->tick_cycles();
  ASSERT_GE(ticks_c.size(), ticks);
  double worst = 0;
  size_t checked = 0;
  uint64_t step_start = ms_to_cycles(50);
  for (uint32_t k = 0; k < ticks; k++) {
    // SENSOR k was pushed at step_start; its answer leaves roughly one frame
    // time + the tick's compute later: allow 10 ms, then one PWM period.
    uint64_t from = step_start + ms_to_cycles(10.0) + period_c;
    uint64_t to = step_start + ms_to_cycles(period_ms);
    for (int side = 0; side < 2; side++) {
      const auto& v = side == 0 ? left : right;
      double want = side == 0 ? cmds[k].out.left_pulse_us : cmds[k].out.right_pulse_us;
      for (const auto& s : v) {
        if (s.start < from || s.start + period_c > to) continue;
        double e = std::fabs(s.high_us - want);
        worst = std::max(worst, e);
        EXPECT_LT(e, 1.0) << "tick " << k << (side ? " right" : " left") << ": pin "
                          << s.high_us << " us, commanded " << want << " us";
        EXPECT_NEAR(s.period_us, 20000.0, 200.0);
        checked++;
      }
    }
    step_start += ms_to_cycles(period_ms);
  }
  EXPECT_GE(checked, ticks * 2u * 2u) << "too few PWM periods checked";
  // commanded widths must actually vary, or this proves little
  uint16_t lo = 0xFFFF, hi = 0;
  for (const auto& c : cmds) {
    lo = std::min({lo, c.out.left_pulse_us, c.out.right_pulse_us});
    hi = std::max({hi, c.out.left_pulse_us, c.out.right_pulse_us});
  }
  EXPECT_GT(hi - lo, 50) << "commands did not vary";

  // stale stop: 1500 us from stale timeout + one period after the last frame
  uint64_t stop_by = last_frame + ms_to_cycles(bt.stale_timeout_ms) + 2 * period_c;
  size_t stale_checked = 0;
  for (int side = 0; side < 2; side++) {
    for (const auto& s : side == 0 ? left : right) {
      if (s.start < stop_by) continue;
      EXPECT_NEAR(s.high_us, 1500.0, 1.0) << (side ? "right" : "left") << " not stopped";
      stale_checked++;
    }
  }
  EXPECT_GE(stale_checked, 20u);
  std::vector<uint32_t> tc(ticks_c.begin(), ticks_c.end());
  std::sort(tc.begin(), tc.end());
  RecordProperty("tick_cycles_min", std::to_string(tc.front()));
  RecordProperty("tick_cycles_median", std::to_string(tc[tc.size() / 2]));
  RecordProperty("tick_cycles_max", std::to_string(tc.back()));
  RecordProperty("pin_worst_error_us", std::to_string(worst));
  printf("control tick cycles: min %u median %u max %u; pin worst error %.3f us\n", tc.front(),
         tc[tc.size() / 2], tc.back(), worst);
}

TEST(AvrFirmwareLoop, HangIsResetByWatchdogAndAnnounced) {
  REQUIRE_ELF(ECHORIG_FW_HANG_ELF);
  std::vector<PinSample> left, right;
  auto b = load_fw(ECHORIG_FW_HANG_ELF, &left, &right);
  ASSERT_TRUE(b);
  Link link;
  ASSERT_EQ(b->run_until(ms_to_cycles(50)), 0);
  link.poll(*b);
  ASSERT_NE(link.last(HIL_T_BOOT), nullptr);
  const uint32_t hang_tick = ECHORIG_FW_TEST_HANG_TICK;
  uint64_t t = b->cycle();
  size_t boots_before = 0;
  for (const auto& f : link.frames) boots_before += f.type == HIL_T_BOOT;
  bool reset_seen = false;
  for (uint32_t k = 0; k <= hang_tick + 20 && !reset_seen; k++) {
    send_sensor(*b, k);
    t += ms_to_cycles(100);
    ASSERT_EQ(b->run_until(t), 0);
    link.poll(*b);
    if (b->resets() > 0) reset_seen = true;
  }
  ASSERT_TRUE(reset_seen) << "the hung firmware was not reset";
  ASSERT_EQ(b->run_until(t + ms_to_cycles(200)), 0);
  link.poll(*b);
  size_t boots = 0;
  for (const auto& f : link.frames) boots += f.type == HIL_T_BOOT;
  EXPECT_GT(boots, boots_before) << "no BOOT after the watchdog reset";
  hil_boot_t bt{};
  hil_frame_t bf = as_frame(*link.last(HIL_T_BOOT));
  ASSERT_EQ(hil_unpack_boot(&bf, &bt), 0);
  EXPECT_TRUE(bt.reset_cause & HIL_RESET_WATCHDOG) << "reset cause " << int(bt.reset_cause);
  // after the reset it starts stopped
  ASSERT_FALSE(left.empty());
  EXPECT_NEAR(left.back().high_us, 1500.0, 1.0);
  EXPECT_NEAR(right.back().high_us, 1500.0, 1.0);
}

// --speed lockstep: host frames enter the MCU exactly one period apart in
// emulated time, whatever the wall-clock gaps between them: the firmware's
// own uptime in consecutive BOOT answers to HELLO differs by the period.
TEST(AvrFirmwareLoop, LockstepSpacesHostFramesOnePeriodApart) {
  REQUIRE_ELF(ECHORIG_FW_ELF);
  int po[2];
  ASSERT_EQ(pipe(po), 0);
  pid_t pid = fork();
  if (pid == 0) {
    dup2(po[1], 1);
    close(po[0]);
    execl(ECHORIG_AVR_EXE, ECHORIG_AVR_EXE, ECHORIG_FW_ELF, "--speed", "lockstep",
          "--lockstep-period", "50", "--quiet", "--lcm-url",
          "udpm://239.255.76.67:17760?ttl=0", static_cast<char*>(nullptr));
    _exit(127);
  }
  close(po[1]);
  std::string line;
  char ch;
  while (read(po[0], &ch, 1) == 1 && ch != '\n') line += ch;
  ASSERT_EQ(line.rfind("pty: ", 0), 0u) << line;
  int fd = open(line.substr(5).c_str(), O_RDWR | O_NOCTTY);
  ASSERT_GE(fd, 0);
  termios t{};
  tcgetattr(fd, &t);
  cfmakeraw(&t);
  tcsetattr(fd, TCSANOW, &t);
  // drop the power-on announcement (BOOT) before asking
  {
    auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(200);
    while (std::chrono::steady_clock::now() < end) {
      pollfd p{fd, POLLIN, 0};
      if (poll(&p, 1, 20) <= 0) continue;
      uint8_t buf[256];
      if (read(fd, buf, sizeof buf) <= 0) break;
    }
  }
  hil_decoder_t dec;
  hil_decoder_init(&dec);
  std::vector<uint32_t> uptimes;
  const int gaps_ms[] = {0, 120, 5, 60, 0, 150, 30};
  for (int gap : gaps_ms) {
    std::this_thread::sleep_for(std::chrono::milliseconds(gap));
    uint8_t hello[16];
    size_t n = hil_encode_hello(hello, sizeof hello);
    ASSERT_EQ(write(fd, hello, n), static_cast<ssize_t>(n));
    bool got = false;
    auto end = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (!got && std::chrono::steady_clock::now() < end) {
      pollfd p{fd, POLLIN, 0};
      if (poll(&p, 1, 50) <= 0) continue;
      uint8_t buf[256];
      ssize_t r = read(fd, buf, sizeof buf);
      for (ssize_t i = 0; i < r; i++) {
        hil_frame_t f;
        if (hil_decoder_feed(&dec, buf[i], &f) == HIL_DEC_FRAME && f.type == HIL_T_BOOT) {
          hil_boot_t b{};
          if (hil_unpack_boot(&f, &b) == 0) {
            uptimes.push_back(b.uptime_ms);
            got = true;
          }
        }
      }
    }
    ASSERT_TRUE(got) << "no BOOT answer to HELLO";
  }
  close(fd);
  kill(pid, SIGTERM);
  int st = 0;
  waitpid(pid, &st, 0);
  EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0);
  close(po[0]);
  for (size_t i = 1; i < uptimes.size(); i++)
    EXPECT_NEAR(static_cast<double>(uptimes[i] - uptimes[i - 1]), 50.0, 1.0)
        << "answer " << i << ": uptime " << uptimes[i - 1] << " -> " << uptimes[i];
}

}  // namespace

namespace {

// echorig-avr --speed lockstep on the real firmware, its pty opened raw.
struct LockstepAvr {
  pid_t pid = -1;
  int out = -1;
  int fd = -1;
  explicit LockstepAvr(const char* period_ms) {
    int po[2];
    if (pipe(po) != 0) return;
    pid = fork();
    if (pid == 0) {
      dup2(po[1], 1);
      close(po[0]);
      execl(ECHORIG_AVR_EXE, ECHORIG_AVR_EXE, ECHORIG_FW_ELF, "--speed", "lockstep",
            "--lockstep-period", period_ms, "--quiet", "--lcm-url",
            "udpm://239.255.76.67:17761?ttl=0", static_cast<char*>(nullptr));
      _exit(127);
    }
    close(po[1]);
    out = po[0];
    std::string line;
    char ch;
    while (read(out, &ch, 1) == 1 && ch != '\n') line += ch;
    if (line.rfind("pty: ", 0) != 0) return;
    fd = open(line.substr(5).c_str(), O_RDWR | O_NOCTTY);
    if (fd < 0) return;
    termios t{};
    tcgetattr(fd, &t);
    cfmakeraw(&t);
    tcsetattr(fd, TCSANOW, &t);
  }
  ~LockstepAvr() {
    if (fd >= 0) close(fd);
    if (pid > 0) {
      kill(pid, SIGTERM);
      int st = 0;
      waitpid(pid, &st, 0);
    }
    if (out >= 0) close(out);
  }
  // Every BOOT frame that arrives within `wall_ms` of wall time; with
  // `first`, returns at the first one (the wall time is then only a bound
  // for a loaded host, never what the result depends on).
  std::vector<hil_boot_t> boots_within(int wall_ms, bool first = false) {
    std::vector<hil_boot_t> v;
    hil_decoder_t dec;
    hil_decoder_init(&dec);
    auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(wall_ms);
    while (std::chrono::steady_clock::now() < end && !(first && !v.empty())) {
      pollfd p{fd, POLLIN, 0};
      if (poll(&p, 1, 20) <= 0) continue;
      uint8_t buf[256];
      ssize_t r = read(fd, buf, sizeof buf);
      for (ssize_t i = 0; i < r; i++) {
        hil_frame_t f;
        hil_boot_t b{};
        if (hil_decoder_feed(&dec, buf[i], &f) == HIL_DEC_FRAME && f.type == HIL_T_BOOT &&
            hil_unpack_boot(&f, &b) == 0)
          v.push_back(b);
      }
    }
    return v;
  }
};

}  // namespace

// Lockstep: emulated time stands still while the host is silent, however
// long (no fallback to real-time pacing), and what the MCU said before the
// host's first frame is not passed on (so what the host sees does not
// depend on when it opened the line). The first BOOT the host gets is the
// answer to its HELLO, one boot period into the MCU's life.
TEST(AvrFirmwareLoop, LockstepEmulatedTimeStandsStillWhileTheHostIsSilent) {
  REQUIRE_ELF(ECHORIG_FW_ELF);
  LockstepAvr avr("50");
  ASSERT_GE(avr.fd, 0) << "echorig-avr did not start";
  EXPECT_TRUE(avr.boots_within(1500).empty()) << "output before the host's first frame";
  uint8_t hello[16];
  const size_t n = hil_encode_hello(hello, sizeof hello);
  ASSERT_EQ(write(avr.fd, hello, n), static_cast<ssize_t>(n));
  std::vector<hil_boot_t> b = avr.boots_within(30000, true);
  ASSERT_FALSE(b.empty()) << "no BOOT answer to HELLO";
  // the HELLO enters at the end of the granted first period (50 ms after
  // power-on); uptime counts from the firmware's init, which follows the
  // C runtime's start-up by a fraction of a millisecond
  EXPECT_GE(b[0].uptime_ms, 49u);
  EXPECT_LT(b[0].uptime_ms, 100u) << "emulated time ran while the host was silent";
  EXPECT_TRUE(b[0].reset_cause & HIL_RESET_POWER_ON);
  // silent again: still no time passes, so a second HELLO is answered one
  // period (the one it is granted at its boundary) later
  std::this_thread::sleep_for(std::chrono::milliseconds(700));
  ASSERT_EQ(write(avr.fd, hello, n), static_cast<ssize_t>(n));
  std::vector<hil_boot_t> c = avr.boots_within(30000, true);
  ASSERT_FALSE(c.empty());
  EXPECT_NEAR(static_cast<double>(c.back().uptime_ms - b.back().uptime_ms), 50.0, 1.0);
}
