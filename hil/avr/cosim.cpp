// echorig-avr co-simulation (see cosim.hpp).
#include "cosim.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <avr_ioport.h>
#include <avr_uart.h>
#include <sim_avr.h>
#include <sim_cycle_timers.h>
#include <sim_io.h>
#include <sim_irq.h>

#include "board.hpp"
#include "echorig/bridge/bridge.hpp"
#include "echorig/control/core_io.hpp"
#include "echorig/hil/protocol.h"
#include "echorig/compass.hpp"
#include "echorig/world.hpp"
#include "m162_core.h"

namespace echorig::avr {
namespace {

constexpr int kSonars = 6;
// Emulated-time limits of the start-up handshake: a firmware that does not
// boot or answer within them is broken (they are not wall-clock timeouts).
constexpr double kBootLimitS = 2.0;
constexpr double kAckLimitS = 0.5;

// The sim's last tick, as echorig-sim and the sweep compute it.
int64_t final_tick(const SimConfig& sc) {
  const double ticks = sc.duration / sc.control_period;
  const double r = std::round(ticks);
  return static_cast<int64_t>(std::fabs(ticks - r) < 1e-6 * std::max(1.0, r) ? r : std::ceil(ticks));
}

avr_irq_t* pin_irq(avr_t* avr, char port, int bit) {
  return avr_io_getirq(avr, AVR_IOCTL_IOPORT_GETIRQ(port), bit);
}

bool ddr_output(avr_t* avr, char port, int bit) {
  avr_ioport_state_t st{};
  return avr_ioctl(avr, AVR_IOCTL_IOPORT_GETSTATE(port), &st) == 0 && ((st.ddr >> bit) & 1u);
}

}  // namespace

// One pin hook: which device a notify belongs to.
struct CoSim::Glue {
  enum Kind { Trigger, Echo, Pwm } kind;
  int index;
  CoSim* self;
  static void notify(avr_irq_t*, uint32_t value, void* p) {
    auto* g = static_cast<Glue*>(p);
    const bool level = (value & 1u) != 0;
    switch (g->kind) {
      case Trigger: g->self->on_trigger(g->index, level); break;
      case Echo: g->self->on_echo_pin(g->index, level); break;
      case Pwm: g->self->on_pwm(g->index, level); break;
    }
  }
  static avr_cycle_count_t timer(avr_t*, avr_cycle_count_t when, void* p) {
    return static_cast<CoSim*>(p)->dispatch(when);
  }
};

struct CoSim::Decoder {
  hil_decoder_t d{};
};

CoSim::CoSim(const Options& o)
    : o_(o), rec_(o.scenario), tx_(o.compass, 14745600.0), dec_(std::make_unique<Decoder>()) {
  hil_decoder_init(&dec_->d);
}

CoSim::~CoSim() = default;

std::unique_ptr<CoSim> CoSim::create(const Options& o, std::string* err) {
  std::unique_ptr<CoSim> s(new CoSim(o));
  Board::Options bo;
  bo.elf = o.elf;
  bo.quiet = o.quiet;
  std::string e;
  s->board_ = Board::load(bo, &e);
  if (!s->board_) {
    if (err) *err = e;
    return nullptr;
  }
  try {
    s->world_ = std::make_unique<World>(o.scenario);
    (void)to_core_params(o.scenario);
  } catch (const std::exception& ex) {
    if (err) *err = o.scenario.source + ": " + ex.what();
    return nullptr;
  }
  s->f_hz_ = static_cast<double>(s->board_->frequency());
  const Scenario& sc = s->world_->scenario();
  Srf05::Config sc5;
  sc5.f_hz = s->f_hz_;
  sc5.echo_delay_us = sc.sonar.echo_delay_us;
  sc5.no_echo_us = kNoEchoPulseUs;
  for (int i = 0; i < kSonars; ++i) s->srf_.push_back(std::make_unique<Srf05>(sc5));
  s->enc_.assign(2, EncoderPulser(s->f_hz_));
  s->meter_.assign(2, PwmMeter(s->f_hz_));
  s->tx_ = CompassTx(o.compass, s->f_hz_);
  s->dt_cycles_ = us_to_cycles(sc.sim.physics_dt * 1e6, s->f_hz_);
  s->compass_period_us_ = compass_period_us(sc.compass);
  s->sym_enc_left_ = find_data_symbol(o.elf, "enc_left_hi");
  s->sym_enc_right_ = find_data_symbol(o.elf, "enc_right");
  s->hook_pins();
  return s;
}

void CoSim::hook_pins() {
  avr_t* avr = board_->raw();
  auto hook = [&](Glue::Kind k, int i, char port, int bit) {
    glue_.push_back(std::make_unique<Glue>(Glue{k, i, this}));
    avr_irq_register_notify(pin_irq(avr, port, bit), &Glue::notify, glue_.back().get());
  };
  for (int i = 0; i < kSonars; ++i) hook(Glue::Trigger, i, 'C', i);
  for (int i = 0; i < kSonars; ++i) hook(Glue::Echo, i, 'A', i);
  hook(Glue::Pwm, 0, 'D', 5);  // OC1A, left servo
  hook(Glue::Pwm, 1, 'E', 2);  // OC1B, right servo
}

uint64_t CoSim::cycle() const { return board_->cycle(); }
uint8_t CoSim::peek(uint16_t addr) const { return board_->peek(addr); }

void CoSim::poke(uint16_t addr, uint8_t v) {
  avr_t* avr = board_->raw();
  if (addr > avr->ioend && addr <= avr->ramend) avr->data[addr] = v;
}

// simavr's UART takes any byte whatever its baud rate; a real receiver at
// another rate reads garbage. Within the ATmega162 datasheet's recommended
// receiver error for 8N1 (2 %) the byte is received, else it is lost.
bool CoSim::uart1_matches_compass() const {
  const double fw = static_cast<double>(uart1_cycles_per_frame());
  const double dev = static_cast<double>(tx_.frame_cycles());
  return fw > 0.0 && std::fabs(fw - dev) <= 0.02 * dev;
}

uint64_t CoSim::uart1_cycles_per_frame() const {
  uint64_t f = 0;
  echorig_m162_uart_timing(board_->raw(), 1, &f, nullptr);
  return f;
}

std::optional<uint32_t> CoSim::firmware_ticks(int side) const {
  const std::optional<uint16_t>& sym = side == 0 ? sym_enc_left_ : sym_enc_right_;
  if (!sym) return std::nullopt;
  uint32_t v = 0;
  for (int k = 3; k >= 0; --k) v = (v << 8) | board_->peek(static_cast<uint16_t>(*sym + k));
  if (side == 0) v += board_->read_io(0x52);  // + TCNT0 (Timer0 counts T0)
  return v;
}

// ---------------------------------------------------------------- pins
void CoSim::on_trigger(int i, bool level) {
  avr_t* avr = board_->raw();
  if (!ddr_output(avr, 'C', i)) return;
  Srf05& s = *srf_[static_cast<size_t>(i)];
  const uint64_t now = avr->cycle;
  if (!s.on_trigger(level, now)) return;
  Ping p;
  p.sensor = i;
  p.trigger_fall = now;
  p.trigger_rise = now - us_to_cycles(s.stats().last_trigger_us, f_hz_);
  pings_.push_back(p);
  if (o_.observe) o_.observe(*this, Options::Hook::Ping, i);
  // Sensors whose triggers fall in one instruction ping as one group.
  pending_ping_ |= static_cast<uint8_t>(1u << i);
  pending_ping_cycle_ = now + 1;
  arm();
}

void CoSim::fire_pending_pings(uint64_t now) {
  std::vector<int> group;
  for (int i = 0; i < kSonars; ++i)
    if (pending_ping_ & (1u << i)) group.push_back(i);
  pending_ping_ = 0;
  (void)now;
  const std::vector<SonarReading> r = world_->ping_now(group);
  for (size_t k = 0; k < group.size(); ++k) {
    const int i = group[k];
    srf_[static_cast<size_t>(i)]->start_echo(r[k].echo, r[k].echo_us);
    for (auto it = pings_.rbegin(); it != pings_.rend(); ++it) {
      if (it->sensor != i) continue;
      it->echo = r[k].echo;
      it->echo_us = r[k].echo ? r[k].echo_us : kNoEchoPulseUs;
      it->range_m = r[k].range_m;
      break;
    }
  }
}

void CoSim::on_echo_pin(int i, bool level) {
  const uint64_t now = board_->cycle();
  if (level) {
    echo_rise_[i] = now;
  } else if (echo_rise_[i] != 0) {
    echoes_.push_back({i, echo_rise_[i], now});
    echo_rise_[i] = 0;
  }
}

void CoSim::on_pwm(int ch, bool level) {
  avr_t* avr = board_->raw();
  if (!ddr_output(avr, ch == 0 ? 'D' : 'E', ch == 0 ? 5 : 2)) return;
  PwmMeter& m = meter_[static_cast<size_t>(ch)];
  const std::optional<double> w = m.on_edge(level, avr->cycle);
  if (!w) return;
  pwm_.push_back({avr->cycle, ch, *w, m.last_period_us()});
  (ch == 0 ? cmd_left_us_ : cmd_right_us_) = *w;
  have_pwm_[ch] = true;
}

// ---------------------------------------------------------------- events
// Everything the devices drive happens in one cycle timer, armed for the
// earliest pending change.
uint64_t CoSim::next_event() const {
  uint64_t t = UINT64_MAX;
  if (pending_ping_) t = pending_ping_cycle_;
  for (const auto& s : srf_)
    if (auto e = s->next_edge()) t = std::min(t, e->cycle);
  for (const auto& e : enc_)
    if (auto x = e.next_edge()) t = std::min(t, x->cycle);
  if (auto b = tx_.next_byte()) t = std::min(t, b->cycle);
  return t;
}

void CoSim::arm() {
  if (in_dispatch_) return;  // dispatch returns the next time itself
  const uint64_t t = next_event();
  if (armed_ && armed_at_ == t) return;
  avr_t* avr = board_->raw();
  avr_cycle_timer_cancel(avr, &Glue::timer, this);
  armed_ = t != UINT64_MAX;
  armed_at_ = t;
  if (armed_) avr_cycle_timer_register(avr, t > avr->cycle ? t - avr->cycle : 1, &Glue::timer, this);
}

void CoSim::drive_devices(uint64_t now) {
  avr_t* avr = board_->raw();
  for (int i = 0; i < kSonars; ++i) {
    Srf05& s = *srf_[static_cast<size_t>(i)];
    for (auto e = s.next_edge(); e && e->cycle <= now; e = s.next_edge()) {
      avr_raise_irq(pin_irq(avr, 'A', i), e->level ? 1 : 0);
      s.pop_edge();
    }
  }
  const char enc_port[2] = {'B', 'D'};
  const int enc_bit[2] = {0, 2};  // T0 = PB0 (left), INT0 = PD2 (right)
  for (int k = 0; k < 2; ++k) {
    EncoderPulser& e = enc_[static_cast<size_t>(k)];
    for (auto x = e.next_edge(); x && x->cycle <= now; x = e.next_edge()) {
      avr_raise_irq(pin_irq(avr, enc_port[k], enc_bit[k]), x->level ? 1 : 0);
      if (x->level) ++driven_rises_[k];
      e.pop_edge();
    }
  }
  avr_irq_t* u1 = avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('1'), UART_IRQ_INPUT);
  for (auto b = tx_.next_byte(); b && b->cycle <= now; b = tx_.next_byte()) {
    if (uart1_matches_compass())
      avr_raise_irq(u1, b->value);
    else
      ++compass_garbled_;
    tx_.pop_byte();
  }
}

uint64_t CoSim::dispatch(uint64_t now) {
  in_dispatch_ = true;
  if (pending_ping_ && pending_ping_cycle_ <= now) fire_pending_pings(now);
  drive_devices(now);
  in_dispatch_ = false;
  const uint64_t t = next_event();
  armed_ = t != UINT64_MAX;
  armed_at_ = t;
  return armed_ ? std::max(t, now + 1) : 0;
}

// ---------------------------------------------------------------- link
void CoSim::drain_link() {
  uint8_t buf[256];
  size_t n;
  while ((n = board_->uart_take(buf, sizeof buf)) > 0) {
    for (size_t i = 0; i < n; ++i) {
      hil_frame_t f;
      if (hil_decoder_feed(&dec_->d, buf[i], &f) != HIL_DEC_FRAME) continue;
      if (f.type == HIL_T_BOOT) {
        boot_seen_ = true;
      } else if (f.type == HIL_T_ACK) {
        hil_ack_t a{};
        if (hil_unpack_ack(&f, &a) == HIL_OK && a.ref_type == HIL_T_PARAMS) {
          last_ack_part_ = a.part;
          last_ack_code_ = a.code;
        }
      } else if (f.type == HIL_T_COMMAND) {
        hil_command_t c{};
        if (hil_unpack_command(&f, &c) != HIL_OK) continue;
        commands_.push_back({board_->cycle(), c.tick, c.out.left_pulse_us, c.out.right_pulse_us,
                             c.out.step, c.out.events});
        have_status_ = true;
        status_step_ = c.out.step;
        status_events_ = static_cast<uint8_t>(status_events_ | c.out.events);
        status_ek_mm_ = c.out.e_k_mm;
      }
    }
  }
}

int CoSim::run_until(uint64_t target, std::string* err) {
  const int st = board_->run_until(target);
  drain_link();
  if (st == 0) return 0;
  if (err)
    *err = std::string("firmware ") + (st == 1 ? "crashed" : "halted") + " at cycle " +
           std::to_string(board_->cycle());
  return 1;
}

// Runs until a frame of `type` (for ACK: of PARAMS part `part`) came, at
// most limit_s of emulated time.
bool CoSim::run_for_frame(uint8_t type, uint8_t part, double limit_s, std::string* err,
                          uint8_t* ack_code) {
  const uint64_t end = board_->cycle() + us_to_cycles(limit_s * 1e6, f_hz_);
  const uint64_t slice = us_to_cycles(1000.0, f_hz_);
  while (board_->cycle() < end) {
    if (run_until(board_->cycle() + slice, err) != 0) return false;
    if (type == HIL_T_BOOT && boot_seen_) return true;
    if (type == HIL_T_ACK && last_ack_part_ == part) {
      if (ack_code) *ack_code = last_ack_code_;
      return true;
    }
  }
  if (err)
    *err = type == HIL_T_BOOT ? "no BOOT from the firmware within 2 s of emulated time"
                              : "no ACK for PARAMS part " + std::to_string(part) +
                                    " within 0.5 s of emulated time";
  return false;
}

int CoSim::boot(std::string* err) { return run_for_frame(HIL_T_BOOT, 0, kBootLimitS, err, nullptr) ? 0 : 1; }

int CoSim::load_params(std::string* err) {
  const Scenario& sc = world_->scenario();
  const wf_params_t p = to_core_params(sc);
  hil_link_params_t link{};
  link.period_ms = static_cast<uint16_t>(std::lround(sc.sim.control_period * 1000.0));
  const double stale = std::ceil(sc.controller.sensor_timeout_s / sc.sim.control_period - 1e-9);
  link.stale_periods = static_cast<uint8_t>(std::min(255.0, std::max(1.0, stale)));
  const uint8_t parts[] = {HIL_PARAMS_SCALARS, HIL_PARAMS_LEFT, HIL_PARAMS_RIGHT,
                           HIL_PARAMS_LINK,    HIL_PARAMS_EXT,  HIL_PARAMS_APPLY};
  for (uint8_t part : parts) {
    uint8_t wire[HIL_MAX_WIRE];
    const size_t n = hil_encode_params(&p, &link, part, wire, sizeof wire);
    if (n == 0) {
      if (err) *err = "PARAMS part " + std::to_string(part) + " cannot be encoded";
      return 2;
    }
    last_ack_part_ = -1;
    board_->uart_push(wire, n);
    uint8_t code = 0;
    if (!run_for_frame(HIL_T_ACK, part, kAckLimitS, err, &code)) return 1;
    if (code != HIL_OK) {
      if (err)
        *err = "the firmware refused PARAMS part " + std::to_string(part) + " (code " +
               std::to_string(code) + "): the scenario needs what this firmware lacks";
      return 2;
    }
  }
  return 0;
}

// ---------------------------------------------------------------- the run
int CoSim::run(std::string* err) {
  if (const int rc = boot(err)) return rc;
  if (const int rc = load_params(err)) return rc;
  world_->set_sonar_schedule(false);
  c0_ = board_->cycle();
  next_compass_us_ = 0;
  const SensorFrame f0 = world_->sense();
  world_left_ = f0.left_ticks;
  world_right_ = f0.right_ticks;
  enc_[0].set_count(world_left_, c0_, dt_cycles_);
  enc_[1].set_count(world_right_, c0_, dt_cycles_);
  return run_ticks(err);
}

int CoSim::run_ticks(std::string* err) {
  const int64_t last = final_tick(world_->scenario().sim);
  while (true) {
    for (const SimEvent& e : world_->take_events()) {
      rec_.feed(e);
      if (o_.publish) o_.publish(bridge::kChannelSimEvent, bridge::encode(o_.run_id, e));
    }
    const RobotState st = world_->state();
    rec_.feed(st);
    if (o_.publish) o_.publish(bridge::kChannelRobotState, bridge::encode(o_.run_id, st));
    if (world_->scenario().sim.stop_at_target && world_->target_reached()) {
      finish("target");
      return 0;
    }
    if (world_->tick() >= last) {
      finish("duration");
      return 0;
    }
    record_tick(st);
    publish_tick(st);
    if (const int rc = run_period(err)) {
      finish("firmware");
      return rc;
    }
  }
}

// The tick's sonar readings (the latest of each sensor), the command the
// servos see now, and the firmware's latest decision.
void CoSim::record_tick(const RobotState& st) {
  const int64_t tick = world_->tick();
  const SensorFrame f = world_->sense();
  rec_.feed(tick, f.sonar);
  rec_.feed(tick, st.applied);
  if (!have_status_) return;
  report::ControllerStatus s;
  s.tick = tick;
  s.utime = world_->utime();
  s.step = status_step_;
  s.events = status_events_;
  s.e_k_m = static_cast<double>(static_cast<float>(status_ek_mm_) / 1000.0f);
  rec_.feed(s);
  status_events_ = 0;
}

void CoSim::publish_tick(const RobotState& st) {
  if (!o_.publish) return;
  const auto& row = rec_.rows().at(world_->tick());
  bridge::SonarPart sp = bridge::sonar_part(world_->sense());
  o_.publish(bridge::kChannelSonar, bridge::encode(o_.run_id, sp));
  bridge::WheelCommand w;
  w.tick = st.tick;
  w.utime = st.utime;
  w.cmd = st.applied;
  o_.publish(bridge::kChannelWheelCmd, bridge::encode(o_.run_id, w));
  if (!row.has_status) return;
  bridge::ControllerStatus cs;
  cs.tick = st.tick;
  cs.utime = st.utime;
  cs.step = row.step;
  cs.events = row.events;
  cs.e_k_m = row.e_k_m;
  cs.cmd = st.applied;
  o_.publish(bridge::kChannelControllerStatus, bridge::encode(o_.run_id, cs));
}

int CoSim::run_period(std::string* err) {
  const int64_t period_us = std::max<int64_t>(
      1, std::llround(world_->scenario().sim.control_period * 1e6));
  const int64_t boundary = (world_->tick() + 1) * period_us;
  const int64_t dt_us = std::max<int64_t>(
      1, std::llround(world_->scenario().sim.physics_dt * 1e6));
  while (world_->utime() + dt_us < boundary)
    if (const int rc = run_physics_step(false, err)) return rc;
  return run_physics_step(true, err);
}

// One physics step: the devices get the World's state at its start, the
// chip runs the step's cycles, the World steps with the command known at
// the start, and the pulses measured meanwhile command the next step.
int CoSim::run_physics_step(bool last_of_period, std::string* err) {
  const uint64_t start = c0_ + us_to_cycles(static_cast<double>(world_->utime()), f_hz_);
  const uint64_t end =
      c0_ + us_to_cycles(static_cast<double>(world_->utime()) + world_->scenario().sim.physics_dt * 1e6, f_hz_);
  if (world_->utime() >= next_compass_us_) {
    const double az = world_->sense().azimuth_deg;
    if (o_.observe) o_.observe(*this, Options::Hook::Compass, 0);
    if (tx_.send(az, std::max(start, board_->cycle())))
      compass_.push_back({board_->cycle(), az, tx_.last_sentence()});
    next_compass_us_ += std::max<int64_t>(compass_period_us_, 1);
  }
  arm();
  if (const int rc = run_until(end, err)) return rc;
  if (last_of_period)
    world_->advance_control_period();
  else
    world_->step();
  if (have_pwm_[0]) applied_.left_pulse_us = static_cast<int32_t>(std::lround(cmd_left_us_));
  if (have_pwm_[1]) applied_.right_pulse_us = static_cast<int32_t>(std::lround(cmd_right_us_));
  world_->set_command(applied_);
  const SensorFrame f = world_->sense();
  world_left_ = f.left_ticks;
  world_right_ = f.right_ticks;
  enc_[0].set_count(world_left_, end, dt_cycles_);
  enc_[1].set_count(world_right_, end, dt_cycles_);
  if (o_.observe) o_.observe(*this, Options::Hook::Step, 0);
  return 0;
}

void CoSim::finish(const std::string& reason) {
  SimEvent e;
  e.type = SimEventType::RunFinished;
  e.tick = world_->tick();
  e.utime = world_->utime();
  const RobotState st = world_->state();
  e.x = st.x;
  e.y = st.y;
  e.detail = reason;
  rec_.feed(e);
  if (o_.publish) o_.publish(bridge::kChannelSimEvent, bridge::encode(o_.run_id, e));
}

report::Summary CoSim::summary() const { return rec_.summarize("firmware-robot", 0.0, 0.0); }

}  // namespace echorig::avr
