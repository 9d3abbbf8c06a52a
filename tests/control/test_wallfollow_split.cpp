// The contract of the tick's two halves (wallfollow.h): wf_step is
// wf_step_output then wf_step_update; the area goal's update changes
// nothing; the decision of a pose goal does not read this tick's encoders
// (it sees the pose through the previous tick); an update after a tick that
// decided nothing changes nothing. Tick by tick on closed-loop runs.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "closed_loop.hpp"
#include "echorig/control/core_io.hpp"
#include "echorig/control/wallfollow.h"
#include "echorig/world.hpp"

namespace {

using echorig::ServoCommand;
using echorig::World;

bool same_bytes(const wf_state_t& a, const wf_state_t& b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}
bool same_bytes(const wf_output_t& a, const wf_output_t& b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

// Runs `name` closed loop with wf_step; at each tick `check` sees the state
// before the tick, the input and the output wf_step gave. Returns the ticks.
template <class Check>
int64_t each_tick(const std::string& name, Check check) {
  const echorig::Scenario sc = echorig::testing::named_scenario(name);
  const wf_params_t p = echorig::to_core_params(sc);
  World w(sc);
  wf_state_t s;
  wf_init(&s, &p);
  int64_t ticks = 0;
  while (w.time_s() < sc.sim.duration) {
    if (sc.sim.stop_at_target && w.target_reached()) break;
    const wf_input_t in = echorig::to_core_input(w.sense());
    const wf_state_t before = s;
    wf_output_t o{};
    wf_step(&s, &p, &in, &o);
    check(p, before, in, o, s);
    if (::testing::Test::HasFatalFailure()) return ticks;
    w.set_command(ServoCommand{o.left_pulse_us, o.right_pulse_us});
    w.advance_control_period();
    ++ticks;
    if (s.step == WF_STEP_STOPPED && ticks > 50) break;
  }
  return ticks;
}

const char* const kRuns[] = {"paper", "left", "rectangle", "paper-point", "box-point"};

TEST(WallfollowSplit, StepIsOutputThenUpdate) {
  for (const char* name : kRuns) {
    const int64_t n = each_tick(name, [&](const wf_params_t& p, const wf_state_t& before,
                                          const wf_input_t& in, const wf_output_t& o,
                                          const wf_state_t& after) {
      wf_state_t s = before;
      wf_output_t h;
      std::memset(&h, 0x5A, sizeof h);
      wf_step_output(&s, &p, &in, &h);
      ASSERT_TRUE(same_bytes(h, o)) << name << " tick " << in.tick;
      wf_step_update(&s, &p, &in);
      ASSERT_TRUE(same_bytes(s, after)) << name << " tick " << in.tick;
    });
    EXPECT_GT(n, 50) << name;
  }
}

TEST(WallfollowSplit, AreaGoalUpdateChangesNothing) {
  int64_t total = 0;
  for (const char* name : {"paper", "left", "rectangle", "square", "circle"}) {
    total += each_tick(name, [&](const wf_params_t& p, const wf_state_t& before,
                                 const wf_input_t& in, const wf_output_t&, const wf_state_t&) {
      ASSERT_EQ(p.goal, WF_GOAL_AREA) << name;
      wf_state_t s = before;
      wf_output_t o;
      wf_step_output(&s, &p, &in, &o);
      const wf_state_t decided = s;
      wf_step_update(&s, &p, &in);
      ASSERT_TRUE(same_bytes(s, decided)) << name << " tick " << in.tick;
    });
  }
  EXPECT_GT(total, 1000);
}

// The pose goals' decision: the same for any encoder counts of this tick
// (they reach the pose only in wf_step_update), while the update does use
// them once the robot moves.
TEST(WallfollowSplit, PoseDecisionIgnoresThisTicksEncoders) {
  for (const char* name : {"paper-point", "box-point"}) {
    int64_t moved = 0;
    each_tick(name, [&](const wf_params_t& p, const wf_state_t& before, const wf_input_t& in,
                        const wf_output_t& o, const wf_state_t& after) {
      ASSERT_NE(p.goal, WF_GOAL_AREA) << name;
      wf_input_t other = in;
      other.left_ticks += 37;
      other.right_ticks -= 11;
      wf_state_t s = before;
      wf_output_t h;
      wf_step_output(&s, &p, &other, &h);
      ASSERT_TRUE(same_bytes(h, o)) << name << " tick " << in.tick;
      wf_state_t decided = before;
      wf_output_t o2;
      wf_step_output(&decided, &p, &in, &o2);
      ASSERT_TRUE(same_bytes(s, decided)) << name << " tick " << in.tick;
      wf_step_update(&s, &p, &other);
      if (after.step != WF_STEP_STOPPED && (after.flags2 & 0x01) && (before.flags2 & 0x01) &&
          (s.x_q10 != after.x_q10 || s.y_q10 != after.y_q10))
        ++moved;
    });
    EXPECT_GT(moved, 50) << name << ": the update must read the encoders";
  }
}

// A tick that decides nothing (an invalid input, a stopped core) leaves the
// state untouched, its update included.
TEST(WallfollowSplit, UpdateAfterNoDecisionChangesNothing) {
  for (const char* name : {"paper", "paper-point"}) {
    each_tick(name, [&](const wf_params_t& p, const wf_state_t&, const wf_input_t& in,
                        const wf_output_t&, const wf_state_t& after) {
      wf_input_t bad = in;
      bad.azimuth_ddeg = 3600;
      wf_state_t s = after;
      wf_output_t o;
      wf_step_output(&s, &p, &bad, &o);
      wf_step_update(&s, &p, &bad);
      ASSERT_TRUE(same_bytes(s, after)) << name << " tick " << in.tick;
      ASSERT_EQ(o.step, WF_STEP_STOPPED);
    });
  }
}

}  // namespace
