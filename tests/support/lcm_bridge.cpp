// The tests' lcm-gen layer (lcm_bridge.hpp) over echorig::bridge: every
// function goes through the bridge's bytes, so there is one encoder and one
// validator per type.
#include "lcm_bridge.hpp"

#include "echorig/bridge/codec.hpp"

namespace echorig {
namespace lcm_bridge {
namespace {

template <class Msg>
Msg from_bytes(const std::string& b) {
  Msg m{};
  m.decode(b.data(), 0, static_cast<int>(b.size()));
  return m;
}

template <class T>
Decoded<T> strip(bridge::Decoded<bridge::InRun<T>> d) {
  if (!d) return Decoded<T>::failure(std::move(d.error));
  return Decoded<T>::success(std::move(d.value->msg));
}

}  // namespace

sonar_t to_sonar_msg(const SensorFrame& f) { return to_sonar_msg(bridge::sonar_part(f)); }
compass_t to_compass_msg(const SensorFrame& f) { return to_compass_msg(bridge::compass_part(f)); }
encoders_t to_encoders_msg(const SensorFrame& f) {
  return to_encoders_msg(bridge::encoders_part(f));
}
sonar_t to_sonar_msg(const SonarPart& p) { return from_bytes<sonar_t>(bridge::encode(0, p)); }
compass_t to_compass_msg(const CompassPart& p) {
  return from_bytes<compass_t>(bridge::encode(0, p));
}
encoders_t to_encoders_msg(const EncodersPart& p) {
  return from_bytes<encoders_t>(bridge::encode(0, p));
}
robot_state_t to_robot_state_msg(const RobotState& s) {
  return from_bytes<robot_state_t>(bridge::encode(0, s));
}
sim_event_t to_sim_event_msg(const SimEvent& e) {
  return from_bytes<sim_event_t>(bridge::encode(0, e));
}
wheel_cmd_t to_wheel_cmd_msg(int64_t tick, int64_t utime, const ServoCommand& cmd) {
  return from_bytes<wheel_cmd_t>(bridge::encode(0, WheelCommand{tick, utime, cmd}));
}

#define ECHORIG_LEGACY_DECODE(T, MSG, FN)                                               \
  Decoded<T> FN(const void* data, size_t size) { return strip(bridge::FN(data, size)); } \
  Decoded<T> FN(const MSG& m) {                                                          \
    const std::string b = encode_bytes(m);                                               \
    return FN(b.data(), b.size());                                                       \
  }
ECHORIG_LEGACY_DECODE(WheelCommand, wheel_cmd_t, decode_wheel_cmd)
ECHORIG_LEGACY_DECODE(SonarPart, sonar_t, decode_sonar)
ECHORIG_LEGACY_DECODE(CompassPart, compass_t, decode_compass)
ECHORIG_LEGACY_DECODE(EncodersPart, encoders_t, decode_encoders)
ECHORIG_LEGACY_DECODE(RobotState, robot_state_t, decode_robot_state)
ECHORIG_LEGACY_DECODE(SimEvent, sim_event_t, decode_sim_event)
#undef ECHORIG_LEGACY_DECODE

}  // namespace lcm_bridge
}  // namespace echorig
