// The control core on the emulated ATmega162 (avr_core.hpp).
#include "avr_core.hpp"

#include <cstring>
#include <map>

#include <sim_avr.h>

#include "board.hpp"
#include "echorig/control/core_io.hpp"
#include "echorig/world.hpp"

extern "C" {
#include <echorig/hil/protocol.h>
}

namespace echorig::testing {

struct AvrCore::Impl {
  std::unique_ptr<avr::Board> board;
  hil_decoder_t dec{};
  uint64_t cycles_per_ms = 0;
  uint64_t overhead = 0, overhead_update = 0;
  std::map<uint32_t, uint64_t>* profile = nullptr;
  int64_t profile_tick = -1;
  bool profiling = false;  // profile set and this step is to be profiled

  // 2000 cycles one instruction at a time; cycles spent while PA0 is high
  // are charged to the instruction's byte address.
  bool step_profiled() {
    avr_t* a = board->raw();
    const uint64_t end = board->cycle() + 2000;
    while (board->cycle() < end) {
      const uint32_t pc = a->pc;
      const uint64_t c0 = board->cycle();
      const bool high = board->pins()[0].level;
      if (board->run_until(c0 + 1) != 0) return false;
      if (high) (*profile)[pc] += board->cycle() - c0;
    }
    return true;
  }

  // Pushes `wire` and runs until a frame of type `want` arrives (200 ms of
  // emulated time at most); its body.
  std::optional<std::vector<uint8_t>> exchange(const uint8_t* wire, size_t n, uint8_t want) {
    board->uart_push(wire, n);
    const uint64_t end = board->cycle() + 200 * cycles_per_ms;
    uint8_t buf[128];
    while (board->cycle() < end) {
      if (profiling) {
        if (!step_profiled()) return std::nullopt;
      } else if (board->run_until(board->cycle() + 2000) != 0) {
        return std::nullopt;
      }
      size_t got;
      while ((got = board->uart_take(buf, sizeof buf)) > 0) {
        for (size_t i = 0; i < got; ++i) {
          hil_frame_t f;
          if (hil_decoder_feed(&dec, buf[i], &f) == HIL_DEC_FRAME && f.type == want)
            return std::vector<uint8_t>(f.body, f.body + f.len);
        }
      }
    }
    return std::nullopt;
  }
};

void AvrCore::set_profile(std::map<uint32_t, uint64_t>* pc_cycles, int64_t only_tick) {
  m_->profile = pc_cycles;
  m_->profile_tick = only_tick;
}

AvrCore::AvrCore() : m_(std::make_unique<Impl>()) {}
AvrCore::~AvrCore() = default;

std::unique_ptr<AvrCore> AvrCore::load(const std::string& elf, std::string* err) {
  avr::Board::Options opt;
  opt.elf = elf;
  opt.quiet = true;
  const std::string e = avr::parse_pin_list("PA0,PA1", opt.pins);
  if (!e.empty()) {
    *err = e;
    return nullptr;
  }
  std::unique_ptr<AvrCore> c(new AvrCore());
  c->m_->board = avr::Board::load(opt, err);
  if (!c->m_->board) return nullptr;
  hil_decoder_init(&c->m_->dec);
  c->m_->cycles_per_ms = c->m_->board->frequency() / 1000u;
  if (c->m_->board->run_until(20 * c->m_->cycles_per_ms) != 0) {
    *err = elf + ": crashed during boot";
    return nullptr;
  }
  const auto& pin = c->m_->board->pins()[0];
  const auto& pin1 = c->m_->board->pins()[1];
  if (pin.edges < 2 || pin1.edges < 2) {
    *err = elf + ": no calibration pulse on PA0 and PA1";
    return nullptr;
  }
  c->m_->overhead = pin.high_cycles;
  c->m_->overhead_update = pin1.high_cycles;
  uint8_t buf[64];
  while (c->m_->board->uart_take(buf, sizeof buf) > 0) {
  }
  return c;
}

int AvrCore::check(const wf_params_t& p, std::string* err) {
  const uint8_t parts[] = {HIL_PARAMS_SCALARS, HIL_PARAMS_LEFT, HIL_PARAMS_RIGHT,
                           HIL_PARAMS_EXT, HIL_PARAMS_APPLY};
  for (uint8_t part : parts) {
    uint8_t wire[HIL_MAX_WIRE];
    const size_t n = hil_encode_params(&p, nullptr, part, wire, sizeof wire);
    if (n == 0) {
      *err = "cannot encode PARAMS part " + std::to_string(part);
      return -1;
    }
    auto a = m_->exchange(wire, n, HIL_T_ACK);
    if (!a || a->size() < 4) {
      *err = "PARAMS part " + std::to_string(part) + " not ACKed";
      return -1;
    }
    if (part == HIL_PARAMS_APPLY && (*a)[2] == HIL_E_PARAMS_INVALID) return (*a)[3];
    if ((*a)[2] != HIL_OK) {
      *err = "PARAMS part " + std::to_string(part) + " not ACKed OK";
      return -1;
    }
  }
  return WF_OK;
}

bool AvrCore::apply(const wf_params_t& p, std::string* err) {
  const int rc = check(p, err);
  if (rc > 0) *err = "PARAMS refused by wf_params_check: " + std::to_string(rc);
  return rc == WF_OK;
}

std::optional<wf_output_t> AvrCore::step(const wf_input_t& in, uint64_t* cycles,
                                         uint64_t* update_cycles) {
  uint8_t wire[HIL_MAX_WIRE];
  const size_t n = hil_encode_sensor(&in, wire, sizeof wire);
  const auto& pin = m_->board->pins()[0];
  const auto& pin1 = m_->board->pins()[1];
  const uint64_t edges = pin.edges, edges1 = pin1.edges;
  m_->profiling = m_->profile && (m_->profile_tick < 0 || m_->profile_tick == in.tick);
  auto body = m_->exchange(wire, n, HIL_T_COMMAND);
  m_->profiling = false;
  if (!body || pin.edges != edges + 2 || pin1.edges != edges1 + 2) return std::nullopt;
  hil_frame_t f{HIL_PROTOCOL_VERSION, HIL_T_COMMAND, static_cast<uint8_t>(body->size()),
                body->data()};
  hil_command_t c;
  if (hil_unpack_command(&f, &c) != HIL_OK) return std::nullopt;
  if (cycles) *cycles = pin.high_cycles - m_->overhead;
  if (update_cycles) *update_cycles = pin1.high_cycles - m_->overhead_update;
  return c.out;
}

namespace {
bool same(const wf_output_t& a, const wf_output_t& b) {
  return a.left_pulse_us == b.left_pulse_us && a.right_pulse_us == b.right_pulse_us &&
         a.step == b.step && a.events == b.events && a.e_k_mm == b.e_k_mm &&
         a.v1_mrad_s == b.v1_mrad_s && a.v2_mrad_s == b.v2_mrad_s;
}
}  // namespace

AvrLoopResult run_with_avr(const Scenario& sc, AvrCore& mcu) {
  AvrLoopResult r;
  const wf_params_t p = to_core_params(sc);
  if (!mcu.apply(p, &r.error)) return r;
  World w(sc);
  wf_state_t s;
  wf_init(&s, &p);
  int stopped = 0;
  while (w.time_s() < sc.sim.duration) {
    if (sc.sim.stop_at_target && w.target_reached()) break;
    const wf_input_t in = to_core_input(w.sense());
    const uint8_t before = s.step;
    wf_output_t out{};
    wf_step(&s, &p, &in, &out);
    uint64_t cyc = 0, cyc_update = 0;
    const auto avr_out = mcu.step(in, &cyc, &cyc_update);
    if (!avr_out) {
      r.error = "no answer at tick " + std::to_string(in.tick);
      return r;
    }
    if (!same(out, *avr_out)) {
      if (r.first_mismatch < 0) r.first_mismatch = static_cast<int64_t>(in.tick);
      ++r.mismatches;
    }
    r.cycles.push_back(static_cast<uint32_t>(cyc));
    r.update_cycles.push_back(static_cast<uint32_t>(cyc_update));
    r.step.push_back(before);
    ++r.ticks;
    w.set_command(ServoCommand{out.left_pulse_us, out.right_pulse_us});
    stopped = s.step == WF_STEP_STOPPED ? stopped + 1 : 0;
    if (stopped > 20) break;
    w.advance_control_period();
    w.take_events();
  }
  r.reached = w.target_reached();
  return r;
}

}  // namespace echorig::testing
