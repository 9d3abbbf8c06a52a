// echorig-avr: the emulated ATmega162 board (simavr + the m162 core): ELF
// checking and loading, the USART0 host link (wire-paced byte queues),
// cycle-accurate pin measurement and control-tick cycle counting.
//
// Pure library (no pty, no LCM, no wall clock): echorig-avr's main adds the
// pty bridge, pacing and LCM; tests and benchmarks use Board directly.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

struct avr_t;
struct avr_irq_t;

namespace echorig::avr {

/// One MCU pin, e.g. "PD5" = port 'D', bit 5.
struct PinSpec {
  char port = 'D';   ///< 'A'..'E'
  uint8_t bit = 0;   ///< 0..7 (port E has 0..2)
  std::string name;  ///< canonical "PD5"
};

/// Parses "PD5" / "pd5" into `out`. Returns false (out untouched) if the
/// text is not an ATmega162 pin (PA0-PA7 .. PD0-PD7, PE0-PE2).
bool parse_pin(const std::string& text, PinSpec& out);

/// Parses a comma separated pin list ("PD5,PE2"); at most 8 pins, no
/// duplicates. Returns an error message, empty on success.
std::string parse_pin_list(const std::string& text, std::vector<PinSpec>& out);

/// What check_firmware found in an ELF file.
struct ElfInfo {
  std::string mmcu_section;   ///< MCU named by simavr's .mmcu section ("" none)
  std::string device_note;    ///< MCU named by .note.gnu.avr.deviceinfo ("" none)
  bool has_signature = false; ///< avr-libc .signature section present
  uint8_t signature[3] = {0, 0, 0};  ///< in datasheet order (1E 94 04)
  uint32_t mmcu_frequency = 0;       ///< F_CPU from .mmcu, Hz (0 = none)
  unsigned arch = 0;                 ///< e_flags & 0x7f (avr5 = 5)
  bool confirmed = false;  ///< some section positively names the ATmega162
};

/// Checks that `path` is a readable 32-bit AVR ELF built for the ATmega162:
/// refuses other MCUs named by the .mmcu section, the avr-gcc device note or
/// the .signature section, other AVR architectures than avr5, and flash
/// images larger than 16 KB. Returns an error message ("" = accepted).
std::string check_firmware(const std::string& path, ElfInfo* info);

/// Data-space address of the firmware variable `name` (a static one may
/// carry a compiler suffix, "name.lto_priv.0"), from the ELF's symbol
/// table; nullopt when there is none. For tests that read firmware RAM.
std::optional<uint16_t> find_data_symbol(const std::string& elf_path, const std::string& name);

/// Measured state of one pin (all times in emulated CPU cycles/us).
struct PinChannel {
  PinSpec spec;
  bool level = false;          ///< current driven level
  bool have_rise = false;      ///< a rising edge was seen since (re)start
  uint64_t last_rise = 0;      ///< cycle of the last rising edge
  uint64_t high_cycles = 0;    ///< last complete high time
  uint64_t period_cycles = 0;  ///< last complete period (rise to rise)
  uint64_t edges = 0;          ///< edges since start
  uint64_t periods = 0;        ///< complete periods since start
  double high_us = 0.0;        ///< high_cycles in us
  double period_us = 0.0;      ///< period_cycles in us
};

/// The emulated board. Not thread-safe; one per process is typical but
/// several can coexist (simavr keeps no global per-instance state except
/// its logger).
class Board {
 public:
  struct Options {
    std::string elf;             ///< firmware path
    uint32_t freq_override = 0;  ///< Hz; 0 = .mmcu F_CPU, else 14.7456 MHz
    std::vector<PinSpec> pins;   ///< pins to measure
    bool quiet = false;          ///< suppress simavr warnings
  };

  /// Checks and loads the firmware and resets the MCU. On failure returns
  /// nullptr and sets *err (a message naming the file and the problem).
  static std::unique_ptr<Board> load(const Options& opt, std::string* err);
  ~Board();
  Board(const Board&) = delete;
  Board& operator=(const Board&) = delete;

  /// Runs the MCU until its cycle counter reaches `cycle` (the first
  /// instruction boundary at or past it; a sleeping MCU stops exactly
  /// there) or it stops.
  /// Returns 0 while running, 1 if the firmware crashed (simavr
  /// cpu_Crashed), 2 if it halted (sleep with interrupts off / cpu_Done).
  int run_until(uint64_t cycle);
  /// With `on`, run_until also returns (0) right after the MCU transmitted
  /// the 0x00 that ends a non-empty frame, so a caller that passes whole
  /// frames on can run to a far target instead of polling in short slices.
  void set_stop_at_frame_end(bool on) { stop_at_frame_end_ = on; }

  /// Bounds how far a sleeping MCU is fast-forwarded: simavr jumps a
  /// sleeping CPU straight to its next timer event (up to the firmware's
  /// 5 ms time base), so host bytes arriving meanwhile would enter the UART
  /// that much later in emulated time. With a wake period of `cycles` (> 0)
  /// the emulated clock never runs ahead by more than that; 0 disables it
  /// (fastest, for unpaced runs). Survives MCU resets.
  void set_wake_period(uint64_t cycles);

  /// Queues bytes for USART0's receiver. They enter the UART one character
  /// frame apart in emulated time (the wire), respecting XON/XOFF, so the
  /// firmware never loses a byte to a FIFO overrun.
  void uart_push(const uint8_t* data, size_t n);
  /// Bytes queued for the MCU and not yet delivered.
  size_t uart_rx_pending() const { return rxq_.size(); }
  /// Moves up to `max` bytes the firmware transmitted on USART0 into `buf`.
  size_t uart_take(uint8_t* buf, size_t max);

  uint64_t cycle() const;
  /// Cycles the MCU spent awake (running instructions and entering
  /// interrupts), i.e. all cycles but those it slept through.
  uint64_t active_cycles() const;
  uint32_t frequency() const { return freq_; }
  double emulated_seconds() const;
  uint32_t resets() const;
  /// USART0 frame time currently configured by the firmware, in cycles.
  uint64_t uart0_cycles_per_frame() const;
  /// The data-space byte at `addr` (registers, SRAM), for tests.
  uint8_t peek(uint16_t addr) const;
  /// An I/O register as the firmware would read it now: through the
  /// peripheral's read hook (simavr computes e.g. TCNTn lazily), so only for
  /// registers whose read has no side effect (not UDRn).
  uint8_t read_io(uint16_t addr);
  avr_t* raw() { return avr_; }

  const std::vector<PinChannel>& pins() const { return pins_; }
  /// Called after every completed period of channel i (a rising edge).
  std::function<void(size_t)> on_period;

  /// Control-tick cost: cycles from the firmware reading the 0x00 that ends
  /// a non-empty incoming frame to the next byte it writes to UDR0.
  const std::vector<uint32_t>& tick_cycles() const { return ticks_; }

  const ElfInfo& elf_info() const { return info_; }

 private:
  Board() = default;
  // Board::load's steps; each returns an error message, "" when done.
  std::string load_image(const Options& opt);
  std::string hook_link();
  std::string hook_pins(const std::vector<PinSpec>& pins);
  static void on_uart_out(::avr_irq_t* irq, uint32_t value, void* p);
  static void on_xon(::avr_irq_t* irq, uint32_t value, void* p);
  static void on_xoff(::avr_irq_t* irq, uint32_t value, void* p);
  static void on_pin(::avr_irq_t* irq, uint32_t value, void* p);
  static uint64_t feed_timer(avr_t* avr, uint64_t when, void* p);
  static uint64_t wake_timer(avr_t* avr, uint64_t when, void* p);
  static uint64_t stop_timer(avr_t* avr, uint64_t when, void* p);
  void allow_batches();
  // Longest instruction batch simavr may run per call (cycles); the next
  // cycle timer ends a batch sooner.
  static constexpr uint64_t kBatchLimit = 1u << 16;
  static uint8_t udr_read(avr_t* avr, uint16_t addr, void* p);
  void start_feed();
  void reset_pins();

  struct PinHook {
    Board* board;
    size_t index;
  };

  avr_t* avr_ = nullptr;
  uint32_t freq_ = 0;
  ElfInfo info_;
  std::deque<uint8_t> rxq_;
  std::deque<uint8_t> txq_;
  bool xoff_ = false;
  bool feeding_ = false;
  uint64_t wake_period_ = 0;
  ::avr_irq_t* uart_irq_ = nullptr;
  std::vector<PinChannel> pins_;
  std::vector<std::unique_ptr<PinHook>> hooks_;
  uint32_t seen_resets_ = 0;
  bool stop_at_frame_end_ = false;
  bool tx_in_frame_ = false;   // the last byte out was not 0x00
  bool tx_frame_end_ = false;  // the last byte out ended a frame
  // tick measurement
  uint8_t (*udr_prev_)(avr_t*, uint16_t, void*) = nullptr;
  void* udr_prev_param_ = nullptr;
  uint32_t bytes_in_frame_ = 0;
  bool tick_pending_ = false;
  uint64_t tick_start_ = 0;
  std::vector<uint32_t> ticks_;
};

}  // namespace echorig::avr
