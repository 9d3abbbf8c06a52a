// Test-only: lcm-gen messages <-> the bridge's structs, for tests that play
// a process's peer with lcm-gen types (typed lcm::LCM subscriptions, crafted
// messages with bad fields). Product code uses echorig/bridge/*.hpp, which
// hides the lcm-gen types and carries the run id. Everything here is a thin
// layer over echorig::bridge: the same validation, the same never-throwing
// raw decoders (run ids are dropped), the same TickAssembler. Library target
// echorig::test_lcm_bridge (tests/support/CMakeLists.txt).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wsign-conversion"
#endif
#include <echorig/compass_t.hpp>
#include <echorig/encoders_t.hpp>
#include <echorig/robot_state_t.hpp>
#include <echorig/sim_event_t.hpp>
#include <echorig/sonar_t.hpp>
#include <echorig/wheel_cmd_t.hpp>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

#include "echorig/bridge/bridge.hpp"

namespace echorig {
namespace lcm_bridge {

using bridge::kChannelCompass;
using bridge::kChannelControllerStatus;
using bridge::kChannelEncoders;
using bridge::kChannelRobotState;
using bridge::kChannelSimEvent;
using bridge::kChannelSonar;
using bridge::kChannelWheelCmd;
using bridge::kDefaultLcmUrl;
using bridge::kMaxCommandPulseUs;
using bridge::kMinCommandPulseUs;
using bridge::kSubscriptionQueue;
using bridge::resolve_lcm_url;
using bridge::sim_event_name;

using bridge::CompassPart;
using bridge::Decoded;
using bridge::EncodersPart;
using bridge::SonarPart;
using bridge::TickAssembler;
using bridge::WheelCommand;

// Core types -> lcm-gen messages (run_id 0).
sonar_t to_sonar_msg(const SensorFrame& f);
compass_t to_compass_msg(const SensorFrame& f);
encoders_t to_encoders_msg(const SensorFrame& f);
sonar_t to_sonar_msg(const SonarPart& p);
compass_t to_compass_msg(const CompassPart& p);
encoders_t to_encoders_msg(const EncodersPart& p);
robot_state_t to_robot_state_msg(const RobotState& s);
sim_event_t to_sim_event_msg(const SimEvent& e);
wheel_cmd_t to_wheel_cmd_msg(int64_t tick, int64_t utime, const ServoCommand& cmd);

// Validation of an already decoded message (rules: echorig/bridge/codec.hpp).
Decoded<WheelCommand> decode_wheel_cmd(const wheel_cmd_t& m);
Decoded<SonarPart> decode_sonar(const sonar_t& m);
Decoded<CompassPart> decode_compass(const compass_t& m);
Decoded<EncodersPart> decode_encoders(const encoders_t& m);
Decoded<RobotState> decode_robot_state(const robot_state_t& m);
Decoded<SimEvent> decode_sim_event(const sim_event_t& m);

// From a raw LCM payload; never throws (echorig/bridge/codec.hpp).
Decoded<WheelCommand> decode_wheel_cmd(const void* data, size_t size);
Decoded<SonarPart> decode_sonar(const void* data, size_t size);
Decoded<CompassPart> decode_compass(const void* data, size_t size);
Decoded<EncodersPart> decode_encoders(const void* data, size_t size);
Decoded<RobotState> decode_robot_state(const void* data, size_t size);
Decoded<SimEvent> decode_sim_event(const void* data, size_t size);

// Serialises any lcm-gen message into a byte string.
template <class Msg>
std::string encode_bytes(const Msg& m) {
  std::string buf(static_cast<size_t>(m.getEncodedSize()), '\0');
  m.encode(&buf[0], 0, static_cast<int>(buf.size()));
  return buf;
}

}  // namespace lcm_bridge
}  // namespace echorig
