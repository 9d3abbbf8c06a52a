// echorig-avr: the lockstep gate between the host link and the MCU. Host
// bytes are held and let in only at period boundaries, as whole frames (up
// to a 0x00 that ends a non-empty frame); each boundary that lets frames in
// grants the MCU one more period of emulated time. The MCU's output before
// the host's first frame entered is not passed on: a host that attaches
// later would otherwise see a power-on BOOT or not depending on when it
// opened the line. So which bytes the firmware sees, and at which emulated
// instant, depends only on what the host sends, never on the wall clock.
//
// Pure (no I/O, no clocks); the emulator loop owns the pty and the board.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace echorig::avr {

/// Length of the prefix of `p` that holds whole frames: up to and including
/// the last 0x00 that ends a non-empty frame (0 when there is none).
inline size_t whole_frames_end(const uint8_t* p, size_t n) {
  size_t end = 0;
  bool data = false;
  for (size_t i = 0; i < n; i++) {
    if (p[i] != 0) {
      data = true;
    } else if (data) {
      end = i + 1;
      data = false;
    }
  }
  return end;
}

class LockstepGate {
 public:
  /// `period_cycles`: emulated cycles granted per boundary; the boot period
  /// (before any host frame) is one period too.
  explicit LockstepGate(uint64_t period_cycles)
      : period_(period_cycles), budget_(period_cycles) {}

  /// The cycle the MCU may run to.
  uint64_t budget() const { return budget_; }
  /// Whether a host frame has entered the MCU yet.
  bool host_seen() const { return host_seen_; }

  /// Bytes from the host, in arrival order.
  void hold(const uint8_t* p, size_t n) { held_.insert(held_.end(), p, p + n); }
  /// Bytes held (whole frames and a partial one).
  size_t held() const { return held_.size(); }

  /// At a boundary (`cycle` >= budget()): takes the held whole frames and,
  /// if there are any, grants the next period from `cycle`. Empty: nothing
  /// to let in yet (the caller waits for the host).
  std::vector<uint8_t> release(uint64_t cycle) {
    const size_t w = whole_frames();
    std::vector<uint8_t> out(held_.begin(), held_.begin() + static_cast<std::ptrdiff_t>(w));
    if (w == 0) return out;
    held_.erase(held_.begin(), held_.begin() + static_cast<std::ptrdiff_t>(w));
    budget_ = cycle + period_;
    host_seen_ = true;
    return out;
  }

  /// MCU output dropped because no host frame had entered yet (counted).
  void discard(size_t n) { discarded_ += n; }
  uint64_t discarded() const { return discarded_; }

 private:
  size_t whole_frames() const { return whole_frames_end(held_.data(), held_.size()); }

  uint64_t period_;
  uint64_t budget_;
  bool host_seen_ = false;
  std::vector<uint8_t> held_;
  uint64_t discarded_ = 0;
};

}  // namespace echorig::avr
