// echorig-avr board: see board.hpp.
#include "board.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <gelf.h>
#include <libelf.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include <avr_ioport.h>
#include <avr_uart.h>
#include <sim_avr.h>
#include <sim_elf.h>
#include <sim_io.h>
#include <sim_irq.h>

#include "m162_core.h"

namespace echorig::avr {
namespace {

constexpr unsigned kEmAvr = 83;      // EM_AVR
constexpr unsigned kAvr5 = 5;        // avr-gcc -mmcu=atmega162 -> avr5
constexpr uint8_t kSig[3] = {0x1E, 0x94, 0x04};
// The echorig board's crystal (hil/firmware fw_clock.h): 14.7456 MHz.
constexpr uint32_t kDefaultFreq = 14745600u;

bool g_quiet = false;

void simavr_logger(avr_t* /*avr*/, const int level, const char* fmt,
                   va_list ap) {
  // errors only: simavr's warnings are noise here (e.g. an OCR written
  // before the timer mode, which the chip allows)
  if (level > LOG_ERROR) return;
  (void)g_quiet;
  char buf[512];
  char raw[512];
  vsnprintf(raw, sizeof raw, fmt, ap);
  // drop simavr's ANSI colour sequences
  size_t n = 0;
  for (size_t i = 0; raw[i] && n + 1 < sizeof buf; i++) {
    if (raw[i] == '\x1b') {
      while (raw[i] && raw[i] != 'm') i++;
      if (!raw[i]) break;
      continue;
    }
    buf[n++] = raw[i];
  }
  buf[n] = 0;
  while (n > 0 && (buf[n - 1] == '\n' || buf[n - 1] == '\r')) buf[--n] = 0;
  if (n == 0) return;
  fprintf(stderr, "echorig-avr: simavr: %s\n", buf);
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// Reads the MCU name and F_CPU out of simavr's .mmcu section: a sequence of
// (tag byte, payload length byte, payload); see avr/avr_mcu_section.h.
void parse_mmcu(const uint8_t* p, size_t n, ElfInfo& info) {
  size_t i = 0;
  while (i + 2 <= n) {
    uint8_t tag = p[i];
    size_t dl = p[i + 1];
    if (i + 2 + dl > n) break;
    const uint8_t* d = p + i + 2;
    if (tag == AVR_MMCU_TAG_NAME) {
      info.mmcu_section.assign(reinterpret_cast<const char*>(d),
                               strnlen(reinterpret_cast<const char*>(d), dl));
    } else if (tag == AVR_MMCU_TAG_FREQUENCY && dl >= 4) {
      info.mmcu_frequency = static_cast<uint32_t>(d[0]) |
                            (static_cast<uint32_t>(d[1]) << 8) |
                            (static_cast<uint32_t>(d[2]) << 16) |
                            (static_cast<uint32_t>(d[3]) << 24);
    }
    i += 2 + dl;
  }
}

// avr-gcc's .note.gnu.avr.deviceinfo: note header (namesz, descsz, type,
// "AVR\0"), then 6 words of memory layout, the offset-table length, the
// offset of the device name in the string table, and the string table.
void parse_device_note(const uint8_t* p, size_t n, ElfInfo& info) {
  auto word = [&](size_t off) -> uint32_t {
    if (off + 4 > n) return 0;
    return static_cast<uint32_t>(p[off]) | (static_cast<uint32_t>(p[off + 1]) << 8) |
           (static_cast<uint32_t>(p[off + 2]) << 16) |
           (static_cast<uint32_t>(p[off + 3]) << 24);
  };
  if (n < 16) return;
  uint32_t namesz = word(0), descsz = word(4);
  size_t desc = 12 + ((namesz + 3u) & ~3u);
  if (desc + descsz > n || descsz < 36) return;
  uint32_t name_off = word(desc + 28);
  size_t strtab = desc + 32;
  size_t at = strtab + name_off;
  size_t end = desc + descsz;
  if (at >= end) return;
  info.device_note.assign(reinterpret_cast<const char*>(p + at),
                          strnlen(reinterpret_cast<const char*>(p + at), end - at));
}

}  // namespace

bool parse_pin(const std::string& text, PinSpec& out) {
  if (text.size() != 3) return false;
  char p = static_cast<char>(std::toupper(static_cast<unsigned char>(text[0])));
  char port = static_cast<char>(std::toupper(static_cast<unsigned char>(text[1])));
  char b = text[2];
  if (p != 'P' || port < 'A' || port > 'E' || b < '0' || b > '7') return false;
  uint8_t bit = static_cast<uint8_t>(b - '0');
  if (port == 'E' && bit > 2) return false;  // PE0..PE2 only
  out.port = port;
  out.bit = bit;
  out.name = std::string("P") + port + static_cast<char>('0' + bit);
  return true;
}

std::string parse_pin_list(const std::string& text, std::vector<PinSpec>& out) {
  std::vector<PinSpec> pins;
  size_t start = 0;
  while (start <= text.size()) {
    size_t comma = text.find(',', start);
    std::string item = text.substr(start, comma == std::string::npos ? std::string::npos
                                                                      : comma - start);
    PinSpec spec;
    if (!parse_pin(item, spec))
      return "bad pin '" + item + "' (expected PA0-PA7, PB0-PB7, PC0-PC7, PD0-PD7, PE0-PE2)";
    for (const auto& q : pins)
      if (q.name == spec.name) return "pin " + spec.name + " listed twice";
    pins.push_back(spec);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (pins.empty()) return "empty pin list";
  if (pins.size() > 8) return "at most 8 pins";
  out = pins;
  return {};
}

namespace {

// Reads the sections that name the MCU and sums the flash image.
void scan_sections(Elf* elf, size_t shstrndx, ElfInfo& info, uint64_t& flash_bytes) {
  Elf_Scn* scn = nullptr;
  while ((scn = elf_nextscn(elf, scn)) != nullptr) {
    GElf_Shdr sh;
    if (!gelf_getshdr(scn, &sh)) continue;
    const char* name = elf_strptr(elf, shstrndx, sh.sh_name);
    if (!name || sh.sh_type == SHT_NOBITS) continue;
    Elf_Data* d = elf_getdata(scn, nullptr);
    if (!d || !d->d_buf) continue;
    const auto* p = static_cast<const uint8_t*>(d->d_buf);
    if (!strcmp(name, ".mmcu")) {
      parse_mmcu(p, d->d_size, info);
    } else if (!strcmp(name, ".note.gnu.avr.deviceinfo")) {
      parse_device_note(p, d->d_size, info);
    } else if (!strcmp(name, ".signature") && d->d_size >= 3) {
      info.has_signature = true;
      // avr-libc stores SIGNATURE_2, SIGNATURE_1, SIGNATURE_0
      info.signature[0] = p[2];
      info.signature[1] = p[1];
      info.signature[2] = p[0];
    } else if (!strcmp(name, ".text") || !strcmp(name, ".data")) {
      flash_bytes += d->d_size;
    }
  }
}

// What the sections say against the ATmega162 ("" = nothing against it).
std::string mcu_mismatch(const std::string& path, const ElfInfo& info, uint64_t flash_bytes) {
  auto other = [&](const std::string& what, const std::string& mcu) {
    return path + ": built for " + mcu + " (" + what +
           "), but this emulator is an ATmega162; rebuild with -mmcu=atmega162";
  };
  if (!info.mmcu_section.empty() && lower(info.mmcu_section) != ECHORIG_M162_NAME)
    return other(".mmcu section", info.mmcu_section);
  if (!info.device_note.empty() && lower(info.device_note) != ECHORIG_M162_NAME)
    return other("avr-gcc device note", info.device_note);
  if (info.has_signature && memcmp(info.signature, kSig, 3) != 0) {
    char sig[32];
    snprintf(sig, sizeof sig, "signature %02X %02X %02X", info.signature[0], info.signature[1],
             info.signature[2]);
    return other(".signature section", sig);
  }
  if (info.arch != kAvr5)
    return path + ": built for AVR architecture avr" + std::to_string(info.arch) +
           ", but the ATmega162 is avr5; rebuild with -mmcu=atmega162";
  if (flash_bytes > ECHORIG_M162_FLASHEND + 1u)
    return path + ": " + std::to_string(flash_bytes) +
           " bytes of flash image do not fit the ATmega162's 16384";
  return {};
}

// The ELF's header and sections, once it is known to be a 32-bit ELF.
std::string check_elf(const std::string& path, Elf* elf, ElfInfo& info) {
  GElf_Ehdr eh;
  size_t shstrndx = 0;
  if (!gelf_getehdr(elf, &eh)) return path + ": unreadable ELF header";
  if (eh.e_machine != kEmAvr)
    return path + ": ELF machine " + std::to_string(eh.e_machine) +
           " is not AVR: this is not an ATmega162 firmware";
  if (elf_getshdrstrndx(elf, &shstrndx) != 0) return path + ": unreadable ELF section names";
  info.arch = static_cast<unsigned>(eh.e_flags & 0x7fu);
  uint64_t flash_bytes = 0;
  scan_sections(elf, shstrndx, info, flash_bytes);
  info.confirmed = lower(info.mmcu_section) == ECHORIG_M162_NAME ||
                   lower(info.device_note) == ECHORIG_M162_NAME ||
                   (info.has_signature && memcmp(info.signature, kSig, 3) == 0);
  return mcu_mismatch(path, info, flash_bytes);
}

}  // namespace

std::string check_firmware(const std::string& path, ElfInfo* out) {
  ElfInfo info;
  // A FIFO would block open() until a writer comes (for ever if none does).
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
    return path + ": not a regular file (expected an avr-gcc -mmcu=atmega162 .elf)";
  int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return path + ": cannot open: " + std::strerror(errno);
  unsigned char ident[EI_NIDENT] = {};
  const ssize_t got = ::read(fd, ident, sizeof ident);
  std::string err;
  Elf* elf = nullptr;
  if (got != static_cast<ssize_t>(sizeof ident) || memcmp(ident, ELFMAG, SELFMAG) != 0) {
    err = path + ": not an ELF file (expected an avr-gcc -mmcu=atmega162 .elf)";
  } else if (ident[EI_CLASS] != ELFCLASS32) {
    err = path + ": not a 32-bit ELF, so not an AVR firmware";
  } else if (elf_version(EV_CURRENT) == EV_NONE) {
    err = "libelf is out of date";
  } else if (!(elf = elf_begin(fd, ELF_C_READ, nullptr)) || elf_kind(elf) != ELF_K_ELF) {
    err = path + ": unreadable ELF";
  } else {
    err = check_elf(path, elf, info);
  }
  if (elf) elf_end(elf);
  ::close(fd);
  if (out) *out = info;
  return err;
}

namespace {

// The first data object of the symbol table named `name` or `name.<suffix>`.
std::optional<uint16_t> data_symbol_in(Elf* elf, const std::string& name) {
  Elf_Scn* scn = nullptr;
  while ((scn = elf_nextscn(elf, scn)) != nullptr) {
    GElf_Shdr sh;
    if (!gelf_getshdr(scn, &sh) || sh.sh_type != SHT_SYMTAB || sh.sh_entsize == 0) continue;
    Elf_Data* d = elf_getdata(scn, nullptr);
    if (!d) continue;
    const size_t n = sh.sh_size / sh.sh_entsize;
    for (size_t i = 0; i < n; ++i) {
      GElf_Sym sym;
      if (!gelf_getsym(d, static_cast<int>(i), &sym) || GELF_ST_TYPE(sym.st_info) != STT_OBJECT)
        continue;
      const char* s = elf_strptr(elf, sh.sh_link, sym.st_name);
      if (!s || strncmp(s, name.c_str(), name.size()) != 0) continue;
      if (s[name.size()] != '\0' && s[name.size()] != '.') continue;
      // avr-gcc puts data at 0x800000 + the data-space address
      if ((sym.st_value & 0xFF0000u) != 0x800000u) continue;
      return static_cast<uint16_t>(sym.st_value & 0xFFFFu);
    }
  }
  return std::nullopt;
}

}  // namespace

std::optional<uint16_t> find_data_symbol(const std::string& elf_path, const std::string& name) {
  int fd = ::open(elf_path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return std::nullopt;
  std::optional<uint16_t> r;
  Elf* elf = nullptr;
  if (elf_version(EV_CURRENT) != EV_NONE && (elf = elf_begin(fd, ELF_C_READ, nullptr)) != nullptr &&
      elf_kind(elf) == ELF_K_ELF)
    r = data_symbol_in(elf, name);
  if (elf) elf_end(elf);
  ::close(fd);
  return r;
}

// ------------------------------------------------------------------ Board

std::unique_ptr<Board> Board::load(const Options& opt, std::string* err) {
  std::unique_ptr<Board> b(new Board());
  std::string e = check_firmware(opt.elf, &b->info_);
  if (e.empty()) e = b->load_image(opt);
  if (e.empty()) e = b->hook_link();
  if (e.empty()) e = b->hook_pins(opt.pins);
  if (e.empty()) return b;
  if (err) *err = e;
  return nullptr;
}

std::string Board::load_image(const Options& opt) {
  g_quiet = opt.quiet;
  avr_global_logger_set(simavr_logger);
  elf_firmware_t* fw = static_cast<elf_firmware_t*>(calloc(1, sizeof(elf_firmware_t)));
  if (!fw) return "out of memory";
  std::string e;
  if (elf_read_firmware(opt.elf.c_str(), fw) != 0 || fw->flashsize == 0) {
    e = opt.elf + ": simavr could not load the firmware (no .text?)";
  } else if (!(avr_ = echorig_m162_make()) || avr_init(avr_) != 0) {
    e = "could not initialise the ATmega162 core";
  } else {
    // the .mmcu section's frequency (if any) is applied by avr_load_firmware
    fw->frequency = 0;
    avr_load_firmware(avr_, fw);
  }
  free(fw->flash);
  free(fw->eeprom);
  free(fw->fuse);
  free(fw->lockbits);
#if ELF_SYMBOLS
  for (uint32_t i = 0; i < fw->symbolcount; i++) free(fw->symbol[i]);
  free(fw->symbol);
#endif
  free(fw);
  if (!e.empty()) return e;
  freq_ = opt.freq_override ? opt.freq_override
          : info_.mmcu_frequency ? info_.mmcu_frequency
                                 : kDefaultFreq;
  avr_->frequency = freq_;
  avr_->log = LOG_ERROR;
  // Never usleep() inside simavr: pacing to the wall clock is the caller's.
  echorig_m162_count_sleep(avr_);
  // Reset so every peripheral sees the final frequency (watchdog, UART).
  avr_reset(avr_);
  avr_regbit_set(avr_, avr_->reset_flags.porf);
  allow_batches();
  return {};
}

std::string Board::hook_link() {
  uart_irq_ = avr_io_getirq(avr_, AVR_IOCTL_UART_GETIRQ('0'), 0);
  if (!uart_irq_) return "the core has no USART0";
  avr_irq_register_notify(uart_irq_ + UART_IRQ_OUTPUT, &Board::on_uart_out, this);
  avr_irq_register_notify(uart_irq_ + UART_IRQ_OUT_XON, &Board::on_xon, this);
  avr_irq_register_notify(uart_irq_ + UART_IRQ_OUT_XOFF, &Board::on_xoff, this);
  // wrap the UDR0 read hook for the control-tick measurement
  avr_io_addr_t a = AVR_DATA_TO_IO(ECHORIG_M162_UDR0);
  udr_prev_ = avr_->io[a].r.c;
  udr_prev_param_ = avr_->io[a].r.param;
  avr_->io[a].r.c = &Board::udr_read;
  avr_->io[a].r.param = this;
  return {};
}

std::string Board::hook_pins(const std::vector<PinSpec>& pins) {
  for (size_t i = 0; i < pins.size(); i++) {
    PinChannel ch;
    ch.spec = pins[i];
    pins_.push_back(ch);
    avr_irq_t* irq = avr_io_getirq(avr_, AVR_IOCTL_IOPORT_GETIRQ(pins[i].port), pins[i].bit);
    if (!irq) return "no IRQ for pin " + pins[i].name;
    hooks_.push_back(std::make_unique<PinHook>(PinHook{this, i}));
    avr_irq_register_notify(irq, &Board::on_pin, hooks_.back().get());
  }
  return {};
}

Board::~Board() {
  if (avr_) {
    avr_terminate(avr_);
    free(avr_);
  }
}

// simavr runs a batch of instructions per call, up to the next cycle timer
// (run_cycle_limit, which its reset sets to 1, caps the batch), and ends a
// batch early for anything that needs the core loop: a pending interrupt,
// a sleep. A timer at `target` ends the last batch at the first instruction
// boundary at or past it, where single steps stopped too, and ends a sleep
// exactly there: a run never overshoots into the next period, whatever
// event the sleeping core would have jumped to.
int Board::run_until(uint64_t target) {
  avr_t* const avr = avr_;
  if (avr->cycle >= target) return 0;
  avr_cycle_timer_register(avr, target - avr->cycle, &Board::stop_timer, this);
  const uint32_t* const resets = echorig_m162_reset_counter(avr);
  int rc = 0;
  while (avr->cycle < target) {
    avr->run(avr);
    const int st = avr->state;
    if (st == cpu_Crashed || st == cpu_Done || st == cpu_Stopped) {
      rc = st == cpu_Crashed ? 1 : 2;
      break;
    }
    if (*resets != seen_resets_) {
      seen_resets_ = *resets;
      reset_pins();
      // the reset cleared simavr's timers, this run's stop timer with them
      if (avr->cycle < target)
        avr_cycle_timer_register(avr, target - avr->cycle, &Board::stop_timer, this);
    }
    if (tx_frame_end_ && stop_at_frame_end_) {
      tx_frame_end_ = false;
      break;
    }
  }
  avr_cycle_timer_cancel(avr, &Board::stop_timer, this);
  return rc;
}

uint64_t Board::stop_timer(avr_t*, uint64_t, void*) { return 0; }

void Board::reset_pins() {
  for (auto& ch : pins_) {
    ch.have_rise = false;
    ch.level = false;
  }
  tick_pending_ = false;
  bytes_in_frame_ = 0;
  xoff_ = false;
  feeding_ = false;  // simavr's cycle timers were cleared by the reset
  if (!rxq_.empty()) start_feed();
  if (wake_period_ > 0) avr_cycle_timer_register(avr_, wake_period_, &Board::wake_timer, this);
  allow_batches();
}

// Batches as long as the next timer allows (see run_until); simavr's reset
// sets the limit back to single steps.
void Board::allow_batches() { avr_->run_cycle_limit = kBatchLimit; }

void Board::set_wake_period(uint64_t cycles) {
  avr_cycle_timer_cancel(avr_, &Board::wake_timer, this);
  wake_period_ = cycles;
  if (cycles > 0) avr_cycle_timer_register(avr_, cycles, &Board::wake_timer, this);
}

uint64_t Board::wake_timer(avr_t*, uint64_t when, void* p) {
  auto* b = static_cast<Board*>(p);
  return b->wake_period_ > 0 ? when + b->wake_period_ : 0;
}

void Board::uart_push(const uint8_t* data, size_t n) {
  rxq_.insert(rxq_.end(), data, data + n);
  if (!feeding_ && !xoff_) start_feed();
}

void Board::start_feed() {
  if (feeding_) return;
  feeding_ = true;
  avr_cycle_timer_register(avr_, 1, &Board::feed_timer, this);
}

uint64_t Board::feed_timer(avr_t* avr, uint64_t when, void* p) {
  auto* b = static_cast<Board*>(p);
  if (b->xoff_ || b->rxq_.empty()) {
    b->feeding_ = false;
    return 0;
  }
  uint8_t byte = b->rxq_.front();
  b->rxq_.pop_front();
  avr_raise_irq(b->uart_irq_ + UART_IRQ_INPUT, byte);
  uint64_t frame = 0;
  echorig_m162_uart_timing(avr, 0, &frame, nullptr);
  if (frame == 0) frame = 1;
  if (b->rxq_.empty()) {
    b->feeding_ = false;
    return 0;
  }
  return when + frame;
}

void Board::on_xon(avr_irq_t*, uint32_t value, void* p) {
  auto* b = static_cast<Board*>(p);
  if (value) {
    b->xoff_ = false;
    if (!b->feeding_ && !b->rxq_.empty()) b->start_feed();
  }
}

void Board::on_xoff(avr_irq_t*, uint32_t value, void* p) {
  static_cast<Board*>(p)->xoff_ = value != 0;
}

void Board::on_uart_out(avr_irq_t*, uint32_t value, void* p) {
  auto* b = static_cast<Board*>(p);
  const auto byte = static_cast<uint8_t>(value & 0xFFu);
  b->txq_.push_back(byte);
  if (byte == 0 && b->tx_in_frame_) b->tx_frame_end_ = true;
  b->tx_in_frame_ = byte != 0;
  if (b->txq_.size() > (1u << 20)) b->txq_.pop_front();  // nobody reads: cap
  if (b->tick_pending_) {
    b->tick_pending_ = false;
    uint64_t c = b->avr_->cycle - b->tick_start_;
    b->ticks_.push_back(static_cast<uint32_t>(std::min<uint64_t>(c, UINT32_MAX)));
  }
}

uint8_t Board::udr_read(avr_t* avr, uint16_t addr, void* p) {
  auto* b = static_cast<Board*>(p);
  bool had = (avr->data[ECHORIG_M162_UCSR0A] & 0x80u) != 0;  // RXC0
  uint8_t v = b->udr_prev_ ? b->udr_prev_(avr, addr, b->udr_prev_param_) : avr->data[addr];
  if (had) {
    if (v == 0) {
      if (b->bytes_in_frame_ > 0) {
        b->tick_pending_ = true;
        b->tick_start_ = avr->cycle;
      }
      b->bytes_in_frame_ = 0;
    } else {
      b->bytes_in_frame_++;
    }
  }
  return v;
}

void Board::on_pin(avr_irq_t*, uint32_t value, void* p) {
  auto* h = static_cast<PinHook*>(p);
  Board* b = h->board;
  PinChannel& ch = b->pins_[h->index];
  // an OC pin only drives the line when its DDR bit is set
  avr_ioport_state_t st{};
  if (avr_ioctl(b->avr_, AVR_IOCTL_IOPORT_GETSTATE(ch.spec.port), &st) == 0 &&
      !((st.ddr >> ch.spec.bit) & 1u))
    return;
  bool level = (value & 1u) != 0;
  if (level == ch.level) return;
  ch.level = level;
  ch.edges++;
  uint64_t now = b->avr_->cycle;
  double us_per_cycle = 1e6 / static_cast<double>(b->freq_);
  if (level) {
    bool complete = false;
    if (ch.have_rise) {
      ch.period_cycles = now - ch.last_rise;
      ch.period_us = static_cast<double>(ch.period_cycles) * us_per_cycle;
      ch.periods++;
      complete = true;
    }
    ch.have_rise = true;
    ch.last_rise = now;
    if (complete && b->on_period) b->on_period(h->index);
  } else if (ch.have_rise) {
    ch.high_cycles = now - ch.last_rise;
    ch.high_us = static_cast<double>(ch.high_cycles) * us_per_cycle;
  }
}

size_t Board::uart_take(uint8_t* buf, size_t max) {
  size_t n = std::min(max, txq_.size());
  for (size_t i = 0; i < n; i++) {
    buf[i] = txq_.front();
    txq_.pop_front();
  }
  return n;
}

uint64_t Board::cycle() const { return avr_->cycle; }
uint64_t Board::active_cycles() const { return avr_->cycle - echorig_m162_slept_cycles(avr_); }
double Board::emulated_seconds() const {
  return static_cast<double>(avr_->cycle) / static_cast<double>(freq_);
}
uint32_t Board::resets() const { return echorig_m162_reset_count(avr_); }
uint64_t Board::uart0_cycles_per_frame() const {
  uint64_t f = 0;
  echorig_m162_uart_timing(avr_, 0, &f, nullptr);
  return f;
}
uint8_t Board::read_io(uint16_t addr) {
  if (addr < 0x20u || addr > ECHORIG_M162_IOEND) return peek(addr);
  const avr_io_addr_t a = AVR_DATA_TO_IO(addr);
  if (avr_->io[a].r.c) return avr_->io[a].r.c(avr_, addr, avr_->io[a].r.param);
  return avr_->data[addr];
}

uint8_t Board::peek(uint16_t addr) const {
  return addr <= ECHORIG_M162_RAMEND ? avr_->data[addr] : 0;
}

}  // namespace echorig::avr
