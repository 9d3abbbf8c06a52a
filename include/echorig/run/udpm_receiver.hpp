// echorig run: a receive-only socket on an LCM udpm:// group.
//
// LCM's own receiver wakes a thread for every datagram and hands it over
// through a pipe: on a run that moves thousands of datagrams a second, the
// recorder's wake-ups competed with the sim and the controller, and every
// sender paid for waking it. This socket is read only when the recorder
// asks (recvmmsg, many datagrams per call), so between its naps a datagram
// costs the sender one more copy into a socket buffer, nothing else. It
// parses LCM's small-message framing (magic "LC02", sequence number,
// channel, NUL, payload); fragmented messages (over 64 KB, none of the
// run's) are counted and dropped. Publishing stays with lcm::LCM.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

namespace echorig::run {

class UdpmReceiver {
 public:
  UdpmReceiver() = default;
  ~UdpmReceiver();
  UdpmReceiver(const UdpmReceiver&) = delete;
  UdpmReceiver& operator=(const UdpmReceiver&) = delete;

  // Joins the group of a udpm:// URL (its recv_buf_size, else 2 MB).
  // Returns "" or why not (not udpm, bad address, a socket call failed).
  std::string open(const std::string& url);
  bool is_open() const { return fd_ >= 0; }
  int fd() const { return fd_; }

  using Handler = std::function<void(const char* channel, const void* data, size_t size,
                                     int64_t recv_utime)>;
  // Handles every datagram queued, without blocking (at most `max`).
  // Returns how many were handled.
  int drain(const Handler& on, int max);
  // Waits up to timeout_ms for a datagram; true when one is there.
  bool wait(int timeout_ms) const;

  int64_t fragments_dropped() const { return fragments_; }
  int64_t malformed() const { return malformed_; }

 private:
  void handle(const unsigned char* p, size_t n, int64_t utime, const Handler& on);

  int fd_ = -1;
  std::unique_ptr<unsigned char[]> buf_;
  int64_t fragments_ = 0, malformed_ = 0;
};

}  // namespace echorig::run
