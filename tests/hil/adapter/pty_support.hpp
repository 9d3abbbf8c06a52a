// Test support for echorig-hil over pseudo-terminals: pty pairs, the real
// firmware as a peer thread on a pty master, a seeded fault-injecting relay
// between two pty masters, child processes with logs, and a private temp
// directory.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "firmware_mcu.hpp"

namespace hiltest {

// A fresh directory under $TMPDIR (mkdtemp), removed with its files at exit.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  const std::string& path() const { return path_; }
  std::string file(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

// posix_openpt pair. The slave is put in raw mode at once and held open by
// this object (so no echo or newline translation happens before the device
// user opens it, and the master never sees a hang-up in between).
class PtyPair {
 public:
  PtyPair();
  ~PtyPair();
  PtyPair(const PtyPair&) = delete;
  PtyPair& operator=(const PtyPair&) = delete;
  int master() const { return master_; }
  const std::string& slave_path() const { return slave_path_; }
  // Close both ends: the device user sees a hang-up ("USB unplug").
  void close();

 private:
  int master_ = -1;
  int slave_ = -1;
  std::string slave_path_;
};

// Byte faults for a relay direction: each byte is dropped with probability
// drop, else corrupted (XOR with a random non-zero value) with probability
// corrupt. Seeded, so a run is repeatable.
struct FaultSpec {
  double drop = 0.0;
  double corrupt = 0.0;
  uint64_t seed = 1;
  int baud = 0;  // FaultRelay only: > 0 paces each direction like a real
                 // 8N1 line at this rate (10 bits per byte); 0 = no pacing
};

// Runs the firmware (FirmwareMcu: fw_app on the fake board, on the wall
// clock) on a pty master in a thread: its power-on BOOT at start, then its
// own dialogue (BOOT until configured, answers, STATUS every second, stale
// stops). Optional faults on both directions. One at a time per process
// (the fake board is global).
class FirmwarePeer {
 public:
  explicit FirmwarePeer(int master_fd, FaultSpec faults = {});
  ~FirmwarePeer();
  void stop();
  // Reset the MCU (e.g. watchdog); the firmware announces it with BOOT.
  void reset(uint8_t cause);
  // Run f on the MCU under its lock (for inspection / knobs).
  void with_mcu(const std::function<void(FirmwareMcu&)>& f);
  uint64_t faults_injected() const { return faults_.load(); }

 private:
  void loop();
  int fd_;
  FaultSpec spec_;
  FirmwareMcu mcu_;
  std::mutex mu_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> reset_req_{false};
  std::atomic<uint8_t> reset_cause_{0};
  std::atomic<uint64_t> faults_{0};
  std::thread th_;
};

// Copies bytes between two pty masters (A <-> B), injecting faults in both
// directions. Counts what it did.
class FaultRelay {
 public:
  FaultRelay(int master_a, int master_b, FaultSpec faults);
  ~FaultRelay();
  void stop();
  uint64_t bytes() const { return bytes_.load(); }
  uint64_t dropped() const { return dropped_.load(); }
  uint64_t corrupted() const { return corrupted_.load(); }

 private:
  void loop();
  int a_, b_;
  FaultSpec spec_;
  std::atomic<bool> stop_{false};
  std::atomic<uint64_t> bytes_{0}, dropped_{0}, corrupted_{0};
  std::thread th_;
};

// A child process (fork + execv), stdout and stderr to log_path.
class Child {
 public:
  Child(const std::vector<std::string>& argv, const std::string& log_path);
  ~Child();  // SIGKILL if still running
  int pid() const { return pid_; }
  // Exit code (0..255), 128 + signal, or -1 on timeout (process left running).
  int wait(double timeout_s);
  bool running();
  void signal(int sig);
  std::string log() const;  // the log file's contents

 private:
  int pid_ = -1;
  int status_ = -1;
  bool reaped_ = false;
  std::string log_path_;
};

// An LCM URL for a multi-process test, from this component's port range
// 17700-17749: slot (0..9) owns the five ports 17700 + 5 * slot + 0..4. The
// start port within the slot depends on the pid, and a port on which any
// multicast traffic is heard for 150 ms is skipped, so the same test running
// at the same time in another build tree (another engineer's ctest) does not
// share a bus with this one.
std::string pick_lcm_url(int slot);

// Read a whole file ("" if missing).
std::string read_file(const std::string& path);

}  // namespace hiltest
