// echorig run: the child table and the program look-up (see children.hpp).
#include "echorig/run/children.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>

namespace echorig::run {
namespace {

struct ProgramRow {
  Program program;
  const char* name;
  const char* env;        // override
  const char* build_rel;  // from src/run/ in the build tree
  bool takes_run_id;      // switch on once the program has --run-id
};

const ProgramRow kPrograms[] = {
    {Program::Sim, "echorig-sim", "ECHORIG_SIM_BIN", "../sim/echorig-sim", true},
    {Program::Controller, "echorig-controller", "ECHORIG_CONTROLLER_BIN",
     "../controller/echorig-controller", true},
    {Program::Hil, "echorig-hil", "ECHORIG_HIL_BIN", "../../hil/adapter/echorig-hil", true},
    {Program::Avr, "echorig-avr", "ECHORIG_AVR_BIN", "../../hil/avr/echorig-avr", false},
    {Program::Cosim, "echorig-cosim", "ECHORIG_COSIM_BIN", "../../hil/avr/echorig-cosim", true},
};

const ProgramRow& row_of(Program p) { return kPrograms[static_cast<int>(p)]; }

bool is_file(const std::string& p, bool executable) {
  struct stat st;
  return !p.empty() && ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode) &&
         (!executable || ::access(p.c_str(), X_OK) == 0);
}

Located first_existing(const char* env, const std::vector<std::string>& cands, bool executable) {
  Located l;
  if (const char* e = std::getenv(env); e && *e) {
    l.tried = std::string("$") + env + "=" + e;
    if (is_file(e, executable)) l.path = e;
    return l;
  }
  for (const auto& c : cands) {
    l.tried += (l.tried.empty() ? "" : ", ") + c;
    if (is_file(c, executable)) {
      l.path = c;
      return l;
    }
  }
  return l;
}

// ---------------------------------------------------------------- roles
enum class Role { NativeController, ExternalController, Emulator, Adapter, Sim, CoSim };

std::vector<std::string> scenario_arg(const LaunchContext& c) {
  if (c.opt->scenario_path) return {*c.opt->scenario_path};
  return {};
}

std::vector<std::string> run_id_arg(const LaunchContext& c, Program p) {
  if (!c.run_id || !program_takes_run_id(p)) return {};
  return {"--run-id", std::to_string(*c.run_id)};
}

void append(std::vector<std::string>& a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
}

std::string log_of(const LaunchContext& c, const std::string& name) {
  return c.out_dir + "/" + name + ".log";
}

PlannedChild native_controller(const LaunchContext& c) {
  PlannedChild k;
  auto& a = k.spec.argv;
  a = {c.programs[static_cast<int>(Program::Controller)]};
  append(a, scenario_arg(c));
  append(a, {"--lcm-url", c.url});
  append(a, run_id_arg(c, Program::Controller));
  k.ready = Ready::LcmUp;
  k.ready_timeout_s = 5.0;
  return k;
}

PlannedChild external_controller(const LaunchContext& c) {
  PlannedChild k;
  k.spec.argv = {"/bin/sh", "-c", c.opt->controller_cmd};
  k.spec.env["LCM_DEFAULT_URL"] = c.url;
  if (c.run_id) k.spec.env["ECHORIG_RUN_ID"] = std::to_string(*c.run_id);
  k.ready = Ready::LcmUp;  // any LCM library makes the self-test
  k.ready_timeout_s = 10.0;
  return k;
}

std::string avr_speed(const LaunchContext& c) {
  if (!c.opt->avr_speed.empty()) return c.opt->avr_speed;
  return c.scenario->sim.mode == SimMode::Lockstep ? "lockstep" : "1";
}

PlannedChild emulator(const LaunchContext& c) {
  PlannedChild k;
  k.pty_link = c.out_dir + "/avr.pty";
  auto& a = k.spec.argv;
  a = {c.programs[static_cast<int>(Program::Avr)], c.firmware, "--pty-link", k.pty_link,
       "--lcm-url", c.url, "--report", c.out_dir + "/avr.json"};
  // Pacing: with the sim in lockstep, the board runs exactly one control
  // period of emulated time per tick (deterministic, the firmware sees its
  // frames one period apart as on the robot); otherwise real time.
  const std::string speed = avr_speed(c);
  append(a, {"--speed", speed});
  if (speed == "lockstep") {
    const long period_ms = std::lround(c.scenario->sim.control_period * 1000.0);
    append(a, {"--lockstep-period", std::to_string(period_ms)});
  }
  k.ready = Ready::PtyLink;
  k.ready_timeout_s = 10.0;
  k.ready_required = true;
  return k;
}

PlannedChild adapter(const LaunchContext& c) {
  PlannedChild k;
  const std::string dev =
      c.opt->controller == ControllerKind::Firmware ? c.out_dir + "/avr.pty" : c.opt->port;
  auto& a = k.spec.argv;
  // HIL_STATS often: its "running" is the handshake that the board has our
  // parameters, and the sim starts right after it.
  a = {c.programs[static_cast<int>(Program::Hil)], "--port", dev, "--baud",
       std::to_string(c.opt->baud), "--lcm-url", c.url, "--stats-period", "0.05"};
  // A board paced in lockstep answers in emulated time: the adapter then
  // waits for every answer with no wall-clock timeout.
  if (c.opt->controller == ControllerKind::Firmware && avr_speed(c) == "lockstep")
    a.push_back("--lockstep");
  append(a, run_id_arg(c, Program::Hil));
  append(a, scenario_arg(c));
  k.ready = Ready::HilRunning;
  k.ready_timeout_s = 15.0;
  return k;
}

PlannedChild sim(const LaunchContext& c) {
  PlannedChild k;
  auto& a = k.spec.argv;
  a = {c.programs[static_cast<int>(Program::Sim)]};
  append(a, scenario_arg(c));
  append(a, {"--lcm-url", c.url, "--state-csv", c.out_dir + "/sim_state.csv"});
  if (!c.opt->mode.empty()) append(a, {"--mode", c.opt->mode});
  append(a, run_id_arg(c, Program::Sim));
  k.start_gate = c.out_dir + "/sim.start";
  append(a, {"--start-gate", k.start_gate});
  a.push_back("--quiet");
  return k;
}

// The robot-mode firmware and the World in one process, in the sim's place:
// it publishes what the sim would (and the commands the servos see), so the
// run is recorded like any other. Emulated time only: no pacing flag.
PlannedChild cosim(const LaunchContext& c) {
  PlannedChild k;
  auto& a = k.spec.argv;
  a = {c.programs[static_cast<int>(Program::Cosim)], c.firmware};
  append(a, scenario_arg(c));
  append(a, {"--lcm-url", c.url});
  append(a, run_id_arg(c, Program::Cosim));
  a.push_back("--quiet");
  return k;
}

struct RoleRow {
  Role role;
  const char* child;               // child name: messages and <child>.log
  std::optional<Program> program;  // none: the user's command
  PlannedChild (*plan)(const LaunchContext&);
};
const RoleRow kRoles[] = {
    {Role::NativeController, "controller", Program::Controller, native_controller},
    {Role::ExternalController, "controller", std::nullopt, external_controller},
    {Role::Emulator, "avr", Program::Avr, emulator},
    {Role::Adapter, "hil", Program::Hil, adapter},
    {Role::Sim, "sim", Program::Sim, sim},
    {Role::CoSim, "sim", Program::Cosim, cosim},
};

struct KindRow {
  ControllerKind kind;
  std::vector<Role> roles;  // controller side, in start order
  Role sim = Role::Sim;     // the child named "sim", started last
};
const KindRow kKinds[] = {
    {ControllerKind::Native, {Role::NativeController}},
    {ControllerKind::Hil, {Role::Adapter}},
    {ControllerKind::Firmware, {Role::Emulator, Role::Adapter}},
    {ControllerKind::External, {Role::ExternalController}},
    {ControllerKind::FirmwareRobot, {}, Role::CoSim},
};

std::vector<Role> roles_of(ControllerKind kind) {
  std::vector<Role> roles;
  Role sim = Role::Sim;
  for (const auto& k : kKinds) {
    if (k.kind == kind) roles = k.roles, sim = k.sim;
  }
  roles.push_back(sim);
  return roles;
}

const RoleRow& role_row(Role r) { return kRoles[static_cast<int>(r)]; }

}  // namespace

const char* program_name(Program p) { return row_of(p).name; }
bool program_takes_run_id(Program p) { return row_of(p).takes_run_id; }

Located locate_program(Program p, const std::string& exe_dir) {
  const ProgramRow& r = row_of(p);
  std::vector<std::string> cands;
  if (!exe_dir.empty()) {
    cands = {exe_dir + "/" + r.name, exe_dir + "/" + r.build_rel,
             exe_dir + "/../libexec/echorig/" + r.name};
  }
  return first_existing(r.env, cands, true);
}

Located locate_firmware(const std::string& exe_dir, bool robot) {
  const std::string elf = robot ? "echorig-fw-robot.elf" : "echorig-fw.elf";
  std::vector<std::string> cands;
  if (!exe_dir.empty()) {
    cands = {exe_dir + "/../../hil/firmware/avr/" + elf,
             exe_dir + "/../share/echorig/firmware/" + elf};
  }
  return first_existing(robot ? "ECHORIG_FIRMWARE_ROBOT_ELF" : "ECHORIG_FIRMWARE_ELF", cands,
                        false);
}

std::vector<Program> programs_of(ControllerKind kind) {
  std::vector<Program> ps;
  for (Role r : roles_of(kind)) {
    if (role_row(r).program) ps.push_back(*role_row(r).program);
  }
  return ps;
}

std::vector<PlannedChild> plan_children(const LaunchContext& ctx) {
  std::vector<PlannedChild> out;
  for (Role r : roles_of(ctx.opt->controller)) {
    PlannedChild k = role_row(r).plan(ctx);
    k.spec.name = role_row(r).child;
    k.spec.log_path = log_of(ctx, k.spec.name);
    out.push_back(std::move(k));
  }
  return out;
}

std::vector<std::string> controller_side(ControllerKind kind) {
  std::vector<std::string> names;
  for (Role r : roles_of(kind)) {
    if (r != Role::Sim && r != Role::CoSim) names.emplace_back(role_row(r).child);
  }
  return names;
}

}  // namespace echorig::run
