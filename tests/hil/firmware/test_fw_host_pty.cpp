// echorig-fw-host (the firmware on the POSIX board) as a separate process
// over a pseudo-terminal: BOOT first, SENSOR -> COMMAND equal to wf_step,
// clean exit on SIGTERM and on hang-up, validated flags.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <string>
#include <vector>

#include "child_process.hpp"
#include "echorig/control/wallfollow.h"
#include "echorig/hil/protocol.h"

namespace {

using Clock = std::chrono::steady_clock;

struct Frame {
  uint8_t type;
  std::vector<uint8_t> body;
};

using echorig_test::ChildProcess;

// The firmware host as a child, stdout to /dev/null, stderr inherited.
ChildProcess spawn_fw(const std::vector<std::string>& args) { return ChildProcess(args, "/dev/null"); }

class Pty {
 public:
  Pty() {
    master_ = posix_openpt(O_RDWR | O_NOCTTY);
    if (master_ >= 0) fcntl(master_, F_SETFD, FD_CLOEXEC);  // not in the child
    if (master_ < 0 || grantpt(master_) != 0 || unlockpt(master_) != 0) return;
    slave_ = ptsname(master_);
    hil_decoder_init(&dec_);
  }
  ~Pty() {
    if (master_ >= 0) close(master_);
  }
  bool ok() const { return master_ >= 0 && !slave_.empty(); }
  const std::string& slave() const { return slave_; }
  void close_master() {
    close(master_);
    master_ = -1;
  }
  void write_all(const uint8_t* b, size_t n) {
    while (n > 0) {
      ssize_t w = ::write(master_, b, n);
      if (w <= 0) return;
      b += w;
      n -= static_cast<size_t>(w);
    }
  }
  // next frame of type, or false after timeout_s
  bool next(uint8_t type, Frame* out, double timeout_s) {
    auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
    while (Clock::now() < end) {
      for (; pos_ < buf_.size(); ++pos_) {
        hil_frame_t f;
        if (hil_decoder_feed(&dec_, buf_[pos_], &f) == HIL_DEC_FRAME && f.type == type) {
          out->type = f.type;
          out->body.assign(f.body, f.body + f.len);
          ++pos_;
          return true;
        }
      }
      pollfd p{master_, POLLIN, 0};
      if (poll(&p, 1, 20) > 0 && (p.revents & POLLIN)) {
        uint8_t tmp[256];
        ssize_t n = ::read(master_, tmp, sizeof tmp);
        if (n > 0) buf_.insert(buf_.end(), tmp, tmp + n);
      }
    }
    return false;
  }

 private:
  int master_ = -1;
  std::string slave_;
  hil_decoder_t dec_{};
  std::vector<uint8_t> buf_;
  size_t pos_ = 0;
};

hil_frame_t view(const Frame& f) {
  hil_frame_t v;
  v.version = HIL_PROTOCOL_VERSION;
  v.type = f.type;
  v.len = static_cast<uint8_t>(f.body.size());
  v.body = f.body.data();
  return v;
}

TEST(FwHostPty, BootThenCommandsEqualToWfStepThenCleanExit) {
  Pty pty;
  ASSERT_TRUE(pty.ok());
  ChildProcess fw = spawn_fw({ECHORIG_FW_HOST, "--port", pty.slave(), "--baud", "115200"});
  ASSERT_GT(fw.pid(), 0);
  Frame fr;
  ASSERT_TRUE(pty.next(HIL_T_BOOT, &fr, 5.0)) << "no BOOT from echorig-fw-host";
  hil_boot_t b{};
  hil_frame_t v = view(fr);
  ASSERT_EQ(hil_unpack_boot(&v, &b), HIL_OK);
  EXPECT_EQ(b.board, HIL_BOARD_POSIX);
  EXPECT_EQ(b.reset_cause, HIL_RESET_SOFTWARE);

  wf_params_t p;
  wf_params_default(&p);
  wf_state_t ref;
  wf_init(&ref, &p);
  int moving = 0;
  for (uint32_t k = 1; k <= 60; ++k) {
    wf_input_t in{};
    in.tick = k;
    for (int i = 0; i < 6; ++i)
      in.echo_us[i] = static_cast<uint16_t>(k * 97u % 7 == 0 ? WF_NO_ECHO : 600u + (k * 131u + i * 977u) % 20000u);
    in.azimuth_ddeg = static_cast<uint16_t>((k * 61u) % 3600u);
    in.left_ticks = static_cast<int32_t>(k);
    in.right_ticks = static_cast<int32_t>(k);
    wf_output_t want;
    wf_step(&ref, &p, &in, &want);
    uint8_t buf[HIL_MAX_WIRE];
    size_t n = hil_encode_sensor(&in, buf, sizeof buf);
    pty.write_all(buf, n);
    ASSERT_TRUE(pty.next(HIL_T_COMMAND, &fr, 5.0)) << "no COMMAND for tick " << k;
    hil_command_t c{};
    v = view(fr);
    ASSERT_EQ(hil_unpack_command(&v, &c), HIL_OK);
    ASSERT_EQ(c.tick, k);
    ASSERT_EQ(c.out.left_pulse_us, want.left_pulse_us) << k;
    ASSERT_EQ(c.out.right_pulse_us, want.right_pulse_us) << k;
    if (want.left_pulse_us != 1500) ++moving;
  }
  EXPECT_GT(moving, 10);
  fw.signal(SIGTERM);
  EXPECT_EQ(fw.wait(5.0), 0);
}

TEST(FwHostPty, ExitsWhenThePtyHangsUp) {
  Pty pty;
  ASSERT_TRUE(pty.ok());
  ChildProcess fw = spawn_fw({ECHORIG_FW_HOST, "--port", pty.slave()});
  Frame fr;
  ASSERT_TRUE(pty.next(HIL_T_BOOT, &fr, 5.0));
  pty.close_master();
  EXPECT_EQ(fw.wait(5.0), 0);
}

TEST(FwHostPty, BadFlagsExit2AndMissingPortExit1) {
  EXPECT_EQ(spawn_fw({ECHORIG_FW_HOST}).wait(5.0), 2);
  EXPECT_EQ(spawn_fw({ECHORIG_FW_HOST, "--port"}).wait(5.0), 2);
  EXPECT_EQ(spawn_fw({ECHORIG_FW_HOST, "--port", "/dev/null", "--baud", "fast"}).wait(5.0), 2);
  EXPECT_EQ(spawn_fw({ECHORIG_FW_HOST, "--port", "/dev/null", "--baud", "12345"}).wait(5.0), 2);
  EXPECT_EQ(spawn_fw({ECHORIG_FW_HOST, "--bogus"}).wait(5.0), 2);
  char dir[] = "/tmp/echorig-fw-XXXXXX";
  ASSERT_NE(mkdtemp(dir), nullptr);
  std::string missing = std::string(dir) + "/no-such-tty";
  EXPECT_EQ(spawn_fw({ECHORIG_FW_HOST, "--port", missing}).wait(5.0), 1);
  rmdir(dir);
  EXPECT_EQ(spawn_fw({ECHORIG_FW_HOST, "--help"}).wait(5.0), 0);
  EXPECT_EQ(spawn_fw({ECHORIG_FW_HOST, "--port", "/dev/null", "--baud", "+9600"}).wait(5.0), 2);
  EXPECT_EQ(spawn_fw({ECHORIG_FW_HOST, "--port", "/dev/null", "--baud", "-1"}).wait(5.0), 2);
}

// A regular file (or a directory) is not a link: refused with exit 2 before
// it is opened, so the firmware's BOOT frames never overwrite it.
TEST(FwHostPty, RegularFileOrDirectoryAsPortIsRefusedAndLeftUntouched) {
  echorig_test::TempDir dir("echorig-fw");
  const std::string text = "precious contents\n";
  const std::string file = dir.write("not-a-tty.txt", text);
  EXPECT_EQ(spawn_fw({ECHORIG_FW_HOST, "--port", file}).wait(5.0), 2);
  EXPECT_EQ(echorig_test::slurp(file), text);
  EXPECT_EQ(spawn_fw({ECHORIG_FW_HOST, "--port", dir.path()}).wait(5.0), 2);
}

// A character device that is not a terminal is no link either: /dev/null
// reads as an instant hang-up (exit 0, as if the run had ended), /dev/zero
// as an endless stream of frame delimiters (never exits).
TEST(FwHostPty, CharacterDeviceThatIsNotATerminalIsRefused) {
  EXPECT_EQ(spawn_fw({ECHORIG_FW_HOST, "--port", "/dev/null"}).wait(5.0), 2);
  EXPECT_EQ(spawn_fw({ECHORIG_FW_HOST, "--port", "/dev/zero"}).wait(5.0), 2);
}

}  // namespace