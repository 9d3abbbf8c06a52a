// The robot's own firmware (robot mode) in the emulated ATmega162, closed-loop
// against the World at pin level (hil/avr/cosim.hpp), on the paper scenario.
// One run serves every pin check (each ctest entry is its own process, and
// a run costs tens of seconds of CPU); what the firmware made of its pins is
// read back from its RAM at the instant that matters.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "board.hpp"
#include "cosim.hpp"
#include "echorig/geometry.hpp"
#include "echorig/report/report.hpp"
#include "echorig/scenario_io.hpp"
#include "echorig/sweep/run_case.hpp"
#include "hil_skip.hpp"

namespace {

using echorig::avr::CoSim;
using Hook = CoSim::Options::Hook;

// fw_app_t offsets as avr-gcc lays the struct out (robot_offsets.c).
std::map<std::string, unsigned> read_offsets() {
  std::map<std::string, unsigned> m;
  std::ifstream f(ECHORIG_FW_ROBOT_OFFSETS);
  std::string name;
  unsigned v = 0;
  while (f >> name >> v) m[name] = v;
  return m;
}

bool have_firmware() {
  std::ifstream f(ECHORIG_FW_ROBOT_ELF);
  return f.good() && !read_offsets().empty();
}

// What the firmware believed at each hook, next to what the World said.
struct Observed {
  uint16_t app = 0;
  std::map<std::string, unsigned> off;
  // per ping: the World's previous reading of that sensor, the firmware's
  struct Echo {
    int sensor;
    bool echo;
    int32_t world_us;
    uint16_t fw_us;
  };
  std::vector<Echo> echoes;
  std::vector<int> last_ping_index = std::vector<int>(6, -1);
  // per compass sentence: the previous one's azimuth, the firmware's
  struct Heading {
    double world_deg;
    uint16_t fw_ddeg;
  };
  std::vector<Heading> headings;
  uint16_t compass_good = 0, compass_errors = 0;
  int encoder_mismatch = 0, encoder_checks = 0;
  int64_t world_variation[2] = {0, 0};
  int32_t world_prev[2] = {0, 0};
  bool have_prev = false;

  uint16_t u16(const CoSim& c, unsigned at) const {
    return static_cast<uint16_t>(c.peek(static_cast<uint16_t>(app + at)) |
                                 (c.peek(static_cast<uint16_t>(app + at + 1)) << 8));
  }
  void hook(const CoSim& c, Hook h, int arg);
};

void Observed::hook(const CoSim& c, Hook h, int arg) {
  if (h == Hook::Ping) {
    const int prev = last_ping_index[static_cast<size_t>(arg)];
    if (prev >= 0) {
      const CoSim::Ping& p = c.pings()[static_cast<size_t>(prev)];
      echoes.push_back({arg, p.echo, p.echo_us,
                        u16(c, off.at("sonar_echo_us") + 2u * static_cast<unsigned>(arg))});
    }
    last_ping_index[static_cast<size_t>(arg)] = static_cast<int>(c.pings().size()) - 1;
  } else if (h == Hook::Compass) {
    if (!c.compass_sent().empty())
      headings.push_back({c.compass_sent().back().azimuth_deg, u16(c, off.at("compass_azimuth_ddeg"))});
    compass_good = u16(c, off.at("compass_good"));
    compass_errors = u16(c, off.at("compass_errors"));
  } else {
    for (int s = 0; s < 2; ++s) {
      const auto fw = c.firmware_ticks(s);
      ++encoder_checks;
      if (!fw || *fw != c.encoder_pulses_driven(s)) ++encoder_mismatch;
      if (have_prev) world_variation[s] += std::llabs(c.world_ticks(s) - world_prev[s]);
      world_prev[s] = c.world_ticks(s);
    }
    have_prev = true;
  }
}

std::unique_ptr<CoSim> make(Observed* obs, const echorig::Scenario& sc) {
  CoSim::Options o;
  o.elf = ECHORIG_FW_ROBOT_ELF;
  o.scenario = sc;
  o.quiet = true;
  if (obs) o.observe = [obs](const CoSim& c, Hook h, int a) { obs->hook(c, h, a); };
  std::string err;
  auto cs = CoSim::create(o, &err);
  EXPECT_TRUE(cs) << err;
  return cs;
}

std::string csv_of(const CoSim& c) {
  std::ostringstream os;
  echorig::report::write_trajectory_csv(os, c.recorder().rows());
  return os.str();
}

void check_triggers(const CoSim& c) {
  for (int i = 0; i < 6; ++i) {
    const auto& st = c.sonar(i).stats();
    EXPECT_GT(st.pings, 700u) << "U" << i + 1;  // once per 100 ms
    EXPECT_EQ(st.short_triggers, 0u) << "U" << i + 1;
    EXPECT_EQ(st.ignored_busy, 0u) << "U" << i + 1;
    EXPECT_GE(st.min_trigger_us, 10.0) << "U" << i + 1;  // SRF05: >= 10 us
    EXPECT_GE(st.min_period_us, 50000.0 - 1.0) << "U" << i + 1;  // SRF05: >= 50 ms
  }
}

// The echo line as the pin showed it: after echo_delay_us, the World's
// reading wide (range x us_per_cm), or the no-echo pulse.
void check_echo_pins(const CoSim& c, double us_per_cm) {
  std::vector<std::vector<CoSim::EchoPulse>> by(6);
  for (const auto& e : c.echo_pulses()) by[static_cast<size_t>(e.sensor)].push_back(e);
  std::vector<size_t> k(6, 0);
  int checked = 0;
  for (const auto& p : c.pings()) {
    auto& list = by[static_cast<size_t>(p.sensor)];
    size_t& j = k[static_cast<size_t>(p.sensor)];
    if (j >= list.size()) continue;  // the run ended during this echo
    const auto& e = list[j++];
    const double delay = echorig::avr::cycles_to_us(e.rise - p.trigger_fall, c.frequency());
    const double width = echorig::avr::cycles_to_us(e.fall - e.rise, c.frequency());
    EXPECT_NEAR(delay, 700.0, 1.0);
    const double want = p.echo ? p.range_m * 100.0 * us_per_cm : 30000.0;
    ASSERT_NEAR(width, want, 1.0) << "U" << p.sensor + 1 << " ping at cycle " << p.trigger_fall;
    ++checked;
  }
  EXPECT_GT(checked, 4000);  // six sonars, one ping each per 100 ms
}

// What the firmware measured (its fw_sonar echo_us): the World's width to
// within 1 us, every echo. The pin-change handler reads the timer first;
// every other handler lets it in at once and the main loop never holds
// interrupts off for more than a 16-bit timer read, so an edge's timestamp
// is late by a constant (which cancels) plus at most a few cycles; the
// timer's 0.54 us tick and one rounding make the rest.
void check_firmware_echoes(const Observed& o) {
  int echo = 0, off_by_more = 0, exact = 0, worst = 0;
  for (const auto& e : o.echoes) {
    if (!e.echo) {
      EXPECT_EQ(e.fw_us, 0xFFFFu) << "U" << e.sensor + 1;
      continue;
    }
    ++echo;
    const int d = std::abs(static_cast<int>(e.fw_us) - e.world_us);
    worst = std::max(worst, d);
    if (d > 1) ++off_by_more;
    if (d == 0) ++exact;
    if (d > 1 && std::getenv("COSIM_DEBUG"))
      std::printf("U%d world %d fw %u\n", e.sensor + 1, e.world_us, e.fw_us);
  }
  std::printf("firmware echo widths: %d echoes, %d exact, %d off by more than 1 us, worst %d us\n",
              echo, exact, off_by_more, worst);
  EXPECT_GT(echo, 1000);
  EXPECT_EQ(off_by_more, 0);
  EXPECT_LE(worst, 1);
}

void check_compass(const CoSim& c, const Observed& o) {
  EXPECT_EQ(c.uart1_cycles_per_frame(), c.frame_cycles_compass());  // 9600 8N1 both sides
  EXPECT_EQ(c.compass_bytes_garbled(), 0u);
  ASSERT_GT(o.headings.size(), 700u);
  for (const auto& h : o.headings) {
    const long want = std::lround(h.world_deg * 10.0) % 3600;  // 0.1 degree
    ASSERT_EQ(h.fw_ddeg, want) << "World " << h.world_deg << " deg";
  }
  EXPECT_EQ(o.compass_errors, 0);
  EXPECT_EQ(o.compass_good, o.headings.size());  // every sentence but the newest parsed
}

void check_encoders(const CoSim& c, const Observed& o) {
  EXPECT_EQ(o.encoder_mismatch, 0) << "of " << o.encoder_checks;
  for (int s = 0; s < 2; ++s) {
    EXPECT_GT(c.encoder_pulses(s), 300u) << "side " << s;
    EXPECT_EQ(static_cast<int64_t>(c.encoder_pulses(s)), o.world_variation[s]) << "side " << s;
    EXPECT_LE(c.encoder_pulses(s) - c.encoder_pulses_driven(s), 10u);  // the last step's
  }
}

// Every pulse timed on OC1A/OC1B between two COMMANDs (after the new OCR is
// in effect) is what that COMMAND says the firmware set.
void check_pwm(const CoSim& c) {
  const auto& cmds = c.commands();
  const uint64_t ms = static_cast<uint64_t>(c.frequency() / 1000.0);
  size_t j = 0;
  int checked = 0;
  for (size_t i = 0; i + 1 < cmds.size(); ++i) {
    const uint64_t from = cmds[i].cycle + 25 * ms, to = cmds[i + 1].cycle - 10 * ms;
    while (j < c.pwm().size() && c.pwm()[j].cycle < from) ++j;
    for (size_t k = j; k < c.pwm().size() && c.pwm()[k].cycle < to; ++k) {
      const auto& p = c.pwm()[k];
      const double want = p.channel == 0 ? cmds[i].left_us : cmds[i].right_us;
      ASSERT_NEAR(p.high_us, want, 0.5) << "command " << i;
      EXPECT_NEAR(p.period_us, 20000.0, 0.5);
      ++checked;
    }
  }
  EXPECT_GT(checked, 3000);
}

void check_closed_loop(const CoSim& c) {
  const auto s = c.summary();
  EXPECT_EQ(s.controller, "firmware-robot");
  EXPECT_TRUE(s.success) << (s.failures.empty() ? "" : s.failures.front());
  EXPECT_EQ(s.collisions, 0);
  ASSERT_GT(s.wall_distance.samples, 100);
  EXPECT_NEAR(s.wall_distance.mean, 0.10, 0.02);
  EXPECT_GE(s.wall_distance.min, 0.04);
  std::printf("robot mode: %s, wall distance mean %.4f min %.4f max %.4f m, %d Step-3 ticks\n",
              s.finish_reason.c_str(), s.wall_distance.mean, s.wall_distance.min,
              s.wall_distance.max, s.wall_distance.samples);
}

// How far the pin-level run is from the native one (reported, not a target).
void report_native_difference(const CoSim& c, const echorig::Scenario& sc) {
  const auto native = echorig::sweep::run_case(sc, true);
  double worst = 0.0;
  int64_t at = -1;
  for (const auto& [tick, r] : c.recorder().rows()) {
    auto it = native.rows.find(tick);
    if (it == native.rows.end() || !r.has_state || !it->second.has_state) continue;
    const double d = std::hypot(r.x - it->second.x, r.y - it->second.y);
    if (d > worst) worst = d, at = tick;
  }
  std::printf("max position difference to native: %.4f m at tick %lld (native %lld ticks)\n",
              worst, static_cast<long long>(at), static_cast<long long>(native.summary.ticks));
  EXPECT_TRUE(native.summary.success);
}

TEST(AvrCoSim, RobotModeOnThePaperScenarioPinByPin) {
  if (!have_firmware()) ECHORIG_HIL_SKIP("robot-mode firmware not built (" ECHORIG_FW_ROBOT_ELF ")");
  const echorig::Scenario sc = echorig::default_scenario();
  Observed obs;
  obs.off = read_offsets();
  const auto app = echorig::avr::find_data_symbol(ECHORIG_FW_ROBOT_ELF, "app");
  ASSERT_TRUE(app);
  obs.app = *app;
  auto cs = make(&obs, sc);
  ASSERT_TRUE(cs);
  std::string err;
  ASSERT_EQ(cs->run(&err), 0) << err;
  check_triggers(*cs);
  check_echo_pins(*cs, sc.sonar.us_per_cm);
  check_firmware_echoes(obs);
  check_compass(*cs, obs);
  check_encoders(*cs, obs);
  check_pwm(*cs);
  check_closed_loop(*cs);
  report_native_difference(*cs, sc);
  // Deterministic: the same run again gives the same bytes.
  auto again = make(nullptr, sc);
  ASSERT_TRUE(again);
  ASSERT_EQ(again->run(&err), 0) << err;
  EXPECT_EQ(csv_of(*cs), csv_of(*again));
}

}  // namespace

namespace {

// Robot mode is built without the point goal: the firmware refuses such
// parameters, and the co-simulation says so instead of running.
TEST(AvrCoSim, ParametersTheFirmwareRefusesEndTheRunAsBadInput) {
  if (!have_firmware()) ECHORIG_HIL_SKIP("robot-mode firmware not built (" ECHORIG_FW_ROBOT_ELF ")");
  echorig::Scenario sc = echorig::default_scenario();
  sc.controller.goal = echorig::Goal::Point;
  auto cs = make(nullptr, sc);
  ASSERT_TRUE(cs);
  std::string err;
  EXPECT_EQ(cs->run(&err), 2);
  EXPECT_NE(err.find("refused"), std::string::npos) << err;
  EXPECT_TRUE(cs->recorder().rows().empty());
}

}  // namespace

namespace {

// The scenes beyond the paper, closed-loop in robot mode: the same result
// the controller has natively (success, no collision, the wall band).
void scene(const std::string& name) {
  if (!have_firmware()) ECHORIG_HIL_SKIP("robot-mode firmware not built (" ECHORIG_FW_ROBOT_ELF ")");
  const echorig::Scenario sc =
      echorig::load_scenario_file(std::string(ECHORIG_SCENARIO_DIR) + "/" + name + ".yaml");
  auto cs = make(nullptr, sc);
  ASSERT_TRUE(cs);
  std::string err;
  ASSERT_EQ(cs->run(&err), 0) << err;
  check_closed_loop(*cs);
}

TEST(AvrCoSim, RobotModeInTheRoom) { scene("room-hexagon"); }
TEST(AvrCoSim, RobotModePastTwoObstacles) { scene("two-obstacles"); }

}  // namespace

namespace {

// A compass at another baud rate than USART1's is not heard: the firmware
// never gets a heading and keeps the robot stopped.
TEST(AvrCoSim, ACompassAtAnotherBaudRateIsNotHeard) {
  if (!have_firmware()) ECHORIG_HIL_SKIP("robot-mode firmware not built (" ECHORIG_FW_ROBOT_ELF ")");
  echorig::Scenario sc = echorig::default_scenario();
  sc.sim.duration = 3.0;
  CoSim::Options o;
  o.elf = ECHORIG_FW_ROBOT_ELF;
  o.scenario = sc;
  o.quiet = true;
  o.compass.baud = 4800.0;
  std::string err;
  auto cs = CoSim::create(o, &err);
  ASSERT_TRUE(cs) << err;
  ASSERT_EQ(cs->run(&err), 0) << err;
  EXPECT_GT(cs->compass_bytes_garbled(), 300u);
  EXPECT_TRUE(cs->commands().empty());  // no heading: no control step
  const auto& last = cs->recorder().rows().rbegin()->second;
  EXPECT_EQ(last.x, 0.0);
  EXPECT_EQ(last.y, -1.3);
}

}  // namespace

namespace {

// Cross-talk at pin level, with the echo model (which models it): the
// robot at rest next to a wall 15 degrees from parallel on its right, U5
// (rear right) 0.3 m from it; U3's ping mirrored in the wall reaches U5
// after 0.5832 m of path (docs/sonar.md, tests/core/test_sonar_echo_world).
echorig::Scenario wall_on_the_right() {
  echorig::Scenario s = echorig::default_scenario();
  s.obstacles.clear();
  s.start = {0.0, 0.0, 0.0};
  s.target.center = {50.0, 50.0};
  s.sonar.model = echorig::SonarModel::Echo;
  s.sonar.noise_frac = 0.0;
  s.sim.duration = 1.0;
  const echorig::SonarMount u5 = s.sonar.mounts[4];
  const double psi = 15.0 * M_PI / 180.0;
  const echorig::Vec2 n{-std::sin(psi), std::cos(psi)}, d{std::cos(psi), std::sin(psi)};
  const echorig::Vec2 p0 = echorig::Vec2{u5.x, u5.y} - 0.3 * n;
  echorig::Obstacle wall;
  wall.type = echorig::ObstacleType::Wall;
  wall.points = {p0 - 3.0 * d, p0 + 3.0 * d};
  s.obstacles.push_back(wall);
  return s;
}

struct AtRest {
  std::vector<double> u5_range;       // the World's reading of each U5 ping
  std::vector<double> u5_echo_us;     // its echo pulse on PA4
  std::vector<uint8_t> groups_fired;  // the sensors of each ping instant
};

// The firmware as built (its grouped schedule), or with its schedule set to
// one group of all six every 50 ms in its RAM at its first ping (what the
// robot firmware did before). The compass talks at another baud rate, so
// the firmware never steps and the robot stays at rest (it pings all the
// same): every ping is taken at the start pose.
AtRest at_rest(bool all_six) {
  const auto off = read_offsets();
  const auto app = echorig::avr::find_data_symbol(ECHORIG_FW_ROBOT_ELF, "app");
  EXPECT_TRUE(app);
  CoSim::Options o;
  o.elf = ECHORIG_FW_ROBOT_ELF;
  o.scenario = wall_on_the_right();
  o.quiet = true;
  o.compass.baud = 4800.0;
  CoSim* self = nullptr;
  bool poked = !all_six;
  o.observe = [&](const CoSim&, Hook h, int) {
    if (poked || h != Hook::Ping || !self || !app) return;
    auto at = [&](const char* name) { return static_cast<uint16_t>(*app + off.at(name)); };
    self->poke(at("sonar_groups"), 0x3F);
    self->poke(at("sonar_n_groups"), 1);
    self->poke(at("sonar_slot"), 0);
    for (int k = 0; k < 4; ++k) {  // 50000 us, little-endian
      self->poke(static_cast<uint16_t>(at("sonar_interval_us") + k), static_cast<uint8_t>(50000u >> (8 * k)));
      self->poke(static_cast<uint16_t>(at("sonar_gap_us") + k), static_cast<uint8_t>(50000u >> (8 * k)));
    }
    poked = true;
  };
  std::string err;
  auto cs = CoSim::create(o, &err);
  EXPECT_TRUE(cs) << err;
  AtRest r;
  if (!cs) return r;
  self = cs.get();
  EXPECT_EQ(cs->run(&err), 0) << err;
  EXPECT_TRUE(cs->commands().empty());  // never stepped: at rest
  uint64_t last_fall = 0;
  for (const auto& p : cs->pings()) {
    if (p.trigger_fall != last_fall) r.groups_fired.push_back(0);
    last_fall = p.trigger_fall;
    r.groups_fired.back() = static_cast<uint8_t>(r.groups_fired.back() | (1u << p.sensor));
    if (p.sensor == 4) r.u5_range.push_back(p.range_m);
  }
  for (const auto& e : cs->echo_pulses())
    if (e.sensor == 4)
      r.u5_echo_us.push_back(echorig::avr::cycles_to_us(e.fall - e.rise, cs->frequency()));
  return r;
}

TEST(AvrCoSim, AllSixAtOnceHearEachOtherNextToAWallTheFirmwaresGroupsDoNot) {
  if (!have_firmware()) ECHORIG_HIL_SKIP("robot-mode firmware not built (" ECHORIG_FW_ROBOT_ELF ")");
  const AtRest grouped = at_rest(false), all = at_rest(true);
  // the firmware's own schedule: U1+U5, U2+U6, U3+U4 in turn
  ASSERT_GE(grouped.groups_fired.size(), 9u);
  const uint8_t groups[3] = {0x11, 0x22, 0x0C};
  for (size_t i = 0; i < grouped.groups_fired.size(); ++i)
    EXPECT_EQ(grouped.groups_fired[i], groups[i % 3]) << i;
  ASSERT_GE(grouped.u5_range.size(), 3u);
  for (double r : grouped.u5_range) EXPECT_NEAR(r, 0.3, 1e-3);  // its own echo
  for (double w : grouped.u5_echo_us) EXPECT_NEAR(w, 1800.0, 1.0);  // 0.3 m x 60 us/cm
  // all six at once: U3's ping through the wall comes first
  ASSERT_GE(all.groups_fired.size(), 9u);
  for (size_t i = 1; i < all.groups_fired.size(); ++i) EXPECT_EQ(all.groups_fired[i], 0x3F) << i;
  ASSERT_GE(all.u5_range.size(), 9u);
  for (size_t i = 1; i < all.u5_range.size(); ++i) EXPECT_NEAR(all.u5_range[i], 0.2916, 1e-3) << i;
  for (size_t i = 1; i < all.u5_echo_us.size(); ++i) EXPECT_NEAR(all.u5_echo_us[i], 1750.0, 1.0) << i;
}

}  // namespace
