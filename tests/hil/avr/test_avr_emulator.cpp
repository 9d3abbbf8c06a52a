// Tests of echorig-avr, the emulated ATmega162 board: the ELF/MCU check,
// USART0 (URSEL routing, frame timing, the pty bridge with flow control),
// Timer1/Timer3 fast PWM mode 14 with run-time OCR updates, the watchdog
// reset, EEPROM, crash handling, the command line, and the real echorig
// firmware's servo pins after boot.
//
// The test firmwares are hil/avr/testfw/*.c built with avr-gcc at the
// firmware's F_CPU; the expected values are computed from the same
// constants (pwm_table.h, the clock), never hard-coded results.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <termios.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <random>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <echorig/avr_pins_t.hpp>
#include <gtest/gtest.h>

#include "../hil_skip.hpp"
#include <lcm/lcm-cpp.hpp>

#include "board.hpp"
#include "pwm_table.h"

namespace {

using echorig::avr::Board;
using echorig::avr::ElfInfo;

const std::string kExe = ECHORIG_AVR_EXE;
const std::string kFwDir = ECHORIG_AVR_TESTFW_DIR;
const uint32_t kFcpu = ECHORIG_AVR_F_CPU;

std::string fw(const std::string& name) { return kFwDir + "/" + name + ".elf"; }

bool exists(const std::string& p) { return access(p.c_str(), R_OK) == 0; }

#define REQUIRE_TESTFW()                                                      \
  do {                                                                        \
    if (!exists(fw("uart_echo")))                                             \
      ECHORIG_HIL_SKIP("test firmwares missing (" << kFwDir                    \
                   << "): needs avr-gcc (gcc-avr, avr-libc)");                 \
  } while (0)

std::string lcm_url(int port) {
  return "udpm://239.255.76.67:" + std::to_string(port) + "?ttl=0";
}

std::unique_ptr<Board> load(const std::string& elf,
                            const std::string& pins = "PD5,PE2,PD4,PB4") {
  Board::Options opt;
  opt.elf = elf;
  opt.quiet = true;
  EXPECT_EQ(echorig::avr::parse_pin_list(pins, opt.pins), "");
  std::string err;
  auto b = Board::load(opt, &err);
  EXPECT_TRUE(b) << err;
  return b;
}

uint64_t us_to_cycles(double us) {
  return static_cast<uint64_t>(us * kFcpu / 1e6 + 0.5);
}

// Runs until `n` bytes were transmitted (or `limit` cycles); returns them.
std::vector<uint8_t> run_for_output(Board& b, size_t n, uint64_t limit,
                                    std::vector<uint64_t>* when = nullptr) {
  std::vector<uint8_t> out;
  uint8_t buf[256];
  const uint64_t step = 64;
  while (out.size() < n && b.cycle() < limit) {
    EXPECT_EQ(b.run_until(b.cycle() + step), 0);
    size_t k = b.uart_take(buf, sizeof buf);
    for (size_t i = 0; i < k; i++) {
      out.push_back(buf[i]);
      if (when) when->push_back(b.cycle());
    }
  }
  return out;
}

// ---------------------------------------------------------------- child process
struct Child {
  pid_t pid = -1;
  int out = -1;  // stdout pipe
  int err = -1;  // stderr pipe
};

Child spawn(const std::vector<std::string>& args) {
  int po[2], pe[2];
  EXPECT_EQ(pipe(po), 0);
  EXPECT_EQ(pipe(pe), 0);
  Child c;
  c.pid = fork();
  if (c.pid == 0) {
    dup2(po[1], 1);
    dup2(pe[1], 2);
    close(po[0]);
    close(pe[0]);
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  close(po[1]);
  close(pe[1]);
  c.out = po[0];
  c.err = pe[0];
  return c;
}

std::string read_all(int fd, int timeout_ms) {
  std::string s;
  char buf[1024];
  auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  while (std::chrono::steady_clock::now() < end) {
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, 50) <= 0) continue;
    ssize_t n = read(fd, buf, sizeof buf);
    if (n <= 0) break;
    s.append(buf, static_cast<size_t>(n));
  }
  return s;
}

// Waits for the child to exit; kills it after timeout_ms. Returns the exit
// status, or -1 if it had to be killed.
int wait_exit(pid_t pid, int timeout_ms) {
  auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  int st = 0;
  while (std::chrono::steady_clock::now() < end) {
    pid_t r = waitpid(pid, &st, WNOHANG);
    if (r == pid) return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  kill(pid, SIGKILL);
  waitpid(pid, &st, 0);
  return -1;
}

struct RunResult {
  int rc;
  std::string out, err;
};

RunResult run_cli(const std::vector<std::string>& args, int timeout_ms = 10000) {
  Child c = spawn(args);
  RunResult r;
  r.err = read_all(c.err, timeout_ms);  // until EOF (exit) or timeout
  r.out = read_all(c.out, 100);
  r.rc = wait_exit(c.pid, 2000);
  close(c.out);
  close(c.err);
  return r;
}

// Reads "pty: PATH" from the child's stdout.
std::string read_pty_line(int fd) {
  std::string s;
  auto end = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (std::chrono::steady_clock::now() < end && s.find('\n') == std::string::npos) {
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, 100) <= 0) continue;
    char ch;
    if (read(fd, &ch, 1) != 1) break;
    s += ch;
  }
  if (s.rfind("pty: ", 0) != 0) return {};
  return s.substr(5, s.find('\n') - 5);
}

// ================================================================ ELF check

TEST(AvrFirmwareCheck, AcceptsAtmega162Elfs) {
  REQUIRE_TESTFW();
  ElfInfo info;
  EXPECT_EQ(echorig::avr::check_firmware(fw("uart_echo"), &info), "");
  EXPECT_TRUE(info.confirmed);
  EXPECT_EQ(info.mmcu_section, "atmega162");
  EXPECT_EQ(info.mmcu_frequency, kFcpu);
  EXPECT_EQ(info.device_note, "atmega162");
  EXPECT_EQ(info.arch, 5u);
  ASSERT_TRUE(info.has_signature);
  EXPECT_EQ(info.signature[0], 0x1E);
  EXPECT_EQ(info.signature[1], 0x94);
  EXPECT_EQ(info.signature[2], 0x04);
  ElfInfo nommcu;
  EXPECT_EQ(echorig::avr::check_firmware(fw("pwm"), &nommcu), "");
  EXPECT_TRUE(nommcu.mmcu_section.empty());
  EXPECT_TRUE(nommcu.confirmed);  // by the device note and the signature
}

TEST(AvrFirmwareCheck, RefusesOtherMcusAndNonFirmware) {
  REQUIRE_TESTFW();
  std::string e = echorig::avr::check_firmware(fw("wrong_m328p"), nullptr);
  EXPECT_NE(e.find("atmega328p"), std::string::npos) << e;
  e = echorig::avr::check_firmware(fw("wrong_m32"), nullptr);  // also avr5
  EXPECT_NE(e.find("atmega32"), std::string::npos) << e;
  e = echorig::avr::check_firmware(fw("wrong_mmcu"), nullptr);
  EXPECT_NE(e.find("atmega164"), std::string::npos) << e;
  EXPECT_NE(e.find(".mmcu"), std::string::npos) << e;
  e = echorig::avr::check_firmware(kFwDir + "/does-not-exist.elf", nullptr);
  EXPECT_NE(e.find("cannot open"), std::string::npos) << e;
  char tmpl[] = "/tmp/echorig-avr-test-XXXXXX";
  int fd = mkstemp(tmpl);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(write(fd, "hello, not an ELF\n", 18), 18);
  close(fd);
  e = echorig::avr::check_firmware(tmpl, nullptr);
  unlink(tmpl);
  EXPECT_NE(e.find("not an ELF"), std::string::npos) << e;
  e = echorig::avr::check_firmware("/proc/self/exe", nullptr);  // a host ELF
  EXPECT_FALSE(e.empty());
  // A FIFO (no writer: open() would wait for ever) and a directory.
  char dtmpl[] = "/tmp/echorig-avr-test-XXXXXX";
  ASSERT_NE(mkdtemp(dtmpl), nullptr);
  const std::string fifo = std::string(dtmpl) + "/fw.elf";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  e = echorig::avr::check_firmware(fifo, nullptr);
  EXPECT_NE(e.find("not a regular file"), std::string::npos) << e;
  unlink(fifo.c_str());
  e = echorig::avr::check_firmware(dtmpl, nullptr);
  EXPECT_NE(e.find("not a regular file"), std::string::npos) << e;
  rmdir(dtmpl);
}

TEST(AvrCli, RefusesOtherMcuWithExit2) {
  REQUIRE_TESTFW();
  RunResult r = run_cli({kExe, fw("wrong_m328p"), "--lcm-url", lcm_url(17750)});
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("atmega328p"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("ATmega162"), std::string::npos) << r.err;
  r = run_cli({kExe, kFwDir + "/missing.elf", "--lcm-url", lcm_url(17750)});
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("missing.elf"), std::string::npos) << r.err;
}

TEST(AvrCli, ValidatesFlags) {
  REQUIRE_TESTFW();
  const std::string url = lcm_url(17750);
  for (const auto& bad : std::vector<std::vector<std::string>>{
           {"--speed", "0"}, {"--speed", "fast"}, {"--freq", "12.5"}, {"--pins", "PE5"},
           {"--pins", "PD5,PD5"}, {"--stop-after", "-1"}, {"--bogus"}, {"--pty-link"},
           {"--lockstep-period", "0"}, {"--speed", "lock"}}) {
    std::vector<std::string> args{kExe, fw("busy"), "--lcm-url", url};
    args.insert(args.end(), bad.begin(), bad.end());
    RunResult r = run_cli(args);
    EXPECT_EQ(r.rc, 2) << bad[0] << " " << (bad.size() > 1 ? bad[1] : "") << ": " << r.err;
    EXPECT_FALSE(r.err.empty());
  }
  RunResult h = run_cli({kExe, "--help"});
  EXPECT_EQ(h.rc, 0);
  EXPECT_NE(h.out.find("--speed"), std::string::npos);
  RunResult none = run_cli({kExe});
  EXPECT_EQ(none.rc, 2);
}

// ================================================================ USART

TEST(AvrUart, FrameTimingWithUrselAnd8N1) {
  REQUIRE_TESTFW();
  auto b = load(fw("uart_echo"));
  ASSERT_TRUE(b);
  ASSERT_EQ(b->frequency(), kFcpu);  // from the .mmcu section
  ASSERT_EQ(b->run_until(us_to_cycles(200)), 0);
  // UBRR0 = 7, U2X = 0, 8N1: 10 bits of 16 * 8 cycles. A core without URSEL
  // routing would have written 0x86 into UBRR0H (UBRR = 0x607).
  const uint64_t frame = 10ull * 16ull * (7 + 1);
  EXPECT_EQ(b->uart0_cycles_per_frame(), frame);
  // wire pacing: N bytes echo back one frame apart
  const size_t n = 200;
  std::vector<uint8_t> in(n);
  for (size_t i = 0; i < n; i++) in[i] = static_cast<uint8_t>(i * 7 + 1);
  uint64_t t0 = b->cycle();
  b->uart_push(in.data(), in.size());
  std::vector<uint64_t> when;
  std::vector<uint8_t> out = run_for_output(*b, n, t0 + 400 * frame, &when);
  ASSERT_EQ(out, in);
  double frames = static_cast<double>(when.back() - t0) / static_cast<double>(frame);
  EXPECT_GE(frames, n * 1.0);
  EXPECT_LE(frames, n + 2.0);
  // steady state: one byte per frame time
  double per = static_cast<double>(when.back() - when[10]) / static_cast<double>(n - 1 - 10);
  EXPECT_NEAR(per, static_cast<double>(frame), static_cast<double>(frame) * 0.01);
}

TEST(AvrUart, FrameTimingWithUbrrHighAnd8E2) {
  REQUIRE_TESTFW();
  auto b = load(fw("uart_echo_8e2"));
  ASSERT_TRUE(b);
  ASSERT_EQ(b->run_until(us_to_cycles(200)), 0);
  // UBRR0 = 383 (UBRR0H = 1, 2400 baud), 8 data + even parity + 2 stop
  const uint64_t frame = 12ull * 16ull * (383 + 1);
  EXPECT_EQ(b->uart0_cycles_per_frame(), frame);
  const uint8_t msg[] = "echo at 2400 8E2";
  uint64_t t0 = b->cycle();
  b->uart_push(msg, sizeof msg);
  std::vector<uint64_t> when;
  std::vector<uint8_t> out = run_for_output(*b, sizeof msg, t0 + 40 * frame, &when);
  ASSERT_EQ(out, std::vector<uint8_t>(msg, msg + sizeof msg));
  double frames = static_cast<double>(when.back() - t0) / static_cast<double>(frame);
  EXPECT_GE(frames, sizeof msg * 1.0);
  EXPECT_LE(frames, sizeof msg + 2.0);
}

TEST(AvrUart, UbrrhUcsrcReadBackAsOnTheChip) {
  REQUIRE_TESTFW();
  auto b = load(fw("ursel_read"));
  ASSERT_TRUE(b);
  std::vector<uint8_t> out = run_for_output(*b, 3, us_to_cycles(100e3));
  // UBRR0 = 383 -> UBRR0H = 1; UCSR0C written 0xAE (URSEL | 8E2)
  EXPECT_EQ(out, (std::vector<uint8_t>{0x01, 0xAE, 0x01}));
}

TEST(AvrUart, EchoThroughPtyLosesNoByte) {
  REQUIRE_TESTFW();
  Child c = spawn({kExe, fw("uart_echo"), "--speed", "max", "--quiet", "--lcm-url",
                   lcm_url(17751)});
  std::string pty = read_pty_line(c.out);
  ASSERT_FALSE(pty.empty()) << "no 'pty: PATH' line; stderr: " << read_all(c.err, 500);
  int fd = open(pty.c_str(), O_RDWR | O_NOCTTY);
  ASSERT_GE(fd, 0) << pty;
  termios t{};
  ASSERT_EQ(tcgetattr(fd, &t), 0);
  cfmakeraw(&t);
  cfsetspeed(&t, B115200);
  ASSERT_EQ(tcsetattr(fd, TCSANOW, &t), 0);
  // every byte value, then a 3 KB random burst written at once (far more
  // than simavr's 64-byte FIFO): flow control must deliver all of it
  std::vector<uint8_t> in;
  for (int i = 0; i < 256; i++) in.push_back(static_cast<uint8_t>(i));
  std::mt19937 rng(162);
  for (int i = 0; i < 3072; i++) in.push_back(static_cast<uint8_t>(rng()));
  ASSERT_EQ(write(fd, in.data(), in.size()), static_cast<ssize_t>(in.size()));
  std::vector<uint8_t> out;
  auto end = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  uint8_t buf[1024];
  while (out.size() < in.size() && std::chrono::steady_clock::now() < end) {
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, 100) <= 0) continue;
    ssize_t n = read(fd, buf, sizeof buf);
    if (n > 0) out.insert(out.end(), buf, buf + n);
  }
  close(fd);
  EXPECT_EQ(out.size(), in.size());
  EXPECT_TRUE(out == in) << "echoed bytes differ";
  kill(c.pid, SIGTERM);
  EXPECT_EQ(wait_exit(c.pid, 5000), 0) << "SIGTERM must end echorig-avr with 0";
  close(c.out);
  close(c.err);
}

TEST(AvrUart, PtyLinkIsCreatedAndRemoved) {
  REQUIRE_TESTFW();
  char dir[] = "/tmp/echorig-avr-link-XXXXXX";
  ASSERT_NE(mkdtemp(dir), nullptr);
  std::string link = std::string(dir) + "/ttyAVR0";
  Child c = spawn({kExe, fw("uart_echo"), "--pty-link", link, "--quiet", "--lcm-url",
                   lcm_url(17752)});
  std::string pty = read_pty_line(c.out);
  ASSERT_FALSE(pty.empty());
  char target[256] = {};
  ASSERT_GT(readlink(link.c_str(), target, sizeof target - 1), 0);
  EXPECT_EQ(pty, target);
  kill(c.pid, SIGINT);
  EXPECT_EQ(wait_exit(c.pid, 5000), 0);
  EXPECT_NE(access(link.c_str(), F_OK), 0) << "link left behind";
  rmdir(dir);
  close(c.out);
  close(c.err);
}

// A --pty-link that is refused is bad input (exit 2), and what was there is
// left untouched: an existing regular file, a directory, a path whose
// directory does not exist.
TEST(AvrUart, RefusedPtyLinkExits2AndTouchesNothing) {
  REQUIRE_TESTFW();
  char dir[] = "/tmp/echorig-avr-refuse-XXXXXX";
  ASSERT_NE(mkdtemp(dir), nullptr);
  const std::string file = std::string(dir) + "/a-file";
  FILE* f = fopen(file.c_str(), "w");
  ASSERT_NE(f, nullptr);
  fputs("keep me\n", f);
  fclose(f);
  const std::string sub = std::string(dir) + "/a-dir";
  ASSERT_EQ(mkdir(sub.c_str(), 0700), 0);
  for (const std::string& link : {file, sub, std::string(dir) + "/missing/ttyAVR0"}) {
    RunResult r = run_cli({kExe, fw("uart_echo"), "--pty-link", link, "--quiet", "--lcm-url",
                           lcm_url(17756)});
    EXPECT_EQ(r.rc, 2) << link << ": " << r.err;
    EXPECT_NE(r.err.find("--pty-link " + link), std::string::npos) << r.err;
  }
  struct stat st{};
  ASSERT_EQ(stat(file.c_str(), &st), 0);
  EXPECT_TRUE(S_ISREG(st.st_mode));
  EXPECT_EQ(st.st_size, 8);
  ASSERT_EQ(stat(sub.c_str(), &st), 0);
  EXPECT_TRUE(S_ISDIR(st.st_mode));
  unlink(file.c_str());
  rmdir(sub.c_str());
  rmdir(dir);
}

// ================================================================ PWM

TEST(AvrPwm, Timer1Mode14WithRuntimeOcrUpdates) {
  REQUIRE_TESTFW();
  auto b = load(fw("pwm"));
  ASSERT_TRUE(b);
  const double tick_us = 8.0 * 1e6 / kFcpu;  // clk/8
  const double period_us = (TFW_PWM_TOP + 1) * tick_us;
  const unsigned long table_us[TFW_TABLE_N] = TFW_TABLE_US;
  double expect[TFW_TABLE_N];
  for (int i = 0; i < TFW_TABLE_N; i++) expect[i] = static_cast<double>(TFW_OCR(table_us[i]) + 1) * tick_us;
  struct Sample {
    double high, period;
  };
  std::vector<Sample> pd5;
  b->on_period = [&](size_t ch) {
    if (ch == 0) pd5.push_back({b->pins()[0].high_us, b->pins()[0].period_us});
  };
  ASSERT_EQ(b->run_until(us_to_cycles(1.5e6)), 0);  // 75 periods
  ASSERT_GE(pd5.size(), 70u);
  double worst = 0;
  std::vector<int> idx;
  for (const auto& s : pd5) {
    EXPECT_NEAR(s.period, 20000.0, 200.0);  // 20 ms +- 1 %
    EXPECT_NEAR(s.period, period_us, 0.5);
    int best = 0;
    for (int i = 1; i < TFW_TABLE_N; i++)
      if (std::fabs(s.high - expect[i]) < std::fabs(s.high - expect[best])) best = i;
    double e = std::fabs(s.high - expect[best]);
    worst = std::max(worst, e);
    EXPECT_LT(e, 1.0) << "pulse " << s.high << " us is no commanded width";
    idx.push_back(best);
  }
  // the commanded sequence from the first period on, each value for exactly
  // TFW_HOLD periods: a write lands in the period after the one it was made
  // in (double buffering), never cuts or stretches the pulse in progress
  ASSERT_FALSE(idx.empty());
  EXPECT_EQ(idx[0], 0);
  size_t run = 1;
  for (size_t i = 1; i < idx.size(); i++) {
    if (idx[i] == idx[i - 1]) {
      run++;
      continue;
    }
    EXPECT_EQ(idx[i], (idx[i - 1] + 1) % TFW_TABLE_N) << "at period " << i;
    EXPECT_EQ(run, static_cast<size_t>(TFW_HOLD)) << "run ending at period " << i;
    run = 1;
  }
  std::set<int> seen(idx.begin(), idx.end());
  EXPECT_EQ(seen.size(), static_cast<size_t>(TFW_TABLE_N));
  RecordProperty("worst_error_us", std::to_string(worst));
  // OC1B constant; Timer3 (ICR3 written while running) on OC3A / OC3B
  const auto& p = b->pins();
  EXPECT_NEAR(p[1].high_us, static_cast<double>(TFW_OCR1B + 1) * tick_us, 1.0);
  EXPECT_NEAR(p[2].high_us, static_cast<double>(TFW_OCR3A + 1) * tick_us, 1.0);
  EXPECT_NEAR(p[3].high_us, static_cast<double>(TFW_OCR3B + 1) * tick_us, 1.0);
  for (int i = 1; i < 4; i++) {
    EXPECT_NEAR(p[i].period_us, period_us, 0.5) << p[i].spec.name;
    EXPECT_GE(p[i].periods, 70u) << p[i].spec.name;
  }
}

TEST(AvrPwm, PinWithoutDdrOutputIsNotMeasured) {
  REQUIRE_TESTFW();
  // pwm.c drives PD5/PE2/PD4/PB4 only; PB1 (OC2) stays an input
  auto b = load(fw("pwm"), "PD5,PB1");
  ASSERT_TRUE(b);
  ASSERT_EQ(b->run_until(us_to_cycles(100e3)), 0);
  EXPECT_GT(b->pins()[0].edges, 4u);
  EXPECT_EQ(b->pins()[1].edges, 0u);
}

// ================================================================ watchdog, EEPROM

TEST(AvrWatchdog, HungFirmwareIsResetWithWdrf) {
  REQUIRE_TESTFW();
  auto b = load(fw("wdt"));
  ASSERT_TRUE(b);
  std::vector<uint64_t> when;
  std::vector<uint8_t> out = run_for_output(*b, 16, us_to_cycles(500e3), &when);
  ASSERT_EQ(out.size(), 16u);
  // first boot: power-on reset
  EXPECT_EQ(out[0], 'R');
  EXPECT_EQ(out[1] & 0x1F, 0x01) << "PORF";
  for (int i = 2; i < 7; i++) EXPECT_EQ(out[i], 'k');
  EXPECT_EQ(out[7], 'H');
  // after the hang: watchdog reset, WDRF (bit 3) set, PORF clear
  EXPECT_EQ(out[8], 'R');
  EXPECT_EQ(out[9] & 0x1F, 0x08) << "WDRF";
  EXPECT_GE(b->resets(), 1u);
  // WDTO_30MS after the last kick (the 'k' just before 'H')
  double ms = static_cast<double>(when[8] - when[6]) * 1e3 / kFcpu;
  EXPECT_GT(ms, 25.0);
  EXPECT_LT(ms, 40.0);
}

// ATmega162 semantics, not the newer AVRs' that simavr's generic watchdog
// follows: after a watchdog reset WDTCR reads 0 and the watchdog stays off
// (no wdt_disable in the probe's start-up code), and the timed WDCE
// sequence turns it off with WDRF still set. See testfw/wdt_probe.c.
TEST(AvrWatchdog, AfterAWatchdogResetItStaysOffUntilEnabled) {
  REQUIRE_TESTFW();
  auto b = load(fw("wdt_probe"));
  ASSERT_TRUE(b);
  std::vector<uint8_t> out = run_for_output(*b, 64, us_to_cycles(1.5e6));
  const std::vector<uint8_t> expect{'R', 0x01, 0x00, 1, 'R', 0x08, 0x00, 2, 'a', 'd', 'E'};
  ASSERT_GE(out.size(), 8u) << "the probe did not boot twice";
  EXPECT_EQ(out[6], 0x00) << "WDTCR after the watchdog reset";
  EXPECT_EQ(out, expect);
  EXPECT_EQ(b->resets(), 1u) << "the watchdog acted on its own after the reset";
}

TEST(AvrEeprom, PreloadedReadWriteRead) {
  REQUIRE_TESTFW();
  auto b = load(fw("eeprom"));
  ASSERT_TRUE(b);
  std::vector<uint8_t> out = run_for_output(*b, 7, us_to_cycles(200e3));
  std::vector<uint8_t> expect{0xA5, 0x5A, 0xC3, 0x3C, 0x42, 0x99, 'E'};
  EXPECT_EQ(out, expect);
}

// ================================================================ crash

TEST(AvrCrash, CrashingFirmwareExitsNonZero) {
  REQUIRE_TESTFW();
  RunResult r = run_cli({kExe, fw("crash"), "--lcm-url", lcm_url(17753)}, 10000);
  EXPECT_EQ(r.rc, 1) << r.err;
  EXPECT_NE(r.err.find("crashed"), std::string::npos) << r.err;
  auto b = load(fw("crash"));
  ASSERT_TRUE(b);
  EXPECT_EQ(b->run_until(us_to_cycles(10e3)), 1);
}

TEST(AvrCli, StopAfterWritesReport) {
  REQUIRE_TESTFW();
  char dir[] = "/tmp/echorig-avr-rep-XXXXXX";
  ASSERT_NE(mkdtemp(dir), nullptr);
  std::string rep = std::string(dir) + "/report.json";
  RunResult r = run_cli({kExe, fw("pwm"), "--speed", "max", "--stop-after", "0.2", "--report",
                         rep, "--quiet", "--lcm-url", lcm_url(17754)});
  EXPECT_EQ(r.rc, 0) << r.err;
  std::ifstream f(rep);
  std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\"pin\": \"PD5\""), std::string::npos) << text;
  EXPECT_NE(text.find("\"emulated_mhz\""), std::string::npos) << text;
  unlink(rep.c_str());
  rmdir(dir);
}

TEST(AvrCli, PublishesAvrPinsOnLcm) {
  REQUIRE_TESTFW();
  const std::string url = lcm_url(17755);
  lcm::LCM lcm(url);
  ASSERT_TRUE(lcm.good());
  struct Handler {
    std::vector<echorig::avr_pins_t> msgs;
    void on(const lcm::ReceiveBuffer*, const std::string&, const echorig::avr_pins_t* m) {
      msgs.push_back(*m);
    }
  } h;
  lcm.subscribe("AVR_PINS", &Handler::on, &h);
  Child c = spawn({kExe, fw("pwm"), "--speed", "1", "--stop-after", "0.5", "--quiet",
                   "--lcm-url", url});
  auto end = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (std::chrono::steady_clock::now() < end) {
    lcm.handleTimeout(50);
    int st = 0;
    if (waitpid(c.pid, &st, WNOHANG) == c.pid) {
      EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0);
      c.pid = -1;
      break;
    }
  }
  if (c.pid > 0) wait_exit(c.pid, 100);
  while (lcm.handleTimeout(50) > 0) {
  }
  close(c.out);
  close(c.err);
  // 0.5 s = 25 periods on each of 4 pins, minus the first
  ASSERT_GE(h.msgs.size(), 80u);
  const auto& m = h.msgs.back();
  ASSERT_EQ(m.nchan, 4);
  EXPECT_EQ(m.pin_port[0], 'D');
  EXPECT_EQ(m.pin_bit[0], 5);
  EXPECT_EQ(m.pin_port[1], 'E');
  EXPECT_EQ(m.pin_bit[1], 2);
  EXPECT_EQ(m.f_cpu_hz, static_cast<double>(kFcpu));
  const double tick_us = 8.0 * 1e6 / kFcpu;
  EXPECT_NEAR(m.high_us[1], static_cast<double>(TFW_OCR1B + 1) * tick_us, 1.0);
  EXPECT_NEAR(m.period_us[2], static_cast<double>(TFW_PWM_TOP + 1) * tick_us, 0.5);
  EXPECT_GE(m.periods[3], 20);
  EXPECT_GT(m.utime, 400000);
  for (size_t i = 1; i < h.msgs.size(); i++) EXPECT_GE(h.msgs[i].utime, h.msgs[i - 1].utime);
}

// ================================================================ the real firmware

TEST(AvrRealFirmware, ServoPinsAt1500usAfterBoot) {
  const std::string elf = ECHORIG_FW_ELF;
  if (elf.empty() || !exists(elf))
    ECHORIG_HIL_SKIP("echorig firmware ELF not built (" << elf
                 << "): needs avr-gcc and hil/firmware");
  ElfInfo info;
  ASSERT_EQ(echorig::avr::check_firmware(elf, &info), "");
  auto b = load(elf, "PD5,PE2");
  ASSERT_TRUE(b);
  EXPECT_EQ(b->frequency(), kFcpu);
  ASSERT_EQ(b->run_until(us_to_cycles(300e3)), 0);  // boot, no sensor frames
  std::vector<uint8_t> boot(4096);
  size_t n = b->uart_take(boot.data(), boot.size());
  EXPECT_GT(n, 0u) << "the firmware announces itself on USART0";
  for (const auto& ch : b->pins()) {
    EXPECT_GE(ch.periods, 10u) << ch.spec.name;
    EXPECT_NEAR(ch.high_us, 1500.0, 1.0) << ch.spec.name;
    EXPECT_NEAR(ch.period_us, 20000.0, 200.0) << ch.spec.name;
  }
}

}  // namespace
