// echorig run: the run's one LCM subscriber and recorder.
//
// RunBus subscribes to the run's own channels only (report/wire.hpp's
// list), follows exactly one run id, writes run.lcmlog from what it
// receives (LCM's LogFile API: no lcm-logger child) and feeds the
// in-memory RunRecorder the reports are computed from. Messages of another
// run are ignored and counted; malformed ones counted. Everything it holds
// is bounded (BusLimits). It also sees the handshakes `echorig run` waits
// for: a child's LCM self-test (its LCM is up and subscribing), the
// adapter's HIL_STATS "running", and its own barrier message.
//
// Single-threaded: call everything from the thread that owns the lcm::LCM.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "echorig/report/report.hpp"
#include "echorig/report/wire.hpp"
#include "echorig/run/udpm_receiver.hpp"

namespace lcm {
class LCM;
class LogFile;
class ReceiveBuffer;
}  // namespace lcm

namespace echorig::run {

struct BusLimits {
  int queue_per_channel = 5000;           // messages LCM may queue per channel
  size_t max_message_bytes = 64 * 1024;   // larger: not one of ours (malformed)
  int64_t max_log_bytes = 256LL << 20;    // run.lcmlog stops growing here
  int64_t max_per_channel = 1LL << 22;    // own messages kept per channel
};

class RunBus {
 public:
  RunBus(lcm::LCM& lcm, report::RunRecorder& rec, BusLimits limits);
  ~RunBus();
  RunBus(const RunBus&) = delete;
  RunBus& operator=(const RunBus&) = delete;

  // Opens run.lcmlog for writing; false if it cannot be created.
  bool open_log(const std::string& path);
  // Flushes and closes run.lcmlog (idempotent).
  void close_log();
  // udpm:// only, before subscribe(): the run's datagrams are read from a
  // socket of its own (udpm_receiver.hpp), not through LCM's receiver.
  // Returns "" or why not (then LCM's receiver is used).
  std::string receive_directly(const std::string& url);
  // Subscribes to the run's channels and the handshake channels.
  void subscribe();

  // The run id every message of the run carries, when known in advance.
  void expect_run_id(int64_t id) { run_id_ = id; }
  // The serial device of the run's adapter: its HIL_STATS tell when the
  // link is up (another run's adapter on the URL does not count).
  void expect_hil_port(const std::string& port) { hil_port_ = port; }
  // Without a known run id: from now on, the first message of the sim
  // fixes it (before, sim messages are another run's, and their run ids
  // are never adopted).
  void sim_started() { sim_started_ = true; }

  // Sleeps nap_ms (a signal, e.g. a child's exit, ends the nap early), then
  // handles everything queued. Returns messages handled.
  int pump(int nap_ms);
  // Waits up to timeout_ms for a message (no nap when one is there), then
  // handles everything queued. Returns messages handled.
  int await(int timeout_ms);
  // Publishes a barrier message and handles messages until it comes back:
  // then everything sent before it is in the record. False on timeout.
  bool barrier(double timeout_s);

  std::optional<int64_t> run_id() const { return run_id_; }
  int64_t self_tests() const { return self_tests_; }
  int64_t own_messages() const { return own_; }
  int64_t commands() const { return per_channel_[idx(report::wire::Channel::WheelCmd)]; }
  int64_t hil_boots() const { return per_channel_[idx(report::wire::Channel::HilBoot)]; }
  bool hil_running() const { return hil_running_; }
  int64_t foreign_messages() const { return foreign_; }
  const std::vector<int64_t>& other_run_ids() const { return other_ids_; }
  int64_t logged_messages() const { return logged_; }
  bool log_truncated() const { return log_truncated_; }

  void on_message(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void on_handshake(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  // A datagram read directly (receive_directly).
  void on_datagram(const char* channel, const void* data, size_t size, int64_t recv_utime);

 private:
  static size_t idx(report::wire::Channel c) { return static_cast<size_t>(c); }
  bool is_own(report::wire::Channel c, int64_t id);
  void message(const std::string& channel, const void* data, size_t size, int64_t recv_utime);
  void handshake(const std::string& channel, const void* data, size_t size);
  void record(const std::string& channel, const void* data, size_t size, int64_t recv_utime);
  int drain();

  lcm::LCM& lcm_;
  UdpmReceiver raw_;
  report::RunRecorder& rec_;
  BusLimits lim_;
  std::unique_ptr<lcm::LogFile> log_;
  std::string barrier_channel_;
  std::string hil_port_;
  int64_t barrier_sent_ = 0, barrier_seen_ = 0;
  std::optional<int64_t> run_id_;
  bool sim_started_ = false;
  int64_t self_tests_ = 0, own_ = 0, foreign_ = 0, logged_ = 0, log_bytes_ = 0;
  bool log_truncated_ = false, hil_running_ = false;
  std::array<int64_t, report::wire::kChannelCount> per_channel_{};
  std::vector<int64_t> other_ids_;
};

}  // namespace echorig::run
