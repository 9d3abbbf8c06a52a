// Support for the firmware-in-the-loop tests and benchmarks (tests/hil/loop,
// bench/hil/loop): child processes, recording a sim + controller run from
// LCM, and replaying its sensor stream tick by tick (lockstep: the next tick
// only after the answer) to any controller (native, or adapter + emulated
// MCU), collecting every WHEEL_CMD.
//
// Units: wall times are seconds (double) or microseconds where named _us;
// LCM utime fields are the sim's microseconds. All objects own their
// resources (Proc kills and reaps its child in the destructor).
#pragma once

#include <sys/resource.h>
#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace echorig::loop {

using Clock = std::chrono::steady_clock;

/// LCM URL for a test port (local multicast, no TTL, a 2 MiB receive
/// buffer so a burst of messages is not dropped by the kernel).
std::string url_for_port(int port);

/// A fresh private directory (mkdtemp under $TMPDIR or /tmp); "" on failure.
std::string make_tmpdir(const std::string& prefix);

/// make_tmpdir's directory, removed with its contents when the object goes
/// away, so that passing and failing runs leave nothing behind
/// (ECHORIG_KEEP_TMP=1 in the environment keeps it, to look at a failed
/// run's logs). path() is "" if it could not be made.
class TempDir {
 public:
  explicit TempDir(const std::string& prefix);
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

/// Whole file as a string ("" if unreadable).
std::string slurp(const std::string& path);

/// True if `path` exists (any file type; symlinks followed).
bool path_exists(const std::string& path);

/// One child process: argv[0] is the executable path; stdout and stderr go to
/// `log` (truncated). The destructor stops (SIGTERM, then SIGKILL after 2 s)
/// and reaps a child that is still running.
class Proc {
 public:
  Proc(std::string name, std::vector<std::string> argv, std::string log);
  ~Proc();
  Proc(const Proc&) = delete;
  Proc& operator=(const Proc&) = delete;

  bool started() const { return pid_ > 0; }
  pid_t pid() const { return pid_; }
  const std::string& name() const { return name_; }
  const std::string& log() const { return log_; }
  /// Reaps the child if it has exited (non-blocking). True while running.
  bool running();
  /// Waits up to timeout_s (wall) for the child to exit. True if it did.
  bool wait_exit(double timeout_s);
  /// SIGTERM, wait up to grace_s, then SIGKILL; reaps. True if it exited by
  /// itself after SIGTERM (not killed).
  bool stop(double grace_s = 2.0);
  /// Exit status after it exited: code if exited normally, else -1.
  int exit_code() const { return code_; }
  /// Signal number if it was killed by a signal, else 0.
  int term_signal() const { return signal_; }
  /// User + system CPU time of the child (s), valid after it was reaped.
  double cpu_seconds() const { return cpu_s_; }
  /// Wall seconds from spawn to reap (or to now while running).
  double wall_seconds() const;
  /// A one-line description for failure messages: name, exit, log tail.
  std::string describe(size_t tail_bytes = 1500) const;

 private:
  void reap(int status, const struct rusage& ru);
  std::string name_, log_;
  pid_t pid_ = -1;
  bool reaped_ = false;
  int code_ = -1, signal_ = 0;
  double cpu_s_ = 0.0;
  Clock::time_point t_start_, t_end_;
};

/// One raw LCM message as received.
struct RawMsg {
  std::string channel;
  std::vector<uint8_t> data;
};

/// WHEEL_CMD fields (the whole message).
struct Cmd {
  int64_t tick = -1;
  int64_t utime = 0;
  int32_t left = 0, right = 0;
  bool operator==(const Cmd& o) const {
    return tick == o.tick && utime == o.utime && left == o.left && right == o.right;
  }
  bool operator!=(const Cmd& o) const { return !(*this == o); }
};

/// One control tick of a recorded run: the sim's sensor messages (SONAR,
/// COMPASS, ENCODERS, first copy of each, in publishing order) and the
/// controller's answer.
struct RecordedTick {
  int64_t tick = -1;
  std::vector<RawMsg> sensors;
  std::optional<Cmd> cmd;  ///< first WHEEL_CMD of this tick
  int step = -1;           ///< CONTROLLER_STATUS step of this tick, -1 none
};

/// A recorded sim + controller run.
struct Recording {
  std::vector<RecordedTick> ticks;  ///< ordered by tick, complete ticks only
  std::optional<RawMsg> mission;       ///< the run's first MISSION (raw)
  std::optional<RawMsg> run_finished;  ///< SIM_EVENT RUN_FINISHED (raw)
  std::string finish_detail;           ///< its detail ("target", ...)
  size_t incomplete_ticks = 0;  ///< ticks missing a sensor message (dropped)
  size_t messages = 0;          ///< LCM messages received in all
  double wall_s = 0.0;          ///< sim process wall time
};

/// Runs `sim_bin` (lockstep) + `ctl_bin` on `url` with `scenario` and
/// records the sensor stream and the commands with an in-process
/// subscriber. Logs go to dir/sim.log, dir/controller.log. On failure
/// returns nullopt and sets *err (which process, what it said).
std::optional<Recording> record_native_run(const std::string& sim_bin, const std::string& ctl_bin,
                                           const std::string& scenario, const std::string& url,
                                           const std::string& dir, double timeout_s,
                                           std::string* err);

/// What a replay got back, per recorded tick (same index as Recording::ticks).
struct ReplayTick {
  std::optional<Cmd> cmd;  ///< first WHEEL_CMD for this tick
  int extra_cmds = 0;      ///< further WHEEL_CMDs with this tick (stale/retries)
  int step = -1;           ///< CONTROLLER_STATUS step, -1 none
  double rtt_us = -1.0;    ///< wall: first sensor message published -> WHEEL_CMD received
};

struct Replay {
  std::vector<ReplayTick> ticks;
  size_t answered = 0;
  double wall_s = 0.0;  ///< wall time of the tick loop
};

struct ReplayOptions {
  /// Wait for an HIL_STATS message with state "running" before the first
  /// tick (the adapter drops ticks until its link is up).
  bool wait_hil_running = false;
  double ready_timeout_s = 30.0;
  /// Per-tick answer timeout (wall s); a tick not answered is left empty.
  double tick_timeout_s = 3.0;
  /// Until the first answer, re-publish tick 0 every this many s (the sim's
  /// start-up handshake).
  double handshake_resend_s = 0.1;
  /// Wall pause after each answer before the next tick (0 = lockstep, as
  /// fast as the controller answers).
  double gap_s = 0.0;
  /// Replay at most this many ticks (0 = all).
  size_t max_ticks = 0;
  /// Publish the recorded RUN_FINISHED after the last tick.
  bool send_finish = true;
};

/// Replays `rec`'s sensor messages on `url` tick by tick and collects the
/// answers. Fails (nullopt, *err) only when LCM cannot be opened or the
/// readiness wait times out; unanswered ticks are left empty.
std::optional<Replay> replay(const Recording& rec, const std::string& url,
                             const ReplayOptions& opt, std::string* err);

/// Decodes a WHEEL_CMD message; nullopt if malformed.
std::optional<Cmd> decode_cmd(const std::vector<uint8_t>& data);

/// Compares a replay with reference commands; returns the number of ticks
/// whose command differs or is missing, and appends up to `max_lines`
/// descriptions to *report.
size_t count_mismatches(const std::vector<std::optional<Cmd>>& ref,
                        const std::vector<std::optional<Cmd>>& got, std::string* report,
                        size_t max_lines = 10);

/// Waits until `path` exists or `proc` died or timeout (wall). True if it exists.
bool wait_for_path(const std::string& path, Proc& proc, double timeout_s);

}  // namespace echorig::loop
