// `echorig run --controller firmware` end to end: the sim, echorig-hil and
// echorig-avr running the real ATmega162 ELF, as separate processes (LCM
// port 17820).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include "run_test_util.hpp"

namespace {
using namespace run_test;

// ---------------------------------------------------------------- firmware
// sim + echorig-hil + echorig-avr running the real ATmega162 ELF: three
// processes plus the logger (the firmware "in the loop" run).
TEST(RunFirmware, PaperScenarioSucceedsWithTheEmulatedFirmware) {
  ScopedDir scoped;
  const std::string& dir = scoped.path;
  const std::string out = dir + "/out";
  const auto r = run_echorig({"run", kScenarios + "/paper-hexagon.yaml", "--controller", "firmware",
                              "--out", out, "--lcm-url", url_for(17820)},
                             dir + "/e.log", {}, 200.0);
  ASSERT_EQ(r.code, 0) << r.output << slurp(out + "/hil.log") << slurp(out + "/avr.log");
  const auto s = nlohmann::json::parse(slurp(out + "/summary.json"));
  EXPECT_EQ(s["controller"].get<std::string>(), "firmware");
  EXPECT_TRUE(s["success"].get<bool>());
  EXPECT_EQ(s["collisions"].get<double>(), 0);
  const auto& w = s["wall_distance_m"];
  ASSERT_GT(w["samples"].get<double>(), 10);
  EXPECT_NEAR(w["mean"].get<double>(), s["d"].get<double>(), 0.02);
  EXPECT_GE(w["min"].get<double>(), 0.04);
  EXPECT_TRUE(processes_mentioning(out).empty());
}

}  // namespace

// ---------------------------------------------------------------- hil
// `echorig run --controller hil --port DEVICE` against a "connected board":
// the host build of the firmware (echorig-fw-host) on one pty, echorig-hil
// on another, this test relaying the bytes between the two pty masters like
// a serial cable.
#ifdef ECHORIG_FW_HOST_BIN
#include <fcntl.h>
#include <poll.h>
#include <termios.h>

#include <atomic>
#include <thread>

namespace {

struct Pty {
  int master = -1;
  int slave = -1;  // kept open: the line stays up and raw while ends come and go
  std::string path;
};

Pty open_pty() {
  Pty p;
  p.master = posix_openpt(O_RDWR | O_NOCTTY);
  if (p.master < 0 || grantpt(p.master) != 0 || unlockpt(p.master) != 0) return p;
  p.path = ptsname(p.master);
  p.slave = ::open(p.path.c_str(), O_RDWR | O_NOCTTY);
  termios t{};
  tcgetattr(p.slave, &t);
  cfmakeraw(&t);
  tcsetattr(p.slave, TCSANOW, &t);
  return p;
}

}  // namespace

TEST(RunHil, PaperScenarioThroughTheAdapterAndAHostBoard) {
  Pty a = open_pty(), b = open_pty();
  ASSERT_FALSE(a.path.empty());
  ASSERT_FALSE(b.path.empty());
  std::atomic<bool> stop{false};
  std::thread cable([&] {
    char buf[512];
    while (!stop) {
      pollfd fds[2] = {{a.master, POLLIN, 0}, {b.master, POLLIN, 0}};
      if (::poll(fds, 2, 20) <= 0) continue;
      for (int i = 0; i < 2; ++i) {
        if (!(fds[i].revents & POLLIN)) continue;
        const ssize_t n = ::read(fds[i].fd, buf, sizeof buf);
        if (n <= 0) continue;
        const int to = i == 0 ? b.master : a.master;
        for (ssize_t off = 0; off < n;) {
          const ssize_t w = ::write(to, buf + off, static_cast<size_t>(n - off));
          if (w <= 0) break;
          off += w;
        }
      }
    }
  });
  ScopedDir scoped;
  const std::string& dir = scoped.path;
  const std::string out = dir + "/out";
  Supervisor board;
  board.spawn({"board", {ECHORIG_FW_HOST_BIN, "--port", a.path}, dir + "/board.log", {}});
  const auto r = run_echorig({"run", kScenarios + "/paper-hexagon.yaml", "--controller", "hil",
                              "--port", b.path, "--out", out, "--lcm-url", url_for(17821)},
                             dir + "/e.log", {}, 200.0);
  board.stop_all(2.0);
  stop = true;
  cable.join();
  for (int fd : {a.master, a.slave, b.master, b.slave}) ::close(fd);
  ASSERT_EQ(r.code, 0) << r.output << slurp(out + "/hil.log") << slurp(dir + "/board.log");
  const auto s = nlohmann::json::parse(slurp(out + "/summary.json"));
  EXPECT_EQ(s["controller"].get<std::string>(), "hil");
  EXPECT_TRUE(s["success"].get<bool>());
  EXPECT_EQ(s["collisions"].get<double>(), 0);
  EXPECT_NEAR(s["wall_distance_m"]["mean"].get<double>(), s["d"].get<double>(), 0.02);
  EXPECT_GE(s["wall_distance_m"]["min"].get<double>(), 0.04);
  EXPECT_TRUE(processes_mentioning(out).empty());
}
#endif
