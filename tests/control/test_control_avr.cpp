// The control core compiled for the ATmega162 (wfcore.elf, the firmware's
// compiler flags) on the emulated MCU against the host core, tick by tick in
// closed loop, in both goal modes: every output must be bit-identical.
#include <gtest/gtest.h>

#include <string>

#include "avr_core.hpp"
#include "closed_loop.hpp"
#include "params_bounds.hpp"
#include "scene_gen.hpp"

namespace {

using namespace echorig;
using namespace echorig::testing;

void expect_identical(const Scenario& sc, const std::string& what) {
  std::string err;
  auto mcu = AvrCore::load(ECHORIG_WFCORE_ELF, &err);
  ASSERT_TRUE(mcu) << err;
  const AvrLoopResult r = run_with_avr(sc, *mcu);
  ASSERT_TRUE(r.error.empty()) << what << ": " << r.error;
  EXPECT_GT(r.ticks, 100) << what;
  EXPECT_EQ(r.mismatches, 0) << what << ": first at tick " << r.first_mismatch;
}

TEST(ControlAvr, AreaGoalScenariosBitIdentical) {
  for (const char* n : {"paper", "left", "square"}) expect_identical(named_scenario(n), n);
}

TEST(ControlAvr, PointGoalScenariosBitIdentical) {
  for (const char* n : {"paper-point", "box-point"}) expect_identical(named_scenario(n), n);
}

TEST(ControlAvr, GeneratedScenesBitIdentical) {
  for (int i = 0; i < 2; ++i) {
    Scenario sc = generated_scene(7, i, i % 2 ? Goal::Point : Goal::Area);
    if (i % 2) sc.sim.stop_at_target = false;
    expect_identical(sc, sc.name);
  }
}

// wf_params_check on the MCU (its table in program memory) gives the host's
// answer for each documented bound and one past it, in every goal mode.
TEST(ControlAvr, ParamsBoundsAgreeWithTheHost) {
  std::string err;
  auto mcu = AvrCore::load(ECHORIG_WFCORE_ELF, &err);
  ASSERT_TRUE(mcu) << err;
  for (const ParamsBoundCase& c : params_bound_cases()) {
    const int host = wf_params_check(&c.params);
    ASSERT_EQ(host, c.expect) << c.what;
    EXPECT_EQ(mcu->check(c.params, &err), host) << c.what << " " << err;
  }
}

}  // namespace
